//! FEM rung regression tests: each pins a closed form or a property that broke, or could break,
//! in the explicit axisymmetric solver. Tiny meshes and short runs (the long validation runs are
//! go through `siloscope validate`, docs/validation.md).

use siloscope_solvers::analytic::AnalyticModel;
use siloscope_solvers::engine::RunFigures;
use siloscope_solvers::fem::{FemOptions, FemSolver};
use siloscope_solvers::scene::{FemOutlet, GRAVITY, Resolution, Scene, parse_scene, resolve_preset};
use siloscope_solvers::snapshot::{FemMetrics, Snapshot, Stage};
use siloscope_solvers::solver::{RunOptions, Solver};

/// The FEM figures of a FEM run's snapshot.
fn fem(s: &Snapshot) -> &FemMetrics {
    s.metrics.fem().expect("a FEM run's figures")
}

fn column(mu: f64, e: f64, layers: u32) -> Scene {
    let toml = format!(
        r#"
name = "column"
description = "a short frictionless column"
[geometry]
radius_m = 0.1
cylinder_height_m = 0.4
bottom = {{ kind = "flat", outlet_diameter_m = 0.04 }}
[bulk]
density_kg_m3 = 1500.0
youngs_modulus_pa = {e}
poisson_ratio = 0.3
friction_angle_deg = 50.0
dilation_angle_deg = 0.0
cohesion_pa = 1.0
lateral_pressure_ratio = 0.43
wall_friction_filling = {mu}
wall_friction_discharge = {mu}
grain_diameter_m = 0.001
[numerics]
fill_layers = {layers}
"#
    );
    parse_scene(&toml, "column").unwrap()
}

fn fill_only(scene: &Scene) -> FemSolver {
    coarse_run(scene, 0.0)
}

/// The scene on the coarse mesh with default options, run to the end (filling, storage and,
/// for `until_fraction` > 0, discharge to that fraction).
fn coarse_run(scene: &Scene, until_fraction: f64) -> FemSolver {
    let mut f = FemSolver::new(
        scene,
        &RunOptions { resolution: Some(Resolution::Coarse), until_fraction, discharge_time_s: None },
    )
    .unwrap();
    f.run_to_end();
    f
}

/// The oedometer: a column filled between frictionless walls on a rough floor carries
/// σ_zz = −ρ g (H − z) and σ_rr = ν/(1 − ν) σ_zz (laterally constrained, elastic). This broke
/// whenever the hoop term, the r-weighting of the internal forces or the gravity lumping were off.
#[test]
fn a_frictionless_column_carries_the_oedometric_stress() {
    // μ = 1e-6: the scene rules ask for a positive friction coefficient
    let scene = column(1e-6, 2.0e6, 1);
    let f = fill_only(&scene);
    let h = 0.4;
    let rho = 1500.0;
    let nu: f64 = 0.3;
    let mut checked = 0;
    for (c, s) in f.element_states() {
        let (r, z) = (c[0], c[1]);
        if !(0.1..=0.3).contains(&z) || r < 0.02 {
            continue;
        }
        let szz = -rho * GRAVITY * (h - z);
        assert!((s[1] - szz).abs() < 0.06 * szz.abs(), "σ_zz {} vs {szz} at ({r:.3}, {z:.3})", s[1]);
        let srr = nu / (1.0 - nu) * szz;
        assert!((s[0] - srr).abs() < 0.1 * srr.abs(), "σ_rr {} vs {srr} at ({r:.3}, {z:.3})", s[0]);
        assert!(s[3].abs() < 0.05 * szz.abs());
        checked += 1;
    }
    assert!(checked > 5);
}

