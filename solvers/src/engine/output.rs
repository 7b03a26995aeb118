//! The files `siloscope run` writes: `summary.json`, `wall_pressure.csv`, `discharge.csv`,
//! `tracers.csv`, `bed_state.csv`
//! (names and columns are a stable interface for scripts, listed in docs/commands.md, "The output folder").
//!
//! Each file is written under a temporary name (`NAME.part`) and renamed into place, and
//! `summary.json` — the file that says whether the run finished — comes last, so a run killed while
//! writing never leaves a folder that looks complete.

use std::fmt::Write as _;
use std::path::Path;

use serde_json::{Value, json};

use super::figures::{self, RunFigures};
use crate::analytic::AnalyticModel;
use crate::probes::{steady_start_s, steady_wall_intersection};
use crate::scene::Scene;
use crate::snapshot::{Rung, Snapshot, WallProfile};

fn kpa(p: Option<f64>) -> Value {
    match p {
        Some(v) if v.is_finite() => json!((v * 1e-3 * 1e4).round() / 1e4),
        _ => Value::Null,
    }
}

fn peak(p: Option<&WallProfile>) -> Option<f64> {
    p.and_then(|p| p.samples.iter().map(|s| s.p_normal_pa).filter(|v| v.is_finite()).reduce(f64::max))
}

/// The `summary.json` object of a run: finished when the solver ended by itself (`snap.end`) and
/// `stopped` is `None`; `stopped` names why the driver stopped it early (e.g. `"interrupted"`),
/// and the file then holds what was computed up to that moment.
pub fn summary_json(scene: &Scene, snap: &Snapshot, stopped: Option<&str>) -> Value {
    let figures = RunFigures::of(scene, snap);
    let steady_from = steady_start_s(&snap.fcb_windows);
    let steady = steady_wall_intersection(&snap.fcb_windows, steady_from);
    let levels: Vec<Value> = scene
        .levels
        .iter()
        .map(|l| {
            let steady = figures.level(&l.name);
            // the analytic rung's pressures at a level are evaluated there (its plotted profile
            // would interpolate across the jump at the transition)
            let discharge = match snap.rung {
                Rung::Analytic => steady.and_then(|f| f.p_discharge_mean_kpa),
                _ => figures::kpa(snap.wall_discharge_avg.as_ref().and_then(|p| p.normal_pressure_at(l.z_m))),
            };
            json!({
                "name": l.name,
                "z_m": l.z_m,
                "p_fill_kpa": steady.and_then(|f| f.p_fill_kpa),
                "p_discharge_kpa": discharge,
                "p_discharge_mean_kpa": steady.and_then(|f| f.p_discharge_mean_kpa),
                "p_discharge_peak_kpa": steady.and_then(|f| f.p_discharge_peak_kpa),
            })
        })
        .collect();
    let mut v = json!({
        "preset": scene.name,
        "solver": snap.rung.name(),
        "insert": scene.geometry.insert,
        "wall_time_s": snap.wall_time_s,
        "simulated_time_s": snap.time_s,
        "steps": snap.steps,
        "time_step_s": snap.time_step_s,
        "stage": snap.stage.name(),
        "finished": stopped.is_none() && snap.end.is_some(),
        "end_reason": stopped.or(snap.end.map(|e| e.name())).unwrap_or("running"),
        "steady_window": figures.steady_window,
        "discharge_time_s": figures.discharge_time_s,
        "discharged_fraction": snap.discharged_fraction,
        "mass_total_kg": snap.mass_total_kg,
        "discharge_rate_kg_s": figures.discharge_rate_kg_s,
        "discharge_rate_r_squared": figures.discharge_rate_r_squared,
        "discharge_rate_basis": snap.rung.rate_basis(scene).name(),
        "peak_wall_pressure_kpa": {
            "filling": kpa(peak(snap.wall_filling.as_ref())),
            "discharge": kpa(peak(snap.wall_discharge_avg.as_ref())),
        },
        "flow_pattern": figures.flow_pattern,
        "fcb_wall_intersection_m": snap.fcb_wall_z_m,
        "fcb_wall_intersection_steady": steady.map(|s| json!({
            "median_m": s.median_m,
            "min_m": s.min_m,
            "max_m": s.max_m,
            "windows": s.windows,
            "windows_meeting_wall": s.met,
            "from_discharge_time_s": steady_from,
        })),
        "jammed": snap.jammed(),
        "warnings": snap.warnings,
        "levels": levels,
        "transition_level": figures.transition_level,
        "peak_discharge_fill_ratio": figures.peak_ratio,
        "calibration": scene.calibration,
        "filling_state": snap.filling_state.as_ref().map(|f| json!({
            "lateral_ratio": f.lateral_ratio,
            "wall_friction": f.wall_friction,
        })),
        "discharge_state": snap.discharge_state.as_ref().map(|f| json!({
            "lateral_ratio": f.lateral_ratio,
            "wall_friction": f.wall_friction,
        })),
        "insert_load_n": json!({
            "filling": figures.insert_load_filling_n,
            "discharge": figures.insert_load_discharge_n,
        }),
    });
    if snap.rung == Rung::Fem {
        v["fem_outlet"] = json!(scene.numerics.fem_outlet.name());
    }
    // the rung's own figures, except where they would overwrite one of the common ones above
    if let Ok(Value::Object(metrics)) = serde_json::to_value(&snap.metrics) {
        for (k, x) in metrics {
            if v.get(k.as_str()).is_none() {
                v[k.as_str()] = x;
            }
        }
    }
    v
}

