//! Whole-run checks of the particle rung on small scenes: thread-count independence, a settled
//! bed that never gains energy, jamming of a narrow outlet.

use siloscope_solvers::dem::DemSolver;
use siloscope_solvers::scene::{Scene, parse_scene};
use siloscope_solvers::snapshot::{Material, Stage};
use siloscope_solvers::solver::{RunOptions, Solver};

/// A small 30° hopper silo (R 30 mm) with 5 mm glass-like spheres in a 90° wedge.
fn small_silo(outlet_m: f64, fill_m: f64, sector_deg: f64) -> Scene {
    silo(0.03, outlet_m, fill_m, sector_deg)
}

fn silo(radius_m: f64, outlet_m: f64, fill_m: f64, sector_deg: f64) -> Scene {
    silo_rolling(radius_m, outlet_m, fill_m, sector_deg, "constant-torque")
}

fn silo_rolling(radius_m: f64, outlet_m: f64, fill_m: f64, sector_deg: f64, rolling: &str) -> Scene {
    let toml = format!(
        r#"
name = "small-test-silo"
description = "test"
[geometry]
radius_m = {radius_m}
cylinder_height_m = 0.08
fill_height_m = {fill_m}
bottom = {{ kind = "hopper", half_angle_deg = 30.0, outlet_diameter_m = {outlet_m} }}
[bulk]
density_kg_m3 = 1500.0
youngs_modulus_pa = 5.0e6
poisson_ratio = 0.3
friction_angle_deg = 30.0
wall_friction_filling = 0.3
wall_friction_discharge = 0.3
grain_diameter_m = 0.005
[particles]
shape = {{ kind = "sphere", radius_m = 0.0025 }}
density_kg_m3 = 2500.0
shear_modulus_pa = 2.0e6
poisson_ratio = 0.3
wall_shear_modulus_pa = 2.0e6
wall_poisson_ratio = 0.3
stiffness_reduction = 1000.0
rolling_model = "{rolling}"
particle_particle = {{ restitution = 0.5, sliding_friction = 0.5, rolling_friction = 0.02 }}
particle_wall = {{ restitution = 0.5, sliding_friction = 0.4, rolling_friction = 0.02 }}
[numerics]
sector_angle_deg = {sector_deg}
seed = 7
"#
    );
    parse_scene(&toml, "small-test-silo").expect("test scene parses")
}

fn state(dem: &DemSolver) -> Vec<[u64; 3]> {
    let s = dem.system();
    let mut v: Vec<(u32, [u64; 3])> =
        s.bodies().map(|b| (b.id, [b.pos.x.to_bits(), b.pos.y.to_bits(), b.pos.z.to_bits()])).collect();
    v.sort_by_key(|(id, _)| *id);
    v.into_iter().map(|(_, p)| p).collect()
}

#[test]
fn results_do_not_depend_on_the_rayon_pool_size() {
    let scene = small_silo(0.02, 0.02, 90.0);
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| {
            let mut dem = DemSolver::new(&scene, &RunOptions::default()).unwrap();
            // through the release of several slabs of the fill (each on a calm bed)
            for _ in 0..6000 {
                dem.step();
            }
            state(&dem)
        })
    };
    let one = run(1);
    let two = run(2);
    let three = run(3);
    assert!(one.len() > 50);
    // The force loop gathers per body in a fixed order, so the result is bitwise the same.
    assert_eq!(one, two);
    assert_eq!(one, three);
}

