//! `Engine`: runs one `Solver` on its own thread and talks to a front end over channels.
//!
//! The front end sends [`Command`]s; the engine sends [`Update`]s (a `Snapshot` plus the engine's
//! state) at most once per frame period, latest wins: the channel holds one update, and a newer
//! one replaces an unread older one. Neither side ever waits for the other. A changed parameter
//! (insert, rung, scene) restarts the run; the new solver is built on a helper thread so that the
//! engine keeps answering commands meanwhile. [`Engine::quit`] (or dropping the engine) joins the
//! thread within one solver `advance` budget.

use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use crossbeam_channel::{Receiver, Sender, TryRecvError, bounded, unbounded};

use super::factory::make_solver;
use crate::scene::Scene;
use crate::snapshot::{Rung, Snapshot};
use crate::solver::{RunOptions, SetupError, Solver};

/// What a front end can ask of the engine.
#[derive(Debug, Clone, PartialEq)]
pub enum Command {
    /// Stops advancing the run where it is.
    Pause,
    /// Advances the run again from where it was paused.
    Resume,
    /// Starts the run again from the beginning with the current parameters.
    Restart,
    /// Runs another rung of the ladder.
    SetRung(Rung),
    /// Replaces the whole scene: another preset, or the scene as the front end edited it (the
    /// insert moved, resized or switched with `insert_edit`, which keeps it valid). The engine
    /// runs the scenes it is given and edits none itself.
    SetScene(Box<Scene>),
    /// Calls this after each update is sent (a front end that sleeps between frames, as egui's
    /// does, asks for a frame with it); replaces the one before.
    WakeOnUpdate(Waker),
    /// Stops the thread.
    Quit,
}

/// A function the engine calls from its thread when it has sent an update.
#[derive(Clone)]
pub struct Waker(pub std::sync::Arc<dyn Fn() + Send + Sync>);

impl std::fmt::Debug for Waker {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Waker")
    }
}

/// Two wakers are equal when they are the same function.
impl PartialEq for Waker {
    fn eq(&self, other: &Waker) -> bool {
        std::sync::Arc::ptr_eq(&self.0, &other.0)
    }
}

/// What the engine tells the front end, at most once per frame period.
#[derive(Debug, Clone)]
pub struct Update {
    /// Counts restarts: every new run has a larger number.
    pub generation: u64,
    /// The rung being run.
    pub rung: Rung,
    /// Whether the run is paused.
    pub paused: bool,
    /// True while the new run's solver is being built.
    pub starting: bool,
    /// Why the rung could not run (e.g. "the scene has no particles for the DEM").
    pub error: Option<String>,
    /// The scene being run, as the front end last sent it (the engine edits no scene).
    pub scene: Scene,
    /// The run's latest state.
    pub snapshot: Snapshot,
}

/// Settings of an engine.
#[derive(Debug, Clone)]
pub struct EngineConfig {
    /// The rung to run first (default: the analytic one).
    pub rung: Rung,
    /// How far and how finely to run it.
    pub options: RunOptions,
    /// Shortest time between two updates (the front end's frame period).
    pub frame_period: Duration,
    /// Wall-clock budget of one solver `advance`: the engine looks at its commands between two.
    pub advance_budget: Duration,
}

impl Default for EngineConfig {
    fn default() -> Self {
        EngineConfig {
            rung: Rung::Analytic,
            options: RunOptions::default(),
            frame_period: Duration::from_millis(33),
            advance_budget: Duration::from_millis(15),
        }
    }
}

/// A solver running on a background thread.
pub struct Engine {
    commands: Sender<Command>,
    updates: Receiver<Update>,
    thread: Option<JoinHandle<()>>,
}

impl Engine {
    /// Starts the thread and the first run of `scene` on `config.rung`.
    pub fn start(scene: Scene, config: EngineConfig) -> Engine {
        Engine::start_with(scene, config, make_solver)
    }

