//! Tests of the engine thread: quitting promptly in every state, latest-wins updates, restarts.

use std::time::{Duration, Instant};

use super::*;
use crate::scene::{Scene, insert_edit, resolve_preset};
use crate::snapshot::{Rung, Snapshot, Stage};
use crate::solver::{RunOptions, SetupError, Solver};

/// A solver that takes 50 ms of wall-clock time per `advance`, whatever the budget.
struct SlowSolver {
    snapshot: Snapshot,
}

impl Solver for SlowSolver {
    fn advance(&mut self, _budget: Duration) {
        std::thread::sleep(Duration::from_millis(50));
        self.snapshot.steps += 1;
        self.snapshot.time_s += 0.001;
    }
    fn snapshot(&self) -> Snapshot {
        self.snapshot.clone()
    }
    fn finished(&self) -> bool {
        false
    }
}

fn slow_factory(rung: Rung, scene: &Scene, _o: &RunOptions) -> Result<Box<dyn Solver>, SetupError> {
    Ok(Box::new(SlowSolver { snapshot: Snapshot::empty(rung, &scene.name) }))
}

/// A factory that takes 2 s to build its solver (a big FEM mesh, say).
fn slow_build_factory(rung: Rung, scene: &Scene, o: &RunOptions) -> Result<Box<dyn Solver>, SetupError> {
    std::thread::sleep(Duration::from_secs(2));
    slow_factory(rung, scene, o)
}

fn classroom() -> Scene {
    resolve_preset("classroom").unwrap()
}

fn config() -> EngineConfig {
    EngineConfig { rung: Rung::Fem, ..EngineConfig::default() }
}

fn wait_for(engine: &Engine, pred: impl Fn(&Update) -> bool) -> Update {
    let t0 = Instant::now();
    loop {
        if let Some(u) = engine.wait(Duration::from_millis(50))
            && pred(&u)
        {
            return u;
        }
        assert!(t0.elapsed() < Duration::from_secs(5), "no matching update in 5 s");
    }
}

#[test]
fn quit_joins_under_200_ms_while_running_a_slow_solver() {
    let engine = Engine::start_with(classroom(), config(), slow_factory);
    wait_for(&engine, |u| u.snapshot.steps >= 2);
    let took = engine.quit();
    assert!(took < Duration::from_millis(200), "quit took {took:?}");
}

#[test]
fn quit_joins_under_200_ms_when_paused_idle_or_building() {
    // Paused.
    let engine = Engine::start_with(classroom(), config(), slow_factory);
    engine.send(Command::Pause);
    wait_for(&engine, |u| u.paused);
    let took = engine.quit();
    assert!(took < Duration::from_millis(200), "paused: quit took {took:?}");
    // Finished (the analytic rung is done at once).
    let engine = Engine::start(classroom(), EngineConfig::default());
    wait_for(&engine, |u| u.snapshot.stage == Stage::Done);
    std::thread::sleep(Duration::from_millis(150));
    let took = engine.quit();
    assert!(took < Duration::from_millis(200), "idle: quit took {took:?}");
    // While the solver is still being built.
    let engine = Engine::start_with(classroom(), config(), slow_build_factory);
    wait_for(&engine, |u| u.starting);
    let took = engine.quit();
    assert!(took < Duration::from_millis(200), "building: quit took {took:?}");
    // Dropping without quit joins too.
    let t0 = Instant::now();
    drop(Engine::start_with(classroom(), config(), slow_factory));
    assert!(t0.elapsed() < Duration::from_millis(250));
}

#[test]
fn updates_arrive_at_most_at_the_frame_rate_and_latest_wins() {
    let cfg = EngineConfig {
        frame_period: Duration::from_millis(100),
        advance_budget: Duration::from_millis(1),
        ..config()
    };
    let engine = Engine::start_with(classroom(), cfg, slow_factory);
    wait_for(&engine, |u| u.snapshot.steps >= 1);
    // Don't read for a while: the engine must not block, and only the newest update is kept.
    std::thread::sleep(Duration::from_millis(600));
    let u = engine.latest().expect("an update");
    assert!(u.snapshot.steps >= 4, "the solver kept running while unread: {} steps", u.snapshot.steps);
    assert!(engine.latest().is_none(), "only one update is kept");
    let t0 = Instant::now();
    let mut n = 0;
    while t0.elapsed() < Duration::from_millis(1000) {
        if engine.wait(Duration::from_millis(20)).is_some() {
            n += 1;
        }
    }
    assert!(n <= 12, "{n} updates in 1 s at a 100 ms frame period");
}

