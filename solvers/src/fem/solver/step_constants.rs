//! The constants of one FEM step, read by the element update and the tied columns' block steps.

/// What a step needs of the options and the material, evaluated once per step.
pub(super) struct StepConstants {
    /// The bulk viscosity's linear and quadratic coefficients (`FemOptions::bulk_viscosity`).
    pub(super) bulk_viscosity: (f64, f64),
    /// Whether the bulk viscosity also acts in expansion (`FemOptions::bulk_viscosity_in_expansion`).
    pub(super) bulk_viscosity_in_expansion: bool,
    /// The P-wave modulus M, Pa.
    pub(super) m_mod: f64,
    /// 1 / the P-wave modulus, 1/Pa.
    pub(super) inv_m_mod: f64,
    /// The hourglass control's coefficient κ (`FemOptions::hourglass`).
    pub(super) kappa: f64,
    /// Whether the free-fall zone over an open outlet carries no stress.
    pub(super) free_fall_zone: bool,
    /// The hourglass energy's cap against the elastic energy while the outlet is open (∞ before).
    pub(super) hg_cap: f64,
    /// The stiffness damping ξ while the outlet is open (0 before).
    pub(super) xi_k: f64,
    /// The stable step's factor for the stiffness damping ξ, √(1 + ξ²) − ξ (1 without it).
    pub(super) damp_dt: f64,
    /// The bulk density, kg/m³.
    pub(super) rho_bulk: f64,
    /// 1 / the fine step, 1/s.
    pub(super) inv_fine_dt: f64,
}
