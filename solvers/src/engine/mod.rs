//! The run engine: snapshots, the `Solver` trait, the solvers the engine can build
//! ([`make_solver`]), and the background thread that drives one solver and talks to a front end over
//! channels ([`Engine`]).

mod analytic_solver;
#[allow(clippy::module_inception)]
mod engine;
mod factory;
pub mod insert_edit;
pub mod kinematic_stand_in;
mod snapshot;
mod solver;

pub use analytic_solver::{AnalyticSolver, silo_solid_volume};
pub use engine::{Command, Engine, EngineConfig, Factory, Update};
pub use factory::make_solver;
pub use snapshot::{Material, ParticleDot, Rung, Snapshot, Stage, VelocityGrid, WallProfile, WallSample};
pub use solver::{RunOptions, Solver};
#[cfg(test)]
mod engine_tests;
