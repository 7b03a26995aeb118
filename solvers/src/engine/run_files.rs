//! A finished run's folder read back — `summary.json`'s solver, scene, insert and figures,
//! `wall_pressure.csv`'s filling, discharge and steady-window profiles, `discharge.csv`'s mass-out curve — so
//! that a front end, the bench and the sweep can set another run (siloscope's own, or a LIGGGHTS
//! run brought in by `import liggghts`) beside their own.

use std::path::{Path, PathBuf};

use serde::Deserialize;

use super::figures::{FlowChannelHeight, LevelFigures, PeakRatio, RunFigures};
use crate::scene::Insert;
use crate::snapshot::{EndReason, Rung, SteadyWindow, WallProfile, WallSample};

/// Why a run folder cannot be read; each names the file.
#[derive(Debug, thiserror::Error)]
pub enum RunFileError {
    /// The file is missing or unreadable.
    #[error("{}: {source}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// What reading it answered.
        source: std::io::Error,
    },
    /// `summary.json` is not JSON, or a field has the wrong type.
    #[error("{}: {message}", path.display())]
    Summary {
        /// The `summary.json` file.
        path: PathBuf,
        /// The JSON parser's message (with its line and column).
        message: String,
    },
    /// A CSV line without the columns it needs (`line` from 1, the header being line 1).
    #[error("{}: line {line}: not {expected}", path.display())]
    Line {
        /// The CSV file.
        path: PathBuf,
        /// The line's number, from 1 (the header).
        line: usize,
        /// The columns the line should hold (the file's header).
        expected: &'static str,
    },
}

/// What a run folder holds.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RunCurves {
    /// `summary.json`'s `solver` ("fem", "dem", "liggghts", …).
    pub solver: String,
    /// `summary.json`'s `preset`: the scene's name.
    pub preset: String,
    /// The scene's insert (`None`: the silo without one, or a folder that does not say).
    pub insert: Option<Insert>,
    /// Whether `summary.json` says which insert the run had (false for a folder written before
    /// it did).
    pub insert_recorded: bool,
    /// The figures `summary.json` reports, as [`RunFigures::of`] computed them for the run.
    pub figures: RunFigures,
    /// Fraction of the filled mass discharged, 0–1.
    pub discharged_fraction: f64,
    /// What the run cost, s of wall-clock time.
    pub wall_time_s: Option<f64>,
    /// Why the run ended, as its `summary.json` says (`None`: interrupted, or not said).
    pub end: Option<EndReason>,
    /// The run's warnings (for a LIGGGHTS run: each way its deck differs from siloscope's model).
    pub warnings: Vec<String>,
    /// The wall at the end of storage.
    pub filling: WallProfile,
    /// The wall averaged over the discharge.
    pub discharge: WallProfile,
    /// The wall averaged over the steady window (empty for a folder written before the files had
    /// it, or a run without one).
    pub steady: WallProfile,
    /// (t s after the outlet opened, mass out kg).
    pub mass_out: Vec<(f64, f64)>,
}

/// The part of `summary.json` that [`RunCurves`] reads; the figures keep the names they have
/// there (see `engine::summary_json`).
#[derive(Deserialize)]
struct SummaryFile {
    #[serde(default)]
    solver: Option<String>,
    /// Empty when absent (the overlay needs only the curves; the sweep and the bench check it).
    #[serde(default)]
    preset: String,
    /// `None` when the key is absent (a folder written before it existed), `Some(None)` for
    /// `null` (no insert).
    #[serde(default, deserialize_with = "present")]
    insert: Option<Option<Insert>>,
    steady_window: Option<SteadyWindow>,
    #[serde(default)]
    discharge_time_s: f64,
    #[serde(default)]
    discharged_fraction: f64,
    discharge_rate_kg_s: Option<f64>,
    discharge_rate_r_squared: Option<f64>,
    #[serde(default)]
    levels: Vec<LevelFigures>,
    transition_level: Option<String>,
    peak_discharge_fill_ratio: Option<PeakRatio>,
    fcb_wall_intersection_m: Option<f64>,
    fcb_wall_intersection_steady: Option<FlowChannelHeight>,
    flow_pattern: Option<String>,
    stagnant_volume_m3: Option<f64>,
    #[serde(default)]
    insert_load_n: InsertLoads,
    wall_time_s: Option<f64>,
    #[serde(default)]
    end_reason: Option<String>,
    #[serde(default)]
    warnings: Vec<String>,
}

