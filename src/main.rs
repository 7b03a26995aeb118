//! siloscope: watch and question granular flow in silos.
//!
//! The command line is the headless surface that scripts and tests rely on (see `--help`).

mod bench;
mod calibrate;
mod compare;
mod liggghts;
mod plot;
mod run;
mod sweep;
mod validate;
mod vtk;

use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};

use clap::{Args, Parser, Subcommand};
use siloscope_solvers::analytic::AnalyticModel;
use siloscope_solvers::engine::{RunCurves, make_solver};
use siloscope_solvers::scene::{FemOutlet, Resolution, Scene, preset_names, resolve_preset};
use siloscope_solvers::snapshot::{Rung, Snapshot};
use siloscope_solvers::solver::{RunOptions, SetupError, Solver};
use siloscope_ui::tui::{
    HeadlessError, HeadlessOptions, TerminalError, TerminalOptions, no_tty_reason, run_headless, run_terminal,
};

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
    Run(RunArgs),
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
    /// Bring another tool's run back: `import liggghts DIR` writes siloscope's run files from it.
    Import {
        #[command(subcommand)]
        target: liggghts::ImportTarget,
    },
}

#[derive(Debug, Clone, Args)]
pub struct RunArgs {
    /// A preset name (see `siloscope presets`) or the path of a scene TOML file.
    #[arg(long, short, default_value = "classroom")]
    pub preset: String,
    /// The rung to run.
    #[arg(long = "rung", short = 'r', alias = "solver", short_alias = 's', value_enum)]
    pub rung: Rung,
    /// Mesh or particle resolution (overrides the scene's).
    #[arg(long, value_enum)]
    pub resolution: Option<Resolution>,
    /// Height of the insert's widest section above the outlet plane, m (moves the scene's insert).
    #[arg(long)]
    pub insert_height: Option<f64>,
    /// FEM: factor s on the bulk's Young's modulus, 0.001–1 (overrides the scene's
    /// `numerics.fem_stiffness_scale`); the stable step grows as 1/√s.
    #[arg(long, value_parser = parse_stiffness)]
    pub stiffness_scale: Option<f64>,
    /// FEM: the open outlet's boundary condition (overrides the scene's `numerics.fem_outlet`):
    /// `arch` imposes the free-fall arch's speed (the rate is an input), `free` leaves the outlet
    /// stress-free (the rate is predicted).
    #[arg(long, value_enum)]
    pub outlet: Option<FemOutlet>,
    /// Stop once this fraction of the mass has been discharged (0: filling and storage only).
    #[arg(long, default_value_t = 0.3, value_parser = parse_fraction)]
    pub until: f64,
    /// Stop the discharge after this much simulated time, s after the outlet opened (whichever of
    /// this and --until comes first).
    #[arg(long, value_parser = parse_seconds)]
    pub discharge_s: Option<f64>,
    /// Threads of the solver's parallel loops (default: all cores).
    #[arg(long, value_parser = clap::value_parser!(u16).range(1..=1024))]
    pub threads: Option<u16>,
    /// A scene field set as a scene file would, PATH=VALUE with PATH its dotted path (repeatable;
    /// e.g. bulk.wall_friction_discharge=0.6, geometry.bottom.outlet_diameter_m=0.08).
    #[arg(long = "set", value_name = "PATH=VALUE")]
    pub set: Vec<String>,
    /// Write the run's field for ParaView every S s of simulated time: OUT/vtk/run.pvd over
    /// frame_NNNNN.vtu (DEM spheres with velocity, radius and body id; the FEM mesh with stress,
    /// pressure, plastic strain, density and velocity) and walls.vtu.
    #[arg(long, value_name = "S", value_parser = parse_seconds)]
    pub vtk_every: Option<f64>,
    /// Output folder (created if needed).
    #[arg(long)]
    pub out: std::path::PathBuf,
}

/// Set by Ctrl-C or SIGTERM during `run`, `sweep` or `bench`: the run loops check it between two
/// solver advances and write what they have. A second signal exits at once, but only one that
/// comes at least [`SECOND_SIGNAL_GRACE`] after the first was acknowledged.
pub static STOP: AtomicBool = AtomicBool::new(false);

/// How long after the first interrupt a second one is taken as "exit now, drop the partial
/// results": `timeout`, batch schedulers and `kill -INT -<pgid>` deliver one interrupt to the
/// process and to its group, twice within microseconds, and that pair must still write the run.
pub const SECOND_SIGNAL_GRACE: std::time::Duration = std::time::Duration::from_secs(1);

/// When the first interrupt came.
static FIRST_SIGNAL: std::sync::OnceLock<std::time::Instant> = std::sync::OnceLock::new();

