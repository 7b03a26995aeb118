//! `siloscope report`: one self-contained HTML file to hand on — the scene, EN 1991-4's load cases
//! for its stored solid, a run's filling and discharge profiles against the theory, its flow
//! pattern and channel, the insert's load, its warnings and cost, a bench's rows for it, and a
//! sweep's table and plots. Plots are inline SVG; no script, no network, no file beside it.
//!
//! Every number the report shows from a run, a sweep or the analytic rung carries the value it
//! was read from in a `data-value` attribute (SI or the unit its source file uses), so that a
//! script — and the tests — can read the report back.

mod sections;
mod svg;

use std::path::{Path, PathBuf};

use siloscope_solvers::engine::RunCurves;
use siloscope_solvers::scene::{Scene, SceneError, resolve_preset};

/// What `siloscope report` is told.
#[derive(Debug, Clone, clap::Args)]
pub struct ReportArgs {
    /// A preset name or a scene TOML file: the scene reported (with --run or --sweep, the scene
    /// they ran; default: the preset their summary names).
    #[arg(long, short)]
    pub preset: Option<String>,
    /// A run's folder (`siloscope run --out DIR`): its profiles, flow, warnings and cost.
    #[arg(long, value_name = "DIR")]
    pub run: Option<PathBuf>,
    /// A sweep's folder (`siloscope sweep --out DIR`): its table and plots.
    #[arg(long, value_name = "DIR")]
    pub sweep: Option<PathBuf>,
    /// A bench's folder (`siloscope bench --out DIR`): its rows of this scene and rung give the
    /// rung's measured cost and error.
    #[arg(long, value_name = "DIR")]
    pub bench: Option<PathBuf>,
    /// The HTML file to write.
    #[arg(long, value_name = "FILE")]
    pub out: PathBuf,
}

/// Why no report was written.
#[derive(Debug)]
pub enum ReportError {
    /// An option, a folder or a scene is wrong (exit status 2); the message names it.
    BadInput(String),
    /// The file could not be written (exit status 1).
    Write(String),
}

impl std::fmt::Display for ReportError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ReportError::BadInput(m) | ReportError::Write(m) => f.write_str(m),
        }
    }
}

/// A run folder as the report reads it: its curves and figures, and its `summary.json`.
pub struct RunInput {
    /// The folder.
    pub dir: PathBuf,
    /// Its curves and figures (`RunCurves::read`).
    pub curves: RunCurves,
    /// Its `summary.json` as written.
    pub summary: serde_json::Value,
}

/// A sweep folder as the report reads it.
pub struct SweepInput {
    /// The folder.
    pub dir: PathBuf,
    /// `sweep.json` as written.
    pub json: serde_json::Value,
    /// `sweep.csv`'s header and rows.
    pub header: Vec<String>,
    /// `sweep.csv`'s rows, as text.
    pub rows: Vec<Vec<String>>,
}

/// A bench's rows of the scene (`bench.csv`'s columns, by name).
pub type BenchRows = Vec<std::collections::BTreeMap<String, String>>;

/// Everything a report is made of.
pub struct ReportInput {
    /// The scene.
    pub scene: Scene,
    /// A run of it.
    pub run: Option<RunInput>,
    /// A sweep of it.
    pub sweep: Option<SweepInput>,
    /// The bench's rows of it.
    pub bench: Option<BenchRows>,
}

fn read_json(path: &Path) -> Result<serde_json::Value, ReportError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| ReportError::BadInput(format!("{}: cannot read: {e}", path.display())))?;
    serde_json::from_str(&text)
        .map_err(|e| ReportError::BadInput(format!("{}: not valid JSON: {e}", path.display())))
}

fn read_csv(path: &Path) -> Result<(Vec<String>, Vec<Vec<String>>), ReportError> {
    let bad = |e: &dyn std::fmt::Display| ReportError::BadInput(format!("{}: {e}", path.display()));
    let mut r = csv::Reader::from_path(path).map_err(|e| bad(&e))?;
    let header = r.headers().map_err(|e| bad(&e))?.iter().map(String::from).collect();
    let mut rows = Vec::new();
    for rec in r.records() {
        rows.push(rec.map_err(|e| bad(&e))?.iter().map(String::from).collect());
    }
    Ok((header, rows))
}

