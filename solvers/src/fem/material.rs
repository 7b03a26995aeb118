//! Elastic–perfectly plastic Drucker–Prager with non-associated flow, a small cohesion and a
//! tension cut-off (Abaqus linear DP convention: p = −tr σ/3 compression positive,
//! q = √(3/2 s:s), yield F = q − p tan β − d, potential G = q − p tan ψ).
//!
//! Stresses are axisymmetric `[σ_rr, σ_zz, σ_θθ, σ_rz]` in Pa, tension positive.

use crate::scene::BulkMaterial;
use crate::scene::drucker_prager::{Match, from_mohr_coulomb};

/// Axisymmetric stress `[σ_rr, σ_zz, σ_θθ, σ_rz]`, Pa, tension positive.
pub type Stress = [f64; 4];

/// Elastic constants and the Drucker–Prager cone of one bulk solid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DruckerPragerMaterial {
    /// Bulk modulus K, Pa.
    pub bulk: f64,
    /// Shear modulus G, Pa.
    pub shear: f64,
    /// tan β of the yield cone in the p–q plane.
    pub tan_beta: f64,
    /// tan ψ of the plastic potential (dilation).
    pub tan_psi: f64,
    /// DP cohesion d, Pa.
    pub d: f64,
    /// Tension cut-off: the mean stress never falls below −p_t, Pa (p_t ≥ 0).
    pub tension_cutoff: f64,
    /// Dilation cut-off: ψ acts until the equivalent plastic strain reaches this value, then the
    /// flow is isochoric (critical state; FLAC's dilation cut-off), for a strongly dilatant bulk
    /// whose confined flow would raise the pressure without bound (default: ∞, off — the presets'
    /// ψ of 2–3° does not need it).
    pub dilation_cutoff_strain: f64,
}

/// What the return mapping did to a trial stress.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Return {
    /// The trial stress was inside the cone: no plastic flow.
    Elastic,
    /// Returned to the cone along the non-associated flow direction.
    Cone,
    /// Returned to the apex (q = 0) or onto the tension cut-off.
    Apex,
}

impl DruckerPragerMaterial {
    /// From the scene's Mohr–Coulomb values through the analytic rung's Abaqus plane-strain match
    /// with dilation (docs/theory.md §4.2, as the corn-silo paper of §5(b) did); the DP dilation
    /// angle is the scene's ψ.
    /// The tension cut-off is half the apex tension d / tan β.
    pub fn from_bulk(b: &BulkMaterial) -> Self {
        let e = b.youngs_modulus_pa;
        let nu = b.poisson_ratio;
        let dp = from_mohr_coulomb(
            b.friction_angle_deg,
            b.cohesion_pa,
            Match::PlaneStrain { dilation_deg: b.dilation_angle_deg },
        );
        let tan_beta = dp.tan_beta();
        Self::new(e, nu, tan_beta, b.dilation_angle_deg.to_radians().tan(), dp.d)
    }

    /// From E (Pa), ν, tan β, tan ψ and d (Pa).
    pub fn new(e: f64, nu: f64, tan_beta: f64, tan_psi: f64, d: f64) -> Self {
        let tension_cutoff = if tan_beta > 0.0 { 0.5 * d.max(0.0) / tan_beta } else { 0.0 };
        DruckerPragerMaterial {
            bulk: e / (3.0 * (1.0 - 2.0 * nu)),
            shear: e / (2.0 * (1.0 + nu)),
            tan_beta,
            tan_psi: tan_psi.min(tan_beta),
            d: d.max(0.0),
            tension_cutoff,
            dilation_cutoff_strain: f64::INFINITY,
        }
    }

    /// P-wave (constrained) modulus K + 4G/3, Pa.
    pub fn p_wave_modulus(&self) -> f64 {
        self.bulk + 4.0 / 3.0 * self.shear
    }

    /// Yield function F = q − p tan β − d, Pa.
    pub fn yield_value(&self, s: &Stress) -> f64 {
        let (p, q) = p_q(s);
        q - p * self.tan_beta - self.d
    }

    /// Elastic energy density p²/(2K) + q²/(6G), J/m³.
    pub fn elastic_energy_density(&self, s: &Stress) -> f64 {
        // q² = 3 J₂: no square root
        let p = -(s[0] + s[1] + s[2]) * (1.0 / 3.0);
        let (d0, d1, d2) = (s[0] + p, s[1] + p, s[2] + p);
        let j2 = 0.5 * (d0 * d0 + d1 * d1 + d2 * d2) + s[3] * s[3];
        p * p / (2.0 * self.bulk) + j2 / (2.0 * self.shear)
    }

    /// Elastic trial increment with strain increment `de = [Δε_rr, Δε_zz, Δε_θθ, Δε_rz]`
    /// (tensor shear), then the return mapping. Returns the plastic multiplier Δλ
    /// (equivalent plastic strain increment) and what happened.
    pub fn update(&self, s: &mut Stress, de: &[f64; 4]) -> (f64, Return) {
        self.update_at(s, de, 0.0)
    }

    /// As `update`, for material that has already accumulated the equivalent plastic strain
    /// `eps_p` (dilation switched off beyond the cut-off).
    #[inline]
    pub fn update_at(&self, s: &mut Stress, de: &[f64; 4], eps_p: f64) -> (f64, Return) {
        let lambda = self.bulk - 2.0 / 3.0 * self.shear;
        let tr = de[0] + de[1] + de[2];
        let g2 = 2.0 * self.shear;
        s[0] += lambda * tr + g2 * de[0];
        s[1] += lambda * tr + g2 * de[1];
        s[2] += lambda * tr + g2 * de[2];
        s[3] += g2 * de[3];
        if eps_p >= self.dilation_cutoff_strain && self.tan_psi != 0.0 {
            let m = DruckerPragerMaterial { tan_psi: 0.0, ..*self };
            return m.return_map(s);
        }
        self.return_map(s)
    }

