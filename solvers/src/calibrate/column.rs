//! The calibration's particle tests, at the scene's DEM level and with its filling, on the
//! scene's own particles (docs/numerics.md §2.12):
//!
//! 1. The settled column — a flat-bottomed cylinder of the scene's radius filled to its fill height
//!    above the transition: K = p_h / σ̄_v and the mobilised wall friction p_w / p_h
//!    (`probes::filling_state`), and the bed's bulk density.
//! 2. Its compaction: gravity raised to `GRAVITY_STEP` g, as in a centrifuge; the section's mean
//!    vertical stress change over the middle half over the strain between two layers of bodies
//!    there is the constrained modulus M.
//! 3. The wall in flow: the column's outlet opened; over the bands whose solid slides down the wall
//!    (at least half the fastest band's slip) the friction the flow mobilises, p_w / p_h — the
//!    continuum's discharge wall friction.
//! 4. The heap: the same bodies poured from a central stream onto a floor without wall, of a
//!    fixed radius (ISO 4324's fixed-base heap, the poured angle of repose of DEM calibration
//!    practice); the excess runs off its rim and the heap stands at its angle of repose, read
//!    from the slope of its surface.

use std::collections::HashMap;
use std::sync::atomic::{AtomicBool, Ordering};

use crate::dem::DemSolver;
use crate::dem::filling::InsertionVolume;
use crate::dem::stress::{StressGrid, mobilised_friction_deg};
use crate::dem::system::ParticleSystem;
use crate::dem::walls::WallKind;
use crate::probes::{FILL_WINDOW, SectionStress};
use crate::scene::{Bottom, GRAVITY, Resolution, Scene};
use crate::snapshot::FillingState;
use crate::solver::{RunOptions, SetupError};

use super::CalibrateError;

/// The gravity factor of the compaction test (1 → 1.5 g: a load step of half the column's own
/// weight, well within the elastic range of a settled bed).
pub const GRAVITY_STEP: f64 = 1.5;

/// The longest a settling stage of the tests may last, s of simulated time.
const SETTLE_MAX_S: f64 = 3.0;

/// The wall-in-flow test runs until this fraction of the column is out, or `FLOW_MAX_S` of
/// simulated time, and averages from `FLOW_FROM_S` after the opening (past the first surge).
const FLOW_UNTIL_FRACTION: f64 = 0.2;
const FLOW_MAX_S: f64 = 2.0;
const FLOW_FROM_S: f64 = 0.3;
/// A band slides when its solid's slip is at least this share of the fastest band's.
const SLIDING_SHARE: f64 = 0.5;
/// A ring of the bed flows when its mean speed is at least this share of the fastest ring's in
/// its row; the flowing rings are read up to this fraction of the fill.
const FLOWING_SHARE: f64 = 0.5;
const FLOWING_TOP: f64 = 0.6;

/// The heap's base: the silo's radius, and at least this many body diameters in radius (so that
/// its surface spans many grains).
const HEAP_BASE_DIAMETERS: f64 = 20.0;
/// The heap is poured in slabs this many body diameters tall: a heap needs no wall friction
/// mobilised, only a gentle pour, and its stream is tall.
const HEAP_SLAB_DIAMETERS: f64 = 4.0;
/// The stream the heap is poured from covers this fraction of the base radius.
const HEAP_STREAM: f64 = 1.0 / 3.0;
/// The pour holds this many times the volume of a 35° cone on the base (a steeper heap than
/// these solids form), so that the heap reaches the rim and the excess runs off.
const HEAP_OVERFILL: f64 = 1.5;
/// Radial bins of the heap's surface are this many body diameters wide; the fit uses the bins
/// between these fractions of the base radius (clear of the stream's flat top and of the rim).
const HEAP_BIN_DIAMETERS: f64 = 1.0;
const HEAP_FIT: (f64, f64) = (0.4, 0.9);

