//! One body's share of a step's contact forces: the pairs it owns (sphere–sphere or clump
//! sphere pairs, in any periodic image), its wall contacts and gravity, with the reactions it
//! leaves for its partners (docs/numerics.md §2.2–§2.8).

use super::broad_phase::Neighbour;
use super::clump::BodyTemplate;
use super::contact::{ContactLaw, hertz_mindlin, rolling_resistance};
use super::contact_state::{Accumulator, History, OverlapStats, WALL_PARTNER, WallHit, key};
use super::math::{V3, V3Ext};
use super::walls::WallSegment;

/// What every body's force computation reads on one step: the bodies' state, the neighbour and
/// wall lists of the last rebuild, and the constants of the contact laws.
pub(super) struct ForceLoop<'a> {
    /// Shape and mass properties of every body.
    pub template: &'a BodyTemplate,
    /// Contact law between two bodies.
    pub particle_particle: &'a ContactLaw,
    /// Contact law between a body and a wall.
    pub particle_wall: &'a ContactLaw,
    /// Time step, s.
    pub dt: f64,
    /// Gravity, m/s².
    pub gravity: V3,
    pub pos: &'a [V3],
    pub vel: &'a [V3],
    pub omega: &'a [V3],
    pub active: &'a [bool],
    /// World positions of every body's spheres (clumps; empty for spheres).
    pub sphere_pos: &'a [V3],
    /// Owned pairs of each body (CSR).
    pub own_start: &'a [u32],
    pub own: &'a [Neighbour],
    pub walls: &'a [WallSegment],
    /// Walls within reach of each body (bit mask over `walls`).
    pub wall_near: &'a [u32],
    /// Rotation (cos, sin) of each periodic image.
    pub rot: &'a [(f64, f64)],
    /// Effective mass of a particle pair, kg (two equal bodies: half a body's mass).
    pub m_pair: f64,
    /// A body's smallest principal moment of inertia, kg m².
    pub i_min: f64,
    /// Whether this step collects wall hits and overlap statistics.
    pub sample: bool,
    /// Whether the rolling law keeps an EPSD spring per contact.
    pub epsd: bool,
}

/// A body's slots of the step's per-pair arrays: the reactions it leaves for its partners, and the
/// tangential and rolling springs of its sphere pairs.
pub(super) struct PairSlots<'s> {
    pub react: &'s mut [(V3, V3)],
    pub hist: &'s mut [V3],
    pub roll: &'s mut [V3],
}

