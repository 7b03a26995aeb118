//! siloscope: watch and question granular flow in silos.
//!
//! The command line is the headless surface that scripts and tests rely on (see `--help`).

mod args;
mod bench;
mod calibrate;
mod compare;
mod error;
mod interrupt;
mod liggghts;
mod new;
mod plot;
mod report;
mod run;
mod sweep;
mod validate;
mod vtk;

use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};
use siloscope_solvers::analytic::AnalyticModel;
use siloscope_solvers::engine::RunCurves;
use siloscope_solvers::scene::{preset_names, resolve_preset};
use siloscope_solvers::snapshot::Rung;
use siloscope_ui::tui::{
    HeadlessError, HeadlessOptions, TerminalError, TerminalOptions, no_tty_reason, run_headless, run_terminal,
};

use crate::error::{CliError, bad_input, failed};
use crate::interrupt::Interrupt;

/// siloscope — silo filling and discharge, from the textbook formula to a particle simulation.
///
/// Heights are measured up from the outlet plane (the flat floor, or the outlet at the hopper's
/// tip), in metres; pressures are shown in kPa.
#[derive(Debug, Parser)]
#[command(name = "siloscope", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// The terminal UI (the default command): the silo, wall pressure against height, mass out
    /// against time; move the insert, switch rung and watch the run restart. Press ? for the keys.
    Tui(TuiArgs),
    /// List the built-in scenes (presets), one line each.
    Presets,
    /// Print the theory for a scene: Janssen and EN 1991-4 wall and hopper pressures at the
    /// scene's measurement levels and on a height grid, flow pattern and discharge rate.
    Analytic {
        /// A preset name (see `siloscope presets`) or the path of a scene TOML file.
        #[arg(long, short, default_value = "classroom")]
        preset: String,
        /// Print one JSON object instead of the table.
        #[arg(long)]
        json: bool,
        /// Number of points of the height grid.
        #[arg(long, default_value_t = 21, value_parser = clap::value_parser!(u16).range(2..=2000))]
        grid: u16,
    },
    /// Speed against error: every rung on the scenes with a reference; a table, bench.csv and
    /// bench.svg (wall time against error).
    Bench {
        /// Only the quick cases (coarse FEM filling, classroom DEM, classroom FEM discharge).
        #[arg(long)]
        quick: bool,
        /// Only the cases whose name contains this text (e.g. "E×", "classroom").
        #[arg(long)]
        only: Option<String>,
        /// A run folder of a preset (an imported LIGGGHTS run, or siloscope's own) that every
        /// case of that preset is set against — steady rate and wall pressure at the levels; a
        /// preset without a case gets a DEM case with the folder's particle model (repeatable;
        /// the LIGGGHTS run of spheres-200-30 in tools/liggghts/results/imported is always one).
        #[arg(long = "reference", value_name = "DIR")]
        references: Vec<std::path::PathBuf>,
        /// Folder for bench.csv and bench.svg.
        #[arg(long, default_value = "target/bench")]
        out: std::path::PathBuf,
    },
    /// Run one simulated rung headless (filling, storage, discharge) and write summary.json,
    /// wall_pressure.csv and discharge.csv into an output folder.
    Run(run::RunArgs),
    /// The native window: the silo with a draggable insert, live plots and the what-if panel
    /// (built with `--features gui`).
    Gui(GuiArgs),
    /// Insert what-ifs: run the scene once per insert height (diameter, angle, or a grid of them),
    /// the cases in parallel, and write sweep.csv, sweep.json, sweep.svg and sweep.png.
    Sweep(sweep::SweepArgs),
    /// A run (as `run`) followed by a report against the references: filling pressure against
    /// Janssen and EN 1991-4 at each level and on a height grid, discharge pressure, rate against
    /// Beverloo, flow channel, mass balance and cost; `--fem KEY=VALUE` changes a FEM option.
    Validate(validate::ValidateArgs),
    /// Derive a scene's continuum material from its particles: DEM tests at the scene's level (a
    /// settled column's K and wall friction, its compaction, the heap it leaves) and the FEM's ν
    /// for the particles' K; writes the scene with those [bulk] values, each commented.
    Calibrate(calibrate::CalibrateArgs),
    /// Two run folders of one scene side by side, band by band: filling and steady-discharge
    /// wall pressure, their ratio, the flow channel, stagnant volume, rate and each run's cost;
    /// `--out` writes compare.csv and a plot.
    Compare(compare::CompareArgs),
    /// Hand a scene to another tool: `export liggghts` writes a LIGGGHTS deck and its STL walls.
    Export {
        #[command(subcommand)]
        target: liggghts::ExportTarget,
    },
    /// The stored solids of EN 1991-4 Annex E, Table E.1 (a scene's `bulk.solid`), one line each.
    Materials,
    /// A scene file from a few numbers: the silo's sizes, bottom, outlet, a stored solid and an
    /// optional insert, commented, ready for every rung.
    New(new::NewArgs),
    /// One self-contained HTML file to hand on: the scene, EN 1991-4's load cases, a run's
    /// profiles against the theory, its flow, warnings and cost, a bench's rows, a sweep.
    Report(report::ReportArgs),
    /// Bring another tool's run back: `import liggghts DIR` writes siloscope's run files from it.
    Import {
        #[command(subcommand)]
        target: liggghts::ImportTarget,
    },
}

