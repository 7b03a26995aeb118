//! How the particle rung fills a silo, what its filled bed is, and the continuum told what the
//! particles made: a flat-bottomed column of 8 mm spheres (R 60 mm, 0.2 m deep, a 90° wedge of
//! about 1 270 bodies), filled all at once and in slabs (docs/numerics.md §2.11–2.12,
//! docs/validation.md C2, D4).

use siloscope_solvers::dem::DemSolver;
use siloscope_solvers::scene::{Scene, parse_scene};
use siloscope_solvers::snapshot::{FillingState, Stage};
use siloscope_solvers::solver::{RunOptions, Solver};

/// The column, filled in `layers` slabs (0: the default, slabs of two body diameters).
fn column(layers: u32) -> Scene {
    let toml = format!(
        r#"
name = "test-column"
description = "test"
[geometry]
radius_m = 0.06
cylinder_height_m = 0.22
fill_height_m = 0.2
bottom = {{ kind = "flat", outlet_diameter_m = 0.04 }}
[bulk]
density_kg_m3 = 1500.0
youngs_modulus_pa = 5.0e6
poisson_ratio = 0.3
friction_angle_deg = 30.0
dilation_angle_deg = 2.0
cohesion_pa = 10.0
wall_friction_filling = 0.4
wall_friction_discharge = 0.4
grain_diameter_m = 0.008
[particles]
shape = {{ kind = "sphere", radius_m = 0.004 }}
density_kg_m3 = 2500.0
shear_modulus_pa = 5.0e6
poisson_ratio = 0.3
wall_shear_modulus_pa = 5.0e6
wall_poisson_ratio = 0.3
stiffness_reduction = 1000.0
particle_particle = {{ restitution = 0.5, sliding_friction = 0.5, rolling_friction = 0.01 }}
particle_wall = {{ restitution = 0.5, sliding_friction = 0.4, rolling_friction = 0.01 }}
[numerics]
sector_angle_deg = 90.0
coarse_grain_factor = 1.0
dem_fill_layers = {layers}
"#
    );
    parse_scene(&toml, "test-column").expect("test scene parses")
}

/// Fills and stores the column; the solver at rest.
fn stored(scene: &Scene) -> DemSolver {
    let opts = RunOptions { resolution: None, until_fraction: 0.0, discharge_time_s: None };
    let mut dem = DemSolver::new(scene, &opts).unwrap();
    dem.run_to_end(30.0);
    assert_eq!(dem.stage(), Stage::Done, "stored by t = {} s", dem.system().time());
    dem
}

fn state(dem: &DemSolver) -> FillingState {
    dem.snapshot().filling_state.expect("a stored bed has a filling state")
}

/// The particle rung's bed pressed the wall about twice as hard as Janssen after filling (the
/// flat model silo: 3.0 kPa at 0.03 m against 1.48): its fill released the whole loose packing at
/// once, the column landed at speed, and the wall carried almost none of the weight — a mobilised
/// wall friction Σp_w/Σp_h of 0.06 against a contact friction of 0.4, at K 0.73, where Janssen's
/// state needs the friction mobilised. Filled in slabs onto a bed at rest, each slab's weight
/// compresses the bed, which slides down the wall. Measured on this column (docs/validation.md
/// D4, two seeds): poured 0.063–0.064 at K 0.80–0.87 (0.12 m deep: 0.038), in slabs 0.28 at K 0.59;
/// the bounds leave the seeds' scatter (±0.03) room on either side.
#[test]
fn a_column_poured_at_once_leaves_its_wall_friction_unmobilised_where_slabs_mobilise_it() {
    let poured = state(&stored(&column(1)));
    let slabs = state(&stored(&column(0)));
    assert!(poured.wall_friction < 0.12, "poured: μ {:.3}", poured.wall_friction);
    assert!(slabs.wall_friction > 0.2, "in slabs: μ {:.3}", slabs.wall_friction);
    assert!(
        slabs.lateral_ratio > 0.45 && slabs.lateral_ratio < 0.72,
        "in slabs: K {:.3}",
        slabs.lateral_ratio
    );
    assert!(poured.lateral_ratio > slabs.lateral_ratio + 0.1, "K {:.3} poured", poured.lateral_ratio);
}

