//! `App`: the whole state of the terminal UI, and `handle`, the one place where input changes it.
//!
//! The app keeps its own copy of the scene: an insert move changes that copy and redraws the
//! analytic curves at once, and sends the same move to the engine, which restarts the simulation in
//! the background. What the engine last sent is in `update`.

use std::path::PathBuf;
use std::time::Duration;

use ratatui::crossterm::event::{
    Event, KeyCode, KeyEvent, KeyEventKind, KeyModifiers, MouseButton, MouseEvent, MouseEventKind,
};
use ratatui::layout::{Position, Rect};
use siloscope_solvers::engine::{
    Command, Engine, EngineConfig, Factory, RunCurves, Update, Waker, make_solver,
};
use siloscope_solvers::scene::silo_edit::{self, SiloValue};
use siloscope_solvers::scene::{Insert, Resolution, Scene, insert_edit, preset_names, resolve_preset};
use siloscope_solvers::snapshot::Rung;

use super::curves::Curves;
use super::layout::{Areas, slider_bar};
use super::pace::Pace;
use super::whatif_view::WhatIfView;
use crate::keymap::{self, Intent, Key};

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

/// The three rungs in switching order.
pub const RUNGS: [Rung; 3] = [Rung::Analytic, Rung::Fem, Rung::Dem];

/// The terminal UI's state.
pub struct App {
    /// The scene as the user has edited it (insert moves applied).
    pub scene: Scene,
    /// Analytic curves of `scene`.
    pub curves: Curves,
    pub rung: Rung,
    pub paused: bool,
    /// The insert last switched off, restored when switched on again.
    pub remembered_insert: Option<Insert>,
    /// What the engine last sent.
    pub update: Option<Update>,
    /// How fast the run shown advances (simulated s per wall s), from the engine's updates.
    pub pace: Pace,
    /// Another run's curves drawn beside the live run (`--reference DIR`: a run folder, e.g. a
    /// LIGGGHTS run brought in by `import liggghts`).
    pub reference: Option<RunCurves>,
    /// The folder the reference was read from; `o` reads it again (e.g. once a LIGGGHTS run has
    /// been imported anew).
    pub reference_dir: Option<PathBuf>,
    pub overlay: Overlay,
    /// A line for the status bar from the UI itself (e.g. why a key did nothing).
    pub note: Option<String>,
    /// Terminal size, columns × rows (for the mouse).
    pub size: (u16, u16),
    /// The what-if table: a sweep of the insert's height on the rung shown (`w`, `W`).
    pub whatif: WhatIfView,
    engine: Option<Engine>,
}

impl App {
    /// An app on `scene` and `rung` with its engine started.
    pub fn new(scene: Scene, rung: Rung) -> App {
        App::with_factory(scene, rung, make_solver)
    }

    /// An app whose engine builds its solvers with `factory` (tools and tests; see `make_solver`).
    pub fn with_factory(scene: Scene, rung: Rung, factory: Factory) -> App {
        let scene = live(scene);
        let engine =
            Engine::start_with(scene.clone(), EngineConfig { rung, ..EngineConfig::default() }, factory);
        let mut app = App::without_engine(scene, rung);
        app.engine = Some(engine);
        app
    }

    /// An app with no engine (drawing only; commands are not sent anywhere).
    pub fn without_engine(scene: Scene, rung: Rung) -> App {
        App {
            curves: Curves::of(&scene),
            scene,
            rung,
            paused: false,
            remembered_insert: None,
            update: None,
            pace: Pace::default(),
            reference: None,
            reference_dir: None,
            overlay: Overlay::None,
            note: None,
            size: (80, 24),
            whatif: WhatIfView::default(),
            engine: None,
        }
    }

