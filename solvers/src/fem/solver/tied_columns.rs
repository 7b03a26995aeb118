//! Tied columns: above the outlet's converging flow, the narrow node columns that the outlet's
//! refinement carries up the structured mesh to the free surface are tied to wider ones.
//!
//! On a flat floor the four 5 mm columns over Edinburgh's outlet (and the graded ones beside
//! them) run the whole height of the mesh, and their stable step is the outlet's: they cost
//! nearly half the element updates of a discharge, in the plug flow above, where the velocity
//! hardly varies across them. Above `FemOptions::tie_columns_above` the columns are grouped
//! into blocks `FemOptions::tie_width` outlet elements wide (at most the widest column); a node
//! inside a block moves with its row's two block-edge nodes (its masters), linearly in the
//! reference radius, as a multi-point constraint u = (1 − w) u_lo + w u_hi (Belytschko, Liu &
//! Moran, *Nonlinear Finite Elements*, §9.3 linear constraints; LS-DYNA's constrained nodes):
//! - its lumped mass and its force go to the masters with the weights 1 − w and w (momentum and
//!   the work of the constraint forces are kept);
//! - an element reads it where its masters are now (within a subcycled cycle, each master at
//!   its own level), it is at least as fine a level as the finer master, and at each cycle's end
//!   it is put back on its masters' line with their interpolated velocity;
//! - a block's elements subdivide the quadrilateral of its corners along lines of the reference
//!   radius, so the block deforms as that one bilinear element, integrated at the sub-elements'
//!   centroids; its stable step is the block's (L of the block's quadrilateral), which sets the
//!   elements' subcycling level instead of their own narrow width, and the narrow elements' own
//!   steps do not set the fine step;
//! - the ALE targets of a tied node (the free surface's too, after the angle-of-repose limiter)
//!   and its remapped velocity are its masters' interpolated (the fields stay per element and
//!   are remapped as before).
//!
//! Tied from 10 outlet radii, Edinburgh coarse to 10 % takes half the element updates with the
//! mean discharge pressures within 0.8 % of the untied mesh (docs/validation.md §F8); from 5
//! radii, the blocks sit in the converging flow, the outlet's bursts overshoot and the run
//! single-steps.

use super::element_state::ElementState;
use super::node_state::NodeState;
use super::step_constants::StepConstants;
use crate::fem::element::{Kinematics, critical_step_of_transit};
use crate::fem::mesh::Mesh;

/// `TiedColumns::tie_of` of a free node.
pub(super) const NOT_TIED: u32 = u32::MAX;

/// A node that moves with two masters of its row.
#[derive(Debug, Clone, Copy)]
pub(super) struct TiedNode {
    pub node: usize,
    pub lo: usize,
    pub hi: usize,
    /// Weight of `hi`: the node's reference radius fraction between its masters.
    pub w: f64,
}

/// The tied nodes and blocks of a mesh.
#[derive(Debug, Clone, Default)]
pub(super) struct TiedColumns {
    pub nodes: Vec<TiedNode>,
    /// A node's index in `nodes` if it is tied, `NOT_TIED` if not.
    pub tie_of: Vec<u32>,
    /// Element blocks: (element row, first column, last column + 1).
    pub blocks: Vec<(usize, usize, usize)>,
    /// Whether an element lies in a block (its own narrow step does not set the fine step).
    pub in_block: Vec<bool>,
    /// The block's stable step for each element of a block, s (0 elsewhere).
    pub block_dt: Vec<f64>,
    /// The first node row tied (the rows above it are tied too).
    pub first_row: usize,
}

impl TiedColumns {
    /// Ties the columns of `mesh` narrower than `width` (m, at the floor) into blocks from node row
    /// `first_row` up. No blocks where no two neighbouring columns are narrower than `width`.
    pub fn build(mesh: &Mesh, radius: f64, width: f64, first_row: usize) -> TiedColumns {
        let (nr, nz) = (mesh.nr, mesh.nz);
        // block edges: from the axis, a block ends once it is `width` wide, or where the next
        // column would make it wider than the mesh's widest column (the resolution's radial size)
        let col = |i: usize| (mesh.xi[i + 1] - mesh.xi[i]) * radius;
        let widest = (0..nr).map(col).fold(0.0, f64::max);
        let mut edges = vec![0];
        let mut i = 0;
        while i < nr {
            let start = mesh.xi[*edges.last().unwrap()];
            i += 1;
            let w = (mesh.xi[i] - start) * radius;
            if w >= width - 1e-12 || i == nr || w + col(i) > widest + 1e-12 {
                edges.push(i);
            }
        }
        let mut t = TiedColumns {
            tie_of: vec![NOT_TIED; mesh.n_nodes()],
            in_block: vec![false; mesh.n_elements()],
            block_dt: vec![0.0; mesh.n_elements()],
            first_row,
            ..TiedColumns::default()
        };
        let spans: Vec<(usize, usize)> =
            edges.windows(2).map(|w| (w[0], w[1])).filter(|(a, b)| b - a >= 2).collect();
        if spans.is_empty() || first_row >= nz {
            return TiedColumns::default();
        }
        for j in first_row..=nz {
            for &(lo, hi) in &spans {
                for i in lo + 1..hi {
                    let w = (mesh.xi[i] - mesh.xi[lo]) / (mesh.xi[hi] - mesh.xi[lo]);
                    let node = mesh.node(i, j);
                    t.tie_of[node] = t.nodes.len() as u32;
                    t.nodes.push(TiedNode { node, lo: mesh.node(lo, j), hi: mesh.node(hi, j), w });
                }
            }
        }
        for j in first_row..nz {
            for &(lo, hi) in &spans {
                t.blocks.push((j, lo, hi));
                for i in lo..hi {
                    t.in_block[mesh.element(i, j)] = true;
                }
            }
        }
        t
    }

    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// Sets the tied nodes of `x` on their masters' line.
    pub fn follow(&self, x: &mut [[f64; 2]]) {
        for t in &self.nodes {
            let (a, b) = (x[t.lo], x[t.hi]);
            x[t.node] = [a[0] + t.w * (b[0] - a[0]), a[1] + t.w * (b[1] - a[1])];
        }
    }
}

