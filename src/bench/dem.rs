//! The bench's particle cases: a DEM discharge against Beverloo, against the same scene at
//! another level, and (through the cases' shared references) against the other codes' runs of its
//! preset; the cheaper models of a scene (a wedge, coarse-graining, a poured fill) are the run's.

use std::sync::atomic::AtomicBool;

use siloscope_solvers::engine::RunFigures;
use siloscope_solvers::scene::{Resolution, Scene};
use siloscope_solvers::snapshot::Snapshot;

use super::case::{BEVERLOO, Case, Run, against_other_codes, beverloo_fit};
use super::reference::Reference;
use super::row::{Row, level_difference};

/// What a DEM case's rows are set against, one row each, in the case's order.
#[derive(Debug, Clone, Copy)]
pub enum DemReference {
    /// The case's own row: the steady rate between 20 % and 80 % discharged against Beverloo's.
    Theory,
    /// The same scene at this level: the rate and the levels' filling and steady discharge
    /// pressures, both paces (simulated seconds per wall-clock second) in the note.
    Level(Resolution),
}

/// A DEM run set against its references, then against the other codes' runs of its preset.
pub struct DemCase {
    /// The DEM run.
    pub run: Run,
    /// Its references, a row each, in the table's order.
    pub against: Vec<DemReference>,
}

impl DemCase {
    /// The run against Beverloo alone.
    pub fn theory(run: Run) -> DemCase {
        DemCase { run, against: vec![DemReference::Theory] }
    }
}

impl Case for DemCase {
    fn run(&self) -> Option<&Run> {
        Some(&self.run)
    }

    fn rows(&self, references: &[Reference], stop: &AtomicBool) -> Result<Vec<Row>, String> {
        let run = &self.run;
        let scene = run.scene()?;
        let (snap, wall_s) = run.simulate_at(&scene, run.resolution, stop)?;
        let label = run.label();
        let first = own_row(&scene, &snap, wall_s, label.clone());
        let mut rows = Vec::new();
        for against in &self.against {
            match *against {
                DemReference::Theory => rows.push(first.clone()),
                DemReference::Level(level) => {
                    let (reference, ref_wall) = run.simulate_at(&scene, level, stop)?;
                    let (a, b) = (RunFigures::of(&scene, &snap), RunFigures::of(&scene, &reference));
                    let rate_error =
                        a.discharge_rate_kg_s.zip(b.discharge_rate_kg_s).map(|(x, y)| (x / y - 1.0).abs());
                    let rate = |f: &RunFigures| {
                        f.discharge_rate_kg_s.map_or("—".to_string(), |r| format!("{r:.3}"))
                    };
                    rows.push(Row {
                        label: format!("{label} vs {level:?}"),
                        wall_s,
                        steps: snap.steps,
                        work_per_s: first.work_per_s,
                        error: level_difference(&a, &b).into_iter().chain(rate_error).reduce(f64::max),
                        reference: format!("the same scene at the {level:?} level (rate, filling and steady discharge pressure at the levels)"),
                        note: format!(
                            "pace {:.2}× real time on {} threads (reference {:.2}×, {ref_wall:.0} s wall); rate {} vs {} kg/s ({:.1} %)",
                            snap.time_s / wall_s,
                            rayon::current_num_threads(),
                            reference.time_s / ref_wall,
                            rate(&a),
                            rate(&b),
                            100.0 * rate_error.unwrap_or(f64::NAN)
                        ),
                    });
                }
            }
        }
        rows.extend(against_other_codes(&first, &run.preset, references, &scene, &snap));
        Ok(rows)
    }
}

/// A DEM case's own row: its particle-steps per second and its steady rate against Beverloo's,
/// with the bodies modelled and the sector in the note.
fn own_row(scene: &Scene, snap: &Snapshot, wall_s: f64, label: String) -> Row {
    let dem = snap.metrics.dem();
    let (error, rate, beverloo) = beverloo_fit(scene, snap, 0.2, 0.8);
    Row {
        label,
        wall_s,
        steps: snap.steps,
        work_per_s: dem.map(|m| m.particle_steps_per_s),
        error,
        reference: BEVERLOO.into(),
        note: format!(
            "{} bodies modelled ({:.0}° sector), {rate:.3} kg/s vs {beverloo:.3}",
            dem.map_or(f64::NAN, |m| m.bodies_inserted as f64),
            dem.map_or(f64::NAN, |m| m.model.sector_angle_deg)
        ),
    }
}
