//! The built-in presets: every one loads, runs through `siloscope analytic --json`, and carries the
//! silos of the papers (docs/theory.md §5(b)–(d)) as the paper states them. Expected numbers are
//! computed here from the papers' inputs (or quoted from docs/theory.md §5, which computed them
//! independently), not read back from the solver.

mod common;

use std::path::Path;

use serde_json::Value;
use siloscope_solvers::scene::{Bottom, InsertKind, ParticleShape, Scene, load_scene, resolve_preset};

/// Every built-in preset, in the order `siloscope presets` lists them, with its number of named levels.
const PRESETS: &[(&str, usize)] = &[
    ("classroom", 4),
    ("edinburgh-flat", 7),
    ("flat-model", 5),
    ("corn-hopper", 9),
    ("corn-hopper-insert", 9),
    ("leon-wheat", 6),
    ("wheat-200-30", 3),
    ("wheat-200-60", 3),
    ("wheat-105-30", 3),
    ("wheat-105-60", 3),
    ("spheres-200-30", 3),
];

/// The exit status, stdout and stderr of a `siloscope` command line.
fn siloscope(args: &[&str]) -> (i32, String, String) {
    let out = common::siloscope(args);
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn analytic(preset: &str) -> Value {
    let (code, stdout, stderr) = siloscope(&["analytic", "--preset", preset, "--json"]);
    assert_eq!(code, 0, "analytic --preset {preset} failed: {stderr}");
    serde_json::from_str(&stdout).unwrap_or_else(|e| panic!("{preset}: analytic output is not JSON: {e}"))
}

fn scene(name: &str) -> Scene {
    resolve_preset(name).unwrap_or_else(|e| panic!("{e}"))
}

fn num(v: &Value, path: &str) -> f64 {
    let mut cur = v;
    for key in path.split('.') {
        cur = &cur[key];
    }
    cur.as_f64().unwrap_or_else(|| panic!("{path} is not a number: {cur}"))
}

fn level<'a>(report: &'a Value, name: &str) -> &'a Value {
    report["levels"]
        .as_array()
        .expect("levels array")
        .iter()
        .find(|l| l["name"] == name)
        .unwrap_or_else(|| panic!("no level {name}"))
}

fn close(what: &str, got: f64, want: f64, rel: f64) {
    assert!(
        ((got - want) / want).abs() <= rel,
        "{what}: got {got}, expected {want} within {:.2} %",
        rel * 100.0
    );
}

/// Hopper height from outlet and half-angle: (R − r_o) / tan β.
fn hopper_height(d_c: f64, d_o: f64, beta_deg: f64) -> f64 {
    (0.5 * d_c - 0.5 * d_o) / beta_deg.to_radians().tan()
}

/// Volume of a union of spheres centred on the x axis (all clumps of the wheat papers,
/// docs/theory.md §5(c)–(d)), by slicing.
fn collinear_clump_volume(spheres: &[[f64; 4]]) -> f64 {
    for s in spheres {
        assert!(s[1] == 0.0 && s[2] == 0.0, "clump spheres expected on the x axis");
    }
    let lo = spheres.iter().map(|s| s[0] - s[3]).fold(f64::INFINITY, f64::min);
    let hi = spheres.iter().map(|s| s[0] + s[3]).fold(f64::NEG_INFINITY, f64::max);
    let n = 20_000;
    let h = (hi - lo) / n as f64;
    (0..n)
        .map(|i| {
            let x = lo + (i as f64 + 0.5) * h;
            let r2 = spheres.iter().map(|s| s[3] * s[3] - (x - s[0]).powi(2)).fold(0.0, f64::max);
            std::f64::consts::PI * r2 * h
        })
        .sum()
}

