//! `Model`: what both front ends show and edit — the scene as the user has edited it, its
//! analytic curves, the rung, the engine running it and what the engine last sent, and the
//! second engine of a side-by-side comparison ([`Companion`]). It holds no terminal or window
//! types: the terminal's `App` and the window's `GuiApp` each wrap one and add their own views.
//!
//! An edit changes the model's copy of the scene, redraws the analytic curves at once and sends
//! the edited scene to the engines, which restart their runs in the background.

mod companion;
pub mod curves;
pub mod labels;
pub mod pace;

use std::path::PathBuf;
use std::time::Duration;

use siloscope_solvers::engine::{
    Command, Engine, EngineConfig, Factory, RunCurves, Update, Waker, make_solver,
};
use siloscope_solvers::scene::silo_edit::{self, RememberedHopper, SiloValue};
use siloscope_solvers::scene::solid_edit::{self, BULK_SOLIDS, BulkSolid};
use siloscope_solvers::scene::{Insert, Resolution, Scene, insert_edit, resolve_preset};
use siloscope_solvers::snapshot::Rung;

pub use companion::Companion;
pub use curves::Curves;
pub use pace::Pace;

use crate::keymap::Intent;

/// The three rungs in switching order.
pub const RUNGS: [Rung; 3] = [Rung::Analytic, Rung::Fem, Rung::Dem];

/// The model both front ends edit.
pub struct Model {
    /// The scene as the user has edited it (insert moves and silo edits applied).
    pub scene: Scene,
    /// Analytic curves of `scene`.
    pub curves: Curves,
    /// The rung shown (and run by the main engine).
    pub rung: Rung,
    /// Both engines paused.
    pub paused: bool,
    /// The insert last switched off, restored when switched on again.
    pub remembered_insert: Option<Insert>,
    /// The hopper a flat floor replaced, restored when the hopper comes back.
    pub remembered_hopper: Option<RememberedHopper>,
    /// What the main engine last sent.
    pub update: Option<Update>,
    /// How fast the run shown advances (simulated s per wall s), from the engine's updates.
    pub pace: Pace,
    /// Another run's curves drawn beside the live run (`--reference DIR`: a run folder, e.g. a
    /// LIGGGHTS run brought in by `import liggghts`).
    pub reference: Option<RunCurves>,
    /// The folder the reference was read from; `o` reads it again (e.g. once a LIGGGHTS run has
    /// been imported anew).
    pub reference_dir: Option<PathBuf>,
    /// A line for the status bar from the model itself (e.g. why a key did nothing).
    pub note: Option<String>,
    /// The second rung run beside the first on the same scene (`--compare R`, key `c`).
    pub companion: Option<Companion>,
    engine: Option<Engine>,
    /// How the engines build their solvers; `None` for a model without engines.
    factory: Option<Factory>,
    /// Called by every engine after each update it sends (`wake_on_update`).
    waker: Option<Waker>,
}

impl Model {
    /// A model on `scene` and `rung` with its engine started.
    pub fn new(scene: Scene, rung: Rung) -> Model {
        Model::with_factory(scene, rung, make_solver)
    }

    /// A model whose engines build their solvers with `factory` (tools and tests; see
    /// `make_solver`).
    pub fn with_factory(scene: Scene, rung: Rung, factory: Factory) -> Model {
        let scene = live(scene);
        let engine =
            Engine::start_with(scene.clone(), EngineConfig { rung, ..EngineConfig::default() }, factory);
        let mut model = Model::without_engine(scene, rung);
        model.engine = Some(engine);
        model.factory = Some(factory);
        model
    }

    /// A model with no engine (drawing only; commands are not sent anywhere).
    pub fn without_engine(scene: Scene, rung: Rung) -> Model {
        Model {
            curves: Curves::of(&scene),
            scene,
            rung,
            paused: false,
            remembered_insert: None,
            remembered_hopper: None,
            update: None,
            pace: Pace::default(),
            reference: None,
            reference_dir: None,
            note: None,
            companion: None,
            engine: None,
            factory: None,
            waker: None,
        }
    }