/// `wall_pressure.csv`: `stage,z_m,p_normal_kpa,p_shear_kpa,janssen_kpa,en1991_kpa,slip_mm_s`, with
/// rows for the end of storage (`filling`), the discharge average (`discharge`), the mean over the
/// steady window (`steady`, once there is one) and the last state (`final`); `slip_mm_s` is the
/// solid's sliding speed down the wall (empty where unknown).
pub fn wall_pressure_csv(scene: &Scene, snap: &Snapshot) -> String {
    let model = AnalyticModel::new(scene);
    let mut out = String::from("stage,z_m,p_normal_kpa,p_shear_kpa,janssen_kpa,en1991_kpa,slip_mm_s\n");
    let steady = match snap.rung {
        Rung::Analytic => None,
        _ => RunFigures::of(scene, snap)
            .steady_window
            .and_then(|w| snap.wall_history.profile_between(w.start_s, w.end_s)),
    };
    let stages = [
        ("filling", snap.wall_filling.as_ref()),
        ("discharge", snap.wall_discharge_avg.as_ref()),
        ("steady", steady.as_ref()),
        ("final", Some(&snap.wall_now)),
    ];
    for (stage, profile) in stages {
        let Some(p) = profile else { continue };
        for s in &p.samples {
            let a = model.at(s.z_m);
            let janssen = a.janssen.map(|j| format!("{:.4}", j.p_hf * 1e-3)).unwrap_or_default();
            let en = if matches!(stage, "discharge" | "steady") { a.en_discharge } else { a.en_fill };
            let slip =
                if s.slip_m_s.is_finite() { format!("{:.4}", s.slip_m_s * 1e3) } else { String::new() };
            let _ = writeln!(
                out,
                "{stage},{:.4},{:.4},{:.4},{janssen},{:.4},{slip}",
                s.z_m,
                s.p_normal_pa * 1e-3,
                s.p_shear_pa * 1e-3,
                en * 1e-3
            );
        }
    }
    out
}

/// `bed_state.csv`: `stage,z_m,sigma_v_kpa,p_normal_kpa,p_shear_kpa,lateral_ratio,wall_friction` —
/// per band the section-mean vertical stress, wall pressure and wall friction, with
/// K = p_h / σ̄_v and μ = p_w / p_h (`probes::filling_state`), at the end of storage (`filling`)
/// and averaged over the discharge (`discharge`); the header only for a rung without them (the
/// analytic rung) or a run that has not finished storage.
pub fn bed_state_csv(snap: &Snapshot) -> String {
    let mut out =
        String::from("stage,z_m,sigma_v_kpa,p_normal_kpa,p_shear_kpa,lateral_ratio,wall_friction\n");
    let ratio = |a: f64, b: f64| if b > 0.0 { format!("{:.4}", a / b) } else { String::new() };
    for (stage, state) in [("filling", &snap.filling_state), ("discharge", &snap.discharge_state)] {
        for b in state.iter().flat_map(|f| &f.bands) {
            let _ = writeln!(
                out,
                "{stage},{:.4},{:.4},{:.4},{:.4},{},{}",
                b.z_m,
                b.sigma_v_pa * 1e-3,
                b.p_normal_pa * 1e-3,
                b.p_shear_pa * 1e-3,
                ratio(b.p_normal_pa, b.sigma_v_pa),
                ratio(b.p_shear_pa, b.p_normal_pa)
            );
        }
    }
    out
}

/// `discharge.csv`: `t_s,mass_out_kg`.
pub fn discharge_csv(snap: &Snapshot) -> String {
    let mut out = String::from("t_s,mass_out_kg\n");
    for (t, m) in &snap.discharge_series {
        let _ = writeln!(out, "{t:.6},{m:.6}");
    }
    out
}

