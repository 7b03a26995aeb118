//! One explicit central-difference step: element stresses (Jaumann rate, Drucker–Prager return,
//! bulk viscosity, stiffness damping, hourglass control), nodal forces, and the nodes' update with
//! the walls', the floor's, the outlet's and the insert's contact (`Boundaries`;
//! docs/numerics.md §1.3, §1.7).

use super::boundaries::Boundaries;
use super::counters::FemCounters;
use super::element_state::ElementState;
use super::node_state::NodeState;
use super::options::FemOptions;
use super::probe_state::ProbeState;
use super::step_constants::StepConstants;
use super::subcycle::Subcycles;
use super::tied_columns::NOT_TIED;
use super::tied_columns::TiedColumns;
use super::{AXIS, FemSolver, OUTLET};
use crate::fem::element::{
    Kinematics, bulk_viscosity, bulk_viscosity_in_expansion, critical_step, critical_step_of_transit,
};
use crate::fem::filling::smooth_step;
use crate::fem::material::DruckerPragerMaterial;
use crate::fem::mesh::Mesh;
use crate::scene::GRAVITY;
use crate::snapshot::WarningKind;

/// The FEM's step compiled twice — for the x86-64 baseline and for processors with AVX2 and FMA
/// (chosen once at run time, `multiversion`) — so one portable binary runs the hot loop with the
/// wider instruction set where the processor has it. Both copies perform the same IEEE operations
/// in the same order (Rust contracts no multiply–add by itself), so their results are identical.
#[multiversion::multiversion(targets("x86_64+avx2+fma"))]
fn step_for_this_cpu(solver: &mut FemSolver) {
    solver.step_inlined();
}

impl FemSolver {
    /// One explicit central-difference step (docs/numerics.md §1.3); with subcycling
    /// (`FemOptions::subcycle_levels`) one cycle of 2^L_max fine steps (see `subcycle`). Runs the
    /// copy of the step compiled for the processor's vector extensions (see `step_for_this_cpu`).
    pub(super) fn step(&mut self) {
        step_for_this_cpu(self);
    }

    /// The body of [`FemSolver::step`], inlined into each of its per-CPU copies.
    #[inline(always)]
    fn step_inlined(&mut self) {
        let c = self.step_constants();
        ramp_gravity(&mut self.elements, &self.mesh, self.t);
        // the step's smallest stable step starts from the tied blocks' (their elements' own
        // narrow ones do not count)
        let block_dt_min = if self.tied.is_empty() {
            f64::INFINITY
        } else {
            self.tied.block_steps(&self.mesh, &self.nodes, &self.elements, &c)
        };
        let mut sums = StepSums { dt_min: block_dt_min, ..StepSums::default() };
        let kmax = self.sub.max_level;
        if kmax == 0 || self.sub.single_steps_left > 0 {
            self.fine_step_all(&c, &mut sums);
            if kmax > 0 {
                self.sub.single_steps_left -= 1;
                if self.sub.single_steps_left == 0 {
                    self.resync_element_history();
                }
            }
        } else {
            self.assign_levels();
            self.subcycled_cycle(kmax, &c, &mut sums);
            // at the cycle's end every node is in step: the tied ones go back onto their masters
            if !self.tied.is_empty() {
                self.tied.follow_masters(&mut self.nodes);
            }
            if sums.dt_min < self.dt {
                // an element's stable step fell below the step in use during the cycle (a burst of
                // compression at the outlet): without subcycling the step follows it every step
                self.sub.single_steps_left = SINGLE_STEPS_AFTER_OVERSHOOT;
                self.sub.overshoots += 1;
                if self.sub.overshoots >= OVERSHOOTS_BEFORE_SINGLE_STEPPING {
                    // each overshoot is a cycle run past an element's stable step: where the
                    // bursts keep coming (corn's hopper outlet: 74 000 in 40 s, and once a
                    // divergence), every step is a single one from here on
                    self.sub.max_level = 0;
                    self.warn(WarningKind::SubcyclingOff, format!(
                        "subcycling switched off after {} cycles overshot an element's stable step (bursts of compression at the outlet)",
                        self.sub.overshoots
                    ));
                }
            }
        }
        self.dt_element = sums.dt_arg;
        self.dt_element_dkk = sums.dt_dkk;
        self.counters.add_element_updates(sums.updates);
        self.disconnected_now = sums.disconnected;
        self.counters.add_ceiling_updates(sums.ceilings);
        self.probes.add_step_forces(sums.insert_z, sums.support);
        self.max_speed_solid = sums.vmax2.sqrt();
        self.outlet_speed = sums.vmax2_outlet.sqrt();
        if sums.dt_min.is_finite() && sums.dt_min > 0.0 {
            self.dt_limit = self.safety * sums.dt_min;
            self.dt = self.choose_dt(self.dt_limit);
        }
    }

