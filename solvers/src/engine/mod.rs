//! The run engine: snapshots, the `Solver` trait, and (later) the background thread that drives a
//! solver and talks to a front end over channels.

mod snapshot;
mod solver;

pub use snapshot::{Material, ParticleDot, Rung, Snapshot, Stage, VelocityGrid, WallProfile, WallSample};
pub use solver::{RunOptions, Solver};
