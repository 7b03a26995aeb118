//! `ElementState`: the FEM mesh's elements as the step and the remap carry them — whether active,
//! mass, stress and plastic strain, hourglass forces, the filling layer and its gravity ramp, and
//! the outlet's and the remap's flags and densities.

use super::*;

/// The elements, by element index (the filling layers by layer); masses in kg/rad, stresses in Pa
/// (tension positive), times in s.
pub(super) struct ElementState {
    /// Whether the element holds solid yet (its layer has been placed).
    pub(super) active: Vec<bool>,
    /// The filling layer it belongs to.
    pub(super) layer: Vec<usize>,
    /// Mass.
    pub(super) emass: Vec<f64>,
    /// Stress (σ_rr, σ_zz, σ_θθ, σ_rz) and equivalent plastic strain.
    pub(super) stress: Vec<Stress>,
    pub(super) eps_p: Vec<f64>,
    /// Hourglass resisting forces (Flanagan–Belytschko), N/rad.
    pub(super) hg: Vec<[f64; 2]>,
    /// Per filling layer: the share of gravity it carries now (0–1), when it was placed, and the
    /// time its gravity ramps over.
    pub(super) gravity_scale: Vec<f64>,
    pub(super) layer_start: Vec<f64>,
    pub(super) layer_ramp: Vec<f64>,
    /// Per bottom-row column: whether its lower face is part of the outlet.
    pub(super) outlet_face: Vec<bool>,
    /// Elements inside the free-fall arch over the outlet (set when the outlet opens).
    pub(super) free_fall: Vec<bool>,
    /// Each element's density after the last ALE remap that moved it (at the outlet's opening
    /// before the first), kg/m³: the fill of the Eulerian part's cells, the same for any
    /// subcycling level.
    pub(super) cell_density: Vec<f64>,
}