/// `tracers.csv`: where each material tracer of a FEM discharge is at the end (`id` in seeding
/// order: rows bottom up, each from the axis out; `band` its seeding band); header only for the
/// rungs without tracers.
pub fn tracers_csv(snap: &Snapshot) -> String {
    let mut out = String::from("id,band,r_m,z_m\n");
    for t in &snap.tracers {
        let _ = writeln!(out, "{},{},{:.6},{:.6}", t.id, t.band, t.r_m, t.z_m);
    }
    out
}

/// The files a run writes into its folder, `summary.json` last.
pub const RUN_OUTPUT_FILES: [&str; 5] =
    ["wall_pressure.csv", "discharge.csv", "tracers.csv", "bed_state.csv", "summary.json"];

/// Writes `text` to `dir/name` atomically: into `name.part` first, then renamed, so a reader (or a
/// killed writer) never leaves a half-written file under the real name.
pub fn write_atomically(dir: &Path, name: &str, text: &str) -> std::io::Result<()> {
    let part = dir.join(format!("{name}.part"));
    std::fs::write(&part, text)?;
    std::fs::rename(part, dir.join(name))
}

/// Empties `dir` of an earlier run's outputs (and of any `.part` files a killed run left), the
/// summary first: from the start of a new run into the folder until its own summary is written,
/// the folder holds no file that passes for a finished run, old or new. Creates `dir` if needed.
pub fn clear_run_outputs(dir: &Path) -> std::io::Result<()> {
    std::fs::create_dir_all(dir)?;
    for name in RUN_OUTPUT_FILES.iter().rev() {
        for file in [dir.join(name), dir.join(format!("{name}.part"))] {
            match std::fs::remove_file(&file) {
                Err(e) if e.kind() != std::io::ErrorKind::NotFound => return Err(e),
                _ => {}
            }
        }
    }
    Ok(())
}

