//! The terminal UI under random input: sequences of keys (every key the help names and others),
//! mouse presses, drags and scrolls anywhere, and resizes down to a single cell, each followed by
//! a frame drawn on ratatui's `TestBackend` at the current size. No sequence may panic, and the
//! insert the keys move stays inside the silo. Without an engine (drawing and input only), so each
//! case takes milliseconds.

use proptest::prelude::*;
use siloscope_solvers::scene::resolve_preset;
use siloscope_solvers::snapshot::Rung;
use siloscope_ui::ratatui::crossterm::event::{
    Event, KeyCode, KeyEvent, KeyModifiers, MouseButton, MouseEvent, MouseEventKind,
};
use siloscope_ui::tui::{App, handle, render_app};

fn key_code() -> impl Strategy<Value = KeyCode> {
    prop_oneof![
        prop::sample::select(vec![
            KeyCode::Up,
            KeyCode::Down,
            KeyCode::Left,
            KeyCode::Right,
            KeyCode::PageUp,
            KeyCode::PageDown,
            KeyCode::Enter,
            KeyCode::Tab,
            KeyCode::BackTab,
            KeyCode::Home,
            KeyCode::End,
            KeyCode::F(1),
            KeyCode::F(5),
            KeyCode::Backspace,
        ]),
        // printable keys, weighted towards the ones the UI binds (Esc and q quit: the sequence
        // goes on regardless, as a front end that ignored the quit would)
        prop::sample::select("ijk+-[]<>adfp ?hrmxc0123456789qQ".chars().collect::<Vec<_>>())
            .prop_map(KeyCode::Char),
        (32u8..127).prop_map(|c| KeyCode::Char(c as char)),
        Just(KeyCode::Esc),
    ]
}

fn event() -> impl Strategy<Value = Event> {
    let modifiers = prop::sample::select(vec![KeyModifiers::NONE, KeyModifiers::SHIFT, KeyModifiers::ALT]);
    let mouse_kind = prop::sample::select(vec![
        MouseEventKind::Down(MouseButton::Left),
        MouseEventKind::Drag(MouseButton::Left),
        MouseEventKind::Up(MouseButton::Left),
        MouseEventKind::ScrollUp,
        MouseEventKind::ScrollDown,
        MouseEventKind::Moved,
    ]);
    prop_oneof![
        6 => (key_code(), modifiers).prop_map(|(c, m)| Event::Key(KeyEvent::new(c, m))),
        2 => (mouse_kind, 0u16..320, 0u16..120).prop_map(|(kind, column, row)| {
            Event::Mouse(MouseEvent { kind, column, row, modifiers: KeyModifiers::NONE })
        }),
        1 => (1u16..320, 1u16..120).prop_map(|(w, h)| Event::Resize(w, h)),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 32, ..ProptestConfig::default() })]

    #[test]
    fn random_keys_mice_and_resizes_never_panic(
        preset in prop::sample::select(vec!["classroom", "edinburgh-flat", "corn-hopper-insert", "leon-wheat"]),
        rung in prop::sample::select(vec![Rung::Analytic, Rung::Fem, Rung::Dem]),
        events in proptest::collection::vec(event(), 1..60),
    ) {
        let mut app = App::without_engine(resolve_preset(preset).unwrap(), rung);
        let (mut w, mut h) = (100u16, 32u16);
        for ev in events {
            if let Event::Resize(a, b) = ev {
                (w, h) = (a, b);
            }
            let _ = handle(&mut app, ev);
            let _ = render_app(&app, w, h);
            if let Some(ins) = &app.model.scene.geometry.insert {
                let g = &app.model.scene.geometry;
                prop_assert!(ins.height_m > 0.0 && ins.height_m < g.top_z(), "insert at {} m", ins.height_m);
                prop_assert!(ins.diameter_m > 0.0 && ins.diameter_m < g.diameter(), "insert {} m wide", ins.diameter_m);
            }
        }
    }
}
