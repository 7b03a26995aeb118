//! `Curves`: the analytic curves of one scene, in the units drawn on screen (kPa, m, kg, s).
//!
//! Microseconds to compute, so the UI recomputes them at once whenever a parameter changes, without
//! waiting for the engine.

use siloscope_solvers::analytic::AnalyticModel;
use siloscope_solvers::analytic::flow_pattern::FlowPattern;
use siloscope_solvers::analytic::load_cases::load_cases;
use siloscope_solvers::scene::Scene;

/// Number of heights of each pressure curve.
const POINTS: usize = 81;

/// The analytic curves of a scene. Pressure curves are (p kPa, z m) pairs ordered by height.
#[derive(Debug, Clone, PartialEq)]
pub struct Curves {
    /// Janssen filling p_hf on the cylinder wall.
    pub janssen: Vec<(f64, f64)>,
    /// EN 1991-4 filling normal pressure (p_hf, p_nf in the hopper).
    pub en_fill: Vec<(f64, f64)>,
    /// EN 1991-4 discharge normal pressure (p_he, p_ne).
    pub en_discharge: Vec<(f64, f64)>,
    /// EN 1991-4's characteristic envelope of the normal pressure over its load cases, for a
    /// scene that names a stored solid (`analytic::load_cases`); empty otherwise.
    pub en_envelope: Vec<(f64, f64)>,
    /// Insert-aware discharge pressure from the kinematic flow-channel model.
    pub kinematic: Vec<(f64, f64)>,
    /// Analytic flow channel boundary, (r, z) m, bottom to top.
    pub flow_channel: Vec<[f64; 2]>,
    /// Where the flow channel meets the wall (effective transition), m.
    pub effective_transition_z: Option<f64>,
    pub flow_pattern: FlowPattern,
    pub beverloo_kg_s: f64,
    /// Mass of solid when full, kg.
    pub mass_total_kg: f64,
    /// Time to empty at the Beverloo rate, s.
    pub t_empty_s: f64,
    /// Largest pressure of any curve, kPa.
    pub p_max_kpa: f64,
}

impl Curves {
    pub fn of(scene: &Scene) -> Curves {
        let model = AnalyticModel::new(scene);
        let heights = model.grid_heights(POINTS);
        let points: Vec<_> = heights.iter().map(|&z| model.at(z)).collect();
        let kpa = 1e-3;
        let janssen = points.iter().filter_map(|p| p.janssen.map(|j| (j.p_hf * kpa, p.z))).collect();
        let en_fill: Vec<_> = points.iter().map(|p| (p.en_fill * kpa, p.z)).collect();
        let en_discharge: Vec<_> = points.iter().map(|p| (p.en_discharge * kpa, p.z)).collect();
        let kinematic: Vec<_> = points.iter().map(|p| (p.kinematic_discharge * kpa, p.z)).collect();
        let en_envelope: Vec<_> = load_cases(scene, &heights)
            .map(|lc| lc.normal_pressure_envelope().into_iter().map(|(z, p)| (p * kpa, z)).collect())
            .unwrap_or_default();
        let p_max_kpa = en_fill
            .iter()
            .chain(&en_discharge)
            .chain(&kinematic)
            .chain(&en_envelope)
            .map(|p| p.0)
            .filter(|p| p.is_finite())
            .fold(0.0, f64::max);
        let mass_total_kg = scene.geometry.solid_volume() * scene.bulk.density();
        let t_empty_s = if model.beverloo_kg_s > 0.0 { mass_total_kg / model.beverloo_kg_s } else { 0.0 };
        Curves {
            janssen,
            en_fill,
            en_discharge,
            en_envelope,
            kinematic,
            flow_channel: model.flow_channel(),
            effective_transition_z: model.effective_transition_z(),
            flow_pattern: model.flow_pattern,
            beverloo_kg_s: model.beverloo_kg_s,
            mass_total_kg,
            t_empty_s,
            p_max_kpa,
        }
    }
}