/// The settled column as the tests measured it.
#[derive(Debug, Clone)]
pub struct ColumnFigures {
    /// The bed's filling state (K, μ and the bands).
    pub state: FillingState,
    /// Bulk density of the settled bed, kg/m³.
    pub bulk_density_kg_m3: f64,
    /// Bodies in the modelled sector.
    pub bodies: u64,
    /// Volume-equivalent body diameter, m.
    pub body_diameter_m: f64,
}

/// The compaction test's figures.
#[derive(Debug, Clone, Copy)]
pub struct CompactionFigures {
    /// Change of the section's mean vertical stress over the column's middle half, Pa.
    pub stress_change_pa: f64,
    /// Vertical strain between the two tracked layers (compression positive).
    pub strain: f64,
    /// Constrained modulus M = Δσ̄_v / Δε, Pa.
    pub constrained_modulus_pa: f64,
}

/// The wall-in-flow test's figures.
#[derive(Debug, Clone)]
pub struct FlowFigures {
    /// Σ p_w / Σ p_h over the sliding bands.
    pub wall_friction: f64,
    /// Bands that slide, of the bands with solid.
    pub sliding_bands: usize,
    /// Their mean slip speed, m/s.
    pub slip_m_s: f64,
    /// Per band: (z m, slip m/s, p_w / p_h), the whole wall.
    pub bands: Vec<(f64, f64, f64)>,
    /// The friction angle the flowing bed mobilises (`flowing_friction`), degrees (NaN where no
    /// ring flows).
    pub internal_friction_deg: f64,
    /// The rings the friction angle was read in.
    pub flowing_cells: usize,
}

/// The heap test's figures.
#[derive(Debug, Clone)]
pub struct HeapFigures {
    /// The surface's slope, degrees.
    pub repose_angle_deg: f64,
    /// Bodies left on the floor (modelled sector).
    pub bodies: u64,
    /// The surface heights the slope was fitted to: (r, z), m.
    pub surface: Vec<(f64, f64)>,
}

/// The calibration column of `scene`: its radius, a flat floor with its outlet closed, filled to
/// its fill height above the transition (the cylinder's fill), no insert, its particles and
/// numerics.
pub fn column_scene(scene: &Scene) -> Scene {
    let mut col = scene.clone();
    let g = &mut col.geometry;
    let fill = scene.geometry.fill_height();
    g.bottom = Bottom::Flat { outlet_diameter_m: scene.geometry.outlet_diameter().min(g.radius_m) };
    g.insert = None;
    g.fill_height_m = Some(fill);
    g.cylinder_height_m = fill * 1.1;
    col.levels.clear();
    col.name = format!("{}-column", scene.name);
    col
}

/// Runs the three tests on `scene` at `level`; `stop` cancels between steps.
pub fn run(
    scene: &Scene,
    level: Resolution,
    stop: &AtomicBool,
    mut progress: impl FnMut(&str),
) -> Result<(ColumnFigures, CompactionFigures, FlowFigures, HeapFigures), CalibrateError> {
    let col = column_scene(scene);
    let opts = RunOptions { resolution: Some(level), until_fraction: 0.0, discharge_time_s: None };
    progress("settled column: filling");
    let mut dem = DemSolver::new(&col, &opts).map_err(setup_error)?;
    run_to_rest(&mut dem, stop)?;
    let d = dem.setup().particle_diameter_m;
    let snap = crate::solver::Solver::snapshot(&dem);
    let state = snap.filling_state.clone().ok_or(CalibrateError::NoFillingState)?;
    let column = ColumnFigures {
        state,
        bulk_density_kg_m3: dem.bulk_density().unwrap_or(f64::NAN),
        bodies: dem.system().len() as u64,
        body_diameter_m: d,
    };
    let g = col.geometry.clone();
    let bands = dem.setup().wall_band_count(&g);
    let sector = dem.setup().sector_fraction;
    let every = ((0.005 / dem.setup().params.dt).round() as u64).max(1);
    let model = (dem.setup().coarse_grain, 360.0 * sector);
    progress("compaction: gravity × 1.5");
    let mut sys = dem.into_system();
    let compaction = compaction(&mut sys, &g, (bands, sector), d, every, stop)?;
    progress("the wall in flow: the outlet opened");
    let flow = wall_in_flow(&mut sys, &g, (bands, sector), d, every, stop)?;
    drop(sys);
    progress("heap: poured onto a floor without wall");
    let heap = heap(&col, &opts, model, d, stop)?;
    Ok((column, compaction, flow, heap))
}