/// Layered filling of the Edinburgh silo at the coarse level reproduces Janssen (the scene's K
/// and μ) within 5 % between 1 and 3 m (a quarter to three quarters of the fill height), the
/// figure docs/validation.md states (F1): the bench measures 4.2 % coarse and 3.7 % medium, the
/// coarse mesh's own discretisation error. Broke when wall contact forces were taken at the wrong
/// sign or height.
#[test]
fn edinburgh_coarse_filling_matches_janssen_within_5_percent() {
    let scene = resolve_preset("edinburgh-flat").unwrap();
    let f = fill_only(&scene);
    let snap = f.snapshot();
    assert_eq!(snap.stage, Stage::Done);
    let model = AnalyticModel::new(&scene);
    let fill = snap.wall_filling.clone().expect("the filling profile is recorded at the end of storage");
    let mut n = 0;
    for s in fill.samples.iter().filter(|s| (1.0..=3.0).contains(&s.z_m)) {
        let j = model.at(s.z_m).janssen.unwrap().p_hf;
        assert!((s.p_normal_pa - j).abs() < 0.05 * j, "z {:.2}: {} vs Janssen {j}", s.z_m, s.p_normal_pa);
        // the wall friction is mobilised: shear ≈ μ p
        assert!(s.p_shear_pa > 0.0 && s.p_shear_pa <= 0.6 * s.p_normal_pa * 1.05);
        n += 1;
    }
    assert!(n >= 5);
    assert!(fem(&snap).element_steps_per_s > 0.0);
}

/// A requested time step ten times the stability limit is clamped to the limit and reported;
/// before clamping the run blew up within a few steps.
#[test]
fn a_requested_step_above_the_limit_is_clamped_and_reported() {
    let mut scene = column(0.3, 2.0e6, 1);
    scene.numerics.time_step_s = Some(1.0);
    let mut f =
        FemSolver::new(&scene, &RunOptions { resolution: None, until_fraction: 0.0, discharge_time_s: None })
            .unwrap();
    f.advance(std::time::Duration::from_millis(50));
    let s = f.snapshot();
    assert!(s.time_step_s < 1e-2 && s.time_step_s > 0.0);
    assert!(s.warnings.iter().any(|w| w.contains("clamped")), "{:?}", s.warnings);
    assert!(s.time_step_s <= fem(&s).time_step_limit_s * (1.0 + 1e-12));
}

/// Stiff material (E × 100) on the coarse mesh: a tenfold smaller stable step, the filling still
/// ends quasi-static with no NaN.
#[test]
fn a_stiff_column_fills_without_nan() {
    let scene = column(0.4, 2.0e8, 2);
    let f = fill_only(&scene);
    let s = f.snapshot();
    assert!(s.wall_now.samples.iter().all(|w| w.p_normal_pa.is_finite()));
    assert!(!s.warnings.iter().any(|w| w.contains("NaN")), "{:?}", s.warnings);
    // the stable step scales with 1/c ∝ 1/√E: a tenth of the soft column's
    let soft = FemSolver::new(
        &column(0.4, 2.0e6, 2),
        &RunOptions { resolution: None, until_fraction: 0.0, discharge_time_s: None },
    )
    .unwrap()
    .snapshot()
    .time_step_s;
    assert!(s.time_step_s < 0.15 * soft, "{} vs soft {soft}", s.time_step_s);
}

/// Discharge through the outlet conserves mass: mass in the mesh plus mass out equals the mass
/// filled (the ALE remap is conservative), the mesh does not invert, and material leaves.
#[test]
fn a_short_discharge_conserves_mass_and_keeps_the_mesh_valid() {
    let scene = column(0.4, 2.0e6, 2);
    let opts = FemOptions { max_discharge_time_s: 0.4, ..FemOptions::default() };
    let mut f = FemSolver::with_options(
        &scene,
        &RunOptions { resolution: None, until_fraction: 0.5, discharge_time_s: None },
        opts,
    )
    .unwrap();
    f.run_to_end();
    let s = f.snapshot();
    assert!(fem(&s).mass_out_kg > 0.0, "nothing flowed out");
    assert!(fem(&s).mass_balance_error.unwrap().abs() < 1e-9, "{}", fem(&s).mass_balance_error.unwrap());
    assert_eq!(fem(&s).inverted_element_steps, 0);
    assert!(s.discharge_series.windows(2).all(|w| w[1].1 >= w[0].1 && w[1].0 >= w[0].0));
    assert!(matches!(s.material, siloscope_solvers::snapshot::Material::Mesh { .. }));
}

