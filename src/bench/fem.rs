//! The bench's continuum cases: a FEM filling against Janssen, a FEM discharge against Beverloo
//! (its filling against Janssen in the note), against the medium mesh and against a measured flow
//! channel, and the reduced-stiffness ladder against the same scene at E × 1.

use std::sync::atomic::AtomicBool;

use siloscope_solvers::analytic::AnalyticModel;
use siloscope_solvers::engine::RunFigures;
use siloscope_solvers::scene::{Resolution, Scene};
use siloscope_solvers::snapshot::Snapshot;

use super::case::{BEVERLOO, Case, Run, against_other_codes, beverloo_fit};
use super::reference::Reference;
use super::row::{Row, level_difference};

/// A flow channel's height where it meets the wall, measured on a scene.
#[derive(Debug, Clone, Copy)]
pub struct FlowChannelMeasurement {
    /// Who measured it, for the table.
    pub source: &'static str,
    /// The height above the outlet plane, m.
    pub height_m: f64,
}

/// Wang, Lu & Ooi (2015), *Powder Technology* 282:43–54: edinburgh-flat's flow channel meets the
/// wall at about 0.7 m.
pub const WANG_LU_OOI_2015: FlowChannelMeasurement =
    FlowChannelMeasurement { source: "Wang, Lu & Ooi 2015", height_m: 0.7 };

/// What a FEM case's rows are set against, one row each, in the case's order.
#[derive(Debug, Clone, Copy)]
pub enum FemReference {
    /// The case's own row: Janssen's filling pressure between 25 % and 75 % of the fill height for
    /// a filling, Beverloo's rate for a discharge.
    Theory,
    /// The same scene on the medium mesh: the steady discharge pressure at the named levels, the
    /// flow channels in the note (the FEM's rate is imposed at its outlet, so it is no test of the
    /// model).
    MediumMesh,
    /// A measured flow channel: the steady median height where the channel meets the wall.
    FlowChannel(FlowChannelMeasurement),
}

/// A FEM run set against its references, then against the other codes' runs of its preset.
pub struct FemCase {
    /// The FEM run.
    pub run: Run,
    /// Its references, a row each, in the table's order.
    pub against: Vec<FemReference>,
}

impl FemCase {
    /// The FEM on `preset` at `resolution` to `until` against its theory alone.
    pub fn theory(preset: &str, resolution: Resolution, until: f64) -> FemCase {
        FemCase { run: Run::fem(preset, resolution, until), against: vec![FemReference::Theory] }
    }
}

impl Case for FemCase {
    fn run(&self) -> Option<&Run> {
        Some(&self.run)
    }

    fn rows(&self, references: &[Reference], stop: &AtomicBool) -> Result<Vec<Row>, String> {
        let run = &self.run;
        let scene = run.scene()?;
        let (snap, wall_s) = run.simulate_at(&scene, run.resolution, stop)?;
        // a scene whose own FEM stiffness is reduced says so in the label, as a ladder rung does
        let own = scene.numerics.fem_stiffness();
        let label = if own < 1.0 { format!("{} E×{own}", run.label()) } else { run.label() };
        let first = own_row(run, &scene, &snap, wall_s, label.clone());
        let work_per_s = first.work_per_s;
        let mut rows = Vec::new();
        for against in &self.against {
            match *against {
                FemReference::Theory => rows.push(first.clone()),
                FemReference::MediumMesh => {
                    let (fine, fine_wall) = run.simulate_at(&scene, Resolution::Medium, stop)?;
                    let (a, b) = (RunFigures::of(&scene, &snap), RunFigures::of(&scene, &fine));
                    let error = a
                        .levels
                        .iter()
                        .zip(&b.levels)
                        .filter_map(|(x, y)| {
                            Some((x.p_discharge_mean_kpa? / y.p_discharge_mean_kpa? - 1.0).abs())
                        })
                        .reduce(f64::max);
                    let fcb = |f: &RunFigures| {
                        f.flow_channel.map_or("none".to_string(), |c| format!("{:.3} m", c.median_m))
                    };
                    rows.push(Row {
                        label: format!("{label} vs Medium"),
                        wall_s,
                        steps: snap.steps,
                        work_per_s,
                        error,
                        reference:
                            "the same scene on the medium mesh (steady discharge pressure at the levels)"
                                .into(),
                        note: format!(
                            "medium run {fine_wall:.1} s wall; flow channel at the wall {} vs {}",
                            fcb(&a),
                            fcb(&b)
                        ),
                    });
                }
                FemReference::FlowChannel(m) => {
                    let fcb = RunFigures::of(&scene, &snap).flow_channel;
                    rows.push(Row {
                        label: format!("{label} flow channel"),
                        wall_s,
                        steps: snap.steps,
                        work_per_s,
                        error: fcb.map(|f| (f.median_m / m.height_m - 1.0).abs()),
                        reference: format!("{}: flow channel meets the wall at {} m", m.source, m.height_m),
                        note: fcb.map_or("no steady window met the wall".into(), |f| {
                            format!("steady median {:.2} m ({:.2}–{:.2})", f.median_m, f.min_m, f.max_m)
                        }),
                    });
                }
            }
        }
        rows.extend(against_other_codes(&first, &run.preset, references, &scene, &snap));
        Ok(rows)
    }
}

