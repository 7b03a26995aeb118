//! `siloscope sweep` through the real binary: `sweep.csv` parsed and checked by content, a case
//! that cannot run keeps its row and sets the exit status, the per-case run folders, the plots.

mod common;
use common::{read_json as json, siloscope};

use std::collections::HashMap;
use std::path::{Path, PathBuf};

fn out_dir(name: &str) -> PathBuf {
    common::fresh_dir("sweep_cli", name)
}

/// `sweep.csv` as rows of column → value, after checking that every row has the header's width.
fn read_csv(dir: &Path) -> (Vec<String>, Vec<HashMap<String, String>>) {
    let mut r = csv::Reader::from_path(dir.join("sweep.csv")).expect("sweep.csv");
    let header: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
    let rows = r
        .records()
        .map(|rec| {
            let rec = rec.expect("a well-formed row");
            assert_eq!(rec.len(), header.len(), "row width");
            header.iter().cloned().zip(rec.iter().map(String::from)).collect()
        })
        .collect();
    (header, rows)
}

/// An analytic sweep of corn-hopper-insert over `n` insert heights from 0.4118 to 0.9252 m into
/// `dir`, with `extra` arguments; it must succeed.
fn analytic_sweep(dir: &Path, n: usize, extra: &[&str]) {
    let out = analytic_sweep_output(dir, n, extra);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
}

