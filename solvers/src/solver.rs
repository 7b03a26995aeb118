//! The `Solver` trait every simulated rung implements, so the engine can drive any of them.

use std::time::Duration;

use crate::snapshot::{FieldFrame, Snapshot};

/// A simulation that advances in small pieces and can show its state at any time.
pub trait Solver: Send {
    /// Advances the simulation for roughly `budget` of wall-clock time (at least one step).
    fn advance(&mut self, budget: Duration);
    /// The current state for drawing and output.
    fn snapshot(&self) -> Snapshot;
    /// True once the run has reached its end; `advance` then does nothing.
    fn finished(&self) -> bool;
    /// Simulated time, s: `snapshot().time_s` without building the snapshot (a rung whose
    /// snapshot is costly overrides it).
    fn time_s(&self) -> f64 {
        self.snapshot().time_s
    }
    /// The full state as a field (points, cells, quantities) for a viewer; `None` for a rung
    /// without one (the analytic rung).
    fn field(&self) -> Option<FieldFrame> {
        None
    }
}

/// How far and how finely to run a simulated rung.
#[derive(Debug, Clone, PartialEq)]
pub struct RunOptions {
    /// Overrides the scene's resolution level.
    pub resolution: Option<crate::scene::Resolution>,
    /// Stop once this discharged mass fraction is reached (0: filling and storage only).
    pub until_fraction: f64,
    /// Stop the discharge after this much simulated time, s after the outlet opened, whatever has
    /// left by then (`None`: no bound but the fraction and the solver's own limits). The bound of
    /// a what-if: a slow outlet (corn: 0.09 kg/s) would otherwise take minutes per case.
    pub discharge_time_s: Option<f64>,
}

impl Default for RunOptions {
    fn default() -> Self {
        RunOptions { resolution: None, until_fraction: 1.0, discharge_time_s: None }
    }
}
