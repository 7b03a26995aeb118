//! `make_solver`: the one place that turns a rung name into a running solver. The FEM and DEM rungs
//! are wired in here as they land.

use super::analytic_solver::AnalyticSolver;
use super::snapshot::Rung;
use super::solver::{RunOptions, Solver};
use crate::scene::Scene;

/// Builds the solver of `rung` for `scene`, or says in one line why it cannot.
pub fn make_solver(rung: Rung, scene: &Scene, _options: &RunOptions) -> Result<Box<dyn Solver>, String> {
    match rung {
        Rung::Analytic => Ok(Box::new(AnalyticSolver::new(scene))),
        Rung::Fem => Err("the FEM rung is not built yet".into()),
        Rung::Dem => Err("the DEM rung is not built yet".into()),
    }
}