/// A refused sweep: exit status 2, one line on stderr holding each of `words`, no `sweep.csv`.
fn assert_refused(out: &std::process::Output, dir: &Path, words: &[&str]) {
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(words.iter().all(|w| err.contains(w)), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(!dir.join("sweep.csv").exists());
}

/// The same sweep's process output, whether it succeeded or not.
fn analytic_sweep_output(dir: &Path, n: usize, extra: &[&str]) -> std::process::Output {
    let vary = format!("insert.height=0.4118:0.9252:{n}");
    let mut args = vec![
        "sweep",
        "--preset",
        "corn-hopper-insert",
        "--rung",
        "analytic",
        "--vary",
        &vary,
        "--out",
        dir.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    siloscope(&args)
}

fn num(row: &HashMap<String, String>, k: &str) -> f64 {
    row[k].parse().unwrap_or_else(|_| panic!("{k} = {:?} is not a number", row[k]))
}

/// The analytic rung over four insert heights and the scene without its insert: five rows whose
/// filling pressure at every level is the one `siloscope analytic --json` prints (EN 1991-4), the
/// insert moving only the kinematic discharge curve; the plots are written.
#[test]
fn an_analytic_sweep_has_a_row_per_case_with_the_analytic_pressures() {
    let dir = out_dir("analytic");
    analytic_sweep(&dir, 4, &["--no-insert-case"]);
    let (header, rows) = read_csv(&dir);
    assert_eq!(rows.len(), 5);
    for k in ["case", "status", "insert.height_m", "discharge_rate_kg_s", "T1_p_discharge_mean_kpa", "folder"]
    {
        assert!(header.iter().any(|h| h == k), "{k} missing from {header:?}");
    }
    let heights: Vec<f64> = rows[..4].iter().map(|r| num(r, "insert.height_m")).collect();
    let expected = [0.4118, 0.4118 + 0.5134 / 3.0, 0.4118 + 2.0 * 0.5134 / 3.0, 0.9252];
    for (h, e) in heights.iter().zip(expected) {
        assert!((h - e).abs() < 1e-9, "{heights:?}");
    }
    assert_eq!(rows[4]["insert"], "no");
    assert_eq!(rows[4]["insert.height_m"], "");
    let theory = siloscope(&["analytic", "--preset", "corn-hopper-insert", "--json"]);
    let theory: serde_json::Value = serde_json::from_slice(&theory.stdout).unwrap();
    for level in theory["levels"].as_array().unwrap() {
        let name = level["name"].as_str().unwrap();
        let en_fill = level["en1991"]["p_fill_kpa"].as_f64().unwrap();
        for row in &rows {
            assert_eq!(row["status"], "ok");
            let p = num(row, &format!("{name}_p_fill_kpa"));
            assert!((p - en_fill).abs() < 1e-3, "{name}: {p} against {en_fill}");
        }
    }
    let beverloo = theory["discharge_rate_kg_s"]["beverloo"].as_f64().unwrap();
    assert!((num(&rows[0], "discharge_rate_kg_s") - beverloo).abs() < 1e-9 * beverloo);
    let report = json(&dir.join("sweep.json"));
    assert_eq!(report["finished"], true);
    assert_eq!(report["rows"].as_array().unwrap().len(), 5);
    for f in ["sweep.svg", "sweep.png"] {
        assert!(std::fs::metadata(dir.join(f)).unwrap().len() > 1000, "{f}");
    }
    assert!(dir.join("case-005").join("summary.json").exists());
}

/// The FEM over two heights, one of which puts the insert above the silo: the bad case keeps its
/// row with the validator's reason and the sweep exits with status 1; the good case ran its
/// 0.5 s of discharge and stopped there (`--discharge-s`), its own run folder marked finished.
#[test]
fn a_fem_sweep_keeps_a_failed_case_and_bounds_each_run() {
    let dir = out_dir("fem");
    let out = siloscope(&[
        "sweep",
        "--preset",
        "corn-hopper-insert",
        "--rung",
        "fem",
        "--vary",
        "insert.height=0.4118:5.0:2",
        "--discharge-s",
        "0.5",
        "--out",
        dir.to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    let (_, rows) = read_csv(&dir);
    assert_eq!(rows.len(), 2);
    assert_eq!(rows[0]["status"], "ok", "{stderr}");
    assert_eq!(rows[1]["status"], "failed");
    assert!(rows[1]["reason"].contains("insert"), "{}", rows[1]["reason"]);
    assert_eq!(rows[0]["end_reason"], "discharge-time");
    // stopped within one control period (20 fine steps of a few microseconds) of the bound
    let t = num(&rows[0], "discharge_time_s");
    assert!((0.5..0.51).contains(&t), "{t}");
    let summary = json(&dir.join("case-001").join("summary.json"));
    assert_eq!(summary["finished"], true);
    assert_eq!(summary["end_reason"], "discharge-time");
    let w = &summary["steady_window"];
    assert!((w["start_s"].as_f64().unwrap() - 0.2 * w["end_s"].as_f64().unwrap()).abs() < 1e-12);
    assert!(num(&rows[0], "T1_p_discharge_mean_kpa") > 0.0);
    assert!(num(&rows[0], "insert_load_discharge_n") > 0.0);
}

#[test]
fn a_sweep_of_a_scene_without_insert_is_refused_naming_the_field() {
    let dir = out_dir("no_insert");
    let out = siloscope(&[
        "sweep",
        "--preset",
        "edinburgh-flat",
        "--rung",
        "analytic",
        "--vary",
        "insert.height=0.4:0.9:3",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_refused(&out, &dir, &["--vary", "no insert"]);
}

/// A sweep into the folder of an earlier, larger sweep leaves none of the earlier cases behind:
/// five analytic cases, then two into the same folder — two case folders remain, and a file the
/// sweep did not write stays.
#[test]
fn a_smaller_sweep_into_an_old_folder_leaves_no_stale_case() {
    let dir = out_dir("rerun");
    analytic_sweep(&dir, 5, &[]);
    assert!(dir.join("case-005").join("summary.json").exists());
    std::fs::write(dir.join("case-005").join("notes.txt"), "mine").unwrap();
    analytic_sweep(&dir, 2, &[]);
    let cases: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with("case-"))
        .collect();
    assert_eq!(cases.len(), 3, "{cases:?}: case-001, case-002 and case-005 (kept for notes.txt)");
    assert!(!dir.join("case-005").join("summary.json").exists());
    assert!(dir.join("case-005").join("notes.txt").exists());
    let (_, rows) = read_csv(&dir);
    assert_eq!(rows.len(), 2);
}

/// Another run set beside a sweep (`--reference`) comes back through its folder with every
/// figure it had: the second case folder of one sweep, given as the reference of a second sweep
/// of the same heights, is row `R1` at the same height with the same figures as case 2; the
/// scene without its insert is placed as such; a run of another scene is refused naming the
/// option, with exit status 2 and no sweep written.
#[test]
fn a_reference_run_comes_back_with_the_figures_of_its_own_case() {
    let first = out_dir("reference_source");
    analytic_sweep(&first, 3, &["--no-insert-case"]);
    let case2 = first.join("case-002");
    let no_insert = first.join("case-004");
    let dir = out_dir("reference");
    analytic_sweep(
        &dir,
        3,
        &["--reference", case2.to_str().unwrap(), "--reference", no_insert.to_str().unwrap()],
    );
    let (header, rows) = read_csv(&dir);
    assert_eq!(rows.len(), 5, "three cases, two references");
    let (case, r1, r2) = (&rows[1], &rows[3], &rows[4]);
    assert_eq!(
        (r1["case"].as_str(), r1["status"].as_str(), r1["source"].as_str()),
        ("R1", "reference", "analytic")
    );
    assert_eq!(r1["folder"], case2.display().to_string());
    let mut columns: Vec<&str> = header
        .iter()
        .map(String::as_str)
        .filter(|k| k.ends_with("_kpa") || k.ends_with("_kg_s") || k.starts_with("fcb_wall"))
        .collect();
    columns.extend([
        "insert.height_m",
        "insert",
        "flow_pattern",
        "peak_ratio",
        "peak_ratio_z_m",
        "warnings",
        "end_reason",
    ]);
    for k in &columns {
        assert_eq!(case[*k], r1[*k], "{k}");
    }
    let compared = columns.len();
    assert!(compared > 20, "{compared} columns compared");
    assert_eq!(
        (r2["case"].as_str(), r2["insert"].as_str(), r2["insert.height_m"].as_str()),
        ("R2", "no", "")
    );
    let json = json(&dir.join("sweep.json"));
    assert_eq!(json["references"].as_array().map(Vec::len), Some(2));

    let other = out_dir("reference_other");
    let out =
        siloscope(&["run", "--preset", "classroom", "--rung", "analytic", "--out", other.to_str().unwrap()]);
    assert!(out.status.success());
    let refused = out_dir("reference_refused");
    let out = analytic_sweep_output(&refused, 3, &["--reference", other.to_str().unwrap()]);
    assert_refused(&out, &refused, &["--reference", "\"classroom\""]);
}

/// The LIGGGHTS run kept in the repository (`tools/liggghts/results/imported/classroom-insert-np1`,
/// the classroom silo with an inverted cone at 0.085 m) set beside a sweep of its scene's insert
/// height: row `R1`, source `liggghts`, stands at 0.085 m between the cases at 0.07 and 0.10 m and
/// carries the rate, the steady window and the transition's pressures of the run's own
/// `summary.json`.
#[test]
fn the_liggghts_insert_run_stands_at_its_own_height_in_a_sweep_of_its_scene() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("tools/liggghts/results/imported");
    let (scene, run) = (root.join("classroom-insert.toml"), root.join("classroom-insert-np1"));
    let dir = out_dir("liggghts_reference");
    let out = siloscope(&[
        "sweep",
        "--preset",
        scene.to_str().unwrap(),
        "--rung",
        "analytic",
        "--vary",
        "insert.height=0.07:0.10:3",
        "--reference",
        run.to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let (_, rows) = read_csv(&dir);
    assert_eq!(rows.len(), 4, "three cases and the reference");
    let r1 = &rows[3];
    assert_eq!((r1["case"].as_str(), r1["source"].as_str()), ("R1", "liggghts"));
    let heights: Vec<f64> = rows.iter().map(|r| num(r, "insert.height_m")).collect();
    assert!(heights[0] < heights[3] && heights[3] < heights[2], "{heights:?}");
    assert!((heights[3] - 0.085).abs() < 1e-12);
    let summary = json(&run.join("summary.json"));
    assert_eq!(summary["solver"], "liggghts");
    assert_eq!(r1["end_reason"], summary["end_reason"].as_str().unwrap());
    let rate = summary["discharge_rate_kg_s"].as_f64().unwrap();
    assert!(
        (num(r1, "discharge_rate_kg_s") / rate - 1.0).abs() < 1e-12,
        "rate {}",
        r1["discharge_rate_kg_s"]
    );
    let t1 = summary["levels"].as_array().unwrap().iter().find(|l| l["name"] == "T1").unwrap();
    assert_eq!(num(r1, "transition_p_discharge_mean_kpa"), t1["p_discharge_mean_kpa"].as_f64().unwrap());
    assert_eq!(num(r1, "T1_p_fill_kpa"), t1["p_fill_kpa"].as_f64().unwrap());
    let window = summary["steady_window"].clone();
    let w = format!("{:.3}-{:.3}", window["start_s"].as_f64().unwrap(), window["end_s"].as_f64().unwrap());
    assert_eq!(r1["steady_window_s"], w);
}
