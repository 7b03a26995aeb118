//! The bench's references from other codes: a run folder of a preset — a LIGGGHTS run brought in
//! by `import liggghts`, or any folder `siloscope run` wrote — against which every bench case of
//! that preset is set, by the one set of definitions both folders share (`RunFigures`: the rate
//! over the steady window, the wall pressure at the named levels).

use std::path::Path;

use siloscope_solvers::engine::{RunCurves, RunFigures};
use siloscope_solvers::scene::Scene;
use siloscope_solvers::snapshot::Snapshot;

use super::row::{Row, level_difference};

/// A reference run and the particle model it ran.
pub struct Reference {
    pub run: RunCurves,
    /// Where it came from, for the table: the folder, or the copy kept in the repository.
    pub source: String,
    /// The particle model of the run (`summary.json`'s DEM figures): wedge angle, degrees, and
    /// coarse-graining factor; `None` for a run without them.
    pub model: Option<(f64, f64)>,
    /// Bulk density of the settled fill, kg/m³.
    pub bulk_density_kg_m3: Option<f64>,
}

/// The folder of the LIGGGHTS run of `spheres-200-30` kept in the repository (LIGGGHTS 3.8.0 on
/// one process, the deck `siloscope export liggghts` writes, brought back by `import liggghts`).
const BUILT_IN: &str = "tools/liggghts/results/imported/spheres-200-30-np1";
const BUILT_IN_SUMMARY: &str =
    include_str!("../../tools/liggghts/results/imported/spheres-200-30-np1/summary.json");
const BUILT_IN_WALL: &str =
    include_str!("../../tools/liggghts/results/imported/spheres-200-30-np1/wall_pressure.csv");
const BUILT_IN_DISCHARGE: &str =
    include_str!("../../tools/liggghts/results/imported/spheres-200-30-np1/discharge.csv");

impl Reference {
    /// The LIGGGHTS run of `spheres-200-30` kept in the repository.
    pub fn built_in() -> Result<Reference, String> {
        let run = RunCurves::parse(Path::new(BUILT_IN), BUILT_IN_SUMMARY, BUILT_IN_WALL, BUILT_IN_DISCHARGE)
            .map_err(|e| e.to_string())?;
        Reference::of(run, BUILT_IN_SUMMARY, format!("{BUILT_IN}, kept in the repository"))
    }

    /// The run folder `dir` (`--reference DIR`); a one-line error names the option and the file.
    pub fn read(dir: &Path) -> Result<Reference, String> {
        let run = RunCurves::read(dir).map_err(|e| format!("--reference {e}"))?;
        let summary = std::fs::read_to_string(dir.join("summary.json"))
            .map_err(|e| format!("--reference {}: {e}", dir.join("summary.json").display()))?;
        Reference::of(run, &summary, dir.display().to_string())
    }

    fn of(run: RunCurves, summary: &str, source: String) -> Result<Reference, String> {
        let v: serde_json::Value = serde_json::from_str(summary).map_err(|e| format!("{source}: {e}"))?;
        let model = v["sector_angle_deg"].as_f64().zip(v["coarse_grain_factor"].as_f64());
        Ok(Reference { run, source, model, bulk_density_kg_m3: v["bulk_density_kg_m3"].as_f64() })
    }

