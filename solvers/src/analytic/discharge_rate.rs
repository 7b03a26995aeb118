//! Discharge rate through a circular outlet: Beverloo (with the Rose–Tanaka hopper factor and
//! Brown's cone coefficient) and Oldal's arch model. SI units: kg/s, m, kg/m³.

use crate::scene::GRAVITY;

/// Beverloo discharge constant C, typical 0.55–0.65 (Nedderman et al. 1982).
pub const BEVERLOO_C: f64 = 0.58;
/// Beverloo empty-annulus constant k for near-spherical grains.
pub const BEVERLOO_K: f64 = 1.5;
/// Angle of the stagnant-zone boundary to the horizontal in a flat-bottomed bin, degrees
/// (the Rose–Tanaka φ_d; docs/theory.md §3.4, B2, uses 45°).
pub const STAGNANT_ANGLE_DEG: f64 = 45.0;
/// Oldal arch-shape factor δ. The paper's own values are not available; 0.614 makes Oldal's model
/// equal to Beverloo with C = 0.58 and k = 1 (docs/theory.md §3.3).
pub const OLDAL_DELTA: f64 = 0.614;

/// Beverloo et al. (1961): W = C ρ_b √g (D_0 − k d)^2.5, zero once D_0 ≤ k d.
pub fn beverloo(c: f64, rho_b: f64, d0: f64, k: f64, d: f64) -> f64 {
    let de = (d0 - k * d).max(0.0);
    c * rho_b * GRAVITY.sqrt() * de.powf(2.5)
}

/// Rose & Tanaka (1959): F = (tan θ tan φ_d)^(−0.35) for θ < 90° − φ_d, else 1 (degrees).
pub fn rose_tanaka(theta_deg: f64, phi_d_deg: f64) -> f64 {
    if theta_deg < 90.0 - phi_d_deg {
        (theta_deg.to_radians().tan() * phi_d_deg.to_radians().tan()).powf(-0.35)
    } else {
        1.0
    }
}

/// Brown (1961): cone coefficient W / (ρ_b √g D_e^2.5) = (π/4) [(1 − cos^1.5 θ) / (2 sin³ θ)]^0.5.
pub fn brown_coefficient(theta_deg: f64) -> f64 {
    let t = theta_deg.to_radians();
    std::f64::consts::FRAC_PI_4 * ((1.0 - t.cos().powf(1.5)) / (2.0 * t.sin().powi(3))).sqrt()
}

/// Oldal et al. (2012): W = (π √(2g) / 6) √δ ρ_b (d − d_p)^(5/2), zero once d ≤ d_p.
pub fn oldal(delta: f64, rho_b: f64, d: f64, d_p: f64) -> f64 {
    let de = (d - d_p).max(0.0);
    std::f64::consts::PI * (2.0 * GRAVITY).sqrt() / 6.0 * delta.sqrt() * rho_b * de.powf(2.5)
}