/// The corn silo with its CTC insert (docs/theory.md §5(b)), stored: the walls, the hopper and the
/// insert together carry the solid's weight (vertical equilibrium of the quasi-static state: the contact reactions
/// are measured from the impulses the contacts take, independently of the weight), and the
/// insert's share is a downward load below the weight of the solid column over its footprint
/// (Janssen arching only lowers it). Pins the insert's contact and the void it cuts.
#[test]
fn the_walls_and_the_insert_carry_the_stored_weight() {
    let scene = resolve_preset("corn-hopper-insert").unwrap();
    let f = fill_only(&scene);
    let snap = f.snapshot();
    let m = fem(&snap);
    let (support, weight) = (m.support_load_n, m.weight_n);
    assert!((support / weight - 1.0).abs() < 0.01, "support {support:.1} N, weight {weight:.1} N");
    let ins = scene.geometry.insert.clone().unwrap();
    let footprint = std::f64::consts::PI * (0.5 * ins.diameter_m).powi(2);
    let column = scene.bulk.density() * GRAVITY * footprint * (scene.geometry.surface_z() - ins.height_m);
    let load = m.insert_load_filling_n.unwrap();
    eprintln!("support {support:.1} N, weight {weight:.1} N, insert {load:.1} N of column {column:.1} N");
    assert!(load > 0.05 * column && load < column, "insert load {load:.1} N, column {column:.1} N");
}

/// A short discharge round the insert: mass is conserved (the remap exchanges nothing with the
/// insert's void elements), no element inverts, material leaves, and no element of the solid
/// ends inside the insert.
#[test]
fn the_solid_flows_round_the_insert_and_none_enters_it() {
    let scene = resolve_preset("corn-hopper-insert").unwrap();
    let opts = FemOptions { max_discharge_time_s: 0.3, ..FemOptions::default() };
    let mut f = FemSolver::with_options(
        &scene,
        &RunOptions { resolution: Some(Resolution::Coarse), until_fraction: 0.5, discharge_time_s: None },
        opts,
    )
    .unwrap();
    f.run_to_end();
    let s = f.snapshot();
    assert!(fem(&s).mass_out_kg > 0.0, "nothing flowed out");
    assert!(fem(&s).mass_balance_error.unwrap().abs() < 1e-9, "{}", fem(&s).mass_balance_error.unwrap());
    assert_eq!(fem(&s).inverted_element_steps, 0);
    let outline = siloscope_solvers::fem::insert::InsertOutline::of(scene.geometry.insert.as_ref().unwrap());
    for (c, _) in f.element_states() {
        assert!(!outline.contains(c), "an element of the solid has its centre in the insert at {c:?}");
    }
}

/// The short column's refined discharge mesh (four elements across the outlet radius, their
/// columns up to the surface), filled, stored and discharged for `seconds`: its snapshot.
fn column_discharge(
    subcycle_levels: u8,
    ceiling_fraction: f64,
    seconds: f64,
) -> siloscope_solvers::snapshot::Snapshot {
    let scene = column(0.4, 2.0e6, 2);
    let opts = FemOptions {
        max_discharge_time_s: seconds,
        subcycle_levels,
        ceiling_fraction,
        ..FemOptions::default()
    };
    let mut f = FemSolver::with_options(
        &scene,
        &RunOptions { resolution: None, until_fraction: 0.9, discharge_time_s: None },
        opts,
    )
    .unwrap();
    f.run_to_end();
    f.snapshot()
}

