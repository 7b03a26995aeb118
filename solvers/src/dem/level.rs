//! The DEM's resolution levels: which of the three standard shortcuts a level takes — a periodic
//! wedge instead of the full circle, a contact stiffness reduced from the real material's, and
//! coarse-grained bodies — wherever the scene does not state the choice itself. `fine` is the full
//! model; `coarse` is what a what-if answer can afford. Each shortcut's measured effect on the
//! discharge rate and the bulk density is in docs/validation.md (D1–D3).

use crate::analytic::discharge_rate::{BEVERLOO_C, BEVERLOO_K, STAGNANT_ANGLE_DEG, beverloo, rose_tanaka};
use crate::scene::{CoarseGrainOutlet, Numerics, ParticleMaterial, Resolution, Scene};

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
        Resolution::Coarse | Resolution::Live => 100.0,
    }
}

/// The modelled sector, degrees: the scene's `numerics.sector_angle_deg`, else the full circle at
/// fine and [`WEDGE_DEG`] below it.
pub fn sector_deg(num: &Numerics, level: Resolution) -> f64 {
    num.sector_angle_deg.unwrap_or(match level {
        Resolution::Fine => 360.0,
        Resolution::Medium | Resolution::Coarse | Resolution::Live => WEDGE_DEG,
    })
}

/// The factor the scene's shear moduli are divided by: 1 when the scene's moduli are already
/// reduced (`particles.stiffness_reduction` > 1, a choice the scene made), else the level's
/// (1 fine, 10 medium, 100 coarse).
pub fn stiffness_divisor(pm: &ParticleMaterial, level: Resolution) -> f64 {
    if pm.stiffness_reduction > 1.0 { 1.0 } else { level_stiffness_divisor(level) }
}

/// The pace the live level aims for, simulated s per wall s with the bed full: a 5 s discharge
/// watched in 20 s.
pub const LIVE_PACE: f64 = 0.25;

/// Cores the live level's pace is reckoned on (a classroom laptop's two).
pub const LIVE_CORES: f64 = 2.0;

/// Share of a second core's speed the step's parallel loops gain (two cores: 6.2·10⁶ sphere-steps/s
/// against 3.45·10⁶ on one, spheres-200-30 full circle).
pub const PARALLEL_EFFICIENCY: f64 = 0.9;

/// What the live level costs in accuracy, as measured on the classroom against its coarse level
/// (the same seed; the classroom's coarse level is its fine one, docs/validation.md D6), for the
/// live views' status line.
pub const LIVE_MEASURED_ERROR: &str =
    "on the classroom, rate within 1 % and wall pressures within 15 % of coarse (its seeds: 26 %)";

/// The smallest outlet, in coarse body diameters, the live level coarse-grains down to: the
/// classroom's spheres flowed without a jam at 5.8 (docs/validation.md D6), and arches grow
/// likely below five.
pub const LIVE_MIN_OUTLET_DIAMETERS: f64 = 5.5;

/// The coarse-graining factor: the scene's `numerics.coarse_grain_factor`, else 1 at fine and
/// medium; at coarse the first factor of [`COARSE_GRAIN_LADDER`] whose estimated cost
/// (`cost_s(f)`, s of one core to discharge [`BUDGET_FRACTION`] of the bed) is within
/// [`COARSE_BUDGET_S`] (the last one when none is); live, the first at least as coarse as the
/// coarse level's whose estimated pace (`pace(f)`, simulated s per wall s on [`LIVE_CORES`] with
/// the bed full) reaches [`LIVE_PACE`], among those whose outlet keeps
/// [`LIVE_MIN_OUTLET_DIAMETERS`] (`outlet_diameters(f)`), else the coarsest of those.
pub fn coarse_grain(
    num: &Numerics,
    level: Resolution,
    cost_s: impl Fn(f64) -> f64,
    pace: impl Fn(f64) -> f64,
    outlet_diameters: impl Fn(f64) -> f64,
) -> f64 {
    if let Some(f) = num.coarse_grain_factor {
        return f;
    }
    let by_budget = || {
        COARSE_GRAIN_LADDER
            .into_iter()
            .find(|&f| cost_s(f) <= COARSE_BUDGET_S)
            .unwrap_or(COARSE_GRAIN_LADDER[COARSE_GRAIN_LADDER.len() - 1])
    };
    match level {
        Resolution::Fine | Resolution::Medium => 1.0,
        Resolution::Coarse => by_budget(),
        Resolution::Live => {
            let least = by_budget();
            let open: Vec<f64> = COARSE_GRAIN_LADDER
                .into_iter()
                .filter(|&f| f >= least && (f == least || outlet_diameters(f) >= LIVE_MIN_OUTLET_DIAMETERS))
                .collect();
            open.iter().copied().find(|&f| pace(f) >= LIVE_PACE).unwrap_or(open[open.len() - 1])
        }
    }
}

