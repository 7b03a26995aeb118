//! The run engine: snapshots, the `Solver` trait, the solvers the engine can build
//! ([`make_solver`]), run outputs, and the background thread that drives one solver and talks to a
//! front end over channels ([`Engine`]).

mod analytic_solver;
#[allow(clippy::module_inception)]
mod engine;
mod factory;
pub mod field;
mod figures;
pub mod insert_edit;
mod output;
mod run_files;
mod snapshot;
mod solver;

pub use analytic_solver::AnalyticSolver;
pub use engine::{Command, Engine, EngineConfig, Factory, Update};
pub use factory::make_solver;
pub use figures::{FlowChannelHeight, LevelFigures, PeakRatio, RunFigures};
pub use output::{
    RUN_OUTPUT_FILES, clear_run_outputs, discharge_csv, normal_pressure_at, summary_json, tracers_csv,
    wall_pressure_csv, write_atomically, write_run_outputs,
};
pub use run_files::RunCurves;
pub use snapshot::{
    EndReason, Material, ParticleDot, RateBasis, Rung, Snapshot, Stage, TracerDot, VelocityGrid, WallProfile,
    WallSample,
};
pub use solver::{RunOptions, Solver};

#[cfg(test)]
mod engine_tests;
