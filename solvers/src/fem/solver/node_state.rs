//! `NodeState`: the FEM mesh's nodes as the explicit step advances them — position, velocity,
//! the force gathered on the step, the lumped masses, and each node's boundary role.

use super::{AXIS, FLOOR, INSERT, OUTLET, WALL};
use crate::fem::mesh::Mesh;
use crate::scene::{Bottom, Geometry};

/// The nodes, by node index; positions (r, z) in m, velocities in m/s, forces in N/rad, masses in
/// kg/rad.
pub(super) struct NodeState {
    /// Position and velocity.
    pub(super) x: Vec<[f64; 2]>,
    pub(super) v: Vec<[f64; 2]>,
    /// Force gathered on the current step (internal, gravity, contact).
    pub(super) f: Vec<[f64; 2]>,
    /// Lumped (gravitational) mass.
    pub(super) mass: Vec<f64>,
    /// Nodal inertial mass (the lumped mass, with the tied nodes' moved onto their masters).
    pub(super) imass: Vec<f64>,
    /// Boundary role: a set of the bits `AXIS`, `WALL`, `FLOOR`, `OUTLET`, `INSERT` (`solver/mod.rs`).
    pub(super) role: Vec<u8>,
}

impl NodeState {
    /// The nodes of `mesh` at their reference positions in the silo `g`, at rest, massless, with
    /// their roles: the axis column, the wall column, the insert's outline, and on the bottom row
    /// the outlet (a hopper's whole bottom row; on a flat floor the nodes inside the outlet radius)
    /// or the floor.
    pub(super) fn at_reference(mesh: &Mesh, g: &Geometry) -> NodeState {
        let nn = mesh.n_nodes();
        let mut x = vec![[0.0; 2]; nn];
        let mut role = vec![0u8; nn];
        let r_out = 0.5 * g.outlet_diameter();
        for j in 0..=mesh.nz {
            for i in 0..=mesh.nr {
                let n = mesh.node(i, j);
                x[n] = mesh.reference_position(g, i, j);
                if i == 0 {
                    role[n] |= AXIS;
                }
                if i == mesh.nr {
                    role[n] |= WALL;
                }
                if mesh.on_insert(i, j) {
                    role[n] |= INSERT;
                }
                if j == 0 {
                    match g.bottom {
                        Bottom::Flat { .. } => {
                            role[n] |= if x[n][0] < r_out - 1e-9 { OUTLET } else { FLOOR };
                        }
                        Bottom::Hopper { .. } => role[n] |= OUTLET,
                    }
                }
            }
        }
        NodeState {
            x,
            v: vec![[0.0; 2]; nn],
            f: vec![[0.0; 2]; nn],
            mass: vec![0.0; nn],
            imass: vec![0.0; nn],
            role,
        }
    }
}