    /// Applies what `intent` asks of the model (the insert, the rung, the run, the reference);
    /// returns false for the intents each front end answers itself (its overlays, its what-if
    /// view, quitting).
    pub fn apply(&mut self, intent: Intent) -> bool {
        match intent {
            Intent::MoveInsert(steps) => self.move_insert(steps),
            Intent::WidenInsert(steps) => self.widen_insert(steps),
            Intent::ToggleInsert => self.toggle_insert(),
            Intent::NextRung => self.next_rung(),
            Intent::SetRung(r) => self.set_rung(r),
            Intent::TogglePause => self.toggle_pause(),
            Intent::Restart => self.restart(),
            Intent::ReloadReference => self.reload_reference(),
            Intent::Silo(v, steps) => self.nudge_silo_value(v, steps),
            Intent::PickPreset | Intent::ToggleWhatIf | Intent::RunWhatIf | Intent::Help | Intent::Quit => {
                return false;
            }
        }
        true
    }

    /// Has the engine call `wake` from its thread after each update it sends (the window asks
    /// egui for a frame with it, so that it draws when a snapshot arrives and sleeps otherwise).
    pub fn wake_on_update(&self, wake: impl Fn() + Send + Sync + 'static) {
        if let Some(e) = &self.engine {
            e.send(Command::WakeOnUpdate(Waker(std::sync::Arc::new(wake))));
        }
    }

    /// Takes the engine's newest update and the what-if cases finished since, if any; never
    /// blocks. Returns true if there was anything new.
    pub fn poll_engine(&mut self) -> bool {
        let swept = self.whatif.poll();
        match self.engine.as_ref().and_then(|e| e.latest()) {
            Some(u) => {
                self.pace.observe(&u);
                self.update = Some(u);
                true
            }
            None => swept,
        }
    }

    /// Waits up to `timeout` for an update of the current run (rung and scene as the app has them).
    pub fn wait_for_engine(&mut self, timeout: Duration) -> bool {
        let Some(engine) = self.engine.as_ref() else { return false };
        let t0 = std::time::Instant::now();
        while t0.elapsed() < timeout {
            if let Some(u) = engine.wait(Duration::from_millis(5)) {
                let current = u.rung == self.rung && u.scene == self.scene && !u.starting;
                self.pace.observe(&u);
                self.update = Some(u);
                if current {
                    return true;
                }
            }
        }
        false
    }

    /// The engine's update if it belongs to the run now shown (same rung and scene).
    pub fn current_update(&self) -> Option<&Update> {
        self.update.as_ref().filter(|u| u.rung == self.rung && u.scene.name == self.scene.name)
    }

    fn send(&self, c: Command) {
        if let Some(e) = &self.engine {
            e.send(c);
        }
    }

    /// Stops the engine, joining its thread.
    pub fn shutdown(&mut self) -> Option<Duration> {
        self.engine.take().map(Engine::quit)
    }

    fn scene_changed(&mut self) {
        self.curves = Curves::of(&self.scene);
    }

    /// Height step of the insert slider, m.
    pub fn height_step(&self) -> f64 {
        self.scene.geometry.surface_z() / 50.0
    }

    /// Diameter step of the insert slider, m.
    pub fn diameter_step(&self) -> f64 {
        self.scene.geometry.diameter() / 40.0
    }

    fn no_insert(&mut self) {
        self.note = Some("no insert: press i to add one".into());
    }

    /// Sets a value of the silo itself (`scene::silo_edit`: the outlet, the hopper's half-angle,
    /// the fill height, the wall friction) to `x` in its unit, clamped into its range; the
    /// analytic curves follow at once and the engine restarts on the edited scene. A value the
    /// scene does not have (a flat floor's angle) leaves a note instead.
    pub fn set_silo_value(&mut self, v: SiloValue, x: f64) {
        if silo_edit::value(&self.scene, v) == Some(x) {
            return;
        }
        if silo_edit::set(&mut self.scene, v, x) {
            let now = silo_edit::value(&self.scene, v).unwrap_or(x);
            self.note = Some(format!("{} {now:.3}", v.label()));
            self.scene_changed();
            self.send(Command::SetScene(Box::new(self.scene.clone())));
        } else {
            self.note = Some(format!("{}: not in this scene", v.label()));
        }
    }