/// Installs the Ctrl-C / SIGTERM handler that sets [`STOP`] (it runs on a thread of its own, so
/// it may print).
pub fn catch_interrupts() {
    let _ = ctrlc::set_handler(|| {
        let now = std::time::Instant::now();
        match FIRST_SIGNAL.get() {
            None => {
                let _ = FIRST_SIGNAL.set(now);
                STOP.store(true, Ordering::SeqCst);
                eprintln!("interrupted: writing what was computed (interrupt again to exit at once)");
            }
            Some(first) if now.duration_since(*first) >= SECOND_SIGNAL_GRACE => {
                std::process::exit(i32::from(run::INTERRUPTED));
            }
            // the same interrupt delivered to the process and to its group
            Some(_) => {}
        }
    });
}

/// Sets the size of rayon's global pool; an error names the option.
pub fn set_threads(threads: Option<u16>) -> Result<(), String> {
    match threads {
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(usize::from(n))
            .build_global()
            .map_err(|e| format!("--threads: {e}")),
        None => Ok(()),
    }
}

/// A simulated time in seconds: finite and positive.
pub fn parse_seconds(text: &str) -> Result<f64, String> {
    let t: f64 = text.trim().parse().map_err(|_| format!("{text:?} is not a number"))?;
    if !(t.is_finite() && t > 0.0) {
        return Err(format!("the time must be a positive number of seconds, got {t}"));
    }
    Ok(t)
}

/// The FEM's stiffness factor: a number in [0.001, 1].
pub fn parse_stiffness(text: &str) -> Result<f64, String> {
    let s: f64 = text.trim().parse().map_err(|_| format!("{text:?} is not a number"))?;
    if !(1e-3..=1.0).contains(&s) {
        return Err(format!("the stiffness factor must lie in [0.001, 1], got {s}"));
    }
    Ok(s)
}

pub fn parse_fraction(text: &str) -> Result<f64, String> {
    let f: f64 = text.trim().parse().map_err(|_| format!("{text:?} is not a number"))?;
    if !(0.0..=1.0).contains(&f) {
        return Err(format!("the fraction must lie in [0, 1], got {f}"));
    }
    Ok(f)
}

/// The scene of a `run` (or `validate`) command line: the preset, its `--set` fields, then the
/// named overrides; a one-line error names what is wrong.
pub fn scene_of(args: &RunArgs) -> Result<Scene, String> {
    if let Some(h) = args.insert_height
        && !h.is_finite()
    {
        return Err(format!("--insert-height: must be a finite number, got {h}"));
    }
    run::scene_from(
        &args.preset,
        &args.set,
        run::Overrides {
            resolution: args.resolution,
            insert_height: args.insert_height,
            stiffness_scale: args.stiffness_scale,
            outlet: args.outlet,
        },
    )
}

fn run(args: &RunArgs) -> ExitCode {
    drive(args, |scene, opts| make_solver(args.rung, scene, opts)).0
}

/// Runs a `run` (or `validate`) command line with the solver `build` makes for its scene: to its
/// end, writing the output folder. The exit status, and the scene with its last snapshot once the
/// run went through.
pub fn drive(
    args: &RunArgs,
    build: impl FnOnce(&Scene, &RunOptions) -> Result<Box<dyn Solver>, SetupError>,
) -> (ExitCode, Option<(Scene, Snapshot)>) {
    let scene = match scene_of(args) {
        Ok(s) => s,
        Err(e) => return (fail(e), None),
    };
    if let Err(e) = set_threads(args.threads) {
        return (fail(e), None);
    }
    let opts = RunOptions {
        resolution: args.resolution,
        until_fraction: args.until,
        discharge_time_s: args.discharge_s,
    };
    let solver = match build(&scene, &opts) {
        Ok(s) => s,
        // an invalid scene names its field; the rest say which rung could not run it
        Err(SetupError::Scene(e)) => return (fail(e), None),
        Err(e) => return (fail(format!("--rung {}: {e}", args.rung.name())), None),
    };
    catch_interrupts();
    match run::run_to_end(&scene, args.rung, solver, &opts, &args.out, args.vtk_every, &STOP) {
        Ok((end, snap)) => {
            let code = match end {
                run::RunEnd::Finished => ExitCode::SUCCESS,
                run::RunEnd::Interrupted => ExitCode::from(run::INTERRUPTED),
            };
            (code, Some((scene, snap)))
        }
        Err(e) => {
            eprintln!("error: {e}");
            (ExitCode::from(1), None)
        }
    }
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

fn headless(args: &TuiArgs, frames: usize) -> ExitCode {
    if let Err(e) = args.start.check_compare() {
        return fail(e);
    }
    let reference = match args.start.reference_curves() {
        Ok(r) => r,
        Err(e) => return fail(e),
    };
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
    match run_headless(&opts, &mut out) {
        Ok(stats) => {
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
            ExitCode::SUCCESS
        }
        Err(e @ HeadlessError::Scene(_)) => fail(e),
        Err(e @ HeadlessError::Write(_)) => run_failed(e),
    }
}

fn tui(args: &TuiArgs) -> ExitCode {
    if args.headless {
        return headless(args, args.frames as usize);
    }
    if let Err(e) = resolve_preset(&args.start.preset) {
        return fail(e);
    }
    if let Err(e) = args.start.check_compare() {
        return fail(e);
    }
    if let Some(reason) = no_tty_reason() {
        println!(
            "siloscope: no terminal ({reason}); printing one headless frame instead (siloscope tui --headless --frames N for more)"
        );
        return headless(args, 1);
    }
    let reference = match args.start.reference_curves() {
        Ok(r) => r,
        Err(e) => return fail(e),
    };
    match run_terminal(&TerminalOptions {
        preset: args.start.preset.clone(),
        rung: args.start.rung,
        reference,
        reference_dir: args.start.reference.clone(),
        compare: args.start.compare,
    }) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e @ TerminalError::Setup(_)) => {
            println!("siloscope: {e}; printing one headless frame instead");
            headless(args, 1)
        }
        Err(e @ TerminalError::Scene(_)) => fail(e),
        Err(e @ TerminalError::Io(_)) => run_failed(e),
    }
}

