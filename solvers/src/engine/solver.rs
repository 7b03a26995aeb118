//! The `Solver` trait every simulated rung implements, so the engine can drive any of them.

use std::time::Duration;

use super::snapshot::Snapshot;

/// A simulation that advances in small pieces and can show its state at any time.
pub trait Solver: Send {
    /// Advances the simulation for roughly `budget` of wall-clock time (at least one step).
    fn advance(&mut self, budget: Duration);
    /// The current state for drawing and output.
    fn snapshot(&self) -> Snapshot;
    /// True once the run has reached its end; `advance` then does nothing.
    fn finished(&self) -> bool;
}