/// The scene and the rung a front end (the terminal UI, the window) starts on.
#[derive(Debug, Clone, Args)]
struct Start {
    /// A preset name (see `siloscope presets`) or the path of a scene TOML file.
    #[arg(long, short, default_value = "classroom")]
    preset: String,
    /// The rung to start on.
    #[arg(
        long = "rung",
        short = 'r',
        alias = "solver",
        short_alias = 's',
        value_enum,
        default_value = "analytic"
    )]
    rung: Rung,
    /// A finished run's folder (siloscope's `run`, or a LIGGGHTS run from `import liggghts`) whose
    /// filling and discharge pressure and mass out are drawn beside the live run.
    #[arg(long, value_name = "DIR")]
    reference: Option<std::path::PathBuf>,
    /// A second simulated rung run beside `--rung` on the same scene, each on its own thread:
    /// both pressure profiles, both mass-out curves, the silo's halves (the FEM left, the DEM
    /// right) and both paces (`--rung fem --compare dem`; the key `c` in either front end).
    #[arg(long, value_enum, value_name = "RUNG")]
    compare: Option<Rung>,
}

/// The window's options: where it starts, and how it draws.
#[derive(Debug, Clone, Args)]
struct GuiArgs {
    #[command(flatten)]
    start: Start,
    /// How the window draws: `glow` (OpenGL) is the fast one on a software renderer (a machine
    /// without a GPU draws a frame in about a sixth of wgpu's time there) and works on any GPU;
    /// `wgpu` uses Vulkan, Metal or DirectX.
    #[arg(long, value_enum, default_value = "glow")]
    renderer: WindowRenderer,
}

/// The window's renderer (`gui --renderer`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum WindowRenderer {
    /// OpenGL through glow (the default).
    Glow,
    /// wgpu: Vulkan, Metal, DirectX 12 or OpenGL ES.
    Wgpu,
}

impl Start {
    /// `--compare` names a simulated rung other than `--rung`, or is absent; otherwise the
    /// one-line error.
    fn check_compare(&self) -> Result<(), String> {
        match self.compare {
            Some(Rung::Analytic) => {
                Err("--compare analytic: the analytic curves are always drawn; compare fem or dem".into())
            }
            Some(r) if r == self.rung => Err(format!(
                "--compare {}: the same rung as --rung; compare the other simulated rung",
                r.name()
            )),
            _ => Ok(()),
        }
    }

    /// The reference run's curves, read once; a one-line error names the file.
    fn reference_curves(&self) -> Result<Option<RunCurves>, String> {
        self.reference.as_deref().map(RunCurves::read).transpose().map_err(|e| format!("--reference {e}"))
    }
}

#[derive(Debug, Clone, Args)]
struct TuiArgs {
    #[command(flatten)]
    start: Start,
    /// Draw on an in-memory terminal and print the frames as text (no terminal needed).
    #[arg(long)]
    headless: bool,
    /// Number of frames to print with --headless.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=100_000))]
    frames: u32,
    /// Size of the headless terminal, COLUMNSxROWS.
    #[arg(long, default_value = "120x40", value_parser = parse_size)]
    size: (u16, u16),
    /// Milliseconds the simulation runs between two headless frames.
    #[arg(long, default_value_t = 100)]
    frame_ms: u64,
    /// With --headless: print the time to the first frame and the draw time per frame to stderr.
    #[arg(long)]
    timing: bool,
}

impl Default for TuiArgs {
    fn default() -> Self {
        TuiArgs {
            start: Start { preset: "classroom".into(), rung: Rung::Analytic, reference: None, compare: None },
            headless: false,
            frames: 1,
            size: (120, 40),
            frame_ms: 100,
            timing: false,
        }
    }
}

