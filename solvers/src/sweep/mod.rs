//! Insert what-ifs: one scene run once per value (or grid of values) of the insert's height,
//! diameter or angle, the cases in parallel, each bounded and single-threaded, each row the same
//! [`RunFigures`] so the cases compare. The command line's `siloscope sweep` and the window's
//! what-if panel both call [`run_sweep`].
//!
//! A case that cannot run (an insert that no longer fits at that height), diverges or jams keeps
//! its row with the reason; a cancelled sweep keeps the rows that finished and marks the rest.

mod output;
mod reference;

use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use serde::Serialize;

pub use output::{SweepOutputError, sweep_csv, sweep_json, write_sweep_outputs};
pub use reference::{ReferenceError, ReferenceRow, reference_row};

use crate::engine::{RunFigures, clear_run_outputs, make_solver, write_run_outputs};
use crate::scene::{Insert, Scene, SceneError, validate_scene};
use crate::snapshot::{EndReason, Rung};
use crate::solver::RunOptions;

/// Most cases one sweep may hold (the grid of all `--vary` values).
pub const MAX_CASES: usize = 1000;

/// An insert parameter a sweep can vary.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Parameter {
    /// Height of the widest section above the outlet plane, m.
    InsertHeight,
    /// Diameter of the widest section, m.
    InsertDiameter,
    /// Inclination of the upper cone to the horizontal, degrees.
    InsertAngle,
}

impl Parameter {
    /// The name on the command line (`--vary NAME=A:B:N`).
    pub fn name(self) -> &'static str {
        match self {
            Parameter::InsertHeight => "insert.height",
            Parameter::InsertDiameter => "insert.diameter",
            Parameter::InsertAngle => "insert.angle_deg",
        }
    }

    /// The column of `sweep.csv`, with its unit.
    pub fn column(self) -> &'static str {
        match self {
            Parameter::InsertHeight => "insert.height_m",
            Parameter::InsertDiameter => "insert.diameter_m",
            Parameter::InsertAngle => "insert.angle_deg",
        }
    }

    /// The axis label of a plot against this parameter.
    pub fn label(self) -> &'static str {
        match self {
            Parameter::InsertHeight => "insert height above the outlet [m]",
            Parameter::InsertDiameter => "insert diameter [m]",
            Parameter::InsertAngle => "insert top angle [°]",
        }
    }

    fn parse(name: &str) -> Option<Parameter> {
        [Parameter::InsertHeight, Parameter::InsertDiameter, Parameter::InsertAngle]
            .into_iter()
            .find(|p| p.name() == name || p.column() == name)
    }

    /// The insert's value of this parameter (m, or degrees for the angle).
    pub fn value_of(self, insert: &Insert) -> f64 {
        match self {
            Parameter::InsertHeight => insert.height_m,
            Parameter::InsertDiameter => insert.diameter_m,
            Parameter::InsertAngle => insert.top_angle_deg,
        }
    }

    fn apply(self, scene: &mut Scene, value: f64) {
        if let Some(ins) = scene.geometry.insert.as_mut() {
            match self {
                Parameter::InsertHeight => ins.height_m = value,
                Parameter::InsertDiameter => ins.diameter_m = value,
                Parameter::InsertAngle => ins.top_angle_deg = value,
            }
        }
    }
}

/// Why a `--vary` value cannot be read; each message quotes the text at fault.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum VaryError {
    /// No `=` between the name and the range.
    #[error("{0:?}: expected NAME=A:B:N, e.g. insert.height=0.4:0.9:8")]
    Form(String),
    /// A name that is not one of the insert's parameters.
    #[error("{0:?}: unknown parameter (insert.height, insert.diameter, insert.angle_deg)")]
    UnknownParameter(String),
    /// A range that is not three parts separated by `:`.
    #[error("{0:?}: expected A:B:N")]
    Range(String),
    /// An end of the range that is not a finite number.
    #[error("{0:?} is not a finite number")]
    NotANumber(String),
    /// A count that is not a whole number.
    #[error("{0:?} is not a whole number of values")]
    NotACount(String),
    /// A count outside 1..=100.
    #[error("the number of values must lie in 1..=100, got {0}")]
    CountOutOfRange(usize),
}

