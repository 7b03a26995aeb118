//! `siloscope run`: one simulated rung on one scene, headless, to its bound (a discharged fraction
//! or a simulated discharge time); a progress bar on a terminal, a progress line every 10 s
//! without one; Ctrl-C or SIGTERM ends it within one solver advance and writes what was computed,
//! marked unfinished. Also the loop that advances a solver until it is done, which the bench
//! shares.

use std::io::IsTerminal;
use std::path::Path;
use std::sync::atomic::AtomicBool;
use std::time::{Duration, Instant};

use clap::Args;
use siloscope_solvers::engine::{clear_run_outputs, make_solver, write_run_outputs};
use siloscope_solvers::scene::{
    FemOutlet, Resolution, Scene, SceneError, resolve_preset, set_scene_field, validate_scene,
};
use siloscope_solvers::snapshot::{Rung, Snapshot};
use siloscope_solvers::solver::{RunOptions, SetupError, Solver, advance_until_done};

use crate::args::{parse_fraction, parse_seconds, parse_stiffness, set_threads};
use crate::error::CliError;
use crate::interrupt::Interrupt;
use crate::vtk::VtkSeries;

/// The options of `siloscope run`, which `validate` takes too.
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

/// Time between two progress lines without a terminal.
const LINE_EVERY: Duration = Duration::from_secs(10);

/// Wall-clock time of one solver advance of `run` between two checks of the cancel flag.
const RUN_SLICE: Duration = Duration::from_millis(100);

/// The command line's changes to a scene; `None` keeps the scene's own.
#[derive(Debug, Clone, Copy, Default)]
pub struct Overrides {
    pub resolution: Option<Resolution>,
    /// The insert's height, m.
    pub insert_height: Option<f64>,
    /// The FEM's stiffness factor s.
    pub stiffness_scale: Option<f64>,
    /// The FEM's outlet boundary condition.
    pub outlet: Option<FemOutlet>,
}

/// Sets each `PATH=VALUE` of `--set` on the scene (see `scene::set_scene_field`), in order; a
/// one-line error names the field.
pub fn apply_sets(mut scene: Scene, sets: &[String]) -> Result<Scene, String> {
    for kv in sets {
        let Some((path, value)) = kv.split_once('=') else {
            return Err(format!("--set {kv:?}: must be PATH=VALUE, e.g. bulk.wall_friction_discharge=0.6"));
        };
        scene = set_scene_field(&scene, path.trim(), value.trim()).map_err(|e| format!("--set {e}"))?;
    }
    Ok(scene)
}

/// The scene of a command line: the preset (or file), its `--set` fields in order, then the named
/// overrides, checked again; a one-line error names what is wrong.
pub fn scene_from(preset: &str, sets: &[String], o: Overrides) -> Result<Scene, String> {
    let scene = apply_sets(resolve_preset(preset).map_err(|e| e.to_string())?, sets)?;
    apply_overrides(scene, o).map_err(|e| e.to_string())
}

/// Applies the command-line overrides to a scene and checks it again.
pub fn apply_overrides(mut scene: Scene, o: Overrides) -> Result<Scene, SceneError> {
    if let Some(r) = o.resolution {
        scene.numerics.resolution = r;
    }
    if o.stiffness_scale.is_some() {
        scene.numerics.fem_stiffness_scale = o.stiffness_scale;
    }
    if let Some(b) = o.outlet {
        scene.numerics.fem_outlet = b;
    }
    if let Some(h) = o.insert_height {
        match scene.geometry.insert.as_mut() {
            Some(ins) => ins.height_m = h,
            None => {
                return Err(SceneError {
                    source: scene.name.clone(),
                    field: "--insert-height".into(),
                    message: "this scene has no insert to move".into(),
                });
            }
        }
    }
    let source = scene.name.clone();
    validate_scene(&scene).map_err(|mut e| {
        e.source = source;
        e
    })?;
    Ok(scene)
}

/// How far a run has come towards its bound, 0–1: the larger of the discharged share of the
/// requested fraction and the elapsed share of the requested discharge time.
pub fn progress(snap: &Snapshot, opts: &RunOptions) -> f64 {
    let by_mass =
        if opts.until_fraction > 0.0 { snap.discharged_fraction / opts.until_fraction } else { 0.0 };
    let t = snap.discharge_series.last().map_or(0.0, |p| p.0);
    let by_time = opts.discharge_time_s.map_or(0.0, |d| if d > 0.0 { t / d } else { 1.0 });
    by_mass.max(by_time).clamp(0.0, 1.0)
}

/// One line of progress: stage, simulated time, % out, steps per second.
pub fn progress_line(rung: Rung, snap: &Snapshot) -> String {
    format!(
        "{} {}: t = {:.2} s simulated, {:.2} % out, {:.0} steps/s, {:.0} s wall",
        rung.name(),
        snap.stage.name(),
        snap.time_s,
        100.0 * snap.discharged_fraction,
        snap.steps_per_s,
        snap.wall_time_s
    )
}

/// How a run driven to its end came out.
pub enum RunEnd {
    /// The solver reached its bound or its own end.
    Finished,
    /// Stopped by `stop`; the outputs hold what was computed.
    Interrupted,
}

impl RunEnd {
    /// The command's outcome: success for a finished run, [`CliError::Interrupted`] (the run's
    /// own line has said what was written) for an interrupted one.
    pub fn outcome(&self) -> Result<(), CliError> {
        match self {
            RunEnd::Finished => Ok(()),
            RunEnd::Interrupted => Err(CliError::Interrupted(None)),
        }
    }
}