impl TiedColumns {
    /// Moves the tied nodes' inertial mass `imass` (by node, kg/rad) onto their masters (after
    /// the lumped masses are built).
    pub(super) fn tie_masses(&self, imass: &mut [f64]) {
        for t in &self.nodes {
            let m = imass[t.node];
            imass[t.lo] += (1.0 - t.w) * m;
            imass[t.hi] += t.w * m;
            imass[t.node] = 0.0;
        }
    }

    /// Moves the forces `f` (by node, N/rad) of the tied nodes `which` (indices into `nodes`;
    /// `None`: all) onto their masters.
    pub(super) fn tie_forces(&self, f: &mut [[f64; 2]], which: Option<&[usize]>) {
        let mut move_force = |k: usize| {
            let t = self.nodes[k];
            let ft = std::mem::take(&mut f[t.node]);
            f[t.lo][0] += (1.0 - t.w) * ft[0];
            f[t.lo][1] += (1.0 - t.w) * ft[1];
            f[t.hi][0] += t.w * ft[0];
            f[t.hi][1] += t.w * ft[1];
        };
        match which {
            Some(w) => w.iter().for_each(|&k| move_force(k)),
            None => (0..self.nodes.len()).for_each(move_force),
        }
    }

    /// Puts the tied nodes of `nodes` back on their masters' line, with their masters'
    /// interpolated velocity.
    pub(super) fn follow_masters(&self, nodes: &mut NodeState) {
        self.follow(&mut nodes.x);
        self.follow(&mut nodes.v);
    }

    /// The blocks' stable steps (their corners' quadrilateral in `mesh` at the positions of
    /// `nodes`, its mean density from `elements`, its own rate of volume change for the bulk
    /// viscosity, the stiffness damping factor `c.damp_dt`), written into `block_dt` for each
    /// element of a block; returns the smallest, s (infinite without a block of active elements).
    pub(super) fn block_steps(
        &mut self,
        mesh: &Mesh,
        nodes: &NodeState,
        elements: &ElementState,
        c: &StepConstants,
    ) -> f64 {
        let (b1, b2) = c.bulk_viscosity;
        let inv_m = c.inv_m_mod;
        let rho_bulk = c.rho_bulk;
        let mut dt_min = f64::INFINITY;
        for &(j, lo, hi) in &self.blocks {
            let m = mesh;
            let corners = [m.node(lo, j), m.node(hi, j), m.node(hi, j + 1), m.node(lo, j + 1)];
            let r = corners.map(|n| nodes.x[n][0]);
            let z = corners.map(|n| nodes.x[n][1]);
            let k = Kinematics::of(&r, &z);
            let block = (lo..hi).map(|i| m.element(i, j));
            if k.area <= 0.0 || block.clone().any(|e| !elements.active[e]) {
                continue;
            }
            let mass: f64 = block.clone().map(|e| elements.emass[e]).sum();
            let rho = (mass / k.volume()).max(0.05 * rho_bulk);
            let (d, _) = k.rates(&corners.map(|n| nodes.v[n][0]), &corners.map(|n| nodes.v[n][1]));
            let transit = (k.characteristic_length_sq(&r, &z) * rho * inv_m).sqrt();
            let dt = c.damp_dt * critical_step_of_transit(transit, d[0] + d[1] + d[2], b1, b2);
            for e in block {
                self.block_dt[e] = dt;
            }
            dt_min = dt_min.min(dt);
        }
        dt_min
    }
}

#[cfg(test)]
mod tests {
    use super::super::FemSolver;
    use super::super::options::FemOptions;
    use crate::scene::{Resolution, resolve_preset};
    use crate::solver::{RunOptions, Solver};

