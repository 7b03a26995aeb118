//! `siloscope run`'s output folder checked by content, for each rung on a small scene:
//! docs/commands.md ("The output folder") documents these files, and a header with `null`s or NaNs
//! under it would pass a check of the headers alone. Each number is checked against what it must
//! be: the Janssen column against the analytic model, the mass-out curve against the summary's
//! discharged fraction, the steady window against the run's bound.

use std::path::{Path, PathBuf};

use serde_json::Value;
use siloscope_solvers::analytic::AnalyticModel;
use siloscope_solvers::scene::{Scene, parse_scene, resolve_preset};

mod common;

fn out_dir(name: &str) -> PathBuf {
    common::fresh_dir("run_outputs", name)
}

fn run(preset: &str, rung: &str, bound: &[&str], dir: &Path) {
    let mut args = vec!["run", "--preset", preset, "--rung", rung, "--out", dir.to_str().unwrap()];
    args.extend_from_slice(bound);
    let out = common::siloscope(&args);
    assert!(out.status.success(), "{rung}: {}", String::from_utf8_lossy(&out.stderr));
}

fn summary(dir: &Path) -> Value {
    common::read_json(&dir.join("summary.json"))
}

/// A finite number at `key`, or the test fails naming it.
#[track_caller]
fn number(v: &Value, key: &str) -> f64 {
    let x = v[key].as_f64().unwrap_or_else(|| panic!("{key} is not a number: {}", v[key]));
    assert!(x.is_finite(), "{key} = {x}");
    x
}

/// The rows of a CSV file under its header, each field parsed as a number where it must be one.
fn rows(path: &Path, header: &str) -> Vec<Vec<String>> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some(header), "{}", path.display());
    let width = header.split(',').count();
    lines
        .map(|l| {
            let f: Vec<String> = l.split(',').map(str::to_string).collect();
            assert_eq!(f.len(), width, "{}: {l}", path.display());
            f
        })
        .collect()
}

#[track_caller]
fn finite(field: &str) -> f64 {
    let x: f64 = field.parse().unwrap_or_else(|_| panic!("{field:?} is not a number"));
    assert!(x.is_finite(), "{field}");
    x
}

/// What every rung's folder holds: the summary's documented fields with numbers in them, the wall
/// pressure per stage with the analytic model's Janssen and EN 1991-4 columns, the mass-out curve
/// rising to the discharged mass.
fn check_common(dir: &Path, scene: &Scene, rung: &str, end_reasons: &[&str]) -> Value {
    let v = summary(dir);
    assert_eq!(v["solver"], rung);
    assert_eq!(v["finished"], true, "{rung}: {}", v["end_reason"]);
    let end = v["end_reason"].as_str().unwrap();
    assert!(end_reasons.contains(&end), "{rung} ended {end}");
    assert!(number(&v, "wall_time_s") >= 0.0);
    let fraction = number(&v, "discharged_fraction");
    assert!((0.0..=1.0).contains(&fraction));
    let levels = v["levels"].as_array().unwrap();
    assert_eq!(levels.len(), scene.levels.len());
    for (l, s) in levels.iter().zip(&scene.levels) {
        assert_eq!(l["name"], s.name.as_str());
        assert!((number(l, "z_m") - s.z_m).abs() < 1e-12);
        assert!(number(l, "p_fill_kpa") >= 0.0, "{rung} {}", s.name);
    }
    // the wall pressure: stages in order, heights rising within each, the reference columns the
    // analytic model's own numbers at that height (to the file's rounding)
    let model = AnalyticModel::new(scene);
    let header = "stage,z_m,p_normal_kpa,p_shear_kpa,janssen_kpa,en1991_kpa,slip_mm_s";
    let wall = rows(&dir.join("wall_pressure.csv"), header);
    assert!(!wall.is_empty(), "{rung}: no wall pressure rows");
    let mut last: Option<(String, f64)> = None;
    let mut janssen_checked = 0;
    for r in &wall {
        assert!(["filling", "discharge", "steady", "final"].contains(&r[0].as_str()), "stage {}", r[0]);
        let z = finite(&r[1]);
        if let Some((stage, z0)) = &last
            && *stage == r[0]
        {
            assert!(z > *z0, "{rung}: heights not rising in {stage}");
        }
        last = Some((r[0].clone(), z));
        // the last state is one step's contacts: a particle's viscous pull as it leaves the wall
        // can make a band of few contacts read a few pascals of tension (−0.8 Pa seen)
        let floor = if r[0] == "final" { -0.01 } else { 0.0 };
        assert!(finite(&r[2]) >= floor, "{rung} {} z {z}: {} kPa", r[0], r[2]);
        finite(&r[3]);
        let at = model.at(z);
        match at.janssen {
            Some(j) => {
                assert!((finite(&r[4]) - 1e-3 * j.p_hf).abs() < 1e-3, "{rung} z {z}: {} vs {}", r[4], j.p_hf);
                janssen_checked += 1;
            }
            None => assert!(r[4].is_empty(), "{rung} z {z}: a Janssen value in the hopper: {}", r[4]),
        }
        if !r[5].is_empty() {
            assert!(finite(&r[5]) >= 0.0);
        }
        if !r[6].is_empty() {
            finite(&r[6]);
        }
    }
    assert!(janssen_checked > 0, "{rung}: no row in the cylinder");
    // the bed's state: a simulated rung's filling (and, once it discharged, discharge) bands with
    // finite stresses; the analytic rung, told K and μ, has none
    let bed = rows(
        &dir.join("bed_state.csv"),
        "stage,z_m,sigma_v_kpa,p_normal_kpa,p_shear_kpa,lateral_ratio,wall_friction",
    );
    for r in &bed {
        assert!(["filling", "discharge"].contains(&r[0].as_str()), "bed stage {}", r[0]);
        (1..5).for_each(|k| {
            finite(&r[k]);
        });
    }
    let state = &v["filling_state"];
    assert_eq!(bed.iter().any(|r| r[0] == "filling"), !state.is_null(), "{rung}: filling rows");
    if rung == "analytic" {
        assert!(state.is_null() && bed.is_empty(), "the analytic rung is told K and μ");
    } else if !state.is_null() {
        assert!(number(state, "lateral_ratio") > 0.0 && number(state, "wall_friction").is_finite(), "{rung}");
    }
    // the mass-out curve: time rising, mass never falling, ending at the discharged mass
    let curve = rows(&dir.join("discharge.csv"), "t_s,mass_out_kg");
    let mut prev = (f64::NEG_INFINITY, 0.0);
    for r in &curve {
        let (t, m) = (finite(&r[0]), finite(&r[1]));
        assert!(t > prev.0 && m >= prev.1 - 1e-12, "{rung}: t {t} m {m} after {prev:?}");
        prev = (t, m);
    }
    let total = number(&v, "mass_total_kg");
    if fraction * total > 1e-3 {
        assert!(
            (prev.1 / (fraction * total) - 1.0).abs() < 0.02,
            "{rung}: the curve ends at {} kg, the summary says {fraction} of {total}",
            prev.1
        );
    }
    v
}

