//! Opt-in (minutes): the particle rung against LIGGGHTS on the same scene. `spheres-200-30`, the
//! full circle, discharged to 80 % through `siloscope run`; its steady rate (least squares of mass
//! out against time between 20 % and 80 % discharged, `probes::steady_rate`) against the same fit
//! of the mass-out curve LIGGGHTS 3.8.0 recorded (`tools/liggghts/results`: 1.1879 kg/s), within the
//! 0.6 % docs/validation.md states (D1); the bench measures 0.34 %. Run it with
//! `cargo test --release --test dem_reference -- --ignored` (7 min on one core here).

use std::path::PathBuf;
use std::process::Command;

use siloscope_solvers::probes::steady_rate;

fn curve(text: &str) -> Vec<(f64, f64)> {
    text.lines()
        .skip(1)
        .filter_map(|l| {
            let mut f = l.split(',');
            Some((f.next()?.parse().ok()?, f.next()?.parse().ok()?))
        })
        .collect()
}

#[test]
#[ignore = "minutes: the full spheres-200-30 DEM run"]
fn the_spheres_discharge_rate_is_liggghts_within_0_6_percent() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("dem_reference");
    let out = Command::new(env!("CARGO_BIN_EXE_siloscope"))
        .args([
            "run",
            "--preset",
            "spheres-200-30",
            "--rung",
            "dem",
            "--resolution",
            "fine",
            "--until",
            "0.8",
        ])
        .args(["--out", dir.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    let total = summary["mass_total_kg"].as_f64().unwrap();
    let ours =
        steady_rate(&curve(&std::fs::read_to_string(dir.join("discharge.csv")).unwrap()), total, 0.2, 0.8)
            .expect("a steady part between 20 and 80 %")
            .rate_kg_s;
    let reference_total = 6.9341; // tools/liggghts/results/liggghts-spheres-200-30.txt
    let theirs = steady_rate(
        &curve(include_str!("../tools/liggghts/results/liggghts-spheres-200-30-discharge.csv")),
        reference_total,
        0.2,
        0.8,
    )
    .unwrap()
    .rate_kg_s;
    assert!((theirs - 1.1879).abs() < 5e-4, "the recorded curve fits to {theirs}");
    assert!((ours / theirs - 1.0).abs() < 0.006, "siloscope {ours:.4} kg/s against LIGGGHTS {theirs:.4}");
}