fn parse_size(text: &str) -> Result<(u16, u16), String> {
    let (w, h) = text.split_once(['x', 'X', '×']).ok_or("expected COLUMNSxROWS, e.g. 120x40")?;
    let w: u16 = w.trim().parse().map_err(|_| format!("bad column count {w:?}"))?;
    let h: u16 = h.trim().parse().map_err(|_| format!("bad row count {h:?}"))?;
    if !(1..=1000).contains(&w) || !(1..=1000).contains(&h) {
        return Err("size must be between 1x1 and 1000x1000".into());
    }
    Ok((w, h))
}

fn headless(args: &TuiArgs, frames: usize) -> Result<(), CliError> {
    args.start.check_compare().map_err(CliError::BadInput)?;
    let reference = args.start.reference_curves().map_err(CliError::BadInput)?;
    let opts = HeadlessOptions {
        reference,
        frames,
        size: args.size,
        preset: args.start.preset.clone(),
        rung: args.start.rung,
        compare: args.start.compare,
        frame_period: std::time::Duration::from_millis(args.frame_ms),
    };
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    let stats = run_headless(&opts, &mut out).map_err(|e| match e {
        HeadlessError::Scene(_) => bad_input(e),
        HeadlessError::Write(_) => failed(e),
    })?;
    if args.timing {
        let ms: Vec<f64> = stats.draw_times.iter().map(|d| d.as_secs_f64() * 1e3).collect();
        let max = ms.iter().copied().fold(0.0, f64::max);
        let mean = ms.iter().sum::<f64>() / ms.len().max(1) as f64;
        eprintln!(
            "first frame {:.1} ms after start; draw time per frame: mean {mean:.2} ms, max {max:.2} ms over {} frames",
            stats.first_frame.as_secs_f64() * 1e3,
            ms.len()
        );
    }
    Ok(())
}

fn tui(args: &TuiArgs) -> Result<(), CliError> {
    if args.headless {
        return headless(args, args.frames as usize);
    }
    resolve_preset(&args.start.preset).map_err(bad_input)?;
    args.start.check_compare().map_err(CliError::BadInput)?;
    if let Some(reason) = no_tty_reason() {
        println!(
            "siloscope: no terminal ({reason}); printing one headless frame instead (siloscope tui --headless --frames N for more)"
        );
        return headless(args, 1);
    }
    let reference = args.start.reference_curves().map_err(CliError::BadInput)?;
    match run_terminal(&TerminalOptions {
        preset: args.start.preset.clone(),
        rung: args.start.rung,
        reference,
        reference_dir: args.start.reference.clone(),
        compare: args.start.compare,
    }) {
        Ok(()) => Ok(()),
        Err(e @ TerminalError::Setup(_)) => {
            println!("siloscope: {e}; printing one headless frame instead");
            headless(args, 1)
        }
        Err(e @ TerminalError::Scene(_)) => Err(bad_input(e)),
        Err(e @ TerminalError::Io(_)) => Err(failed(e)),
    }
}

fn analytic(preset: &str, json: bool, grid: usize) -> Result<(), CliError> {
    let scene = resolve_preset(preset).map_err(bad_input)?;
    let model = AnalyticModel::new(&scene);
    if json {
        let text = serde_json::to_string_pretty(&model.to_json(grid))
            .map_err(|e| CliError::BadInput(format!("cannot write JSON: {e}")))?;
        println!("{text}");
    } else {
        print!("{}", model.to_table(grid));
    }
    Ok(())
}

/// `siloscope presets`: a line per built-in scene, its name and description.
fn presets() -> Result<(), CliError> {
    let mut text = String::new();
    for name in preset_names() {
        let scene = resolve_preset(name).map_err(bad_input)?;
        text.push_str(&format!("{name:<20} {}\n", scene.description));
    }
    print_listing(&text);
    Ok(())
}

/// Prints a listing to stdout; a reader that stops early (`| head`) ends it quietly instead of
/// the process panicking on the closed pipe.
fn print_listing(text: &str) {
    use std::io::Write;
    let _ = std::io::stdout().lock().write_all(text.as_bytes());
}

