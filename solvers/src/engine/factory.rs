//! `make_solver`: the one place that turns a rung name into a running solver. The FEM and DEM rungs
//! are wired in here.

use super::analytic_solver::AnalyticSolver;
use crate::scene::Scene;
use crate::snapshot::Rung;
use crate::solver::{RunOptions, SetupError, Solver};

/// Builds the solver of `rung` for `scene`, or says in one line why it cannot.
pub fn make_solver(rung: Rung, scene: &Scene, options: &RunOptions) -> Result<Box<dyn Solver>, SetupError> {
    match rung {
        Rung::Analytic => Ok(Box::new(AnalyticSolver::new(scene))),
        Rung::Fem => Ok(Box::new(crate::fem::FemSolver::new(scene, options)?)),
        Rung::Dem => Ok(Box::new(crate::dem::DemSolver::new(scene, options)?)),
    }
}
