//! Snapshot tests of the terminal UI on the analytic rung (deterministic: no wall-clock figures are
//! drawn there): the layout at 80×24 and 120×40, the help overlay, the too-small message, and the
//! preset picker. Accept new snapshots with `INSTA_UPDATE=always cargo test --test tui_snapshots`.

use std::time::Duration;

use siloscope_solvers::engine::Rung;
use siloscope_solvers::scene::resolve_preset;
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
