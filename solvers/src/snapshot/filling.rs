//! What a rung's filling (or discharge) produced at the wall and inside: the lateral pressure
//! ratio and the mobilised wall friction (computed by `probes::filling_state`).

use serde::Serialize;

/// One band of the filling state.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FillingBand {
    /// Band centre, m.
    pub z_m: f64,
    /// Section mean vertical stress σ̄_v, Pa.
    pub sigma_v_pa: f64,
    /// Wall normal pressure p_h, Pa.
    pub p_normal_pa: f64,
    /// Wall friction traction p_w, Pa.
    pub p_shear_pa: f64,
}

/// What a rung's filling produced: K = p_h / σ̄_v and μ = p_w / p_h on the cylinder, and the bands
/// they come from.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FillingState {
    /// Lateral pressure ratio Σ p_h / Σ σ̄_v over the cylinder's bands between a quarter and three
    /// quarters of its fill (away from the floor's corner and the free surface; the bands the
    /// bench's Janssen check uses).
    pub lateral_ratio: f64,
    /// Mobilised wall friction Σ p_w / Σ p_h over the same bands.
    pub wall_friction: f64,
    /// Every band below the free surface: z, σ̄_v, p_h, p_w.
    pub bands: Vec<FillingBand>,
}