/// A factory whose simulated rungs cannot run the scene (a FEM mesh over its cap, a DEM without
/// particles).
fn refusing_factory(rung: Rung, scene: &Scene, o: &RunOptions) -> Result<Box<dyn Solver>, SetupError> {
    match rung {
        Rung::Analytic => super::make_solver(rung, scene, o),
        Rung::Fem => Err(SetupError::MeshElements { scene: scene.name.clone(), elements: 10, cap: 5 }),
        Rung::Dem => Err(SetupError::NoParticles { scene: scene.name.clone() }),
    }
}

#[test]
fn a_rung_that_cannot_run_reports_why_and_analytic_runs() {
    let engine = Engine::start_with(classroom(), config(), refusing_factory);
    let u = wait_for(&engine, |u| u.error.is_some());
    let fem_error = SetupError::MeshElements { scene: "classroom".into(), elements: 10, cap: 5 };
    assert_eq!(u.error, Some(fem_error.to_string()));
    engine.send(Command::SetRung(Rung::Analytic));
    let u = wait_for(&engine, |u| u.rung == Rung::Analytic && !u.starting);
    assert!(u.error.is_none());
    assert_eq!(u.snapshot.stage, Stage::Done);
    assert!(!u.snapshot.wall_now.samples.is_empty());
    engine.send(Command::SetRung(Rung::Dem));
    let u = wait_for(&engine, |u| u.error.is_some());
    assert_eq!(u.error.as_deref(), Some("classroom: scene has no [particles] section"));
}

/// The real FEM rung through the real factory: it builds for the classroom scene and steps.
#[test]
fn the_fem_rung_runs_in_the_engine() {
    let engine = Engine::start(classroom(), config());
    let u = wait_for(&engine, |u| u.error.is_some() || u.snapshot.steps > 0);
    assert!(u.error.is_none(), "{:?}", u.error);
    assert_eq!(u.rung, Rung::Fem);
    assert!(u.snapshot.time_step_s > 0.0);
}

/// The front end edits the insert on its own scene (`insert_edit` keeps it valid and clamps it)
/// and sends the scene: each edit restarts the run on exactly that scene.
#[test]
fn an_insert_edited_by_the_front_end_restarts_the_run_on_that_scene() {
    let mut scene = classroom();
    let engine = Engine::start(scene.clone(), EngineConfig::default());
    let first = wait_for(&engine, |u| !u.starting);
    assert!(first.scene.geometry.insert.is_none());
    let mut remembered = None;
    assert!(insert_edit::set_insert_enabled(&mut scene, true, &mut remembered));
    engine.send(Command::SetScene(Box::new(scene.clone())));
    let u = wait_for(&engine, |u| u.scene.geometry.insert.is_some() && !u.starting);
    assert!(u.generation > first.generation);
    let h0 = u.scene.geometry.insert.as_ref().unwrap().height_m;
    assert!(insert_edit::set_insert_height(&mut scene, h0 + 0.05));
    assert!(insert_edit::set_insert_diameter(&mut scene, 0.08));
    engine.send(Command::SetScene(Box::new(scene.clone())));
    let u = wait_for(&engine, |u| {
        u.scene.geometry.insert.as_ref().is_some_and(|i| (i.diameter_m - 0.08).abs() < 1e-9) && !u.starting
    });
    assert_eq!(u.scene, scene, "the engine runs the scene it was sent");
    assert!(insert_edit::scene_is_valid(&u.scene));
    assert!(insert_edit::set_insert_height(&mut scene, 1e6));
    assert!(insert_edit::scene_is_valid(&scene), "a huge height is clamped");
    engine.send(Command::SetScene(Box::new(scene.clone())));
    let u = wait_for(&engine, |u| u.scene.geometry.insert.as_ref().is_some_and(|i| i.height_m > h0 + 0.06));
    assert_eq!(u.scene, scene);
}