/// The estimated pace of a run on [`LIVE_CORES`] with the bed full: simulated s per wall s for
/// `bodies` bodies of `spheres` spheres at a time step of `dt`, s.
pub fn live_pace(bodies: f64, spheres: usize, dt: f64) -> f64 {
    LIVE_CORES * PARALLEL_EFFICIENCY * body_steps_per_s(spheres) * dt / bodies.max(1.0)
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
    (d, outlet_d): (f64, f64),
    until_fraction: f64,
    discharge_time_s: Option<f64>,
) -> f64 {
    expected_filling_time(scene, d).0
        + expected_discharge_time(scene, (d, outlet_d), until_fraction, discharge_time_s)
}

/// The bodies' share of [`expected_simulated_time`], s: the time a full bed would cost as much
/// as the run — a layered filling's slabs at half weight, and the discharge at the mean share of
/// the bodies still in the silo, 1 − until_fraction / 2 (a full bed over the whole discharge
/// overestimated spheres-200-30's coarse run to 80 %, 97 s measured, by half).
pub fn expected_body_time(
    scene: &Scene,
    (d, outlet_d): (f64, f64),
    until_fraction: f64,
    discharge_time_s: Option<f64>,
) -> f64 {
    let left = 1.0 - 0.5 * until_fraction.clamp(0.0, 1.0);
    expected_filling_time(scene, d).1
        + left * expected_discharge_time(scene, (d, outlet_d), until_fraction, discharge_time_s)
}

/// The outlet diameter a DEM run of `scene` models for its grain d₁ (m) coarse-grained by `f`, m:
/// the scene's, widened by Beverloo's annulus k (f − 1) d₁ when `numerics.coarse_grain_outlet` is
/// `widened` ([`CoarseGrainOutlet`]), so that D' − k f d₁ = D − k d₁.
pub fn modelled_outlet(scene: &Scene, d1: f64, f: f64) -> f64 {
    let outlet = scene.geometry.outlet_diameter();
    match scene.numerics.coarse_grain_outlet {
        // Beverloo, Leniger & van de Velde 1961, eq. 1: W ∝ (D − k d)^2.5
        CoarseGrainOutlet::Widened if f > 1.0 => outlet + BEVERLOO_K * (f - 1.0) * d1,
        _ => outlet,
    }
}

