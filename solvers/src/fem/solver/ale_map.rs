//! The uncoupled ALE step of the rung: the regular target mesh (wall nodes sliding, free surface
//! Lagrangian with the angle-of-repose limiter, outlet Eulerian, the rows round an insert fixed)
//! and the remap onto it.

use super::*;

impl FemSolver {
    /// The regular target mesh of the ALE smoothing step (see `ale`).
    #[cfg(test)]
    pub(super) fn ale_targets(&self) -> Vec<[f64; 2]> {
        self.ale_targets_with(true).targets
    }

    /// The ALE targets, with or without the free surface's angle-of-repose limiter.
    pub(super) fn ale_targets_with(&self, limit_slope: bool) -> AleTargets {
        let m = &self.mesh;
        let (nr, nz) = (m.nr, m.nz);
        let x = &self.nodes.x;
        let mut t = x.clone();
        // wall nodes keep their (horizontal) gap to the wall: they slide along it
        let gap: Vec<f64> = (0..=nz)
            .map(|j| {
                let p = x[m.node(nr, j)];
                (self.walls.side_wall().radius_at(p[1]) - p[0]).max(0.0)
            })
            .collect();
        // free surface: Lagrangian heights, read at the regular radii
        let mut surf: Vec<[f64; 2]> = (0..=nr).map(|i| x[m.node(i, nz)]).collect();
        surf.sort_by(|a, b| a[0].total_cmp(&b[0]));
        let interp = |r: f64| -> f64 {
            if r <= surf[0][0] {
                return surf[0][1];
            }
            for w in surf.windows(2) {
                if r <= w[1][0] {
                    let s = if w[1][0] > w[0][0] { (r - w[0][0]) / (w[1][0] - w[0][0]) } else { 0.0 };
                    return w[0][1] + s * (w[1][1] - w[0][1]);
                }
            }
            surf[surf.len() - 1][1]
        };
        let z_wall_top = x[m.node(nr, nz)][1];
        let r_wall_top = self.walls.side_wall().radius_at(z_wall_top) - gap[nz];
        let r_top: Vec<f64> = (0..=nr).map(|i| m.radius_at(i, z_wall_top, r_wall_top)).collect();
        let mut z_top: Vec<f64> =
            (0..=nr).map(|i| if i == nr { z_wall_top } else { interp(r_top[i]) }).collect();
        let avalanches = if limit_slope {
            limit_surface_slope(&r_top, &mut z_top, self.scene.bulk.repose_angle())
        } else {
            0
        };
        if avalanches > 0 {
            self.counters.surface_evened_out();
        }
        let h_ref = m.z_ref[nz];
        let z_min_top = z_top.iter().copied().fold(f64::INFINITY, f64::min);
        // rows up to z_fix keep their reference heights (Eulerian in z), those above stretch to the
        // surface; round an insert z_fix stays above it while the rows above keep a fifth of their
        // reference height (see `insert_has_room`)
        // (and at most half-way up to the lowest point of the free surface)
        let mut z_fix = (EULERIAN_HEIGHT_FRACTION * h_ref).min(0.5 * z_min_top).max(0.0);
        if m.cut.is_some() {
            z_fix = z_fix.max(self.insert_fixed_z()).min(z_min_top);
        }
        for j in 0..=nz {
            for i in 0..=nr {
                let n = m.node(i, j);
                let zeta = m.z_ref[j];
                let mut z = if j == nz {
                    z_top[i]
                } else if zeta <= z_fix {
                    zeta
                } else {
                    z_fix + (zeta - z_fix) * (z_top[i] - z_fix) / (h_ref - z_fix)
                };
                if j == 0 {
                    // the outlet is Eulerian; the floor keeps the solid's height (it may lift off)
                    z = if self.nodes.role[n] & OUTLET != 0 { 0.0 } else { x[n][1].max(0.0) };
                }
                let r_w = self.walls.side_wall().radius_at(z) - gap[j];
                // (the insert's outline nodes go back onto it: where the solid lifts off the
                // insert, under its flat underside above all, the elements there lose density
                // instead — an Eulerian cavity — and the nodes never drift into the rows below)
                t[n] = [m.radius_at(i, z, r_w), z];
            }
        }
        // a tied node's target is on its masters' line (on the free surface, the limiter's
        // corrections count at the masters)
        self.tied.follow(&mut t);
        // the node rows at their reference heights: row j_fix and the rows below it
        let eulerian_node_rows = m.z_ref.iter().take_while(|&&z| z <= z_fix).count().max(1);
        AleTargets { targets: t, avalanches, eulerian_node_rows }
    }

