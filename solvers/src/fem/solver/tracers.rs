//! Tracer points for flow-pattern pictures (the coloured layers of a model silo's experiments):
//! seeded in horizontal bands when the outlet opens, carried with the material velocity,
//! interpolated bilinearly in the element that holds them, and gone once they pass the outlet.
//!
//! The ALE mesh moves independently of the material, so a tracer is found anew in the mesh each
//! time it moves: a walk across the structured grid from its last element to the one that holds
//! it, then the inverse of the element's bilinear map.

use super::element_state::ElementState;
use super::node_state::NodeState;
use super::{FemSolver, quad_coords};
use crate::fem::element::Kinematics;
use crate::fem::mesh::Mesh;
use crate::scene::Geometry;
use crate::snapshot::TracerDot;

/// Simulated time between tracer moves, s (the sub-steps inside keep a move under a quarter of
/// the holding element).
const TRACER_INTERVAL_S: f64 = 0.01;
/// Bands of seeding rows that share a colour, and seeding rows per band.
const BANDS: usize = 8;
const ROWS_PER_BAND: usize = 3;
/// Seeding points across the radius.
const ACROSS: usize = 20;

/// A material point: position (r, z), m, the element last found to hold it, its seeding band.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Tracer {
    pub p: [f64; 2],
    pub elem: usize,
    pub band: u8,
    pub id: u32,
}

/// Where a point is in the mesh.
enum Found {
    /// In element e at local coordinates (ξ, η) ∈ [−1, 1]² (clamped onto the element where the
    /// point lies just outside the solid, beyond the wall, the axis or the free surface).
    In(usize, [f64; 2]),
    /// Below the outlet: the material has left.
    Out,
}

/// Bilinear shape functions of the CAX4R's nodes (−1, −1), (1, −1), (1, 1), (−1, 1).
fn shape(l: [f64; 2]) -> [f64; 4] {
    let (a, b) = (l[0], l[1]);
    [
        0.25 * (1.0 - a) * (1.0 - b),
        0.25 * (1.0 + a) * (1.0 - b),
        0.25 * (1.0 + a) * (1.0 + b),
        0.25 * (1.0 - a) * (1.0 + b),
    ]
}

/// Local coordinates of p in the quadrilateral x (Newton on the bilinear map from the centre),
/// clamped to the element.
fn local_coordinates(x: &[[f64; 2]; 4], p: [f64; 2]) -> [f64; 2] {
    let mut l = [0.0, 0.0];
    for _ in 0..6 {
        let n = shape(l);
        let (a, b) = (l[0], l[1]);
        let dn_da = [-0.25 * (1.0 - b), 0.25 * (1.0 - b), 0.25 * (1.0 + b), -0.25 * (1.0 + b)];
        let dn_db = [-0.25 * (1.0 - a), -0.25 * (1.0 + a), 0.25 * (1.0 + a), 0.25 * (1.0 - a)];
        let mut f = [-p[0], -p[1]];
        let mut j = [[0.0; 2]; 2];
        for k in 0..4 {
            for d in 0..2 {
                f[d] += n[k] * x[k][d];
                j[d][0] += dn_da[k] * x[k][d];
                j[d][1] += dn_db[k] * x[k][d];
            }
        }
        let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
        if det.abs() < 1e-300 {
            break;
        }
        let da = (j[1][1] * f[0] - j[0][1] * f[1]) / det;
        let db = (-j[1][0] * f[0] + j[0][0] * f[1]) / det;
        l = [(a - da).clamp(-1.0, 1.0), (b - db).clamp(-1.0, 1.0)];
        if da.abs() + db.abs() < 1e-10 {
            break;
        }
    }
    l
}

/// What a tracer is found in: the mesh, its quadrilaterals, the nodes, the elements (the
/// active ones hold solid), and whether the outlet is open (a tracer below an open outlet face
/// has left).
pub(super) struct TracerMesh<'a> {
    pub mesh: &'a Mesh,
    pub quads: &'a [[usize; 4]],
    pub nodes: &'a NodeState,
    pub elements: &'a ElementState,
    pub outlet_open: bool,
}

/// Seeds `tracers` in `BANDS × ROWS_PER_BAND` rows over the height of the silo `g`'s stored
/// solid, `ACROSS` points across each row's radius (none inside the insert), each in the element
/// of `at` that holds it.
pub(super) fn seed_tracers(tracers: &mut Vec<Tracer>, at: &TracerMesh<'_>, g: &Geometry) {
    let top = g.surface_z();
    let rows = BANDS * ROWS_PER_BAND;
    let mut start = 0;
    for j in 0..rows {
        let z = (j as f64 + 0.5) / rows as f64 * top;
        for i in 0..ACROSS {
            let r = (i as f64 + 0.5) / ACROSS as f64 * g.wall_radius_at(z);
            if at.mesh.cut.as_ref().is_some_and(|c| c.outline.contains([r, z])) {
                continue;
            }
            if let Found::In(e, _) = at.locate([r, z], start) {
                start = e;
                let (band, id) = ((j / ROWS_PER_BAND) as u8, tracers.len() as u32);
                tracers.push(Tracer { p: [r, z], elem: e, band, id });
            }
        }
    }
}

