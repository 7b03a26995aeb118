//! The DEM's resolution levels: which of the three standard shortcuts a level takes — a periodic
//! wedge instead of the full circle, a contact stiffness reduced from the real material's, and
//! coarse-grained bodies — wherever the scene does not state the choice itself. `fine` is the full
//! model; `coarse` is what a what-if answer can afford. Each shortcut's measured effect on the
//! discharge rate and the bulk density is in docs/validation.md (D1–D3).

use crate::analytic::discharge_rate::{BEVERLOO_C, BEVERLOO_K, STAGNANT_ANGLE_DEG, beverloo, rose_tanaka};
use crate::scene::{Numerics, ParticleMaterial, Resolution, Scene};

/// The wedge the medium and coarse levels run, degrees: it moved the spheres-200-30 rate by
/// −2.1 % against the full circle, and its empty core (bodies keep d / (2 sin 45°) from the axis,
/// their own periodic images) is a tenth of an eight-diameter outlet's radius; a 30° wedge of the
/// same scene jammed.
pub const WEDGE_DEG: f64 = 90.0;

/// The coarse-graining factors the coarse level tries, smallest first (at these silos' outlets of
/// 8–10 grain diameters, 1.2 already moves the rate by 9 % and 1.4 by 17 %: the ladder stops there).
pub const COARSE_GRAIN_LADDER: [f64; 3] = [1.0, 1.2, 1.4];

/// The coarse level's budget, s of one core: a what-if answer within about three minutes.
pub const COARSE_BUDGET_S: f64 = 180.0;

/// The discharged fraction the budget is reckoned to: the coarse level's choice belongs to the
/// scene, not to one run's `--until`.
pub const BUDGET_FRACTION: f64 = 0.8;

/// Sphere-steps per second of one core, measured on the spheres-200-30 wedge (3.4·10⁶; three-sphere
/// wheat clumps ran 1.8·10⁶ body-steps/s, which [`body_steps_per_s`] reproduces).
pub const SPHERE_STEPS_PER_S: f64 = 3.4e6;

/// Body-steps per second of one core for bodies of `spheres` spheres: a clump's extra spheres each
/// add 45 % of a sphere's cost (their pairs share the body's neighbour list).
pub fn body_steps_per_s(spheres: usize) -> f64 {
    SPHERE_STEPS_PER_S / (1.0 + 0.45 * (spheres.max(1) - 1) as f64)
}

/// Divisor of real shear moduli at each level: the Rayleigh step grows as its square root, and
/// overlaps stay under ~1 % of the radius in these silos at 100 (docs/numerics.md §2.3).
fn level_stiffness_divisor(level: Resolution) -> f64 {
    match level {
        Resolution::Fine => 1.0,
        Resolution::Medium => 10.0,
        Resolution::Coarse => 100.0,
    }
}

/// The modelled sector, degrees: the scene's `numerics.sector_angle_deg`, else the full circle at
/// fine and [`WEDGE_DEG`] below it.
pub fn sector_deg(num: &Numerics, level: Resolution) -> f64 {
    num.sector_angle_deg.unwrap_or(match level {
        Resolution::Fine => 360.0,
        Resolution::Medium | Resolution::Coarse => WEDGE_DEG,
    })
}

/// The factor the scene's shear moduli are divided by: 1 when the scene's moduli are already
/// reduced (`particles.stiffness_reduction` > 1, a choice the scene made), else the level's
/// (1 fine, 10 medium, 100 coarse).
pub fn stiffness_divisor(pm: &ParticleMaterial, level: Resolution) -> f64 {
    if pm.stiffness_reduction > 1.0 { 1.0 } else { level_stiffness_divisor(level) }
}

/// The coarse-graining factor: the scene's `numerics.coarse_grain_factor`, else 1 at fine and
/// medium, and at coarse the first factor of [`COARSE_GRAIN_LADDER`] whose estimated cost
/// (`cost_s(f)`, s of one core to discharge [`BUDGET_FRACTION`] of the bed) is within
/// [`COARSE_BUDGET_S`] (the last one when none is).
pub fn coarse_grain(num: &Numerics, level: Resolution, cost_s: impl Fn(f64) -> f64) -> f64 {
    if let Some(f) = num.coarse_grain_factor {
        return f;
    }
    match level {
        Resolution::Fine | Resolution::Medium => 1.0,
        Resolution::Coarse => COARSE_GRAIN_LADDER
            .into_iter()
            .find(|&f| cost_s(f) <= COARSE_BUDGET_S)
            .unwrap_or(COARSE_GRAIN_LADDER[COARSE_GRAIN_LADDER.len() - 1]),
    }
}