#[test]
fn restart_and_scene_switch_start_new_runs() {
    let engine = Engine::start_with(classroom(), config(), slow_factory);
    let first = wait_for(&engine, |u| u.snapshot.steps >= 2);
    engine.send(Command::Restart);
    let u = wait_for(&engine, |u| u.generation > first.generation);
    assert!(u.snapshot.steps < first.snapshot.steps + 2, "the run starts again");
    let other = resolve_preset("edinburgh-flat").unwrap();
    engine.send(Command::SetScene(Box::new(other)));
    let u = wait_for(&engine, |u| u.scene.name == "edinburgh-flat");
    assert_eq!(u.snapshot.preset, "edinburgh-flat");
    engine.send(Command::Pause);
    let paused = wait_for(&engine, |u| u.paused);
    std::thread::sleep(Duration::from_millis(200));
    let later = engine.latest().unwrap_or(paused.clone());
    assert!(later.snapshot.steps <= paused.snapshot.steps + 1, "paused runs do not advance");
    engine.send(Command::Resume);
    wait_for(&engine, |u| !u.paused && u.snapshot.steps > paused.snapshot.steps + 1);
}

/// A solver that records the budget of each `advance` and takes about 1 ms per call.
struct BudgetRecorder {
    snapshot: Snapshot,
    budgets: std::sync::Arc<std::sync::Mutex<Vec<Duration>>>,
}

impl Solver for BudgetRecorder {
    fn advance(&mut self, budget: Duration) {
        self.budgets.lock().unwrap().push(budget);
        std::thread::sleep(Duration::from_millis(1));
        self.snapshot.steps += 1;
    }
    fn snapshot(&self) -> Snapshot {
        self.snapshot.clone()
    }
    fn finished(&self) -> bool {
        false
    }
}

static BUDGETS: std::sync::OnceLock<std::sync::Arc<std::sync::Mutex<Vec<Duration>>>> =
    std::sync::OnceLock::new();

fn recording_factory(rung: Rung, scene: &Scene, _o: &RunOptions) -> Result<Box<dyn Solver>, SetupError> {
    let budgets = BUDGETS.get_or_init(Default::default).clone();
    Ok(Box::new(BudgetRecorder { snapshot: Snapshot::empty(rung, &scene.name), budgets }))
}

/// The window drew a frame every 65 ms although the engine's frame period is 33 ms: each
/// `advance` took its whole 15 ms budget, so an update went out only at the next multiple of it
/// past the period, and the window then waited 33 ms more. The engine gives an `advance` no more
/// than the time left until the next update, and calls the front end's waker after each update,
/// with the update already in the channel.
#[test]
fn an_update_wakes_the_front_end_and_no_advance_outlasts_the_frame_period() {
    let engine = Engine::start_with(classroom(), config(), recording_factory);
    let wakes = std::sync::Arc::new(std::sync::atomic::AtomicUsize::new(0));
    let counter = wakes.clone();
    engine.send(Command::WakeOnUpdate(Waker(std::sync::Arc::new(move || {
        counter.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
    }))));
    let t0 = Instant::now();
    while wakes.load(std::sync::atomic::Ordering::SeqCst) < 5 {
        assert!(t0.elapsed() < Duration::from_secs(5), "no wake in 5 s");
        std::thread::sleep(Duration::from_millis(5));
    }
    assert!(engine.latest().is_some(), "a wake comes with an update to read");
    engine.quit();
    let budgets = BUDGETS.get().unwrap().lock().unwrap().clone();
    let full = EngineConfig::default().advance_budget;
    assert!(budgets.iter().all(|b| *b <= full), "{budgets:?}");
    assert!(budgets.iter().any(|b| *b < full - Duration::from_millis(1)), "{budgets:?}");
}
