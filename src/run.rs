//! `siloscope run`: one simulated rung on one scene, headless, to its bound (a discharged fraction
//! or a simulated discharge time); a progress bar on a terminal, a progress line every 10 s
//! without one; Ctrl-C or SIGTERM ends it within one solver advance and writes what was computed,
//! marked unfinished.

use std::io::IsTerminal;
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use siloscope_solvers::engine::{clear_run_outputs, write_run_outputs};
use siloscope_solvers::snapshot::{Rung, Snapshot};
use siloscope_solvers::solver::{RunOptions, Solver};

use crate::vtk::VtkSeries;
use siloscope_solvers::scene::{
    FemOutlet, Resolution, Scene, SceneError, resolve_preset, set_scene_field, validate_scene,
};

/// Time between two progress lines without a terminal.
const LINE_EVERY: Duration = Duration::from_secs(10);

/// Exit status of a run or sweep stopped by Ctrl-C / SIGTERM (128 + SIGINT, as a shell reports it).
pub const INTERRUPTED: u8 = 130;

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
    while !solver.finished() && !stop.load(Ordering::SeqCst) {
        if let Some(series) = vtk.as_mut() {
            series.offer(solver.time_s(), solver.as_ref())?;
        }
        solver.advance(Duration::from_millis(100));
        if let Some(bar) = &bar {
            let s = solver.snapshot();
            bar.set_position((progress(&s, opts) * 1000.0) as u64);
            bar.set_message(progress_line(rung, &s));
        } else if last_line.elapsed() >= LINE_EVERY {
            let s = solver.snapshot();
            eprintln!("{} ({:.0} % of the bound)", progress_line(rung, &s), 100.0 * progress(&s, opts));
            last_line = Instant::now();
        }
    }
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    let snap = solver.snapshot();
    let interrupted = !solver.finished();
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