/// The discharging rungs' steady figures: the window inside the discharge, a positive rate, a
/// steady mean pressure at every level below the fill.
fn check_discharge(v: &Value, rung: &str) {
    let w = &v["steady_window"];
    let (a, b) = (number(w, "start_s"), number(w, "end_s"));
    assert!(0.0 <= a && a < b && b <= number(v, "discharge_time_s") + 1e-9, "{rung}: window {a}–{b}");
    assert!(number(v, "discharge_rate_kg_s") > 0.0);
    let below_fill = v["levels"].as_array().unwrap().iter().filter(|l| l["p_fill_kpa"].as_f64() > Some(0.0));
    for l in below_fill {
        assert!(number(l, "p_discharge_mean_kpa") >= 0.0, "{rung} {}", l["name"]);
        assert!(number(l, "p_discharge_peak_kpa") >= number(l, "p_discharge_mean_kpa") - 1e-9);
    }
}

#[test]
fn the_analytic_rungs_files_hold_the_closed_forms() {
    let dir = out_dir("analytic");
    run("edinburgh-flat", "analytic", &["--until", "0"], &dir);
    let scene = resolve_preset("edinburgh-flat").unwrap();
    let v = check_common(&dir, &scene, "analytic", &["closed-form"]);
    // the levels' filling pressure is Janssen's at the level
    let model = AnalyticModel::new(&scene);
    for l in v["levels"].as_array().unwrap() {
        let j = model.at(number(l, "z_m")).janssen.unwrap().p_hf;
        assert!((number(l, "p_fill_kpa") - 1e-3 * j).abs() < 1e-3 * j, "{}", l["name"]);
    }
}

#[test]
fn the_fem_rungs_files_hold_a_filling_and_a_discharge() {
    let dir = out_dir("fem");
    run("classroom", "fem", &["--until", "0.1"], &dir);
    let scene = resolve_preset("classroom").unwrap();
    let v = check_common(&dir, &scene, "fem", &["fraction"]);
    check_discharge(&v, "fem");
    assert!(number(&v, "discharged_fraction") >= 0.1);
    assert_eq!(number(&v, "stiffness_scale"), 0.25, "the preset's reduced stiffness is stated");
    assert_eq!(v["fem_outlet"], "arch");
    assert_eq!(v["discharge_rate_basis"], "imposed-arch", "an imposed rate must not pass for a prediction");
    let tracers = rows(&dir.join("tracers.csv"), "id,band,r_m,z_m");
    assert!(tracers.len() > 100);
    for t in &tracers {
        let (r, z) = (finite(&t[2]), finite(&t[3]));
        assert!((0.0..=scene.geometry.radius_m + 1e-9).contains(&r) && z <= scene.geometry.top_z() + 1e-9);
    }
}

