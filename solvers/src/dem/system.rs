//! The particle system: bodies, walls, periodic wedge, contact history, and one time step
//! (velocity Verlet, forces gathered per body in parallel).

use rayon::prelude::*;

use super::broad_phase::{CellGrid, CellList, Neighbour};
use super::clump::BodyTemplate;
use super::contact::ContactLaw;
use super::contact_state::{Accumulator, History, OverlapStats, WALL_PARTNER, WallHit, key};
use super::counters::DemCounters;
use super::force_loop::{ForceLoop, PairSlots};
use super::math::{Quat, QuatExt, V3, V3Ext};
use super::walls::{WallKind, WallSegment};
use crate::scene::RollingModel;

/// Mutable views of disjoint ranges of one slice, handed out to parallel tasks (each body owns
/// the contiguous range of its pairs in the half list).
struct Ranges<'a, T> {
    ptr: *mut T,
    len: usize,
    _slice: std::marker::PhantomData<&'a mut [T]>,
}

// SAFETY: a `Ranges` only hands out `&mut [T]` for ranges its callers keep disjoint.
unsafe impl<T: Send> Sync for Ranges<'_, T> {}

impl<'a, T> Ranges<'a, T> {
    fn new(s: &'a mut [T]) -> Self {
        Ranges { ptr: s.as_mut_ptr(), len: s.len(), _slice: std::marker::PhantomData }
    }
    /// Elements `a..b`.
    ///
    /// # Safety
    /// No two live views may overlap.
    #[allow(clippy::mut_from_ref)]
    unsafe fn range(&self, a: usize, b: usize) -> &'a mut [T] {
        assert!(a <= b && b <= self.len, "range {a}..{b} outside 0..{}", self.len);
        // SAFETY: in bounds (asserted), disjoint by the caller's contract.
        unsafe { std::slice::from_raw_parts_mut(self.ptr.add(a), b - a) }
    }
}

/// A rotationally periodic wedge 0 ≤ azimuth < angle about the z axis (docs/numerics.md §2.8).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wedge {
    /// Sector angle Θ, rad.
    pub angle: f64,
    /// Number of sectors in the full circle, 360° / Θ.
    pub sectors: u8,
}

impl Wedge {
    /// A wedge of `deg` degrees; `None` for the full circle (or an angle that does not divide 360°).
    pub fn from_degrees(deg: f64) -> Option<Wedge> {
        let n = (360.0 / deg).round();
        if deg >= 359.999 || n < 2.0 || (360.0 / n - deg).abs() > 1e-6 {
            return None;
        }
        Some(Wedge { angle: deg.to_radians(), sectors: n as u8 })
    }
    #[inline]
    fn cos_sin(&self, k: i64) -> (f64, f64) {
        let a = self.angle * k as f64;
        (a.cos(), a.sin())
    }
    /// Whether the azimuth of `p` lies in [0, Θ] (Θ ≤ 180°), without an arctangent.
    #[inline]
    fn contains(&self, p: V3) -> bool {
        let (c, s) = (self.angle.cos(), self.angle.sin());
        p.y >= 0.0 && s * p.x - c * p.y >= 0.0
    }

    /// Distance (m) in the horizontal plane from a point to the wedge region.
    fn distance_to_region(&self, p: V3) -> f64 {
        if self.contains(p) {
            return 0.0;
        }
        let ray = |a: f64| {
            let (ux, uy) = (a.cos(), a.sin());
            let t = p.x * ux + p.y * uy;
            if t <= 0.0 {
                (p.x * p.x + p.y * p.y).sqrt()
            } else {
                ((p.x - t * ux).powi(2) + (p.y - t * uy).powi(2)).sqrt()
            }
        };
        ray(0.0).min(ray(self.angle))
    }
}

/// Everything the time step needs besides the bodies.
#[derive(Debug, Clone)]
pub struct SystemParams {
    /// Shape and mass properties of every body (all bodies are alike).
    pub template: BodyTemplate,
    /// Contact law between two bodies.
    pub particle_particle: ContactLaw,
    /// Contact law between a body and a wall.
    pub particle_wall: ContactLaw,
    /// Time step, s.
    pub dt: f64,
    /// Gravity, m/s².
    pub gravity: V3,
    /// Verlet skin, m.
    pub skin: f64,
    /// The periodic wedge (`None`: the full circle).
    pub wedge: Option<Wedge>,
    /// Lower corner of the box for the cell grid, m (bodies outside are kept in its border cells).
    pub grid_lo: V3,
    /// Upper corner of the box for the cell grid, m.
    pub grid_hi: V3,
    /// Bodies whose centre falls below this height leave the system and are counted, m.
    pub catch_z: f64,
}

