//! Screenshots of the window from real runs, drawn by egui_kittest with wgpu (a software adapter is
//! enough): `cargo run --release -p siloscope-ui --features gui --example gui_screenshots -- DIR`
//! writes `gui-fem-classroom.png` (a FEM discharge of the classroom silo with an insert, tracer
//! layers on the left), `gui-dem-classroom.png` (a DEM discharge) and `gui-whatif-corn.png` (the
//! what-if tab after an insert-height sweep of the corn silo on the FEM rung),
//! `gui-compare-classroom.png` (the FEM and the DEM side by side; `-- DIR --compare-only` makes
//! just this one), and prints the frame
//! times of the first two (the UI thread's draw and the render, while the solver runs flat out).

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use siloscope_solvers::scene::resolve_preset;
use siloscope_solvers::snapshot::{Rung, Stage};
use siloscope_ui::gui::{GuiApp, Tab};

fn harness(app: GuiApp) -> Harness<'static, GuiApp> {
    Harness::builder()
        .with_size(egui::vec2(1280.0, 800.0))
        .wgpu()
        .build_ui_state(|ui, app: &mut GuiApp| app.ui(ui), app)
}

/// Steps the window (drawing, not rendering) until `done` or `limit`; returns the draw times, ms.
fn step_until(h: &mut Harness<'_, GuiApp>, limit: Duration, done: impl Fn(&GuiApp) -> bool) -> Vec<f64> {
    let t0 = Instant::now();
    let mut times = Vec::new();
    while t0.elapsed() < limit && !done(h.state()) {
        let t = Instant::now();
        h.step();
        times.push(t.elapsed().as_secs_f64() * 1e3);
        std::thread::sleep(Duration::from_millis(16));
    }
    times
}

fn report(name: &str, times: &[f64]) {
    if times.is_empty() {
        return;
    }
    let mut s = times.to_vec();
    s.sort_by(f64::total_cmp);
    let mean = s.iter().sum::<f64>() / s.len() as f64;
    let p99 = s[((s.len() as f64 * 0.99) as usize).min(s.len() - 1)];
    println!("{name}: {} frames, draw mean {mean:.2} ms, p99 {p99:.2} ms", s.len());
}

fn save(h: &mut Harness<'_, GuiApp>, dir: &Path, name: &str) {
    h.remove_cursor();
    h.run_steps(2);
    let t = Instant::now();
    let img = h.render().expect("wgpu render");
    println!("{name}: one render {:.0} ms", t.elapsed().as_secs_f64() * 1e3);
    img.save(dir.join(name)).expect("write the PNG");
    println!("wrote {}", dir.join(name).display());
}

fn discharge_shot(dir: &Path, rung: Rung, out_fraction: f64, name: &str) {
    let mut h = harness(GuiApp::new(resolve_preset("classroom").unwrap(), rung));
    h.run_steps(2);
    if rung == Rung::Fem {
        h.get_by_label("insert in the silo").click();
        h.run_steps(2);
    }
    let times = step_until(&mut h, Duration::from_secs(240), |app| {
        app.model.current_update().is_some_and(|u| {
            u.scene == app.model.scene
                && (u.snapshot.discharged_fraction >= out_fraction || u.snapshot.stage == Stage::Done)
        })
    });
    report(name, &times);
    save(&mut h, dir, name);
}

/// The continuum and the particles side by side on the classroom silo (the "fem | dem" button),
/// drawn once the particles, the slower to fill, have let out `out_fraction` of their mass.
fn compare_shot(dir: &Path, out_fraction: f64, name: &str) {
    let mut h = harness(GuiApp::new(resolve_preset("classroom").unwrap(), Rung::Fem));
    h.run_steps(2);
    h.get_by_label("fem | dem").click();
    h.run_steps(2);
    let times = step_until(&mut h, Duration::from_secs(240), |app| {
        app.model.companion_update().is_some_and(|u| {
            u.scene == app.model.scene
                && (u.snapshot.discharged_fraction >= out_fraction || u.snapshot.stage == Stage::Done)
        })
    });
    report(name, &times);
    save(&mut h, dir, name);
}

fn main() {
    let dir = PathBuf::from(std::env::args().nth(1).unwrap_or_else(|| "screenshots".into()));
    std::fs::create_dir_all(&dir).unwrap();
    let started = Instant::now();
    {
        let mut h = harness(GuiApp::new(resolve_preset("classroom").unwrap(), Rung::Analytic));
        h.run_steps(2);
        println!(
            "first frame with the analytic curves: {:.0} ms after start",
            started.elapsed().as_secs_f64() * 1e3
        );
    }
    let only = std::env::args().nth(2);
    if only.as_deref() == Some("--compare-only") {
        return compare_shot(&dir, 0.3, "gui-compare-classroom.png");
    }
    if only.as_deref() != Some("--whatif-only") {
        discharge_shot(&dir, Rung::Fem, 0.15, "gui-fem-classroom.png");
        discharge_shot(&dir, Rung::Dem, 0.3, "gui-dem-classroom.png");
        compare_shot(&dir, 0.3, "gui-compare-classroom.png");
    }
    let mut h = harness(GuiApp::new(resolve_preset("corn-hopper-insert").unwrap(), Rung::Analytic));
    h.state_mut().tab = Tab::WhatIf;
    {
        let w = &mut h.state_mut().whatif;
        w.rung = Rung::Fem;
        w.from_m = 0.4118;
        w.to_m = 0.9252;
        w.count = 4;
        w.discharge_s = 2.0;
    }
    h.run_steps(2);
    h.get_by_label("run sweep").click();
    step_until(&mut h, Duration::from_secs(600), |app| !app.whatif.running() && !app.whatif.rows.is_empty());
    h.run_steps(3);
    for r in &h.state().whatif.rows {
        let values: Vec<Option<f64>> = siloscope_ui::gui::PANELS.iter().map(|p| (p.value)(r)).collect();
        println!("case {} {:?} {}: {values:?}", r.case.index + 1, r.case.values, r.status.name());
    }
    save(&mut h, &dir, "gui-whatif-corn.png");
}