    /// Two rows for a case of the reference's preset: its steady rate against the reference's,
    /// and its filling and steady discharge pressure at the named levels (the largest relative
    /// difference); `base` is the case's own row (label, cost).
    pub fn rows(&self, base: &Row, scene: &Scene, snap: &Snapshot) -> Vec<Row> {
        let own = RunFigures::of(scene, snap);
        let theirs = &self.run.figures;
        let name = self.run.label();
        let rate = |f: &RunFigures| f.discharge_rate_kg_s.map_or("—".to_string(), |r| format!("{r:.4}"));
        let density = snap.metrics.dem().and_then(|m| m.model.bulk_density_kg_m3);
        let rho = |r: Option<f64>| r.map_or("—".to_string(), |r| format!("{r:.1}"));
        let levels = own
            .levels
            .iter()
            .zip(&theirs.levels)
            .map(|(a, b)| {
                let p = |x: Option<f64>| x.map_or("—".to_string(), |x| format!("{x:.3}"));
                format!(
                    "{} {}/{} fill, {}/{} discharge",
                    a.name,
                    p(a.p_fill_kpa),
                    p(b.p_fill_kpa),
                    p(a.p_discharge_mean_kpa),
                    p(b.p_discharge_mean_kpa)
                )
            })
            .collect::<Vec<_>>()
            .join("; ");
        let reference = format!("{name}, same scene ({})", self.source);
        vec![
            Row {
                label: format!("{} vs {name}", base.label),
                error: own
                    .discharge_rate_kg_s
                    .zip(theirs.discharge_rate_kg_s)
                    .map(|(a, b)| (a / b - 1.0).abs()),
                reference: reference.clone(),
                note: format!(
                    "steady rate {} vs {} kg/s; bulk density {} vs {} kg/m³",
                    rate(&own),
                    rate(theirs),
                    rho(density),
                    rho(self.bulk_density_kg_m3)
                ),
                ..base.clone()
            },
            Row {
                label: format!("{} vs {name} wall", base.label),
                error: level_difference(&own, theirs),
                reference: format!("{reference}: filling and steady discharge pressure at the levels"),
                note: format!("kPa, siloscope/{name}: {levels}"),
                ..base.clone()
            },
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use siloscope_solvers::scene::resolve_preset;
    use siloscope_solvers::snapshot::{Rung, WallProfile, WallSample};

    /// A run of edinburgh-flat discharging at `rate` kg/s for 10 s, its filling pressure `fill`
    /// Pa per m of height and its discharge pressure 1.5× that.
    fn run(rate: f64, fill: f64) -> Snapshot {
        let linear = |k: f64| WallProfile {
            samples: (0..9)
                .map(|i| WallSample {
                    z_m: 0.5 * i as f64,
                    p_normal_pa: k * 0.5 * i as f64,
                    p_shear_pa: 0.0,
                    slip_m_s: 0.0,
                })
                .collect(),
        };
        let mut snap = Snapshot::empty(Rung::Dem, "edinburgh-flat");
        snap.mass_total_kg = 1000.0;
        snap.discharged_fraction = 0.02;
        snap.wall_filling = Some(linear(fill));
        snap.discharge_series = (0..=1000).map(|i| (0.01 * i as f64, rate * 0.01 * i as f64)).collect();
        for i in 0..1000 {
            snap.wall_history.add(0.01 * i as f64 + 0.005, &linear(1.5 * fill));
        }
        snap
    }

    /// A case 5 % faster than its reference, with 10 % more wall pressure everywhere, reads as
    /// a rate error of 5 % and a wall error of 10 % (to the kPa rounding of the levels).
    #[test]
    fn a_case_is_set_against_its_reference_by_rate_and_by_wall_pressure() {
        let scene = resolve_preset("edinburgh-flat").unwrap();
        let theirs = RunFigures::of(&scene, &run(2.0, 1000.0));
        let reference = Reference {
            run: RunCurves {
                solver: "liggghts".into(),
                preset: scene.name.clone(),
                figures: theirs,
                ..RunCurves::default()
            },
            source: "test".into(),
            model: None,
            bulk_density_kg_m3: None,
        };
        let base = Row {
            label: "dem edinburgh-flat".into(),
            wall_s: 1.0,
            steps: 1,
            work_per_s: None,
            error: None,
            reference: String::new(),
            note: String::new(),
        };
        let rows = reference.rows(&base, &scene, &run(2.1, 1100.0));
        assert_eq!(rows[0].label, "dem edinburgh-flat vs LIGGGHTS");
        assert!((rows[0].error.unwrap() - 0.05).abs() < 1e-9, "{:?}", rows[0].error);
        assert!((rows[1].error.unwrap() - 0.1).abs() < 1e-3, "{:?}", rows[1].error);
        assert!(rows[1].note.contains("A5"), "{}", rows[1].note);
    }
}