    /// The height up to which the ALE mesh is Eulerian in z at least: the row above an insert's
    /// top (the rows around the insert stay where the insert is), m.
    pub(super) fn insert_fixed_z(&self) -> f64 {
        self.mesh.cut.as_ref().map_or(0.0, |c| self.mesh.z_ref[(c.row_top + 1).min(self.mesh.nz)] + 1e-9)
    }

    /// Whether the rows between the insert's fixed rows and the lowest point of the free surface
    /// `z_min_top` still have a fifth of their reference height.
    pub(super) fn insert_has_room(&self, z_min_top: f64) -> bool {
        let z_fix = self.insert_fixed_z();
        let h_ref = self.mesh.z_ref[self.mesh.nz];
        self.mesh.cut.is_none() || z_min_top - z_fix >= 0.2 * (h_ref - z_fix)
    }

    /// The ALE step of the whole mesh: smoothing onto the targets (the free surface evened out
    /// to the angle of repose) and the remap.
    pub(super) fn ale_step(&mut self) {
        self.remap_onto_targets(true);
    }

    /// The ALE step of the mesh's Eulerian lower part only, the rows at their reference heights
    /// (the outlet's region, which the fast flow at the outlet makes remap every few steps). The
    /// nodes above keep moving with the material until the next whole-mesh step: there the
    /// material moves a hundredth as fast, and its elements' fields stay as they are.
    pub(super) fn ale_step_lower(&mut self) {
        self.remap_onto_targets(false);
    }

    fn remap_onto_targets(&mut self, whole: bool) {
        let AleTargets { targets: mut target, avalanches, eulerian_node_rows } = self.ale_targets_with(whole);
        let (nr, nz) = (self.mesh.nr, self.mesh.nz);
        // element rows remapped; the node row above them and all higher ones stay put
        let rows = if whole { nz } else { eulerian_node_rows.min(nz) };
        if rows < nz {
            let first_kept = rows * (nr + 1);
            target[first_kept..].copy_from_slice(&self.nodes.x[first_kept..]);
        }
        self.counters.remapped();
        let ne = self.quads.len();
        let ne_moved = rows * nr;
        let mut q: Vec<[f64; ale::FIELDS]> = (0..ne)
            .map(|e| {
                if e >= ne_moved {
                    return [0.0; ale::FIELDS];
                }
                let vol = ale::element_volume(&self.mesh, &self.nodes.x, e).max(1e-300);
                let s = self.elements.stress[e];
                [self.elements.emass[e] / vol, s[0], s[1], s[2], s[3], self.elements.eps_p[e]]
            })
            .collect();
        // the slopes of the highest remapped row read the row above it
        for e in ne_moved..(ne_moved + nr).min(ne) {
            let vol = ale::element_volume(&self.mesh, &self.nodes.x, e).max(1e-300);
            let s = self.elements.stress[e];
            q[e] = [self.elements.emass[e] / vol, s[0], s[1], s[2], s[3], self.elements.eps_p[e]];
        }
        // where the limiter evened out the free surface (an avalanche), the material keeps the
        // state it has on the targets without the limiter: the fields are remapped onto those,
        // and carried over to the limited mesh with the mass kept (see `avalanche_fields`)
        let unlimited = if avalanches > 0 {
            let u = self.ale_targets_with(false).targets;
            let mut qu = q.clone();
            // (split like the main remap where a face would outrun its donor)
            ale::remap_in_pieces(&self.mesh, &self.nodes.x, &u, &mut qu, &self.elements.outlet_face, nz);
            Some((u, qu))
        } else {
            None
        };
        let (rep, pieces) = ale::remap_in_pieces(
            &self.mesh,
            &self.nodes.x,
            &target,
            &mut q,
            &self.elements.outlet_face,
            rows,
        );
        if pieces > 1 {
            self.counters.split_remap();
        }
        ale::remap_velocity(&self.mesh, &self.nodes.x, &target, &mut self.nodes.v);
        self.tied.follow(&mut self.nodes.v);
        if let Some((u, qu)) = unlimited {
            avalanche_fields(&self.mesh, &target, &u, &qu, &mut q);
        }
        self.nodes.x = target;
        for e in 0..ne_moved {
            let vol = ale::element_volume(&self.mesh, &self.nodes.x, e);
            if q[e][0].is_finite() && vol > 0.0 {
                self.elements.emass[e] = q[e][0].max(0.0) * vol;
                self.elements.cell_density[e] = q[e][0].max(0.0);
                self.elements.stress[e] = [q[e][1], q[e][2], q[e][3], q[e][4]];
                self.elements.eps_p[e] = q[e][5];
            }
        }
        self.recompute_nodal_mass();
        self.reset_element_history(0..ne_moved);
        self.discharge.record_outflow(self.t, 2.0 * PI * rep.mass_out);
        self.max_courant = self.max_courant.max(rep.courant);
        if rep.courant > ale::PIECE_COURANT {
            self.warn(format!(
                "ALE remap Courant number {:.2} > {} in 64 pieces: remap more often",
                rep.courant,
                ale::PIECE_COURANT
            ));
        }
    }
}