/// A DEM setup error as the calibration's: an invalid scene names its field.
fn setup_error(e: SetupError) -> CalibrateError {
    match e {
        SetupError::Scene(e) => CalibrateError::Scene(e),
        e => CalibrateError::Setup(e),
    }
}

/// Steps a DEM run (filling and storage only) to its end.
fn run_to_rest(dem: &mut DemSolver, stop: &AtomicBool) -> Result<(), CalibrateError> {
    let mut steps = 0u64;
    while !crate::solver::Solver::finished(dem) {
        dem.step();
        steps += 1;
        if steps.is_multiple_of(256) && stop.load(Ordering::Relaxed) {
            return Err(CalibrateError::Interrupted);
        }
    }
    Ok(())
}

/// Steps `sys` until its bodies' r.m.s. speed has stayed under the DEM's settled speed for the
/// DEM's settled time (`dem::solver`), at least `min_s` and at most `SETTLE_MAX_S` of simulated
/// time; whether it settled.
fn settle(
    sys: &mut ParticleSystem,
    d: f64,
    every: u64,
    min_s: f64,
    stop: &AtomicBool,
) -> Result<bool, CalibrateError> {
    use crate::dem::solver::{SETTLED_FOR_S, SETTLED_SPEED_RATIO};
    let v_settled = SETTLED_SPEED_RATIO * (GRAVITY * d).sqrt();
    let t0 = sys.time();
    let mut since: Option<f64> = None;
    loop {
        for _ in 0..every {
            sys.step();
        }
        if stop.load(Ordering::Relaxed) {
            return Err(CalibrateError::Interrupted);
        }
        let n = sys.len().max(1) as f64;
        let v_rms = (2.0 * sys.kinetic_energy() / (n * sys.params().template.mass)).sqrt();
        let t = sys.time();
        if v_rms >= v_settled {
            since = None;
        } else if since.is_none() {
            since = Some(t);
        }
        let elapsed = t - t0;
        if elapsed >= min_s && since.is_some_and(|s| t - s >= SETTLED_FOR_S) {
            return Ok(true);
        }
        if elapsed > SETTLE_MAX_S {
            return Ok(false);
        }
    }
}

/// The section's mean vertical stress over the column's middle half (`FILL_WINDOW`), Pa.
fn middle_stress(sys: &ParticleSystem, g: &crate::scene::Geometry, (bands, sector): (usize, f64)) -> f64 {
    let mut s = SectionStress::new(g, bands, sector);
    sys.add_vertical_stress(&mut s);
    let (z_t, h) = (g.transition_z(), g.fill_height());
    let (lo, hi) = (z_t + FILL_WINDOW.0 * h, z_t + FILL_WINDOW.1 * h);
    let mid: Vec<f64> =
        s.profile().iter().filter(|b| b.z_m >= lo && b.z_m <= hi).map(|b| b.sigma_v_pa).collect();
    mid.iter().sum::<f64>() / mid.len().max(1) as f64
}