/// With the EPSD rolling spring (rolling and twisting): once the bed has
/// settled, its kinetic energy never rises above where it started (its largest over the first
/// 10³ steps) over 10⁵ steps, each block of
/// 10⁴ steps peaks lower than the one before, and the bed comes to rest. With the constant-torque
/// model this fails: the torque flips with ω at rest and a particle spinning on the floor is not
/// resisted, so the energy jumps 10⁴-fold (next test).
#[test]
fn a_settled_bed_with_epsd_rolling_never_gains_kinetic_energy_over_1e5_steps() {
    let scene = silo_rolling(0.02, 0.02, 0.01, 360.0, "epsd");
    let mut dem =
        DemSolver::new(&scene, &RunOptions { resolution: None, until_fraction: 0.0, discharge_time_s: None })
            .unwrap();
    dem.run_to_end(10.0);
    assert_eq!(dem.stage(), Stage::Done, "bed settled and run stopped after storage");
    let mut sys = dem.into_system();
    let n = sys.len();
    assert!(n > 80, "{n} bodies");
    // a settled bed still rings: its kinetic energy swaps with the contacts' elastic energy, so
    // the start is the envelope, the largest over the first 10³ steps
    let mut ke0 = sys.kinetic_energy();
    for _ in 0..1_000 {
        sys.step();
        ke0 = ke0.max(sys.kinetic_energy());
    }
    let mut block_max = vec![0.0f64; 10];
    for step in 0..100_000usize {
        sys.step();
        let ke = sys.kinetic_energy();
        assert!(ke <= ke0, "step {step}: kinetic energy {ke:.3e} J above its start {ke0:.3e} J");
        block_max[step / 10_000] = block_max[step / 10_000].max(ke);
    }
    // Once the bed is at rest to rounding (below 10⁻¹² of where it started) the blocks only
    // compare round-off, which can tick up at the 10⁻³⁰ J level.
    let floor = 1e-12 * ke0;
    for w in block_max.windows(2) {
        assert!(w[1] <= w[0].max(floor), "a later block peaks higher: {block_max:?}");
    }
    assert!(block_max[9] < 1e-6 * ke0, "the bed comes to rest: {block_max:?}");
    assert_eq!(sys.len(), n, "no body left the closed silo");
}

/// The constant-torque model (EDEM type A, LIGGGHTS `cdt`, the papers' choice) on the same bed:
/// no numerical blow-up and the bed stays settled, though its energy is not monotone.
#[test]
fn a_settled_bed_with_constant_torque_rolling_stays_settled_over_1e5_steps() {
    let scene = silo(0.02, 0.02, 0.01, 360.0);
    let mut dem =
        DemSolver::new(&scene, &RunOptions { resolution: None, until_fraction: 0.0, discharge_time_s: None })
            .unwrap();
    dem.run_to_end(10.0);
    assert_eq!(dem.stage(), Stage::Done, "bed settled and run stopped after storage");
    let settled = dem.settled_kinetic_energy();
    let mut sys = dem.into_system();
    let n = sys.len();
    assert!(n > 80, "{n} bodies");
    let ke0 = sys.kinetic_energy();
    assert!(ke0 < settled);
    let mut series = Vec::new();
    for step in 0..100_000u32 {
        sys.step();
        if step % 100 == 99 {
            let ke = sys.kinetic_energy();
            assert!(ke.is_finite());
            series.push(ke);
        }
    }
    let ke_end = *series.last().unwrap();
    let ke_max = series.iter().copied().fold(0.0, f64::max);
    let mean = |s: &[f64]| s.iter().sum::<f64>() / s.len() as f64;
    let (first, last) = (mean(&series[..200]), mean(&series[800..]));
    // No numerical heating: the bed ends with less kinetic energy than it started with, the last
    // 2·10⁴ steps hold less than the first, and no rearrangement ever makes it flow (stays within
    // a few times the settling threshold, r.m.s. speed 1 % of √(g d)).
    assert!(ke_end <= ke0, "ends higher: {ke0:.3e} J → {ke_end:.3e} J");
    assert!(last <= first, "mean kinetic energy grew: {first:.3e} J → {last:.3e} J");
    assert!(ke_max < 10.0 * settled, "kinetic energy rose to {ke_max:.3e} J (settled below {settled:.3e} J)");
    assert_eq!(sys.len(), n, "no body left the closed silo");
}

#[test]
fn an_outlet_of_three_particle_diameters_jams_and_is_reported() {
    let scene = small_silo(0.015, 0.02, 90.0);
    let mut dem = DemSolver::new(&scene, &RunOptions::default()).unwrap();
    dem.run_to_end(8.0);
    let snap = dem.snapshot();
    assert!(dem.finished(), "stopped at t = {} s", snap.time_s);
    assert!(snap.jammed(), "ended {:?}", snap.end);
    assert!(snap.discharged_fraction < 0.9, "{}", snap.discharged_fraction);
    assert!(snap.warnings.iter().any(|w| w.contains("jammed")), "{:?}", snap.warnings);
    assert!(snap.warnings.iter().any(|w| w.contains("six particle diameters")), "{:?}", snap.warnings);
    let Material::Particles(dots) = &snap.material else { panic!("particles expected") };
    assert!(dots.iter().all(|d| d.z_m.is_finite() && d.speed_m_s.is_finite()));
}