/// The ALE step's target mesh.
pub(super) struct AleTargets {
    pub targets: Vec<[f64; 2]>,
    /// Corrections of the free surface's angle-of-repose limiter.
    pub avalanches: u64,
    /// Node rows (from the outlet up) whose targets are their reference heights, independent of
    /// the free surface.
    pub eulerian_node_rows: usize,
}

/// A surface avalanche in the remap: the fields `q` on the mesh `limited` (the ALE targets with
/// the free surface evened out to the angle of repose) are replaced by `qu`, the fields remapped
/// onto the targets without the limiter (`lagrangian`), so the columns the limiter raised or
/// lowered keep the density and stress the material has, and the density of the elements whose
/// volume the limiter changed is scaled by one factor so that the mass is that of `qu` exactly:
/// the material of the heights fills the pit without compacting or loosening.
pub(super) fn avalanche_fields(
    mesh: &Mesh,
    limited: &[[f64; 2]],
    lagrangian: &[[f64; 2]],
    qu: &[[f64; ale::FIELDS]],
    q: &mut [[f64; ale::FIELDS]],
) {
    let ne = mesh.n_elements();
    let (mut m_u, mut m_l, mut m_changed) = (0.0, 0.0, 0.0);
    let mut changed = vec![false; ne];
    for e in 0..ne {
        let (vl, vu) = (ale::element_volume(mesh, limited, e), ale::element_volume(mesh, lagrangian, e));
        if !qu[e][0].is_finite() || vl <= 0.0 || vu <= 0.0 {
            continue;
        }
        q[e] = qu[e];
        m_u += qu[e][0] * vu;
        m_l += qu[e][0] * vl;
        if (vl - vu).abs() > 1e-12 * vu {
            changed[e] = true;
            m_changed += qu[e][0] * vl;
        }
    }
    if m_changed > 0.0 {
        let f = (1.0 + (m_u - m_l) / m_changed).max(0.0);
        for e in 0..ne {
            if changed[e] {
                q[e][0] *= f;
            }
        }
    }
}

/// Evens out a free-surface profile z(r) (nodes at radii `r`, axis first) wherever it is steeper
/// than the angle of repose: cohesionless grains avalanche down such a slope. Each too steep
/// segment moves its two nodes towards each other, the upper one down and the lower one up in the
/// inverse ratio of their volume weights ∫ N_i r dr, so the volume under the surface is kept; repeated
/// until no segment is steeper (or 200 sweeps). A crater one element wide at the axis otherwise
/// deepens without bound in the ALE targets and shears the thin axis column (the step collapse
/// near 10 % discharged). Returns the number of corrections.
pub(super) fn limit_surface_slope(r: &[f64], z: &mut [f64], repose_deg: f64) -> u64 {
    let n = r.len();
    if n < 2 {
        return 0;
    }
    let tan = repose_deg.to_radians().tan();
    // the volume (per radian) a unit rise of node i adds under the piecewise-linear surface:
    // ∫ N_i r dr = [(r_i − r_{i−1})(r_{i−1} + 2 r_i) + (r_{i+1} − r_i)(2 r_i + r_{i+1})] / 6
    let area: Vec<f64> = (0..n)
        .map(|i| {
            let lo = if i == 0 { 0.0 } else { (r[i] - r[i - 1]) * (r[i - 1] + 2.0 * r[i]) };
            let hi = if i + 1 == n { 0.0 } else { (r[i + 1] - r[i]) * (2.0 * r[i] + r[i + 1]) };
            ((lo + hi) / 6.0).max(1e-15)
        })
        .collect();
    let mut count = 0;
    for _ in 0..200 {
        let mut changed = false;
        for i in 0..n - 1 {
            let dz = z[i + 1] - z[i];
            let max = tan * (r[i + 1] - r[i]);
            let excess = dz.abs() - max;
            if excess > 1e-9 * (1.0 + max) {
                let (hi, lo) = if dz > 0.0 { (i + 1, i) } else { (i, i + 1) };
                // A_hi δ_hi = A_lo δ_lo, δ_hi + δ_lo = excess
                let d_hi = excess * area[lo] / (area[hi] + area[lo]);
                z[hi] -= d_hi;
                z[lo] += excess - d_hi;
                changed = true;
                count += 1;
            }
        }
        if !changed {
            break;
        }
    }
    count
}
