//! The uncoupled ALE step of the rung: the regular target mesh (wall nodes sliding, free surface
//! Lagrangian with the angle-of-repose limiter, outlet Eulerian, the rows round an insert fixed)
//! and the remap onto it, by the `AleRemapper`, which owns when the next remap is due and the
//! mesh's Eulerian rows.

use super::counters::FemCounters;
use super::element_state::ElementState;
use super::node_state::NodeState;
use super::tied_columns::TiedColumns;
use super::{EULERIAN_HEIGHT_FRACTION, FemSolver, OUTLET};
use crate::fem::ale;
use crate::fem::contact::SideWall;
use crate::fem::mesh::Mesh;
use crate::snapshot::WarningKind;
use std::f64::consts::PI;

/// The parts of the rung a remap reads and does not change: the grid, the side wall its wall
/// nodes slide along, and the tied columns whose nodes stay on their masters' line.
#[derive(Clone, Copy)]
pub(super) struct AleFrame<'a> {
    pub mesh: &'a Mesh,
    pub wall: &'a SideWall,
    pub tied: &'a TiedColumns,
}

/// The ALE remapper's own state: the travel since the last remap that makes the next one due,
/// the extent of the mesh's Eulerian lower part, and the largest remap Courant number met.
#[derive(Debug, Clone)]
pub(super) struct AleRemapper {
    /// Distance the fastest node of the solid (the outlet nodes left out) has moved since the last
    /// remap, m.
    solid_due: f64,
    /// Distance the fastest outlet node has moved since the last remap, m.
    outlet_due: f64,
    /// The smallest grid spacing at the outlet, vertical or radial, m (0 until the outlet opens).
    min_row_height: f64,
    /// Element rows of the mesh's fixed (Eulerian) lower part (0 until the outlet opens).
    eulerian_rows: usize,
    /// The largest Courant number of a remap so far (the swept share of a donor element).
    max_courant: f64,
    /// The angle of repose the free surface is evened out to, degrees.
    repose_deg: f64,
}

/// What a remap did: the remap's report (mass out of the outlet, per radian; Courant number) and
/// the elements it moved (the first `moved_elements`, by index).
pub(super) struct Remapped {
    pub report: ale::RemapReport,
    pub moved_elements: usize,
}

impl AleRemapper {
    /// A remapper for a free surface with the angle of repose `repose_deg`, degrees, before the
    /// outlet opens: nothing due, no Eulerian rows.
    pub(super) fn new(repose_deg: f64) -> AleRemapper {
        AleRemapper {
            solid_due: 0.0,
            outlet_due: 0.0,
            min_row_height: 0.0,
            eulerian_rows: 0,
            max_courant: 0.0,
            repose_deg,
        }
    }

    /// Sets the remaps of the discharge up: the smallest grid spacing at the outlet
    /// `min_row_height`, m, and the `eulerian_rows` element rows (from the outlet up) that keep
    /// their reference heights.
    pub(super) fn open(&mut self, min_row_height: f64, eulerian_rows: usize) {
        self.min_row_height = min_row_height;
        self.eulerian_rows = eulerian_rows;
    }

    /// Element rows of the mesh's Eulerian lower part (0 before the outlet opens).
    #[inline(always)]
    pub(super) fn eulerian_rows(&self) -> usize {
        self.eulerian_rows
    }

    /// The largest remap Courant number so far.
    pub(super) fn max_courant(&self) -> f64 {
        self.max_courant
    }

    /// Adds `elapsed` s of travel at the speeds of the fastest node of the solid and the fastest
    /// outlet node, m/s.
    pub(super) fn add_travel(&mut self, elapsed: f64, solid_speed: f64, outlet_speed: f64) {
        self.solid_due += elapsed * solid_speed;
        self.outlet_due += elapsed * outlet_speed;
    }