/// Bad input (a field, a file, an option): the one-line message on stderr and exit status 2.
pub fn fail(message: impl std::fmt::Display) -> ExitCode {
    eprintln!("error: {message}");
    ExitCode::from(2)
}

/// A run that failed on its own (no display, a closed output) rather than on its input: the
/// message on stderr and exit status 1.
fn run_failed(message: impl std::fmt::Display) -> ExitCode {
    eprintln!("error: {message}");
    ExitCode::from(1)
}

fn analytic(preset: &str, json: bool, grid: usize) -> ExitCode {
    let scene = match resolve_preset(preset) {
        Ok(s) => s,
        Err(e) => return fail(e),
    };
    let model = AnalyticModel::new(&scene);
    if json {
        match serde_json::to_string_pretty(&model.to_json(grid)) {
            Ok(text) => println!("{text}"),
            Err(e) => return fail(format!("cannot write JSON: {e}")),
        }
    } else {
        print!("{}", model.to_table(grid));
    }
    ExitCode::SUCCESS
}

#[cfg(feature = "gui")]
fn gui(args: &GuiArgs) -> ExitCode {
    let start = &args.start;
    if let Err(e) = start.check_compare() {
        return fail(e);
    }
    let reference = match start.reference_curves() {
        Ok(r) => r,
        Err(e) => return fail(e),
    };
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
    match siloscope_ui::gui::run_window(&opts) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e @ siloscope_ui::gui::WindowError::Scene(_)) => fail(e),
        Err(e @ siloscope_ui::gui::WindowError::Open(_)) => run_failed(e),
    }
}

#[cfg(not(feature = "gui"))]
fn gui(_args: &GuiArgs) -> ExitCode {
    fail(
        "gui: this siloscope was built without the window; build it with `cargo run --release --features gui -- gui`",
    )
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        None => tui(&TuiArgs::default()),
        Some(Command::Tui(args)) => tui(&args),
        Some(Command::Presets) => {
            for name in preset_names() {
                match resolve_preset(name) {
                    Ok(s) => println!("{name:<20} {}", s.description),
                    Err(e) => return fail(e),
                }
            }
            ExitCode::SUCCESS
        }
        Some(Command::Analytic { preset, json, grid }) => analytic(&preset, json, grid as usize),
        Some(Command::Run(args)) => run(&args),
        Some(Command::Sweep(args)) => sweep::sweep(&args),
        Some(Command::Validate(args)) => validate::validate(&args),
        Some(Command::Calibrate(args)) => calibrate::calibrate_command(&args),
        Some(Command::Compare(args)) => compare::compare_command(&args),
        Some(Command::Export { target }) => liggghts::export(&target),
        Some(Command::Import { target }) => liggghts::import(&target),
        Some(Command::Gui(s)) => gui(&s),
        Some(Command::Bench { quick, only, references, out }) => {
            let plan = match bench::plan(quick, &references) {
                Ok(p) => p,
                Err(e) => return fail(e),
            };
            catch_interrupts();
            match bench::bench(plan, only.as_deref(), &out) {
                Ok(()) => ExitCode::SUCCESS,
                Err(e) => {
                    eprintln!("error: {e}");
                    ExitCode::from(if STOP.load(Ordering::SeqCst) { run::INTERRUPTED } else { 1 })
                }
            }
        }
    }
}