/// Free-fall times of a slab's height a layered filling takes per slab, landing and calming
/// included (measured 2.3 on the flat model silo's 2 d slabs: docs/validation.md D4).
pub const SLAB_FALLS: f64 = 2.3;

/// Simulated time the filling and storage are expected to take for bodies of diameter `d`, m,
/// and the share of it the bodies' cost counts (a layered filling's bed grows from none, so its
/// slabs weigh half): (s, s). The pour of the whole packing at once takes three free falls from
/// the top of the bed (measured 0.4–0.6 s on the wheat silos); slabs take `SLAB_FALLS` free falls
/// of a slab's height each, and storage two free falls of the bed's.
pub fn expected_filling_time(scene: &Scene, d: f64) -> (f64, f64) {
    let g = &scene.geometry;
    let fall = |h: f64| (2.0 * h / crate::scene::GRAVITY).sqrt();
    let layers = scene.numerics.dem_fill_layers;
    if layers == 1 {
        let pour = 3.0 * fall(g.surface_z());
        return (pour, pour);
    }
    // the loose packing the slabs are cut from is 0.6 / FILL_FRACTION times the bed's height
    let loose = g.surface_z() * 0.6 / super::filling::FILL_FRACTION;
    let slabs = super::filling::slab_count(layers, loose, d) as f64;
    let fill = slabs * SLAB_FALLS * fall(loose / slabs);
    let storage = 2.0 * fall(g.surface_z());
    (fill + storage, 0.5 * fill + storage)
}

/// Simulated time the run is expected to take, s: the filling and storage
/// ([`expected_filling_time`]) and the discharge of `until_fraction` of the bed at Beverloo's rate
/// for grains of diameter `d` (capped at `discharge_time_s`); infinite when `d` closes the outlet.
pub fn expected_simulated_time(
    scene: &Scene,
    d: f64,
    until_fraction: f64,
    discharge_time_s: Option<f64>,
) -> f64 {
    expected_filling_time(scene, d).0 + expected_discharge_time(scene, d, until_fraction, discharge_time_s)
}

/// The bodies' share of [`expected_simulated_time`], s: the time a full bed would cost as much
/// as the run — a layered filling's slabs at half weight, and the discharge at the mean share of
/// the bodies still in the silo, 1 − until_fraction / 2 (a full bed over the whole discharge
/// overestimated spheres-200-30's coarse run to 80 %, 97 s measured, by half).
pub fn expected_body_time(scene: &Scene, d: f64, until_fraction: f64, discharge_time_s: Option<f64>) -> f64 {
    let left = 1.0 - 0.5 * until_fraction.clamp(0.0, 1.0);
    expected_filling_time(scene, d).1
        + left * expected_discharge_time(scene, d, until_fraction, discharge_time_s)
}

/// The discharge of `until_fraction` of the bed at Beverloo's rate for grains of diameter `d`
/// (capped at `discharge_time_s`), s; infinite when `d` closes the outlet.
fn expected_discharge_time(scene: &Scene, d: f64, until_fraction: f64, discharge_time_s: Option<f64>) -> f64 {
    let g = &scene.geometry;
    let f_rt = g.hopper_half_angle().map(|b| rose_tanaka(b, STAGNANT_ANGLE_DEG)).unwrap_or(1.0);
    let rate = beverloo(BEVERLOO_C, scene.bulk.density(), g.outlet_diameter(), BEVERLOO_K, d) * f_rt;
    let mass = until_fraction.clamp(0.0, 1.0) * g.bed_volume() * scene.bulk.density();
    let discharge = if mass <= 0.0 {
        0.0
    } else if rate > 0.0 {
        mass / rate
    } else {
        f64::INFINITY
    };
    discharge_time_s.map_or(discharge, |t| discharge.min(t))
}