/// A copy of one body's state in the system, as `ParticleSystem::bodies` hands it out.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyState {
    /// The body's slot in the system (changes when a rebuild sorts the bodies by cell).
    pub index: usize,
    /// Persistent body id, 0 for the first body added.
    pub id: u32,
    /// Centre of mass, m.
    pub pos: V3,
    /// Velocity of the centre of mass, m/s.
    pub vel: V3,
    /// Angular velocity in the world frame, rad/s.
    pub omega: V3,
    /// Orientation (body frame → world frame).
    pub quat: Quat,
}

/// The bodies and their state: parallel arrays indexed by body slot, kept in step by the methods
/// (a slot's body is dropped or moved only by a rebuild; read bodies through `bodies` or by slot).
pub struct ParticleSystem {
    /// The step's parameters.
    params: SystemParams,
    /// The walls of revolution.
    walls: Vec<WallSegment>,
    /// Persistent body ids (indices change when bodies are sorted by cell).
    id: Vec<u32>,
    /// Centre of mass of each body, m.
    pos: Vec<V3>,
    /// Velocity of each body's centre of mass, m/s.
    vel: Vec<V3>,
    /// Angular velocity in the world frame, rad/s.
    omega: Vec<V3>,
    /// Angular momentum in the world frame, kg m²/s (clumps only).
    angmom: Vec<V3>,
    /// Orientation of each body (body frame → world frame).
    quat: Vec<Quat>,
    /// Whether each body is still in the system (false once caught below the catch plane).
    active: Vec<bool>,
    acc: Vec<Accumulator>,
    /// Wall-contact histories of the previous step (pair histories live in `pair_hist`).
    hist_old: Vec<Vec<History>>,
    pos_at_build: Vec<V3>,
    /// Half neighbour list (CSR): the pairs each body computes, as their owner.
    own_start: Vec<u32>,
    own: Vec<Neighbour>,
    /// Tangential displacement of every sphere pair of every owned pair (ns² slots per pair,
    /// zero when the spheres do not touch), m.
    pair_hist: Vec<V3>,
    /// EPSD rolling spring of every slot of `pair_hist`, N m (empty for the constant-torque model).
    pair_roll: Vec<V3>,
    /// The reactions each body gathers (CSR into `reaction`), from the pairs its partners own.
    gather_start: Vec<u32>,
    gather: Vec<u32>,
    wall_near: Vec<u32>,
    grid: CellGrid,
    next_id: u32,
    /// Simulated time, s.
    time: f64,
    /// Steps, neighbour-list builds, bodies added and caught.
    counters: DemCounters,
    /// Mass of the bodies that have left below the catch plane, kg (modelled sector).
    caught_mass: f64,
    /// Set before a step to collect wall hits and overlap statistics on it.
    sample: bool,
    sphere_pos: Vec<V3>,
    /// The force and torque each owned pair leaves for its partner (partner's frame), N, N m.
    reaction: Vec<(V3, V3)>,
    /// Rotation (cos, sin) of each periodic image of the wedge (the identity alone without one).
    image_rot: Vec<(f64, f64)>,
}

impl ParticleSystem {
    /// An empty system with `params` and `walls` (bodies are added by `add_body`).
    pub fn new(params: SystemParams, walls: Vec<WallSegment>) -> Self {
        let cell = 2.0 * params.template.bounding_radius + params.skin;
        let grid = CellGrid::new(params.grid_lo, params.grid_hi, cell);
        let image_rot = params
            .wedge
            .map(|w| (0..w.sectors as i64).map(|k| w.cos_sin(k)).collect())
            .unwrap_or_else(|| vec![(1.0, 0.0)]);
        ParticleSystem {
            params,
            walls,
            id: Vec::new(),
            pos: Vec::new(),
            vel: Vec::new(),
            omega: Vec::new(),
            angmom: Vec::new(),
            quat: Vec::new(),
            active: Vec::new(),
            acc: Vec::new(),
            hist_old: Vec::new(),
            pos_at_build: Vec::new(),
            own_start: vec![0],
            own: Vec::new(),
            pair_hist: Vec::new(),
            pair_roll: Vec::new(),
            gather_start: vec![0],
            gather: Vec::new(),
            wall_near: Vec::new(),
            grid,
            next_id: 0,
            time: 0.0,
            counters: DemCounters::default(),
            caught_mass: 0.0,
            sample: false,
            sphere_pos: Vec::new(),
            reaction: Vec::new(),
            image_rot,
        }
    }