    /// Returns a trial stress to the admissible set (docs/numerics.md §1.2; closest point in the
    /// non-associated metric: Δλ = F / (3G + K tan β tan ψ), q = q_tr − 3G Δλ, p = p_tr + K tan ψ Δλ;
    /// the apex q = 0, p = −d/tan β when q would turn negative; then the tension cut-off p ≥ −p_t).
    #[inline]
    pub fn return_map(&self, s: &mut Stress) -> (f64, Return) {
        let (p_tr, q_tr) = p_q(s);
        let f_tr = q_tr - p_tr * self.tan_beta - self.d;
        let mut p = p_tr;
        let mut q = q_tr;
        let mut dl = 0.0;
        let mut kind = Return::Elastic;
        if f_tr > 0.0 {
            dl = f_tr / (3.0 * self.shear + self.bulk * self.tan_beta * self.tan_psi);
            q = q_tr - 3.0 * self.shear * dl;
            p = p_tr + self.bulk * self.tan_psi * dl;
            kind = Return::Cone;
            if q < 0.0 {
                // Apex return: the deviatoric part vanishes, the mean stress sits at the apex.
                q = 0.0;
                p = if self.tan_beta > 0.0 { -self.d / self.tan_beta } else { p_tr };
                dl = q_tr / (3.0 * self.shear);
                kind = Return::Apex;
            }
        }
        if p < -self.tension_cutoff {
            // Tension cut-off: p = −p_t, q limited to the cone at that mean stress.
            p = -self.tension_cutoff;
            let q_max = (p * self.tan_beta + self.d).max(0.0);
            if q > q_max {
                dl += (q - q_max) / (3.0 * self.shear);
                q = q_max;
            }
            kind = Return::Apex;
        }
        if kind != Return::Elastic {
            let scale = if q_tr > 0.0 { q / q_tr } else { 0.0 };
            let m = -p_tr;
            let dev = [s[0] - m, s[1] - m, s[2] - m, s[3]];
            s[0] = -p + scale * dev[0];
            s[1] = -p + scale * dev[1];
            s[2] = -p + scale * dev[2];
            s[3] = scale * dev[3];
        }
        (dl, kind)
    }
}

/// Mean pressure p = −tr σ/3 (compression positive) and Mises stress q = √(3 J₂), Pa.
#[inline]
pub fn p_q(s: &Stress) -> (f64, f64) {
    let p = -(s[0] + s[1] + s[2]) * (1.0 / 3.0);
    let d0 = s[0] + p;
    let d1 = s[1] + p;
    let d2 = s[2] + p;
    let j2 = 0.5 * (d0 * d0 + d1 * d1 + d2 * d2) + s[3] * s[3];
    (p, (3.0 * j2).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sand() -> DruckerPragerMaterial {
        // Wang et al. sand: E 2 MPa, ν 0.3, β ≈ 44.7°, ψ 3°, d ≈ 1.4 Pa.
        DruckerPragerMaterial::new(2.0e6, 0.3, 44.7f64.to_radians().tan(), 3f64.to_radians().tan(), 1.4)
    }

    #[test]
    fn a_shear_trial_returns_onto_the_cone_with_the_dilation_of_the_potential() {
        let m = sand();
        let mut s = [-10e3, -10e3, -10e3, 0.0];
        let (dl, kind) = m.update(&mut s, &[0.0, 0.0, 0.0, 0.02]);
        assert_eq!(kind, Return::Cone);
        assert!(m.yield_value(&s).abs() < 1e-6 * 10e3, "F = {}", m.yield_value(&s));
        let (p, _) = p_q(&s);
        // p = p_tr + K tan ψ Δλ
        assert!((p - (10e3 + m.bulk * m.tan_psi * dl)).abs() < 1e-6 * 10e3);
        // the deviatoric direction is kept: pure shear stays pure shear
        assert!((s[0] - s[1]).abs() < 1e-9 && s[3] > 0.0);
    }

    #[test]
    fn a_tensile_trial_returns_to_the_apex_and_the_cut_off() {
        let m = sand();
        let mut s = [0.0; 4];
        let (_, kind) = m.update(&mut s, &[0.01, 0.003, 0.001, 0.002]);
        assert_eq!(kind, Return::Apex);
        let (p, q) = p_q(&s);
        assert!(p >= -m.tension_cutoff - 1e-12);
        assert!(m.yield_value(&s) <= 1e-9, "F = {} p = {p} q = {q}", m.yield_value(&s));
    }

    /// Past the dilation cut-off the return keeps the mean stress (isochoric flow).
    #[test]
    fn past_the_dilation_cut_off_plastic_flow_keeps_the_pressure() {
        let m = DruckerPragerMaterial { dilation_cutoff_strain: 0.1, ..sand() };
        let mut s = [-10e3, -10e3, -10e3, 0.0];
        m.update_at(&mut s, &[0.0, 0.0, 0.0, 0.02], 1.0);
        let (p, _) = p_q(&s);
        assert!((p - 10e3).abs() < 1e-6);
        assert!(m.yield_value(&s).abs() < 1e-6 * 10e3);
    }

    #[test]
    fn an_elastic_trial_is_left_alone() {
        let m = sand();
        let mut s = [-5e3, -10e3, -5e3, 0.0];
        let before = s;
        let (dl, kind) = m.update(&mut s, &[0.0; 4]);
        assert_eq!((dl, kind), (0.0, Return::Elastic));
        assert_eq!(s, before);
    }
}
