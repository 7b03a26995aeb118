//! The run engine: snapshots, the `Solver` trait, and (later) the background thread that drives a
//! solver and talks to a front end over channels.

mod output;
mod snapshot;
mod solver;

pub use output::{discharge_csv, normal_pressure_at, summary_json, wall_pressure_csv, write_run_outputs};
pub use snapshot::{Material, ParticleDot, Rung, Snapshot, Stage, VelocityGrid, WallProfile, WallSample};
pub use solver::{RunOptions, Solver};