    fn step_constants(&self) -> StepConstants {
        let xi_k = if self.walls.outlet_open() { self.opts.stiffness_damping } else { 0.0 };
        StepConstants {
            bulk_viscosity: self.opts.bulk_viscosity,
            bulk_viscosity_in_expansion: self.opts.bulk_viscosity_in_expansion,
            m_mod: self.mat.p_wave_modulus(),
            inv_m_mod: 1.0 / self.mat.p_wave_modulus(),
            kappa: self.opts.hourglass,
            free_fall_zone: self.walls.outlet_open() && self.opts.free_fall_zone,
            hg_cap: if self.walls.outlet_open() { self.opts.hourglass_energy_cap } else { f64::INFINITY },
            xi_k,
            // the stable step with stiffness damping ξ: Δt ≤ (2/ω)(√(1 + ξ²) − ξ) (Belytschko et al.)
            damp_dt: (1.0 + xi_k * xi_k).sqrt() - xi_k,
            rho_bulk: self.scene.bulk.density(),
            inv_fine_dt: 1.0 / self.dt,
        }
    }

    /// A fine step without subcycling (`fine_step_all`), and the clock advanced by it.
    #[inline(always)]
    fn fine_step_all(&mut self, c: &StepConstants, sums: &mut StepSums) {
        let FemSolver {
            nodes,
            elements,
            counters,
            mat,
            opts,
            mesh,
            quads,
            tied,
            walls,
            probes,
            sub,
            ale,
            ..
        } = self;
        let mut pass = ElementPass {
            elements,
            dt_stable: &mut sub.dt_stable,
            counters,
            mat,
            opts,
            mesh,
            in_block: &tied.in_block,
            eulerian_rows: ale.eulerian_rows(),
            outlet_open: walls.outlet_open(),
            ceilings_fall: self.ceilings_fall,
            subcycled: sub.max_level > 0,
        };
        let contact = NodeContact { walls, probes, mesh };
        fine_step_all(nodes, &mut pass, quads, tied, contact, (self.dt, self.damping), c, sums);
        self.t += self.dt;
        self.steps += 1;
    }

    /// The 2^`kmax` fine steps of a subcycled cycle (`fine_step_levels`, on the levels that
    /// `Subcycles::assign_levels` set), and the clock advanced by each.
    #[inline(always)]
    fn subcycled_cycle(&mut self, kmax: u8, c: &StepConstants, sums: &mut StepSums) {
        let FemSolver {
            nodes,
            elements,
            counters,
            mat,
            opts,
            mesh,
            quads,
            tied,
            walls,
            probes,
            sub,
            ale,
            ..
        } = self;
        let Subcycles {
            max_level,
            elements: level_elements,
            nodes: level_nodes,
            tied: level_tied,
            node_level,
            x_last,
            t_last,
            dt_stable,
            ..
        } = sub;
        let mut pass = ElementPass {
            elements,
            dt_stable,
            counters,
            mat,
            opts,
            mesh,
            in_block: &tied.in_block,
            eulerian_rows: ale.eulerian_rows(),
            outlet_open: walls.outlet_open(),
            ceilings_fall: self.ceilings_fall,
            subcycled: *max_level > 0,
        };
        let mut cycle = Cycle {
            elements: level_elements,
            nodes: level_nodes,
            tied: level_tied,
            node_level,
            x_last,
            t_last,
        };
        for s in 0..(1u32 << kmax) {
            let contact = NodeContact { walls, probes: &mut *probes, mesh };
            let clock = (self.t, self.dt, self.damping);
            fine_step_levels(s, nodes, &mut pass, &mut cycle, quads, tied, contact, clock, c, sums);
            self.t += self.dt;
            self.steps += 1;
        }
    }
}