fn scene_of(preset: Option<&str>, named: Option<&str>, what: &str) -> Result<Scene, ReportError> {
    let name = preset.or(named).ok_or_else(|| {
        ReportError::BadInput(format!(
            "--preset: {what} names no scene; give the preset or the scene file it ran"
        ))
    })?;
    resolve_preset(name).map_err(|e: SceneError| {
        ReportError::BadInput(if preset.is_some() {
            e.to_string()
        } else {
            format!("--preset: {what} ran {name:?}, which is not a preset ({e}); give the scene file it ran")
        })
    })
}

/// Reads what `args` names: the scene, and the run, sweep and bench folders.
pub fn read_input(args: &ReportArgs) -> Result<ReportInput, ReportError> {
    if args.preset.is_none() && args.run.is_none() && args.sweep.is_none() {
        return Err(ReportError::BadInput("give --preset P, --run DIR or --sweep DIR".into()));
    }
    let run = match &args.run {
        Some(dir) => {
            let curves = RunCurves::read(dir)
                .map_err(|e| ReportError::BadInput(format!("--run {}: {e}", dir.display())))?;
            let summary = read_json(&dir.join("summary.json"))?;
            Some(RunInput { dir: dir.clone(), curves, summary })
        }
        None => None,
    };
    let sweep = match &args.sweep {
        Some(dir) => {
            let json = read_json(&dir.join("sweep.json"))?;
            let (header, rows) = read_csv(&dir.join("sweep.csv"))?;
            Some(SweepInput { dir: dir.clone(), json, header, rows })
        }
        None => None,
    };
    let named = run
        .as_ref()
        .map(|r| r.curves.preset.clone())
        .or_else(|| sweep.as_ref().and_then(|s| s.json["preset"].as_str().map(String::from)));
    let what = if run.is_some() { "the run" } else { "the sweep" };
    let scene = scene_of(args.preset.as_deref(), named.as_deref(), what)?;
    if args.preset.is_some() {
        let ran = |n: &str, of: &str| {
            ReportError::BadInput(format!("{of}: ran the scene {n:?}, not {:?}", scene.name))
        };
        if let Some(r) = run.as_ref().filter(|r| r.curves.preset != scene.name) {
            return Err(ran(&r.curves.preset, "--run"));
        }
        if let Some(n) = sweep.as_ref().and_then(|s| s.json["preset"].as_str()).filter(|n| *n != scene.name) {
            return Err(ran(n, "--sweep"));
        }
    }
    let bench = match &args.bench {
        Some(dir) => {
            let (header, rows) = read_csv(&dir.join("bench.csv"))?;
            let rung = run.as_ref().map(|r| r.curves.solver.clone());
            let mine: BenchRows = rows
                .into_iter()
                .map(|r| header.iter().cloned().zip(r).collect::<std::collections::BTreeMap<_, _>>())
                .filter(|r| {
                    let case = r.get("case").map(String::as_str).unwrap_or("");
                    case.contains(&scene.name) && rung.as_deref().is_none_or(|g| case.contains(g))
                })
                .collect();
            Some(mine)
        }
        None => None,
    };
    Ok(ReportInput { scene, run, sweep, bench })
}

/// `siloscope report`: reads the inputs, writes the HTML next to `--out` and moves it into place,
/// so that a report that could not be finished is never left looking complete.
pub fn report_command(args: &ReportArgs) -> Result<PathBuf, ReportError> {
    let input = read_input(args)?;
    let html = sections::html(&input);
    let tmp = args.out.with_extension("html.partial");
    std::fs::write(&tmp, html)
        .and_then(|()| std::fs::rename(&tmp, &args.out))
        .map_err(|e| ReportError::Write(format!("--out {}: cannot write: {e}", args.out.display())))?;
    Ok(args.out.clone())
}