    /// Moves a value of the silo by `steps` of its key step (a fiftieth of its range).
    pub fn nudge_silo_value(&mut self, v: SiloValue, steps: f64) {
        if let (Some(x), Some(dx)) = (silo_edit::value(&self.scene, v), silo_edit::step(&self.scene, v)) {
            self.set_silo_value(v, x + steps * dx);
        } else {
            self.note = Some(format!("{}: not in this scene", v.label()));
        }
    }

    /// Moves the insert to height z (clamped), m.
    pub fn set_insert_height(&mut self, z: f64) {
        if self.scene.geometry.insert.is_none() {
            return self.no_insert();
        }
        if insert_edit::set_insert_height(&mut self.scene, z) {
            self.note = None;
            self.scene_changed();
            self.send(Command::SetScene(Box::new(self.scene.clone())));
        }
    }

    /// Sets the insert's diameter (clamped), m.
    pub fn set_insert_diameter(&mut self, d: f64) {
        if self.scene.geometry.insert.is_none() {
            return self.no_insert();
        }
        if insert_edit::set_insert_diameter(&mut self.scene, d) {
            self.note = None;
            self.scene_changed();
            self.send(Command::SetScene(Box::new(self.scene.clone())));
        }
    }

    /// Sets the insert's top cone angle to the horizontal, degrees (10–80°, and only where the
    /// insert then still fits; the engine gets the edited scene).
    pub fn set_insert_angle(&mut self, deg: f64) {
        let Some(ins) = self.scene.geometry.insert.as_ref() else { return self.no_insert() };
        let mut edited = self.scene.clone();
        if let Some(i) = edited.geometry.insert.as_mut() {
            i.top_angle_deg = deg.clamp(10.0, 80.0);
        }
        if (edited.geometry.insert.as_ref().map(|i| i.top_angle_deg) != Some(ins.top_angle_deg))
            && insert_edit::scene_is_valid(&edited)
        {
            self.scene = edited;
            self.note = None;
            self.scene_changed();
            self.send(Command::SetScene(Box::new(self.scene.clone())));
        } else if !insert_edit::scene_is_valid(&edited) {
            self.note = Some("that angle would push the insert out of the solid".into());
        }
    }

    /// Runs the scene at another mesh or particle resolution (the engine restarts on it).
    pub fn set_resolution(&mut self, resolution: Resolution) {
        if self.scene.numerics.resolution != resolution {
            self.scene.numerics.resolution = resolution;
            self.note = None;
            self.send(Command::SetScene(Box::new(self.scene.clone())));
        }
    }

    pub fn move_insert(&mut self, steps: f64) {
        if let Some(z) = self.scene.geometry.insert.as_ref().map(|i| i.height_m) {
            self.set_insert_height(z + steps * self.height_step());
        } else {
            self.no_insert();
        }
    }

    pub fn widen_insert(&mut self, steps: f64) {
        if let Some(d) = self.scene.geometry.insert.as_ref().map(|i| i.diameter_m) {
            self.set_insert_diameter(d + steps * self.diameter_step());
        } else {
            self.no_insert();
        }
    }

    pub fn toggle_insert(&mut self) {
        let on = self.scene.geometry.insert.is_none();
        let had_remembered = self.remembered_insert.is_some();
        if insert_edit::set_insert_enabled(&mut self.scene, on, &mut self.remembered_insert) {
            self.note = match (on, had_remembered) {
                (true, false) => Some("insert on: a default inverted cone at the transition".into()),
                (true, true) => Some("insert on".into()),
                (false, _) => Some("insert off".into()),
            };
            self.scene_changed();
            self.send(Command::SetScene(Box::new(self.scene.clone())));
        } else {
            self.note = Some("no insert fits in this silo".into());
        }
    }

    pub fn set_rung(&mut self, rung: Rung) {
        self.rung = rung;
        self.note = None;
        self.send(Command::SetRung(rung));
    }

    pub fn next_rung(&mut self) {
        let i = RUNGS.iter().position(|r| *r == self.rung).unwrap_or(0);
        self.set_rung(RUNGS[(i + 1) % RUNGS.len()]);
    }