#[test]
fn presets_lists_every_preset_in_order() {
    let (code, stdout, stderr) = siloscope(&["presets"]);
    assert_eq!(code, 0, "{stderr}");
    let names: Vec<&str> = stdout.lines().filter_map(|l| l.split_whitespace().next()).collect();
    let expected: Vec<&str> = PRESETS.iter().map(|(n, _)| *n).collect();
    assert_eq!(names, expected);
    for line in stdout.lines() {
        let description = line.split_once(' ').map(|(_, d)| d.trim()).unwrap_or("");
        assert!(!description.is_empty(), "preset without description: {line}");
    }
}

#[test]
fn every_preset_loads_and_runs_the_analytic_rung() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("presets");
    for &(name, n_levels) in PRESETS {
        // The built-in copy is the file on disk, and its name is the file stem.
        let builtin = scene(name);
        let file = load_scene(&dir.join(format!("{name}.toml"))).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(builtin, file, "{name}: built-in preset differs from presets/{name}.toml");
        assert_eq!(builtin.name, name);
        assert!(!builtin.source.trim().is_empty(), "{name}: no source");

        let report = analytic(name);
        assert_eq!(report["preset"], name);
        let levels = report["levels"].as_array().unwrap_or_else(|| panic!("{name}: no levels array"));
        assert_eq!(levels.len(), n_levels, "{name}: number of levels");
        for (l, spec) in levels.iter().zip(&builtin.levels) {
            assert_eq!(l["name"], spec.name.as_str());
            assert!((num(l, "z_m") - spec.z_m).abs() < 1e-4, "{name}: level {} height", spec.name);
            let p = num(l, "en1991.p_fill_kpa");
            assert!(p.is_finite() && p > 0.0, "{name}: level {} has EN filling pressure {p}", spec.name);
        }
        let pattern = &report["flow_pattern"];
        assert!(pattern == "mass" || pattern == "funnel", "{name}: flow_pattern {pattern}");
        assert!(num(&report, "discharge_rate_kg_s.beverloo") > 0.0);
        assert!(num(&report, "discharge_rate_kg_s.oldal") > 0.0);
    }
}

#[test]
fn levels_are_ordered_and_in_the_right_region() {
    for &(name, _) in PRESETS {
        let s = scene(name);
        let t = s.geometry.transition_z();
        for w in s.levels.windows(2) {
            assert!(w[0].z_m < w[1].z_m, "{name}: levels not bottom-up");
        }
        for l in &s.levels {
            assert!(l.z_m <= s.geometry.surface_z(), "{name}: level {} above the solid", l.name);
            // Hopper silos name their levels H (hopper), T (transition, read on the cylinder side), C.
            if s.geometry.hopper_half_angle().is_none() {
                continue;
            }
            match l.name.chars().next() {
                Some('H') => assert!(l.z_m < t, "{name}: {} not in the hopper", l.name),
                Some('T') => {
                    assert!(l.z_m >= t && l.z_m - t < 2e-4, "{name}: {} not at the transition", l.name)
                }
                Some('C') => assert!(l.z_m > t, "{name}: {} not in the cylinder", l.name),
                _ => {}
            }
        }
    }
}

