//! STAND-IN for the lead's `AnalyticModel::flow_channel`, `effective_transition_z` and
//! `WallPoint::kinematic_discharge` (coming on main). Same signatures as free functions; delete this
//! file once main is merged and call the model's methods instead.

use crate::analytic::AnalyticModel;
use crate::analytic::discharge_rate::STAGNANT_ANGLE_DEG;
use crate::analytic::flow_pattern::FlowPattern;

/// (r, z) polyline of the flow channel boundary, bottom to top, m.
pub fn flow_channel(model: &AnalyticModel) -> Vec<[f64; 2]> {
    let g = &model.scene.geometry;
    let r_o = 0.5 * g.outlet_diameter();
    let top = g.surface_z();
    if model.flow_pattern == FlowPattern::Mass && g.insert.is_none() {
        let mut pts = vec![[r_o, 0.0]];
        pts.push([g.wall_radius_at(g.transition_z()), g.transition_z()]);
        pts.push([g.radius_m, top]);
        return pts;
    }
    let slope = (90.0 - STAGNANT_ANGLE_DEG).to_radians().tan(); // dz/dr of the channel edge
    let mut pts = vec![[r_o, 0.0]];
    let (mut r, mut z) = (r_o, 0.0);
    if let Some(ins) = &g.insert {
        let ri = 0.5 * ins.diameter_m;
        if ri > r_o {
            // The channel is pushed out to the insert's rim.
            r = ri * 1.02;
            z = ins.height_m.max(z);
            pts.push([r, z]);
        }
    }
    loop {
        let r_next = r + 0.01 * g.radius_m;
        let z_next = z + 0.01 * g.radius_m * slope;
        if z_next >= top {
            pts.push([r + (top - z) / slope, top]);
            break;
        }
        if r_next >= g.wall_radius_at(z_next) {
            pts.push([g.wall_radius_at(z_next), z_next]);
            pts.push([g.radius_m, top]);
            break;
        }
        r = r_next;
        z = z_next;
    }
    pts.dedup();
    pts
}

/// Height where the flow channel boundary meets the wall, m.
pub fn effective_transition_z(model: &AnalyticModel) -> Option<f64> {
    let g = &model.scene.geometry;
    let pts = flow_channel(model);
    pts.iter().find(|p| p[0] >= g.wall_radius_at(p[1]) - 1e-9 && p[1] > 0.0).map(|p| p[1])
}

/// Insert-aware discharge normal pressure at height z, Pa.
pub fn kinematic_discharge(model: &AnalyticModel, z: f64) -> f64 {
    let p = model.at(z);
    match effective_transition_z(model) {
        Some(zt) if (z - zt).abs() < 0.05 * model.scene.geometry.surface_z() => 1.3 * p.en_discharge,
        _ => p.en_discharge,
    }
}
