//! `siloscope run`: one simulated rung on one scene, headless, to a discharged fraction; writes the
//! files of DESIGN.md into an output folder.

use std::io::IsTerminal;
use std::path::Path;
use std::time::{Duration, Instant};

use siloscope_solvers::engine::{RunOptions, Rung, Solver, write_run_outputs};
use siloscope_solvers::scene::{Resolution, Scene, SceneError, validate_scene};

/// Applies the command-line overrides to a scene and checks it again.
pub fn apply_overrides(
    mut scene: Scene,
    resolution: Option<Resolution>,
    insert_height: Option<f64>,
) -> Result<Scene, SceneError> {
    if let Some(r) = resolution {
        scene.numerics.resolution = r;
    }
    if let Some(h) = insert_height {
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

/// Drives `solver` to its end with a progress bar on a terminal, then writes the outputs.
pub fn run_to_end(
    scene: &Scene,
    rung: Rung,
    mut solver: Box<dyn Solver>,
    opts: &RunOptions,
    out: &Path,
) -> Result<(), String> {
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
    let start = Instant::now();
    while !solver.finished() {
        solver.advance(Duration::from_millis(100));
        if let Some(bar) = &bar {
            let s = solver.snapshot();
            let frac =
                if opts.until_fraction > 0.0 { s.discharged_fraction / opts.until_fraction } else { 0.0 };
            bar.set_position((frac.clamp(0.0, 1.0) * 1000.0) as u64);
            bar.set_message(format!(
                "{} {}: t = {:.2} s, {:.1} % discharged, {:.0} steps/s",
                rung.name(),
                s.stage.name(),
                s.time_s,
                100.0 * s.discharged_fraction,
                s.steps_per_s
            ));
        }
    }
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    let snap = solver.snapshot();
    write_run_outputs(out, scene, &snap)
        .map_err(|e| format!("{}: cannot write outputs: {e}", out.display()))?;
    eprintln!(
        "{} on {}: {:.1} s wall, {:.3} s simulated, {} steps, {:.1} % discharged; wrote {}",
        rung.name(),
        scene.name,
        start.elapsed().as_secs_f64(),
        snap.time_s,
        snap.steps,
        100.0 * snap.discharged_fraction,
        out.display()
    );
    for w in &snap.warnings {
        eprintln!("warning: {w}");
    }
    Ok(())
}