/// The corn silo (docs/theory.md §5(b)): D 0.8 m, cylinder 1.5 m, cone half-angle 50°, outlet 25 mm,
/// φ 23°, ψ_DP 30° → β_DP 33.4°.
#[test]
fn corn_hopper_matches_its_paper() {
    let s = scene("corn-hopper");
    let r = analytic("corn-hopper");
    // h_c/d_c = 1.5 / 0.8 = 1.875: EN 1991-4 intermediate, C_h = 1 + 0.15 (h_c/d_c − 1), C_w = 1 + 0.10 (…).
    close("h_c/d_c", num(&r, "slenderness.hc_over_dc"), 1.875, 1e-9);
    assert_eq!(r["slenderness"]["class"], "intermediate");
    close("C_h", num(&r, "slenderness.c_h"), 1.0 + 0.15 * 0.875, 1e-9);
    close("C_w", num(&r, "slenderness.c_w"), 1.0 + 0.10 * 0.875, 1e-9);
    // The hopper implied by the outlet and the half-angle, and the whole silo (the paper's §4.1: 1.80 m).
    let h_h = hopper_height(0.8, 0.025, 50.0);
    close("transition height", num(&r, "geometry.transition_z_m"), h_h, 1e-9);
    assert!(
        (s.geometry.top_z() - 1.80).abs() < 0.05,
        "silo height {} vs the paper's 1.80 m",
        s.geometry.top_z()
    );
    // Corn 800 kg/m³ (not kg/cm³), K = 1.1 (1 − sin 23°) = 0.670, the paper's plane-strain DP β = 33.4°.
    close("γ", num(&r, "janssen_constants.gamma_kn_m3"), 0.8 * 9.81, 1e-9);
    close("K", num(&r, "janssen_constants.K"), 1.1 * (1.0 - 23f64.to_radians().sin()), 1e-9);
    assert!((num(&r, "drucker_prager.beta_deg") - 33.4).abs() < 0.05);
    // docs/theory.md §5(b): μ = 0.35, depth 1.5 m → Janssen p_hf = 3.71 kPa, p_vf = 5.54 kPa at the
    // transition.
    let t1 = level(&r, "T1");
    close("T1 Janssen p_hf", num(t1, "janssen.p_hf_kpa"), 3.71, 0.01);
    close("T1 Janssen p_vf", num(t1, "janssen.p_vf_kpa"), 5.54, 0.01);
    // docs/theory.md §5(b): shallow hopper and funnel flow without an insert (Jenike θ_c = 32.1° < 50°).
    assert_eq!(r["hopper"]["class"], "shallow");
    assert_eq!(r["flow_pattern"], "funnel");
    assert!((num(&r, "jenike_critical_half_angle_deg") - 32.1).abs() < 0.1);
    for n in ["H1", "H2", "H3", "H4"] {
        assert_eq!(level(&r, n)["region"], "hopper");
    }
    for n in ["T1", "C1", "C2", "C3", "C4"] {
        assert_eq!(level(&r, n)["region"], "cylinder");
    }
    // The paper's grains (3–4 mm) put the 25 mm outlet just inside Beverloo's range (≥ 6 d).
    let d0_over_d = s.geometry.outlet_diameter() / s.bulk.grain_diameter_m;
    assert!((6.0..8.5).contains(&d0_over_d), "outlet / grain = {d0_over_d}");
}

/// The corn silo's CTC insert (docs/theory.md §5(b)): diameter D/4, 60° to the horizontal, widest
/// section at the transition.
#[test]
fn corn_hopper_insert_is_the_same_silo_with_the_ctc_insert() {
    let plain = scene("corn-hopper");
    let s = scene("corn-hopper-insert");
    assert_eq!(s.bulk, plain.bulk);
    assert_eq!(s.levels, plain.levels);
    assert_eq!(s.geometry.bottom, plain.geometry.bottom);
    assert_eq!(s.geometry.cylinder_height_m, plain.geometry.cylinder_height_m);
    let ins = s.geometry.insert.as_ref().expect("insert");
    let InsertKind::ConeTopTruncatedBottom { bottom_angle_deg, bottom_diameter_m } = ins.kind else {
        panic!("corn's insert is a CTC: {:?}", ins.kind)
    };
    close("insert diameter", ins.diameter_m, 0.8 / 4.0, 1e-12);
    assert_eq!(ins.top_angle_deg, 60.0);
    assert_eq!(bottom_angle_deg, 60.0);
    let t = hopper_height(0.8, 0.025, 50.0);
    assert!((ins.height_m - t).abs() < 1e-3, "widest section at {} m, transition at {t} m", ins.height_m);
    // Lower cone ends above the outlet plane and clear of the hopper wall all the way down.
    let (r, rb) = (0.5 * ins.diameter_m, 0.5 * bottom_diameter_m);
    let tan60 = 60f64.to_radians().tan();
    let bottom_z = ins.height_m - (r - rb) * tan60;
    assert!(bottom_z > 0.0);
    for i in 0..=100 {
        let z = bottom_z + (ins.height_m - bottom_z) * i as f64 / 100.0;
        let insert_r = rb + (z - bottom_z) / tan60;
        let wall_r = 0.0125 + z * 50f64.to_radians().tan();
        assert!(insert_r < wall_r, "insert touches the hopper wall at z = {z}");
    }
    // Tip inside the solid.
    assert!(ins.height_m + r * tan60 < s.geometry.surface_z());
    let rep = analytic("corn-hopper-insert");
    let warned =
        rep["warnings"].as_array().unwrap().iter().any(|w| w.as_str().unwrap_or("").contains("insert"));
    assert!(warned, "the analytic rung should say what it does with the insert");
}