/// Sets each filling layer's share of gravity in `elements` at time `t`, s: the smooth ramp
/// over the layer's ramp time since it was placed once its wall-column element of `mesh` is
/// active (the wall column is never inside an insert), 0 before.
#[inline(always)]
fn ramp_gravity(elements: &mut ElementState, mesh: &Mesh, t: f64) {
    for l in 0..elements.gravity_scale.len() {
        elements.gravity_scale[l] = if elements.layer_ramp[l] > 0.0
            && elements.active[mesh.element(mesh.nr - 1, mesh.layer_rows[l])]
        {
            smooth_step((t - elements.layer_start[l]) / elements.layer_ramp[l])
        } else {
            0.0
        };
    }
}

/// What the nodes' update meets: the `walls` they touch, and the `probes` that gather the side
/// wall's contact forces by row of `mesh`.
struct NodeContact<'a> {
    walls: &'a Boundaries,
    probes: &'a mut ProbeState,
    mesh: &'a Mesh,
}

/// A subcycled cycle's levels as a fine step reads them (`Subcycles`: the active elements, the
/// nodes and the tied nodes of each level, the nodes' levels) and the elements' held state it
/// writes (the node positions, m, and the time, s, of each element's last update).
struct Cycle<'a> {
    elements: &'a [Vec<usize>],
    nodes: &'a [Vec<usize>],
    tied: &'a [Vec<usize>],
    node_level: &'a [u8],
    x_last: &'a mut [[[f64; 2]; 4]],
    t_last: &'a mut [f64],
}

/// A fine step of `dt` s without subcycling (mass-proportional `damping`, 1/s): every active
/// element of `quads` (`pass`), the tied nodes' forces onto their masters, every untied node of
/// `nodes` against the `contact`'s walls, then the tied ones back onto their masters' line.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn fine_step_all(
    nodes: &mut NodeState,
    pass: &mut ElementPass<'_>,
    quads: &[[usize; 4]],
    tied: &TiedColumns,
    contact: NodeContact<'_>,
    (dt, damping): (f64, f64),
    c: &StepConstants,
    sums: &mut StepSums,
) {
    let NodeContact { walls, probes, mesh } = contact;
    for f in nodes.f.iter_mut() {
        *f = [0.0; 2];
    }
    for e in 0..quads.len() {
        if !pass.elements.active[e] {
            continue;
        }
        let q = quads[e];
        let vr = [nodes.v[q[0]][0], nodes.v[q[1]][0], nodes.v[q[2]][0], nodes.v[q[3]][0]];
        let vz = [nodes.v[q[0]][1], nodes.v[q[1]][1], nodes.v[q[2]][1], nodes.v[q[3]][1]];
        let p = [nodes.x[q[0]], nodes.x[q[1]], nodes.x[q[2]], nodes.x[q[3]]];
        if let Some((fr, fz)) = pass.update_element(e, &p, dt, c.inv_fine_dt, &vr, &vz, c, sums) {
            for a in 0..4 {
                nodes.f[q[a]][0] += fr[a];
                nodes.f[q[a]][1] += fz[a];
            }
        }
    }
    let damp = 1.0 / (1.0 + damping * dt);
    if !tied.is_empty() {
        tied.tie_forces(&mut nodes.f, None);
    }
    for n in 0..nodes.x.len() {
        if tied.tie_of[n] == NOT_TIED {
            update_node(nodes, walls, probes, mesh, n, (dt, 1.0, damp), c, sums);
        }
    }
    if !tied.is_empty() {
        tied.follow_masters(nodes);
    }
    probes.count_step();
}