/// The compaction test: the bodies within a diameter of the middle half's two ends tracked by id
/// through a gravity step of `GRAVITY_STEP` until the bed is at rest again; then back to 1 g and
/// at rest.
fn compaction(
    sys: &mut ParticleSystem,
    g: &crate::scene::Geometry,
    bands: (usize, f64),
    d: f64,
    every: u64,
    stop: &AtomicBool,
) -> Result<CompactionFigures, CalibrateError> {
    let (z_t, h) = (g.transition_z(), g.fill_height());
    let (lo, hi) = (z_t + FILL_WINDOW.0 * h, z_t + FILL_WINDOW.1 * h);
    let layer = |sys: &ParticleSystem, z: f64| -> Vec<u32> {
        sys.bodies().filter(|b| (b.pos.z - z).abs() <= d).map(|b| b.id).collect()
    };
    let (low, high) = (layer(sys, lo), layer(sys, hi));
    let mean_z = |sys: &ParticleSystem, ids: &[u32]| {
        let at: HashMap<u32, f64> = sys.bodies().map(|b| (b.id, b.pos.z)).collect();
        let z: Vec<f64> = ids.iter().filter_map(|id| at.get(id).copied()).collect();
        z.iter().sum::<f64>() / z.len().max(1) as f64
    };
    let (z_low0, z_high0) = (mean_z(sys, &low), mean_z(sys, &high));
    let sigma0 = middle_stress(sys, g, bands);
    let g0 = sys.params().gravity;
    sys.set_gravity(g0 * GRAVITY_STEP);
    settle(sys, d, every, 0.1, stop)?;
    let (z_low1, z_high1) = (mean_z(sys, &low), mean_z(sys, &high));
    let sigma1 = middle_stress(sys, g, bands);
    sys.set_gravity(g0);
    settle(sys, d, every, 0.1, stop)?;
    // compression shortens the span between the layers
    let strain = ((z_high0 - z_low0) - (z_high1 - z_low1)) / (z_high0 - z_low0).max(1e-12);
    let stress_change_pa = sigma1 - sigma0;
    // (a NaN strain or stress is no compression either)
    let compressed = strain > 0.0 && stress_change_pa > 0.0;
    if low.is_empty() || high.is_empty() || !compressed {
        return Err(CalibrateError::Compaction { strain, stress_change_pa });
    }
    Ok(CompactionFigures { stress_change_pa, strain, constrained_modulus_pa: stress_change_pa / strain })
}

/// The wall-in-flow test: the outlet gate removed, the wall's contacts summed per band (the wall
/// profile's bands) over the discharge from `FLOW_FROM_S` on: normal force, friction along the
/// wall and normal-weighted slip.
fn wall_in_flow(
    sys: &mut ParticleSystem,
    g: &crate::scene::Geometry,
    (bands, sector): (usize, f64),
    d: f64,
    every: u64,
    stop: &AtomicBool,
) -> Result<FlowFigures, CalibrateError> {
    sys.open_gate();
    let top = g.top_z();
    let (mut n, mut t, mut nv) = (vec![0.0; bands], vec![0.0; bands], vec![0.0; bands]);
    let (t0, n0) = (sys.time(), sys.len() as f64);
    // the bed's stress and speed in rings about two bodies wide
    let (nr, nz) = (
        ((g.radius_m / (2.0 * d)).round() as usize).max(2),
        ((g.fill_height() / (2.0 * d)).round() as usize).max(2),
    );
    let mut stress = StressGrid::new(nr, nz, g.radius_m, g.fill_height(), sector);
    let mut speed = vec![(0.0, 0u64); nr * nz];
    while sys.time() - t0 < FLOW_MAX_S && (1.0 - sys.len() as f64 / n0) < FLOW_UNTIL_FRACTION {
        for _ in 0..every - 1 {
            sys.step();
        }
        sys.set_sampling(true);
        sys.step();
        sys.set_sampling(false);
        if stop.load(Ordering::Relaxed) {
            return Err(CalibrateError::Interrupted);
        }
        if sys.time() - t0 < FLOW_FROM_S {
            continue;
        }
        sys.add_pair_stress(&mut stress);
        for b in sys.bodies() {
            let p = b.pos;
            if let Some(c) = stress.cell((p.x * p.x + p.y * p.y).sqrt(), p.z) {
                speed[c].0 += b.vel.length();
                speed[c].1 += 1;
            }
        }
        for h in sys.sampled().0 {
            if h.z < 0.0 || h.z > top || h.normal.is_nan() || h.normal <= 0.0 {
                continue;
            }
            let k = ((h.z / top * bands as f64) as usize).min(bands - 1);
            n[k] += h.normal;
            t[k] += h.shear;
            nv[k] += h.normal * h.slip;
        }
    }
    let band: Vec<(f64, f64, f64)> = (0..bands)
        .filter(|&k| n[k] > 0.0)
        .map(|k| ((k as f64 + 0.5) * top / bands as f64, nv[k] / n[k], t[k] / n[k]))
        .collect();
    let fastest = band.iter().map(|b| b.1).fold(0.0, f64::max);
    let sliding: Vec<usize> =
        (0..bands).filter(|&k| n[k] > 0.0 && nv[k] / n[k] >= SLIDING_SHARE * fastest).collect();
    let (sn, st, snv) = sliding.iter().fold((0.0, 0.0, 0.0), |(a, b, c), &k| (a + n[k], b + t[k], c + nv[k]));
    if fastest.is_nan() || fastest <= 0.0 || sn <= 0.0 {
        return Err(CalibrateError::NoFlow);
    }
    let internal = flowing_friction(&stress, &speed, g);
    Ok(FlowFigures {
        wall_friction: st / sn,
        sliding_bands: sliding.len(),
        slip_m_s: snv / sn,
        bands: band,
        internal_friction_deg: internal.0,
        flowing_cells: internal.1,
    })
}

