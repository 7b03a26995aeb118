//! How fast the run on screen advances against the clock: simulated seconds per second of the
//! solver's wall-clock time, so that a user sees whether a what-if answer is seconds or hours away
//! and whether a classroom demonstration runs at least as fast as the real silo would empty.

use std::collections::VecDeque;

use siloscope_solvers::engine::Update;
use siloscope_solvers::snapshot::Stage;

/// The window the pace is measured over, s of solver wall-clock time: long enough to span many of
/// the engine's updates (one per frame, ~0.1 s), short enough to follow a change of stage (a
/// filling runs at another pace than a discharge).
pub const PACE_WINDOW_S: f64 = 2.0;

/// The shortest span a pace is computed from, s of solver time (below it, one update's jitter
/// would dominate).
pub const PACE_MIN_SPAN_S: f64 = 0.2;

/// The recent (solver wall time, simulated time) pairs of one run, in seconds.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Pace {
    /// The engine's run counter the samples belong to.
    generation: Option<u64>,
    samples: VecDeque<(f64, f64)>,
    done: bool,
}

impl Pace {
    /// Takes one engine update: a new run (another generation, or a clock that went back) starts
    /// the window afresh; analytic runs and runs being built carry no pace.
    pub fn observe(&mut self, u: &Update) {
        let s = &u.snapshot;
        let went_back = self.samples.back().is_some_and(|&(w, t)| s.wall_time_s < w || s.time_s < t);
        if self.generation != Some(u.generation) || went_back || u.starting || u.error.is_some() {
            self.generation = Some(u.generation);
            self.samples.clear();
        }
        self.done = s.stage == Stage::Done;
        if u.starting || u.error.is_some() || !s.wall_time_s.is_finite() || !s.time_s.is_finite() {
            return;
        }
        if self.samples.back().is_some_and(|&(w, _)| s.wall_time_s <= w) {
            return;
        }
        self.samples.push_back((s.wall_time_s, s.time_s));
        // keep one sample at or beyond the window's start, so the span stays near PACE_WINDOW_S
        while self.samples.len() > 2 && s.wall_time_s - self.samples[1].0 >= PACE_WINDOW_S {
            self.samples.pop_front();
        }
    }

    /// Simulated seconds per wall-clock second over the window; `None` before the window spans
    /// [`PACE_MIN_SPAN_S`] and once the run is done (its clock has stopped).
    pub fn ratio(&self) -> Option<f64> {
        let (&(w0, t0), &(w1, t1)) = (self.samples.front()?, self.samples.back()?);
        (!self.done && w1 - w0 >= PACE_MIN_SPAN_S).then(|| (t1 - t0) / (w1 - w0))
    }
}

/// "2.4× real time": whole above 10, one decimal above 1, two below, and in powers of ten below 0.01.
pub fn pace_label(ratio: f64) -> String {
    if ratio >= 10.0 {
        format!("{ratio:.0}× real time")
    } else if ratio >= 1.0 {
        format!("{ratio:.1}× real time")
    } else if ratio >= 0.01 {
        format!("{ratio:.2}× real time")
    } else {
        format!("{ratio:.1e}× real time")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use siloscope_solvers::scene::resolve_preset;
    use siloscope_solvers::snapshot::{Rung, Snapshot};

    fn update(generation: u64, wall: f64, sim: f64) -> Update {
        let mut snapshot = Snapshot::empty(Rung::Fem, "classroom");
        snapshot.stage = Stage::Discharge;
        snapshot.wall_time_s = wall;
        snapshot.time_s = sim;
        Update {
            generation,
            rung: Rung::Fem,
            paused: false,
            starting: false,
            error: None,
            scene: resolve_preset("classroom").unwrap(),
            snapshot,
        }
    }

    /// A run that simulates 0.5 s per wall second and then speeds up to 3 s per second shows
    /// 0.5× and then, once the window has passed over the change, 3×; the pace is the slope over
    /// the window, not the whole-run mean (which would still read below 3).
    #[test]
    fn the_pace_follows_the_recent_slope_of_simulated_against_wall_time() {
        let mut pace = Pace::default();
        assert_eq!(pace.ratio(), None);
        for i in 0..=30 {
            let w = 0.1 * i as f64;
            pace.observe(&update(1, w, 0.5 * w));
        }
        assert!((pace.ratio().unwrap() - 0.5).abs() < 1e-9);
        for i in 1..=30 {
            let w = 3.0 + 0.1 * i as f64;
            pace.observe(&update(1, w, 1.5 + 3.0 * (w - 3.0)));
        }
        assert!((pace.ratio().unwrap() - 3.0).abs() < 1e-9, "{:?}", pace.ratio());
    }

    /// A restart (a new generation, or the same one with its clock back at zero) forgets the old
    /// run: the first samples of the new one give no pace until they span 0.2 s.
    #[test]
    fn a_restart_starts_the_pace_afresh() {
        let mut pace = Pace::default();
        for i in 0..10 {
            pace.observe(&update(1, 0.1 * i as f64, 0.01 * i as f64));
        }
        assert!(pace.ratio().is_some());
        pace.observe(&update(2, 0.05, 0.2));
        assert_eq!(pace.ratio(), None);
        pace.observe(&update(2, 0.35, 0.5));
        assert!((pace.ratio().unwrap() - 1.0).abs() < 1e-9);
        pace.observe(&update(2, 0.1, 0.0));
        assert_eq!(pace.ratio(), None);
    }

    #[test]
    fn the_label_keeps_two_figures() {
        assert_eq!(pace_label(24.4), "24× real time");
        assert_eq!(pace_label(2.44), "2.4× real time");
        assert_eq!(pace_label(0.0312), "0.03× real time");
        assert_eq!(pace_label(0.00312), "3.1e-3× real time");
    }
}