/// Largest relative deviation of the simulated filling pressure from Janssen between 25 % and 75 %
/// of the cylinder's fill height (edinburgh-flat: 1.0–3.0 m, where the filling validation reads it).
fn filling_error(scene: &Scene, snap: &Snapshot) -> Option<f64> {
    let model = AnalyticModel::new(scene);
    let g = &scene.geometry;
    let (lo, hi) = (g.transition_z() + 0.25 * g.fill_height(), g.transition_z() + 0.75 * g.fill_height());
    snap.wall_filling
        .as_ref()?
        .samples
        .iter()
        .filter(|s| s.z_m >= lo && s.z_m <= hi)
        .filter_map(|s| model.at(s.z_m).janssen.map(|j| (s.p_normal_pa / j.p_hf - 1.0).abs()))
        .reduce(f64::max)
}

/// A FEM case's own row: its element-steps per second, and its error against Janssen's filling
/// pressure for a filling, against Beverloo's rate for a discharge (the filling's error against
/// Janssen in the note), with a note on the mesh.
fn own_row(run: &Run, scene: &Scene, snap: &Snapshot, wall_s: f64, label: String) -> Row {
    let fem = snap.metrics.fem();
    let mesh_note = || {
        let stepping =
            if fem.is_some_and(|m| m.subcycle_levels > 0) { "subcycled" } else { "single steps at the end" };
        format!(
            "{} elements ({:.0} % of element-steps updated, {stepping})",
            fem.map_or(f64::NAN, |m| m.elements as f64),
            100.0 * fem.map_or(f64::NAN, |m| m.element_update_fraction)
        )
    };
    let work_per_s = fem.map(|m| m.element_steps_per_s);
    let (error, reference, note) = if run.until > 0.0 {
        let (err, rate, beverloo) = beverloo_fit(scene, snap, 0.2 * run.until, run.until);
        (
            err,
            BEVERLOO.into(),
            format!(
                "{}, {rate:.3} kg/s vs {beverloo:.3}; filling {:.1} % off Janssen",
                mesh_note(),
                100.0 * filling_error(scene, snap).unwrap_or(f64::NAN)
            ),
        )
    } else {
        (filling_error(scene, snap), "Janssen (filling, 25–75 % of the fill height)".into(), mesh_note())
    };
    Row { label, wall_s, steps: snap.steps, work_per_s, error, reference, note }
}

/// The reduced-stiffness ladder of a scene: the scene at s = 1 once, then a row per factor s
/// (`numerics.fem_stiffness_scale`) with the levels' filling and steady discharge pressures
/// against it, the speed-up, the rates and the flow channels in the note.
pub struct Ladder {
    /// The FEM run each factor makes, and the one at s = 1.
    pub run: Run,
    /// The stiffness factors, each in (0, 1).
    pub factors: &'static [f64],
}

impl Case for Ladder {
    fn run(&self) -> Option<&Run> {
        Some(&self.run)
    }

    fn name(&self) -> String {
        format!("{}{}", self.run.label(), self.factors.iter().map(|s| format!(" E×{s}")).collect::<String>())
    }

    fn rows(&self, _references: &[Reference], stop: &AtomicBool) -> Result<Vec<Row>, String> {
        let run = &self.run;
        let mut scene = run.scene()?;
        scene.numerics.fem_stiffness_scale = Some(1.0);
        let (stiff, stiff_wall) = run.simulate_at(&scene, run.resolution, stop)?;
        let b = RunFigures::of(&scene, &stiff);
        let rate = |f: &RunFigures| f.discharge_rate_kg_s.map_or("—".to_string(), |r| format!("{r:.3}"));
        let fcb =
            |f: &RunFigures| f.flow_channel.map_or("none".to_string(), |c| format!("{:.2} m", c.median_m));
        let base = run.label();
        let mut rows = Vec::new();
        for &s in self.factors {
            scene.numerics.fem_stiffness_scale = Some(s);
            let (soft, wall_s) = run.simulate_at(&scene, run.resolution, stop)?;
            let a = RunFigures::of(&scene, &soft);
            rows.push(Row {
                label: format!("{base} E×{s}"),
                wall_s,
                steps: soft.steps,
                work_per_s: soft.metrics.fem().map(|m| m.element_steps_per_s),
                error: level_difference(&a, &b),
                reference: "the same scene at E × 1 (filling and steady discharge pressure at the levels)".into(),
                note: format!(
                    "{:.2}× faster ({stiff_wall:.1} s at E × 1); rate {} vs {} kg/s; flow channel at the wall {} vs {}",
                    stiff_wall / wall_s.max(1e-9),
                    rate(&a),
                    rate(&b),
                    fcb(&a),
                    fcb(&b)
                ),
            });
        }
        Ok(rows)
    }
}
