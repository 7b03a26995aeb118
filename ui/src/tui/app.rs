//! `App`: the whole state of the terminal UI — the [`Model`] both front ends edit, the overlay,
//! the terminal's size and its what-if table — and `handle`, the one place where input changes it.

use std::time::Duration;

use ratatui::crossterm::event::{
    Event, KeyCode, KeyEvent, KeyEventKind, KeyModifiers, MouseButton, MouseEvent, MouseEventKind,
};
use ratatui::layout::{Position, Rect};
use siloscope_solvers::engine::Factory;
use siloscope_solvers::scene::{Scene, preset_names};
use siloscope_solvers::snapshot::Rung;

use super::layout::{Areas, slider_bar};
use super::whatif_view::WhatIfView;
use crate::keymap::{self, Intent, Key};
use crate::model::Model;

/// What the event loop should do after an event.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Action {
    None,
    Redraw,
    Quit,
}

/// A window drawn over the main view.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Overlay {
    None,
    Help,
    /// The preset picker, with the highlighted row.
    Presets {
        selected: usize,
    },
}

/// The terminal UI's state: the model both front ends edit, and the terminal's own views.
pub struct App {
    /// Scene, curves, rung, engines: the model ([`Model`]).
    pub model: Model,
    pub overlay: Overlay,
    /// Terminal size, columns × rows (for the mouse).
    pub size: (u16, u16),
    /// The what-if table: a sweep of the insert's height on the rung shown (`w`, `W`).
    pub whatif: WhatIfView,
}

impl App {
    /// An app on `scene` and `rung` with its engine started.
    pub fn new(scene: Scene, rung: Rung) -> App {
        App::around(Model::new(scene, rung))
    }

    /// An app whose engines build their solvers with `factory` (tools and tests; see `make_solver`).
    pub fn with_factory(scene: Scene, rung: Rung, factory: Factory) -> App {
        App::around(Model::with_factory(scene, rung, factory))
    }

    /// An app with no engine (drawing only; commands are not sent anywhere).
    pub fn without_engine(scene: Scene, rung: Rung) -> App {
        App::around(Model::without_engine(scene, rung))
    }

    /// The terminal's views around `model`.
    pub fn around(model: Model) -> App {
        App { model, overlay: Overlay::None, size: (80, 24), whatif: WhatIfView::default() }
    }

    /// Takes the engines' newest updates and the what-if cases finished since, if any; never
    /// blocks. Returns true if there was anything new.
    pub fn poll_engine(&mut self) -> bool {
        let swept = self.whatif.poll();
        self.model.poll_engine() || swept
    }

    /// Stops the engines, joining their threads.
    pub fn shutdown(&mut self) -> Option<Duration> {
        self.model.shutdown()
    }
}

fn is_ctrl_c(k: &KeyEvent) -> bool {
    k.modifiers.contains(KeyModifiers::CONTROL) && matches!(k.code, KeyCode::Char('c') | KeyCode::Char('C'))
}

/// Applies one input event to the app.
pub fn handle(app: &mut App, event: Event) -> Action {
    match event {
        Event::Key(k) if k.kind != KeyEventKind::Release => handle_key(app, k),
        Event::Mouse(m) => handle_mouse(app, m),
        Event::Resize(w, h) => {
            app.size = (w, h);
            Action::Redraw
        }
        _ => Action::None,
    }
}

