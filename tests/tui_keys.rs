//! Key events drive the UI: moving the insert redraws the analytic (insert-aware) curve at once and
//! restarts the engine's run; the rung switch and quit keys do what the help says.

use std::time::Duration;

use siloscope_solvers::scene::resolve_preset;
use siloscope_solvers::snapshot::Rung;
use siloscope_ui::ratatui::buffer::Buffer;
use siloscope_ui::ratatui::crossterm::event::{Event, KeyCode, KeyEvent, KeyModifiers};
use siloscope_ui::ratatui::layout::Rect;
use siloscope_ui::tui::{Action, App, Areas, handle, render_app};

fn key(code: KeyCode) -> Event {
    Event::Key(KeyEvent::new(code, KeyModifiers::NONE))
}

fn region_text(buf: &Buffer, r: Rect) -> String {
    let mut s = String::new();
    for y in r.y..r.y + r.height {
        for x in r.x..r.x + r.width {
            s.push_str(buf[(x, y)].symbol());
        }
        s.push('\n');
    }
    s
}

fn app() -> App {
    app_on("classroom")
}

fn app_on(preset: &str) -> App {
    let mut app = App::new(resolve_preset(preset).unwrap(), Rung::Analytic);
    assert!(app.model.wait_for_engine(Duration::from_secs(5)));
    app
}

#[test]
fn insert_up_and_down_change_the_drawn_analytic_curve() {
    // The flat-bottomed Edinburgh silo: funnel flow, so the insert moves the effective transition
    // (in the classroom hopper the kinematic channel fills the hopper whatever the insert does).
    let mut app = app_on("edinburgh-flat");
    let areas = Areas::of(Rect::new(0, 0, 120, 40));
    assert_eq!(handle(&mut app, key(KeyCode::Char('i'))), Action::Redraw);
    let z0 = app.model.scene.geometry.insert.as_ref().expect("insert on").height_m;
    let curve0 = app.model.curves.kinematic.clone();
    let flow0 = app.model.curves.flow_channel.clone();
    let chart0 = region_text(&render_app(&app, 120, 40), areas.pressure);
    let silo0 = region_text(&render_app(&app, 120, 40), areas.silo);

    for _ in 0..4 {
        handle(&mut app, key(KeyCode::Up));
    }
    let z1 = app.model.scene.geometry.insert.as_ref().unwrap().height_m;
    assert!(z1 > z0, "Up raises the insert ({z0} → {z1})");
    assert_ne!(app.model.curves.kinematic, curve0, "the insert-aware discharge curve follows the insert");
    assert_ne!(app.model.curves.flow_channel, flow0, "so does the flow channel");
    let buf = render_app(&app, 120, 40);
    assert_ne!(region_text(&buf, areas.pressure), chart0, "the drawn pressure chart changed at once");
    assert_ne!(region_text(&buf, areas.silo), silo0, "the drawn silo changed at once");

    for _ in 0..4 {
        handle(&mut app, key(KeyCode::Down));
    }
    let z2 = app.model.scene.geometry.insert.as_ref().unwrap().height_m;
    assert!((z2 - z0).abs() < 1e-9, "Down brings it back ({z0} vs {z2})");
    assert_eq!(app.model.curves.kinematic, curve0);
    assert_eq!(region_text(&render_app(&app, 120, 40), areas.pressure), chart0);

    // The engine restarted with the same insert.
    assert!(app.model.wait_for_engine(Duration::from_secs(5)), "the engine caught up");
    let u = app.model.current_update().unwrap();
    assert_eq!(u.scene.geometry.insert, app.model.scene.geometry.insert);
}

#[test]
fn insert_wider_and_narrower_and_clamped() {
    let mut app = app();
    handle(&mut app, key(KeyCode::Char('i')));
    let d0 = app.model.scene.geometry.insert.as_ref().unwrap().diameter_m;
    handle(&mut app, key(KeyCode::Right));
    let d1 = app.model.scene.geometry.insert.as_ref().unwrap().diameter_m;
    assert!(d1 > d0);
    for _ in 0..200 {
        handle(&mut app, key(KeyCode::Up));
        handle(&mut app, key(KeyCode::Right));
    }
    assert!(
        siloscope_solvers::scene::validate_scene(&app.model.scene).is_ok(),
        "clamped moves keep the scene valid"
    );
    for _ in 0..400 {
        handle(&mut app, key(KeyCode::Down));
        handle(&mut app, key(KeyCode::Left));
    }
    assert!(siloscope_solvers::scene::validate_scene(&app.model.scene).is_ok());
}