/// docs/theory.md §5(c): the León silo and its wheat.
#[test]
fn leon_wheat_matches_its_paper() {
    let s = scene("leon-wheat");
    let r = analytic("leon-wheat");
    // Hopper 0.48 m high with a 0.35 m outlet under a 1 m cylinder: β = atan(0.325 / 0.48) = 34.1°.
    close("transition height", num(&r, "geometry.transition_z_m"), 0.48, 1e-9);
    assert!((s.geometry.hopper_half_angle().unwrap() - 34.1).abs() < 0.01);
    close("h_c/d_c", num(&r, "slenderness.hc_over_dc"), 2.0, 1e-9);
    assert_eq!(r["slenderness"]["class"], "slender");
    // docs/theory.md §5(c): at the transition (z = 2 m) p_hf 4.34, p_wf 0.867, p_vf 13.0 kPa; z_o 3.75 m.
    let t1 = level(&r, "T1");
    assert_eq!(t1["region"], "cylinder");
    close("T1 Janssen p_hf", num(t1, "janssen.p_hf_kpa"), 4.34, 0.01);
    close("T1 Janssen p_wf", num(t1, "janssen.p_wf_kpa"), 0.867, 0.01);
    close("T1 Janssen p_vf", num(t1, "janssen.p_vf_kpa"), 13.0, 0.01);
    close("T1 EN discharge (C_h = 1.15)", num(t1, "en1991.p_discharge_kpa"), 4.99, 0.01);
    close("z_o", num(&r, "janssen_constants.z_o_m"), 3.75, 0.01);
    // Discharge K = 0.724 → p_hf 7.20 kPa at the transition (docs/theory.md §5(c)).
    close("T1 Janssen p_hf with K = 0.724", num(t1, "janssen.p_hf_discharge_kpa"), 7.20, 0.01);
    // Steep hopper; F_f 0.954 (n 0.473), F_e 1.28 (n 1.31) per docs/theory.md §5(c).
    assert_eq!(r["hopper"]["class"], "steep");
    close("F_f", num(&r, "hopper.filling.F"), 0.954, 0.005);
    close("F_e", num(&r, "hopper.discharge.F"), 1.28, 0.005);
    // DEM: the three-sphere clump of the paper (radii 1.25 / 1.5 / 1.25 mm), Table 2 values, ×10 coarse-grained.
    let p = s.particles.as_ref().expect("particles");
    let ParticleShape::Clump { spheres } = &p.shape else { panic!("clump expected") };
    let radii: Vec<f64> = spheres.iter().map(|s| s[3]).collect();
    assert_eq!(radii, vec![0.00125, 0.0015, 0.00125]);
    close("outer centre distance", spheres[2][0] - spheres[0][0], 0.0015, 1e-9);
    assert_eq!((p.density_kg_m3, p.poisson_ratio, p.shear_modulus_pa), (1430.0, 0.4, 3.58e8));
    assert_eq!((p.particle_particle.restitution, p.particle_wall.restitution), (0.5, 0.6));
    assert_eq!((p.particle_particle.sliding_friction, p.particle_wall.sliding_friction), (0.3, 0.25));
    close("steel G = E / 2(1 + ν)", p.wall_shear_modulus_pa, 2.1e11 / 2.6, 1e-4);
    assert_eq!(s.numerics.coarse_grain_factor, Some(10.0));
    assert_eq!(s.numerics.time_step_fraction, 0.3);
    let w = s.wall.as_ref().expect("wall");
    assert_eq!((w.thickness_m, w.youngs_modulus_pa), (0.003, Some(2.1e11)));
    let d_eq = (6.0 * collinear_clump_volume(spheres) / std::f64::consts::PI).cbrt();
    close("grain diameter = clump volume-equivalent", s.bulk.grain_diameter_m, d_eq, 0.01);
}

