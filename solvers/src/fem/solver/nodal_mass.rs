//! Nodal masses: each element's mass lumped to its four nodes, and the tied nodes' inertia moved
//! onto their masters (`TiedColumns::tie_masses`).

use super::FemSolver;
use super::element_state::ElementState;
use super::node_state::NodeState;
use super::tied_columns::TiedColumns;

/// Sets the gravitational (`mass`) and inertial (`imass`) masses of `nodes` from the active
/// `elements` of the quadrilaterals `quads`, a quarter of each element's mass to each of its
/// nodes, kg/rad; the `tied` nodes' inertia then goes to their masters.
pub(super) fn recompute_nodal_mass(
    nodes: &mut NodeState,
    elements: &ElementState,
    quads: &[[usize; 4]],
    tied: &TiedColumns,
) {
    nodes.mass.iter_mut().for_each(|m| *m = 0.0);
    nodes.imass.iter_mut().for_each(|m| *m = 0.0);
    for e in 0..quads.len() {
        if elements.active[e] {
            for n in quads[e] {
                nodes.mass[n] += 0.25 * elements.emass[e];
                nodes.imass[n] += 0.25 * elements.emass[e];
            }
        }
    }
    tied.tie_masses(&mut nodes.imass);
}

impl FemSolver {
    /// The nodes' gravitational (`mass`) and inertial (`imass`) masses from the active elements
    /// (`recompute_nodal_mass`).
    pub(super) fn recompute_nodal_mass(&mut self) {
        let FemSolver { nodes, elements, quads, tied, .. } = self;
        recompute_nodal_mass(nodes, elements, quads, tied);
    }
}