/// One varied parameter: `count` values from `from` to `to`, both included.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Vary {
    /// The insert parameter varied.
    pub parameter: Parameter,
    /// First value, in the parameter's unit (m, or degrees for the angle).
    pub from: f64,
    /// Last value, in the parameter's unit (m, or degrees for the angle).
    pub to: f64,
    /// Number of values, 1–100 (1: `from` alone).
    pub count: usize,
}

impl Vary {
    /// Parses `NAME=A:B:N` (N from 1 to 100; N = 1 takes A alone).
    pub fn parse(text: &str) -> Result<Vary, VaryError> {
        let (name, range) = text.split_once('=').ok_or_else(|| VaryError::Form(text.to_string()))?;
        let parameter = Parameter::parse(name.trim())
            .ok_or_else(|| VaryError::UnknownParameter(name.trim().to_string()))?;
        let parts: Vec<&str> = range.split(':').map(str::trim).collect();
        let [a, b, n] = parts[..] else {
            return Err(VaryError::Range(range.to_string()));
        };
        let num = |s: &str| -> Result<f64, VaryError> {
            s.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| VaryError::NotANumber(s.to_string()))
        };
        let count: usize = n.parse().map_err(|_| VaryError::NotACount(n.to_string()))?;
        if !(1..=100).contains(&count) {
            return Err(VaryError::CountOutOfRange(count));
        }
        Ok(Vary { parameter, from: num(a)?, to: num(b)?, count })
    }

    /// The values, from `from` to `to`.
    pub fn values(&self) -> Vec<f64> {
        if self.count == 1 {
            return vec![self.from];
        }
        (0..self.count)
            .map(|i| self.from + (self.to - self.from) * i as f64 / (self.count - 1) as f64)
            .collect()
    }
}

/// What to sweep and how far to run each case.
#[derive(Debug, Clone)]
pub struct SweepSpec {
    /// The scene with its insert (the values replace the insert's).
    pub scene: Scene,
    /// The rung every case runs on.
    pub rung: Rung,
    /// The bound of every case (fraction, discharge time, resolution).
    pub run: RunOptions,
    /// The parameters; several make the grid of their values (the first varies slowest).
    pub vary: Vec<Vary>,
    /// Adds the scene without its insert as a case of its own (the reference line of the plots).
    pub no_insert_case: bool,
    /// Cases run at once, each on one thread (at least 1).
    pub jobs: usize,
}

/// One case of a sweep: the values it sets, or the scene without its insert.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Case {
    /// Index in the sweep, from 0 (the no-insert case comes last).
    pub index: usize,
    /// `(parameter, value)` per varied parameter; empty for the no-insert case.
    pub values: Vec<(Parameter, f64)>,
    /// False for the no-insert case.
    pub insert: bool,
}

/// How a case ended. Serialised by its [`CaseStatus::name`], the one table of its names.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CaseStatus {
    /// Ran to its bound.
    Ok,
    /// Could not run, diverged or jammed: see `reason`.
    Failed,
    /// Cancelled before it finished (its figures are what it had computed).
    Interrupted,
    /// Cancelled before it started.
    NotRun,
}

impl CaseStatus {
    /// The stable name written into `sweep.csv` and `sweep.json`.
    pub fn name(self) -> &'static str {
        match self {
            CaseStatus::Ok => "ok",
            CaseStatus::Failed => "failed",
            CaseStatus::Interrupted => "interrupted",
            CaseStatus::NotRun => "not-run",
        }
    }
}

