//! The window driven as a user would, headless (egui_kittest): the insert slider and a drag of the
//! insert in the silo view move the insert, redraw the insert-aware curve at once and restart the
//! engine's run; the rung and the preset pickers switch; a what-if sweep fills its plots; and one
//! rendered frame (wgpu on a software adapter) shows real content.
#![cfg(feature = "gui")]

use std::time::{Duration, Instant};

use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use siloscope_solvers::scene::resolve_preset;
use siloscope_solvers::snapshot::Rung;
use siloscope_ui::gui::{GuiApp, Transform, pressure_curves};

fn window(preset: &str, rung: Rung) -> Harness<'static, GuiApp> {
    let app = GuiApp::new(resolve_preset(preset).unwrap(), rung);
    let mut h = Harness::builder()
        .with_size(egui::vec2(1280.0, 800.0))
        .build_ui_state(|ui, app: &mut GuiApp| app.ui(ui), app);
    h.run_steps(3);
    h
}

/// The kinematic (insert-aware) curve the pressure plot draws.
fn kinematic(h: &Harness<'_, GuiApp>) -> Vec<[f64; 2]> {
    pressure_curves(&h.state().model).into_iter().find(|c| c.0.starts_with("kinematic")).unwrap().2
}

/// Steps the window until the engine reports a run of a later generation than `after` for the
/// scene shown; returns that generation.
fn wait_for_restart(h: &mut Harness<'_, GuiApp>, after: u64) -> u64 {
    let t0 = Instant::now();
    while t0.elapsed() < Duration::from_secs(10) {
        h.step();
        let app = h.state();
        if let Some(u) = app.model.update.as_ref()
            && u.generation > after
            && u.scene == app.model.scene
        {
            return u.generation;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    panic!("the engine did not restart the run");
}

/// Edinburgh's flat floor (funnel flow: the insert moves the effective transition): switching the
/// insert on and moving the height slider changes the kinematic curve in the same frame, and the
/// engine restarts its run with the moved insert.
#[test]
fn the_height_slider_moves_the_insert_redraws_the_curve_and_restarts_the_run() {
    let mut h = window("edinburgh-flat", Rung::Analytic);
    h.get_by_label("insert in the silo").click();
    h.run_steps(2);
    let z0 = h.state().model.scene.geometry.insert.as_ref().expect("insert on").height_m;
    let g0 = wait_for_restart(&mut h, 0);
    let before = kinematic(&h);
    h.get_by_role_and_label(Role::Slider, "height [m]").set_value_accesskit(z0 + 1.0);
    h.run_steps(2);
    let z1 = h.state().model.scene.geometry.insert.as_ref().unwrap().height_m;
    assert!((z1 - (z0 + 1.0)).abs() < 1e-9, "{z0} → {z1}");
    assert_ne!(kinematic(&h), before, "the insert-aware curve follows the slider at once");
    wait_for_restart(&mut h, g0);
}

/// The silo view's transform once it is the same on three frames in a row: the engine's first
/// updates can still change the panels around it (a status line, the warnings), and a drag
/// aimed with an older transform misses the insert.
fn settled_silo_view(h: &mut Harness<'_, GuiApp>) -> Transform {
    let mut last = h.state().silo.last;
    let mut same = 0;
    let t0 = Instant::now();
    while same < 3 && t0.elapsed() < Duration::from_secs(10) {
        std::thread::sleep(Duration::from_millis(20));
        h.step();
        let now = h.state().silo.last;
        same = if now.is_some() && now == last { same + 1 } else { 0 };
        last = now;
    }
    last.expect("the silo view was drawn")
}

/// Dragging the insert upwards in Edinburgh's silo view raises it, redraws the insert-aware
/// pressure curve in the same frame and restarts the run.
#[test]
fn dragging_the_insert_in_the_silo_restarts_the_run_and_changes_the_plot() {
    let mut h = window("edinburgh-flat", Rung::Analytic);
    h.get_by_label("insert in the silo").click();
    h.run_steps(2);
    let g0 = wait_for_restart(&mut h, 0);
    let ins = h.state().model.scene.geometry.insert.clone().unwrap();
    let before = kinematic(&h);
    // a drag aimed with a transform that changed before the press (a late panel on a loaded
    // machine) misses the insert and moves nothing: aim again, at most three times
    let mut t = settled_silo_view(&mut h);
    let mut z1 = ins.height_m;
    for _ in 0..3 {
        let start = t.to_screen(0.0, ins.height_m + 0.02);
        h.hover_at(start);
        h.step();
        h.drag_at(start);
        h.step();
        for k in 1..=6 {
            h.hover_at(start - egui::vec2(0.0, 10.0 * k as f32));
            h.step();
        }
        h.drop_at(start - egui::vec2(0.0, 60.0));
        h.step();
        z1 = h.state().model.scene.geometry.insert.as_ref().unwrap().height_m;
        if z1 != ins.height_m {
            break;
        }
        t = settled_silo_view(&mut h);
    }
    let expected = ins.height_m + 60.0 / t.scale as f64;
    assert!(
        (z1 - expected).abs() < 0.25 * (expected - ins.height_m),
        "{} → {z1} (expected about {expected})",
        ins.height_m
    );
    assert_ne!(kinematic(&h), before, "the pressure plot's insert-aware curve moved with the drag");
    wait_for_restart(&mut h, g0);
}

/// The rung buttons and the preset picker: the FEM rung starts a run with a mesh, and picking
/// another preset loads its scene and restarts the engine on it.
#[test]
fn the_rung_buttons_and_the_preset_picker_switch_the_run() {
    let mut h = window("classroom", Rung::Analytic);
    let g0 = wait_for_restart(&mut h, 0);
    h.get_by_label("fem").click();
    h.step();
    assert_eq!(h.state().model.rung, Rung::Fem);
    let g1 = wait_for_restart(&mut h, g0);
    assert_eq!(h.state().model.update.as_ref().unwrap().rung, Rung::Fem);
    h.get_by_label("preset").click();
    h.run_steps(2);
    h.get_by_label("edinburgh-flat").click();
    h.run_steps(2);
    assert_eq!(h.state().model.scene.name, "edinburgh-flat");
    wait_for_restart(&mut h, g1);
}

/// Opens the what-if tab, runs its sweep and waits (10 s at most) for its seven rows.
fn run_what_if_sweep(h: &mut Harness<'static, GuiApp>) {
    h.get_by_label("what-if").click();
    h.run_steps(2);
    h.get_by_label("run sweep").click();
    let t0 = Instant::now();
    while h.state().whatif.rows.len() < 7 && t0.elapsed() < Duration::from_secs(10) {
        h.step();
    }
}

/// The what-if tab runs the analytic sweep of the insert height (six heights and the silo
/// without insert) through the sweep library and fills its four plots' points.
#[test]
fn the_what_if_tab_runs_a_sweep_and_fills_its_plots() {
    let mut h = window("corn-hopper-insert", Rung::Analytic);
    run_what_if_sweep(&mut h);
    h.step();
    let w = &h.state().whatif;
    assert_eq!(w.rows.len(), 7, "six heights and the silo without insert");
    assert_eq!(w.points(siloscope_ui::gui::PANELS[0].value).len(), 6);
    let reference = w.rows.iter().find(|r| !r.case.insert).expect("the silo without insert");
    assert!((siloscope_ui::gui::PANELS[0].value)(reference).is_some(), "{reference:?}");
    let heights: Vec<f64> = w.points(siloscope_ui::gui::PANELS[3].value).iter().map(|p| p[0]).collect();
    assert!((heights[0] - w.from_m).abs() < 1e-9 && (heights[5] - w.to_m).abs() < 1e-9, "{heights:?}");
}

/// A reference run of the same scene (`--reference`, here siloscope's analytic run with the
/// insert at 0.6 m, written and read back through its folder) is set into the what-if plots at its
/// insert's height with its own figure — EN 1991-4's transition pressure, which no insert height
/// changes, so the sweep's cases have the same; a run of another scene is not placed.
#[test]
fn the_what_if_tab_places_a_reference_run_at_its_insert_height() {
    let mut h = window("corn-hopper-insert", Rung::Analytic);
    run_what_if_sweep(&mut h);
    let mut scene = resolve_preset("corn-hopper-insert").unwrap();
    scene.geometry.insert.as_mut().unwrap().height_m = 0.6;
    let dir = std::env::temp_dir().join(format!("siloscope-gui-reference-{}", std::process::id()));
    let mut solver = siloscope_solvers::engine::AnalyticSolver::new(&scene);
    siloscope_solvers::solver::Solver::advance(&mut solver, Duration::from_millis(10));
    let snap = siloscope_solvers::solver::Solver::snapshot(&solver);
    siloscope_solvers::engine::write_run_outputs(&dir, &scene, &snap, None).unwrap();
    let run = siloscope_solvers::engine::RunCurves::read(&dir).unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    h.state_mut().model.reference = Some(run.clone());
    h.run_steps(2);
    let state = h.state();
    let r = state.whatif.reference_row(&run, &state.model.scene).expect("a run of the same scene");
    let panel = siloscope_ui::gui::PANELS[0];
    assert_eq!(r.row.case.values.first().map(|v| v.1), Some(0.6));
    let cases = state.whatif.points(panel.value);
    let y = (panel.value)(&r.row).expect("the reference's transition pressure");
    assert!(cases.iter().all(|p| (p[1] - y).abs() < 1e-9), "{y} against {cases:?}");
    let edinburgh = resolve_preset("edinburgh-flat").unwrap();
    assert!(state.whatif.reference_row(&run, &edinburgh).is_none());
}

/// With a reference folder, the top bar's "reload reference" reads it again: a folder whose
/// mass-out curve grew (a LIGGGHTS run imported anew) replaces the curves drawn.
#[test]
fn the_reload_reference_button_reads_the_folder_again() {
    let dir = std::env::temp_dir().join(format!("siloscope-gui-reload-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("summary.json"), r#"{"preset": "classroom", "solver": "liggghts"}"#).unwrap();
    std::fs::write(
        dir.join("wall_pressure.csv"),
        "stage,z_m,p_normal_kpa,p_shear_kpa\nfilling,0.1,1.0,0.2\n",
    )
    .unwrap();
    std::fs::write(dir.join("discharge.csv"), "t_s,mass_out_kg\n0,0\n1,1.5\n2,3.0\n").unwrap();
    let mut h = window("classroom", Rung::Analytic);
    h.state_mut().model.reference_dir = Some(dir.clone());
    h.run_steps(2);
    h.get_by_label("reload reference").click();
    h.run_steps(2);
    let _ = std::fs::remove_dir_all(&dir);
    let r = h.state().model.reference.as_ref().expect("read on the click");
    assert_eq!((r.label(), r.mass_out.len()), ("LIGGGHTS", 3));
}

/// One frame rendered by wgpu (a software adapter in CI): the picture is not blank — the silo
/// view's magenta insert and the plot lines are there.
#[test]
fn a_rendered_frame_shows_the_silo_and_the_plots() {
    let app = GuiApp::new(resolve_preset("corn-hopper-insert").unwrap(), Rung::Analytic);
    let mut h = Harness::builder()
        .with_size(egui::vec2(1280.0, 800.0))
        .wgpu()
        .build_ui_state(|ui, app: &mut GuiApp| app.ui(ui), app);
    h.run_steps(4);
    let img = h.render().expect("a wgpu render");
    let px = |c: [u8; 3]| {
        img.pixels().filter(|p| (0..3).all(|k| (i32::from(p[k]) - i32::from(c[k])).abs() < 40)).count()
    };
    let insert = px([200, 60, 200]);
    assert!(insert > 200, "{insert} insert-coloured pixels");
    let distinct: std::collections::HashSet<[u8; 3]> = img.pixels().map(|p| [p[0], p[1], p[2]]).collect();
    assert!(distinct.len() > 50, "only {} colours: a blank frame?", distinct.len());
    if let Ok(dir) = std::env::var("SILOSCOPE_SCREENSHOT_DIR") {
        img.save(std::path::Path::new(&dir).join("gui-test-frame.png")).unwrap();
    }
}

/// A reference run (`--reference`, here an imported LIGGGHTS run) adds its filling and discharge
/// profiles to the pressure plot, in kPa against m as the live curves, under LIGGGHTS' name.
#[test]
fn a_reference_run_adds_its_profiles_to_the_pressure_plot() {
    use siloscope_solvers::engine::RunCurves;
    use siloscope_solvers::snapshot::{WallProfile, WallSample};
    let mut h = window("classroom", Rung::Analytic);
    let profile = |p: f64| WallProfile {
        samples: vec![WallSample { z_m: 0.2, p_normal_pa: p, p_shear_pa: 0.0, slip_m_s: 0.0 }],
    };
    h.state_mut().model.reference = Some(RunCurves {
        solver: "liggghts".into(),
        filling: profile(1500.0),
        discharge: profile(2500.0),
        mass_out: vec![(0.0, 0.0), (1.0, 1.2)],
        ..RunCurves::default()
    });
    h.run_steps(2);
    let curves = pressure_curves(&h.state().model);
    let find = |n: &str| curves.iter().find(|c| c.0 == n).map(|c| c.2.clone());
    assert_eq!(find("LIGGGHTS filling"), Some(vec![[1.5, 0.2]]));
    assert_eq!(find("LIGGGHTS discharge (average)"), Some(vec![[2.5, 0.2]]));
}

/// The terminal's what-if keys in the window: `w` switches to the what-if tab and back, `W` runs
/// its sweep there (the analytic rung: every case in at once, six heights and the silo without
/// the insert).
#[test]
fn the_w_keys_open_the_what_if_tab_and_run_its_sweep() {
    let mut h = window("corn-hopper-insert", Rung::Analytic);
    h.key_press(egui::Key::W);
    h.run_steps(2);
    assert_eq!(h.state().tab, siloscope_ui::gui::Tab::WhatIf);
    h.key_press(egui::Key::W);
    h.run_steps(2);
    assert_eq!(h.state().tab, siloscope_ui::gui::Tab::Live);
    h.key_press_modifiers(egui::Modifiers::SHIFT, egui::Key::W);
    let t0 = Instant::now();
    while h.state().whatif.rows.len() < 7 && t0.elapsed() < Duration::from_secs(10) {
        h.step();
    }
    assert_eq!(h.state().tab, siloscope_ui::gui::Tab::WhatIf);
    assert_eq!(h.state().whatif.rows.len(), 7, "six heights and the silo without the insert");
}

/// The window redrew thousands of particle quads every frame, which a software renderer sets up
/// triangle by triangle (50 ms a frame): the material is rasterised into one texture when a new
/// snapshot arrives, and frames without one draw that texture again.
#[test]
fn the_material_is_rasterised_once_per_snapshot_not_once_per_frame() {
    let mut h = window("classroom", Rung::Fem);
    let t0 = Instant::now();
    while h.state().silo.material.rasterised == 0 {
        assert!(t0.elapsed() < Duration::from_secs(10), "no material drawn in 10 s");
        h.step();
        std::thread::sleep(Duration::from_millis(5));
    }
    h.state_mut().model.toggle_pause();
    // let the pause reach the engine and its last update the window
    for _ in 0..20 {
        h.step();
        std::thread::sleep(Duration::from_millis(20));
    }
    let before = h.state().silo.material.rasterised;
    h.run_steps(10);
    assert_eq!(h.state().silo.material.rasterised, before, "frames without a new snapshot rasterised again");
}

/// The egui event a key of the key table arrives as.
fn egui_event(k: siloscope_ui::keymap::Key) -> egui::Event {
    use siloscope_ui::keymap::Key;
    let key = match k {
        Key::Up => egui::Key::ArrowUp,
        Key::Down => egui::Key::ArrowDown,
        Key::Left => egui::Key::ArrowLeft,
        Key::Right => egui::Key::ArrowRight,
        Key::PageUp => egui::Key::PageUp,
        Key::PageDown => egui::Key::PageDown,
        Key::Tab => egui::Key::Tab,
        Key::Esc => egui::Key::Escape,
        Key::F(n) => egui::Key::from_name(&format!("F{n}")).unwrap(),
        Key::Char(' ') => egui::Key::Space,
        Key::Char('+') => egui::Key::Plus,
        Key::Char('-') => egui::Key::Minus,
        Key::Char('?') => egui::Key::Questionmark,
        Key::Char('[') => egui::Key::OpenBracket,
        Key::Char(']') => egui::Key::CloseBracket,
        Key::Char('{') => egui::Key::OpenCurlyBracket,
        Key::Char('}') => egui::Key::CloseCurlyBracket,
        Key::Char(',') => egui::Key::Comma,
        Key::Char('.') => egui::Key::Period,
        Key::Char(';') => egui::Key::Semicolon,
        Key::Char(':') => egui::Key::Colon,
        Key::Char('\'') => egui::Key::Quote,
        Key::Char('"') => egui::Key::Quote,
        Key::Char(c) => egui::Key::from_name(&c.to_ascii_uppercase().to_string()).unwrap(),
    };
    let shift = matches!(k, Key::Char(c) if c.is_ascii_uppercase() || c == '"');
    egui::Event::Key {
        key,
        physical_key: None,
        pressed: true,
        repeat: false,
        modifiers: if shift { egui::Modifiers::SHIFT } else { egui::Modifiers::NONE },
    }
}

/// Every key of the table both front ends read (`keymap::KEYMAP`) reaches the window as itself
/// (the window lacked a/f/d, PgUp/PgDn, +/− and F5); and in the window `d` picks the DEM rung and
/// PgUp moves the insert five steps, as in the terminal.
#[test]
fn every_key_of_the_table_reaches_the_window() {
    for b in siloscope_ui::keymap::KEYMAP {
        for &k in b.keys {
            assert_eq!(siloscope_ui::gui::key_of(&egui_event(k)).map(|(k, _)| k), Some(k));
        }
    }
    let mut h = window("edinburgh-flat", Rung::Analytic);
    h.state_mut().model.toggle_insert();
    h.run_steps(2);
    let z0 = h.state().model.scene.geometry.insert.as_ref().unwrap().height_m;
    let step = h.state().model.height_step();
    h.event(egui_event(siloscope_ui::keymap::Key::PageUp));
    h.event(egui_event(siloscope_ui::keymap::Key::Char('d')));
    h.run_steps(2);
    let z1 = h.state().model.scene.geometry.insert.as_ref().unwrap().height_m;
    assert!((z1 - z0 - 5.0 * step).abs() < 1e-9, "{z0} → {z1}, step {step}");
    assert_eq!(h.state().model.rung, Rung::Dem);
}

/// The silo's own values are edited as the insert is (`scene::silo_edit`): `]` widens the
/// outlet by a step, the Beverloo rate the curves carry grows as Beverloo's (D − k d)^2.5 says,
/// and the engine restarts on the edited scene; the outlet slider shows the new value's range.
#[test]
fn a_wider_outlet_moves_the_beverloo_line_and_restarts_the_run() {
    use siloscope_solvers::scene::silo_edit::{self, SiloValue};
    let mut h = window("classroom", Rung::Fem);
    let generation = wait_for_restart(&mut h, 0);
    let (d0, w0) = (h.state().model.scene.geometry.outlet_diameter(), h.state().model.curves.beverloo_kg_s);
    let step = silo_edit::step(&h.state().model.scene, SiloValue::OutletDiameter).unwrap();
    h.event(egui_event(siloscope_ui::keymap::Key::Char(']')));
    h.run_steps(2);
    let (d1, w1) = (h.state().model.scene.geometry.outlet_diameter(), h.state().model.curves.beverloo_kg_s);
    assert!((d1 - d0 - step).abs() < 1e-12, "{d0} → {d1}, step {step}");
    let k_d = 1.5 * h.state().model.scene.bulk.grain_diameter_m;
    let expected = ((d1 - k_d) / (d0 - k_d)).powf(2.5);
    assert!((w1 / w0 / expected - 1.0).abs() < 1e-9, "{w0} → {w1}, Beverloo's ratio {expected}");
    wait_for_restart(&mut h, generation);
    assert!(h.query_all_by_label_contains("outlet [m]").next().is_some(), "no outlet slider");
}

/// The "fem | dem" button runs the continuum and the particles side by side on the scene shown,
/// two engines: the pressure plot draws both runs' profiles (named by rung) beside the theory,
/// the status bar both runs, and an outlet edit restarts both on the edited scene.
#[test]
fn the_side_by_side_button_draws_both_runs_and_an_edit_restarts_both() {
    let mut h = window("classroom", Rung::Fem);
    h.get_by_label("fem | dem").click();
    h.run_steps(2);
    assert_eq!(h.state().model.companion.as_ref().map(|c| c.rung), Some(Rung::Dem));
    let both_drawn = |h: &Harness<'_, GuiApp>| {
        let names: Vec<&str> = pressure_curves(&h.state().model).iter().map(|c| c.0).collect();
        names.iter().any(|n| n.starts_with("FEM")) && names.iter().any(|n| n.starts_with("DEM"))
    };
    let t0 = Instant::now();
    while !both_drawn(&h) && t0.elapsed() < Duration::from_secs(60) {
        h.step();
        std::thread::sleep(Duration::from_millis(5));
    }
    assert!(
        both_drawn(&h),
        "{:?}",
        pressure_curves(&h.state().model).iter().map(|c| c.0).collect::<Vec<_>>()
    );
    assert!(h.query_all_by_label_contains("beside it · dem").next().is_some(), "no second status row");
    let generation = |h: &Harness<'_, GuiApp>| h.state().model.companion_update().map(|u| u.generation);
    let g_dem = generation(&h);
    h.event(egui_event(siloscope_ui::keymap::Key::Char(']')));
    h.run_steps(2);
    let t0 = Instant::now();
    while t0.elapsed() < Duration::from_secs(60) {
        h.step();
        let m = &h.state().model;
        if generation(&h) > g_dem && m.companion_update().is_some_and(|u| u.scene == m.scene) {
            break;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    let m = &h.state().model;
    assert!(generation(&h) > g_dem, "the DEM did not restart");
    assert_eq!(m.companion_update().unwrap().scene, m.scene);
    wait_for_restart(&mut h, 0);
}

/// The silo's own controls in the window: the outlet slider sets the outlet (Beverloo's rate
/// follows as (D − 1.5 d)^2.5 in the same frame), the "flat floor" box takes the hopper away
/// (Beverloo loses the Rose–Tanaka factor (tan 30° tan 45°)^−0.35) and brings it back, and each
/// restarts the run on the edited scene.
#[test]
fn the_outlet_slider_and_the_flat_floor_box_edit_the_silo_and_restart_the_run() {
    let mut h = window("classroom", Rung::Fem);
    let g0 = wait_for_restart(&mut h, 0);
    let (d0, w0) = (h.state().model.scene.geometry.outlet_diameter(), h.state().model.curves.beverloo_kg_s);
    h.get_by_role_and_label(Role::Slider, "outlet [m]").set_value_accesskit(0.09);
    h.run_steps(2);
    let m = &h.state().model;
    let d1 = m.scene.geometry.outlet_diameter();
    assert!((d1 - 0.09).abs() < 1e-9, "{d0} → {d1}");
    let k_d = 1.5 * m.scene.bulk.grain_diameter_m;
    let ratio = ((d1 - k_d) / (d0 - k_d)).powf(2.5);
    assert!((m.curves.beverloo_kg_s / w0 / ratio - 1.0).abs() < 1e-9);
    let g1 = wait_for_restart(&mut h, g0);
    let w1 = h.state().model.curves.beverloo_kg_s;
    h.get_by_role_and_label(Role::CheckBox, "flat floor").click();
    h.run_steps(2);
    let m = &h.state().model;
    assert_eq!(m.scene.geometry.hopper_half_angle(), None);
    let rose_tanaka = (30f64.to_radians().tan() * 45f64.to_radians().tan()).powf(-0.35);
    assert!((m.curves.beverloo_kg_s * rose_tanaka / w1 - 1.0).abs() < 1e-9);
    wait_for_restart(&mut h, g1);
    h.get_by_role_and_label(Role::CheckBox, "flat floor").click();
    h.run_steps(2);
    assert_eq!(h.state().model.scene.geometry.hopper_half_angle(), Some(30.0), "the hopper comes back");
}