#[test]
fn the_dem_rungs_files_hold_a_filling_and_a_discharge() {
    let (dir, scene) = run_text("small-dem", &small_dem(), "dem", &["--until", "0.3"]);
    let v = check_common(&dir, &scene, "dem", &["fraction"]);
    check_discharge(&v, "dem");
    assert!(number(&v, "particles") > 500.0);
    assert_eq!(v["discharge_rate_basis"], "predicted");
    // every body inserted is in the silo or has left through the outlet, exactly; the discharged
    // fraction is the share that left
    let (inserted, inside, out) =
        (number(&v, "bodies_inserted"), number(&v, "bodies_in_silo"), number(&v, "bodies_out"));
    assert_eq!(inserted, inside + out, "{inserted} inserted, {inside} in, {out} out");
    assert_eq!(number(&v, "bodies_escaped"), 0.0);
    assert!((out / inserted - number(&v, "discharged_fraction")).abs() < 1e-12);
    // the steady rate against Beverloo (C 0.58, k 1.5, the Rose–Tanaka factor of the hopper):
    // within Beverloo's own scatter (C ± 0.05, ±9 %) and the wedge's empty core on the axis, 15 %
    // (measured: 3.17 against 3.36 kg/s, −5.6 %)
    let beverloo = AnalyticModel::new(&scene).beverloo_kg_s;
    let rate = number(&v, "discharge_rate_kg_s");
    assert!((rate / beverloo - 1.0).abs() < 0.15, "DEM {rate:.3} kg/s against Beverloo {beverloo:.3}");
}

/// The free outlet (`--outlet free`): the rate is the continuum's own, and the summary says so;
/// it flows at a rate distinct from the imposed arch's (classroom: 1.91 against 1.65 kg/s to 30 %,
/// docs/validation.md F12), which shows the option reaches the solver.
#[test]
fn a_free_outlets_summary_calls_its_rate_predicted() {
    let dir = out_dir("fem-free");
    run("classroom", "fem", &["--until", "0.1", "--outlet", "free"], &dir);
    let scene = resolve_preset("classroom").unwrap();
    let v = check_common(&dir, &scene, "fem", &["fraction"]);
    assert_eq!(v["fem_outlet"], "free");
    assert_eq!(v["discharge_rate_basis"], "predicted");
    let arch = number(&v, "free_fall_arch_rate_kg_s");
    let rate = number(&v, "discharge_rate_kg_s");
    assert!(rate > 1.05 * arch, "free outlet {rate:.3} kg/s against the arch's {arch:.3}");
}

/// Writes `text` as a scene file and runs it; the folder.
fn run_text(name: &str, text: &str, rung: &str, bound: &[&str]) -> (PathBuf, Scene) {
    let scene = parse_scene(text, name).unwrap();
    let path = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("{name}.toml"));
    std::fs::write(&path, text).unwrap();
    let dir = out_dir(name);
    run(path.to_str().unwrap(), rung, bound, &dir);
    (dir, scene)
}

const CLASSROOM: &str = include_str!("../presets/classroom.toml");

/// The classroom silo with fewer, larger spheres (11 mm, 1 040 in a 90° wedge, the bulk's grain
/// size with them) and a wider outlet (80 mm, 7.3 diameters): a DEM run of a few seconds.
fn small_dem() -> String {
    CLASSROOM
        .replace("radius_m = 0.004 }", "radius_m = 0.0055 }")
        .replace("grain_diameter_m = 0.008", "grain_diameter_m = 0.011")
        .replace("fill_height_m = 0.25", "fill_height_m = 0.1")
        .replace("outlet_diameter_m = 0.06", "outlet_diameter_m = 0.08")
}