    /// Like [`Engine::start`], with another solver factory (for tests and tools).
    pub fn start_with(scene: Scene, config: EngineConfig, factory: Factory) -> Engine {
        let (cmd_tx, cmd_rx) = unbounded();
        let (up_tx, up_rx) = bounded(1);
        let drop_rx = up_rx.clone();
        let thread = std::thread::Builder::new()
            .name("siloscope-engine".into())
            .spawn(move || {
                let mut worker = Worker::new(scene, config, factory, up_tx, drop_rx);
                worker.run(&cmd_rx);
            })
            .expect("spawn the engine thread");
        Engine { commands: cmd_tx, updates: up_rx, thread: Some(thread) }
    }

    /// Sends a command; never blocks.
    pub fn send(&self, command: Command) {
        let _ = self.commands.send(command);
    }

    /// The newest update since the last call, if any; never blocks.
    pub fn latest(&self) -> Option<Update> {
        let mut last = None;
        while let Ok(u) = self.updates.try_recv() {
            last = Some(u);
        }
        last
    }

    /// Waits up to `timeout` for an update (for headless runs and tests).
    pub fn wait(&self, timeout: Duration) -> Option<Update> {
        self.updates.recv_timeout(timeout).ok()
    }

    /// Stops the thread and waits for it; returns how long that took.
    pub fn quit(mut self) -> Duration {
        self.stop()
    }

    fn stop(&mut self) -> Duration {
        let t0 = Instant::now();
        let _ = self.commands.send(Command::Quit);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
        t0.elapsed()
    }
}

impl Drop for Engine {
    fn drop(&mut self) {
        self.stop();
    }
}

/// Builds a solver for a rung and scene (see [`make_solver`]).
pub type Factory = fn(Rung, &Scene, &RunOptions) -> Result<Box<dyn Solver>, SetupError>;

type Built = Result<Box<dyn Solver>, SetupError>;

struct Worker {
    scene: Scene,
    config: EngineConfig,
    factory: Factory,
    paused: bool,
    generation: u64,
    solver: Option<Box<dyn Solver>>,
    error: Option<String>,
    /// The solver being built on a helper thread, for `generation`.
    building: Option<Receiver<Built>>,
    dirty: bool,
    last_sent: Option<Instant>,
    out: Sender<Update>,
    drop_rx: Receiver<Update>,
    /// Called after each update sent (`Command::WakeOnUpdate`).
    waker: Option<Waker>,
}

impl Worker {
    fn new(
        scene: Scene,
        config: EngineConfig,
        factory: Factory,
        out: Sender<Update>,
        drop_rx: Receiver<Update>,
    ) -> Self {
        let mut w = Worker {
            scene,
            config,
            factory,
            paused: false,
            generation: 0,
            solver: None,
            error: None,
            building: None,
            dirty: true,
            last_sent: None,
            out,
            drop_rx,
            waker: None,
        };
        w.restart();
        w
    }

    fn restart(&mut self) {
        self.generation += 1;
        self.solver = None;
        self.error = None;
        let (tx, rx) = bounded(1);
        let (rung, scene, options, factory) =
            (self.config.rung, self.scene.clone(), self.config.options.clone(), self.factory);
        let spawned = std::thread::Builder::new().name("siloscope-build".into()).spawn(move || {
            let _ = tx.send(factory(rung, &scene, &options));
        });
        match spawned {
            Ok(_) => self.building = Some(rx),
            Err(e) => {
                self.building = None;
                self.error = Some(format!("cannot start the solver: {e}"));
            }
        }
        self.dirty = true;
        self.last_sent = None; // a new run shows at once
    }

