//! `siloscope validate`: the report's numbers are the run's own (the same as its summary.json)
//! next to the analytic model's, and `--set` / `--fem` reach the scene and the solver.

use siloscope_solvers::analytic::AnalyticModel;
use siloscope_solvers::scene::resolve_preset;

mod common;

/// `siloscope validate` on the classroom FEM into a fresh folder `name`, with `extra` arguments:
/// its report (stdout) and the run's summary.json.
fn validate(name: &str, extra: &[&str]) -> (String, serde_json::Value) {
    let dir = common::fresh_dir("validate_cli", name);
    let mut args = vec!["validate", "--preset", "classroom", "--rung", "fem", "--out", dir.to_str().unwrap()];
    args.extend_from_slice(extra);
    let out = common::siloscope(&args);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    (String::from_utf8(out.stdout).unwrap(), common::read_json(&dir.join("summary.json")))
}

/// The classroom hopper to 5 %: a row per level whose filling pressure is the summary's and whose
/// Janssen column is the analytic model's (to the printed 0.01 kPa), the rate line with its basis
/// and Beverloo's rate, and the run's folder beside it.
#[test]
fn the_report_sets_the_runs_pressures_beside_the_closed_forms() {
    let (text, summary) = validate("classroom", &["--until", "0.05", "--grid", "0"]);
    let scene = resolve_preset("classroom").unwrap();
    let model = AnalyticModel::new(&scene);
    assert!(text.contains("(imposed-arch)"), "{text}");
    assert!(text.contains(&format!("Beverloo {:.4} kg/s", model.beverloo_kg_s)), "{text}");
    for (level, s) in scene.levels.iter().zip(summary["levels"].as_array().unwrap()) {
        let row = text
            .lines()
            .find(|l| l.split_whitespace().next() == Some(level.name.as_str()))
            .unwrap_or_else(|| panic!("no row for {}: {text}", level.name));
        let cols: Vec<&str> = row.split_whitespace().collect();
        let fill: f64 = cols[3].parse().unwrap();
        assert!((fill - s["p_fill_kpa"].as_f64().unwrap()).abs() <= 0.006, "{row}");
        if let Some(j) = model.at(level.z_m).janssen {
            let printed: f64 = cols[4].parse().unwrap();
            assert!((printed - 1e-3 * j.p_hf).abs() <= 0.006, "{row}");
        }
    }
}

/// `--set` changes a scene field by its path (the outlet's boundary condition here, which the
/// summary names) and `--fem` a solver option (no subcycling: the summary's highest level is 0,
/// where the classroom hopper subcycles on 2 levels by default).
#[test]
fn set_and_fem_reach_the_scene_and_the_solver() {
    let (_, v) = validate(
        "set",
        &["--until", "0.01", "--set", "numerics.fem_outlet=free", "--fem", "subcycle_levels=0"],
    );
    assert_eq!(v["fem_outlet"], "free");
    assert_eq!(v["subcycle_levels"].as_f64(), Some(0.0));
}
