//! The bench's "FEM against DEM" rows: on a scene with particles, the continuum on the scene
//! calibrated from them (`calibrate`) against the particles themselves, both at the scene's level
//! to the same discharged fraction, band by band (`engine::RunComparison`), both costs beside the
//! differences.

use std::sync::atomic::AtomicBool;

use siloscope_solvers::calibrate::calibrate;
use siloscope_solvers::engine::{CYLINDER_BANDS, RunComparison, RunCurves};
use siloscope_solvers::scene::resolve_preset;
use siloscope_solvers::snapshot::Rung;

use super::case::{Case, Run, simulate};
use super::reference::Reference;
use super::row::Row;

/// The FEM on a scene calibrated from its particles against the DEM on the scene itself.
pub struct FemAgainstDem {
    /// The scene, a preset name with `[particles]`.
    pub preset: &'static str,
    /// The discharged fraction both rungs run to.
    pub until: f64,
}

/// The scenes the bench sets the two rungs side by side on, in the table's order.
pub const CASES: [FemAgainstDem; 2] =
    [FemAgainstDem { preset: "flat-model", until: 0.3 }, FemAgainstDem { preset: "classroom", until: 0.3 }];

impl Case for FemAgainstDem {
    fn run(&self) -> Option<&Run> {
        None
    }

    fn name(&self) -> String {
        format!("fem against dem on {} to {:.0} %", self.preset, 100.0 * self.until)
    }

    fn failure_name(&self) -> String {
        self.name()
    }

    fn preset(&self) -> Option<&str> {
        None
    }

    /// The rows of one scene: the largest filling difference and the largest difference of the
    /// discharge/filling ratio over the bands, each with the band, the steady discharge
    /// difference, the flow channels and the three costs (the calibration's DEM tests, the FEM,
    /// the DEM); the band table goes to stdout.
    fn rows(&self, _references: &[Reference], stop: &AtomicBool) -> Result<Vec<Row>, String> {
        let until = self.until;
        let scene = resolve_preset(self.preset).map_err(|e| e.to_string())?;
        let level = scene.numerics.resolution;
        let cal = calibrate(&scene, None, stop, |_| {}).map_err(|e| e.to_string())?;
        let cal_s = cal.scene.calibration.as_ref().map_or(f64::NAN, |c| c.wall_time_s);
        let (fem, fem_s) = simulate(&cal.scene, Rung::Fem, level, until, None, stop)?;
        let (dem, dem_s) = simulate(&scene, Rung::Dem, level, until, None, stop)?;
        let (a, b) = (RunCurves::of(&cal.scene, &fem), RunCurves::of(&scene, &dem));
        let c = RunComparison::of(&scene.geometry, &a, &b, CYLINDER_BANDS);
        let m = |x: Option<f64>| x.map_or("—".to_string(), |x| format!("{x:.3} m"));
        let note = |(band, d): (&str, f64)| {
            format!(
                "worst band {band} ({:+.0} %); steady discharge worst {}; flow channel {} / {}; cost: calibration {cal_s:.0} s, FEM {fem_s:.1} s, DEM {dem_s:.0} s",
                100.0 * d,
                c.worst_steady().map_or("—".into(), |(b, d)| format!("{b} {:+.0} %", 100.0 * d)),
                m(c.flow_channel_m[0]),
                m(c.flow_channel_m[1]),
            )
        };
        let base = self.name();
        let reference =
            "the DEM at the scene's level, bands of the cylinder's fill (FEM on the calibrated scene)";
        let mut out = Vec::new();
        for (what, worst) in [("filling", c.worst_filling()), ("discharge/filling ratio", c.worst_ratio())] {
            out.push(Row {
                label: format!("{base}: {what}"),
                wall_s: fem_s,
                steps: fem.steps,
                work_per_s: fem.metrics.fem().map(|f| f.element_steps_per_s),
                error: worst.map(|w| w.1.abs()),
                reference: reference.into(),
                note: worst.map_or("no band to compare".into(), note),
            });
        }
        println!("{base}:\n{}", c.table());
        Ok(out)
    }
}