/// Fine step `s` of a subcycled cycle, at time `t` of the `clock` (t, s; the fine step dt, s;
/// the mass-proportional damping, 1/s): the elements and nodes of the `cycle`'s levels due at
/// s. An element due at s reads a node of a coarser level at its position interpolated to the
/// present time (linear: the node's velocity is constant over its step).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn fine_step_levels(
    s: u32,
    nodes: &mut NodeState,
    pass: &mut ElementPass<'_>,
    cycle: &mut Cycle<'_>,
    quads: &[[usize; 4]],
    tied: &TiedColumns,
    contact: NodeContact<'_>,
    (t, dt, damping): (f64, f64, f64),
    c: &StepConstants,
    sums: &mut StepSums,
) {
    let NodeContact { walls, probes, mesh } = contact;
    for f in nodes.f.iter_mut() {
        *f = [0.0; 2];
    }
    for (k, list) in cycle.elements.iter().enumerate() {
        if !Subcycles::due(s, k as u8) {
            continue;
        }
        for &e in list {
            let q = quads[e];
            let mut p = [[0.0; 2]; 4];
            for a in 0..4 {
                let n = q[a];
                p[a] = match tied.tie_of[n] {
                    NOT_TIED => position_now(nodes, cycle.node_level, n, s, dt),
                    // a tied node is where its masters are now
                    k => {
                        let tn = tied.nodes[k as usize];
                        let (lo, hi) = (
                            position_now(nodes, cycle.node_level, tn.lo, s, dt),
                            position_now(nodes, cycle.node_level, tn.hi, s, dt),
                        );
                        [lo[0] + tn.w * (hi[0] - lo[0]), lo[1] + tn.w * (hi[1] - lo[1])]
                    }
                };
            }
            let h = t - cycle.t_last[e];
            let (mut vr, mut vz) = ([0.0; 4], [0.0; 4]);
            let (h, inv_h) = if h > 0.0 {
                // the nodes' mean velocity since the element's last update
                let inv_h = 1.0 / h;
                for a in 0..4 {
                    vr[a] = (p[a][0] - cycle.x_last[e][a][0]) * inv_h;
                    vz[a] = (p[a][1] - cycle.x_last[e][a][1]) * inv_h;
                }
                (h, inv_h)
            } else {
                (dt, c.inv_fine_dt)
            };
            if let Some((fr, fz)) = pass.update_element(e, &p, h, inv_h, &vr, &vz, c, sums) {
                for a in 0..4 {
                    nodes.f[q[a]][0] += fr[a];
                    nodes.f[q[a]][1] += fz[a];
                }
            }
            cycle.x_last[e] = p;
            cycle.t_last[e] = t;
        }
    }
    // the tied nodes' forces go to their masters before any master moves (a master may be
    // finer than its tied node: it then takes the force at the tied node's steps only, as a
    // coarse node's own force is sampled at its steps)
    for k in 0..cycle.nodes.len() {
        if Subcycles::due(s, k as u8) && !cycle.tied[k].is_empty() {
            tied.tie_forces(&mut nodes.f, Some(&cycle.tied[k]));
        }
    }
    for (k, list) in cycle.nodes.iter().enumerate() {
        if !Subcycles::due(s, k as u8) {
            continue;
        }
        let w = (1u32 << k) as f64;
        let h = w * dt;
        let damp = 1.0 / (1.0 + damping * h);
        for &n in list {
            update_node(nodes, walls, probes, mesh, n, (h, w, damp), c, sums);
        }
    }
    probes.count_step();
}

