//! Bounded and interrupted runs through the real binary: `--discharge-s` ends a FEM discharge at
//! that simulated time, and Ctrl-C (SIGINT) or SIGTERM during a long run or sweep ends it within
//! a second or two, leaving what was computed with `"finished": false`.

mod common;
use common::read_json as json;

use std::path::PathBuf;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn out_dir(name: &str) -> PathBuf {
    common::fresh_dir("run_bounds", name)
}

/// The classroom hopper, FEM, bounded at 0.3 s of discharge: the run says it ended on that bound,
/// its mass-out curve ends there, and the steady window is its last four fifths.
#[test]
fn discharge_s_ends_a_fem_run_at_that_simulated_time() {
    let dir = out_dir("discharge_s");
    let out = Command::new(env!("CARGO_BIN_EXE_siloscope"))
        .args(["run", "--preset", "classroom", "--rung", "fem", "--until", "0.9", "--discharge-s", "0.3"])
        .args(["--threads", "1", "--out", dir.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let s = json(&dir.join("summary.json"));
    assert_eq!(s["finished"], true);
    assert_eq!(s["end_reason"], "discharge-time");
    let t = s["discharge_time_s"].as_f64().unwrap();
    assert!((0.3..0.31).contains(&t), "{t}");
    let last = std::fs::read_to_string(dir.join("discharge.csv")).unwrap();
    let t_last: f64 = last.lines().last().unwrap().split(',').next().unwrap().parse().unwrap();
    assert!((t_last - t).abs() < 1e-6, "{t_last} against {t}");
    assert!(s["discharged_fraction"].as_f64().unwrap() < 0.9);
    assert!((s["steady_window"]["end_s"].as_f64().unwrap() - t).abs() < 1e-9);
}

/// Sends `signal` to a child after `after`, and returns (exit status, seconds from the signal to
/// the exit, stderr).
fn interrupt(args: &[&str], signal: &str, after: Duration) -> (Option<i32>, f64, String) {
    let child = Command::new(env!("CARGO_BIN_EXE_siloscope"))
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(after);
    let sent = Instant::now();
    let ok = Command::new("kill").args([signal, &child.id().to_string()]).status().unwrap();
    assert!(ok.success());
    let out = child.wait_with_output().unwrap();
    (out.status.code(), sent.elapsed().as_secs_f64(), String::from_utf8_lossy(&out.stderr).into_owned())
}

/// A long FEM run (Edinburgh to 30 %, minutes) without a terminal: after 11 s it has printed a
/// progress line; SIGINT then ends it within 2 s with status 130 and the outputs so far, marked
/// unfinished; a mass-out curve of the discharge up to that moment is there.
#[test]
fn ctrl_c_during_a_run_writes_what_was_computed_and_marks_it_unfinished() {
    let dir = out_dir("interrupted_run");
    let args = ["run", "--preset", "edinburgh-flat", "--rung", "fem", "--threads", "1"];
    let (code, took, stderr) =
        interrupt(&[&args[..], &["--out", dir.to_str().unwrap()]].concat(), "-INT", Duration::from_secs(11));
    assert_eq!(code, Some(130), "{stderr}");
    assert!(took < 2.0, "took {took} s to stop");
    assert!(stderr.contains("fem ") && stderr.contains("% of the bound"), "no progress line: {stderr}");
    let s = json(&dir.join("summary.json"));
    assert_eq!(s["finished"], false);
    assert_eq!(s["end_reason"], "interrupted");
    assert!(s["simulated_time_s"].as_f64().unwrap() > 0.0);
    assert!(std::fs::read_to_string(dir.join("wall_pressure.csv")).unwrap().contains("filling,"));
    assert!(!dir.join("summary.json.part").exists());
}

/// SIGTERM during a FEM sweep of two long cases: both rows are kept as interrupted, the sweep is
/// marked unfinished and exits with status 130.
#[test]
fn sigterm_during_a_sweep_keeps_the_rows_and_marks_the_sweep_unfinished() {
    let dir = out_dir("interrupted_sweep");
    let args = [
        "sweep",
        "--preset",
        "corn-hopper-insert",
        "--rung",
        "fem",
        "--vary",
        "insert.height=0.4118:0.9252:2",
        "--discharge-s",
        "600",
        "--jobs",
        "2",
        "--out",
        dir.to_str().unwrap(),
    ];
    let (code, took, stderr) = interrupt(&args, "-TERM", Duration::from_secs(4));
    assert_eq!(code, Some(130), "{stderr}");
    assert!(took < 2.0, "took {took} s to stop");
    let report = json(&dir.join("sweep.json"));
    assert_eq!(report["finished"], false);
    let rows = report["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 2);
    for r in rows {
        assert_eq!(r["status"], "interrupted");
    }
    assert_eq!(json(&dir.join("case-001").join("summary.json"))["finished"], false);
}

/// A run into a folder that holds an earlier run replaces it wholly: the earlier files go when
/// the new run starts, so a run killed outright (SIGKILL: no chance to write anything) leaves no
/// summary behind — not the old run's, which would pass for the new one's.
#[test]
fn a_killed_rerun_leaves_no_stale_summary() {
    let dir = out_dir("rerun");
    let d = dir.to_str().unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_siloscope"))
        .args(["run", "--preset", "edinburgh-flat", "--rung", "analytic", "--until", "0", "--out", d])
        .output()
        .unwrap();
    assert!(out.status.success());
    assert!(dir.join("summary.json").exists() && dir.join("wall_pressure.csv").exists());
    let args = ["run", "--preset", "edinburgh-flat", "--rung", "fem", "--until", "0.3", "--out", d];
    let (code, _, _) = interrupt(&args, "-KILL", Duration::from_millis(1500));
    assert_eq!(code, None, "killed by the signal");
    for name in ["summary.json", "wall_pressure.csv", "discharge.csv", "tracers.csv", "bed_state.csv"] {
        assert!(!dir.join(name).exists(), "{name} of the earlier run is still there");
    }
}

/// `timeout -s INT 6 siloscope run …` left nothing at all (no folder, no line on stderr) in 4 of
/// 13 tries: `timeout` and `kill -INT -<pgid>` deliver the interrupt to the process and to its
/// group, twice within microseconds, and "a second signal exits at once" dropped the partial
/// run. Two interrupts to the group within the grace second now write the run, marked
/// unfinished, and exit 130 with the acknowledgement on stderr.
#[test]
fn an_interrupt_sent_to_the_process_and_its_group_still_writes_the_run() {
    use std::os::unix::process::CommandExt;
    let dir = out_dir("interrupted_by_the_group");
    let child = Command::new(env!("CARGO_BIN_EXE_siloscope"))
        .args(["run", "--preset", "edinburgh-flat", "--rung", "fem", "--until", "0.1", "--threads", "1"])
        .args(["--out", dir.to_str().unwrap()])
        .process_group(0)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_secs(4));
    let group = format!("-{}", child.id());
    for _ in 0..2 {
        assert!(Command::new("kill").args(["-INT", "--", &group]).status().unwrap().success());
    }
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(130), "{stderr}");
    assert!(stderr.contains("interrupted: writing what was computed"), "{stderr}");
    let s = json(&dir.join("summary.json"));
    assert_eq!(s["finished"], false);
    assert_eq!(s["end_reason"], "interrupted");
}