#[cfg(feature = "gui")]
fn gui(args: &GuiArgs) -> Result<(), CliError> {
    let start = &args.start;
    start.check_compare().map_err(CliError::BadInput)?;
    let reference = start.reference_curves().map_err(CliError::BadInput)?;
    let opts = siloscope_ui::gui::WindowOptions {
        preset: start.preset.clone(),
        rung: start.rung,
        reference,
        reference_dir: start.reference.clone(),
        compare: start.compare,
        renderer: match args.renderer {
            WindowRenderer::Glow => siloscope_ui::gui::Renderer::Glow,
            WindowRenderer::Wgpu => siloscope_ui::gui::Renderer::Wgpu,
        },
    };
    siloscope_ui::gui::run_window(&opts).map_err(|e| match e {
        siloscope_ui::gui::WindowError::Scene(_) => bad_input(e),
        siloscope_ui::gui::WindowError::Open(_) => failed(e),
    })
}

#[cfg(not(feature = "gui"))]
fn gui(_args: &GuiArgs) -> Result<(), CliError> {
    Err(CliError::BadInput(
        "gui: this siloscope was built without the window; build it with `cargo run --release --features gui -- gui`"
            .into(),
    ))
}

/// `siloscope materials`: Table E.1, one solid a line, with the key a scene names it by.
fn materials() -> Result<(), CliError> {
    use siloscope_solvers::scene::stored_solids::stored_solids;
    let mut o = String::new();
    o.push_str("EN 1991-4:2006 Annex E, Table E.1 (a scene's bulk.solid is the key; wall types D1 slippery, D2 smooth, D3 rough)\n");
    o.push_str(&format!(
        "{:<20} {:<22} {:>5} {:>5} {:>5} {:>6} {:>5} {:>6} {:>5} {:>5} {:>5} {:>5} {:>5} {:>5}\n",
        "key",
        "solid",
        "γ_l",
        "γ_u",
        "φ_r",
        "φ_im",
        "a_φ",
        "K_m",
        "a_K",
        "μ_D1",
        "μ_D2",
        "μ_D3",
        "a_μ",
        "C_op"
    ));
    for s in stored_solids() {
        o.push_str(&format!(
            "{:<20} {:<22} {:>5.1} {:>5.1} {:>5.0} {:>6.0} {:>5.2} {:>6.2} {:>5.2} {:>5.2} {:>5.2} {:>5.2} {:>5.2} {:>5.1}\n",
            s.key,
            s.name,
            s.gamma_lower_kn_m3,
            s.gamma_upper_kn_m3,
            s.repose_angle_deg,
            s.friction_angle_deg,
            s.a_phi,
            s.k_mean,
            s.a_k,
            s.mu_d1,
            s.mu_d2,
            s.mu_d3,
            s.a_mu,
            s.c_op
        ));
    }
    o.push_str("units: γ kN/m³, angles degrees; characteristic values: upper = a × mean, lower = mean / a (EN 1991-4 §4.2.3)\n");
    print_listing(&o);
    Ok(())
}

/// Runs the command line's subcommand; `stop` is the cancel flag the long ones install the
/// interrupt handler for and check.
fn dispatch(command: Option<Command>, stop: &Interrupt) -> Result<(), CliError> {
    match command {
        None => tui(&TuiArgs::default()),
        Some(Command::Tui(args)) => tui(&args),
        Some(Command::Presets) => presets(),
        Some(Command::Analytic { preset, json, grid }) => analytic(&preset, json, grid as usize),
        Some(Command::Run(args)) => run::run(&args, stop),
        Some(Command::Sweep(args)) => sweep::sweep(&args, stop),
        Some(Command::Validate(args)) => validate::validate(&args, stop),
        Some(Command::Calibrate(args)) => calibrate::calibrate_command(&args, stop),
        Some(Command::Compare(args)) => compare::compare_command(&args),
        Some(Command::Materials) => materials(),
        Some(Command::New(args)) => new::new_command(&args),
        Some(Command::Report(args)) => match report::report_command(&args) {
            Ok(path) => {
                println!("wrote {}", path.display());
                Ok(())
            }
            Err(e @ report::ReportError::BadInput(_)) => Err(bad_input(e)),
            Err(e @ report::ReportError::Write(_)) => Err(failed(e)),
        },
        Some(Command::Export { target }) => liggghts::export(&target),
        Some(Command::Import { target }) => liggghts::import(&target),
        Some(Command::Gui(s)) => gui(&s),
        Some(Command::Bench { quick, only, references, out }) => {
            let plan = bench::plan(quick, &references).map_err(CliError::BadInput)?;
            bench::bench(plan, only.as_deref(), &out, stop)
        }
    }
}

/// The one place an error becomes its line on stderr and the exit status.
fn main() -> ExitCode {
    let cli = Cli::parse();
    let stop = Interrupt::new();
    match dispatch(cli.command, &stop) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            e.report();
            e.exit_code()
        }
    }
}