#[test]
fn rung_switch_shows_why_fem_is_not_there_and_back() {
    let mut app = app();
    handle(&mut app, key(KeyCode::Char('r')));
    assert_eq!(app.model.rung, Rung::Fem);
    assert!(app.model.wait_for_engine(Duration::from_secs(5)));
    let u = app.model.current_update().unwrap();
    if let Some(e) = &u.error {
        let text = siloscope_ui::tui::buffer_text(&render_app(&app, 120, 40));
        assert!(text.contains(e.as_str()), "the status bar shows {e:?}");
    }
    handle(&mut app, key(KeyCode::Char('1')));
    assert_eq!(app.model.rung, Rung::Analytic);
}

#[test]
fn quit_keys() {
    let mut app = app();
    assert_eq!(handle(&mut app, key(KeyCode::Char('q'))), Action::Quit);
    assert_eq!(handle(&mut app, key(KeyCode::Esc)), Action::Quit);
    let ctrl_c = Event::Key(KeyEvent::new(KeyCode::Char('c'), KeyModifiers::CONTROL));
    assert_eq!(handle(&mut app, ctrl_c), Action::Quit);
    let took = app.shutdown().unwrap();
    assert!(took < Duration::from_millis(200), "{took:?}");
}

#[test]
fn mouse_drags_the_height_slider_and_preset_picker_loads_a_preset() {
    use siloscope_ui::ratatui::crossterm::event::{MouseButton, MouseEvent, MouseEventKind};
    let mut app = app();
    handle(&mut app, Event::Resize(120, 40));
    handle(&mut app, key(KeyCode::Char('i')));
    let areas = Areas::of(Rect::new(0, 0, 120, 40));
    let click = |col: u16| {
        Event::Mouse(MouseEvent {
            kind: MouseEventKind::Down(MouseButton::Left),
            column: col,
            row: areas.height_slider.y,
            modifiers: KeyModifiers::NONE,
        })
    };
    let right_end = areas.height_slider.x + areas.height_slider.width - 10;
    handle(&mut app, click(right_end));
    let high = app.model.scene.geometry.insert.as_ref().unwrap().height_m;
    handle(&mut app, click(areas.height_slider.x + 10));
    let low = app.model.scene.geometry.insert.as_ref().unwrap().height_m;
    assert!(high > low, "clicking the right end of the slider puts the insert higher ({high} vs {low})");

    handle(&mut app, key(KeyCode::Char('p')));
    handle(&mut app, key(KeyCode::Down));
    handle(&mut app, key(KeyCode::Enter));
    let second = siloscope_solvers::scene::preset_names()[1];
    assert_eq!(app.model.scene.name, second);
    assert!(app.model.wait_for_engine(Duration::from_secs(5)), "the engine runs the new preset");
    assert_eq!(app.model.current_update().unwrap().scene.name, second);
}

