//! `sweep.csv` and `sweep.json`: one row per case, then one per reference run (`R1`, `R2`, … with
//! status `reference`), the same columns for every rung (empty where a rung has no such figure)
//! and a `source` column naming who computed the row. Written under temporary names and renamed,
//! `sweep.json` last.

use std::path::{Path, PathBuf};

use serde_json::{Value, json};

use super::{CaseRow, SweepReport};
use crate::engine::write_atomically;
use crate::scene::Scene;

/// The columns before the per-level ones.
const HEAD: [&str; 16] = [
    "case",
    "status",
    "insert",
    "wall_time_s",
    "discharge_time_s",
    "discharged_fraction",
    "discharge_rate_kg_s",
    "flow_pattern",
    "fcb_wall_median_m",
    "fcb_wall_min_m",
    "fcb_wall_max_m",
    "stagnant_volume_m3",
    "transition_level",
    "transition_p_discharge_mean_kpa",
    "transition_p_discharge_peak_kpa",
    "steady_window_s",
];

/// The columns after the per-level ones.
const TAIL: [&str; 8] = [
    "peak_ratio",
    "peak_ratio_z_m",
    "insert_load_filling_n",
    "insert_load_discharge_n",
    "end_reason",
    "reason",
    "warnings",
    "source",
];

fn num(x: Option<f64>) -> String {
    x.filter(|v| v.is_finite()).map_or(String::new(), |v| format!("{v}"))
}

/// The header of `sweep.csv` for a sweep of `scene` (one column per varied parameter, three per
/// named level).
pub fn sweep_header(report: &SweepReport, scene: &Scene) -> Vec<String> {
    let mut h: Vec<String> = vec![HEAD[0].into(), HEAD[1].into()];
    h.extend(report.vary.iter().map(|v| v.parameter.column().to_string()));
    h.extend(HEAD[2..].iter().map(|s| s.to_string()));
    for l in &scene.levels {
        for k in ["p_fill_kpa", "p_discharge_mean_kpa", "p_discharge_peak_kpa"] {
            h.push(format!("{}_{k}", l.name));
        }
    }
    h.extend(TAIL.iter().map(|s| s.to_string()));
    h.push("folder".into());
    h
}

/// A row of `sweep.csv`: `id` its first column, `status` its second, `source` the solver that
/// computed it.
fn record(
    report: &SweepReport,
    scene: &Scene,
    row: &CaseRow,
    id: String,
    status: &str,
    source: &str,
) -> Vec<String> {
    let f = row.figures.as_ref();
    let mut r = vec![id, status.to_string()];
    for v in &report.vary {
        let x = row.case.values.iter().find(|(p, _)| *p == v.parameter).map(|p| p.1);
        r.push(num(x));
    }
    let transition = f.and_then(|f| f.transition_level.as_ref().and_then(|n| f.level(n)));
    let fcb = f.and_then(|f| f.flow_channel);
    r.extend([
        if row.case.insert { "yes" } else { "no" }.to_string(),
        format!("{:.3}", row.wall_time_s),
        num(f.map(|f| f.discharge_time_s)),
        num(Some(row.discharged_fraction)),
        num(f.and_then(|f| f.discharge_rate_kg_s)),
        f.and_then(|f| f.flow_pattern).unwrap_or_default().to_string(),
        num(fcb.map(|c| c.median_m)),
        num(fcb.map(|c| c.min_m)),
        num(fcb.map(|c| c.max_m)),
        num(f.and_then(|f| f.stagnant_volume_m3)),
        f.and_then(|f| f.transition_level.clone()).unwrap_or_default(),
        num(transition.and_then(|l| l.p_discharge_mean_kpa)),
        num(transition.and_then(|l| l.p_discharge_peak_kpa)),
        f.and_then(|f| f.steady_window).map_or(String::new(), |w| format!("{:.3}-{:.3}", w.start_s, w.end_s)),
    ]);
    for l in &scene.levels {
        let lf = f.and_then(|f| f.level(&l.name));
        r.push(num(lf.and_then(|l| l.p_fill_kpa)));
        r.push(num(lf.and_then(|l| l.p_discharge_mean_kpa)));
        r.push(num(lf.and_then(|l| l.p_discharge_peak_kpa)));
    }
    let ratio = f.and_then(|f| f.peak_ratio);
    r.extend([
        num(ratio.map(|p| p.ratio)),
        num(ratio.map(|p| p.z_m)),
        num(f.and_then(|f| f.insert_load_filling_n)),
        num(f.and_then(|f| f.insert_load_discharge_n)),
        row.end_reason.map_or("", crate::snapshot::EndReason::name).to_string(),
        row.reason.clone().unwrap_or_default(),
        row.warnings.join(" | "),
        source.to_string(),
        row.folder.as_ref().map_or(String::new(), |p| p.display().to_string()),
    ]);
    r
}

/// Why a sweep's files could not be written; each names the file.
#[derive(Debug, thiserror::Error)]
pub enum SweepOutputError {
    /// The folder or a file could not be created or written.
    #[error("{}: {source}", path.display())]
    Write {
        /// The folder or file.
        path: PathBuf,
        /// What creating or writing it answered.
        source: std::io::Error,
    },
    /// A row could not be written as CSV.
    #[error("sweep.csv: {0}")]
    Csv(#[from] csv::Error),
    /// The report could not be written as JSON.
    #[error("sweep.json: {0}")]
    Json(#[from] serde_json::Error),
}

/// `sweep.csv` as text.
pub fn sweep_csv(report: &SweepReport, scene: &Scene) -> Result<String, SweepOutputError> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(sweep_header(report, scene))?;
    for row in &report.rows {
        let id = (row.case.index + 1).to_string();
        w.write_record(record(report, scene, row, id, row.status.name(), report.rung.name()))?;
    }
    for r in &report.references {
        let id = format!("R{}", r.row.case.index + 1);
        w.write_record(record(report, scene, &r.row, id, "reference", &r.solver))?;
    }
    let bytes = w.into_inner().map_err(|e| csv::Error::from(e.into_error()))?;
    // every field is a Rust string, so the bytes are UTF-8
    Ok(String::from_utf8_lossy(&bytes).into_owned())
}

/// `sweep.json`: the whole report (every row with its figures) plus the scene's name and levels.
pub fn sweep_json(report: &SweepReport, scene: &Scene) -> Value {
    let mut v = serde_json::to_value(report).unwrap_or(Value::Null);
    v["levels"] =
        json!(scene.levels.iter().map(|l| json!({"name": l.name, "z_m": l.z_m})).collect::<Vec<_>>());
    v["all_ok"] = json!(report.all_ok());
    // where the rate column comes from (the FEM's default outlet imposes it)
    v["discharge_rate_basis"] = json!(report.rung.rate_basis(scene).name());
    v
}

/// Writes `sweep.csv` and `sweep.json` into `dir` (created if needed), each under a `.part` name
/// first; `sweep.json`, which says whether the sweep finished, comes last.
pub fn write_sweep_outputs(dir: &Path, report: &SweepReport, scene: &Scene) -> Result<(), SweepOutputError> {
    let put = |name: &str, text: &str| {
        write_atomically(dir, name, text)
            .map_err(|source| SweepOutputError::Write { path: dir.join(name), source })
    };
    std::fs::create_dir_all(dir)
        .map_err(|source| SweepOutputError::Write { path: dir.to_path_buf(), source })?;
    put("sweep.csv", &sweep_csv(report, scene)?)?;
    put("sweep.json", &serde_json::to_string_pretty(&sweep_json(report, scene))?)
}
