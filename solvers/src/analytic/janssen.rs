//! Janssen pressures in a vertical-walled circular silo, in the notation of EN 1991-4 §5.2.1.1.
//!
//! Units are whatever the caller uses consistently (SI inside siloscope: m, N/m³, Pa).

/// Janssen pressures at one depth below the equivalent surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JanssenPressures {
    /// Wall normal (horizontal) pressure p_hf.
    pub p_hf: f64,
    /// Wall frictional traction p_wf.
    pub p_wf: f64,
    /// Mean vertical stress in the solid p_vf.
    pub p_vf: f64,
    /// Axial wall force per unit perimeter n_zSk (force / length).
    pub n_zsk: f64,
}

/// EN 1991-4 (5.5): Janssen characteristic depth z_o = A / (K μ U).
pub fn characteristic_depth(a_over_u: f64, k: f64, mu: f64) -> f64 {
    a_over_u / (k * mu)
}

/// EN 1991-4 (5.4): asymptotic horizontal pressure p_ho = γ K z_o.
pub fn asymptotic_pressure(gamma: f64, a_over_u: f64, k: f64, mu: f64) -> f64 {
    gamma * k * characteristic_depth(a_over_u, k, mu)
}

/// EN 1991-4 (5.1)–(5.7): Janssen pressures at depth z below the equivalent surface.
pub fn janssen(a_over_u: f64, gamma: f64, k: f64, mu: f64, z: f64) -> JanssenPressures {
    let z = z.max(0.0);
    let z_o = characteristic_depth(a_over_u, k, mu);
    let p_ho = gamma * k * z_o;
    // EN 1991-4 (5.6): Y_J = 1 − exp(−z / z_o)
    let y_j = 1.0 - (-z / z_o).exp();
    JanssenPressures {
        p_hf: p_ho * y_j,
        p_wf: mu * p_ho * y_j,
        p_vf: p_ho / k * y_j,
        // EN 1991-4 (5.7): n_zSk = μ p_ho [z − z_o Y_J]
        n_zsk: mu * p_ho * (z - z_o * y_j),
    }
}

pub use crate::scene::k_from_friction;

/// A/U of a circular cross-section of diameter d: d / 4.
pub fn area_over_perimeter_circle(diameter: f64) -> f64 {
    diameter / 4.0
}