    /// Whether the travel makes a remap due: the fastest node of the solid has moved
    /// `ale_fraction` of the smallest row height at the outlet, or the outlet nodes a quarter of
    /// it (the outlet face's remap Courant number).
    pub(super) fn due(&self, ale_fraction: f64) -> bool {
        self.solid_due >= ale_fraction * self.min_row_height || self.outlet_due >= 0.25 * self.min_row_height
    }

    /// The regular target mesh of the ALE smoothing step (see `ale`) for the nodes at
    /// `nodes.x`, with or without the free surface's angle-of-repose limiter (an ALE target the
    /// limiter evened out counts in `counters`).
    pub(super) fn targets(
        &self,
        frame: AleFrame<'_>,
        nodes: &NodeState,
        counters: &FemCounters,
        limit_slope: bool,
    ) -> AleTargets {
        let m = frame.mesh;
        let (nr, nz) = (m.nr, m.nz);
        let x = &nodes.x;
        let mut t = x.clone();
        // wall nodes keep their (horizontal) gap to the wall: they slide along it
        let gap: Vec<f64> = (0..=nz)
            .map(|j| {
                let p = x[m.node(nr, j)];
                (frame.wall.radius_at(p[1]) - p[0]).max(0.0)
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
        let r_wall_top = frame.wall.radius_at(z_wall_top) - gap[nz];
        let r_top: Vec<f64> = (0..=nr).map(|i| m.radius_at(i, z_wall_top, r_wall_top)).collect();
        let mut z_top: Vec<f64> =
            (0..=nr).map(|i| if i == nr { z_wall_top } else { interp(r_top[i]) }).collect();
        let avalanches =
            if limit_slope { limit_surface_slope(&r_top, &mut z_top, self.repose_deg) } else { 0 };
        if avalanches > 0 {
            counters.surface_evened_out();
        }
        let h_ref = m.z_ref[nz];
        let z_min_top = z_top.iter().copied().fold(f64::INFINITY, f64::min);
        // rows up to z_fix keep their reference heights (Eulerian in z), those above stretch to the
        // surface; round an insert z_fix stays above it while the rows above keep a fifth of their
        // reference height (see `insert_has_room`)
        // (and at most half-way up to the lowest point of the free surface)
        let mut z_fix = (EULERIAN_HEIGHT_FRACTION * h_ref).min(0.5 * z_min_top).max(0.0);
        if m.cut.is_some() {
            z_fix = z_fix.max(insert_fixed_z(m)).min(z_min_top);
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
                    z = if nodes.role[n] & OUTLET != 0 { 0.0 } else { x[n][1].max(0.0) };
                }
                let r_w = frame.wall.radius_at(z) - gap[j];
                // (the insert's outline nodes go back onto it: where the solid lifts off the
                // insert, under its flat underside above all, the elements there lose density
                // instead — an Eulerian cavity — and the nodes never drift into the rows below)
                t[n] = [m.radius_at(i, z, r_w), z];
            }
        }
        // a tied node's target is on its masters' line (on the free surface, the limiter's
        // corrections count at the masters)
        frame.tied.follow(&mut t);
        // the node rows at their reference heights: row j_fix and the rows below it
        let eulerian_node_rows = m.z_ref.iter().take_while(|&&z| z <= z_fix).count().max(1);
        AleTargets { targets: t, avalanches, eulerian_node_rows }
    }