/// A key that is present, even as `null`, reads as `Some` (serde reads `null` as an absent key).
fn present<'de, D: serde::Deserializer<'de>, T: Deserialize<'de>>(d: D) -> Result<Option<T>, D::Error> {
    T::deserialize(d).map(Some)
}

#[derive(Deserialize, Default)]
struct InsertLoads {
    filling: Option<f64>,
    discharge: Option<f64>,
}

impl SummaryFile {
    /// The figures as [`RunFigures::of`] made them: the flow channel's steady range, or where a
    /// run without windows (or the analytic rung) saw it meet the wall once it discharged.
    fn figures(&self) -> RunFigures {
        let analytic = self.solver.as_deref() == Some(Rung::Analytic.name());
        let once = self
            .fcb_wall_intersection_m
            .filter(|_| self.discharged_fraction > 0.0 || analytic)
            .map(|z| FlowChannelHeight { median_m: z, min_m: z, max_m: z });
        RunFigures {
            steady_window: self.steady_window,
            discharge_time_s: self.discharge_time_s,
            discharge_rate_kg_s: self.discharge_rate_kg_s,
            discharge_rate_r_squared: self.discharge_rate_r_squared,
            levels: self.levels.clone(),
            transition_level: self.transition_level.clone(),
            peak_ratio: self.peak_discharge_fill_ratio,
            flow_channel: self.fcb_wall_intersection_steady.or(once),
            flow_pattern: match self.flow_pattern.as_deref() {
                Some("mass") => Some("mass"),
                Some("funnel") => Some("funnel"),
                _ => None,
            },
            stagnant_volume_m3: self
                .stagnant_volume_m3
                .filter(|v| v.is_finite() && self.discharged_fraction > 0.0),
            insert_load_discharge_n: self.insert_load_n.discharge,
            insert_load_filling_n: self.insert_load_n.filling,
        }
    }
}

impl RunCurves {
    /// Reads a folder that `write_run_outputs` (or `import liggghts`) wrote; a one-line error names
    /// the file and the line that cannot be read.
    pub fn read(dir: &Path) -> Result<RunCurves, RunFileError> {
        let read = |name: &str| {
            let path = dir.join(name);
            std::fs::read_to_string(&path).map_err(|source| RunFileError::Read { path, source })
        };
        RunCurves::parse(dir, &read("summary.json")?, &read("wall_pressure.csv")?, &read("discharge.csv")?)
    }

