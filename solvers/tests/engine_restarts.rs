//! The engine under a front end that restarts it again and again (a slider dragged for minutes):
//! each restart builds the new solver on a helper thread, and an abandoned build must end with
//! its thread, its solver freed. Counted from the process itself (`/proc/self`), so this file
//! holds one test: other tests' threads would blur the count.

use std::time::{Duration, Instant};

use siloscope_solvers::engine::{Command, Engine, EngineConfig, Update};
use siloscope_solvers::scene::resolve_preset;
use siloscope_solvers::snapshot::Rung;

/// Threads of this process.
fn threads() -> usize {
    std::fs::read_dir("/proc/self/task").map(|d| d.count()).unwrap_or(0)
}

/// Resident memory of this process, bytes (`/proc/self/statm`, pages of 4 KiB).
fn resident_bytes() -> u64 {
    let statm = std::fs::read_to_string("/proc/self/statm").unwrap_or_default();
    statm.split_whitespace().nth(1).and_then(|p| p.parse::<u64>().ok()).unwrap_or(0) * 4096
}

fn wait_for(engine: &Engine, what: &str, pred: impl Fn(&Update) -> bool) -> Update {
    let t0 = Instant::now();
    loop {
        if let Some(u) = engine.wait(Duration::from_millis(20))
            && pred(&u)
        {
            return u;
        }
        assert!(t0.elapsed() < Duration::from_secs(20), "no update with {what} in 20 s");
    }
}

/// Waits until the process has `n` threads (the helper threads of finished builds exit a moment
/// after handing over their solver).
fn settle_to(n: usize) -> usize {
    let t0 = Instant::now();
    while threads() > n && t0.elapsed() < Duration::from_secs(10) {
        std::thread::sleep(Duration::from_millis(10));
    }
    threads()
}

/// A hundred restarts one after the other, each waited for, then a hundred sent at once: the
/// threads come back to the engine's one, the resident memory grows by less than a solver's
/// worth per ten restarts (a leaked FEM solver of the classroom is some hundreds of kB), and
/// quitting leaves the process with the threads it had before the engine.
#[test]
fn a_hundred_restarts_leave_no_thread_and_no_memory_behind() {
    if threads() == 0 {
        eprintln!("no /proc/self/task here: nothing to count");
        return;
    }
    let before = threads();
    let scene = resolve_preset("classroom").unwrap();
    let engine = Engine::start(scene, EngineConfig { rung: Rung::Fem, ..EngineConfig::default() });
    let first = wait_for(&engine, "a running solver", |u| !u.starting && u.snapshot.steps > 0);
    assert!(first.error.is_none(), "{:?}", first.error);
    let running = settle_to(before + 1);
    assert_eq!(running, before + 1, "the engine runs on one thread of its own");
    let mut generation = first.generation;
    let restart = |generation: &mut u64| {
        engine.send(Command::Restart);
        let g = *generation;
        let u = wait_for(&engine, "the restarted run", |u| {
            u.generation > g && !u.starting && u.snapshot.steps > 0
        });
        *generation = u.generation;
    };
    for _ in 0..10 {
        restart(&mut generation);
    }
    let rss0 = resident_bytes();
    for _ in 0..100 {
        restart(&mut generation);
    }
    assert_eq!(settle_to(running), running, "threads left after 100 restarts");
    for _ in 0..100 {
        engine.send(Command::Restart);
    }
    let g = generation;
    wait_for(&engine, "a run after the burst", |u| u.generation > g && !u.starting && u.snapshot.steps > 0);
    assert_eq!(settle_to(running), running, "threads left after a burst of 100 restarts");
    let grown = resident_bytes().saturating_sub(rss0);
    assert!(grown < 8 << 20, "resident memory grew by {} kB over 200 restarts", grown >> 10);
    engine.quit();
    assert_eq!(settle_to(before), before, "threads left after quitting");
}
