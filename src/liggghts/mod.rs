//! Past one machine: `siloscope export liggghts` writes a scene as a LIGGGHTS-PUBLIC deck (MPI,
//! the established engine for this contact model), and `siloscope import liggghts` reads what the
//! deck made LIGGGHTS write back into siloscope's own `summary.json`, `wall_pressure.csv` and
//! `discharge.csv`, so that the views, the bench and the sweep read it like one of their runs.

pub mod deck;
pub mod import;
pub mod stl;

use std::path::{Path, PathBuf};

use clap::{Args, Subcommand};
use siloscope_solvers::engine::{
    clear_run_outputs, discharge_csv, summary_json, wall_pressure_csv, write_atomically,
};
use siloscope_solvers::scene::Resolution;
use siloscope_solvers::solver::RunOptions;

use crate::error::CliError;
use crate::run::{Overrides, scene_from};

/// What `export` writes for.
#[derive(Debug, Subcommand)]
pub enum ExportTarget {
    /// A LIGGGHTS-PUBLIC 3.8 input deck (`in.siloscope`) and ASCII STL walls that fill, settle and
    /// discharge the scene with its particles and contact law; run it with `liggghts -in
    /// in.siloscope` or `mpirun -np N liggghts -in in.siloscope` in that folder.
    Liggghts(ExportArgs),
}

/// What `import` reads.
#[derive(Debug, Subcommand)]
pub enum ImportTarget {
    /// The outputs of an exported deck's LIGGGHTS run, written as siloscope's own run files.
    Liggghts(ImportArgs),
}

#[derive(Debug, Args)]
pub struct ExportArgs {
    /// A preset name (see `siloscope presets`) or the path of a scene TOML file.
    #[arg(long, short, default_value = "classroom")]
    pub preset: String,
    /// The particle level whose model the deck runs (its coarse-graining and stiffness; always the
    /// full circle).
    #[arg(long, value_enum)]
    pub resolution: Option<Resolution>,
    /// Coarse-graining factor, ≥ 1 (overrides the level's; the scene's
    /// `numerics.coarse_grain_factor`).
    #[arg(long)]
    pub cg: Option<f64>,
    /// Simulated time from the insertion to the opening of the gate, s (default: the pour and
    /// settling as siloscope estimates them).
    #[arg(long)]
    pub settle_s: Option<f64>,
    /// Simulated discharge time, s (default: 1.5 × the time Beverloo's rate takes to empty the bed).
    #[arg(long)]
    pub discharge_s: Option<f64>,
    /// A scene field set as a scene file would, PATH=VALUE (repeatable).
    #[arg(long = "set", value_name = "PATH=VALUE")]
    pub set: Vec<String>,
    /// Output folder for the deck (created if needed).
    #[arg(long)]
    pub out: PathBuf,
}

#[derive(Debug, Args)]
pub struct ImportArgs {
    /// The folder the deck ran in.
    pub dir: PathBuf,
    /// The scene the deck was exported from (a preset name or a scene TOML file).
    #[arg(long, short)]
    pub preset: String,
    /// A scene field set as at the export, PATH=VALUE (repeatable).
    #[arg(long = "set", value_name = "PATH=VALUE")]
    pub set: Vec<String>,
    /// Output folder for summary.json, wall_pressure.csv and discharge.csv.
    #[arg(long)]
    pub out: PathBuf,
}

fn positive(name: &str, v: Option<f64>) -> Result<(), String> {
    match v {
        Some(x) if !(x.is_finite() && x > 0.0) => {
            Err(format!("{name}: must be a positive number of seconds, got {x}"))
        }
        _ => Ok(()),
    }
}

fn write_all(dir: &Path, files: &[(String, String)]) -> std::io::Result<()> {
    std::fs::create_dir_all(dir.join("post"))?;
    files.iter().try_for_each(|(name, text)| write_atomically(dir, name, text))
}

/// `siloscope export liggghts`; every error, a file that cannot be written too, is bad input.
pub fn export(target: &ExportTarget) -> Result<(), CliError> {
    let ExportTarget::Liggghts(a) = target;
    let mut sets = a.set.clone();
    if let Some(f) = a.cg {
        if !(f.is_finite() && (1.0..=100.0).contains(&f)) {
            return Err(CliError::BadInput(format!("--cg: must lie in [1, 100], got {f}")));
        }
        sets.push(format!("numerics.coarse_grain_factor={f}"));
    }
    positive("--settle-s", a.settle_s)
        .and(positive("--discharge-s", a.discharge_s))
        .map_err(CliError::BadInput)?;
    let overrides = Overrides { resolution: a.resolution, ..Overrides::default() };
    let scene = scene_from(&a.preset, &sets, overrides).map_err(CliError::BadInput)?;
    if scene.particles.is_none() {
        return Err(CliError::BadInput(format!(
            "{}: the scene has no [particles] section: nothing for LIGGGHTS to run",
            scene.name
        )));
    }
    let opts = RunOptions { resolution: a.resolution, until_fraction: 1.0, discharge_time_s: None };
    let export = deck::export(&scene, &opts, a.settle_s, a.discharge_s).map_err(CliError::BadInput)?;
    let mut files = export.files;
    let meta = serde_json::to_string_pretty(&export.meta)
        .map_err(|e| CliError::BadInput(format!("cannot write {}: {e}", deck::META)))?;
    files.push((deck::META.to_string(), meta));
    write_all(&a.out, &files).map_err(|e| CliError::BadInput(format!("{}: {e}", a.out.display())))?;
    println!(
        "wrote {} ({} bodies, dt {:.3e} s, gate at {:.3} s, {:.2} s of discharge) and {} wall meshes into {}\nrun: cd {} && liggghts -in {}",
        deck::DECK,
        export.meta.bodies,
        export.meta.dt_s,
        export.meta.gate_open_s,
        export.meta.discharge_s,
        files.iter().filter(|f| f.0.ends_with(".stl")).count(),
        a.out.display(),
        a.out.display(),
        deck::DECK
    );
    Ok(())
}

/// `siloscope import liggghts`; every error, a file that cannot be written too, is bad input.
pub fn import(target: &ImportTarget) -> Result<(), CliError> {
    let ImportTarget::Liggghts(a) = target;
    let scene = scene_from(&a.preset, &a.set, Overrides::default()).map_err(CliError::BadInput)?;
    let (snap, meta) = import::read_run(&a.dir, &scene).map_err(CliError::BadInput)?;
    let mut summary = summary_json(&scene, &snap, None);
    summary["solver"] = "liggghts".into();
    summary["source"] = serde_json::json!({
        "deck": a.dir.display().to_string(),
        "exported_by": format!("siloscope {}", meta.siloscope_version),
        "differences": meta.differences,
    });
    let files = [
        ("wall_pressure.csv".to_string(), wall_pressure_csv(&scene, &snap)),
        ("discharge.csv".to_string(), discharge_csv(&snap)),
        ("summary.json".to_string(), serde_json::to_string_pretty(&summary).unwrap_or_default()),
    ];
    let written = clear_run_outputs(&a.out)
        .and_then(|_| files.iter().try_for_each(|(name, text)| write_atomically(&a.out, name, text)));
    written.map_err(|e| CliError::BadInput(format!("{}: {e}", a.out.display())))?;
    println!(
        "read the LIGGGHTS run ({:.2} s simulated, {:.1} % out, rate {}) into {}",
        snap.time_s,
        100.0 * snap.discharged_fraction,
        summary["discharge_rate_kg_s"].as_f64().map_or("—".to_string(), |r| format!("{r:.4} kg/s")),
        a.out.display()
    );
    Ok(())
}