/// By its stable name ([`CaseStatus::name`]).
impl Serialize for CaseStatus {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

/// The stable name ([`CaseStatus::name`]), as `sweep.csv` and `sweep.json` write it.
impl std::fmt::Display for CaseStatus {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// A case's result: one row of `sweep.csv`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CaseRow {
    /// The case the row is of.
    pub case: Case,
    /// How the case ended.
    pub status: CaseStatus,
    /// Why a case failed or stopped, in one line; `None` for an ok case.
    pub reason: Option<String>,
    /// Why the solver ended, if it did (written by its `EndReason::name`).
    pub end_reason: Option<EndReason>,
    /// Wall-clock time of the case, s.
    pub wall_time_s: f64,
    /// Fraction of the filled mass discharged, 0–1.
    pub discharged_fraction: f64,
    /// The run's figures; `None` when the case never started a solver.
    pub figures: Option<RunFigures>,
    /// The run's warnings, in words.
    pub warnings: Vec<String>,
    /// The case's own run folder (`summary.json` and the CSVs), when the sweep writes one.
    pub folder: Option<PathBuf>,
}

/// A figure of a case that a what-if plots against the varied parameter.
#[derive(Debug, Clone, Copy)]
pub struct Figure {
    /// The plot's title.
    pub title: &'static str,
    /// A table column's heading: a few words.
    pub short: &'static str,
    /// The figure's unit as tables and plots write it (`kPa`, `m`, `-` for a ratio).
    pub unit: &'static str,
    /// Decimals a table shows of it (its values' resolution in `unit`).
    pub decimals: usize,
    /// The case's value, `None` where the case has none (failed, or a rung without it).
    pub value: fn(&CaseRow) -> Option<f64>,
}

/// Steady mean discharge pressure at the named level nearest the transition.
pub const TRANSITION_PRESSURE: Figure = Figure {
    title: "transition wall pressure, discharge (steady mean)",
    short: "p transition",
    unit: "kPa",
    decimals: 3,
    value: |r| {
        let f = r.figures.as_ref()?;
        f.level(f.transition_level.as_ref()?)?.p_discharge_mean_kpa
    },
};

/// The largest ratio of steady discharge to filling pressure along the wall.
pub const PEAK_RATIO: Figure = Figure {
    title: "largest discharge / filling pressure ratio",
    short: "p_dis / p_fill",
    unit: "-",
    decimals: 2,
    value: |r| r.figures.as_ref()?.peak_ratio.map(|p| p.ratio),
};

/// Where the flow channel meets the wall, steady median.
pub const FLOW_CHANNEL_HEIGHT: Figure = Figure {
    title: "flow channel meets the wall (steady median)",
    short: "channel at wall",
    unit: "m",
    decimals: 3,
    value: |r| r.figures.as_ref()?.flow_channel.map(|c| c.median_m),
};

/// Volume of stagnant solid.
pub const STAGNANT_VOLUME: Figure = Figure {
    title: "stagnant volume",
    short: "stagnant",
    unit: "m³",
    decimals: 5,
    value: |r| r.figures.as_ref()?.stagnant_volume_m3,
};

/// Steady discharge rate.
pub const DISCHARGE_RATE: Figure = Figure {
    title: "discharge rate",
    short: "rate",
    unit: "kg/s",
    decimals: 3,
    value: |r| r.figures.as_ref()?.discharge_rate_kg_s,
};

/// A whole sweep's result.
#[derive(Debug, Clone, Serialize)]
pub struct SweepReport {
    /// The swept scene's name.
    pub preset: String,
    /// The rung every case ran on (`"solver"` in sweep.json).
    #[serde(rename = "solver")]
    pub rung: Rung,
    /// The varied parameters, as given.
    pub vary: Vec<Vary>,
    /// The discharged mass fraction each case ran to (0: filling and storage only).
    pub until_fraction: f64,
    /// The simulated discharge time each case was bounded by, s after the outlet opened (`None`:
    /// no bound but the fraction).
    pub discharge_time_s: Option<f64>,
    /// False when the sweep was cancelled before every case ended.
    pub finished: bool,
    /// Wall-clock time of the whole sweep, s.
    pub wall_time_s: f64,
    /// The cases in order.
    pub rows: Vec<CaseRow>,
    /// Other runs of the scene set beside the cases (`--reference`), in the order given.
    pub references: Vec<ReferenceRow>,
}

impl SweepReport {
    /// True when every case ran to its bound.
    pub fn all_ok(&self) -> bool {
        self.rows.iter().all(|r| r.status == CaseStatus::Ok)
    }
}

/// The cases of a spec, or a one-line error naming the field (`--vary`).
pub fn cases(spec: &SweepSpec) -> Result<Vec<Case>, SceneError> {
    let err =
        |message: String| SceneError { source: spec.scene.name.clone(), field: "--vary".into(), message };
    if spec.vary.is_empty() {
        return Err(err("give at least one parameter to vary, e.g. --vary insert.height=0.4:0.9:8".into()));
    }
    if spec.scene.geometry.insert.is_none() {
        return Err(err("this scene has no insert to vary".into()));
    }
    let mut grid: Vec<Vec<(Parameter, f64)>> = vec![Vec::new()];
    for v in &spec.vary {
        if grid.len() * v.count > MAX_CASES {
            return Err(err(format!("the grid would hold more than {MAX_CASES} cases")));
        }
        grid = grid
            .into_iter()
            .flat_map(|head| {
                v.values().into_iter().map(move |x| {
                    let mut row = head.clone();
                    row.push((v.parameter, x));
                    row
                })
            })
            .collect();
    }
    let mut out: Vec<Case> =
        grid.into_iter().enumerate().map(|(index, values)| Case { index, values, insert: true }).collect();
    if spec.no_insert_case {
        out.push(Case { index: out.len(), values: Vec::new(), insert: false });
    }
    Ok(out)
}

/// The scene of one case, checked; `Err` naming the field when the values do not fit the silo.
pub fn case_scene(spec: &SweepSpec, case: &Case) -> Result<Scene, SceneError> {
    let mut scene = spec.scene.clone();
    if !case.insert {
        scene.geometry.insert = None;
    }
    for &(p, x) in &case.values {
        p.apply(&mut scene, x);
    }
    validate_scene(&scene).map_err(|mut e| {
        e.source = scene.name.clone();
        e
    })?;
    Ok(scene)
}

/// Empties a sweep folder of an earlier sweep's files before a new one starts: `sweep.json` first
/// (the file that says a sweep finished), the table and plots, and each `case-NNN` folder's run
/// outputs — the folder itself goes when nothing else is in it — so that a sweep with fewer cases,
/// or one stopped midway, leaves no earlier case beside its own. Files it did not write stay.
fn clear_sweep_outputs(out: &Path) {
    for name in ["sweep.json", "sweep.csv", "sweep.svg", "sweep.png"] {
        let _ = std::fs::remove_file(out.join(name));
        let _ = std::fs::remove_file(out.join(format!("{name}.part")));
    }
    let Ok(entries) = std::fs::read_dir(out) else { return };
    for entry in entries.flatten() {
        let name = entry.file_name();
        let is_case = name.to_str().is_some_and(|n| {
            n.strip_prefix("case-").is_some_and(|k| k.len() >= 3 && k.bytes().all(|b| b.is_ascii_digit()))
        });
        if is_case && entry.path().is_dir() {
            let _ = clear_run_outputs(&entry.path());
            let _ = std::fs::remove_dir(entry.path());
        }
    }
}

/// The folder of case `index` under a sweep's output folder.
pub fn case_folder(out: &Path, index: usize) -> PathBuf {
    out.join(format!("case-{:03}", index + 1))
}

/// Runs every case of `spec`, `spec.jobs` at a time, each in a one-thread rayon pool (so a case's
/// figures do not depend on the other jobs), and writes each case's run folder under `out` when
/// given. `cancel` set (Ctrl-C, the window's stop button) ends the running cases within one
/// solver advance and starts no more. `on_finished` gets each case's row as it ends (any status),
/// called from the worker threads.
pub fn run_sweep(
    spec: &SweepSpec,
    out: Option<&Path>,
    cancel: &AtomicBool,
    on_finished: &(dyn Fn(&CaseRow) + Sync),
) -> Result<SweepReport, SceneError> {
    let cases = cases(spec)?;
    if let Some(out) = out {
        clear_sweep_outputs(out);
    }
    let start = Instant::now();
    let next = AtomicUsize::new(0);
    let rows: Mutex<Vec<CaseRow>> = Mutex::new(Vec::with_capacity(cases.len()));
    let jobs = spec.jobs.clamp(1, cases.len().max(1));
    std::thread::scope(|scope| {
        for _ in 0..jobs {
            scope.spawn(|| {
                let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().ok();
                loop {
                    let i = next.fetch_add(1, Ordering::SeqCst);
                    let Some(case) = cases.get(i) else { break };
                    let row = if cancel.load(Ordering::SeqCst) {
                        not_run(case, "the sweep was cancelled before this case started")
                    } else {
                        let run = || run_case(spec, case, out, cancel);
                        match &pool {
                            Some(p) => p.install(run),
                            None => run(),
                        }
                    };
                    on_finished(&row);
                    if let Ok(mut r) = rows.lock() {
                        r.push(row);
                    }
                }
            });
        }
    });
    let mut rows = rows.into_inner().unwrap_or_else(|e| e.into_inner());
    rows.sort_by_key(|r| r.case.index);
    Ok(SweepReport {
        preset: spec.scene.name.clone(),
        rung: spec.rung,
        vary: spec.vary.clone(),
        until_fraction: spec.run.until_fraction,
        discharge_time_s: spec.run.discharge_time_s,
        finished: !rows.iter().any(|r| matches!(r.status, CaseStatus::Interrupted | CaseStatus::NotRun)),
        wall_time_s: start.elapsed().as_secs_f64(),
        rows,
        references: Vec::new(),
    })
}

fn not_run(case: &Case, reason: &str) -> CaseRow {
    CaseRow {
        case: case.clone(),
        status: CaseStatus::NotRun,
        reason: Some(reason.to_string()),
        end_reason: None,
        wall_time_s: 0.0,
        discharged_fraction: 0.0,
        figures: None,
        warnings: Vec::new(),
        folder: None,
    }
}

fn run_case(spec: &SweepSpec, case: &Case, out: Option<&Path>, cancel: &AtomicBool) -> CaseRow {
    let start = Instant::now();
    let failed = |reason: String| CaseRow {
        status: CaseStatus::Failed,
        reason: Some(reason),
        wall_time_s: start.elapsed().as_secs_f64(),
        ..not_run(case, "")
    };
    let scene = match case_scene(spec, case) {
        Ok(s) => s,
        Err(e) => return failed(e.to_string()),
    };
    let mut solver = match make_solver(spec.rung, &scene, &spec.run) {
        Ok(s) => s,
        Err(e) => return failed(e.to_string()),
    };
    let _ = crate::solver::advance_until_done::<()>(
        solver.as_mut(),
        Duration::from_millis(200),
        cancel,
        |_| Ok(()),
        |_| {},
    );
    let snap = solver.snapshot();
    let interrupted = !solver.finished();
    let folder = out.map(|o| case_folder(o, case.index));
    let mut warnings = snap.warnings.texts();
    if let Some(dir) = &folder
        && let Err(e) = write_run_outputs(dir, &scene, &snap, interrupted.then_some("interrupted"))
    {
        warnings.push(format!("{}: cannot write the case's run folder: {e}", dir.display()));
    }
    let (status, reason) = match snap.end {
        _ if interrupted => {
            (CaseStatus::Interrupted, Some("the sweep was cancelled during this case".into()))
        }
        Some(EndReason::Jammed | EndReason::Diverged) => (
            CaseStatus::Failed,
            Some(snap.warnings.last().map_or_else(|| "the run stopped early".into(), |w| w.to_string())),
        ),
        _ => (CaseStatus::Ok, None),
    };
    CaseRow {
        case: case.clone(),
        status,
        reason,
        end_reason: snap.end,
        wall_time_s: start.elapsed().as_secs_f64(),
        discharged_fraction: snap.discharged_fraction,
        figures: Some(RunFigures::of(&scene, &snap)),
        warnings,
        folder,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::resolve_preset;

    fn spec(vary: &[&str], no_insert: bool) -> SweepSpec {
        SweepSpec {
            scene: resolve_preset("corn-hopper-insert").unwrap(),
            rung: Rung::Analytic,
            run: RunOptions::default(),
            vary: vary.iter().map(|v| Vary::parse(v).unwrap()).collect(),
            no_insert_case: no_insert,
            jobs: 2,
        }
    }

    /// Two varied parameters make the grid of their values, the first varying slowest, and the
    /// no-insert case comes last without values.
    #[test]
    fn two_varies_make_a_grid_and_the_no_insert_case_comes_last() {
        let c = cases(&spec(&["insert.height=0.4:0.6:3", "insert.diameter=0.1:0.2:2"], true)).unwrap();
        assert_eq!(c.len(), 7);
        assert_eq!(c[0].values, vec![(Parameter::InsertHeight, 0.4), (Parameter::InsertDiameter, 0.1)]);
        assert_eq!(c[1].values, vec![(Parameter::InsertHeight, 0.4), (Parameter::InsertDiameter, 0.2)]);
        assert!((c[5].values[0].1 - 0.6).abs() < 1e-12);
        assert!(c[6].values.is_empty() && !c[6].insert && c[6].index == 6);
    }

    /// Each malformed `--vary` is refused with its own reason, quoting the part at fault.
    #[test]
    fn a_bad_vary_is_refused_with_its_reason() {
        let err = |t: &str| Vary::parse(t).unwrap_err();
        assert_eq!(err("insert.height"), VaryError::Form("insert.height".into()));
        assert_eq!(err("insert.height=0.4:0.6"), VaryError::Range("0.4:0.6".into()));
        assert_eq!(err("insert.depth=0.4:0.6:3"), VaryError::UnknownParameter("insert.depth".into()));
        assert_eq!(err("insert.height=0.4:nan:3"), VaryError::NotANumber("nan".into()));
        assert_eq!(err("insert.height=0.4:0.6:2.5"), VaryError::NotACount("2.5".into()));
        assert_eq!(err("insert.height=0.4:0.6:0"), VaryError::CountOutOfRange(0));
        assert!(err("insert.height=0.4:0.6").to_string().contains("A:B:N"));
        let mut s = spec(&["insert.height=0.4:0.6:3"], false);
        s.scene.geometry.insert = None;
        assert!(cases(&s).unwrap_err().to_string().contains("no insert"));
    }

    /// The analytic rung's insert-aware kinematic curve: a sweep whose middle height puts the insert
    /// out of the silo keeps that row as failed with the validator's reason, and the others carry
    /// their figures.
    #[test]
    fn an_insert_that_does_not_fit_keeps_its_row_as_failed() {
        let s = spec(&["insert.height=0.4:5.0:3"], true);
        let report = run_sweep(&s, None, &AtomicBool::new(false), &|_| {}).unwrap();
        assert_eq!(report.rows.len(), 4);
        let statuses: Vec<CaseStatus> = report.rows.iter().map(|r| r.status).collect();
        assert_eq!(statuses, [CaseStatus::Ok, CaseStatus::Failed, CaseStatus::Failed, CaseStatus::Ok]);
        assert!(report.rows[1].reason.as_deref().unwrap().contains("insert"), "{:?}", report.rows[1].reason);
        assert!(report.rows[0].figures.as_ref().unwrap().level("T1").unwrap().p_discharge_mean_kpa.is_some());
        assert!(!report.all_ok() && report.finished);
    }
}