    /// Applies what `intent` asks of the model (the insert, the silo, the rung, the run, the
    /// reference, the preset) — the one place input changes the model;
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
            Intent::ToggleCompare => self.toggle_compare(),
            Intent::ToggleFlatFloor => self.toggle_flat_floor(),
            Intent::NextBulkSolid => self.next_bulk_solid(),
            Intent::SetInsertHeight(z) => self.set_insert_height(z),
            Intent::SetInsertDiameter(d) => self.set_insert_diameter(d),
            Intent::SetInsertAngle(a) => self.set_insert_angle(a),
            Intent::SetSilo(v, x) => self.set_silo_value(v, x),
            Intent::SetFlatFloor(flat) => self.set_flat_floor(flat),
            Intent::SetBulkSolid(i) => {
                if let Some(solid) = BULK_SOLIDS.get(i) {
                    self.set_bulk_solid(*solid);
                }
            }
            Intent::SetResolution(r) => self.set_resolution(r),
            Intent::LoadPreset(i) => {
                if let Some(name) = siloscope_solvers::scene::preset_names().get(i) {
                    self.load_preset(name);
                }
            }
            Intent::PickPreset | Intent::ToggleWhatIf | Intent::RunWhatIf | Intent::Help | Intent::Quit => {
                return false;
            }
        }
        true
    }

    /// Has every engine call `wake` from its thread after each update it sends (the window asks
    /// egui for a frame with it, so that it draws when a snapshot arrives and sleeps otherwise);
    /// a companion started later gets it too.
    pub fn wake_on_update(&mut self, wake: impl Fn() + Send + Sync + 'static) {
        let waker = Waker(std::sync::Arc::new(wake));
        self.waker = Some(waker.clone());
        self.send(Command::WakeOnUpdate(waker));
    }

    /// Takes each engine's newest update, if any; never blocks. Returns true if there was
    /// anything new.
    pub fn poll_engine(&mut self) -> bool {
        let mut new = false;
        if let Some(u) = self.engine.as_ref().and_then(|e| e.latest()) {
            self.pace.observe(&u);
            self.update = Some(u);
            new = true;
        }
        if let Some(c) = self.companion.as_mut() {
            new |= c.poll();
        }
        new
    }

    /// Waits up to `timeout` for an update of the current run (rung and scene as the model has
    /// them) from the main engine and, when comparing, from the companion too.
    pub fn wait_for_engine(&mut self, timeout: Duration) -> bool {
        if self.engine.is_none() {
            return false;
        }
        let t0 = std::time::Instant::now();
        let mut main_current = false;
        while t0.elapsed() < timeout {
            if !main_current
                && let Some(u) = self.engine.as_ref().and_then(|e| e.wait(Duration::from_millis(5)))
            {
                main_current = u.rung == self.rung && u.scene == self.scene && !u.starting;
                self.pace.observe(&u);
                self.update = Some(u);
            }
            let scene = &self.scene;
            let companion_current = match self.companion.as_mut() {
                Some(c) => c.wait_current(scene, Duration::from_millis(5)),
                None => true,
            };
            if main_current && companion_current {
                return true;
            }
        }
        false
    }

    /// The engine's update if it belongs to the run now shown (same rung and scene).
    pub fn current_update(&self) -> Option<&Update> {
        self.update.as_ref().filter(|u| u.rung == self.rung && u.scene.name == self.scene.name)
    }

    /// The companion's update if it belongs to the scene shown (`None` when not comparing).
    pub fn companion_update(&self) -> Option<&Update> {
        self.companion.as_ref().and_then(|c| c.current_update(&self.scene))
    }

    /// The two runs of a comparison in the silo view's order — the lower rung of the ladder on
    /// the left of the axis, the higher on the right (the FEM left, the DEM right) — each with
    /// its update for the scene shown; `None` when not comparing.
    pub fn sides(&self) -> Option<[(Rung, Option<&Update>); 2]> {
        let c = self.companion.as_ref()?;
        let main = (self.rung, self.current_update());
        let other = (c.rung, self.companion_update());
        let order = |r: Rung| RUNGS.iter().position(|x| *x == r).unwrap_or(0);
        Some(if order(main.0) <= order(other.0) { [main, other] } else { [other, main] })
    }

    /// Runs `rung` beside the rung shown, on the same scene, on an engine of its own (`None`:
    /// stops the companion). The rung shown, or the analytic rung (whose curves are always
    /// drawn), leaves a note instead; a model without engines draws nothing beside.
    pub fn compare_with(&mut self, rung: Option<Rung>) {
        let Some(rung) = rung else {
            if self.companion.take().is_some() {
                self.note = Some("compare off".into());
            }
            return;
        };
        if rung == Rung::Analytic || rung == self.rung {
            self.note = Some(format!("compare: {} is already drawn; pick another rung", rung.name()));
            return;
        }
        if self.companion.as_ref().is_some_and(|c| c.rung == rung) {
            return;
        }
        let Some(factory) = self.factory else { return };
        let companion = Companion::start(self.scene.clone(), rung, factory);
        if self.paused {
            companion.send(Command::Pause);
        }
        if let Some(w) = &self.waker {
            companion.send(Command::WakeOnUpdate(w.clone()));
        }
        self.companion = Some(companion);
        self.note = Some(format!("compare: {} beside {}", rung.name(), self.rung.name()));
    }

    /// Starts or stops the side-by-side: the FEM and the DEM on the same scene (from the
    /// analytic rung the FEM becomes the rung shown).
    pub fn toggle_compare(&mut self) {
        if self.companion.is_some() {
            return self.compare_with(None);
        }
        if self.rung == Rung::Analytic {
            self.set_rung(Rung::Fem);
        }
        let other = if self.rung == Rung::Dem { Rung::Fem } else { Rung::Dem };
        self.compare_with(Some(other));
    }

    /// Sends a command about the run (pause, resume, restart, a new scene, the waker) to every
    /// engine, so that both sides of a comparison always run the same scene.
    fn send(&self, c: Command) {
        if let Some(comp) = &self.companion {
            comp.send(c.clone());
        }
        if let Some(e) = &self.engine {
            e.send(c);
        }
    }

    /// Stops the engines, joining their threads; returns how long the main one took.
    pub fn shutdown(&mut self) -> Option<Duration> {
        self.companion = None;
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

    /// Gives the silo a flat floor (`flat`) or a hopper (`scene::silo_edit::set_flat_floor`: the
    /// hopper's half-angle and levels come back as they were); the curves follow at once and the
    /// engines restart.
    pub fn set_flat_floor(&mut self, flat: bool) {
        if silo_edit::set_flat_floor(&mut self.scene, flat, &mut self.remembered_hopper) {
            self.note = Some(if flat { "flat floor".into() } else { "hopper".into() });
            self.scene_changed();
            self.send(Command::SetScene(Box::new(self.scene.clone())));
        } else if self.scene.geometry.hopper_half_angle().is_none() != flat {
            self.note = Some("that bottom does not fit this silo".into());
        }
    }

    /// Switches between a flat floor and a hopper.
    pub fn toggle_flat_floor(&mut self) {
        self.set_flat_floor(self.scene.geometry.hopper_half_angle().is_some());
    }

    /// Gives the scene the continuum of `solid` (`scene::solid_edit`); the curves follow at once
    /// and the engines restart. The particles stay the scene's own.
    pub fn set_bulk_solid(&mut self, solid: BulkSolid) {
        if solid_edit::bulk_solid_of(&self.scene) == Some(solid) {
            return;
        }
        if solid_edit::set_bulk_solid(&mut self.scene, solid) {
            self.note = Some(format!("bulk solid: {} ({})", solid.name, solid.source));
            self.scene_changed();
            self.send(Command::SetScene(Box::new(self.scene.clone())));
        } else {
            self.note = Some(format!("{} does not fit this silo", solid.name));
        }
    }

    /// The next solid of the list after the scene's (the first if the scene's is not listed).
    pub fn next_bulk_solid(&mut self) {
        let now =
            solid_edit::bulk_solid_of(&self.scene).and_then(|s| BULK_SOLIDS.iter().position(|b| *b == s));
        self.set_bulk_solid(BULK_SOLIDS[now.map_or(0, |i| (i + 1) % BULK_SOLIDS.len())]);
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

    /// Shows `rung`. When comparing and `rung` is the companion's, the two swap (the companion
    /// takes the rung shown before), or the companion stops if that was the analytic rung.
    pub fn set_rung(&mut self, rung: Rung) {
        let before = self.rung;
        self.rung = rung;
        self.note = None;
        if let Some(e) = &self.engine {
            e.send(Command::SetRung(rung));
        }
        if self.companion.as_ref().is_some_and(|c| c.rung == rung) {
            if before == Rung::Analytic {
                self.companion = None;
            } else if let Some(c) = self.companion.as_mut() {
                c.set_rung(before);
            }
        }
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
                self.remembered_hopper = None;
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

impl Model {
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