/// Hard cases of the continuum, each ending on its bound in seconds with files that hold numbers:
/// an outlet (2 mm) narrower than the grain (8 mm), through which nothing flows; a fill 4 mm deep
/// (a single row of elements); a cohesion of 100 kPa, which Jenike's criterion says bridges the
/// outlet — named in the warnings — and lets almost nothing out.
#[test]
fn the_fems_hard_cases_end_on_their_bound_with_numbers() {
    let bound = ["--until", "0.5", "--discharge-s", "0.05"];
    let narrow = CLASSROOM.replace("outlet_diameter_m = 0.06", "outlet_diameter_m = 0.002");
    let (dir, scene) = run_text("narrow-outlet", &narrow, "fem", &bound);
    let v = check_common(&dir, &scene, "fem", &["discharge-time", "jammed"]);
    assert!(number(&v, "discharged_fraction") < 1e-6, "{}", v["discharged_fraction"]);

    let shallow = CLASSROOM.replace("fill_height_m = 0.25", "fill_height_m = 0.004");
    let (dir, scene) = run_text("shallow-fill", &shallow, "fem", &bound);
    check_common(&dir, &scene, "fem", &["discharge-time", "fraction", "jammed", "model-limit"]);

    let sticky = CLASSROOM.replace("cohesion_pa = 10.0", "cohesion_pa = 1.0e5");
    let (dir, scene) = run_text("sticky", &sticky, "fem", &["--until", "0.5", "--discharge-s", "1"]);
    let v = check_common(&dir, &scene, "fem", &["discharge-time", "jammed"]);
    assert!(number(&v, "discharged_fraction") < 0.02, "{}", v["discharged_fraction"]);
    let warned =
        v["warnings"].as_array().unwrap().iter().any(|w| w.as_str().unwrap().contains("can hold an arch"));
    assert!(warned, "{}", v["warnings"]);
}

/// The particle rung bounded at a hundredth of a second of discharge still writes a complete
/// folder: the bound is the end reason and the curve ends at the discharged mass.
#[test]
fn a_dem_run_of_a_hundredth_of_a_second_is_complete() {
    let (dir, scene) = run_text("short-dem", &small_dem(), "dem", &["--until", "1", "--discharge-s", "0.01"]);
    let v = check_common(&dir, &scene, "dem", &["discharge-time"]);
    assert!(number(&v, "discharge_time_s") <= 0.011 + 1e-9, "{}", v["discharge_time_s"]);
}

/// The summary without its timings (wall time and the rates per wall second).
fn without_timings(mut v: Value) -> Value {
    let m = v.as_object_mut().unwrap();
    m.retain(|k, _| k != "wall_time_s" && !k.ends_with("_per_s"));
    v
}

/// The same scene and seed give the same run to the bit: the FEM twice, the DEM on one thread and
/// on two (its force loop is parallel; each body's forces are summed in a fixed order).
/// `summary.json` (timings left out) and the curves are compared as text.
#[test]
fn a_run_is_bit_identical_when_repeated_and_on_any_thread_count() {
    let files = |dir: &Path| {
        let curves: Vec<String> = ["wall_pressure.csv", "discharge.csv", "tracers.csv", "bed_state.csv"]
            .iter()
            .map(|f| std::fs::read_to_string(dir.join(f)).unwrap())
            .collect();
        (without_timings(summary(dir)), curves)
    };
    let (a, b) = (out_dir("repeat-a"), out_dir("repeat-b"));
    run("classroom", "fem", &["--until", "0.05", "--threads", "1"], &a);
    run("classroom", "fem", &["--until", "0.05", "--threads", "2"], &b);
    assert_eq!(files(&a), files(&b), "the FEM repeated");
    let (one, scene) = run_text("threads-1", &small_dem(), "dem", &["--until", "0.1", "--threads", "1"]);
    let (two, _) = run_text("threads-2", &small_dem(), "dem", &["--until", "0.1", "--threads", "2"]);
    let (one, two) = (files(&one), files(&two));
    assert_eq!(one, two, "the DEM on one thread and on two ({})", scene.name);
}

/// The analytic rung's `summary.json` read its level pressures off its plotted profile, which
/// interpolates across the jump of EN 1991-4 pressures at the transition: classroom's T1, 1 mm
/// above the transition, read 1.883 kPa filling where `siloscope analytic` (the model at the level)
/// prints 1.213. Every level's filling and discharge pressure in the summary is now the one the
/// analytic table prints, to its 0.1 Pa rounding.
#[test]
fn analytic_level_pressures_are_evaluated_at_the_level_not_across_the_transition() {
    let dir = out_dir("analytic_levels");
    run("classroom", "analytic", &[], &dir);
    let s = summary(&dir);
    let out = common::siloscope(&["analytic", "--preset", "classroom", "--json"]);
    let table: Value = serde_json::from_slice(&out.stdout).unwrap();
    let levels = s["levels"].as_array().unwrap();
    assert_eq!(levels.len(), 4);
    for (l, t) in levels.iter().zip(table["levels"].as_array().unwrap()) {
        assert_eq!(l["name"], t["name"]);
        for (ours, theirs) in [("p_fill_kpa", "p_fill_kpa"), ("p_discharge_kpa", "p_discharge_kpa")] {
            let (a, b) = (number(l, ours), t["en1991"][theirs].as_f64().unwrap());
            assert!((a - b).abs() <= 1e-4, "{} {ours}: {a} against the table's {b}", l["name"]);
        }
    }
}