impl ForceLoop<'_> {
    /// Rolling inertia of a body about a contact at lever `r`, kg m²: its smallest principal moment
    /// plus m r² (Ai et al. 2011, Powder Technol. 206:269, eq. 17).
    #[inline(always)]
    fn i_roll(&self, r: f64) -> f64 {
        self.i_min + self.template.mass * r * r
    }

    /// Equivalent rolling inertia of a sphere pair, kg m² (Ai et al. 2011, eq. 17).
    #[inline(always)]
    fn inertia_pair(&self, ra: f64, rb: f64) -> f64 {
        1.0 / (1.0 / self.i_roll(ra) + 1.0 / self.i_roll(rb))
    }

    /// Position of the partner `n`, turned into its image's frame (most listed pairs are a skin
    /// apart and need nothing more: [`ForceLoop::partner_motion`] only for those in touch).
    #[inline(always)]
    fn partner_pos(&self, n: Neighbour) -> V3 {
        let j = n.index as usize;
        if n.image == 0 {
            self.pos[j]
        } else {
            let (c, s) = self.rot[n.image as usize];
            self.pos[j].rot_z(c, s)
        }
    }

    /// Velocity and angular velocity of the partner `n`, turned into its image's frame.
    #[inline(always)]
    fn partner_motion(&self, n: Neighbour) -> (V3, V3) {
        let j = n.index as usize;
        if n.image == 0 {
            (self.vel[j], self.omega[j])
        } else {
            let (c, s) = self.rot[n.image as usize];
            (self.vel[j].rot_z(c, s), self.omega[j].rot_z(c, s))
        }
    }

    /// Force and torque on body `i` (of `ns` spheres) into `acc`, its wall-contact histories from
    /// `old` into `acc.hist`, and its owned pairs' reactions and springs into `slots`.
    #[cfg_attr(feature = "split-kernels", inline(never))]
    #[cfg_attr(not(feature = "split-kernels"), inline(always))]
    pub fn body(&self, i: usize, acc: &mut Accumulator, old: &[History], slots: PairSlots<'_>, ns: usize) {
        acc.hist.clear();
        acc.wall_hits.clear();
        acc.stats = OverlapStats::default();
        if !self.active[i] {
            acc.force = V3::ZERO;
            acc.torque = V3::ZERO;
            return;
        }
        let t = &self.template;
        let mut f = self.gravity * t.mass;
        let mut tq = V3::ZERO;
        let spheres_i: &[V3] =
            if ns == 1 { std::slice::from_ref(&self.pos[i]) } else { &self.sphere_pos[i * ns..(i + 1) * ns] };
        let PairSlots { react, hist, roll } = slots;
        let e0 = self.own_start[i] as usize;
        for (l, n) in self.own[e0..self.own_start[i + 1] as usize].iter().enumerate() {
            react[l] = if ns == 1 {
                self.sphere_pair(i, *n, acc, (&mut f, &mut tq), &mut hist[l], roll.get_mut(l))
            } else {
                let k = l * ns * ns;
                let springs =
                    (&mut hist[k..k + ns * ns], if self.epsd { &mut roll[k..k + ns * ns] } else { &mut [] });
                self.clump_pair(i, *n, spheres_i, acc, (&mut f, &mut tq), springs, ns)
            };
        }
        let mask = self.wall_near[i];
        if mask != 0 {
            self.wall_contacts(i, mask, spheres_i, old, acc, (&mut f, &mut tq), ns);
        }
        acc.force = f;
        acc.torque = tq;
    }

    /// The contact of sphere `i` with the partner `n` owned by it: adds its force and torque to
    /// `(f, tq)` and returns the reaction in the partner's frame. `roll` is the pair's EPSD spring
    /// (`None` for the constant-torque law).
    #[cfg_attr(feature = "split-kernels", inline(never))]
    #[cfg_attr(not(feature = "split-kernels"), inline(always))]
    fn sphere_pair(
        &self,
        i: usize,
        n: Neighbour,
        acc: &mut Accumulator,
        (f, tq): (&mut V3, &mut V3),
        hist: &mut V3,
        roll: Option<&mut V3>,
    ) -> (V3, V3) {
        let t = self.template;
        let (c, s) = self.rot[n.image as usize];
        let (xi, xj) = (self.pos[i], self.partner_pos(n));
        // Spheres: the body centres are the sphere centres, so the lever arms lie along n.
        let (ra, rb) = (t.radii[0], t.radii[0]);
        let d = xi - xj;
        let dist2 = d.norm2();
        let rs = ra + rb;
        if dist2 >= rs * rs || dist2 == 0.0 {
            *hist = V3::ZERO;
            if let Some(r) = roll {
                *r = V3::ZERO;
            }
            return (V3::ZERO, V3::ZERO);
        }
        let ((vi, wi), (vj, wj)) = ((self.vel[i], self.omega[i]), self.partner_motion(n));
        let dist = dist2.sqrt();
        let nrm = d * (1.0 / dist);
        let overlap = rs - dist;
        // contact point cp = xᵢ − (rₐ − δ/2) n = xⱼ + (r_b − δ/2) n
        let (arm_i, arm_j) = (ra - 0.5 * overlap, rb - 0.5 * overlap);
        let v_rel = (vi - vj) - (wi * arm_i + wj * arm_j).cross(nrm);
        let r_eff = ra * rb / rs;
        let law = self.particle_particle;
        let cf = hertz_mindlin(law, r_eff, self.m_pair, overlap, nrm, v_rel, self.dt, hist);
        let mut no_spring = V3::ZERO;
        let spring = roll.unwrap_or(&mut no_spring);
        let roll =
            rolling_resistance(law, &cf, r_eff, self.inertia_pair(ra, rb), wi - wj, nrm, self.dt, spring);
        // (cp − xᵢ) × F = −arm_i n × Fₜ; the reaction's lever is +arm_j n.
        let nxf = nrm.cross(cf.tangential);
        *f += cf.force;
        *tq += roll - nxf * arm_i;
        let (f_j, t_j) = (-cf.force, -(nxf * arm_j) - roll);
        if self.sample {
            count_overlap(&mut acc.stats, overlap / ra);
        }
        if n.image == 0 { (f_j, t_j) } else { (f_j.rot_z(c, -s), t_j.rot_z(c, -s)) }
    }

    /// Every sphere pair of the clumps `i` (spheres `spheres_i`) and `n`, owned by `i`: adds their
    /// forces and torques to `(f, tq)` and returns the reaction in the partner's frame. `springs`
    /// are the pairs' tangential and EPSD rolling springs, `ns²` each (the second empty for the
    /// constant-torque law).
    #[allow(clippy::too_many_arguments)]
    #[cfg_attr(feature = "split-kernels", inline(never))]
    #[cfg_attr(not(feature = "split-kernels"), inline(always))]
    fn clump_pair(
        &self,
        i: usize,
        n: Neighbour,
        spheres_i: &[V3],
        acc: &mut Accumulator,
        (f, tq): (&mut V3, &mut V3),
        (hist, roll): (&mut [V3], &mut [V3]),
        ns: usize,
    ) -> (V3, V3) {
        let t = self.template;
        let j = n.index as usize;
        let (c, s) = self.rot[n.image as usize];
        let (xi, xj) = (self.pos[i], self.partner_pos(n));
        let (mut f_j, mut t_j) = (V3::ZERO, V3::ZERO);
        // Bodies whose bounding spheres are apart have no sphere pair in touch: their springs are
        // cleared without the ns² tests (the neighbour list reaches a skin beyond touch).
        let reach = 2.0 * t.bounding_radius;
        if (xi - xj).norm2() >= reach * reach {
            hist.fill(V3::ZERO);
            roll.fill(V3::ZERO);
            return (f_j, t_j);
        }
        let ((vi, wi), (vj, wj)) = ((self.vel[i], self.omega[i]), self.partner_motion(n));
        let mut no_spring = V3::ZERO;
        for a in 0..ns {
            let xa = spheres_i[a];
            let ra = t.radii[a];
            for b in 0..ns {
                let xb = if n.image == 0 {
                    self.sphere_pos[j * ns + b]
                } else {
                    self.sphere_pos[j * ns + b].rot_z(c, s)
                };
                let rb = t.radii[b];
                let d = xa - xb;
                let dist2 = d.norm2();
                let rs = ra + rb;
                let k = a * ns + b;
                if dist2 >= rs * rs || dist2 == 0.0 {
                    hist[k] = V3::ZERO;
                    if self.epsd {
                        roll[k] = V3::ZERO;
                    }
                    continue;
                }
                let dist = dist2.sqrt();
                let nrm = d * (1.0 / dist);
                let overlap = rs - dist;
                // Contact point, written so both bodies compute the same point.
                let cp = (xa + xb) * 0.5 - nrm * (0.5 * (ra - rb));
                let v_rel = (vi + wi.cross(cp - xi)) - (vj + wj.cross(cp - xj));
                let r_eff = ra * rb / rs;
                let law = self.particle_particle;
                let cf = hertz_mindlin(law, r_eff, self.m_pair, overlap, nrm, v_rel, self.dt, &mut hist[k]);
                *f += cf.force;
                *tq += (cp - xi).cross(cf.force);
                let spring = if self.epsd { &mut roll[k] } else { &mut no_spring };
                let roll = rolling_resistance(
                    law,
                    &cf,
                    r_eff,
                    self.inertia_pair(ra, rb),
                    wi - wj,
                    nrm,
                    self.dt,
                    spring,
                );
                *tq += roll;
                // Reaction on the partner (in the image's frame): −F at the same point, −τ_roll.
                f_j -= cf.force;
                t_j -= (cp - xj).cross(cf.force) + roll;
                if self.sample {
                    count_overlap(&mut acc.stats, overlap / ra.min(rb));
                }
            }
        }
        // Back into the partner's own frame (rotate by −image).
        if n.image == 0 { (f_j, t_j) } else { (f_j.rot_z(c, -s), t_j.rot_z(c, -s)) }
    }

    /// The contacts of body `i`'s spheres with the walls in `mask`: adds their forces and torques
    /// to `(f, tq)`, carries each contact's springs from `old` into `acc.hist`, and on a sampled
    /// step records the silo wall's hits.
    #[allow(clippy::too_many_arguments)]
    #[cfg_attr(feature = "split-kernels", inline(never))]
    #[cfg_attr(not(feature = "split-kernels"), inline(always))]
    fn wall_contacts(
        &self,
        i: usize,
        mask: u32,
        spheres_i: &[V3],
        old: &[History],
        acc: &mut Accumulator,
        (f, tq): (&mut V3, &mut V3),
        ns: usize,
    ) {
        let t = self.template;
        let (xi, vi, wi) = (self.pos[i], self.vel[i], self.omega[i]);
        let find = |k: u64| {
            old.iter().find(|h| h.key == k).map(|h| (h.delta_t, h.m_roll)).unwrap_or((V3::ZERO, V3::ZERO))
        };
        let law: &ContactLaw = self.particle_wall;
        for (w, seg) in self.walls.iter().enumerate() {
            if mask & (1 << w) == 0 || !seg.active {
                continue;
            }
            for a in 0..ns {
                let ra = t.radii[a];
                let Some(touch) = seg.touch(spheres_i[a], ra) else { continue };
                let nrm = touch.normal;
                let cp = spheres_i[a] - nrm * (ra - 0.5 * touch.overlap);
                let v_rel = vi + wi.cross(cp - xi);
                let k = key(WALL_PARTNER, w as u8, a, 0);
                let (mut dt_hist, mut m_roll) = find(k);
                let cf = hertz_mindlin(law, ra, t.mass, touch.overlap, nrm, v_rel, self.dt, &mut dt_hist);
                *f += cf.force;
                *tq += (cp - xi).cross(cf.force);
                *tq += rolling_resistance(law, &cf, ra, self.i_roll(ra), wi, nrm, self.dt, &mut m_roll);
                acc.hist.push(History { key: k, delta_t: dt_hist, m_roll });
                if self.sample {
                    count_overlap(&mut acc.stats, touch.overlap / ra);
                    if seg.is_silo_wall() {
                        // the friction on the wall is −Fₜ; its share down the wall's meridian
                        let down = seg.meridian_tangent(touch.point);
                        acc.wall_hits.push(WallHit {
                            z: touch.point.z,
                            normal: cf.normal,
                            shear: -cf.tangential.dot(down),
                            slip: v_rel.dot(down),
                        });
                    }
                }
            }
        }
    }
}

/// One contact's overlap, as a fraction of the smaller radius, into the step's statistics.
#[inline(always)]
fn count_overlap(stats: &mut OverlapStats, ratio: f64) {
    stats.sum_ratio += ratio;
    stats.max_ratio = stats.max_ratio.max(ratio);
    stats.contacts += 1;
}
