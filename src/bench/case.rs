//! What every bench case shares: the [`Case`] each family's kinds of case implement, the
//! simulated [`Run`] a case makes, and the references all of a preset's runs are set against
//! (Beverloo's rate, the other codes' runs of the same scene).

use std::sync::atomic::AtomicBool;
use std::time::{Duration, Instant};

use siloscope_solvers::analytic::AnalyticModel;
use siloscope_solvers::engine::make_solver;
use siloscope_solvers::probes::steady_rate;
use siloscope_solvers::scene::{Resolution, Scene, resolve_preset};
use siloscope_solvers::snapshot::{Rung, Snapshot};
use siloscope_solvers::solver::RunOptions;

use super::reference::Reference;
use super::row::Row;
use siloscope_solvers::solver::advance_until_done;

/// A case of the bench: its name, how it runs and what its rows are set against. Each family's
/// file (`fem`, `dem`, `fem_dem`) defines its kinds of case; the bench's registry lists them in
/// the table's order.
pub trait Case {
    /// The one simulated run the case is made of, where it is (the FEM against the DEM is not):
    /// the default name, failure name and preset are the run's.
    fn run(&self) -> Option<&Run>;
    /// The case's name in the table, the text `--only` matches.
    fn name(&self) -> String {
        self.run().map(Run::label).unwrap_or_default()
    }
    /// What a failure line calls the case.
    fn failure_name(&self) -> String {
        self.run().map(Run::failure_name).unwrap_or_default()
    }
    /// The preset a `--reference` folder needs no DEM case of its own beside, because this case
    /// runs it; `None` for a case that is not set against such folders' preset list (the FEM
    /// against the DEM).
    fn preset(&self) -> Option<&str> {
        self.run().map(|r| r.preset.as_str())
    }
    /// Runs the case: its rows, each a cost and an error against a reference; `references` are the
    /// other codes' runs (a case of their preset adds their rows), `stop` ends it with an error.
    fn rows(&self, references: &[Reference], stop: &AtomicBool) -> Result<Vec<Row>, String>;
}

/// A simulated run of a case: a rung on a preset at a resolution, to a discharged fraction (or a
/// discharge time), with the DEM's cheaper models of the same scene.
#[derive(Clone)]
pub struct Run {
    /// The scene, a preset name.
    pub preset: String,
    /// The simulated rung it runs.
    pub rung: Rung,
    /// The mesh or particle level.
    pub resolution: Resolution,
    /// Discharged fraction the run stops at (0: filling and storage only).
    pub until: f64,
    /// Ends the discharge after this much simulated time, s (`None`: at `until` only).
    pub discharge_s: Option<f64>,
    /// The DEM's cheaper models of the same scene: a periodic wedge of this angle, degrees, and a
    /// coarse-graining factor (`None`: the scene's own).
    pub wedge_cg: Option<(f64, f64)>,
    /// Fills the DEM all at once (`numerics.dem_fill_layers = 1`), as the LIGGGHTS runs it is set
    /// against were filled.
    pub poured: bool,
}

impl Run {
    /// `rung` on `preset` at `resolution` to the fraction `until`, the scene's own models.
    pub fn new(preset: &str, rung: Rung, resolution: Resolution, until: f64) -> Run {
        Run {
            preset: preset.to_string(),
            rung,
            resolution,
            until,
            discharge_s: None,
            wedge_cg: None,
            poured: false,
        }
    }

    /// The FEM on `preset` at `resolution` to the fraction `until`.
    pub fn fem(preset: &str, resolution: Resolution, until: f64) -> Run {
        Run::new(preset, Rung::Fem, resolution, until)
    }

    /// The DEM on `preset` at `resolution` to the fraction `until`.
    pub fn dem(preset: &str, resolution: Resolution, until: f64) -> Run {
        Run::new(preset, Rung::Dem, resolution, until)
    }