    /// The run in the three files' texts; `dir` names them in an error.
    pub fn parse(
        dir: &Path,
        summary: &str,
        wall_pressure: &str,
        discharge: &str,
    ) -> Result<RunCurves, RunFileError> {
        let summary: SummaryFile = serde_json::from_str(summary)
            .map_err(|e| RunFileError::Summary { path: dir.join("summary.json"), message: e.to_string() })?;
        let mut curves = RunCurves {
            solver: summary.solver.clone().unwrap_or_else(|| "run".into()),
            preset: summary.preset.clone(),
            insert: summary.insert.clone().flatten(),
            insert_recorded: summary.insert.is_some(),
            figures: summary.figures(),
            discharged_fraction: summary.discharged_fraction,
            wall_time_s: summary.wall_time_s,
            end: summary.end_reason.as_deref().and_then(EndReason::from_name),
            warnings: summary.warnings.clone(),
            ..RunCurves::default()
        };
        let bad_line = |file: &str, i: usize, expected| RunFileError::Line {
            path: dir.join(file),
            line: i + 1,
            expected,
        };
        for (i, line) in wall_pressure.lines().enumerate().skip(1) {
            let f: Vec<&str> = line.split(',').collect();
            let num = |k: usize| f.get(k).and_then(|s| s.parse::<f64>().ok());
            let (Some(z), Some(p), Some(t)) = (num(1), num(2), num(3)) else {
                return Err(bad_line("wall_pressure.csv", i, "stage,z_m,p_normal_kpa,p_shear_kpa,…"));
            };
            let sample = WallSample { z_m: z, p_normal_pa: 1e3 * p, p_shear_pa: 1e3 * t, slip_m_s: f64::NAN };
            match f[0] {
                "filling" => curves.filling.samples.push(sample),
                "discharge" => curves.discharge.samples.push(sample),
                "steady" => curves.steady.samples.push(sample),
                _ => {}
            }
        }
        for (i, line) in discharge.lines().enumerate().skip(1) {
            let mut it = line.split(',').map(|s| s.parse::<f64>());
            match (it.next(), it.next()) {
                (Some(Ok(t)), Some(Ok(m))) => curves.mass_out.push((t, m)),
                _ => return Err(bad_line("discharge.csv", i, "t_s,mass_out_kg")),
            }
        }
        Ok(curves)
    }

    /// A run in memory as its folder would read back: its figures, profiles (the steady one over
    /// its steady window) and cost, from the scene and the run's last snapshot.
    pub fn of(scene: &crate::scene::Scene, snap: &crate::snapshot::Snapshot) -> RunCurves {
        let figures = RunFigures::of(scene, snap);
        let steady = figures
            .steady_window
            .and_then(|w| snap.wall_history.profile_between(w.start_s, w.end_s))
            .unwrap_or_default();
        RunCurves {
            solver: snap.rung.name().to_string(),
            preset: scene.name.clone(),
            insert: scene.geometry.insert.clone(),
            insert_recorded: true,
            figures,
            discharged_fraction: snap.discharged_fraction,
            wall_time_s: Some(snap.wall_time_s),
            end: snap.end,
            warnings: snap.warnings.texts(),
            filling: snap.wall_filling.clone().unwrap_or_default(),
            discharge: snap.wall_discharge_avg.clone().unwrap_or_default(),
            steady,
            mass_out: snap.discharge_series.clone(),
        }
    }

