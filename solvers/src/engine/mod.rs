//! The run engine: the solvers it can build ([`make_solver`]), the analytic rung as a solver, run
//! outputs and their comparison ([`RunComparison`]), and the background thread that drives one solver and talks to a
//! front end over channels ([`Engine`]).

mod analytic_solver;
mod compare;
#[allow(clippy::module_inception)]
mod engine;
mod factory;
mod figures;
mod output;
mod run_files;

pub use analytic_solver::AnalyticSolver;
pub use compare::{
    Band, BandFigures, BandRow, CYLINDER_BANDS, HOPPER_BANDS, RunComparison, band_mean, comparison_bands,
    surface_after,
};
pub use engine::{Command, Engine, EngineConfig, Factory, Update, Waker};
pub use factory::make_solver;
pub use figures::{FlowChannelHeight, LevelFigures, PeakRatio, RunFigures};
pub use output::{
    RUN_OUTPUT_FILES, bed_state_csv, clear_run_outputs, discharge_csv, summary_json, tracers_csv,
    wall_pressure_csv, write_atomically, write_run_outputs,
};
pub use run_files::{RunCurves, RunFileError};

#[cfg(test)]
mod engine_tests;