/// `o` reads the reference folder again: a folder whose mass-out curve grew since the start
/// (a LIGGGHTS run imported anew) shows the longer curve; a folder that has become unreadable
/// keeps the curve already read and says why; without `--reference` the key says there is none.
#[test]
fn the_o_key_reads_the_reference_folder_again() {
    let dir = std::env::temp_dir().join(format!("siloscope-tui-reload-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let write = |points: usize| {
        std::fs::write(
            dir.join("summary.json"),
            r#"{"preset": "classroom", "solver": "liggghts", "levels": []}"#,
        )
        .unwrap();
        std::fs::write(
            dir.join("wall_pressure.csv"),
            "stage,z_m,p_normal_kpa,p_shear_kpa\nfilling,0.1,1.0,0.2\n",
        )
        .unwrap();
        let rows: String = (0..points).map(|i| format!("{}.0,{}.0\n", i, i)).collect();
        std::fs::write(dir.join("discharge.csv"), format!("t_s,mass_out_kg\n{rows}")).unwrap();
    };
    let mut app = app();
    assert_eq!(handle(&mut app, key(KeyCode::Char('o'))), Action::Redraw);
    assert!(app.model.note.as_deref().unwrap().contains("no reference folder"), "{:?}", app.model.note);
    write(3);
    app.model.reference_dir = Some(dir.clone());
    app.model.reload_reference();
    assert_eq!(app.model.reference.as_ref().map(|r| r.mass_out.len()), Some(3));
    write(7);
    handle(&mut app, key(KeyCode::Char('o')));
    assert_eq!(app.model.reference.as_ref().map(|r| r.mass_out.len()), Some(7));
    assert!(
        app.model.note.as_deref().unwrap().contains("LIGGGHTS, 7 mass-out points"),
        "{:?}",
        app.model.note
    );
    std::fs::write(dir.join("discharge.csv"), "t_s,mass_out_kg\n1,x\n").unwrap();
    handle(&mut app, key(KeyCode::Char('o')));
    assert_eq!(app.model.reference.as_ref().map(|r| r.mass_out.len()), Some(7), "the old curve stays");
    assert!(app.model.note.as_deref().unwrap().contains("line 2"), "{:?}", app.model.note);
    let _ = std::fs::remove_dir_all(&dir);
}

/// Waits until the what-if sweep has every case in.
fn sweep_done(app: &mut App) {
    let t0 = std::time::Instant::now();
    loop {
        app.poll_engine();
        let s = app.whatif.sweep.as_ref().expect("the w key made a sweep");
        if !s.running() && s.rows.len() == s.total {
            return;
        }
        assert!(t0.elapsed() < Duration::from_secs(30), "{} of {} cases", s.rows.len(), s.total);
        std::thread::sleep(Duration::from_millis(10));
    }
}

/// `w` sweeps the insert's height on the rung shown into a table over the charts: on the analytic
/// rung every case comes back at once, and each row shows the figures that the sweep library's
/// own `run_sweep` computes for that height, at the table's decimals; the silo without the insert
/// has its row. Moving the insert up keeps the sweep current (it varies the height), widening it
/// marks the table for re-running, `W` re-runs it, a case that ended early is named under the
/// table, and `w` hides the table.
#[test]
fn the_w_key_sweeps_the_insert_height_into_a_table_of_the_librarys_figures() {
    use siloscope_solvers::solver::RunOptions;
    use siloscope_solvers::sweep::{Parameter, SweepSpec, Vary, run_sweep};
    use siloscope_ui::whatif::PANELS;

    let mut app = app_on("corn-hopper-insert");
    handle(&mut app, key(KeyCode::Char('w')));
    assert!(app.whatif.shown);
    sweep_done(&mut app);
    let s = app.whatif.sweep.as_ref().unwrap();
    assert_eq!(s.total, s.count + 1, "the heights and the silo without the insert");
    let text = siloscope_ui::tui::buffer_text(&render_app(&app, 140, 40));
    assert!(text.contains(&format!("{}/{} cases done", s.total, s.total)), "{text}");
    assert!(text.contains("no insert"), "{text}");
    let spec = SweepSpec {
        scene: app.model.scene.clone(),
        rung: Rung::Analytic,
        run: RunOptions {
            until_fraction: 1.0,
            discharge_time_s: Some(s.discharge_s),
            ..RunOptions::default()
        },
        vary: vec![Vary { parameter: Parameter::InsertHeight, from: s.from_m, to: s.to_m, count: s.count }],
        no_insert_case: true,
        jobs: 1,
    };
    let stop = std::sync::atomic::AtomicBool::new(false);
    let report = run_sweep(&spec, None, &stop, &|_| ()).unwrap();
    let mut checked = 0;
    for row in report.rows.iter().filter(|r| r.case.insert) {
        let line = text
            .lines()
            .find(|l| l.contains(&format!("│{:.3} ", row.case.values[0].1)))
            .unwrap_or_else(|| panic!("no row at {:?}:\n{text}", row.case.values));
        for p in PANELS {
            if let Some(v) = (p.value)(row) {
                assert!(line.contains(&format!("{v:.prec$}", prec = p.decimals)), "{}: {line}", p.title);
                checked += 1;
            }
        }
    }
    assert!(checked >= 2 * s.count, "{checked} figures compared");

    handle(&mut app, key(KeyCode::Char('k')));
    assert!(
        !app.whatif.stale(&app.model.scene, app.model.rung),
        "moving the insert's height keeps the sweep"
    );
    handle(&mut app, key(KeyCode::Char('l')));
    assert!(app.whatif.stale(&app.model.scene, app.model.rung), "a wider insert is another scene");
    assert!(siloscope_ui::tui::buffer_text(&render_app(&app, 140, 40)).contains("W runs it again"));
    handle(&mut app, key(KeyCode::Char('W')));
    sweep_done(&mut app);
    assert!(!app.whatif.stale(&app.model.scene, app.model.rung));
    // a case that ended before its bound is named under the table with its height
    let s = app.whatif.sweep.as_mut().unwrap();
    s.rows[2].end_reason = Some(siloscope_solvers::snapshot::EndReason::ModelLimit);
    let at = format!("{:.3}", s.rows[2].case.values[0].1);
    let text = siloscope_ui::tui::buffer_text(&render_app(&app, 140, 40));
    assert!(text.contains(&format!("ended early: model-limit at {at} ")), "{text}");
    handle(&mut app, key(KeyCode::Char('w')));
    assert!(!app.whatif.shown);
}

/// The `--reference` run stands in the what-if table at its own insert's height: the LIGGGHTS run
/// of the classroom silo with its cone at 0.085 m (kept in the repository) is the row `▲ 0.085`
/// with the rate of its `summary.json`, 1.700 kg/s, under the analytic rung's cases.
#[test]
fn the_what_if_table_shows_the_reference_run_at_its_insert_height() {
    use siloscope_solvers::engine::RunCurves;
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tools/liggghts/results/imported");
    let scene = siloscope_solvers::scene::load_scene(&root.join("classroom-insert.toml")).unwrap();
    let mut app = App::new(scene, Rung::Analytic);
    let run = RunCurves::read(&root.join("classroom-insert-np1")).unwrap();
    let rate = run.figures.discharge_rate_kg_s.unwrap();
    app.model.reference = Some(run);
    handle(&mut app, key(KeyCode::Char('w')));
    sweep_done(&mut app);
    let text = siloscope_ui::tui::buffer_text(&render_app(&app, 120, 40));
    assert!(text.contains("▲ LIGGGHTS"), "{text}");
    let line = text.lines().find(|l| l.contains("│▲ 0.085")).unwrap_or_else(|| panic!("{text}"));
    assert!(line.contains(&format!("{rate:.3}")) && format!("{rate:.3}") == "1.700", "{line}");
}

/// The crossterm event a key of the key table arrives as (letters as typed, Shift with capitals).
fn crossterm_event(k: siloscope_ui::keymap::Key) -> KeyEvent {
    use siloscope_ui::keymap::Key;
    let code = match k {
        Key::Char(c) => KeyCode::Char(c),
        Key::Up => KeyCode::Up,
        Key::Down => KeyCode::Down,
        Key::Left => KeyCode::Left,
        Key::Right => KeyCode::Right,
        Key::PageUp => KeyCode::PageUp,
        Key::PageDown => KeyCode::PageDown,
        Key::Tab => KeyCode::Tab,
        Key::Esc => KeyCode::Esc,
        Key::F(n) => KeyCode::F(n),
    };
    let shift = matches!(k, Key::Char(c) if c.is_ascii_uppercase());
    KeyEvent::new(code, if shift { KeyModifiers::SHIFT } else { KeyModifiers::NONE })
}

/// The terminal and the window answered different keys (the window lacked a/f/d, PgUp/PgDn, +/−
/// and F5): both now read one table (`keymap::KEYMAP`). Every key of it reaches the terminal as
/// itself, and does something there: the model's intents change the scene, the rung or the
/// engine's state, the rest open an overlay, the what-if view, or quit.
#[test]
fn every_key_of_the_table_reaches_the_terminal() {
    use siloscope_ui::keymap::{Intent, KEYMAP, intent};
    for b in KEYMAP {
        for &k in b.keys {
            let ev = crossterm_event(k);
            let (back, shift) = siloscope_ui::tui::key_of(&ev).expect("a key of the table");
            assert_eq!(back, k);
            assert_eq!(
                intent(back, shift).map(|i| std::mem::discriminant(&i)),
                Some(std::mem::discriminant(&b.intent))
            );
            let mut a = app();
            let action = handle(&mut a, Event::Key(ev));
            match b.intent {
                Intent::Quit => assert_eq!(action, Action::Quit, "{k:?}"),
                _ => assert_eq!(action, Action::Redraw, "{k:?}"),
            }
        }
    }
}

/// `c` runs the FEM and the DEM side by side on the classroom scene, each on an engine of its own:
/// both report runs of the scene shown; an insert switched on restarts both on the edited scene
/// (later generations, the same scene); picking the DEM swaps the two; `c` again stops the second
/// engine. Real solvers: both rungs build and run.
#[test]
fn c_runs_the_fem_and_the_dem_side_by_side_and_an_edit_restarts_both() {
    let mut app = App::new(resolve_preset("classroom").unwrap(), Rung::Fem);
    handle(&mut app, key(KeyCode::Char('c')));
    assert_eq!(app.model.companion.as_ref().map(|c| c.rung), Some(Rung::Dem));
    assert!(app.model.wait_for_engine(Duration::from_secs(60)), "both engines report a run");
    let generations = |app: &App| {
        (app.model.current_update().map(|u| u.generation), app.model.companion_update().map(|u| u.generation))
    };
    let (g_fem, g_dem) = generations(&app);
    assert!(g_fem.is_some() && g_dem.is_some());
    assert_eq!(app.model.companion_update().unwrap().scene, app.model.scene);

    handle(&mut app, key(KeyCode::Char('i')));
    assert!(app.model.scene.geometry.insert.is_some());
    assert!(app.model.wait_for_engine(Duration::from_secs(60)), "both restart on the edited scene");
    let (g_fem2, g_dem2) = generations(&app);
    assert!(g_fem2 > g_fem && g_dem2 > g_dem, "{g_fem:?} → {g_fem2:?}, {g_dem:?} → {g_dem2:?}");
    for u in [app.model.current_update().unwrap(), app.model.companion_update().unwrap()] {
        assert_eq!(u.scene, app.model.scene, "{} runs another scene", u.rung.name());
    }
    let text = siloscope_ui::tui::buffer_text(&render_app(&app, 140, 40));
    assert!(text.contains("fem ◂") && text.contains("▸ dem"), "{text}");

    handle(&mut app, key(KeyCode::Char('d')));
    assert_eq!(app.model.rung, Rung::Dem);
    assert_eq!(app.model.companion.as_ref().map(|c| c.rung), Some(Rung::Fem), "the two swap");
    handle(&mut app, key(KeyCode::Char('c')));
    assert!(app.model.companion.is_none());
    let text = siloscope_ui::tui::buffer_text(&render_app(&app, 140, 40));
    assert!(!text.contains("▸ dem"), "{text}");
}

/// `b` gives the classroom hopper a flat floor and back, `m` the next bulk solid: the analytic
/// curves follow in the same frame and the engine restarts on the edited scene. Against the
/// closed forms: a flat floor takes away the Rose–Tanaka hopper factor (tan 30° tan 45°)^−0.35 of
/// Beverloo's rate; sand (Wang, Lu & Ooi 2015: γ 14.2 kN/m³, d 0.5 mm) scales it by the density
/// and by (D − 1.5 d)^2.5.
#[test]
fn b_gives_a_flat_floor_and_m_the_next_bulk_solid() {
    let mut app = app();
    let base = app.model.scene.clone();
    let w0 = app.model.curves.beverloo_kg_s;
    handle(&mut app, key(KeyCode::Char('b')));
    assert_eq!(app.model.scene.geometry.hopper_half_angle(), None, "a flat floor");
    assert_eq!(app.model.scene.geometry.transition_z(), 0.0);
    let hopper_factor = (30f64.to_radians().tan() * 45f64.to_radians().tan()).powf(-0.35);
    let w1 = app.model.curves.beverloo_kg_s;
    assert!((w1 * hopper_factor / w0 - 1.0).abs() < 1e-9, "{w0} → {w1}");
    assert!(app.model.wait_for_engine(Duration::from_secs(10)), "the engine runs the flat floor");
    handle(&mut app, key(KeyCode::Char('b')));
    assert_eq!(app.model.scene, base, "the hopper and its levels come back");

    handle(&mut app, key(KeyCode::Char('m')));
    let s = &app.model.scene;
    assert_eq!(s.bulk.unit_weight(), 14200.0, "sand, first in the list");
    let (g, d0, d1) = (9.81, base.bulk.grain_diameter_m, s.bulk.grain_diameter_m);
    let rho = |w: f64| w / g;
    let d = s.geometry.outlet_diameter();
    let expected = rho(s.bulk.unit_weight()) / rho(base.bulk.unit_weight())
        * ((d - 1.5 * d1) / (d - 1.5 * d0)).powf(2.5);
    let w2 = app.model.curves.beverloo_kg_s;
    assert!((w2 / w0 / expected - 1.0).abs() < 1e-9, "{w0} → {w2}, the closed form's ratio {expected}");
    assert!(app.model.wait_for_engine(Duration::from_secs(10)), "the engine runs the sand");
    handle(&mut app, key(KeyCode::Char('m')));
    assert_eq!(app.model.scene.bulk.grain_diameter_m, 0.00325, "then wheat (Houhamdi et al. 2021)");
}