/// Moves `tracers` with the material velocity of `at`'s nodes over `h` s (forward Euler in
/// sub-steps of at most a quarter of the holding element's size); those that leave through the
/// outlet are dropped.
pub(super) fn advect_tracers(tracers: &mut Vec<Tracer>, at: &TracerMesh<'_>, h: f64) {
    tracers.retain_mut(|tr| {
        let mut left = h;
        for _ in 0..64 {
            let (e, l) = match at.locate(tr.p, tr.elem) {
                Found::In(e, l) => (e, l),
                Found::Out => return false,
            };
            tr.elem = e;
            let n = shape(l);
            let q = at.quads[e];
            let v = (0..4).fold([0.0, 0.0], |a, k| {
                [a[0] + n[k] * at.nodes.v[q[k]][0], a[1] + n[k] * at.nodes.v[q[k]][1]]
            });
            let speed = v[0].hypot(v[1]);
            let (r, z) = quad_coords(q, &at.nodes.x);
            let size = Kinematics::of(&r, &z).characteristic_length(&r, &z);
            let step = if speed > 0.0 { left.min(0.25 * size / speed) } else { left };
            tr.p = [(tr.p[0] + step * v[0]).max(0.0), tr.p[1] + step * v[1]];
            left -= step;
            if left <= 0.0 {
                break;
            }
        }
        if let Some(c) = &at.mesh.cut
            && c.outline.contains(tr.p)
        {
            // carried into the insert by the interpolated velocity: back onto its outline
            tr.p = c.outline.closest(tr.p).0;
        }
        !matches!(at.locate(tr.p, tr.elem), Found::Out)
    });
}

impl TracerMesh<'_> {
    /// The element that holds p: a walk across the structured grid from element `start`, each
    /// step across the edge that p lies farthest outside of.
    fn locate(&self, p: [f64; 2], start: usize) -> Found {
        let (nr, nz) = (self.mesh.nr, self.mesh.nz);
        let x_of = |q: [usize; 4]| q.map(|n| self.nodes.x[n]);
        let mut e = start.min(self.quads.len() - 1);
        for _ in 0..4 * (nr + nz) {
            let x = x_of(self.quads[e]);
            // signed distance of p inside each edge (counter-clockwise: inside is on the left)
            let mut worst = (0.0, 4);
            for k in 0..4 {
                let (a, b) = (x[k], x[(k + 1) % 4]);
                let (ex, ez) = (b[0] - a[0], b[1] - a[1]);
                let len = ex.hypot(ez).max(1e-300);
                let d = (ex * (p[1] - a[1]) - ez * (p[0] - a[0])) / len;
                if d < worst.0 {
                    worst = (d, k);
                }
            }
            let (i, j) = (e % nr, e / nr);
            // the neighbour across edge k: 0 bottom, 1 outer, 2 top, 3 inner
            let next = match worst.1 {
                0 if j == 0 => {
                    let outlet = self.elements.outlet_face[i] && self.outlet_open;
                    return if outlet { Found::Out } else { Found::In(e, local_coordinates(&x, p)) };
                }
                0 => Some(e - nr),
                1 if i + 1 < nr => Some(e + 1),
                2 if j + 1 < nz => Some(e + nr),
                3 if i > 0 => Some(e - 1),
                _ => None,
            };
            match next {
                Some(n) if self.elements.active[n] && !self.mesh.is_void(n) => e = n,
                _ => return Found::In(e, local_coordinates(&x, p)),
            }
        }
        Found::In(e, local_coordinates(&x_of(self.quads[e]), p))
    }
}

impl FemSolver {
    /// Seeds the tracers (`seed_tracers`) and starts their clock.
    pub(super) fn seed_tracers(&mut self) {
        let FemSolver { mesh, quads, nodes, elements, walls, scene, tracers, .. } = self;
        let at = TracerMesh { mesh, quads, nodes, elements, outlet_open: walls.outlet_open() };
        seed_tracers(tracers, &at, &scene.geometry);
        self.tracer_t = self.t;
    }

    /// Moves the tracers with the material velocity over the time since their last move, once
    /// `TRACER_INTERVAL_S` has passed (`advect_tracers`; the nodal velocities are those of the
    /// present step).
    pub(super) fn advect_tracers(&mut self) {
        let h = self.t - self.tracer_t;
        if self.tracers.is_empty() || h < TRACER_INTERVAL_S {
            return;
        }
        self.tracer_t = self.t;
        let FemSolver { mesh, quads, nodes, elements, walls, tracers, .. } = self;
        let at = TracerMesh { mesh, quads, nodes, elements, outlet_open: walls.outlet_open() };
        advect_tracers(tracers, &at, h);
    }

    /// The tracer points, carried with the material since the outlet opened, as the snapshot
    /// carries them.
    pub fn tracers(&self) -> Vec<TracerDot> {
        self.tracers.iter().map(|t| TracerDot { r_m: t.p[0], z_m: t.p[1], band: t.band, id: t.id }).collect()
    }
}