    /// Adds a body at `pos` with orientation `quat`, velocity `vel` and angular velocity `omega`.
    pub fn add_body(&mut self, pos: V3, quat: Quat, vel: V3, omega: V3) {
        self.id.push(self.next_id);
        self.next_id += 1;
        self.counters.body_added();
        self.pos.push(pos);
        self.vel.push(vel);
        self.omega.push(omega);
        let t = &self.params.template;
        let body = quat.rotate_inv(omega);
        let l = quat.rotate(V3::new(body.x * t.inertia.x, body.y * t.inertia.y, body.z * t.inertia.z));
        self.angmom.push(l);
        self.quat.push(quat);
        self.active.push(true);
        self.acc.push(Accumulator::default());
        self.hist_old.push(Vec::new());
        self.pos_at_build.push(V3::new(f64::INFINITY, 0.0, 0.0));
    }

    /// The step's parameters.
    pub fn params(&self) -> &SystemParams {
        &self.params
    }

    /// Sets gravity, m/s² (the calibration's compaction steps it up and back).
    pub fn set_gravity(&mut self, gravity: V3) {
        self.params.gravity = gravity;
    }

    /// The walls of revolution.
    pub fn walls(&self) -> &[WallSegment] {
        &self.walls
    }

    /// Opens the outlet: every gate segment stops touching the bodies.
    pub fn open_gate(&mut self) {
        for w in &mut self.walls {
            if w.kind == WallKind::Gate {
                w.active = false;
            }
        }
    }

