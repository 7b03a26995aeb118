//! A row of the bench: one case's cost and its error against one reference, and the difference of
//! two runs' wall pressures that several references are measured by.

use siloscope_solvers::engine::RunFigures;

/// What a case cost and how far it was from its reference.
#[derive(Clone)]
pub struct Row {
    /// The case's name, with the reference's where a case has several rows.
    pub label: String,
    /// Wall time of the case's run, s.
    pub wall_s: f64,
    /// The solver's steps.
    pub steps: u64,
    /// Element-steps per second (FEM), particle-steps per second (DEM), points per second (the
    /// analytic profiles).
    pub work_per_s: Option<f64>,
    /// The relative difference from the reference, a fraction (`None`: no error to give).
    pub error: Option<f64>,
    /// What the row is set against.
    pub reference: String,
    /// The figures behind the error.
    pub note: String,
}

/// The largest relative difference of the named levels' filling and steady discharge pressures
/// between two runs of one scene (`a` against the reference `b`).
pub fn level_difference(a: &RunFigures, b: &RunFigures) -> Option<f64> {
    a.levels
        .iter()
        .zip(&b.levels)
        .flat_map(|(x, y)| [(x.p_fill_kpa, y.p_fill_kpa), (x.p_discharge_mean_kpa, y.p_discharge_mean_kpa)])
        .filter_map(|(x, y)| Some((x? / y? - 1.0).abs()))
        .reduce(f64::max)
}