/// The friction the flowing bed mobilises, degrees, and the cells it is read in: the median of
/// `stress::mobilised_friction_deg` over the rings that flow — at least `FLOWING_SHARE` of the
/// fastest ring's mean speed in their row — between one outlet diameter above the floor (over
/// the free-fall arch, where the grains have no contacts) and `FLOWING_TOP` of the fill (below
/// the free surface's crater).
fn flowing_friction(stress: &StressGrid, speed: &[(f64, u64)], g: &crate::scene::Geometry) -> (f64, usize) {
    let (z_lo, z_hi) =
        (g.transition_z() + g.outlet_diameter(), g.transition_z() + FLOWING_TOP * g.fill_height());
    let dz = stress.z_max / stress.nz as f64;
    let mean = |c: usize| if speed[c].1 > 0 { speed[c].0 / speed[c].1 as f64 } else { 0.0 };
    let mut phis = Vec::new();
    for k in 0..stress.nz {
        let z = (k as f64 + 0.5) * dz;
        if z < z_lo || z > z_hi {
            continue;
        }
        let row_max = (0..stress.nr).map(|i| mean(k * stress.nr + i)).fold(0.0, f64::max);
        for i in 0..stress.nr {
            let c = k * stress.nr + i;
            if row_max > 0.0
                && mean(c) >= FLOWING_SHARE * row_max
                && let Some(phi) = mobilised_friction_deg(&stress.stress(c))
            {
                phis.push(phi);
            }
        }
    }
    phis.sort_by(f64::total_cmp);
    let median = if phis.is_empty() { f64::NAN } else { phis[phis.len() / 2] };
    (median, phis.len())
}