    pub fn toggle_pause(&mut self) {
        self.paused = !self.paused;
        self.send(if self.paused { Command::Pause } else { Command::Resume });
    }

    pub fn restart(&mut self) {
        self.note = Some("restarted".into());
        self.send(Command::Restart);
    }

    /// Loads preset `name` (replacing the edited scene).
    pub fn load_preset(&mut self, name: &str) {
        match resolve_preset(name) {
            Ok(s) => {
                self.scene = live(s);
                self.remembered_insert = None;
                self.note = Some(format!("preset {name}"));
                self.scene_changed();
                self.send(Command::SetScene(Box::new(self.scene.clone())));
            }
            Err(e) => self.note = Some(e.to_string()),
        }
    }
}

/// The scene as the live views run it: its coarse level becomes the live level (`dem::level`:
/// the particles paced to a quarter of real time on two cores; the FEM's coarse mesh alike); a
/// scene that states another level keeps it.
pub fn live(mut scene: Scene) -> Scene {
    if scene.numerics.resolution == Resolution::Coarse {
        scene.numerics.resolution = Resolution::Live;
    }
    scene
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
                    if let Some(name) = names.get(selected) {
                        app.load_preset(name);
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
    if !app.apply(intent) {
        match intent {
            Intent::Quit => return Action::Quit,
            Intent::Help => app.overlay = Overlay::Help,
            Intent::PickPreset => {
                let selected = preset_names().iter().position(|n| *n == app.scene.name).unwrap_or(0);
                app.overlay = Overlay::Presets { selected };
            }
            Intent::ToggleWhatIf => app.whatif.toggle(&app.scene, app.rung),
            Intent::RunWhatIf => app.whatif.run(&app.scene, app.rung),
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
                    let (lo, hi) = app.height_range();
                    app.set_insert_height(lo + f * (hi - lo));
                    return Action::Redraw;
                }
            } else if areas.diameter_slider.contains(pos) {
                if let Some(f) = slider_fraction(areas.diameter_slider, m.column) {
                    let (lo, hi) = app.diameter_range();
                    app.set_insert_diameter(lo + f * (hi - lo));
                    return Action::Redraw;
                }
            } else if areas.insert_toggle.contains(pos) && matches!(m.kind, MouseEventKind::Down(_)) {
                app.toggle_insert();
                return Action::Redraw;
            }
            Action::None
        }
        MouseEventKind::ScrollUp if areas.silo.contains(pos) => {
            app.move_insert(1.0);
            Action::Redraw
        }
        MouseEventKind::ScrollDown if areas.silo.contains(pos) => {
            app.move_insert(-1.0);
            Action::Redraw
        }
        _ => Action::None,
    }
}

impl App {
    /// Reads the reference folder again: the new curves replace the old, and the status line
    /// says so; a folder that cannot be read keeps the old curves and the status line says why.
    pub fn reload_reference(&mut self) {
        let Some(dir) = &self.reference_dir else {
            self.note = Some("no reference folder to read again (start with --reference DIR)".into());
            return;
        };
        match RunCurves::read(dir) {
            Ok(run) => {
                self.note = Some(format!(
                    "read the reference {} again ({}, {} mass-out points)",
                    dir.display(),
                    run.label(),
                    run.mass_out.len()
                ));
                self.reference = Some(run);
            }
            Err(e) => self.note = Some(format!("reference not read again, the old one stays: {e}")),
        }
    }

    /// Range of the height slider, m.
    pub fn height_range(&self) -> (f64, f64) {
        match &self.scene.geometry.insert {
            Some(i) => insert_edit::insert_height_range(&self.scene, i),
            None => (0.0, self.scene.geometry.surface_z()),
        }
    }

    /// Range of the diameter slider, m.
    pub fn diameter_range(&self) -> (f64, f64) {
        (insert_edit::min_insert_diameter(&self.scene), insert_edit::max_insert_diameter(&self.scene))
    }
}

impl Drop for App {
    fn drop(&mut self) {
        self.shutdown();
    }
}