/// The wheat DEM paper (docs/theory.md §5(d)): two rigs (Ø200/60 mm, Ø105/35 mm), cone half-angles
/// 30° and 60°, the large clump for the 200 mm silo and the fine one for the 105 mm silo.
#[test]
fn wheat_silos_match_their_paper() {
    for (name, d_c, d_o, beta) in [
        ("wheat-200-30", 0.2, 0.06, 30.0),
        ("wheat-200-60", 0.2, 0.06, 60.0),
        ("wheat-105-30", 0.105, 0.035, 30.0),
        ("wheat-105-60", 0.105, 0.035, 60.0),
    ] {
        let s = scene(name);
        let g = &s.geometry;
        close(&format!("{name} diameter"), g.diameter(), d_c, 1e-12);
        assert_eq!(g.bottom, Bottom::Hopper { half_angle_deg: beta, outlet_diameter_m: d_o }, "{name}");
        let r = analytic(name);
        close(
            &format!("{name} cone height"),
            num(&r, "geometry.transition_z_m"),
            hopper_height(d_c, d_o, beta),
            1e-9,
        );

        let p = s.particles.as_ref().expect("particles");
        let ParticleShape::Clump { spheres } = &p.shape else { panic!("{name}: clump expected") };
        let radii: Vec<f64> = spheres.iter().map(|s| s[3]).collect();
        let (want_radii, want_gap, want_rho) = if d_c > 0.15 {
            (vec![0.0025, 0.003, 0.0025], 0.002, 1460.0) // Table 1, the mixed-flow-dryer grain
        } else {
            (vec![0.00125, 0.0015, 0.00125], 0.0015, 1430.0) // Table 2, the new, finer grain
        };
        assert_eq!(radii, want_radii, "{name}");
        close(&format!("{name} outer centre distance"), spheres[2][0] - spheres[0][0], want_gap, 1e-9);
        assert_eq!(p.density_kg_m3, want_rho, "{name}");
        assert_eq!((p.shear_modulus_pa, p.poisson_ratio), (3.58e8, 0.4), "{name}");
        assert_eq!((p.wall_shear_modulus_pa, p.wall_poisson_ratio), (8.0e10, 0.3), "{name}");
        assert_eq!((p.particle_particle.restitution, p.particle_wall.restitution), (0.5, 0.6));
        assert_eq!((p.particle_particle.sliding_friction, p.particle_wall.sliding_friction), (0.3, 0.25));
        assert_eq!((p.particle_particle.rolling_friction, p.particle_wall.rolling_friction), (0.01, 0.01));
        let d_eq = (6.0 * collinear_clump_volume(spheres) / std::f64::consts::PI).cbrt();
        close(&format!("{name} grain diameter"), s.bulk.grain_diameter_m, d_eq, 0.01);
        // Each rig's grain passes its outlet with more than six diameters to spare.
        assert!(d_o / d_eq > 6.0, "{name}: outlet {d_o} m is {:.1} grain diameters", d_o / d_eq);
    }
    // The paper's reason for the fine grain: the large one arches over the 35 mm outlet (< 6 diameters).
    let ParticleShape::Clump { spheres } = scene("wheat-200-30").particles.unwrap().shape else {
        unreachable!()
    };
    let d_large = (6.0 * collinear_clump_volume(&spheres) / std::f64::consts::PI).cbrt();
    assert!(0.035 / d_large < 6.0);
}