/// Writes the five files into `dir` (created if needed), atomically per file: each is written to a
/// `.part` file and renamed, and `summary.json` — the file that marks a complete run — comes last.
/// `stopped` as for [`summary_json`].
pub fn write_run_outputs(
    dir: &Path,
    scene: &Scene,
    snap: &Snapshot,
    stopped: Option<&str>,
) -> std::io::Result<()> {
    std::fs::create_dir_all(dir)?;
    // A stale summary from an earlier run must not make a partial new run look complete.
    let summary = dir.join("summary.json");
    if summary.exists() {
        std::fs::remove_file(&summary)?;
    }
    let put = |name: &str, text: &str| write_atomically(dir, name, text);
    put("wall_pressure.csv", &wall_pressure_csv(scene, snap))?;
    put("discharge.csv", &discharge_csv(snap))?;
    put("tracers.csv", &tracers_csv(snap))?;
    put("bed_state.csv", &bed_state_csv(snap))?;
    let text =
        serde_json::to_string_pretty(&summary_json(scene, snap, stopped)).map_err(std::io::Error::other)?;
    put("summary.json", &text)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::resolve_preset;
    use crate::snapshot::{FemMetrics, Rung, RungMetrics, Stage, WallSample};

    fn profile(p: f64) -> WallProfile {
        WallProfile {
            samples: (0..5)
                .map(|i| WallSample {
                    z_m: i as f64,
                    p_normal_pa: p * i as f64,
                    p_shear_pa: 0.0,
                    slip_m_s: 0.0,
                })
                .collect(),
        }
    }

    /// One window far off the others does not set the flow pattern: the median of the windows
    /// after the first fifth of the discharge does (the last window alone reads mass flow here).
    #[test]
    fn the_flow_pattern_comes_from_the_steady_windows_not_the_last_one() {
        let scene = resolve_preset("edinburgh-flat").unwrap();
        let mut snap = Snapshot::empty(Rung::Fem, "edinburgh-flat");
        snap.discharged_fraction = 0.1;
        snap.flow_channel = vec![[0.1, 0.0], [0.35, 0.7]];
        snap.fcb_windows = (1..=10)
            .map(|k| (2.0 * k as f64, Some(if k == 10 { 0.0 } else { 0.5 + 0.01 * k as f64 })))
            .collect();
        snap.fcb_wall_z_m = Some(0.0);
        let v = summary_json(&scene, &snap, None);
        assert_eq!(v["flow_pattern"], "funnel");
        let steady = &v["fcb_wall_intersection_steady"];
        // the windows ending at 4 s and later (a fifth of 20 s): 0.0 and 0.52 … 0.59
        assert_eq!(steady["windows"], 9);
        assert!((steady["median_m"].as_f64().unwrap() - 0.55).abs() < 1e-12, "{steady}");
        assert_eq!(steady["min_m"], 0.0);
        assert_eq!(v["fcb_wall_intersection_m"], 0.0);
    }

    /// A straight mass–time line of 2 kg/s gives that rate; the level pressures are interpolated from
    /// the profiles; the stable keys are all there.
    #[test]
    fn summary_reports_rate_levels_and_peaks() {
        let scene = resolve_preset("edinburgh-flat").unwrap();
        let mut snap = Snapshot::empty(Rung::Fem, "edinburgh-flat");
        snap.stage = Stage::Done;
        snap.mass_total_kg = 100.0;
        snap.discharged_fraction = 0.9;
        snap.discharge_series = (0..=45).map(|i| (i as f64, 2.0 * i as f64)).collect();
        snap.wall_filling = Some(profile(1000.0));
        snap.wall_discharge_avg = Some(profile(1200.0));
        snap.metrics = RungMetrics::Fem(Box::new(FemMetrics { elements: 42, ..FemMetrics::default() }));
        let v = summary_json(&scene, &snap, None);
        assert!((v["discharge_rate_kg_s"].as_f64().unwrap() - 2.0).abs() < 1e-9);
        assert_eq!(v["solver"], "fem");
        assert_eq!(v["elements"], 42);
        assert!((v["peak_wall_pressure_kpa"]["filling"].as_f64().unwrap() - 4.0).abs() < 1e-9);
        assert!((v["peak_wall_pressure_kpa"]["discharge"].as_f64().unwrap() - 4.8).abs() < 1e-9);
        // A5 at 0.35 m: 0.35 × 1000 Pa = 0.35 kPa
        assert!((v["levels"][0]["p_fill_kpa"].as_f64().unwrap() - 0.35).abs() < 1e-9);
        for k in [
            "preset",
            "wall_time_s",
            "simulated_time_s",
            "steps",
            "discharged_fraction",
            "flow_pattern",
            "fcb_wall_intersection_m",
            "warnings",
        ] {
            assert!(v.get(k).is_some(), "{k}");
        }
        let csv = wall_pressure_csv(&scene, &snap);
        assert!(csv.starts_with("stage,z_m,p_normal_kpa,p_shear_kpa,janssen_kpa,en1991_kpa,slip_mm_s\n"));
        assert_eq!(csv.lines().filter(|l| l.starts_with("filling,")).count(), 5);
    }

    /// The bed's state is written band by band with K = p_h / σ̄_v and μ = p_w / p_h, filling then
    /// discharge, and `summary.json` carries both states' K and μ; the steady window's mean wall
    /// profile (1.5 kPa per m of height over the window, 3 kPa per m after it) is the `steady`
    /// rows, and the slip column is empty where the history keeps none.
    #[test]
    fn the_bed_state_and_the_steady_profile_are_written() {
        use crate::snapshot::{FillingBand, FillingState};
        let scene = resolve_preset("edinburgh-flat").unwrap();
        let mut snap = Snapshot::empty(Rung::Fem, "edinburgh-flat");
        let band = |z: f64| FillingBand { z_m: z, sigma_v_pa: 10e3, p_normal_pa: 4.8e3, p_shear_pa: 2.88e3 };
        snap.filling_state =
            Some(FillingState { lateral_ratio: 0.48, wall_friction: 0.6, bands: vec![band(1.0), band(2.0)] });
        let csv = bed_state_csv(&snap);
        assert_eq!(
            csv.lines().next(),
            Some("stage,z_m,sigma_v_kpa,p_normal_kpa,p_shear_kpa,lateral_ratio,wall_friction")
        );
        assert_eq!(csv.lines().nth(1), Some("filling,1.0000,10.0000,4.8000,2.8800,0.4800,0.6000"));
        assert_eq!(csv.lines().count(), 3);
        let v = summary_json(&scene, &snap, None);
        assert_eq!(v["filling_state"]["lateral_ratio"], 0.48);
        assert!(v["discharge_state"].is_null());
        snap.discharged_fraction = 0.1;
        snap.mass_total_kg = 100.0;
        snap.discharge_series = (0..=50).map(|i| (0.2 * i as f64, 0.2 * i as f64)).collect();
        for i in 0..100 {
            let t = 0.1 * i as f64 + 0.05;
            snap.wall_history.add(t, &profile(if t < 10.0 { 1500.0 } else { 3000.0 }));
        }
        let csv = wall_pressure_csv(&scene, &snap);
        let steady: Vec<&str> = csv.lines().filter(|l| l.starts_with("steady,")).collect();
        assert_eq!(steady.len(), 5, "{csv}");
        assert!(steady[2].starts_with("steady,2.0000,3.0000,0.0000,"), "{}", steady[2]);
        assert!(steady[2].ends_with(','), "no slip in the history: {}", steady[2]);
    }
}
