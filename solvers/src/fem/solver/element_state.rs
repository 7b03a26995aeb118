//! `ElementState`: the FEM mesh's elements as the step and the remap carry them — whether active,
//! mass, stress and plastic strain, hourglass forces, the filling layer and its gravity ramp, and
//! the outlet's and the remap's flags and densities.

use super::{FLOOR, OUTLET};
use crate::fem::material::Stress;
use crate::fem::mesh::Mesh;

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

impl ElementState {
    /// The elements of `mesh`, filled in `layers` layers (≥ 1), none active yet: massless and
    /// stress-free, no layer's gravity on, each layer's ramp 1 s until it is placed. A bottom-row
    /// column's lower face is part of the outlet where its inner node (`role`, by node) is an
    /// outlet node, or its outer node is one and not on the floor.
    pub(super) fn new(mesh: &Mesh, role: &[u8], layers: usize) -> ElementState {
        let ne = mesh.n_elements();
        let outlet_face = (0..mesh.nr)
            .map(|i| {
                let a = role[mesh.node(i, 0)];
                let b = role[mesh.node(i + 1, 0)];
                (a & OUTLET != 0) || (b & OUTLET != 0 && b & FLOOR == 0)
            })
            .collect();
        ElementState {
            active: vec![false; ne],
            layer: (0..ne).map(|e| mesh.layer_of_row(e / mesh.nr)).collect(),
            emass: vec![0.0; ne],
            stress: vec![[0.0; 4]; ne],
            eps_p: vec![0.0; ne],
            hg: vec![[0.0; 2]; ne],
            gravity_scale: vec![0.0; layers],
            layer_start: vec![0.0; layers],
            layer_ramp: vec![1.0; layers],
            outlet_face,
            free_fall: vec![false; ne],
            cell_density: vec![0.0; ne],
        }
    }
}
