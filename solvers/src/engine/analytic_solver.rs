//! `AnalyticSolver`: the analytic rung as a `Solver`, so the engine always has something to run.
//! It is done at once: its wall profile is the EN 1991-4 filling curve (the discharge curve as the
//! time-averaged discharge profile), its flow channel the kinematic one.

use std::time::Duration;

use crate::analytic::AnalyticModel;
use crate::scene::Scene;
use crate::snapshot::{
    AnalyticMetrics, EndReason, Rung, RungMetrics, Snapshot, Stage, WallProfile, WallSample,
};
use crate::snapshot::{WarningKind, Warnings};
use crate::solver::Solver;

/// Number of heights of the analytic wall profiles.
const PROFILE_POINTS: usize = 121;

/// The analytic rung wrapped as a finished simulation.
pub struct AnalyticSolver {
    snapshot: Snapshot,
}

impl AnalyticSolver {
    /// The analytic rung of `scene`, finished at once: its snapshot holds the EN 1991-4 wall
    /// profiles, the kinematic flow channel and Beverloo's rate.
    pub fn new(scene: &Scene) -> Self {
        let model = AnalyticModel::new(scene);
        let heights = model.grid_heights(PROFILE_POINTS);
        let profile = |f: &dyn Fn(&crate::analytic::WallPoint) -> (f64, f64)| WallProfile {
            samples: heights
                .iter()
                .map(|&z| {
                    let (n, t) = f(&model.at(z));
                    WallSample { z_m: z, p_normal_pa: n, p_shear_pa: t, slip_m_s: f64::NAN }
                })
                .collect(),
        };
        let filling = profile(&|p| (p.en_fill, p.en_fill_friction));
        let discharge = profile(&|p| (p.kinematic_discharge, p.en_discharge_friction));
        let g = &scene.geometry;
        let volume = scene.geometry.solid_volume();
        let mut s = Snapshot::empty(Rung::Analytic, &scene.name);
        s.stage = Stage::Done;
        s.end = Some(EndReason::ClosedForm);
        s.mass_total_kg = volume * scene.bulk.density();
        s.wall_now = filling.clone();
        s.wall_filling = Some(filling);
        s.wall_discharge_avg = Some(discharge);
        s.flow_channel = model.flow_channel();
        s.fcb_wall_z_m = model.effective_transition_z();
        // Beverloo's steady rate until the silo is empty.
        let t_empty = if model.beverloo_kg_s > 0.0 { s.mass_total_kg / model.beverloo_kg_s } else { 0.0 };
        s.discharge_series = (0..=20)
            .map(|i| {
                let t = t_empty * i as f64 / 20.0;
                (t, model.beverloo_kg_s * t)
            })
            .collect();
        s.warnings = Warnings::notes(model.warnings.clone(), WarningKind::ClosedFormRange);
        s.metrics = RungMetrics::Analytic(AnalyticMetrics {
            beverloo_kg_s: model.beverloo_kg_s,
            surface_z_m: g.surface_z(),
        });
        AnalyticSolver { snapshot: s }
    }
}

impl Solver for AnalyticSolver {
    fn advance(&mut self, _budget: Duration) {}
    fn snapshot(&self) -> Snapshot {
        self.snapshot.clone()
    }
    fn finished(&self) -> bool {
        true
    }
}
