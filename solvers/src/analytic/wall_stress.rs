//! Membrane stresses in a thin cylindrical wall from the solid's wall loads.

/// Membrane stresses in the wall at one height, Pa (tension positive for hoop, compression positive
/// for axial).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MembraneStress {
    /// Circumferential (hoop) stress σ_θ = p_h r / t.
    pub hoop: f64,
    /// Axial compressive stress σ_z = n_z / t.
    pub axial: f64,
}

/// Thin-shell membrane theory: σ_θ = p_h r / t (hoop), σ_z = n_z / t (axial, from the accumulated
/// wall friction n_z per unit perimeter).
pub fn membrane(p_h: f64, n_z: f64, radius: f64, thickness: f64) -> MembraneStress {
    MembraneStress { hoop: p_h * radius / thickness, axial: n_z / thickness }
}