    /// Remaps the mesh onto its targets (`targets`): the whole mesh (`whole`, the free surface
    /// evened out to the angle of repose), or only its Eulerian lower part, the node rows at their
    /// reference heights. The elements' density, stress and plastic strain and the nodes'
    /// velocities are remapped conservatively, the nodes moved onto the targets; the element's
    /// masses and cell densities follow. Counts the remap (and a split one) in `counters` and
    /// restarts the travel that makes the next one due.
    pub(super) fn remap(
        &mut self,
        frame: AleFrame<'_>,
        nodes: &mut NodeState,
        elements: &mut ElementState,
        counters: &mut FemCounters,
        whole: bool,
    ) -> Remapped {
        let mesh = frame.mesh;
        let AleTargets { targets: mut target, avalanches, eulerian_node_rows } =
            self.targets(frame, nodes, counters, whole);
        let (nr, nz) = (mesh.nr, mesh.nz);
        // element rows remapped; the node row above them and all higher ones stay put
        let rows = if whole { nz } else { eulerian_node_rows.min(nz) };
        if rows < nz {
            let first_kept = rows * (nr + 1);
            target[first_kept..].copy_from_slice(&nodes.x[first_kept..]);
        }
        counters.remapped();
        let ne = mesh.n_elements();
        let ne_moved = rows * nr;
        let mut q: Vec<[f64; ale::FIELDS]> = (0..ne)
            .map(|e| {
                if e >= ne_moved {
                    return [0.0; ale::FIELDS];
                }
                let vol = ale::element_volume(mesh, &nodes.x, e).max(1e-300);
                let s = elements.stress[e];
                [elements.emass[e] / vol, s[0], s[1], s[2], s[3], elements.eps_p[e]]
            })
            .collect();
        // the slopes of the highest remapped row read the row above it
        for e in ne_moved..(ne_moved + nr).min(ne) {
            let vol = ale::element_volume(mesh, &nodes.x, e).max(1e-300);
            let s = elements.stress[e];
            q[e] = [elements.emass[e] / vol, s[0], s[1], s[2], s[3], elements.eps_p[e]];
        }
        // where the limiter evened out the free surface (an avalanche), the material keeps the
        // state it has on the targets without the limiter: the fields are remapped onto those,
        // and carried over to the limited mesh with the mass kept (see `avalanche_fields`)
        let unlimited = if avalanches > 0 {
            let u = self.targets(frame, nodes, counters, false).targets;
            let mut qu = q.clone();
            // (split like the main remap where a face would outrun its donor)
            ale::remap_in_pieces(mesh, &nodes.x, &u, &mut qu, &elements.outlet_face, nz);
            Some((u, qu))
        } else {
            None
        };
        let (rep, pieces) =
            ale::remap_in_pieces(mesh, &nodes.x, &target, &mut q, &elements.outlet_face, rows);
        if pieces > 1 {
            counters.split_remap();
        }
        ale::remap_velocity(mesh, &nodes.x, &target, &mut nodes.v);
        frame.tied.follow(&mut nodes.v);
        if let Some((u, qu)) = unlimited {
            avalanche_fields(mesh, &target, &u, &qu, &mut q);
        }
        nodes.x = target;
        for e in 0..ne_moved {
            let vol = ale::element_volume(mesh, &nodes.x, e);
            if q[e][0].is_finite() && vol > 0.0 {
                elements.emass[e] = q[e][0].max(0.0) * vol;
                elements.cell_density[e] = q[e][0].max(0.0);
                elements.stress[e] = [q[e][1], q[e][2], q[e][3], q[e][4]];
                elements.eps_p[e] = q[e][5];
            }
        }
        self.max_courant = self.max_courant.max(rep.courant);
        self.solid_due = 0.0;
        self.outlet_due = 0.0;
        Remapped { report: rep, moved_elements: ne_moved }
    }
}

/// The height up to which the ALE mesh of `mesh` is Eulerian in z at least: the row above an
/// insert's top (the rows around the insert stay where the insert is), m; 0 without an insert.
pub(super) fn insert_fixed_z(mesh: &Mesh) -> f64 {
    mesh.cut.as_ref().map_or(0.0, |c| mesh.z_ref[(c.row_top + 1).min(mesh.nz)] + 1e-9)
}