/// Node n's position at fine step `s` of a cycle of fine steps `dt`, s (the nodes' levels
/// `node_level`): x is its position at the end of its own step, so back along its (constant)
/// velocity to now, m.
#[inline(always)]
fn position_now(nodes: &NodeState, node_level: &[u8], n: usize, s: u32, dt: f64) -> [f64; 2] {
    // the fine steps to the end of the node's period 2^L: (−s) mod 2^L
    let ahead = s.wrapping_neg() & ((1u32 << node_level[n]) - 1);
    let back = ahead as f64 * dt;
    [nodes.x[n][0] - back * nodes.v[n][0], nodes.x[n][1] - back * nodes.v[n][1]]
}

/// An element update's parts: the `elements` it advances, the stable step it records for each
/// (`Subcycles::dt_stable`, s), the `counters` of inverted elements, and what it reads — the
/// material, the options, the mesh, which elements lie in a tied block, the Eulerian rows,
/// whether the outlet is open, whether emptied cells' ceilings fall, whether the run subcycles.
struct ElementPass<'a> {
    elements: &'a mut ElementState,
    dt_stable: &'a mut [f64],
    counters: &'a mut FemCounters,
    mat: &'a DruckerPragerMaterial,
    opts: &'a FemOptions,
    mesh: &'a Mesh,
    in_block: &'a [bool],
    eulerian_rows: usize,
    outlet_open: bool,
    ceilings_fall: bool,
    subcycled: bool,
}