    /// Every body still in the system, in slot order.
    pub fn bodies(&self) -> impl Iterator<Item = BodyState> + '_ {
        (0..self.pos.len()).filter(|&i| self.active[i]).map(|i| BodyState {
            index: i,
            id: self.id[i],
            pos: self.pos[i],
            vel: self.vel[i],
            omega: self.omega[i],
            quat: self.quat[i],
        })
    }

    /// The slot of the body with id `id`, if it is still in the system.
    pub fn index_of(&self, id: u32) -> Option<usize> {
        (0..self.id.len()).find(|&i| self.id[i] == id && self.active[i])
    }

    /// Centre of mass of the body in slot `i`, m.
    pub fn position(&self, i: usize) -> V3 {
        self.pos[i]
    }

    /// Velocity of the body in slot `i`, m/s.
    pub fn velocity(&self, i: usize) -> V3 {
        self.vel[i]
    }

    /// Simulated time, s.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// What the system has counted: steps, neighbour-list builds, bodies added and caught.
    pub fn counters(&self) -> &DemCounters {
        &self.counters
    }

    /// The counters, for the solver's own events (the fill's layers).
    pub(super) fn counters_mut(&mut self) -> &mut DemCounters {
        &mut self.counters
    }

    /// Mass of the bodies that have left below the catch plane so far, kg (modelled sector).
    pub fn caught_mass(&self) -> f64 {
        self.caught_mass
    }

    /// Whether the next steps collect wall hits and overlap statistics (`sampled`).
    pub fn set_sampling(&mut self, on: bool) {
        self.sample = on;
    }

    /// Number of bodies still in the system.
    pub fn len(&self) -> usize {
        self.active.iter().filter(|a| **a).count()
    }

    /// Whether no body is left in the system.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Kinetic energy (translation + rotation) of the bodies in the system, J.
    pub fn kinetic_energy(&self) -> f64 {
        let t = &self.params.template;
        (0..self.pos.len())
            .filter(|&i| self.active[i])
            .map(|i| {
                let w = self.quat[i].rotate_inv(self.omega[i]);
                0.5 * t.mass * self.vel[i].norm2()
                    + 0.5 * (t.inertia.x * w.x * w.x + t.inertia.y * w.y * w.y + t.inertia.z * w.z * w.z)
            })
            .sum()
    }

    /// Wall hits and overlap statistics of the last sampled step.
    pub fn sampled(&self) -> (Vec<WallHit>, OverlapStats) {
        let mut hits = Vec::new();
        let mut s = OverlapStats::default();
        for a in &self.acc {
            hits.extend_from_slice(&a.wall_hits);
            s.sum_ratio += a.stats.sum_ratio;
            s.contacts += a.stats.contacts;
            s.max_ratio = s.max_ratio.max(a.stats.max_ratio);
        }
        (hits, s)
    }

    /// Adds every body pair's share of the vertical stress of the last force computation to
    /// `section`: f_z l_z (N m = Pa m³, compression positive) at the pair's mid-height, f the
    /// pair's force on its owner and l the branch from the partner's centre to the owner's
    /// (Love–Weber, σ = (1/V) Σ f ⊗ l; for clumps the pair's summed force between the body
    /// centres, which gives the same sum). A rotation about the axis (a periodic image) changes
    /// neither f_z nor l_z. Wall contacts are left out: their branch is horizontal on the
    /// cylinder, so only the floor's and the hopper's bands lack their share.
    pub fn add_vertical_stress(&self, section: &mut crate::probes::SectionStress) {
        for (i, e) in self.listed_pairs() {
            let j = self.own[e].index as usize;
            // the reaction is the force on the partner: the owner's is its opposite
            let f_z = -self.reaction[e].0.z;
            if f_z == 0.0 || !self.active[j] {
                continue;
            }
            let (zi, zj) = (self.pos[i].z, self.pos[j].z);
            section.add(0.5 * (zi + zj), f_z * (zi - zj));
        }
    }

    /// The half neighbour list's entries of the active owners, in list order: (owner, entry),
    /// the entry indexing `own` and `reaction` (the partner may be inactive: callers check).
    fn listed_pairs(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        let listed = self.own_start.len().saturating_sub(1).min(self.pos.len());
        (0..listed).filter(|&i| self.active[i]).flat_map(move |i| {
            (self.own_start[i] as usize..self.own_start[i + 1] as usize).map(move |e| (i, e))
        })
    }

    /// Adds every body pair's f ⊗ l of the last force computation to `grid` at the pair's
    /// midpoint (`dem::stress`), f the force on the owner, l the branch from the partner's centre
    /// (in the owner's frame: a periodic image turned back) to the owner's. Wall contacts are
    /// left out.
    pub fn add_pair_stress(&self, grid: &mut super::stress::StressGrid) {
        for (i, e) in self.listed_pairs() {
            let n = self.own[e];
            let j = n.index as usize;
            let f_partner = self.reaction[e].0;
            if f_partner == V3::ZERO || !self.active[j] {
                continue;
            }
            let (c, s) = self.image_rot[n.image as usize];
            let (xj, f) = (self.pos[j].rot_z(c, s), -f_partner.rot_z(c, s));
            let xi = self.pos[i];
            grid.add_pair((xi + xj) * 0.5, f, xi - xj);
        }
        grid.count_sample();
    }

    /// Contact force currently on each body (N), for tests.
    pub fn forces(&self) -> Vec<V3> {
        self.acc.iter().map(|a| a.force).collect()
    }

    /// World positions of the spheres of body `i`, m.
    pub fn sphere_centres(&self, i: usize) -> impl Iterator<Item = V3> + '_ {
        let (p, q) = (self.pos[i], self.quat[i]);
        self.params.template.centres.iter().map(move |c| p + q.rotate(*c))
    }

    /// Neighbour list rebuild: periodic wrap, removal of caught bodies, sort by cell, lists.
    #[inline(never)]
    fn rebuild(&mut self) {
        let resort = (self.counters.rebuilds() + 1) % 16 == 1;
        self.counters.rebuilt(resort);
        self.stash_pair_histories();
        if let Some(w) = self.params.wedge {
            self.wrap_into_wedge(w);
        }
        if resort {
            self.compact_by_cell();
        }
        self.pos_at_build = self.pos.clone();
        let (own_start, own, gather_start, gather) = self.pair_lists();
        let (pair_hist, pair_roll) = self.restore_pair_histories(&own_start, &own);
        self.reaction = vec![(V3::ZERO, V3::ZERO); own.len()];
        self.own_start = own_start;
        self.own = own;
        self.pair_hist = pair_hist;
        self.pair_roll = pair_roll;
        self.gather_start = gather_start;
        self.gather = gather;
        self.wall_near = self.near_walls();
    }

    /// Pair histories from their slots into each owner's keyed list (walls are there already), so
    /// that they survive the renumbering of the pairs.
    fn stash_pair_histories(&mut self) {
        let ns = self.params.template.centres.len();
        let ns2 = ns * ns;
        let listed = self.own_start.len().saturating_sub(1).min(self.pos.len());
        let (own_start, own, id) = (&self.own_start, &self.own, &self.id);
        let (pair_hist, pair_roll) = (&self.pair_hist, &self.pair_roll);
        self.acc[..listed].par_iter_mut().enumerate().for_each(|(i, acc)| {
            for e in own_start[i] as usize..own_start[i + 1] as usize {
                let n = own[e];
                for ab in 0..ns2 {
                    let d = pair_hist[e * ns2 + ab];
                    let m_roll = pair_roll.get(e * ns2 + ab).copied().unwrap_or(V3::ZERO);
                    if d != V3::ZERO || m_roll != V3::ZERO {
                        let k = key(id[n.index as usize] as u64, n.image, ab / ns, ab % ns);
                        acc.hist.push(History { key: k, delta_t: d, m_roll });
                    }
                }
            }
        });
    }

    /// Rotational periodicity: brings every body back into [0, Θ), rotating its state and its
    /// contacts' springs, and re-keys the contacts that now cross the cut.
    fn wrap_into_wedge(&mut self, w: Wedge) {
        let mut wrap_by_id = vec![0i64; self.next_id as usize];
        for i in 0..self.pos.len() {
            if w.contains(self.pos[i]) {
                continue;
            }
            let phi = self.pos[i].y.atan2(self.pos[i].x);
            let k = -(phi / w.angle).floor() as i64;
            if k != 0 && self.active[i] {
                let (c, s) = w.cos_sin(k);
                self.pos[i] = self.pos[i].rot_z(c, s);
                self.vel[i] = self.vel[i].rot_z(c, s);
                self.omega[i] = self.omega[i].rot_z(c, s);
                self.angmom[i] = self.angmom[i].rot_z(c, s);
                let qz = Quat::from_axis_angle(V3::new(0.0, 0.0, 1.0), w.angle * k as f64);
                self.quat[i] = (qz * self.quat[i]).normalize();
                for h in &mut self.acc[i].hist {
                    h.delta_t = h.delta_t.rot_z(c, s);
                    h.m_roll = h.m_roll.rot_z(c, s);
                }
                wrap_by_id[self.id[i] as usize] = k;
            }
        }
        // Contact keys follow the pair across the cut: image k' = k + w_i − w_j (mod sectors).
        let n = w.sectors as i64;
        for i in 0..self.pos.len() {
            let wi = wrap_by_id[self.id[i] as usize];
            for h in &mut self.acc[i].hist {
                let partner = h.key >> 32;
                if partner == WALL_PARTNER {
                    continue;
                }
                let wj = wrap_by_id[partner as usize];
                if wi == 0 && wj == 0 {
                    continue;
                }
                let image = ((h.key >> 16) & 0xFF) as i64;
                let new_image = (image + wi - wj).rem_euclid(n) as u8;
                h.key = key(partner, new_image, ((h.key >> 8) & 0xFF) as usize, (h.key & 0xFF) as usize);
            }
        }
    }

    /// Drops the caught bodies and sorts the rest by cell, for memory locality.
    fn compact_by_cell(&mut self) {
        let mut order: Vec<(usize, usize)> = (0..self.pos.len())
            .filter(|&i| self.active[i])
            .map(|i| (self.grid.index(self.grid.coords(self.pos[i])), i))
            .collect();
        order.sort_unstable();
        let perm: Vec<usize> = order.into_iter().map(|(_, i)| i).collect();
        macro_rules! permute {
            ($v:expr) => {
                $v = perm.iter().map(|&i| $v[i]).collect()
            };
        }
        permute!(self.id);
        permute!(self.pos);
        permute!(self.vel);
        permute!(self.omega);
        permute!(self.angmom);
        permute!(self.quat);
        let mut acc = std::mem::take(&mut self.acc);
        self.acc = perm.iter().map(|&i| std::mem::take(&mut acc[i])).collect();
        let mut old = std::mem::take(&mut self.hist_old);
        self.hist_old = perm.iter().map(|&i| std::mem::take(&mut old[i])).collect();
        self.active = vec![true; perm.len()];
    }

    /// The cell list with the periodic images near the cut planes, the pairs each body owns
    /// (CSR: start, pairs) and the reactions each body gathers (CSR: start, pair slots).
    #[allow(clippy::type_complexity)]
    fn pair_lists(&self) -> (Vec<u32>, Vec<Neighbour>, Vec<u32>, Vec<u32>) {
        let range = 2.0 * self.params.template.bounding_radius + self.params.skin;
        let active = &self.active;
        let mut items: Vec<(V3, Neighbour)> = self
            .pos
            .iter()
            .enumerate()
            .filter(|(i, _)| active[*i])
            .map(|(i, p)| (*p, Neighbour { index: i as u32, image: 0 }))
            .collect();
        if let Some(w) = self.params.wedge {
            for k in 1..w.sectors as i64 {
                let (c, s) = w.cos_sin(k);
                for (i, p) in self.pos.iter().enumerate() {
                    if !active[i] {
                        continue;
                    }
                    let q = p.rot_z(c, s);
                    if w.distance_to_region(q) < range {
                        items.push((q, Neighbour { index: i as u32, image: k as u8 }));
                    }
                }
            }
        }
        let cells = CellList::build(&self.grid, &items);
        // Each pair is computed once, by its owner (lower id; for a body and its own images the
        // lower image, and the half-turn image by the body itself), which leaves the reaction
        // for the partner to gather: half the contact work, no writes to other bodies, the same
        // sums for any thread count.
        let sectors = self.params.wedge.map(|w| w.sectors as u32).unwrap_or(1);
        let ids = &self.id;
        let n_bodies = self.pos.len();
        let owns = |i: usize, n: Neighbour| {
            let j = n.index as usize;
            let back = if n.image == 0 { 0 } else { sectors as u8 - n.image };
            ids[i] < ids[j] || (ids[i] == ids[j] && n.image <= back)
        };
        let (own_start, own) = cells.neighbours(&self.grid, &self.pos, &self.active, range, owns);
        // The partner of each owned pair gathers its reaction (not the half-turn self image,
        // whose reaction is the periodic copy of the force itself).
        let gathers = |i: usize, n: &Neighbour| !(n.index as usize == i && n.image as u32 * 2 == sectors);
        let mut count = vec![0u32; n_bodies + 1];
        for (i, w) in own_start.windows(2).enumerate() {
            for n in own[w[0] as usize..w[1] as usize].iter().filter(|n| gathers(i, n)) {
                count[n.index as usize + 1] += 1;
            }
        }
        for i in 0..n_bodies {
            count[i + 1] += count[i];
        }
        let mut fill = count.clone();
        let mut gather = vec![0u32; count[n_bodies] as usize];
        for (i, w) in own_start.windows(2).enumerate() {
            for (e, n) in own[w[0] as usize..w[1] as usize].iter().enumerate().filter(|(_, n)| gathers(i, n))
            {
                let j = n.index as usize;
                gather[fill[j] as usize] = w[0] + e as u32;
                fill[j] += 1;
            }
        }
        let gather_start = count;
        (own_start, own, gather_start, gather)
    }

    /// Pair histories back from the keyed lists into the slots of the new pairs `own`: the
    /// tangential and EPSD springs (the keyed lists keep the walls').
    fn restore_pair_histories(&mut self, own_start: &[u32], own: &[Neighbour]) -> (Vec<V3>, Vec<V3>) {
        let ns = self.params.template.centres.len();
        let ns2 = ns * ns;
        let n_bodies = self.pos.len();
        let mut pair_hist = vec![V3::ZERO; own.len() * ns2];
        let epsd = self.params.particle_particle.rolling == RollingModel::Epsd;
        let mut pair_roll = vec![V3::ZERO; if epsd { own.len() * ns2 } else { 0 }];
        {
            let (slots, rolls) = (Ranges::new(&mut pair_hist), Ranges::new(&mut pair_roll));
            let id = &self.id;
            self.acc[..n_bodies].par_iter_mut().enumerate().for_each(|(i, acc)| {
                let hist = &mut acc.hist;
                if hist.is_empty() {
                    return;
                }
                let (a, b) = (own_start[i] as usize * ns2, own_start[i + 1] as usize * ns2);
                // SAFETY: own_start is non-decreasing, so the bodies' slot ranges are disjoint.
                let (slot, roll) =
                    unsafe { (slots.range(a, b), if epsd { rolls.range(a, b) } else { rolls.range(0, 0) }) };
                for (l, n) in own[own_start[i] as usize..own_start[i + 1] as usize].iter().enumerate() {
                    for ab in 0..ns2 {
                        let k = key(id[n.index as usize] as u64, n.image, ab / ns, ab % ns);
                        if let Some(h) = hist.iter().find(|h| h.key == k) {
                            slot[l * ns2 + ab] = h.delta_t;
                            if epsd {
                                roll[l * ns2 + ab] = h.m_roll;
                            }
                        }
                    }
                }
                hist.retain(|h| h.key >> 32 == WALL_PARTNER);
            });
        }
        (pair_hist, pair_roll)
    }

    /// The walls within reach of each body, as a bit mask over the wall list.
    fn near_walls(&self) -> Vec<u32> {
        let reach = self.params.template.bounding_radius + 0.5 * self.params.skin;
        let (walls, skin) = (&self.walls, self.params.skin);
        self.pos
            .par_iter()
            .map(|p| {
                walls.iter().enumerate().fold(0u32, |m, (w, seg)| {
                    if seg.distance(*p) < reach + 0.5 * skin { m | (1 << w) } else { m }
                })
            })
            .collect()
    }

    #[inline(never)]
    fn needs_rebuild(&self) -> bool {
        let half2 = (0.5 * self.params.skin).powi(2);
        self.own_start.len() != self.pos.len() + 1
            || self
                .pos
                .par_iter()
                .zip(&self.pos_at_build)
                .zip(&self.active)
                .any(|((p, b), a)| *a && (*p - *b).norm2() > half2)
    }

    /// Forces and torques on every body from contacts, walls and gravity.
    pub fn compute_forces(&mut self) {
        if self.needs_rebuild() {
            self.rebuild();
        }
        let t = &self.params.template;
        let ns_all = t.centres.len();
        // World positions of every body's spheres, once per step (clumps only).
        if !t.is_sphere() {
            let (pos, quat, centres) = (&self.pos, &self.quat, &t.centres);
            self.sphere_pos.resize(pos.len() * ns_all, V3::ZERO);
            self.sphere_pos.par_chunks_mut(ns_all).enumerate().for_each(|(i, out)| {
                for (o, c) in out.iter_mut().zip(centres) {
                    *o = pos[i] + quat[i].rotate(*c);
                }
            });
        }
        let epsd = !self.pair_roll.is_empty();
        let forces = ForceLoop {
            template: &self.params.template,
            particle_particle: &self.params.particle_particle,
            particle_wall: &self.params.particle_wall,
            dt: self.params.dt,
            gravity: self.params.gravity,
            pos: &self.pos,
            vel: &self.vel,
            omega: &self.omega,
            active: &self.active,
            sphere_pos: &self.sphere_pos,
            own_start: &self.own_start,
            own: &self.own,
            walls: &self.walls,
            wall_near: &self.wall_near,
            rot: &self.image_rot,
            m_pair: 0.5 * t.mass,
            i_min: t.inertia.x.min(t.inertia.y).min(t.inertia.z),
            sample: self.sample,
            epsd,
        };
        // Each body's owned pairs: their reaction slots and their sphere-pair history slots.
        let ns2 = ns_all * ns_all;
        let own_start = &self.own_start;
        let reaction = Ranges::new(&mut self.reaction);
        let (pair_hist, pair_roll) = (Ranges::new(&mut self.pair_hist), Ranges::new(&mut self.pair_roll));
        self.acc.par_iter_mut().zip(self.hist_old.par_iter_mut()).enumerate().for_each(|(i, (acc, old))| {
            // last step's wall histories become `old`; this step's are written into acc.hist
            std::mem::swap(&mut acc.hist, old);
            let (a, b) = (own_start[i] as usize, own_start[i + 1] as usize);
            // SAFETY: own_start is non-decreasing, so the ranges of different bodies are disjoint.
            let slots = unsafe {
                PairSlots {
                    react: reaction.range(a, b),
                    hist: pair_hist.range(a * ns2, b * ns2),
                    roll: if epsd { pair_roll.range(a * ns2, b * ns2) } else { pair_roll.range(0, 0) },
                }
            };
            match ns_all {
                // the sphere and three-sphere bodies get their own compiled loops
                1 => forces.body(i, acc, old, slots, 1),
                3 => forces.body(i, acc, old, slots, 3),
                ns => forces.body(i, acc, old, slots, ns),
            }
        });
        self.gather_reactions();
    }

    /// Adds to each body the reactions of the pairs it does not own, in list order.
    #[cfg_attr(feature = "split-kernels", inline(never))]
    fn gather_reactions(&mut self) {
        let (gather_start, gather, reaction, active) =
            (&self.gather_start, &self.gather, &self.reaction, &self.active);
        self.acc.par_iter_mut().enumerate().for_each(|(i, acc)| {
            if !active[i] {
                return;
            }
            for &g in &gather[gather_start[i] as usize..gather_start[i + 1] as usize] {
                let (f, t) = reaction[g as usize];
                acc.force += f;
                acc.torque += t;
            }
        });
    }

    /// Half a velocity kick: v += dt/2 F/m, and the rotational counterpart.
    #[cfg_attr(feature = "split-kernels", inline(never))]
    fn half_kick(&mut self) {
        let t = &self.params.template;
        let h = 0.5 * self.params.dt;
        let inv_m = 1.0 / t.mass;
        let is_sphere = t.is_sphere();
        let inertia = t.inertia;
        let acc = &self.acc;
        self.vel
            .par_iter_mut()
            .zip(self.omega.par_iter_mut())
            .zip(self.angmom.par_iter_mut())
            .zip(self.quat.par_iter())
            .enumerate()
            .for_each(|(i, (((v, w), l), q))| {
                *v += acc[i].force * (h * inv_m);
                if is_sphere {
                    *w += acc[i].torque * (h / inertia.x);
                } else {
                    *l += acc[i].torque * h;
                    let lb = q.rotate_inv(*l);
                    *w = q.rotate(V3::new(lb.x / inertia.x, lb.y / inertia.y, lb.z / inertia.z));
                }
            });
    }

    /// Drift: x += dt v; orientation turned by ω dt (exact rotation about ω).
    #[cfg_attr(feature = "split-kernels", inline(never))]
    fn drift(&mut self) {
        let dt = self.params.dt;
        let is_sphere = self.params.template.is_sphere();
        let inertia = self.params.template.inertia;
        self.pos
            .par_iter_mut()
            .zip(self.vel.par_iter())
            .zip(self.quat.par_iter_mut())
            .zip(self.omega.par_iter_mut())
            .zip(self.angmom.par_iter())
            .for_each(|((((x, v), q), w), l)| {
                *x += *v * dt;
                if !is_sphere {
                    // Rotate by the mid-step angular velocity (from L in the half-turned frame).
                    let half = (Quat::from_rotation_vector(*w * (0.5 * dt)) * *q).normalize();
                    let lb = half.rotate_inv(*l);
                    let wm = half.rotate(V3::new(lb.x / inertia.x, lb.y / inertia.y, lb.z / inertia.z));
                    *q = (Quat::from_rotation_vector(wm * dt) * *q).normalize();
                    let lb = q.rotate_inv(*l);
                    *w = q.rotate(V3::new(lb.x / inertia.x, lb.y / inertia.y, lb.z / inertia.z));
                }
            });
    }

    /// One velocity-Verlet step (as LIGGGHTS `nve/sphere`): kick, drift, forces, kick.
    pub fn step(&mut self) {
        // On a pool thread the step's parallel loops start without a hand-over each.
        rayon::scope(|_| self.step_on_worker());
    }

    fn step_on_worker(&mut self) {
        if self.counters.steps() == 0 && self.own_start.len() != self.pos.len() + 1 {
            self.compute_forces();
        }
        self.half_kick();
        self.drift();
        // Bodies below the catch plane leave and are counted.
        let catch = self.params.catch_z;
        for i in 0..self.pos.len() {
            if self.active[i] && self.pos[i].z < catch {
                self.active[i] = false;
                // Parked far away (no contacts) until the next rebuild drops it.
                self.pos[i] = V3::new(0.0, 0.0, -1.0e6 - i as f64);
                self.vel[i] = V3::ZERO;
                self.counters.body_caught();
                self.caught_mass += self.params.template.mass;
            }
        }
        self.compute_forces();
        self.half_kick();
        self.counters.step(self.sample);
        self.time += self.params.dt;
    }
}