/// The outflow rate between `t0` and `t1` seconds of discharge, kg/s (least squares).
fn rate_between(s: &Snapshot, t0: f64, t1: f64) -> f64 {
    let pts: Vec<(f64, f64)> =
        s.discharge_series.iter().copied().filter(|p| p.0 >= t0 && p.0 <= t1).collect();
    let n = pts.len() as f64;
    let (mt, mm) = pts.iter().fold((0.0, 0.0), |(a, b), p| (a + p.0 / n, b + p.1 / n));
    let (sxy, sxx) =
        pts.iter().fold((0.0, 0.0), |(a, b), p| (a + (p.0 - mt) * (p.1 - mm), b + (p.0 - mt).powi(2)));
    sxy / sxx
}

/// The short column used to jam: it let out 0.08 kg in its first 0.4 s and then nothing up to 3 s.
/// Over the emptied outlet cells the elements above stood as a dome one element thick, which a
/// cohesionless solid cannot hold (`FemOptions::ceiling_fraction`). It now keeps flowing, and
/// under the default outlet (`FemOutlet::Arch`, the free-fall arch's speed imposed) it passes the
/// arch's flux at the bulk density from 1.5 s on (0.789 kg/s measured against 0.819: the outlet's
/// elements are a little looser than the bulk; 10 % allows for that); without the rule it still
/// jams. What this checks is the boundary condition and the cavity rule, not a predicted rate.
#[test]
fn the_short_column_passes_the_imposed_arch_flux_instead_of_holding_a_dome() {
    let s = column_discharge(3, 0.3, 3.0);
    let arch = fem(&s).free_fall_arch_rate_kg_s;
    let rate = rate_between(&s, 1.5, 3.0);
    assert!((rate / arch - 1.0).abs() < 0.10, "FEM {rate:.3} kg/s against the imposed arch's {arch:.3}");
    assert!(fem(&s).mass_balance_error.unwrap().abs() < 1e-9);
    let jammed = column_discharge(3, 0.0, 1.5);
    assert!(rate_between(&jammed, 1.0, 1.5) < 0.05 * arch, "{}", rate_between(&jammed, 1.0, 1.5));
}

/// Subcycling (elements stepped at 2^L times the smallest stable step, by nodal partition) must
/// not change the answer, only its cost. The short column with and without it: the same stored
/// wall pressure (0.02 % measured), the same steady outflow from 1.5 s to 3 s (0.789 against
/// 0.820 kg/s single-stepped, 4 % apart, both within Beverloo's scatter; the
/// start of the flow differs: 0.28 against 0.50 kg out after 1 s), mass conserved, no inverted
/// element, and a fifth fewer element updates. Two things broke on the way: holding a coarse
/// element's forces between its updates diverged in the filling (a node integrated against a
/// stale force; coarse nodes are now interpolated), and the stored wall pressure came out 2.2 %
/// low — the settling damping multiplied the force's velocity increment too, so a wall node at
/// rest passed only F / (1 + η h) to the wall, worse for the longer steps of coarse nodes (and
/// 2.4 % low without subcycling on this column).
#[test]
fn subcycling_leaves_the_stored_pressure_and_the_outflow_unchanged() {
    let (one, sub) = (column_discharge(0, 0.3, 3.0), column_discharge(3, 0.3, 3.0));
    let (p1, p3) = (one.wall_filling.clone().unwrap(), sub.wall_filling.clone().unwrap());
    let mut worst: f64 = 0.0;
    for (a, b) in p1.samples.iter().zip(&p3.samples).filter(|(a, _)| (0.05..=0.35).contains(&a.z_m)) {
        worst = worst.max((b.p_normal_pa / a.p_normal_pa - 1.0).abs());
    }
    let (r1, r3) = (rate_between(&one, 1.5, 3.0), rate_between(&sub, 1.5, 3.0));
    let updates = (fem(&sub).element_steps as f64) / ((fem(&sub).elements as f64) * sub.steps as f64);
    eprintln!(
        "stored pressure worst {worst:.4}, steady outflow {r1:.4} vs {r3:.4} kg/s, updates {updates:.3}"
    );
    assert!(worst < 0.005, "stored wall pressure differs by {:.2} %", 100.0 * worst);
    assert!((r3 / r1 - 1.0).abs() < 0.06, "steady outflow {r3} kg/s subcycled vs {r1} kg/s");
    assert!(fem(&sub).mass_balance_error.unwrap().abs() < 1e-9);
    assert_eq!(fem(&sub).inverted_element_steps, 0);
    assert!(updates < 0.85, "{updates}");
}

