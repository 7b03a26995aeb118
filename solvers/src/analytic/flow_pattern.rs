//! Mass flow or funnel flow, from the Jenike conical-hopper boundary.

/// Flow pattern of a silo during discharge.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FlowPattern {
    /// All the solid moves; no stagnant zones.
    Mass,
    /// A flow channel above the outlet with stagnant solid beside it.
    Funnel,
}

impl FlowPattern {
    /// Lower-case name for tables and JSON.
    pub fn name(self) -> &'static str {
        match self {
            FlowPattern::Mass => "mass",
            FlowPattern::Funnel => "funnel",
        }
    }
}

/// Leung et al. (2019) eq. (5)–(6), Jenike conical mass-flow boundary: the largest hopper half-angle
/// θ_c (degrees) for mass flow,
/// θ_c = 90° − ½ arccos[(1 − sin δ) / (2 sin δ)] − ½ [φ_w + arcsin(sin φ_w / sin δ)].
/// δ is the effective angle of internal friction, φ_w the wall friction angle (φ_w ≤ δ), degrees.
pub fn jenike_critical_half_angle(delta_deg: f64, phi_w_deg: f64) -> f64 {
    let d = delta_deg.to_radians();
    let w = phi_w_deg.to_radians();
    let a = ((1.0 - d.sin()) / (2.0 * d.sin())).clamp(-1.0, 1.0).acos();
    let b = w + (w.sin() / d.sin()).min(1.0).asin();
    90.0 - 0.5 * a.to_degrees() - 0.5 * b.to_degrees()
}

/// Flow pattern of a conical hopper of half-angle β (degrees); `None` for a flat bottom (funnel).
pub fn flow_pattern(half_angle_deg: Option<f64>, delta_deg: f64, phi_w_deg: f64) -> FlowPattern {
    match half_angle_deg {
        Some(beta) if beta < jenike_critical_half_angle(delta_deg, phi_w_deg) => FlowPattern::Mass,
        _ => FlowPattern::Funnel,
    }
}
