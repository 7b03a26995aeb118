//! Subcycling by nodal partition (Belytschko, Yen & Mullen 1979, CMAME 17:259 "mixed methods for
//! time integration"): a node whose elements all have stable steps of at least 2^L times the
//! smallest is integrated with 2^L fine steps at once; an element is updated at the rate of its
//! finest node, reading its coarser nodes at their positions interpolated linearly to the present
//! (exact for central differences, whose velocity is constant over a step), so no node is ever
//! integrated with a stale force. One `step` is a cycle of 2^L_max fine steps, at whose start
//! every element and node is in step.
//!
//! An element updated after h seconds takes its strain increment from the displacement of its
//! nodes since its last update, (x − x_last) / h: its true mean rate over its own interval.

use super::FemSolver;
use super::element_state::ElementState;
use super::node_state::NodeState;
use super::tied_columns::{NOT_TIED, TiedColumns};

/// Per element and node: the subcycling levels and what an element holds between its updates.
#[derive(Debug, Clone)]
pub(super) struct Subcycles {
    /// Highest level of this run (0: no subcycling; every element every step).
    pub max_level: u8,
    /// Element levels: updated every 2^L fine steps.
    pub level: Vec<u8>,
    /// Node levels: the lowest level of the node's active elements.
    pub node_level: Vec<u8>,
    /// Active elements and nodes (with mass) of each level, rebuilt at each cycle's start.
    pub elements: Vec<Vec<usize>>,
    pub nodes: Vec<Vec<usize>>,
    /// The tied nodes of each level (indices into `TiedColumns::nodes`; they are not in `nodes`).
    pub tied: Vec<Vec<usize>>,
    /// The element's node positions and the time at its last update.
    pub x_last: Vec<[[f64; 2]; 4]>,
    pub t_last: Vec<f64>,
    /// The element's stable step at its last update, s (0: never updated).
    pub dt_stable: Vec<f64>,
    /// Fine steps still to take without subcycling, and how often a cycle overshot (an element's
    /// stable step fell below the fine step during it).
    pub single_steps_left: u32,
    pub overshoots: u64,
    /// The element updates the subcycled cycles would have needed had every element taken its
    /// own stable step (α Δt_e, not a power of two of the fine step): the floor of any local
    /// time stepping on this mesh.
    pub own_step_updates: f64,
}

impl Subcycles {
    pub fn new(max_level: u8, elements: usize) -> Subcycles {
        Subcycles {
            max_level,
            level: vec![0; elements],
            node_level: Vec::new(),
            elements: vec![Vec::new(); max_level as usize + 1],
            nodes: vec![Vec::new(); max_level as usize + 1],
            tied: vec![Vec::new(); max_level as usize + 1],
            x_last: vec![[[0.0; 2]; 4]; elements],
            t_last: vec![0.0; elements],
            dt_stable: vec![0.0; elements],
            single_steps_left: 0,
            overshoots: 0,
            own_step_updates: 0.0,
        }
    }

    /// Whether elements of level `k` are updated at fine step `s` of a cycle.
    #[inline]
    pub fn due(s: u32, k: u8) -> bool {
        s & ((1u32 << k) - 1) == 0
    }
}

