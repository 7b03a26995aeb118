//! EN 1991-4 vertical-wall loads beyond Janssen: slenderness classes, the modified Reimbert form for
//! squat and intermediate silos, discharge factors and patch loads.

use super::janssen::{asymptotic_pressure, characteristic_depth, janssen};

/// EN 1991-4 §5.1 slenderness class by h_c / d_c.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Slenderness {
    /// h_c / d_c ≥ 2.
    Slender,
    /// 1 < h_c / d_c < 2.
    Intermediate,
    /// 0.4 < h_c / d_c ≤ 1.
    Squat,
    /// h_c / d_c ≤ 0.4.
    Retaining,
}

impl Slenderness {
    /// EN 1991-4 §5.1: classify by the aspect ratio h_c / d_c.
    pub fn of(hc_over_dc: f64) -> Self {
        if hc_over_dc >= 2.0 {
            Slenderness::Slender
        } else if hc_over_dc > 1.0 {
            Slenderness::Intermediate
        } else if hc_over_dc > 0.4 {
            Slenderness::Squat
        } else {
            Slenderness::Retaining
        }
    }
    /// Lower-case name for tables and JSON.
    pub fn name(self) -> &'static str {
        match self {
            Slenderness::Slender => "slender",
            Slenderness::Intermediate => "intermediate",
            Slenderness::Squat => "squat",
            Slenderness::Retaining => "retaining",
        }
    }
}

/// Discharge factors C_h (normal) and C_w (friction) for centric discharge from the bottom.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DischargeFactors {
    /// Discharge factor C_h on the filling normal pressure, p_he = C_h p_hf (≥ 1).
    pub c_h: f64,
    /// Discharge factor C_w on the filling wall friction, p_we = C_w p_wf (≥ 1).
    pub c_w: f64,
}

/// EN 1991-4 §5.2.2 (slender, AAC 2/3: C_h = 1.15, C_w = 1.10) and §5.3.2 (intermediate:
/// C_h = 1 + 0.15 C_S, C_w = 1 + 0.10 C_S, C_S = h_c/d_c − 1; squat: 1.0).
pub fn discharge_factors(hc_over_dc: f64) -> DischargeFactors {
    match Slenderness::of(hc_over_dc) {
        Slenderness::Slender => DischargeFactors { c_h: 1.15, c_w: 1.10 },
        Slenderness::Intermediate => {
            let c_s = hc_over_dc - 1.0;
            DischargeFactors { c_h: 1.0 + 0.15 * c_s, c_w: 1.0 + 0.10 * c_s }
        }
        Slenderness::Squat | Slenderness::Retaining => DischargeFactors { c_h: 1.0, c_w: 1.0 },
    }
}

/// EN 1991-4 §5.3.1: depth h_o of the highest solid–wall contact below the equivalent surface of a
/// centrally filled circular silo, h_o = d_c tan φ_r / 6 (`r` here is d_c / 2: h_o = r tan φ_r / 3).
pub fn reimbert_h_o(d_c: f64, repose_deg: f64) -> f64 {
    d_c * repose_deg.to_radians().tan() / 6.0
}

/// Pressures of the EN 1991-4 §5.3.1 modified Reimbert form at one depth.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReimbertPressures {
    /// Wall normal pressure p_hf.
    pub p_hf: f64,
    /// Wall friction p_wf.
    pub p_wf: f64,
    /// Mean vertical stress p_vf.
    pub p_vf: f64,
    /// The exponent n of Y_R.
    pub n: f64,
    /// Y_R.
    pub y_r: f64,
    /// Equivalent depth z_V with p_vf = γ z_V.
    pub z_v: f64,
}

/// EN 1991-4 §5.3.1.1 modified Reimbert form for squat and intermediate silos, at depth z
/// below the equivalent surface; `h_o` from [`reimbert_h_o`], φ_r in degrees.
pub fn reimbert(
    a_over_u: f64,
    gamma: f64,
    k: f64,
    mu: f64,
    h_o: f64,
    repose_deg: f64,
    z: f64,
) -> ReimbertPressures {
    let z_o = characteristic_depth(a_over_u, k, mu);
    let p_ho = asymptotic_pressure(gamma, a_over_u, k, mu);
    // EN 1991-4 §5.3.1.1: n = −(1 + tan φ_r)(1 − h_o / z_o)
    let n = -(1.0 + repose_deg.to_radians().tan()) * (1.0 - h_o / z_o);
    let y_r = if z <= h_o { 0.0 } else { 1.0 - ((z - h_o) / (z_o - h_o) + 1.0).powf(n) };
    // EN 1991-4 §5.3.1.1: z_V = h_o − [z_o − h_o − (z + z_o − 2 h_o)^(n+1) / (z_o − h_o)^n] / (n + 1)
    let z_v = if z <= h_o {
        z.max(0.0)
    } else {
        h_o - (z_o - h_o - (z + z_o - 2.0 * h_o).powf(n + 1.0) / (z_o - h_o).powf(n)) / (n + 1.0)
    };
    let p_hf = p_ho * y_r;
    ReimbertPressures { p_hf, p_wf: mu * p_hf, p_vf: gamma * z_v, n, y_r, z_v }
}