/// The damping does not throttle the classroom hopper's outflow below what its outlet imposes.
/// The stiffness-proportional damping of the discharge acted on the whole strain rate, β C:D: in
/// the fast plastic flow over the outlet it was a viscous stress ξ ρ c L D of the order of the
/// yield stress, and the coarse classroom hopper flowed at 0.72 kg/s against the 1.68 its
/// free-fall arch passes (Beverloo with Rose–Tanaka: 1.67; the DEM rung: 1.69). It now damps the
/// elastic strain rate only (β σ̇ after the return), and plastic flow is not throttled. The
/// tolerance, 10 %, allows for the outlet elements' density below the bulk's.
#[test]
fn the_damping_does_not_throttle_the_classroom_hoppers_imposed_outflow() {
    let scene = resolve_preset("classroom").unwrap();
    let s = coarse_run(&scene, 0.1).snapshot();
    let (t, out) = *s.discharge_series.last().unwrap();
    let rate = out / t;
    let arch = fem(&s).free_fall_arch_rate_kg_s;
    assert!(s.discharged_fraction >= 0.1, "stopped at {:.3}", s.discharged_fraction);
    assert!((rate / arch - 1.0).abs() < 0.10, "FEM {rate:.3} kg/s against the imposed arch's {arch:.3}");
}

/// With the outlet left free (`FemOutlet::Free`: no speed imposed, no stress-free zone drawn in,
/// only the disconnection of loosened elements) the rate is the continuum's own prediction, and
/// it must scale with the outlet diameter as Beverloo's D^2.5 does — the scaling Dunatunga &
/// Kamrin (2015, J. Fluid Mech. 779) found for a continuum with a stress-free state below a
/// critical density. The classroom hopper, coarse, at outlets of 45, 60 and 90 mm: the
/// least-squares exponent of the steady rate against D must lie in 2.5 ± 0.3 (measured 2.64;
/// the medium mesh gives 2.66). The grains' empty annulus (Beverloo's k d) has no counterpart in
/// a continuum, so the fit is on D itself.
#[test]
fn a_free_outlets_predicted_rate_grows_as_the_outlet_diameter_to_the_two_and_a_half() {
    let points: Vec<(f64, f64)> = [0.045, 0.06, 0.09]
        .iter()
        .map(|&d| {
            let mut scene = resolve_preset("classroom").unwrap();
            scene.geometry.bottom =
                siloscope_solvers::scene::Bottom::Hopper { half_angle_deg: 30.0, outlet_diameter_m: d };
            scene.numerics.fem_outlet = FemOutlet::Free;
            let s = coarse_run(&scene, 0.3).snapshot();
            assert!(
                !s.jammed() && fem(&s).mass_balance_error.unwrap().abs() < 1e-9,
                "D = {d}: {:?}",
                s.warnings
            );
            let rate = RunFigures::of(&scene, &s).discharge_rate_kg_s.expect("a steady rate");
            (d.ln(), rate.ln())
        })
        .collect();
    let n = points.len() as f64;
    let (mx, my) = points.iter().fold((0.0, 0.0), |(a, b), p| (a + p.0 / n, b + p.1 / n));
    let (sxy, sxx) =
        points.iter().fold((0.0, 0.0), |(a, b), p| (a + (p.0 - mx) * (p.1 - my), b + (p.0 - mx).powi(2)));
    let exponent = sxy / sxx;
    assert!((exponent - 2.5).abs() <= 0.3, "rate ∝ D^{exponent:.2}");
}