    fn edinburgh_discharging(tie: Option<f64>) -> FemSolver {
        let scene = resolve_preset("edinburgh-flat").unwrap();
        let run =
            RunOptions { resolution: Some(Resolution::Coarse), until_fraction: 0.3, discharge_time_s: None };
        let opts = FemOptions { tie_columns_above: tie, ..FemOptions::default() };
        let mut s = FemSolver::with_options(&scene, &run, opts).unwrap();
        s.open_outlet();
        s
    }

    fn assert_on_masters_line(s: &FemSolver, p: &[[f64; 2]], what: &str) {
        for t in &s.tied.nodes {
            let (a, b, x) = (p[t.lo], p[t.hi], p[t.node]);
            for k in 0..2 {
                let on = a[k] + t.w * (b[k] - a[k]);
                assert!(
                    (x[k] - on).abs() <= 1e-12 * (1.0 + on.abs()),
                    "{what} of node {}: {x:?} off {on}",
                    t.node
                );
            }
        }
    }

    /// The constraint moves a tied node's force to its masters without changing the total force
    /// or the power on velocities that obey it (the constraint does no work), and the masters
    /// carry the tied nodes' inertia: Σ inertial mass = Σ mass.
    #[test]
    fn tying_keeps_the_total_force_the_power_and_the_mass() {
        let mut s = edinburgh_discharging(Some(10.0));
        assert!(!s.tied.is_empty());
        let (m, mi): (f64, f64) = (s.nodes.mass.iter().sum(), s.nodes.imass.iter().sum());
        assert!((mi / m - 1.0).abs() < 1e-12, "{mi} vs {m}");
        assert!(s.tied.nodes.iter().all(|t| s.nodes.imass[t.node] == 0.0));
        for (n, f) in s.nodes.f.iter_mut().enumerate() {
            *f = [(n as f64 * 0.37).sin(), (n as f64 * 0.11).cos() - 0.3];
            s.nodes.v[n] = [(n as f64 * 0.23).cos(), (n as f64 * 0.05).sin()];
        }
        s.tied.follow(&mut s.nodes.v);
        let total = |s: &FemSolver| s.nodes.f.iter().fold([0.0, 0.0], |a, f| [a[0] + f[0], a[1] + f[1]]);
        let power = |s: &FemSolver| {
            s.nodes.f.iter().zip(&s.nodes.v).map(|(f, v)| f[0] * v[0] + f[1] * v[1]).sum::<f64>()
        };
        let (f0, p0) = (total(&s), power(&s));
        s.tied.tie_forces(&mut s.nodes.f, None);
        let (f1, p1) = (total(&s), power(&s));
        assert!((f1[0] - f0[0]).abs() < 1e-9 && (f1[1] - f0[1]).abs() < 1e-9, "{f0:?} → {f1:?}");
        assert!((p1 - p0).abs() < 1e-9 * p0.abs().max(1.0), "{p0} → {p1}");
        assert!(s.tied.nodes.iter().all(|t| s.nodes.f[t.node] == [0.0, 0.0]));
    }

    /// Through subcycled discharge cycles and ALE remaps a tied node stays on its masters' line
    /// with their interpolated velocity, the mass is conserved, and the tied blocks' elements are
    /// updated at their block's level (≥ 2 here: the axis block is 7 outlet elements wide), not at the outlet's level
    /// 0 that their own 5 mm width gives them untied, while the fine step stays the outlet's.
    #[test]
    fn tied_nodes_follow_their_masters_and_their_elements_take_the_blocks_level() {
        let mut s = edinburgh_discharging(Some(10.0));
        let mut plain = edinburgh_discharging(None);
        assert!(plain.tied.is_empty());
        let r_out = 0.5 * s.scene.geometry.outlet_diameter();
        assert!(s.mesh.z_ref[s.tied.first_row] >= 10.0 * r_out - 1e-12);
        let m0 = s.mass_in_mesh();
        for k in 0..40 {
            s.step();
            plain.step();
            if k % 10 == 9 {
                s.ale_step();
            }
            assert_on_masters_line(&s, &s.nodes.x, "position");
            assert_on_masters_line(&s, &s.nodes.v, "velocity");
        }
        let m1 = s.mass_in_mesh() + s.discharge.mass_out();
        assert!((m1 / m0 - 1.0).abs() < 1e-12, "{m1} vs {m0}");
        let axis = s.mesh.element(0, s.tied.first_row + 1);
        assert!(s.tied.in_block[axis]);
        assert!(s.sub.level[axis] >= 2, "tied axis element at level {}", s.sub.level[axis]);
        assert_eq!(plain.sub.level[axis], 0);
        assert!((s.dt / plain.dt - 1.0).abs() < 0.1, "fine step {} vs {}", s.dt, plain.dt);
        assert!(
            s.counters.element_steps() < plain.counters.element_steps(),
            "{} vs {}",
            s.counters.element_steps(),
            plain.counters.element_steps()
        );
        assert!(s.snapshot().warnings.iter().any(|w| w.contains("tied columns")));
    }
}