    /// The run's name in the table: rung, scene, resolution, its bound and its cheaper model.
    pub fn label(&self) -> String {
        format!(
            "{} {} {:?}{}{}{}",
            self.rung.name(),
            self.preset,
            self.resolution,
            match self.discharge_s {
                Some(t) => format!(" {t:.0} s"),
                None if self.until > 0.0 => format!(" to {:.0} %", 100.0 * self.until),
                None => String::new(),
            },
            self.wedge_cg.map_or(String::new(), |(w, cg)| format!(" wedge {w:.0}° cg {cg}")),
            if self.poured { " poured" } else { "" },
        )
    }

    /// What a failure line calls a case of this run: its rung and scene.
    pub fn failure_name(&self) -> String {
        format!("{} {}", self.rung.name(), self.preset)
    }

    /// The preset's scene at the run's resolution, with its cheaper model and its filling.
    pub fn scene(&self) -> Result<Scene, String> {
        let mut scene = resolve_preset(&self.preset).map_err(|e| e.to_string())?;
        scene.numerics.resolution = self.resolution;
        if let Some((wedge, cg)) = self.wedge_cg {
            scene.numerics.sector_angle_deg = Some(wedge);
            scene.numerics.coarse_grain_factor = Some(cg);
        }
        if self.poured {
            scene.numerics.dem_fill_layers = 1;
        }
        Ok(scene)
    }

    /// Runs the rung on `scene` (the run's own, or one changed from it) at `resolution` to the
    /// run's bound; the final snapshot and the wall time, s.
    pub fn simulate_at(
        &self,
        scene: &Scene,
        resolution: Resolution,
        stop: &AtomicBool,
    ) -> Result<(Snapshot, f64), String> {
        simulate(scene, self.rung, resolution, self.until, self.discharge_s, stop)
    }
}

/// Wall-clock time of one solver advance of a case between two checks of the cancel flag.
const CASE_SLICE: Duration = Duration::from_millis(200);

/// Runs `rung` on `scene` at `resolution` to the discharged fraction `until` (or `discharge_s`
/// of discharge); the final snapshot and the wall time, s. `stop` ends it with an error.
pub fn simulate(
    scene: &Scene,
    rung: Rung,
    resolution: Resolution,
    until: f64,
    discharge_s: Option<f64>,
    stop: &AtomicBool,
) -> Result<(Snapshot, f64), String> {
    let opts =
        RunOptions { resolution: Some(resolution), until_fraction: until, discharge_time_s: discharge_s };
    let mut solver = make_solver(rung, scene, &opts).map_err(|e| e.to_string())?;
    let start = Instant::now();
    if !advance_until_done::<String>(solver.as_mut(), CASE_SLICE, stop, |_| Ok(()), |_| {})? {
        return Err("interrupted".into());
    }
    Ok((solver.snapshot(), start.elapsed().as_secs_f64()))
}

/// The reference of a discharge's own row.
pub const BEVERLOO: &str = "Beverloo (C 0.58, k 1.5, Rose–Tanaka)";

/// A discharge's steady rate, fitted between the discharged fractions `lo` and `hi`, against
/// Beverloo's: the relative error, the fitted rate (NaN without a steady window) and Beverloo's,
/// kg/s.
pub fn beverloo_fit(scene: &Scene, snap: &Snapshot, lo: f64, hi: f64) -> (Option<f64>, f64, f64) {
    let beverloo = AnalyticModel::new(scene).beverloo_kg_s;
    let fit = steady_rate(&snap.discharge_series, snap.mass_total_kg, lo, hi).map(|f| f.rate_kg_s);
    (fit.map(|r| (r / beverloo - 1.0).abs()), fit.unwrap_or(f64::NAN), beverloo)
}

/// The rows of the other codes' runs of the case's preset (the LIGGGHTS run kept in the
/// repository, `--reference`), each set against the case's run; `own` is the case's own row,
/// whose label, cost and speed they carry.
pub fn against_other_codes(
    own: &Row,
    preset: &str,
    references: &[Reference],
    scene: &Scene,
    snap: &Snapshot,
) -> Vec<Row> {
    references.iter().filter(|r| r.run.preset == preset).flat_map(|r| r.rows(own, scene, snap)).collect()
}
