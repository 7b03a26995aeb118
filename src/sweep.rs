//! `siloscope sweep`: the command-line face of `siloscope_solvers::sweep` — arguments, progress
//! (a bar on a terminal, a line per finished case without one), the output folder and its plots.

use std::io::IsTerminal;
use std::path::PathBuf;
use std::sync::Mutex;

use clap::Args;
use siloscope_solvers::scene::{FemOutlet, Resolution};
use siloscope_solvers::snapshot::Rung;
use siloscope_solvers::solver::RunOptions;
use siloscope_solvers::sweep::{
    CaseRow, CaseStatus, SweepSpec, Vary, reference_row, run_sweep, write_sweep_outputs,
};

use crate::args::{parse_fraction, parse_seconds, parse_stiffness};
use crate::error::CliError;
use crate::interrupt::Interrupt;
use crate::run::{Overrides, scene_from};

#[derive(Debug, Clone, Args)]
pub struct SweepArgs {
    /// A preset name (see `siloscope presets`) or the path of a scene TOML file; it must have an
    /// insert (e.g. corn-hopper-insert).
    #[arg(long, short, default_value = "corn-hopper-insert")]
    preset: String,
    /// The rung to run each case on.
    #[arg(long = "rung", short = 'r', alias = "solver", short_alias = 's', value_enum)]
    rung: Rung,
    /// Mesh or particle resolution (overrides the scene's).
    #[arg(long, value_enum)]
    resolution: Option<Resolution>,
    /// FEM: factor s on the bulk's Young's modulus, 0.001–1 (overrides the scene's
    /// `numerics.fem_stiffness_scale`).
    #[arg(long, value_parser = parse_stiffness)]
    stiffness_scale: Option<f64>,
    /// FEM: the open outlet's boundary condition, `arch` or `free` (overrides the scene's
    /// `numerics.fem_outlet`).
    #[arg(long, value_enum)]
    outlet: Option<FemOutlet>,
    /// A scene field set as a scene file would, PATH=VALUE (repeatable; see `run --set`).
    #[arg(long = "set", value_name = "PATH=VALUE")]
    set: Vec<String>,
    /// NAME=A:B:N — N values from A to B, both included; NAME is insert.height (m),
    /// insert.diameter (m) or insert.angle_deg. Several make the grid of their values.
    #[arg(long, required = true, value_parser = Vary::parse)]
    vary: Vec<Vary>,
    /// Adds the scene without its insert as one more case (the plots' reference line).
    #[arg(long)]
    no_insert_case: bool,
    /// Another run of the same scene to set beside the cases, DIR a run folder (`siloscope run`'s
    /// or one that `import liggghts` wrote): a row `R1`, `R2`, … in sweep.csv and a marker at its
    /// insert's values in the plots (repeatable).
    #[arg(long = "reference", value_name = "DIR")]
    references: Vec<PathBuf>,
    /// Each case stops once this fraction of the mass has been discharged.
    #[arg(long, value_parser = parse_fraction)]
    until: Option<f64>,
    /// Each case stops its discharge after this much simulated time, s (default with neither
    /// bound: 10 s).
    #[arg(long, value_parser = parse_seconds)]
    discharge_s: Option<f64>,
    /// Cases run at once, each on one thread (default: the cores).
    #[arg(long, value_parser = clap::value_parser!(u16).range(1..=256))]
    jobs: Option<u16>,
    /// Output folder: sweep.csv, sweep.json, sweep.svg, sweep.png and a run folder per case.
    #[arg(long)]
    out: PathBuf,
}

/// Simulated discharge time per case when neither --until nor --discharge-s is given, s.
const DEFAULT_DISCHARGE_S: f64 = 10.0;