/// The discharge of `until_fraction` of the bed at Beverloo's rate for grains of diameter `d`
/// through an outlet of `outlet_d`, m (capped at `discharge_time_s`), s; infinite when `d` closes
/// the outlet.
fn expected_discharge_time(
    scene: &Scene,
    (d, outlet_d): (f64, f64),
    until_fraction: f64,
    discharge_time_s: Option<f64>,
) -> f64 {
    let g = &scene.geometry;
    let f_rt = g.hopper_half_angle().map(|b| rose_tanaka(b, STAGNANT_ANGLE_DEG)).unwrap_or(1.0);
    let rate = beverloo(BEVERLOO_C, scene.bulk.density(), outlet_d, BEVERLOO_K, d) * f_rt;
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
        let cg = |level, cost: &dyn Fn(f64) -> f64| coarse_grain(&s.numerics, level, cost, |_| 1.0, |_| 10.0);
        assert_eq!(cg(Resolution::Fine, &|_| f64::INFINITY), 1.0);
        assert_eq!(cg(Resolution::Coarse, &|_| 0.0), 1.0);
        assert_eq!(cg(Resolution::Coarse, &|f| 600.0 / f.powi(4)), 1.4);
        assert_eq!(cg(Resolution::Coarse, &|f| 300.0 / f.powi(4)), 1.2);
        assert!((body_steps_per_s(3) - 1.8e6).abs() < 0.02e6);
        s.numerics.sector_angle_deg = Some(360.0);
        s.numerics.coarse_grain_factor = Some(1.0);
        assert_eq!(sector_deg(&s.numerics, Resolution::Coarse), 360.0);
        assert_eq!(coarse_grain(&s.numerics, Resolution::Coarse, |_| f64::INFINITY, |_| 0.0, |_| 9.0), 1.0);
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

    /// A coarse grain through the widened outlet keeps Beverloo's rate of the real grain through
    /// the scene's: the wheat silo's 6.2 mm clumps × 1.4 at its 60 mm outlet get 63.7 mm
    /// (60 + 1.5 × 0.4 × 6.2), and the rate through it equals the real grain's to rounding, where
    /// the scene's own outlet loses 17 % (the −21 % measured before the widening).
    #[test]
    fn a_coarse_grain_through_the_widened_outlet_keeps_beverloos_rate() {
        use crate::scene::CoarseGrainOutlet;
        let mut s = resolve_preset("wheat-200-60").unwrap();
        let (d1, f, rho) = (0.0062, 1.4, s.bulk.density());
        let widened = modelled_outlet(&s, d1, f);
        assert!((widened - (0.06 + 1.5 * 0.4 * 0.0062)).abs() < 1e-12, "{widened}");
        let w = |outlet: f64, d: f64| beverloo(BEVERLOO_C, rho, outlet, BEVERLOO_K, d);
        assert!((w(widened, f * d1) / w(0.06, d1) - 1.0).abs() < 1e-12);
        assert_eq!(modelled_outlet(&s, d1, 1.0), 0.06);
        s.numerics.coarse_grain_outlet = CoarseGrainOutlet::Real;
        assert_eq!(modelled_outlet(&s, d1, f), 0.06);
        assert!((w(0.06, f * d1) / w(0.06, d1) - 1.0 - coarse_grain_rate_bias(0.06, d1, f)).abs() < 1e-12);
    }

    /// The live level of the classroom: its coarse level (real 8 mm spheres in the 90° wedge, the
    /// scene's own moduli) coarse-grained × 1.4, the first factor whose estimated pace on two cores
    /// reaches a quarter of real time (× 1 gives 0.09, × 1.2 0.18, × 1.4 0.33) and whose widened
    /// outlet keeps 5.5 diameters (64.8 / 11.2 = 5.8); `run`'s coarse level is untouched. The
    /// wheat silo, already × 1.4 at coarse, can go no further and says so.
    #[test]
    fn the_live_level_paces_the_classroom_to_a_quarter_of_real_time() {
        use crate::dem::DemSetup;
        use crate::solver::RunOptions;
        let at = |preset: &str, level| {
            let opts = RunOptions { resolution: Some(level), until_fraction: 0.6, discharge_time_s: None };
            DemSetup::from_scene(&resolve_preset(preset).unwrap(), &opts).unwrap()
        };
        let (coarse, live) = (at("classroom", Resolution::Coarse), at("classroom", Resolution::Live));
        assert_eq!((coarse.coarse_grain, live.coarse_grain), (1.0, 1.4));
        assert_eq!((coarse.sector_fraction, live.sector_fraction), (0.25, 0.25));
        assert_eq!(coarse.params.dt / coarse.rayleigh_time_s, live.params.dt / live.rayleigh_time_s);
        assert!((live.outlet_diameter_m - 0.0648).abs() < 1e-9, "{}", live.outlet_diameter_m);
        let pace = |d: &DemSetup| live_pace(d.count as f64, 1, d.params.dt);
        assert!(pace(&coarse) < 0.11 && pace(&live) >= LIVE_PACE, "{} {}", pace(&coarse), pace(&live));
        assert!(!live.warnings.iter().any(|w| w.contains("live level")), "{:?}", live.warnings);
        let wheat = at("wheat-200-60", Resolution::Live);
        assert_eq!(wheat.coarse_grain, 1.4);
        assert!(
            wheat.warnings.iter().any(|w| w.contains("live level's estimated pace")),
            "{:?}",
            wheat.warnings
        );
    }

    /// The refusal of an oversized scene read as if coarse counted more bodies than fine (3.44·10⁸
    /// against 1.26·10⁸ for the classroom with 0.2 mm spheres, the two levels' messages alike):
    /// each level counts its own grain, the coarse one × 1.4, so the counts differ by 1.4³ and the
    /// message now names the grain and the sector it counted.
    #[test]
    fn an_oversized_scene_is_refused_with_the_grain_each_level_counts() {
        use crate::dem::DemSetup;
        use crate::solver::{RunOptions, SetupError};
        let mut s = resolve_preset("classroom").unwrap();
        if let Some(pm) = s.particles.as_mut() {
            pm.shape = crate::scene::ParticleShape::Sphere { radius_m: 0.0001 };
        }
        let refuse = |level| {
            let opts = RunOptions { resolution: Some(level), until_fraction: 0.8, discharge_time_s: None };
            match DemSetup::from_scene(&s, &opts) {
                Err(e @ SetupError::TooManyBodies { .. }) => e,
                other => panic!("{level:?}: {:?}", other.map(|d| d.count)),
            }
        };
        let (fine, coarse) = (refuse(Resolution::Fine), refuse(Resolution::Coarse));
        let SetupError::TooManyBodies { bodies: n_fine, coarse_grain: f_fine, .. } = fine else {
            unreachable!()
        };
        let SetupError::TooManyBodies { bodies: n_coarse, coarse_grain: f_coarse, .. } = coarse else {
            unreachable!()
        };
        assert_eq!((f_fine, f_coarse), (1.0, 1.4));
        // the classroom's bed in its 90° wedge at a solid fraction of 0.6, in bodies of 0.2 mm
        let expected = s.geometry.bed_volume() * 0.6 / (4.0 / 3.0 * std::f64::consts::PI * 1e-12) / 4.0;
        assert!((n_fine / expected - 1.0).abs() < 1e-3, "{n_fine} against {expected}");
        assert!((n_fine / n_coarse / 1.4f64.powi(3) - 1.0).abs() < 1e-3, "{n_fine} {n_coarse}");
        assert!(refuse(Resolution::Coarse).to_string().contains("0.28 mm (the grain × 1.4) in a 90° sector"));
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