/// Whether the rows of `mesh` between the insert's fixed rows and the lowest point of the free
/// surface `z_min_top`, m, still have a fifth of their reference height (always without an
/// insert).
pub(super) fn insert_has_room(mesh: &Mesh, z_min_top: f64) -> bool {
    let z_fix = insert_fixed_z(mesh);
    let h_ref = mesh.z_ref[mesh.nz];
    mesh.cut.is_none() || z_min_top - z_fix >= 0.2 * (h_ref - z_fix)
}

impl FemSolver {
    /// The regular target mesh of the ALE smoothing step, the free surface evened out (see
    /// `AleRemapper::targets`).
    #[cfg(test)]
    pub(super) fn ale_targets(&self) -> Vec<[f64; 2]> {
        self.ale_targets_with(true).targets
    }

    /// The ALE targets, with or without the free surface's angle-of-repose limiter.
    #[cfg(test)]
    pub(super) fn ale_targets_with(&self, limit_slope: bool) -> AleTargets {
        let frame = AleFrame { mesh: &self.mesh, wall: self.walls.side_wall(), tied: &self.tied };
        self.ale.targets(frame, &self.nodes, &self.counters, limit_slope)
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

    /// The remap (`AleRemapper::remap`) and what follows it: the nodal masses, the subcycling
    /// history of the moved elements, the outflow it carried out of the outlet, and a warning for
    /// a remap that outran its pieces.
    fn remap_onto_targets(&mut self, whole: bool) {
        let frame = AleFrame { mesh: &self.mesh, wall: self.walls.side_wall(), tied: &self.tied };
        let Remapped { report: rep, moved_elements } =
            self.ale.remap(frame, &mut self.nodes, &mut self.elements, &mut self.counters, whole);
        self.recompute_nodal_mass();
        self.reset_element_history(0..moved_elements);
        self.discharge.record_outflow(self.t, 2.0 * PI * rep.mass_out);
        if rep.courant > ale::PIECE_COURANT {
            self.warn(
                WarningKind::RemapCourant,
                format!(
                    "ALE remap Courant number {:.2} > {} in 64 pieces: remap more often",
                    rep.courant,
                    ale::PIECE_COURANT
                ),
            );
        }
    }
}

/// The ALE step's target mesh.
pub(super) struct AleTargets {
    /// The target position of each node (r, z), m.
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::resolve_preset;

    /// A mesh of 2 × 3 elements over the flat floor of a cylinder of radius `r`, m, filled to `h`,
    /// m: columns at ξ = 0, ½, 1, rows at z = 0, h/3, 2h/3, h.
    fn tiny_mesh(h: f64) -> Mesh {
        Mesh {
            nr: 2,
            nz: 3,
            xi: vec![0.0, 0.5, 1.0],
            xi_top: vec![0.0, 0.5, 1.0],
            fan_z: [0.0; 2],
            z_ref: vec![0.0, h / 3.0, 2.0 * h / 3.0, h],
            layer_rows: vec![0, 3],
            cut: None,
        }
    }

    /// The travel of the fastest nodes makes a remap due at `ale_fraction` of the smallest row
    /// height (the solid's) or a quarter of it (the outlet's), and never before the outlet opens.
    #[test]
    fn a_remap_falls_due_when_the_fastest_node_has_crossed_its_share_of_a_row() {
        let mut a = AleRemapper::new(30.0);
        a.add_travel(1.0, 1.0, 1.0);
        // before the outlet opens the row height is 0: due at once (the rung remaps only once open)
        assert!(a.due(0.5));
        let mut a = AleRemapper::new(30.0);
        a.open(0.01, 2);
        assert_eq!(a.eulerian_rows(), 2);
        a.add_travel(1e-3, 4.0, 0.0);
        assert!(!a.due(0.5), "0.004 m < 0.005 m");
        a.add_travel(1e-3, 1.0, 0.0);
        assert!(a.due(0.5), "0.005 m = half the row");
        let mut a = AleRemapper::new(30.0);
        a.open(0.01, 2);
        a.add_travel(1e-3, 0.0, 2.4);
        assert!(!a.due(0.5));
        a.add_travel(1e-3, 0.0, 0.2);
        assert!(a.due(0.5), "the outlet nodes have crossed a quarter of the row");
    }

