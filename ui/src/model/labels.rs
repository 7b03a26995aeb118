//! Labels that say what a figure on screen gives up or where it comes from, the same in both
//! front ends: a softened FEM, the DEM's live level, the FEM's imposed rate.

use siloscope_solvers::dem::level;
use siloscope_solvers::scene::{Resolution, Scene};
use siloscope_solvers::snapshot::{RateBasis, Rung, Snapshot};

/// "E × s" when the FEM runs with a reduced stiffness (`numerics.fem_stiffness_scale` below 1),
/// so that no figure on screen hides that its continuum is softer than the scene's solid.
pub fn stiffness_label(snap: &Snapshot) -> Option<String> {
    snap.metrics.fem().map(|m| m.stiffness_scale).filter(|s| *s < 1.0).map(|s| format!("E × {s}"))
}

/// For the DEM at the live level, what it gives up for its pace: "live: grain × 1.4" (the
/// short form, for the status line's first row) and, in the long form, the error measured on the
/// classroom against its coarse level (`dem::level`), so that no figure on screen hides that it
/// is not the model `run` runs; `None` otherwise.
pub fn level_label(rung: Rung, scene: &Scene, snap: &Snapshot, long: bool) -> Option<String> {
    let m =
        snap.metrics.dem().filter(|_| rung == Rung::Dem && scene.numerics.resolution == Resolution::Live)?;
    let short = format!("live: grain × {:.1}", m.model.coarse_grain_factor);
    Some(if long { format!("{short} ({})", level::LIVE_MEASURED_ERROR) } else { short })
}

/// For the FEM, where its discharge rate comes from ("rate imposed (arch)" under the default
/// outlet, "rate predicted" with `numerics.fem_outlet = "free"`), so that an imposed rate is never
/// read as a prediction; `None` for the other rungs, whose basis does not change.
pub fn rate_label(rung: Rung, scene: &Scene) -> Option<(&'static str, bool)> {
    (rung == Rung::Fem).then(|| {
        let basis = rung.rate_basis(scene);
        (basis.label(), basis == RateBasis::ImposedArch)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use siloscope_solvers::scene::{FemOutlet, resolve_preset};

    /// The FEM's status names where its rate comes from: imposed (and marked) under the default
    /// arch outlet, predicted with a free outlet; the other rungs' basis never changes, so they
    /// show nothing.
    #[test]
    fn the_fem_status_says_whether_its_rate_is_imposed() {
        let mut scene = resolve_preset("classroom").unwrap();
        assert_eq!(rate_label(Rung::Fem, &scene), Some(("rate imposed (arch)", true)));
        assert_eq!(rate_label(Rung::Dem, &scene), None);
        assert_eq!(rate_label(Rung::Analytic, &scene), None);
        scene.numerics.fem_outlet = FemOutlet::Free;
        assert_eq!(rate_label(Rung::Fem, &scene), Some(("rate predicted", false)));
    }
}