fn handle_key(app: &mut App, k: KeyEvent) -> Action {
    if is_ctrl_c(&k) {
        return Action::Quit;
    }
    match app.overlay {
        Overlay::Help => {
            match k.code {
                KeyCode::Char('q') => return Action::Quit,
                _ => app.overlay = Overlay::None,
            }
            return Action::Redraw;
        }
        Overlay::Presets { selected } => {
            let names = preset_names();
            match k.code {
                KeyCode::Up | KeyCode::Char('k') => {
                    app.overlay = Overlay::Presets { selected: selected.saturating_sub(1) }
                }
                KeyCode::Down | KeyCode::Char('j') => {
                    app.overlay =
                        Overlay::Presets { selected: (selected + 1).min(names.len().saturating_sub(1)) }
                }
                KeyCode::Enter => {
                    app.overlay = Overlay::None;
                    if selected < names.len() {
                        app.model.apply(Intent::LoadPreset(selected));
                    }
                }
                KeyCode::Char('q') => return Action::Quit,
                _ => app.overlay = Overlay::None,
            }
            return Action::Redraw;
        }
        Overlay::None => {}
    }
    let Some(intent) = key_of(&k).and_then(|(key, shift)| keymap::intent(key, shift)) else {
        return Action::None;
    };
    if !app.model.apply(intent) {
        match intent {
            Intent::Quit => return Action::Quit,
            Intent::Help => app.overlay = Overlay::Help,
            Intent::PickPreset => {
                let selected = preset_names().iter().position(|n| *n == app.model.scene.name).unwrap_or(0);
                app.overlay = Overlay::Presets { selected };
            }
            Intent::ToggleWhatIf => app.whatif.toggle(&app.model.scene, app.model.rung),
            Intent::RunWhatIf => app.whatif.run(&app.model.scene, app.model.rung),
            _ => {}
        }
    }
    Action::Redraw
}

/// The key of a crossterm key event as the key table names it, with Shift (for the arrows).
pub fn key_of(k: &KeyEvent) -> Option<(Key, bool)> {
    let shift = k.modifiers.contains(KeyModifiers::SHIFT);
    let key = match k.code {
        KeyCode::Char(c) => Key::Char(c),
        KeyCode::Up => Key::Up,
        KeyCode::Down => Key::Down,
        KeyCode::Left => Key::Left,
        KeyCode::Right => Key::Right,
        KeyCode::PageUp => Key::PageUp,
        KeyCode::PageDown => Key::PageDown,
        KeyCode::Tab => Key::Tab,
        KeyCode::Esc => Key::Esc,
        KeyCode::F(n) => Key::F(n),
        _ => return None,
    };
    Some((key, shift))
}

/// Value (0–1) of a click at column x on a slider drawn in `row`.
fn slider_fraction(row: Rect, x: u16) -> Option<f64> {
    let bar = slider_bar(row);
    if bar.width < 2 || x < bar.x || x >= bar.x + bar.width {
        return None;
    }
    Some((x - bar.x) as f64 / (bar.width - 1) as f64)
}

fn handle_mouse(app: &mut App, m: MouseEvent) -> Action {
    let areas = Areas::of(Rect::new(0, 0, app.size.0, app.size.1));
    let pos = Position::new(m.column, m.row);
    match m.kind {
        MouseEventKind::Down(MouseButton::Left) | MouseEventKind::Drag(MouseButton::Left) => {
            if app.overlay != Overlay::None {
                app.overlay = Overlay::None;
                return Action::Redraw;
            }
            if areas.height_slider.contains(pos) {
                if let Some(f) = slider_fraction(areas.height_slider, m.column) {
                    let (lo, hi) = app.model.height_range();
                    app.model.apply(Intent::SetInsertHeight(lo + f * (hi - lo)));
                    return Action::Redraw;
                }
            } else if areas.diameter_slider.contains(pos) {
                if let Some(f) = slider_fraction(areas.diameter_slider, m.column) {
                    let (lo, hi) = app.model.diameter_range();
                    app.model.apply(Intent::SetInsertDiameter(lo + f * (hi - lo)));
                    return Action::Redraw;
                }
            } else if areas.insert_toggle.contains(pos) && matches!(m.kind, MouseEventKind::Down(_)) {
                app.model.apply(Intent::ToggleInsert);
                return Action::Redraw;
            }
            Action::None
        }
        MouseEventKind::ScrollUp if areas.silo.contains(pos) => {
            app.model.apply(Intent::MoveInsert(1.0));
            Action::Redraw
        }
        MouseEventKind::ScrollDown if areas.silo.contains(pos) => {
            app.model.apply(Intent::MoveInsert(-1.0));
            Action::Redraw
        }
        _ => Action::None,
    }
}

impl Drop for App {
    fn drop(&mut self) {
        self.shutdown();
    }
}