    /// Remapping a uniform field — density ρ, stress σ, plastic strain — from a mesh whose
    /// interior nodes have moved back onto the regular targets keeps it uniform, and the mass is
    /// conserved: ρ R² h / 2 per radian before and after (the boundary did not move), none out of
    /// the outlet. The nodes end on their reference positions.
    #[test]
    fn a_uniform_field_stays_uniform_and_the_mass_is_kept_through_a_remap() {
        let scene = resolve_preset("edinburgh-flat").unwrap();
        let g = &scene.geometry;
        let (r, h, rho) = (g.radius_m, 0.3, 1500.0);
        let sigma = [-2000.0, -3000.0, -2000.0, 150.0];
        let mesh = tiny_mesh(h);
        let wall = SideWall::of(g);
        let tied = TiedColumns::default();
        let frame = AleFrame { mesh: &mesh, wall: &wall, tied: &tied };
        let mut nodes = NodeState::at_reference(&mesh, g);
        let reference = nodes.x.clone();
        let mut elements = ElementState::new(&mesh, &nodes.role, 1);
        // the interior nodes moved off their reference positions (a tenth of an element)
        for j in 1..3 {
            let n = mesh.node(1, j);
            nodes.x[n][0] += 0.1 * 0.5 * r * if j == 1 { 1.0 } else { -1.0 };
            nodes.x[n][1] += 0.1 * h / 3.0;
        }
        for e in 0..mesh.n_elements() {
            elements.active[e] = true;
            elements.emass[e] = rho * ale::element_volume(&mesh, &nodes.x, e);
            elements.stress[e] = sigma;
            elements.eps_p[e] = 0.01;
        }
        let mass = |el: &ElementState| el.emass.iter().sum::<f64>();
        let m_exact = rho * r * r * h / 2.0;
        assert!((mass(&elements) / m_exact - 1.0).abs() < 1e-12);
        let mut counters = FemCounters::default();
        let mut a = AleRemapper::new(scene.bulk.repose_angle());
        a.open(h / 3.0, 1);
        let t = a.targets(frame, &nodes, &counters, true);
        assert_eq!(t.avalanches, 0, "the flat surface needs no evening out");
        for (p, q) in t.targets.iter().zip(&reference) {
            assert!((p[0] - q[0]).abs() < 1e-12 && (p[1] - q[1]).abs() < 1e-12, "target {p:?} ≠ {q:?}");
        }
        let done = a.remap(frame, &mut nodes, &mut elements, &mut counters, true);
        assert_eq!(done.moved_elements, mesh.n_elements());
        assert_eq!(done.report.mass_out, 0.0);
        assert!(done.report.courant > 0.0 && a.max_courant() == done.report.courant);
        assert_eq!(counters.remaps(), 1);
        assert!(
            (mass(&elements) / m_exact - 1.0).abs() < 1e-12,
            "mass {} (exact {m_exact})",
            mass(&elements)
        );
        for e in 0..mesh.n_elements() {
            let vol = ale::element_volume(&mesh, &nodes.x, e);
            assert!((elements.emass[e] / vol / rho - 1.0).abs() < 1e-12, "element {e}: density");
            assert!((elements.cell_density[e] / rho - 1.0).abs() < 1e-12);
            for k in 0..4 {
                assert!((elements.stress[e][k] - sigma[k]).abs() < 1e-9 * 3000.0, "element {e}: σ {k}");
            }
            assert!((elements.eps_p[e] - 0.01).abs() < 1e-14);
        }
        for (p, q) in nodes.x.iter().zip(&reference) {
            assert!((p[0] - q[0]).abs() < 1e-12 && (p[1] - q[1]).abs() < 1e-12);
        }
        // the travel restarts with the remap
        assert!(!a.due(0.5));
    }
}
