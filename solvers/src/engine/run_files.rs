//! A finished run's folder read back — `summary.json`'s solver, `wall_pressure.csv`'s filling and
//! discharge profiles, `discharge.csv`'s mass-out curve — so that a front end can draw another
//! run (siloscope's own, or a LIGGGHTS run brought in by `import liggghts`) beside a live one.

use std::path::Path;

use crate::snapshot::{WallProfile, WallSample};

/// The curves of a run folder.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RunCurves {
    /// `summary.json`'s `solver` ("fem", "dem", "liggghts", …).
    pub solver: String,
    /// The wall at the end of storage.
    pub filling: WallProfile,
    /// The wall averaged over the discharge.
    pub discharge: WallProfile,
    /// (t s after the outlet opened, mass out kg).
    pub mass_out: Vec<(f64, f64)>,
}

impl RunCurves {
    /// Reads a folder that `write_run_outputs` (or `import liggghts`) wrote; a one-line error names
    /// the file and the line that cannot be read.
    pub fn read(dir: &Path) -> Result<RunCurves, String> {
        let read = |name: &str| {
            let p = dir.join(name);
            std::fs::read_to_string(&p).map_err(|e| format!("{}: {e}", p.display()))
        };
        let summary: serde_json::Value = serde_json::from_str(&read("summary.json")?)
            .map_err(|e| format!("{}: {e}", dir.join("summary.json").display()))?;
        let mut curves = RunCurves {
            solver: summary["solver"].as_str().unwrap_or("run").to_string(),
            ..RunCurves::default()
        };
        for (i, line) in read("wall_pressure.csv")?.lines().enumerate().skip(1) {
            let f: Vec<&str> = line.split(',').collect();
            let num = |k: usize| f.get(k).and_then(|s| s.parse::<f64>().ok());
            let (Some(z), Some(p), Some(t)) = (num(1), num(2), num(3)) else {
                return Err(format!(
                    "{}: line {}: not stage,z_m,p_normal_kpa,p_shear_kpa,…",
                    dir.join("wall_pressure.csv").display(),
                    i + 1
                ));
            };
            let sample = WallSample { z_m: z, p_normal_pa: 1e3 * p, p_shear_pa: 1e3 * t };
            match f[0] {
                "filling" => curves.filling.samples.push(sample),
                "discharge" => curves.discharge.samples.push(sample),
                _ => {}
            }
        }
        for (i, line) in read("discharge.csv")?.lines().enumerate().skip(1) {
            let mut it = line.split(',').map(|s| s.parse::<f64>());
            match (it.next(), it.next()) {
                (Some(Ok(t)), Some(Ok(m))) => curves.mass_out.push((t, m)),
                _ => {
                    return Err(format!(
                        "{}: line {}: not t_s,mass_out_kg",
                        dir.join("discharge.csv").display(),
                        i + 1
                    ));
                }
            }
        }
        Ok(curves)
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
    use crate::snapshot::{Rung, Snapshot};

    /// What `write_run_outputs` writes comes back as the same curves (to the files' rounding).
    #[test]
    fn a_written_run_reads_back_as_its_curves() {
        let scene = resolve_preset("classroom").unwrap();
        let mut snap = Snapshot::empty(Rung::Dem, "classroom");
        let profile = |p: f64| WallProfile {
            samples: (1..4)
                .map(|i| WallSample { z_m: 0.1 * i as f64, p_normal_pa: p * i as f64, p_shear_pa: 0.1 * p })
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
        assert!(RunCurves::read(&dir).unwrap_err().contains("line 2"));
        let _ = std::fs::remove_dir_all(&dir);
    }
}