/// Drives `solver` to its end (or until `stop` is set), reporting progress, then writes the
/// outputs; how it ended and its last snapshot.
pub fn run_to_end(
    scene: &Scene,
    rung: Rung,
    mut solver: Box<dyn Solver>,
    opts: &RunOptions,
    out: &Path,
    vtk_every: Option<f64>,
    stop: &AtomicBool,
) -> Result<(RunEnd, Snapshot), String> {
    // an earlier run's files go before this one starts: killed midway, it leaves no summary
    clear_run_outputs(out)
        .map_err(|e| format!("{}: cannot prepare the output folder: {e}", out.display()))?;
    let bar = if std::io::stderr().is_terminal() {
        let bar = indicatif::ProgressBar::new(1000);
        bar.set_style(
            indicatif::ProgressStyle::with_template("{spinner} {elapsed_precise} [{bar:40}] {msg}")
                .map_err(|e| e.to_string())?
                .progress_chars("=> "),
        );
        Some(bar)
    } else {
        None
    };
    let mut vtk = vtk_every.map(|every| VtkSeries::new(out, every, scene)).transpose()?;
    let start = Instant::now();
    let mut last_line = Instant::now();
    let offer = |solver: &dyn Solver| match vtk.as_mut() {
        Some(series) => series.offer(solver.time_s(), solver),
        None => Ok(()),
    };
    let report = |solver: &dyn Solver| {
        if let Some(bar) = &bar {
            let s = solver.snapshot();
            bar.set_position((progress(&s, opts) * 1000.0) as u64);
            bar.set_message(progress_line(rung, &s));
        } else if last_line.elapsed() >= LINE_EVERY {
            let s = solver.snapshot();
            eprintln!("{} ({:.0} % of the bound)", progress_line(rung, &s), 100.0 * progress(&s, opts));
            last_line = Instant::now();
        }
    };
    let finished = advance_until_done(solver.as_mut(), RUN_SLICE, stop, offer, report)?;
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    let snap = solver.snapshot();
    let interrupted = !finished;
    let frames = vtk.map(|series| series.finish(solver.as_ref())).transpose()?;
    write_run_outputs(out, scene, &snap, interrupted.then_some("interrupted"))
        .map_err(|e| format!("{}: cannot write outputs: {e}", out.display()))?;
    eprintln!(
        "{} on {}: {:.1} s wall, {:.3} s simulated, {} steps, {:.1} % discharged; {} {}",
        rung.name(),
        scene.name,
        start.elapsed().as_secs_f64(),
        snap.time_s,
        snap.steps,
        100.0 * snap.discharged_fraction,
        if interrupted { "interrupted, wrote what was computed to" } else { "wrote" },
        out.display()
    );
    if let Some(n) = frames {
        eprintln!("{n} VTK frames: {}", out.join(crate::vtk::VTK_DIR).join("run.pvd").display());
    }
    for w in &snap.warnings {
        eprintln!("warning: {w}");
    }
    Ok((if interrupted { RunEnd::Interrupted } else { RunEnd::Finished }, snap))
}

/// The scene of a `run` (or `validate`) command line: the preset, its `--set` fields, then the
/// named overrides; a one-line error names what is wrong.
pub fn scene_of(args: &RunArgs) -> Result<Scene, String> {
    if let Some(h) = args.insert_height
        && !h.is_finite()
    {
        return Err(format!("--insert-height: must be a finite number, got {h}"));
    }
    scene_from(
        &args.preset,
        &args.set,
        Overrides {
            resolution: args.resolution,
            insert_height: args.insert_height,
            stiffness_scale: args.stiffness_scale,
            outlet: args.outlet,
        },
    )
}

/// `siloscope run`: the rung's solver on the command line's scene, to its end.
pub fn run(args: &RunArgs, stop: &Interrupt) -> Result<(), CliError> {
    let (_, _, end) = drive(args, stop, |scene, opts| make_solver(args.rung, scene, opts))?;
    end.outcome()
}

/// Runs a `run` (or `validate`) command line with the solver `build` makes for its scene: to its
/// end (or `stop`), writing the output folder. The scene, its last snapshot and how the run
/// ended, once the run went through; bad input for the scene or the rung, a failure for an
/// output that could not be written.
pub fn drive(
    args: &RunArgs,
    stop: &Interrupt,
    build: impl FnOnce(&Scene, &RunOptions) -> Result<Box<dyn Solver>, SetupError>,
) -> Result<(Scene, Snapshot, RunEnd), CliError> {
    let scene = scene_of(args).map_err(CliError::BadInput)?;
    set_threads(args.threads)?;
    let opts = RunOptions {
        resolution: args.resolution,
        until_fraction: args.until,
        discharge_time_s: args.discharge_s,
    };
    let solver = build(&scene, &opts).map_err(|e| match e {
        // an invalid scene names its field; the rest say which rung could not run it
        SetupError::Scene(e) => CliError::BadInput(e.to_string()),
        e => CliError::BadInput(format!("--rung {}: {e}", args.rung.name())),
    })?;
    stop.catch();
    let (end, snap) = run_to_end(&scene, args.rung, solver, &opts, &args.out, args.vtk_every, stop.flag())
        .map_err(CliError::Failed)?;
    Ok((scene, snap, end))
}