/// The heap test: the column's bodies (its coarse-graining and sector, `model`) poured in slabs
/// from a central stream onto a floor of radius max(R, `HEAP_BASE_DIAMETERS` d) with no wall;
/// once at rest the surface — the highest body top in each radial bin — is fitted by least
/// squares between `HEAP_FIT` of the base radius.
fn heap(
    column: &Scene,
    opts: &RunOptions,
    (coarse_grain, sector_deg): (f64, f64),
    d: f64,
    stop: &AtomicBool,
) -> Result<HeapFigures, CalibrateError> {
    let r_base = column.geometry.radius_m.max(HEAP_BASE_DIAMETERS * d);
    let mut s = column.clone();
    s.name = format!("{}-heap", column.name);
    s.numerics.coarse_grain_factor = Some(coarse_grain);
    s.numerics.sector_angle_deg = Some(sector_deg);
    let g = &mut s.geometry;
    g.radius_m = r_base;
    // a bed of HEAP_OVERFILL times a 35° cone on the base: π R² h = HEAP_OVERFILL π R² (R tan 35°) / 3
    g.fill_height_m = Some(HEAP_OVERFILL * r_base * 35f64.to_radians().tan() / 3.0);
    g.cylinder_height_m = g.fill_height() * 1.1;
    let mut setup = crate::dem::DemSetup::from_scene(&s, opts).map_err(setup_error)?;
    let b = setup.params.template.bounding_radius;
    let angle = 2.0 * std::f64::consts::PI * setup.sector_fraction;
    let (z_lo, count, volume) = (setup.insertion.z_lo, setup.count, setup.params.template.volume);
    setup.insertion = InsertionVolume::for_count(HEAP_STREAM * r_base, angle, z_lo, count, volume, b);
    let stream = setup.insertion.z_hi - setup.insertion.z_lo;
    s.numerics.dem_fill_layers = ((stream / (HEAP_SLAB_DIAMETERS * d)).ceil() as u32).clamp(1, 200);
    for w in &mut setup.walls {
        if w.kind == WallKind::Cylinder {
            w.active = false;
        }
    }
    let mut dem = DemSolver::from_setup(&s, opts, setup).map_err(setup_error)?;
    run_to_rest(&mut dem, stop)?;
    let sys = dem.system();
    let width = HEAP_BIN_DIAMETERS * d;
    let bins = ((r_base / width).floor() as usize).max(1);
    let mut top = vec![f64::NEG_INFINITY; bins];
    let mut bodies = 0u64;
    for p in sys.bodies().map(|b| b.pos) {
        if p.z < 0.0 {
            continue;
        }
        let r = (p.x * p.x + p.y * p.y).sqrt();
        if r > r_base {
            continue;
        }
        bodies += 1;
        let k = ((r / width) as usize).min(bins - 1);
        top[k] = top[k].max(p.z + b);
    }
    let surface: Vec<(f64, f64)> = top
        .iter()
        .enumerate()
        .map(|(k, &z)| ((k as f64 + 0.5) * width, z))
        .filter(|&(r, z)| z.is_finite() && r >= HEAP_FIT.0 * r_base && r <= HEAP_FIT.1 * r_base)
        .collect();
    match least_squares_slope(&surface) {
        Some(slope) if surface.len() >= 3 && slope < 0.0 => {
            Ok(HeapFigures { repose_angle_deg: (-slope).atan().to_degrees(), bodies, surface })
        }
        _ => Err(CalibrateError::Heap { bins: surface.len(), bodies }),
    }
}

/// The least-squares slope dz/dr of the points (r, z); `None` for fewer than two distinct r.
fn least_squares_slope(points: &[(f64, f64)]) -> Option<f64> {
    let n = points.len() as f64;
    let (sr, sz) = points.iter().fold((0.0, 0.0), |(a, b), p| (a + p.0, b + p.1));
    let (mr, mz) = (sr / n, sz / n);
    let (num, den) =
        points.iter().fold((0.0, 0.0), |(a, b), p| (a + (p.0 - mr) * (p.1 - mz), b + (p.0 - mr).powi(2)));
    (den > 0.0).then(|| num / den)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The slope of points on a line is the line's, whatever its offset.
    #[test]
    fn the_heap_fit_reads_a_straight_surface_exactly() {
        let pts: Vec<(f64, f64)> = (0..8).map(|k| (0.01 * k as f64, 0.2 - 0.466 * 0.01 * k as f64)).collect();
        let s = least_squares_slope(&pts).unwrap();
        assert!((s + 0.466).abs() < 1e-12, "{s}");
        assert_eq!(least_squares_slope(&[(0.1, 0.2)]), None);
    }

    /// The column keeps the scene's radius, particles and the cylinder's fill, on a flat floor.
    #[test]
    fn the_column_is_the_scenes_cylinder_on_a_flat_floor() {
        let s = crate::scene::resolve_preset("classroom").unwrap();
        let c = column_scene(&s);
        assert_eq!(c.geometry.radius_m, s.geometry.radius_m);
        assert_eq!(c.geometry.hopper_half_angle(), None);
        assert_eq!(c.geometry.fill_height(), s.geometry.fill_height());
        assert!(c.geometry.cylinder_height_m > c.geometry.fill_height());
        assert_eq!(c.particles, s.particles);
        crate::scene::validate_scene(&c).unwrap();
    }
}
