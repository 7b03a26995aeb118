//! Hopper wall pressures, EN 1991-4 §6: steep/shallow test, filling (F_f) and discharge (F_e)
//! pressure ratios, and the mean vertical stress p_v(x) along the hopper.
//!
//! `x` is the height above the (virtual) cone apex, `h_h` the apex-to-transition height.

/// Steep or shallow hopper in the EN 1991-4 (6.1) sense (a pressure classification, not a flow
/// pattern).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HopperClass {
    /// tan β < (1 − K) / (2 μ_h): the wall friction is fully mobilised.
    Steep,
    /// Otherwise: the wall friction is only partly mobilised (μ_heff).
    Shallow,
}

impl HopperClass {
    /// EN 1991-4 (6.1): steep if tan β < (1 − K) / (2 μ_h); β the apex half-angle in degrees.
    pub fn of(beta_deg: f64, k: f64, mu_h: f64) -> Self {
        if beta_deg.to_radians().tan() < (1.0 - k) / (2.0 * mu_h) {
            HopperClass::Steep
        } else {
            HopperClass::Shallow
        }
    }
    /// Lower-case name for tables and JSON.
    pub fn name(self) -> &'static str {
        match self {
            HopperClass::Steep => "steep",
            HopperClass::Shallow => "shallow",
        }
    }
}

/// EN 1991-4 §6.3.2 bottom-friction parameter b = 0.2.
pub const B_FILLING: f64 = 0.2;
/// EN 1991-4 §6.1 S = 2 for a conical hopper.
pub const S_CONICAL: f64 = 2.0;

/// The pressure ratio F and exponent n of one hopper load case.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HopperState {
    /// Ratio of wall normal pressure to mean vertical stress (F_f or F_e).
    pub f: f64,
    /// Exponent n of the p_v(x) solution.
    pub n: f64,
    /// Effective wall friction used (μ_h for steep, μ_heff for shallow).
    pub mu: f64,
    /// ε for discharge (degrees), NaN for filling.
    pub epsilon_deg: f64,
}

/// EN 1991-4 §6.3.2 (steep) / §6.4 (shallow) filling: F_f = 1 − b / (1 + tan β / μ), n = S (1 − b) μ cot β,
/// with μ = μ_h (steep) or μ_heff = (1 − K) / (2 tan β) (shallow).
pub fn filling(beta_deg: f64, k: f64, mu_h: f64) -> HopperState {
    let tb = beta_deg.to_radians().tan();
    let mu = match HopperClass::of(beta_deg, k, mu_h) {
        HopperClass::Steep => mu_h,
        HopperClass::Shallow => (1.0 - k) / (2.0 * tb),
    };
    let f = 1.0 - B_FILLING / (1.0 + tb / mu);
    let n = S_CONICAL * (1.0 - B_FILLING) * mu / tb;
    HopperState { f, n, mu, epsilon_deg: f64::NAN }
}

/// EN 1991-4 §6.3.3 steep-hopper discharge: ε = φ_wh + arcsin(sin φ_wh / sin φ_i),
/// F_e = (1 + sin φ_i cos ε) / (1 − sin φ_i cos(2β + ε)), n = S (F_e μ_h cot β + F_e) − 2.
/// A shallow hopper takes the filling state (EN 1991-4 §6.4.3). Angles in degrees; φ_wh ≤ φ_i.
pub fn discharge(beta_deg: f64, k: f64, mu_h: f64, phi_i_deg: f64) -> HopperState {
    if HopperClass::of(beta_deg, k, mu_h) == HopperClass::Shallow {
        return filling(beta_deg, k, mu_h);
    }
    let beta = beta_deg.to_radians();
    let phi_i = phi_i_deg.to_radians();
    let phi_wh = mu_h.atan();
    let eps = phi_wh + (phi_wh.sin() / phi_i.sin()).min(1.0).asin();
    let f = (1.0 + phi_i.sin() * eps.cos()) / (1.0 - phi_i.sin() * (2.0 * beta + eps).cos());
    let n = S_CONICAL * (f * mu_h / beta.tan() + f) - 2.0;
    HopperState { f, n, mu: mu_h, epsilon_deg: eps.to_degrees() }
}

/// EN 1991-4 §6.3.2 (6.x): mean vertical stress at height x above the apex,
/// p_v = γ h_h / (n − 1) [(x/h_h) − (x/h_h)^n] + p_vft (x/h_h)^n, with the n → 1 limit
/// p_v = γ x ln(h_h / x) + p_vft (x / h_h).
pub fn vertical_stress(gamma: f64, h_h: f64, n: f64, p_vft: f64, x: f64) -> f64 {
    let xi = (x / h_h).clamp(0.0, 1.0);
    if xi <= 0.0 {
        return 0.0;
    }
    if (n - 1.0).abs() < 1e-6 {
        gamma * x * (h_h / x).ln() + p_vft * xi
    } else {
        gamma * h_h / (n - 1.0) * (xi - xi.powf(n)) + p_vft * xi.powf(n)
    }
}

/// Hopper wall pressures at one height.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HopperPressures {
    /// Mean vertical stress p_v.
    pub p_v: f64,
    /// Wall normal pressure p_n = F p_v.
    pub p_n: f64,
    /// Wall friction p_t = μ F p_v.
    pub p_t: f64,
}

/// EN 1991-4 §6.3: p_n = F p_v and p_t = μ F p_v for a load case `state` at height x above the apex.
pub fn pressures(state: &HopperState, gamma: f64, h_h: f64, p_vft: f64, x: f64) -> HopperPressures {
    let p_v = vertical_stress(gamma, h_h, state.n, p_vft, x);
    HopperPressures { p_v, p_n: state.f * p_v, p_t: state.mu * state.f * p_v }
}