    /// Applies one command; returns false on quit.
    fn apply(&mut self, c: Command, restart: &mut bool) -> bool {
        match c {
            Command::Quit => return false,
            Command::Pause => self.paused = true,
            Command::Resume => self.paused = false,
            Command::Restart => *restart = true,
            Command::SetRung(r) => {
                *restart |= r != self.config.rung;
                self.config.rung = r;
            }
            Command::SetScene(s) => {
                self.scene = *s;
                *restart = true;
            }
            Command::WakeOnUpdate(w) => {
                self.waker = Some(w);
                return true;
            }
        }
        self.dirty = true;
        true
    }

    fn running(&self) -> bool {
        !self.paused && self.solver.as_ref().is_some_and(|s| !s.finished())
    }

    fn run(&mut self, commands: &Receiver<Command>) {
        loop {
            // How long we may sleep waiting for a command.
            let wait = if self.running() {
                Duration::ZERO
            } else if self.dirty {
                self.until_due()
            } else if self.building.is_some() {
                Duration::from_millis(2)
            } else {
                Duration::from_millis(100)
            };
            let first = if wait.is_zero() {
                match commands.try_recv() {
                    Ok(c) => Some(c),
                    Err(TryRecvError::Empty) => None,
                    Err(TryRecvError::Disconnected) => return,
                }
            } else {
                match commands.recv_timeout(wait) {
                    Ok(c) => Some(c),
                    Err(crossbeam_channel::RecvTimeoutError::Timeout) => None,
                    Err(crossbeam_channel::RecvTimeoutError::Disconnected) => return,
                }
            };
            let mut restart = false;
            if let Some(c) = first {
                if !self.apply(c, &mut restart) {
                    return;
                }
                // Take every command already queued before acting (one restart for many moves).
                while let Ok(c) = commands.try_recv() {
                    if !self.apply(c, &mut restart) {
                        return;
                    }
                }
            }
            if restart {
                self.restart();
            }
            if let Some(rx) = &self.building {
                match rx.try_recv() {
                    Ok(Ok(s)) => {
                        self.solver = Some(s);
                        self.building = None;
                        self.dirty = true;
                    }
                    Ok(Err(e)) => {
                        self.error = Some(e.to_string());
                        self.building = None;
                        self.dirty = true;
                    }
                    Err(TryRecvError::Empty) => {}
                    Err(TryRecvError::Disconnected) => {
                        self.error = Some("the solver could not be built (it panicked)".into());
                        self.building = None;
                        self.dirty = true;
                    }
                }
            }
            if self.running() {
                // no longer than until the next update is due, so that updates keep the frame
                // period instead of its next multiple of the budget
                let due = self.until_due();
                let budget = if due.is_zero() {
                    self.config.advance_budget
                } else {
                    due.min(self.config.advance_budget)
                };
                if let Some(s) = self.solver.as_mut() {
                    s.advance(budget);
                }
                self.dirty = true;
            }
            if self.dirty && self.until_due().is_zero() {
                self.send();
            }
        }
    }

    fn until_due(&self) -> Duration {
        match self.last_sent {
            None => Duration::ZERO,
            Some(t) => self.config.frame_period.saturating_sub(t.elapsed()),
        }
    }

    fn send(&mut self) {
        let snapshot = match &self.solver {
            Some(s) => s.snapshot(),
            None => Snapshot::empty(self.config.rung, &self.scene.name),
        };
        let mut update = Update {
            generation: self.generation,
            rung: self.config.rung,
            paused: self.paused,
            starting: self.building.is_some(),
            error: self.error.clone(),
            scene: self.scene.clone(),
            snapshot,
        };
        // Latest wins: drop an unread older update to make room.
        loop {
            match self.out.try_send(update) {
                Ok(()) => {
                    if let Some(w) = &self.waker {
                        (w.0)();
                    }
                    break;
                }
                Err(crossbeam_channel::TrySendError::Full(u)) => {
                    let _ = self.drop_rx.try_recv();
                    update = u;
                }
                Err(crossbeam_channel::TrySendError::Disconnected(_)) => break,
            }
        }
        self.dirty = false;
        self.last_sent = Some(Instant::now());
    }
}