impl Subcycles {
    /// The subcycling levels of the next cycle at the fine step `dt`, s: a node gets the highest
    /// L with 2^L Δt ≤ α Δt_e (α the `safety` factor) for all its active `elements` (Δt_e an
    /// element's stable step, a `tied` block's for its elements), an element of `quads` the lowest
    /// level of its nodes; the lists of each level's elements, `nodes` (those with mass, untied)
    /// and tied nodes are rebuilt.
    pub(super) fn assign_levels(
        &mut self,
        dt: f64,
        safety: f64,
        quads: &[[usize; 4]],
        nodes: &NodeState,
        elements: &ElementState,
        tied: &TiedColumns,
    ) {
        let kmax = self.max_level;
        let sub = self;
        sub.node_level.clear();
        sub.node_level.resize(nodes.x.len(), kmax);
        for list in sub.elements.iter_mut().chain(sub.nodes.iter_mut()).chain(sub.tied.iter_mut()) {
            list.clear();
        }
        for e in 0..quads.len() {
            if !elements.active[e] {
                continue;
            }
            // the highest level whose step fits (a tied block's step for its elements)
            let own =
                if tied.in_block[e] && tied.block_dt[e] > 0.0 { tied.block_dt[e] } else { sub.dt_stable[e] };
            let ratio = safety * own / dt;
            if ratio > 0.0 {
                sub.own_step_updates += f64::from(1u32 << kmax) / ratio;
            }
            let mut l = 0;
            while l < kmax && ratio >= f64::from(2u32 << l) {
                l += 1;
            }
            for n in quads[e] {
                sub.node_level[n] = sub.node_level[n].min(l);
            }
        }
        // a tied node moves with its masters: it is read (and its elements updated) at least as
        // often as the finer of them
        for t in &tied.nodes {
            let l = sub.node_level[t.lo].min(sub.node_level[t.hi]);
            sub.node_level[t.node] = sub.node_level[t.node].min(l);
        }
        for e in 0..quads.len() {
            if elements.active[e] {
                let l = quads[e].iter().map(|&n| sub.node_level[n]).min().unwrap_or(0);
                sub.level[e] = l;
                sub.elements[l as usize].push(e);
            }
        }
        for n in 0..nodes.x.len() {
            if nodes.mass[n] > 0.0 && tied.tie_of[n] == NOT_TIED {
                sub.nodes[sub.node_level[n] as usize].push(n);
            }
        }
        for (k, t) in tied.nodes.iter().enumerate() {
            sub.tied[sub.node_level[t.node] as usize].push(k);
        }
    }

    /// After single steps of `dt` s ending at time `t`, s (every element of `quads` updated from
    /// the velocities of `nodes` over the last step), each element's history is that last step.
    pub(super) fn resync_history(&mut self, t: f64, dt: f64, quads: &[[usize; 4]], nodes: &NodeState) {
        let last = t - dt;
        self.t_last.iter_mut().for_each(|tl| *tl = last);
        self.reset_history(0..quads.len(), t, dt, quads, nodes);
    }

    /// After `nodes` were moved other than by the integration (ALE remap, a new layer), the
    /// last-update positions of the `elements` (of `quads`) are set back from time `t`, s, along
    /// the nodes' present velocities over the time since their last update (`dt`, s, for one
    /// never updated), so that its next strain increment comes from those velocities (as without
    /// subcycling). Nothing to do without subcycling.
    pub(super) fn reset_history(
        &mut self,
        elements: std::ops::Range<usize>,
        t: f64,
        dt: f64,
        quads: &[[usize; 4]],
        nodes: &NodeState,
    ) {
        if self.max_level == 0 {
            return;
        }
        for e in elements {
            let h = (t - self.t_last[e]).max(0.0);
            let h = if h > 0.0 { h } else { dt };
            self.t_last[e] = t - h;
            for (a, &n) in quads[e].iter().enumerate() {
                self.x_last[e][a] = [nodes.x[n][0] - h * nodes.v[n][0], nodes.x[n][1] - h * nodes.v[n][1]];
            }
        }
    }
}

impl FemSolver {
    /// The subcycling levels of the next cycle (`Subcycles::assign_levels`).
    pub(super) fn assign_levels(&mut self) {
        let FemSolver { sub, dt, safety, quads, nodes, elements, tied, .. } = self;
        sub.assign_levels(*dt, *safety, quads, nodes, elements, tied);
    }

    /// After single steps, each element's history is the last step (`Subcycles::resync_history`).
    pub(super) fn resync_element_history(&mut self) {
        let FemSolver { sub, t, dt, quads, nodes, .. } = self;
        sub.resync_history(*t, *dt, quads, nodes);
    }

    /// After the nodes were moved other than by the integration, the `elements`' last-update
    /// positions are set back along the nodes' present velocities (`Subcycles::reset_history`).
    pub(super) fn reset_element_history(&mut self, elements: std::ops::Range<usize>) {
        let FemSolver { sub, t, dt, quads, nodes, .. } = self;
        sub.reset_history(elements, *t, *dt, quads, nodes);
    }
}