/// The DEM-vs-LIGGGHTS verification scene: 27 000 spheres of 7 mm in the Ø200 mm, 30° silo.
#[test]
fn spheres_200_30_is_the_verification_scene() {
    let s = scene("spheres-200-30");
    let g = &s.geometry;
    assert_eq!(g.bottom, Bottom::Hopper { half_angle_deg: 30.0, outlet_diameter_m: 0.06 });
    close("diameter", g.diameter(), 0.2, 1e-12);
    let p = s.particles.as_ref().expect("particles");
    assert_eq!(p.shape, ParticleShape::Sphere { radius_m: 0.0035 });
    assert_eq!(p.count, Some(27_000));
    assert_eq!(p.density_kg_m3, 1430.0);
    // E = 5 MPa for particles (ν 0.4) and walls (ν 0.3), given as G = E / (2 (1 + ν)).
    close("particle E", 2.0 * p.shear_modulus_pa * (1.0 + p.poisson_ratio), 5.0e6, 1e-4);
    close("wall E", 2.0 * p.wall_shear_modulus_pa * (1.0 + p.wall_poisson_ratio), 5.0e6, 1e-4);
    assert_eq!((p.poisson_ratio, p.wall_poisson_ratio), (0.4, 0.3));
    assert_eq!((p.particle_particle.restitution, p.particle_wall.restitution), (0.5, 0.6));
    assert_eq!((p.particle_particle.sliding_friction, p.particle_wall.sliding_friction), (0.3, 0.25));
    assert_eq!((p.particle_particle.rolling_friction, p.particle_wall.rolling_friction), (0.01, 0.01));
    assert_eq!(s.numerics.time_step_s, Some(8.0e-5));
    // 8e-5 s is below the Rayleigh time π r √(ρ/G) / (0.1631 ν + 0.8766).
    let t_r = std::f64::consts::PI * 0.0035 * (1430.0 / p.shear_modulus_pa).sqrt() / (0.1631 * 0.4 + 0.8766);
    assert!(8.0e-5 < 0.3 * t_r, "dt = {:.2} of the Rayleigh time", 8.0e-5 / t_r);
    // "Filled about 200 mm above the cone top": 27 000 spheres in the cone plus that cylinder pack at a
    // random-packing fraction (0.58–0.64).
    assert!((g.fill_height() - 0.2).abs() < 1e-12);
    let h = hopper_height(0.2, 0.06, 30.0);
    let cone = std::f64::consts::PI * h / 3.0 * (0.1f64.powi(2) + 0.1 * 0.03 + 0.03f64.powi(2));
    let cylinder = std::f64::consts::PI * 0.1f64.powi(2) * 0.2;
    let solid = 27_000.0 * 4.0 / 3.0 * std::f64::consts::PI * 0.0035f64.powi(3);
    let packing = solid / (cone + cylinder);
    assert!((0.58..0.64).contains(&packing), "packing fraction {packing}");
    // The bulk density chosen for the continuum rungs is that packing times the particle density.
    close("bulk density", s.bulk.density(), packing * 1430.0, 0.01);
}

/// The corn silo's paper gives a Drucker–Prager dilation ψ = 30° above its Mohr–Coulomb φ = 23°; that
/// is admissible (plane-strain ψ_MC = 19.9° < φ, docs/theory.md §4.3 D3), but an MC dilation above φ
/// is still refused.
#[test]
fn dilation_is_checked_through_its_mohr_coulomb_equivalent() {
    let text = include_str!("../presets/edinburgh-flat.toml")
        .replace("dilation_angle_deg = 3.0", "dilation_angle_deg = 30.0");
    let with_phi =
        |phi: &str| text.replace("friction_angle_deg = 35.0", &format!("friction_angle_deg = {phi}"));
    assert!(siloscope_solvers::scene::parse_scene(&with_phi("20.0"), "t").is_ok());
    let err = siloscope_solvers::scene::parse_scene(&with_phi("19.0"), "t").unwrap_err();
    assert_eq!(err.field, "bulk.dilation_angle_deg");
}