/// Filling pressures on the vertical wall by the EN 1991-4 form for the slenderness class.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallFilling {
    /// Wall normal pressure p_hf (Pa in SI).
    pub p_hf: f64,
    /// Wall friction p_wf (Pa in SI).
    pub p_wf: f64,
    /// Mean vertical stress in the solid p_vf (Pa in SI).
    pub p_vf: f64,
}

/// EN 1991-4 §5.2.1 (slender: Janssen) or §5.3.1 (intermediate and squat: modified Reimbert).
#[allow(clippy::too_many_arguments)]
pub fn wall_filling(
    class: Slenderness,
    a_over_u: f64,
    gamma: f64,
    k: f64,
    mu: f64,
    d_c: f64,
    repose_deg: f64,
    z: f64,
) -> WallFilling {
    match class {
        Slenderness::Slender => {
            let j = janssen(a_over_u, gamma, k, mu, z);
            WallFilling { p_hf: j.p_hf, p_wf: j.p_wf, p_vf: j.p_vf }
        }
        _ => {
            let r = reimbert(a_over_u, gamma, k, mu, reimbert_h_o(d_c, repose_deg), repose_deg, z);
            WallFilling { p_hf: r.p_hf, p_wf: r.p_wf, p_vf: r.p_vf }
        }
    }
}

/// Patch load factors and magnitudes (EN 1991-4 §5.2.1.2, §5.2.2.2): a design action for
/// unsymmetrical loading, shown separately from the symmetrical pressures.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PatchLoads {
    /// Filling patch factor C_pf.
    pub c_pf: f64,
    /// Discharge patch factor C_pe.
    pub c_pe: f64,
    /// Zone height s, m.
    pub zone_height: f64,
    /// Filling patch pressure p_pf = C_pf p_hf.
    pub p_pf: f64,
    /// Discharge patch pressure p_pe = C_pe p_he.
    pub p_pe: f64,
    /// Total filling patch force F_pf = (π/2) s d_c p_pf (per unit of the pressure's force unit).
    pub f_pf: f64,
    /// Total discharge patch force F_pe.
    pub f_pe: f64,
}

/// EN 1991-4 §5.2.1.2 and §5.2.2.2 patch loads for a thin-walled circular silo; `e_over_dc` the
/// eccentricity as a fraction of d_c, `c_op` the Annex E patch factor, p_hf/p_he at the patch depth.
pub fn patch_loads(c_op: f64, hc_over_dc: f64, e_over_dc: f64, d_c: f64, p_hf: f64, p_he: f64) -> PatchLoads {
    let e = 2.0 * e_over_dc;
    let shape = 1.0 - (-1.5 * (hc_over_dc - 1.0)).exp();
    // EN 1991-4 §5.2.1.2: C_pf = 0.21 C_op (1 + 2E²)(1 − exp(−1.5 (h_c/d_c − 1))) ≥ 0
    let c_pf = (0.21 * c_op * (1.0 + 2.0 * e * e) * shape).max(0.0);
    // EN 1991-4 §5.2.2.2, and for h_c/d_c ≤ 1.2: C_pe = 0.272 C_op (h_c/d_c − 1 + E)
    let c_pe = if hc_over_dc <= 1.2 {
        (0.272 * c_op * (hc_over_dc - 1.0 + e)).max(0.0)
    } else {
        (0.42 * c_op * (1.0 + 2.0 * e * e) * shape).max(0.0)
    };
    // EN 1991-4 §5.2.1.2: s = π d_c / 16
    let s = std::f64::consts::PI * d_c / 16.0;
    let p_pf = c_pf * p_hf;
    let p_pe = c_pe * p_he;
    // EN 1991-4 §5.2.1.2: F_p = (π/2) s d_c p_p
    let force = |p: f64| std::f64::consts::FRAC_PI_2 * s * d_c * p;
    PatchLoads { c_pf, c_pe, zone_height: s, p_pf, p_pe, f_pf: force(p_pf), f_pe: force(p_pe) }
}
