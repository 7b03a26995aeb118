//! Another run of the swept scene set beside the cases: a run folder that siloscope wrote, or a
//! LIGGGHTS run brought in by `import liggghts`, read back with its insert and its figures, so
//! that the table and the plots show it at its own insert's values.

use std::path::{Path, PathBuf};

use serde::Serialize;

use super::{Case, CaseRow, CaseStatus, Vary};
use crate::engine::{RunCurves, RunFileError};

/// Why a run folder cannot be set beside a sweep; each names the folder.
#[derive(Debug, thiserror::Error)]
pub enum ReferenceError {
    /// The folder cannot be read as a run.
    #[error(transparent)]
    Run(#[from] RunFileError),
    /// A run of another scene.
    #[error("{}: a run of {found:?}, not of the swept scene {swept:?}", dir.display())]
    OtherScene {
        /// The run folder.
        dir: PathBuf,
        /// The scene the folder's run is of.
        found: String,
        /// The swept scene.
        swept: String,
    },
    /// A folder whose `summary.json` does not say which insert the run had.
    #[error(
        "{}: its summary.json does not say which insert the run had (written before siloscope recorded \
         it: run or import it again)",
        dir.display()
    )]
    InsertUnknown {
        /// The run folder.
        dir: PathBuf,
    },
}

/// A run set beside a sweep's cases.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ReferenceRow {
    /// `summary.json`'s solver: "liggghts", "dem", "fem", "analytic".
    pub solver: String,
    /// The name the plots give it ("LIGGGHTS", or the rung).
    pub label: String,
    /// The run as a row of the sweep: its insert's values of the varied parameters (none for a
    /// silo without insert), status `ok`, its figures, cost and folder.
    pub row: CaseRow,
}

/// Reads the run folder `dir` as a reference of a sweep of `preset` over `vary`; the `index`-th
/// reference (from 0). It must be a run of the swept scene that says which insert it had.
pub fn reference_row(
    dir: &Path,
    index: usize,
    preset: &str,
    vary: &[Vary],
) -> Result<ReferenceRow, ReferenceError> {
    let run = RunCurves::read(dir)?;
    if run.preset != preset {
        return Err(ReferenceError::OtherScene {
            dir: dir.to_path_buf(),
            found: run.preset.clone(),
            swept: preset.to_string(),
        });
    }
    if !run.insert_recorded {
        return Err(ReferenceError::InsertUnknown { dir: dir.to_path_buf() });
    }
    Ok(ReferenceRow::of(&run, index, vary, Some(dir)))
}

impl ReferenceRow {
    /// `run` as the `index`-th reference (from 0) of a sweep over `vary`, read from `folder`.
    pub fn of(run: &RunCurves, index: usize, vary: &[Vary], folder: Option<&Path>) -> ReferenceRow {
        let values = match &run.insert {
            Some(ins) => vary.iter().map(|v| (v.parameter, v.parameter.value_of(ins))).collect(),
            None => Vec::new(),
        };
        let row = CaseRow {
            case: Case { index, values, insert: run.insert.is_some() },
            status: CaseStatus::Ok,
            reason: None,
            end_reason: run.end,
            wall_time_s: run.wall_time_s.unwrap_or(f64::NAN),
            discharged_fraction: run.discharged_fraction,
            figures: Some(run.figures.clone()),
            warnings: run.warnings.clone(),
            folder: folder.map(Path::to_path_buf),
        };
        ReferenceRow { solver: run.solver.clone(), label: run.label().to_string(), row }
    }
}