/// The probes that give K and μ balance: at each band of the column's middle half, the section's
/// mean vertical stress the body pairs carry (Love–Weber) equals the weight of the bodies above
/// the band's middle less the wall friction above it, over the section, within 10 % (a band's σ̄_v
/// is its mean over two body diameters, where the stress changes by a few per cent; contacts
/// cross the plane in a few dozen chains).
#[test]
fn the_section_stress_balances_the_weight_less_the_wall_friction_above() {
    let dem = stored(&column(0));
    let st = state(&dem);
    let s = dem.system();
    let (r, sector) = (0.06, dem.setup().sector_fraction);
    let m = s.params().template.mass;
    let band_h = st.bands[1].z_m - st.bands[0].z_m;
    let mut checked = 0;
    for b in st.bands.iter().filter(|b| b.z_m > 0.05 && b.z_m < 0.15) {
        let weight = s.bodies().filter(|body| body.pos.z > b.z_m).count() as f64 * m * 9.81;
        // the friction of the bands above, and half of this band's
        let wall_area = 2.0 * std::f64::consts::PI * r * band_h * sector;
        let friction: f64 = st
            .bands
            .iter()
            .filter(|a| a.z_m >= b.z_m)
            .map(|a| a.p_shear_pa * wall_area * if a.z_m == b.z_m { 0.5 } else { 1.0 })
            .sum();
        let section = std::f64::consts::PI * r * r * sector;
        let expected = (weight - friction) / section;
        assert!(
            (b.sigma_v_pa / expected - 1.0).abs() < 0.1,
            "z {:.3}: σ̄_v {:.0} Pa against {expected:.0} (weight {weight:.2} N, friction {friction:.2} N)",
            b.z_m,
            b.sigma_v_pa
        );
        checked += 1;
    }
    assert!(checked >= 3, "{checked} bands checked");
}

/// The continuum told the particles' K (through its Poisson's ratio, `calibrate::match_poisson`)
/// and their mobilised wall friction fills the same column as they do: its own K within 0.01 of
/// theirs (the search's tolerance is 0.005), its wall friction theirs, and the mean wall pressure
/// over the column's middle half within 10 % of theirs (two seeds of the particles differ there by
/// 1.5 %; band by band by up to 11 %, which docs/validation.md C2 reports with the continuum's
/// 6–35 %, the largest in the top band where the particles' K rises to 0.9).
#[test]
fn the_continuum_given_the_particles_k_and_wall_friction_fills_the_column_as_they_do() {
    use siloscope_solvers::calibrate::{column_scene, match_poisson};
    use siloscope_solvers::probes::FILL_WINDOW;
    use siloscope_solvers::scene::Resolution;
    let scene = column(0);
    let dem = stored(&scene);
    let particles = state(&dem);
    let mut continuum = scene.clone();
    continuum.bulk.wall_friction_filling = particles.wall_friction;
    continuum.bulk.density_kg_m3 = dem.bulk_density();
    let stop = std::sync::atomic::AtomicBool::new(false);
    let (nu, k) =
        match_poisson(&column_scene(&continuum), particles.lateral_ratio, Resolution::Coarse, &stop).unwrap();
    continuum.bulk.poisson_ratio = nu;
    let opts =
        RunOptions { resolution: Some(Resolution::Coarse), until_fraction: 0.0, discharge_time_s: None };
    let mut fem = siloscope_solvers::fem::FemSolver::new(&continuum, &opts).unwrap();
    while !fem.finished() {
        fem.advance(std::time::Duration::from_secs(1));
    }
    let fem_state = fem.snapshot().filling_state.unwrap();
    assert!(
        (fem_state.lateral_ratio - particles.lateral_ratio).abs() < 0.01,
        "K {:.3} against {:.3} (ν {nu:.3}, search {k:.3})",
        fem_state.lateral_ratio,
        particles.lateral_ratio
    );
    assert!((fem_state.wall_friction / particles.wall_friction - 1.0).abs() < 0.01);
    let g = &scene.geometry;
    let (lo, hi) = (FILL_WINDOW.0 * g.fill_height(), FILL_WINDOW.1 * g.fill_height());
    let middle = |s: &FillingState| {
        let p: Vec<f64> =
            s.bands.iter().filter(|b| b.z_m >= lo && b.z_m <= hi).map(|b| b.p_normal_pa).collect();
        p.iter().sum::<f64>() / p.len() as f64
    };
    let (a, b) = (middle(&fem_state), middle(&particles));
    assert!((a / b - 1.0).abs() < 0.1, "middle half: {a:.0} Pa (continuum) against {b:.0} (particles)");
}