    /// The name a legend gives it: "LIGGGHTS" for an imported LIGGGHTS run, else the rung.
    pub fn label(&self) -> &str {
        match self.solver.as_str() {
            "liggghts" => "LIGGGHTS",
            s => s,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::write_run_outputs;
    use crate::scene::resolve_preset;
    use crate::snapshot::Snapshot;

    /// What `write_run_outputs` writes comes back as the same curves (to the files' rounding).
    #[test]
    fn a_written_run_reads_back_as_its_curves() {
        let scene = resolve_preset("classroom").unwrap();
        let mut snap = Snapshot::empty(Rung::Dem, "classroom");
        let profile = |p: f64| WallProfile {
            samples: (1..4)
                .map(|i| WallSample {
                    z_m: 0.1 * i as f64,
                    p_normal_pa: p * i as f64,
                    p_shear_pa: 0.1 * p,
                    slip_m_s: 0.0,
                })
                .collect(),
        };
        snap.wall_filling = Some(profile(1000.0));
        snap.wall_discharge_avg = Some(profile(1500.0));
        snap.discharge_series = vec![(0.0, 0.0), (0.5, 0.25), (1.0, 0.5)];
        let dir = std::env::temp_dir().join(format!("siloscope-run-files-{}", std::process::id()));
        write_run_outputs(&dir, &scene, &snap, None).unwrap();
        let c = RunCurves::read(&dir).unwrap();
        assert_eq!(c.solver, "dem");
        assert_eq!(c.filling.samples.len(), 3);
        assert!((c.discharge.samples[2].p_normal_pa - 4500.0).abs() < 0.1);
        assert_eq!(c.mass_out, snap.discharge_series);
        std::fs::write(dir.join("discharge.csv"), "t_s,mass_out_kg\n0,x\n").unwrap();
        assert!(RunCurves::read(&dir).unwrap_err().to_string().contains("line 2"));
        let _ = std::fs::remove_dir_all(&dir);
    }

    /// A FEM-like discharge of a silo with an insert (10 s at 2 kg/s, the wall at 1.2× then 1.5×
    /// its filling pressure, the flow channel meeting the wall at 0.9 m in every window) read back
    /// from its folder gives the figures computed from the run itself: every figure the sweep and
    /// the bench compare passes through `summary.json` unchanged, and so does the insert.
    #[test]
    fn a_written_run_reads_back_as_its_figures_and_insert() {
        let scene = resolve_preset("corn-hopper-insert").unwrap();
        let mut snap = Snapshot::empty(Rung::Fem, "corn-hopper-insert");
        let linear = |k: f64| WallProfile {
            samples: (0..9)
                .map(|i| WallSample {
                    z_m: 0.3 * i as f64,
                    p_normal_pa: k * 0.3 * i as f64,
                    p_shear_pa: 0.0,
                    slip_m_s: 0.0,
                })
                .collect(),
        };
        snap.mass_total_kg = 1000.0;
        snap.discharged_fraction = 0.02;
        snap.wall_filling = Some(linear(1000.0));
        snap.wall_discharge_avg = Some(linear(1300.0));
        snap.discharge_series = (0..=1000).map(|i| (0.01 * i as f64, 0.02 * i as f64)).collect();
        for i in 0..1000 {
            let t = 0.01 * i as f64 + 0.005;
            snap.wall_history.add(t, &linear(if t < 6.0 { 1200.0 } else { 1500.0 }));
        }
        snap.fcb_windows = (1..=10).map(|i| (i as f64, Some(0.9))).collect();
        snap.flow_channel = vec![[0.0, 0.0], [0.5, 0.9]];
        let expected = RunFigures::of(&scene, &snap);
        assert!(expected.discharge_rate_kg_s.is_some() && expected.flow_channel.is_some());
        let dir = std::env::temp_dir().join(format!("siloscope-run-figures-{}", std::process::id()));
        write_run_outputs(&dir, &scene, &snap, None).unwrap();
        let c = RunCurves::read(&dir).unwrap();
        let _ = std::fs::remove_dir_all(&dir);
        assert_eq!(c.figures, expected);
        assert_eq!((c.preset.as_str(), c.solver.as_str()), ("corn-hopper-insert", "fem"));
        assert!(c.insert_recorded);
        assert_eq!(c.insert, scene.geometry.insert);
    }

    /// A folder whose `summary.json` has no `insert` key (written before it existed) reads with
    /// the insert unknown; `"insert": null` is a silo without one.
    #[test]
    fn an_absent_insert_key_is_unknown_and_null_is_none() {
        let files = |insert: &str| {
            let summary = format!(r#"{{"preset": "classroom", "solver": "dem", {insert} "levels": []}}"#);
            RunCurves::parse(
                Path::new("x"),
                &summary,
                "stage,z_m,p_normal_kpa,p_shear_kpa\n",
                "t_s,mass_out_kg\n",
            )
        };
        let old = files("").unwrap();
        assert!(!old.insert_recorded && old.insert.is_none());
        let none = files(r#""insert": null,"#).unwrap();
        assert!(none.insert_recorded && none.insert.is_none());
        assert!(matches!(files(r#""insert": 3,"#), Err(RunFileError::Summary { .. })));
    }
}
