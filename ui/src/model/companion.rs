//! `Companion`: the second engine of a side-by-side comparison — another rung on the same scene,
//! on its own thread, with its last update and its pace.

use std::time::Duration;

use siloscope_solvers::engine::{Command, Engine, EngineConfig, Factory, Update};
use siloscope_solvers::scene::Scene;
use siloscope_solvers::snapshot::Rung;

use super::pace::Pace;

/// A rung run beside the one shown.
pub struct Companion {
    /// The rung it runs (never the analytic one, never the rung shown).
    pub rung: Rung,
    /// What its engine last sent.
    pub update: Option<Update>,
    /// How fast its run advances (simulated s per wall s).
    pub pace: Pace,
    engine: Engine,
}

impl Companion {
    /// Starts an engine on `scene` and `rung`.
    pub fn start(scene: Scene, rung: Rung, factory: Factory) -> Companion {
        let engine = Engine::start_with(scene, EngineConfig { rung, ..EngineConfig::default() }, factory);
        Companion { rung, update: None, pace: Pace::default(), engine }
    }

    /// Sends a command to its engine; never blocks.
    pub fn send(&self, c: Command) {
        self.engine.send(c);
    }

    /// Runs another rung.
    pub fn set_rung(&mut self, rung: Rung) {
        self.rung = rung;
        self.engine.send(Command::SetRung(rung));
    }

    /// Takes its engine's newest update, if any; true if there was one.
    pub fn poll(&mut self) -> bool {
        match self.engine.latest() {
            Some(u) => {
                self.pace.observe(&u);
                self.update = Some(u);
                true
            }
            None => false,
        }
    }

    /// Waits up to `timeout` for an update; true once the last one is of `scene` on its rung,
    /// built.
    pub fn wait_current(&mut self, scene: &Scene, timeout: Duration) -> bool {
        if let Some(u) = self.engine.wait(timeout) {
            self.pace.observe(&u);
            self.update = Some(u);
        }
        self.update.as_ref().is_some_and(|u| u.rung == self.rung && u.scene == *scene && !u.starting)
    }

    /// Its update if it belongs to `scene` (by name) and its rung.
    pub fn current_update(&self, scene: &Scene) -> Option<&Update> {
        self.update.as_ref().filter(|u| u.rung == self.rung && u.scene.name == scene.name)
    }
}
