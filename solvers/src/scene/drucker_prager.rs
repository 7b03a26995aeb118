//! Drucker–Prager ↔ Mohr–Coulomb matching (linear DP, F = q − p tan β − d, G = q − p tan ψ).
//!
//! Angles in degrees; `d` carries the unit of the cohesion c.

/// Linear Drucker–Prager parameters: friction angle β in the p–q plane (degrees) and cohesion d.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DruckerPrager {
    /// Friction angle β of the cone in the p–q plane, degrees.
    pub beta_deg: f64,
    /// Cohesion d of the cone, in the unit of the Mohr–Coulomb cohesion c (Pa in a scene).
    pub d: f64,
}

impl DruckerPrager {
    fn from_tan(tan_beta: f64, d: f64) -> Self {
        DruckerPrager { beta_deg: tan_beta.atan().to_degrees(), d }
    }
    /// tan β.
    pub fn tan_beta(&self) -> f64 {
        self.beta_deg.to_radians().tan()
    }
}

/// Which Mohr–Coulomb corners or state the DP cone is matched to.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Match {
    /// Triaxial compression (outer cone).
    Compression,
    /// Triaxial extension.
    Extension,
    /// Inscribed cone (= plane strain with associated flow).
    Inscribed,
    /// Abaqus plane-strain match with a DP dilation angle ψ (degrees).
    PlaneStrain {
        /// The dilation angle ψ, degrees.
        dilation_deg: f64,
    },
}

/// Mohr–Coulomb (φ, c) → Drucker–Prager (β, d) by the chosen match (docs/theory.md §4.1–4.2).
pub fn from_mohr_coulomb(phi_deg: f64, c: f64, m: Match) -> DruckerPrager {
    let s = phi_deg.to_radians().sin();
    let co = phi_deg.to_radians().cos();
    match m {
        // triaxial compression: tan β = 6 sin φ / (3 − sin φ), d = 6 c cos φ / (3 − sin φ)
        Match::Compression => DruckerPrager::from_tan(6.0 * s / (3.0 - s), 6.0 * c * co / (3.0 - s)),
        // triaxial extension: tan β = 6 sin φ / (3 + sin φ), d = 6 c cos φ / (3 + sin φ)
        Match::Extension => DruckerPrager::from_tan(6.0 * s / (3.0 + s), 6.0 * c * co / (3.0 + s)),
        // inscribed: tan β = 3 sin φ / √(3 + sin²φ), d = 3 c cos φ / √(3 + sin²φ)
        Match::Inscribed => {
            let r = (3.0 + s * s).sqrt();
            DruckerPrager::from_tan(3.0 * s / r, 3.0 * c * co / r)
        }
        // Abaqus plane strain with dilation: tan β = 9 sin φ / (√(3(9 − tan²ψ)) + sin φ tan ψ),
        // d = c cos φ (9 − tan β tan ψ) / √(3(9 − tan²ψ))
        Match::PlaneStrain { dilation_deg } => {
            let tp = dilation_deg.to_radians().tan();
            let root = (3.0 * (9.0 - tp * tp)).sqrt();
            let tb = 9.0 * s / (root + s * tp);
            DruckerPrager::from_tan(tb, c * co * (9.0 - tb * tp) / root)
        }
    }
}

/// Abaqus plane-strain match inverted: DP (β, d) with dilation ψ → MC (φ degrees, c), from
/// sin φ = tan β √(3(9 − tan²ψ)) / (9 − tan β tan ψ), c cos φ = d √(3(9 − tan²ψ)) / (9 − tan β tan ψ).
pub fn to_mohr_coulomb_plane_strain(dp: DruckerPrager, dilation_deg: f64) -> (f64, f64) {
    let tb = dp.tan_beta();
    let tp = dilation_deg.to_radians().tan();
    let root = (3.0 * (9.0 - tp * tp)).sqrt();
    let sin_phi = (tb * root / (9.0 - tb * tp)).clamp(-1.0, 1.0);
    let phi = sin_phi.asin();
    let c = dp.d * root / (9.0 - tb * tp) / phi.cos();
    (phi.to_degrees(), c)
}

/// Plane-strain Mohr–Coulomb dilation implied by the DP dilation angle ψ:
/// sin ψ_MC = √3 tan ψ / √(9 − tan²ψ). Degrees.
pub fn mc_dilation_from_dp(dilation_deg: f64) -> f64 {
    let tp = dilation_deg.to_radians().tan();
    (3f64.sqrt() * tp / (9.0 - tp * tp).sqrt()).asin().to_degrees()
}

/// Classical form f = α I₁ + √J₂ − k from the Abaqus form: α = tan β / (3√3), k = d / √3.
pub fn classical_alpha_k(dp: DruckerPrager) -> (f64, f64) {
    (dp.tan_beta() / (3.0 * 3f64.sqrt()), dp.d / 3f64.sqrt())
}
