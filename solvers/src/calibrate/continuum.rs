//! The continuum's side of the calibration: the Poisson's ratio with which the FEM's own layered
//! filling of the calibration column gives the particles' K (the FEM's K is not an input: it is
//! the elastic K₀ = ν / (1 − ν) of a laterally confined column, moved a little by the wall's
//! friction and by yield), and E from the constrained modulus.

use std::sync::atomic::AtomicBool;

use crate::scene::{Resolution, Scene};
use crate::solver::{RunOptions, Solver};

use super::CalibrateError;

/// The range the continuum's ν is kept in: 0.49 is a nearly incompressible solid (K₀ = 0.96),
/// beyond which the explicit step collapses.
pub const POISSON_RANGE: (f64, f64) = (0.05, 0.49);

/// A matched K within this of the target ends the search.
const K_TOLERANCE: f64 = 0.005;

/// Trials of the search at most.
const TRIALS: usize = 6;

/// Young's modulus from the constrained modulus M (Pa) and Poisson's ratio ν:
/// E = M (1 + ν)(1 − 2ν) / (1 − ν) (linear isotropic elasticity), Pa.
pub fn youngs_from_constrained(m: f64, nu: f64) -> f64 {
    m * (1.0 + nu) * (1.0 - 2.0 * nu) / (1.0 - nu)
}

/// The lateral pressure ratio of the FEM's filling of `column` (a calibration column) with
/// Poisson's ratio `nu`, at the FEM level `level`.
pub fn fem_lateral_ratio(
    column: &Scene,
    nu: f64,
    level: Resolution,
    stop: &AtomicBool,
) -> Result<f64, CalibrateError> {
    let mut s = column.clone();
    s.bulk.poisson_ratio = nu;
    let opts = RunOptions { resolution: Some(level), until_fraction: 0.0, discharge_time_s: None };
    let mut fem = crate::fem::FemSolver::new(&s, &opts).map_err(CalibrateError::Setup)?;
    let slice = std::time::Duration::from_millis(200);
    let done = crate::solver::advance_until_done::<()>(&mut fem, slice, stop, |_| Ok(()), |_| {});
    if done != Ok(true) {
        return Err(CalibrateError::Interrupted);
    }
    fem.snapshot().filling_state.map(|f| f.lateral_ratio).ok_or(CalibrateError::NoFillingState)
}

/// The ν in `POISSON_RANGE` whose FEM filling of `column` gives `k_target`, and the K it gives:
/// starting from Jaky's elastic K₀ = ν/(1 − ν), each trial rescales the FEM's own K(ν) ∝
/// ν/(1 − ν) onto the target. A target beyond the range's K gives the end of the range.
pub fn match_poisson(
    column: &Scene,
    k_target: f64,
    level: Resolution,
    stop: &AtomicBool,
) -> Result<(f64, f64), CalibrateError> {
    let clamp = |nu: f64| nu.clamp(POISSON_RANGE.0, POISSON_RANGE.1);
    let from_ratio = |x: f64| clamp(x / (1.0 + x));
    let mut nu = from_ratio(k_target);
    let mut best = (nu, f64::NAN);
    for _ in 0..TRIALS {
        let k = fem_lateral_ratio(column, nu, level, stop)?;
        if best.1.is_nan() || (k - k_target).abs() < (best.1 - k_target).abs() {
            best = (nu, k);
        }
        if (k - k_target).abs() < K_TOLERANCE {
            break;
        }
        // K ≈ c ν/(1 − ν): the trial's c, and the ν that puts c ν/(1 − ν) on the target
        let c = k / (nu / (1.0 - nu));
        let next = from_ratio(k_target / c);
        if next == nu {
            break;
        }
        nu = next;
    }
    Ok(best)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// E = M (1 + ν)(1 − 2ν)/(1 − ν): ν = 0.3 gives 0.743 M, ν = 0 gives M.
    #[test]
    fn youngs_modulus_from_the_constrained_modulus() {
        assert!((youngs_from_constrained(1e6, 0.3) - 1e6 * 1.3 * 0.4 / 0.7).abs() < 1e-6);
        assert_eq!(youngs_from_constrained(2e6, 0.0), 2e6);
    }
}