impl ElementPass<'_> {
    /// Updates element e's stress over h seconds from its nodes' velocities (Jaumann rate,
    /// Drucker–Prager return, bulk viscosity, stiffness damping, hourglass control) and returns its
    /// nodal forces (gravity included), N/rad; `None` for an inverted element.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn update_element(
        &mut self,
        e: usize,
        p: &[[f64; 2]; 4],
        h: f64,
        inv_h: f64,
        vr: &[f64; 4],
        vz: &[f64; 4],
        c: &StepConstants,
        sums: &mut StepSums,
    ) -> Option<([f64; 4], [f64; 4])> {
        sums.updates += 1;
        let r = [p[0][0], p[1][0], p[2][0], p[3][0]];
        let z = [p[0][1], p[1][1], p[2][1], p[3][1]];
        let k = Kinematics::of(&r, &z);
        if k.area <= 0.0 || k.r_bar <= 0.0 {
            self.counters.inverted_element_step();
            return None;
        }
        let wg =
            0.25 * self.elements.emass[e] * GRAVITY * self.elements.gravity_scale[self.elements.layer[e]];
        if self.stress_free_now(e, &k, c, sums) {
            self.release_stress(e, &k, (&r, &z), c);
            return Some(([0.0; 4], [-wg; 4]));
        }
        let (sig, transit, dkk) = self.update_stress(e, &k, (&r, &z), (h, inv_h), (vr, vz), c);
        let (mut fr, mut fz) = k.internal_forces(&sig);
        let gam = k.hourglass_gamma(&r, &z);
        let (hr, hz) = self.update_hourglass(e, &k, &gam, h, (vr, vz), c);
        for a in 0..4 {
            fr[a] -= hr * gam[a];
            fz[a] -= hz * gam[a] + wg;
        }
        let (b1, b2) = c.bulk_viscosity;
        let dt_e = c.damp_dt * critical_step_of_transit(transit, dkk, b1, b2);
        self.dt_stable[e] = dt_e;
        if dt_e < sums.dt_min && !self.in_block[e] {
            sums.dt_min = dt_e;
            sums.dt_arg = e;
            sums.dt_dkk = dkk;
        }
        Some((fr, fz))
    }

    /// Whether element e (kinematics `k`) carries no stress on this update: in the Eulerian part
    /// of the open silo, loosened below the disconnection density or over a cell emptied below
    /// `FemOptions::ceiling_fraction` of the bulk density (each counted in `sums`); or inside the
    /// free-fall arch and looser than the bulk.
    #[inline(always)]
    fn stress_free_now(&self, e: usize, k: &Kinematics, c: &StepConstants, sums: &mut StepSums) -> bool {
        let rho_bulk = c.rho_bulk;
        // only in the Eulerian lower part of the mesh (fixed control volumes, whose density is
        // the packing's): in the Lagrangian upper part an element's density also reflects the
        // mesh motion, and a loosened free-surface element would let its nodes fall freely
        let eulerian = e < self.eulerian_rows * self.mesh.nr;
        let disconnected = self.outlet_open
            && self.opts.disconnect_density_fraction > 0.0
            && eulerian
            && self.elements.emass[e] < self.opts.disconnect_density_fraction * rho_bulk * k.volume();
        // over a cell emptied below `ceiling_fraction` of the bulk density: a cohesionless
        // cavity ceiling, which holds no stress (see `FemOptions::ceiling_fraction`)
        let nr = self.mesh.nr;
        let ceiling = self.ceilings_fall
            && eulerian
            && e >= nr
            && self.elements.active[e - nr]
            && self.elements.cell_density[e - nr] < self.opts.ceiling_fraction * rho_bulk;
        if ceiling {
            sums.ceilings += 1;
        }
        let disconnected = disconnected || ceiling;
        if disconnected {
            sums.disconnected += 1;
        }
        // a free-falling element compacted beyond the bulk density is in contact again (the
        // grains above the arch fall onto it): it carries stress, and sets the step
        let falling =
            c.free_fall_zone && self.elements.free_fall[e] && self.elements.emass[e] < rho_bulk * k.volume();
        disconnected || falling
    }

    /// Clears the stress and the hourglass forces of element e (kinematics `k`, nodes at `(r,
    /// z)`), which carries no stress on this update; with subcycling its stable step is that of
    /// the loosest density at which it carries stress again.
    #[inline(always)]
    fn release_stress(
        &mut self,
        e: usize,
        k: &Kinematics,
        (r, z): (&[f64; 4], &[f64; 4]),
        c: &StepConstants,
    ) {
        // below the free-fall arch, or loosened below the disconnection density, the grains
        // move without enduring contacts: no stress, no viscosity, no hourglass resistance;
        // only their weight acts on the nodes (and they set no stable-step limit)
        self.elements.stress[e] = [0.0; 4];
        self.elements.hg[e] = [0.0; 2];
        if self.subcycled {
            // it may carry stress again within the cycle: its level is that of the loosest
            // density at which it does
            let rho_min = self.opts.disconnect_density_fraction.clamp(0.05, 1.0) * c.rho_bulk;
            let cw = (c.m_mod / rho_min).sqrt();
            let le = k.characteristic_length(r, z);
            self.dt_stable[e] = c.damp_dt * critical_step(le, cw, 0.0, c.bulk_viscosity.0, 0.0);
        }
    }

    /// Advances element e's stress over `h` s (`inv_h` = 1/h) at the rates of its nodes'
    /// velocities `(vr, vz)` (Jaumann rotation, Drucker–Prager return, plastic strain) and returns
    /// the stress that acts on its nodes — with bulk viscosity and stiffness damping, Pa — its
    /// transit time L/c, s, and its volumetric strain rate, 1/s.
    #[inline(always)]
    fn update_stress(
        &mut self,
        e: usize,
        k: &Kinematics,
        (r, z): (&[f64; 4], &[f64; 4]),
        (h, inv_h): (f64, f64),
        (vr, vz): (&[f64; 4], &[f64; 4]),
        c: &StepConstants,
    ) -> ([f64; 4], f64, f64) {
        let (b1, b2) = c.bulk_viscosity;
        // an element emptied at the outlet keeps a floor on its density for the wave speed
        let rho = (self.elements.emass[e] * k.inv_r_bar * k.inv_area).max(0.05 * c.rho_bulk);
        let (d, w) = k.rates(vr, vz);
        // Jaumann rate: σ̇ = C:D + Wσ − σW
        let s = &mut self.elements.stress[e];
        let (srr, szz, srz) = (s[0], s[1], s[3]);
        s[0] += h * 2.0 * w * srz;
        s[1] -= h * 2.0 * w * srz;
        s[3] += h * w * (szz - srr);
        let de = [d[0] * h, d[1] * h, d[2] * h, d[3] * h];
        let rotated = *s;
        let (dl, _) = self.mat.update_at(s, &de, self.elements.eps_p[e]);
        self.elements.eps_p[e] += dl;
        // the element's transit time L / c, its stable step without bulk viscosity, from
        // L² and 1/c² = ρ / M (one square root), and c L = L² / (L / c)
        let le2 = k.characteristic_length_sq(r, z);
        let transit = (le2 * rho * c.inv_m_mod).sqrt();
        let c_le = le2 / transit;
        let dkk = d[0] + d[1] + d[2];
        let mut qbv = bulk_viscosity(rho, c_le, le2, dkk, b1, b2);
        if c.bulk_viscosity_in_expansion {
            qbv += bulk_viscosity_in_expansion(rho, c_le, dkk, b1);
        }
        // stiffness-proportional (Rayleigh β) damping of the elastic strain rate, β C:(D − Dᵖ) =
        // β σ̇ (the objective stress rate after the return), β = ξ L / c (ξ of critical at the
        // element's own frequency ω ≈ 2c/L): it damps element-scale waves but not plastic flow,
        // where β C:D would add a viscous stress ξ ρ c L D of the order of the yield stress
        let beta_h = c.xi_k * transit * inv_h;
        let sig = [
            s[0] - qbv + beta_h * (s[0] - rotated[0]),
            s[1] - qbv + beta_h * (s[1] - rotated[1]),
            s[2] - qbv + beta_h * (s[2] - rotated[2]),
            s[3] + beta_h * (s[3] - rotated[3]),
        ];
        (sig, transit, dkk)
    }

    /// Advances element e's hourglass resisting forces over `h` s from its nodes' velocities
    /// `(vr, vz)` along the hourglass vector `gam` (Flanagan–Belytschko stiffness control, Q̇ = k q,
    /// their energy capped at `FemOptions::hourglass_energy_cap` of the element's elastic energy
    /// once the outlet is open) and returns them, N/rad; each node a then takes −Q γ_a.
    #[inline(always)]
    fn update_hourglass(
        &mut self,
        e: usize,
        k: &Kinematics,
        gam: &[f64; 4],
        h: f64,
        (vr, vz): (&[f64; 4], &[f64; 4]),
        c: &StepConstants,
    ) -> (f64, f64) {
        let m_mod = c.m_mod;
        let mut qr = 0.0;
        let mut qz = 0.0;
        for a in 0..4 {
            qr += gam[a] * vr[a];
            qz += gam[a] * vz[a];
        }
        let kh = k.hourglass_stiffness(c.kappa, m_mod);
        let hgs = &mut self.elements.hg[e];
        hgs[0] += h * kh * qr;
        hgs[1] += h * kh * qz;
        // keep the hourglass energy ½|Q|²/k below `hourglass_energy_cap` of the element's
        // elastic energy: where material streams through an Eulerian element the stiffness
        // history would otherwise grow without bound
        if c.hg_cap.is_finite() {
            let vol = k.volume();
            let e_el =
                vol * self.mat.elastic_energy_density(&self.elements.stress[e]) + 1e-12 * m_mod * vol * 1e-6;
            // ½|Q|²/k > cap e_el, multiplied out by k (k > 0 wherever Q is not zero)
            let q2 = 0.5 * (hgs[0] * hgs[0] + hgs[1] * hgs[1]);
            let allowed = c.hg_cap * e_el * kh;
            if q2 > allowed {
                let f = (allowed / q2).sqrt();
                hgs[0] *= f;
                hgs[1] *= f;
            }
        }
        (hgs[0], hgs[1])
    }
}

