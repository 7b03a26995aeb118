//! Snapshot tests of the terminal UI on the analytic rung (deterministic: no wall-clock figures are
//! drawn there): the layout at 80×24 and 120×40, the help overlay, the too-small message, and the
//! preset picker. Accept new snapshots with `INSTA_UPDATE=always cargo test --test tui_snapshots`.

use std::time::Duration;

use siloscope_solvers::scene::resolve_preset;
use siloscope_solvers::snapshot::Rung;
use siloscope_ui::ratatui::crossterm::event::{Event, KeyCode, KeyEvent, KeyModifiers};
use siloscope_ui::tui::{App, Overlay, buffer_text, handle, render_app};

fn classroom_app() -> App {
    let mut app = App::new(resolve_preset("classroom").unwrap(), Rung::Analytic);
    assert!(app.wait_for_engine(Duration::from_secs(5)), "the analytic engine answers");
    app
}

fn key(code: KeyCode) -> Event {
    Event::Key(KeyEvent::new(code, KeyModifiers::NONE))
}

#[test]
fn layout_80x24_analytic() {
    let app = classroom_app();
    insta::assert_snapshot!("layout_80x24", buffer_text(&render_app(&app, 80, 24)));
}

#[test]
fn layout_120x40_analytic() {
    let app = classroom_app();
    insta::assert_snapshot!("layout_120x40", buffer_text(&render_app(&app, 120, 40)));
}

#[test]
fn layout_120x40_with_insert() {
    let mut app = classroom_app();
    handle(&mut app, key(KeyCode::Char('i')));
    assert!(app.scene.geometry.insert.is_some());
    assert!(app.wait_for_engine(Duration::from_secs(5)));
    insta::assert_snapshot!("layout_120x40_insert", buffer_text(&render_app(&app, 120, 40)));
}

#[test]
fn help_overlay() {
    let mut app = classroom_app();
    handle(&mut app, key(KeyCode::Char('?')));
    assert_eq!(app.overlay, Overlay::Help);
    insta::assert_snapshot!("help_80x24", buffer_text(&render_app(&app, 80, 24)));
    handle(&mut app, key(KeyCode::Char('x')));
    assert_eq!(app.overlay, Overlay::None, "any key closes the help");
}

#[test]
fn too_small_says_enlarge() {
    let app = classroom_app();
    let text = buffer_text(&render_app(&app, 60, 20));
    assert!(text.contains("enlarge the terminal"));
    insta::assert_snapshot!("too_small_60x20", text);
    // Tiny and degenerate sizes draw without panicking.
    for (w, h) in [(1, 1), (79, 24), (80, 23), (10, 3), (0, 0)] {
        let _ = render_app(&app, w, h);
    }
}

#[test]
fn follows_resizes() {
    let mut app = classroom_app();
    handle(&mut app, Event::Resize(100, 30));
    assert_eq!(app.size, (100, 30));
    for (w, h) in [(80, 24), (100, 30), (160, 50), (250, 80)] {
        let text = buffer_text(&render_app(&app, w, h));
        assert_eq!(text.lines().count(), h as usize);
        assert!(text.contains("wall pressure") || text.contains("wall normal pressure"), "{w}x{h}");
        assert!(text.contains("classroom"), "{w}x{h}");
    }
}

/// During a FEM discharge the silo view's left half shows the tracers' layers and the right half
/// the mesh coloured by speed; before, both halves mirrored the mesh. A snapshot with a mesh of
/// one quad and tracers of both colours: the tracers' colours appear only left of the axis, the
/// speed colour only right of it.
#[test]
fn the_tracer_layers_fill_the_left_half_of_the_silo() {
    use siloscope_solvers::snapshot::{Material, TracerDot};
    use siloscope_ui::ratatui::style::Color;
    let mut app = classroom_app();
    let u = app.update.as_mut().expect("an update");
    u.snapshot.material = Material::Mesh {
        nodes: vec![[0.02, 0.2], [0.08, 0.2], [0.08, 0.3], [0.02, 0.3]],
        quads: vec![[0, 1, 2, 3]],
        speed_m_s: vec![0.1],
    };
    // one band's colour only, so that the walls are the only white there
    u.snapshot.tracers =
        (0..40).map(|k| TracerDot { r_m: 0.01 + 0.002 * k as f64, z_m: 0.25, band: 1, id: k }).collect();
    let buf = render_app(&app, 120, 40);
    // the silo panel's walls: the two columns (left of the charts) white in the most rows
    let white = |x: u16| (0..buf.area.height).filter(|&y| buf[(x, y)].fg == Color::White).count();
    let mut cols: Vec<u16> = (0..60).collect();
    cols.sort_by_key(|&x| std::cmp::Reverse(white(x)));
    let (left, right) = (cols[0].min(cols[1]), cols[0].max(cols[1]));
    let axis = (left + right) / 2;
    let walls = [left, right];
    let mut seen = (0, 0, 0);
    for y in 0..buf.area.height {
        for x in walls[0] + 1..walls[1] {
            match buf[(x, y)].fg {
                Color::LightRed if x < axis => seen.0 += 1,
                Color::LightRed => panic!("a tracer right of the axis at ({x}, {y})"),
                Color::Red if y < 30 && x > axis => seen.1 += 1,
                Color::Red if y < 30 => seen.2 += 1,
                _ => {}
            }
        }
    }
    assert!(seen.0 > 0, "no tracers drawn");
    assert!(seen.1 > 0 && seen.2 == 0, "the mesh's speed colour left {} / right {}", seen.2, seen.1);
}