/// Beverloo's prediction of what coarse-graining by `f` does to the rate, as a fraction (negative:
/// slower): the empty annulus k d grows with the grain, so
/// W(f d) / W(d) − 1 = ((D − k f d) / (D − k d))^2.5 − 1 (Beverloo, Leniger & van de Velde 1961,
/// Chem. Eng. Sci. 15:260, eq. 1); −1 once the coarse grains close the outlet.
pub fn coarse_grain_rate_bias(outlet_d: f64, d: f64, f: f64) -> f64 {
    let (real, coarse) = (outlet_d - BEVERLOO_K * d, outlet_d - BEVERLOO_K * f * d);
    if real <= 0.0 { 0.0 } else { (coarse.max(0.0) / real).powf(2.5) - 1.0 }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::resolve_preset;

    /// The levels fill in only what the scene leaves open: a stated wedge and factor are kept at
    /// every level, an unset one follows the level (full circle and real grains at fine).
    #[test]
    fn a_level_chooses_only_what_the_scene_leaves_open() {
        let mut s = resolve_preset("wheat-200-60").unwrap();
        let pm = s.particles.clone().unwrap();
        assert_eq!(sector_deg(&s.numerics, Resolution::Fine), 360.0);
        assert_eq!(sector_deg(&s.numerics, Resolution::Coarse), 90.0);
        assert_eq!(stiffness_divisor(&pm, Resolution::Coarse), 100.0);
        assert_eq!(coarse_grain(&s.numerics, Resolution::Fine, |_| f64::INFINITY), 1.0);
        assert_eq!(coarse_grain(&s.numerics, Resolution::Coarse, |_| 0.0), 1.0);
        assert_eq!(coarse_grain(&s.numerics, Resolution::Coarse, |f| 600.0 / f.powi(4)), 1.4);
        assert_eq!(coarse_grain(&s.numerics, Resolution::Coarse, |f| 300.0 / f.powi(4)), 1.2);
        assert!((body_steps_per_s(3) - 1.8e6).abs() < 0.02e6);
        s.numerics.sector_angle_deg = Some(360.0);
        s.numerics.coarse_grain_factor = Some(1.0);
        assert_eq!(sector_deg(&s.numerics, Resolution::Coarse), 360.0);
        assert_eq!(coarse_grain(&s.numerics, Resolution::Coarse, |_| f64::INFINITY), 1.0);
        let classroom = resolve_preset("classroom").unwrap();
        assert_eq!(stiffness_divisor(classroom.particles.as_ref().unwrap(), Resolution::Fine), 1.0);
    }

    /// `--resolution fine` on a preset whose own level is coarse shrank the grains: the factor was
    /// the level's multiplier over the preset's (1 / 2), so the "full model" of a wheat silo ran
    /// clumps half the paper's size, eight times as many. Fine is the real grain in the full
    /// circle at the scene's stiffness; coarse the wedge, the budget's factor and moduli / 100.
    #[test]
    fn fine_runs_the_real_grain_in_the_full_circle() {
        use crate::dem::DemSetup;
        use crate::solver::RunOptions;
        let s = resolve_preset("wheat-200-60").unwrap();
        let at = |level| {
            let opts = RunOptions { resolution: Some(level), until_fraction: 0.8, discharge_time_s: None };
            DemSetup::from_scene(&s, &opts).unwrap()
        };
        let fine = at(Resolution::Fine);
        assert_eq!((fine.coarse_grain, fine.sector_fraction, fine.stiffness_reduction), (1.0, 1.0, 1.0));
        assert!((fine.particle_diameter_m - 0.0062).abs() < 0.0001, "{}", fine.particle_diameter_m);
        let coarse = at(Resolution::Coarse);
        assert_eq!((coarse.sector_fraction, coarse.stiffness_reduction), (0.25, 100.0));
        assert!(coarse.coarse_grain > 1.0);
        // the wedge holds a quarter of the bodies of the same grains' full circle
        let medium = at(Resolution::Medium);
        assert_eq!(medium.coarse_grain, 1.0);
        assert!((medium.count as f64 / fine.count as f64 - 0.25).abs() < 0.001);
    }

    /// Beverloo's annulus: spheres-200-30's 7 mm spheres at its 60 mm outlet coarse-grained by 1.2 lose
    /// 1 − (47.4 / 49.5)^2.5 = 10.3 % of their rate (the measured ladder: 9.1 %), and grains that
    /// close the outlet lose all of it.
    #[test]
    fn coarse_graining_costs_the_rate_beverloos_annulus_predicts() {
        let bias = coarse_grain_rate_bias(0.06, 0.007, 1.2);
        assert!((bias - ((0.0474f64 / 0.0495).powf(2.5) - 1.0)).abs() < 1e-12);
        assert!((bias + 0.1025).abs() < 1e-3, "{bias}");
        assert_eq!(coarse_grain_rate_bias(0.06, 0.007, 1.0), 0.0);
        assert_eq!(coarse_grain_rate_bias(0.06, 0.007, 10.0), -1.0);
    }
}