/// Integrates node n of `nodes` over `dt` seconds (velocity, mass-proportional damping by the
/// factor `damp`, the `walls`' contact, position); the side wall's contact forces count `w` fine
/// steps into the `probes`' rows of `mesh`, the insert's and the rigid surfaces' support into
/// `sums`.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn update_node(
    nodes: &mut NodeState,
    walls: &Boundaries,
    probes: &mut ProbeState,
    mesh: &Mesh,
    n: usize,
    (dt, w, damp): (f64, f64, f64),
    c: &StepConstants,
    sums: &mut StepSums,
) {
    let m = nodes.mass[n];
    // a node of emptied cells (the cavity under an insert drained by the remap) can keep a
    // subnormal mass: dt / m then overflows to infinity, so it stays put like a massless one
    if m < f64::MIN_POSITIVE {
        return;
    }
    let mi = nodes.imass[n];
    // mass-proportional damping acts on the velocity the node has, not on the force's
    // increment: at rest the contacts then take the whole force (damping the increment too
    // measured the walls' load low by the factor 1/(1 + η h))
    let dt_mi = dt / mi;
    let mut vn = [nodes.v[n][0] * damp + dt_mi * nodes.f[n][0], nodes.v[n][1] * damp + dt_mi * nodes.f[n][1]];
    let role = nodes.role[n];
    if role & AXIS != 0 {
        vn[0] = 0.0;
    }
    let free_vz = vn[1];
    let contact = walls.contact(role, nodes.x[n], &mut vn, nodes.v[n], mi, dt);
    if let Some(cf) = contact.wall {
        let j = n / (mesh.nr + 1);
        if j <= mesh.nz {
            probes.add_wall_contact(j, w * cf.normal, w * cf.shear, cf.slip);
        }
    }
    if let Some(dvz) = contact.insert_dvz {
        // the insert takes what the contact takes from the node
        sums.insert_z -= mi * dvz * c.inv_fine_dt;
    }
    if role & AXIS != 0 {
        vn[0] = 0.0;
    }
    let open_outlet_node = role & OUTLET != 0 && walls.outlet_open();
    if !open_outlet_node {
        // w / dt: 1 / (the fine step)
        sums.support += mi * (vn[1] - free_vz) * c.inv_fine_dt;
    }
    let v2 = vn[0] * vn[0] + vn[1] * vn[1];
    // the largest, or NaN once any is (f64::max would drop a NaN, and the step's divergence
    // check with it)
    let vmax2 = if open_outlet_node { &mut sums.vmax2_outlet } else { &mut sums.vmax2 };
    if v2.is_nan() || v2 > *vmax2 {
        *vmax2 = v2;
    }
    nodes.v[n] = vn;
    nodes.x[n][0] += dt * vn[0];
    nodes.x[n][1] += dt * vn[1];
}

/// Fine steps taken without subcycling after a cycle in which an element's stable step fell below
/// the step in use.
const SINGLE_STEPS_AFTER_OVERSHOOT: u32 = 64;

/// Subcycle overshoots after which a run takes single steps only.
const OVERSHOOTS_BEFORE_SINGLE_STEPPING: u64 = 100;

/// What a step accumulates over its elements and nodes.
#[derive(Default)]
struct StepSums {
    dt_min: f64,
    dt_arg: usize,
    dt_dkk: f64,
    updates: u64,
    disconnected: u64,
    /// Elements over an emptied cell that carried no stress.
    ceilings: u64,
    insert_z: f64,
    support: f64,
    /// Largest squared speed of the solid's nodes and of the (prescribed) outlet nodes, m²/s².
    vmax2: f64,
    vmax2_outlet: f64,
}
