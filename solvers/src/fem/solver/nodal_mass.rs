//! Nodal masses: each element's mass lumped to its four nodes, and the tied nodes' inertia moved
//! onto their masters (`tie_masses`).

use super::FemSolver;

impl FemSolver {
    /// The nodes' gravitational (`mass`) and inertial (`imass`) masses from the active elements.
    pub(super) fn recompute_nodal_mass(&mut self) {
        self.nodes.mass.iter_mut().for_each(|m| *m = 0.0);
        self.nodes.imass.iter_mut().for_each(|m| *m = 0.0);
        for e in 0..self.quads.len() {
            if self.elements.active[e] {
                for n in self.quads[e] {
                    self.nodes.mass[n] += 0.25 * self.elements.emass[e];
                    self.nodes.imass[n] += 0.25 * self.elements.emass[e];
                }
            }
        }
        self.tie_masses();
    }
}