/// The classroom hopper discharged to the end stops cleanly. Near the end of a hopper's
/// discharge the solid left in the mesh loosens as a whole (below the disconnection density on
/// average); the remap then ran away, the run turned NaN at 92.7 % and the whole discharge
/// average was dropped. The discharge now ends, with its warning, once the mean density of what
/// is left falls below the disconnection density, and its results stand (mass still conserved).
#[test]
fn a_hopper_discharged_to_the_end_stops_cleanly_when_the_rest_has_loosened() {
    let scene = resolve_preset("classroom").unwrap();
    let s = coarse_run(&scene, 0.99).snapshot();
    assert!(s.warnings.iter().any(|w| w.contains("has loosened")), "{:?}", s.warnings);
    assert!(!s.warnings.iter().any(|w| w.contains("NaN") || w.contains("diverged")), "{:?}", s.warnings);
    assert!(s.discharged_fraction > 0.8, "ended at {:.3}", s.discharged_fraction);
    assert!(s.wall_discharge_avg.is_some(), "the discharge average was dropped");
    assert!(fem(&s).mass_balance_error.unwrap().abs() < 1e-9, "{}", fem(&s).mass_balance_error.unwrap());
}

/// The TUI advances the solver in slices of one frame's wall time, scripts in one call: the
/// result must not depend on where the slices fall (a run is a function of the scene and the
/// options alone). Classroom hopper, coarse, to 5 %: one call against slices of 64 fine steps
/// (`advance` with a zero budget stops at the first multiple of 64), compared bit for bit on
/// the node positions, the outflow, the wall pressure and the flow channel.
#[test]
fn a_run_is_the_same_however_its_advance_calls_are_sliced() {
    let scene = resolve_preset("classroom").unwrap();
    let whole = coarse_run(&scene, 0.05).snapshot();
    let mut f = FemSolver::new(
        &scene,
        &RunOptions { resolution: Some(Resolution::Coarse), until_fraction: 0.05, discharge_time_s: None },
    )
    .unwrap();
    let mut calls = 0;
    while !f.finished() {
        f.advance(std::time::Duration::ZERO);
        calls += 1;
    }
    let sliced = f.snapshot();
    assert!(calls > 100, "{calls} calls");
    assert_eq!(whole.steps, sliced.steps);
    let nodes = |s: &siloscope_solvers::snapshot::Snapshot| match &s.material {
        siloscope_solvers::snapshot::Material::Mesh { nodes, .. } => nodes.clone(),
        _ => panic!("a mesh"),
    };
    assert_eq!(nodes(&whole), nodes(&sliced));
    assert_eq!(fem(&whole).mass_out_kg.to_bits(), fem(&sliced).mass_out_kg.to_bits());
    let p = |s: &siloscope_solvers::snapshot::Snapshot| {
        s.wall_discharge_avg
            .as_ref()
            .unwrap()
            .samples
            .iter()
            .map(|w| w.p_normal_pa.to_bits())
            .collect::<Vec<_>>()
    };
    assert_eq!(p(&whole), p(&sliced));
    assert_eq!(whole.fcb_wall_z_m.map(f64::to_bits), sliced.fcb_wall_z_m.map(f64::to_bits));
}

/// Tracers ride with the material. They used to be moved by the velocity averaged over coarse
/// cells for five fine steps at each remap, however many steps the remap interval held (about
/// eight on a flat floor): they lagged the material. Each tracer stands for the ring of solid
/// round its seeding point (volume ∝ r R(z)); the share of that volume whose tracers have passed
/// the outlet must be the discharged mass fraction — an independent measure, the remap's outflow
/// — up to the dilation of the flowing solid and the tracers' spacing (20 across, 24 rows).
/// Measured: 0.298 against 0.300; with the old five-eighths of the time, 0.192.
#[test]
fn the_tracers_leave_the_silo_with_the_material() {
    let scene = resolve_preset("classroom").unwrap();
    let mut f = FemSolver::new(
        &scene,
        &RunOptions { resolution: Some(Resolution::Coarse), until_fraction: 0.3, discharge_time_s: None },
    )
    .unwrap();
    while f.stage() != Stage::Discharge {
        f.advance(std::time::Duration::ZERO);
    }
    let seeded = f.tracers();
    assert!(seeded.len() > 300, "{} tracers", seeded.len());
    let g = &scene.geometry;
    let weight = |t: &siloscope_solvers::snapshot::TracerDot| t.r_m * g.wall_radius_at(t.z_m);
    f.run_to_end();
    let s = f.snapshot();
    let left: std::collections::HashSet<u32> = s.tracers.iter().map(|t| t.id).collect();
    let gone: f64 = seeded.iter().filter(|t| !left.contains(&t.id)).map(weight).sum();
    let share = gone / seeded.iter().map(weight).sum::<f64>();
    assert!(s.discharged_fraction >= 0.3);
    assert!(
        (share - s.discharged_fraction).abs() < 0.02,
        "tracer volume gone {share:.3} against the discharged fraction {:.3}",
        s.discharged_fraction
    );
}

