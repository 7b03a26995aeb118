//! `siloscope run`: the output folder described in docs/commands.md ("The output folder"), and clear
//! refusals of bad arguments.

mod common;
use common::siloscope;

use std::path::PathBuf;

fn out_dir(name: &str) -> PathBuf {
    common::fresh_dir("run_cli", name)
}

/// The analytic rung through `run`: the four files with their stable headers and keys.
#[test]
fn run_writes_the_four_files() {
    let dir = out_dir("analytic");
    let out = siloscope(&[
        "run",
        "--preset",
        "edinburgh-flat",
        "--rung",
        "analytic",
        "--until",
        "0",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let csv = std::fs::read_to_string(dir.join("wall_pressure.csv")).unwrap();
    assert!(csv.starts_with("stage,z_m,p_normal_kpa,p_shear_kpa,janssen_kpa,en1991_kpa,slip_mm_s\n"));
    assert!(std::fs::read_to_string(dir.join("discharge.csv")).unwrap().starts_with("t_s,mass_out_kg\n"));
    assert_eq!(std::fs::read_to_string(dir.join("tracers.csv")).unwrap(), "id,band,r_m,z_m\n");
    // the analytic rung is told K and μ: its bed state is the header alone
    assert_eq!(
        std::fs::read_to_string(dir.join("bed_state.csv")).unwrap(),
        "stage,z_m,sigma_v_kpa,p_normal_kpa,p_shear_kpa,lateral_ratio,wall_friction\n"
    );
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(v["preset"], "edinburgh-flat");
    assert_eq!(v["solver"], "analytic");
    assert_eq!(v["levels"].as_array().unwrap().len(), 7);
    for k in [
        "wall_time_s",
        "simulated_time_s",
        "steps",
        "discharged_fraction",
        "discharge_rate_kg_s",
        "peak_wall_pressure_kpa",
        "warnings",
    ] {
        assert!(v.get(k).is_some(), "{k} missing");
    }
}

#[test]
fn moving_an_insert_that_is_not_there_is_refused() {
    let dir = out_dir("no_insert");
    let out = siloscope(&[
        "run",
        "--preset",
        "edinburgh-flat",
        "--rung",
        "analytic",
        "--insert-height",
        "1.0",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("--insert-height") && err.contains("no insert"), "{err}");
    assert!(!dir.join("summary.json").exists());
}

#[test]
fn an_insert_moved_out_of_the_silo_is_refused() {
    let dir = out_dir("insert_out");
    let out = siloscope(&[
        "run",
        "--preset",
        "corn-hopper-insert",
        "--rung",
        "analytic",
        "--insert-height",
        "5.0",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("geometry.insert.height_m"), "{err}");
    assert!(!dir.join("summary.json").exists());
}

/// A FEM discharge through `run` leaves its material tracers in `tracers.csv`: the classroom
/// hopper to 10 %, every tracer left inside the silo's section, fewer than were seeded (the
/// lowest have left through the outlet) and none twice.
#[test]
fn a_fem_discharge_writes_its_tracers() {
    let dir = out_dir("fem-tracers");
    let args = ["run", "--preset", "classroom", "--rung", "fem", "--until", "0.1", "--out"];
    let out = siloscope(&[&args[..], &[dir.to_str().unwrap()]].concat());
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let csv = std::fs::read_to_string(dir.join("tracers.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("id,band,r_m,z_m"));
    let rows: Vec<Vec<f64>> =
        lines.map(|l| l.split(',').map(|x| x.parse::<f64>().unwrap()).collect()).collect();
    // classroom: 0.1 m radius, 30° cone from a 0.03 m outlet radius, 0.25 m fill above the floor
    let hopper = (0.1 - 0.03) / 30f64.to_radians().tan();
    let wall = |z: f64| if z < hopper { 0.03 + z * 30f64.to_radians().tan() } else { 0.1 };
    assert!(rows.len() > 200 && rows.len() < 480, "{} tracers", rows.len());
    for r in &rows {
        assert!(r[2] >= 0.0 && r[3] > 0.0 && r[2] <= wall(r[3]) + 1e-3, "tracer {r:?} outside");
    }
    let mut ids: Vec<u64> = rows.iter().map(|r| r[0] as u64).collect();
    ids.dedup();
    assert_eq!(ids.len(), rows.len());
}

/// `--rung` is the flag's name (the library's `Rung`); `--solver` and `-s`, its name before,
/// still work so that older scripts do.
#[test]
fn the_old_solver_flag_still_names_the_rung() {
    for flag in ["--rung", "-r", "--solver", "-s"] {
        let dir = common::fresh_dir("run_cli", &format!("flag{}", flag.trim_start_matches('-')));
        let out =
            common::siloscope(&["run", flag, "analytic", "--until", "0", "--out", dir.to_str().unwrap()]);
        assert!(out.status.success(), "{flag}: {}", String::from_utf8_lossy(&out.stderr));
        assert_eq!(common::read_json(&dir.join("summary.json"))["solver"], "analytic");
    }
}