/// `siloscope sweep`: the cases of the scene over the varied parameters, run `--jobs` at a time
/// with a line (or a progress bar on a terminal) per finished case, set beside the `--reference`
/// runs, written as sweep.csv, sweep.json and the plots. An error when a case failed or an output
/// could not be written, for bad input, and when `stop` ended it.
pub fn sweep(args: &SweepArgs, stop: &Interrupt) -> Result<(), CliError> {
    let overrides = Overrides {
        resolution: args.resolution,
        insert_height: None,
        stiffness_scale: args.stiffness_scale,
        outlet: args.outlet,
    };
    let scene = scene_from(&args.preset, &args.set, overrides).map_err(CliError::BadInput)?;
    let (until, discharge_s) = match (args.until, args.discharge_s) {
        (None, None) => (1.0, Some(DEFAULT_DISCHARGE_S)),
        (u, d) => (u.unwrap_or(1.0), d),
    };
    let jobs =
        args.jobs.map_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()), usize::from);
    let spec = SweepSpec {
        scene: scene.clone(),
        rung: args.rung,
        run: RunOptions { resolution: args.resolution, until_fraction: until, discharge_time_s: discharge_s },
        vary: args.vary.clone(),
        no_insert_case: args.no_insert_case,
        jobs,
    };
    let n_cases =
        siloscope_solvers::sweep::cases(&spec).map_err(|e| CliError::BadInput(e.to_string()))?.len();
    let mut references = Vec::with_capacity(args.references.len());
    for (i, dir) in args.references.iter().enumerate() {
        let row = reference_row(dir, i, &scene.name, &spec.vary)
            .map_err(|e| CliError::BadInput(format!("--reference {e}")))?;
        references.push(row);
    }
    std::fs::create_dir_all(&args.out)
        .map_err(|e| CliError::BadInput(format!("--out {}: {e}", args.out.display())))?;
    stop.catch();
    let bar = progress_bar(n_cases);
    let done = Mutex::new(0usize);
    let on_finished = |row: &CaseRow| {
        let k = done.lock().map(|mut d| {
            *d += 1;
            *d
        });
        let line = case_line(row);
        match &bar {
            Some(b) => {
                b.inc(1);
                b.println(line);
            }
            None => eprintln!("[{}/{n_cases}] {line}", k.unwrap_or(0)),
        }
    };
    let mut report = run_sweep(&spec, Some(&args.out), stop.flag(), &on_finished)
        .map_err(|e| CliError::BadInput(e.to_string()))?;
    report.references = references;
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    write_sweep_outputs(&args.out, &report, &scene).map_err(|e| CliError::Failed(e.to_string()))?;
    crate::plot::sweep_plots(&report, &args.out)
        .map_err(|e| CliError::Failed(format!("cannot draw the sweep's plots: {e}")))?;
    let failed = report.rows.iter().filter(|r| r.status == CaseStatus::Failed).count();
    eprintln!(
        "sweep of {} on {}: {} cases in {:.1} s wall ({} jobs), {} failed{}{}; wrote {}",
        spec.rung.name(),
        scene.name,
        report.rows.len(),
        report.wall_time_s,
        jobs.min(n_cases),
        failed,
        if report.finished { "" } else { ", interrupted" },
        match report.references.len() {
            0 => String::new(),
            n => format!(", {n} reference run(s) beside them"),
        },
        args.out.display()
    );
    if !report.finished {
        Err(CliError::Interrupted(None))
    } else if failed > 0 {
        Err(CliError::CasesFailed)
    } else {
        Ok(())
    }
}

/// The sweep's progress bar over `n_cases` cases on a terminal; none when standard error is not
/// one (a line per case is printed instead).
fn progress_bar(n_cases: usize) -> Option<indicatif::ProgressBar> {
    std::io::stderr().is_terminal().then(|| {
        let bar = indicatif::ProgressBar::new(n_cases as u64);
        if let Ok(style) =
            indicatif::ProgressStyle::with_template("{elapsed_precise} [{bar:30}] {pos}/{len} cases {msg}")
        {
            bar.set_style(style.progress_chars("=> "));
        }
        bar
    })
}

/// One line for a finished case: its values, status, cost and the transition level's pressure.
fn case_line(row: &CaseRow) -> String {
    let values = if row.case.insert {
        row.case.values.iter().map(|(p, x)| format!("{}={x:.4}", p.name())).collect::<Vec<_>>().join(" ")
    } else {
        "no insert".to_string()
    };
    let f = row.figures.as_ref();
    let transition = f.and_then(|f| f.transition_level.as_ref().and_then(|n| f.level(n)));
    let p = transition.and_then(|l| l.p_discharge_mean_kpa.map(|p| format!(", {} {p:.2} kPa", l.name)));
    let rate = f.and_then(|f| f.discharge_rate_kg_s).map(|r| format!(", {r:.3} kg/s"));
    format!(
        "case {} ({values}): {}{} in {:.1} s wall, {:.2} % out{}{}",
        row.case.index + 1,
        row.status.name(),
        row.reason.as_ref().map(|r| format!(" ({r})")).unwrap_or_default(),
        row.wall_time_s,
        100.0 * row.discharged_fraction,
        p.unwrap_or_default(),
        rate.unwrap_or_default(),
    )
}