/// The corn silo's experiment (docs/theory.md §5(b)) found the pressure at the transition (T1) lower
/// with the insert. Read in bands half the silo's radius tall (0.2 m in the corn silo), T1,
/// 0.05 mm above the transition, would be half the hopper wall below it, where the insert raises
/// the pressure, and the insert would seem to do nothing (stored T1 5.34 against 5.52 kPa;
/// docs/validation.md §F10). Read at the height of the level (120 bands, finer than the wall's rows), the
/// stored T1 is a third lower with the insert, as the load the insert takes off the transition
/// implies; the hopper below it (H4) and the cylinder above (C1) change by less.
#[test]
fn the_insert_lowers_the_stored_pressure_at_the_transition() {
    let t1 = |name: &str| {
        let scene = resolve_preset(name).unwrap();
        let z = scene.levels.iter().find(|l| l.name == "T1").unwrap().z_m;
        let s = fill_only(&scene).snapshot();
        s.wall_filling.as_ref().unwrap().normal_pressure_at(z).unwrap()
    };
    let (without, with) = (t1("corn-hopper"), t1("corn-hopper-insert"));
    assert!(with < 0.85 * without, "T1 {with:.0} Pa with the insert against {without:.0} Pa without");
}

/// The reduced-stiffness lever (`numerics.fem_stiffness_scale`): the continuum's stable step is
/// L/c with c = √(M/ρ), so E × s lengthens it by exactly 1/√s; and the stored wall pressure, set
/// by K and μ rather than by E (Janssen), stays within 2 % at every named level of the classroom
/// hopper at s = 0.25 (the preset's default; 0.2 % measured) against the sand's full E. The run
/// states s in its warnings and its figures.
#[test]
fn a_softer_continuum_steps_longer_and_stores_the_same_wall_pressure() {
    let mut stiff = resolve_preset("classroom").unwrap();
    stiff.numerics.fem_stiffness_scale = Some(1.0);
    let soft = resolve_preset("classroom").unwrap();
    assert_eq!(soft.numerics.fem_stiffness(), 0.25);
    let run =
        RunOptions { resolution: Some(Resolution::Coarse), until_fraction: 0.0, discharge_time_s: None };
    let dt = |scene: &Scene| FemSolver::new(scene, &run).unwrap().snapshot().time_step_s;
    let ratio = dt(&soft) / dt(&stiff);
    assert!((ratio - 2.0).abs() < 1e-9, "step ratio {ratio}");
    let (a, b) = (coarse_run(&stiff, 0.0).snapshot(), coarse_run(&soft, 0.0).snapshot());
    assert!(b.warnings.iter().any(|w| w.contains("reduced stiffness")), "{:?}", b.warnings);
    assert_eq!(fem(&b).stiffness_scale, 0.25);
    let (pa, pb) = (a.wall_filling.unwrap(), b.wall_filling.unwrap());
    for level in &soft.levels {
        let at = |p: &siloscope_solvers::snapshot::WallProfile| p.normal_pressure_at(level.z_m).unwrap();
        let (x, y) = (at(&pa), at(&pb));
        assert!((y / x - 1.0).abs() < 0.02, "{}: {y:.0} Pa at s = 0.25 against {x:.0} Pa", level.name);
    }
}
