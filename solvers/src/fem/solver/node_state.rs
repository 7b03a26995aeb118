//! `NodeState`: the FEM mesh's nodes as the explicit step advances them — position, velocity,
//! the force gathered on the step, the lumped masses, and each node's boundary role.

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
