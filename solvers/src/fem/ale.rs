//! Uncoupled ALE (Benson 1992, CMAME 99:235; as in the FE-ALE papers of docs/theory.md §5(a)–(b);
//! docs/numerics.md §1.10): after Lagrangian steps the mesh is smoothed back towards the regular
//! structured mesh — interior nodes to the regular map, wall nodes sliding along the wall, the
//! free surface Lagrangian, the outlet Eulerian — and the element fields are remapped by the
//! volume each element face swept (donor cell plus a minmod-limited MUSCL slope: conservative,
//! monotone, second order), nodal velocities by linear interpolation in the upwind element.

use super::mesh::Mesh;
use super::polygon::polygon_moment;

/// Number of remapped element fields: density, σ_rr, σ_zz, σ_θθ, σ_rz, equivalent plastic strain.
pub const FIELDS: usize = 6;

/// Exact volume per radian of element e for node positions x.
#[inline]
pub fn element_volume(mesh: &Mesh, x: &[[f64; 2]], e: usize) -> f64 {
    let q = mesh.quad(e);
    polygon_moment(&[x[q[0]], x[q[1]], x[q[2]], x[q[3]]])
}

/// Growth of the element on the left of the directed edge a→b when the edge moves from
/// (a0, b0) to (a1, b1): −∫ r dA of the swept quadrilateral (a0, b0, b1, a1), m³/rad.
#[inline]
fn edge_growth(a0: [f64; 2], b0: [f64; 2], a1: [f64; 2], b1: [f64; 2]) -> f64 {
    -polygon_moment(&[a0, b0, b1, a1])
}

fn minmod(a: f64, b: f64) -> f64 {
    if a * b <= 0.0 {
        0.0
    } else if a.abs() < b.abs() {
        a
    } else {
        b
    }
}

/// What one remap did.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RemapReport {
    /// Mass that left through the outlet faces, kg/rad.
    pub mass_out: f64,
    /// Largest |swept volume| / donor volume over all faces (the remap Courant number).
    pub courant: f64,
}

/// Second-order upwind exchange through one interior face between `plus` and `minus` (the
/// element on the face's positive and negative side along the slope direction): the face sweeps
/// the volume `g` (m³/rad) into `plus` (g < 0: into `minus`); the donor's face value comes from its
/// limited slope, reduced by the Courant number c (Van Leer's MUSCL donor cell). Raises `courant`.
fn face_exchange(
    content: &mut [[f64; FIELDS]],
    q: &[[f64; FIELDS]],
    slope: &[[f64; FIELDS]],
    v_old: &[f64],
    (plus, minus): (usize, usize),
    g: f64,
    courant: &mut f64,
) {
    let (donor, face_sign) = if g > 0.0 { (minus, 1.0) } else { (plus, -1.0) };
    let c = (g.abs() / v_old[donor].max(1e-300)).min(1.0);
    *courant = courant.max(c);
    for f in 0..FIELDS {
        let val = q[donor][f] + face_sign * 0.5 * slope[donor][f] * (1.0 - c);
        content[plus][f] += g * val;
        content[minus][f] -= g * val;
    }
}

/// Remaps element fields `q` (per element: [ρ kg/m³, σ_rr, σ_zz, σ_θθ, σ_rz Pa, ε̄ᵖ]) from the mesh
/// `x_old` to `x_new` (same topology). `outlet_face[i]` marks the bottom face of element (i, 0) as
/// an outflow face. Faces on the other boundaries exchange nothing (the content stays in its
/// element), nor do the faces of the insert's void elements. Returns the outflow and the Courant
/// number.
pub fn remap(
    mesh: &Mesh,
    x_old: &[[f64; 2]],
    x_new: &[[f64; 2]],
    q: &mut [[f64; FIELDS]],
    outlet_face: &[bool],
) -> RemapReport {
    remap_rows(mesh, x_old, x_new, q, outlet_face, mesh.nz)
}

/// As `remap`, for the lowest `rows` element rows only: the nodes of node row `rows` and above
/// must not have moved (x_new = x_old there), so no face above those rows sweeps any volume and
/// the elements above keep their fields. A remap of the outlet's region costs its share of the
/// mesh.
pub fn remap_rows(
    mesh: &Mesh,
    x_old: &[[f64; 2]],
    x_new: &[[f64; 2]],
    q: &mut [[f64; FIELDS]],
    outlet_face: &[bool],
    rows: usize,
) -> RemapReport {
    let nr = mesh.nr;
    let nz = rows.min(mesh.nz);
    debug_assert!(nz == mesh.nz || (nz * (nr + 1)..mesh.n_nodes()).all(|n| x_old[n] == x_new[n]));
    let ne = nz * nr;
    let v_old: Vec<f64> = (0..ne).map(|e| element_volume(mesh, x_old, e)).collect();
    let v_new: Vec<f64> = (0..ne).map(|e| element_volume(mesh, x_new, e)).collect();
    // limited slopes in the i and j directions
    let mut si = vec![[0.0; FIELDS]; ne];
    let mut sj = vec![[0.0; FIELDS]; ne];
    for j in 0..nz {
        for i in 0..nr {
            let e = mesh.element(i, j);
            // no slope across the domain's edges, nor next to the insert's void elements
            let slope_i = i > 0 && i + 1 < nr && !mesh.is_void(e + 1) && !mesh.is_void(e - 1);
            let slope_j = j > 0 && j + 1 < mesh.nz && !mesh.is_void(e + nr) && !mesh.is_void(e - nr);
            for f in 0..FIELDS {
                if slope_i {
                    si[e][f] = minmod(q[e + 1][f] - q[e][f], q[e][f] - q[e - 1][f]);
                }
                if slope_j {
                    sj[e][f] = minmod(q[e + nr][f] - q[e][f], q[e][f] - q[e - nr][f]);
                }
            }
        }
    }
    // integrated content Q = q V
    let mut content: Vec<[f64; FIELDS]> = (0..ne).map(|e| q[e].map(|v| v * v_old[e])).collect();
    let mut report = RemapReport::default();
    let node = |i: usize, j: usize| mesh.node(i, j);
    // vertical faces: left element L = (i−1, j), right element R = (i, j); the face is R's left
    // edge, directed (i, j+1) → (i, j)
    for j in 0..nz {
        for i in 1..nr {
            let (a, b) = (node(i, j + 1), node(i, j));
            let g = edge_growth(x_old[a], x_old[b], x_new[a], x_new[b]);
            let (r_el, l_el) = (mesh.element(i, j), mesh.element(i - 1, j));
            if mesh.is_void(r_el) || mesh.is_void(l_el) {
                continue;
            }
            // g > 0: R grows, takes from L through L's right face; g < 0: L takes from R's left face
            face_exchange(&mut content, q, &si, &v_old, (r_el, l_el), g, &mut report.courant);
        }
    }
    // horizontal faces: below B = (i, j−1), above A = (i, j); the face is A's bottom edge,
    // directed (i, j) → (i+1, j)
    for j in 0..nz {
        for i in 0..nr {
            let (a, b) = (node(i, j), node(i + 1, j));
            let g = edge_growth(x_old[a], x_old[b], x_new[a], x_new[b]);
            let a_el = mesh.element(i, j);
            if j == 0 {
                // outflow: the bottom edge moved up into the element (g < 0) over material that left
                if outlet_face[i] && g < 0.0 {
                    let c = (-g / v_old[a_el].max(1e-300)).min(1.0);
                    report.courant = report.courant.max(c);
                    let rho = q[a_el][0] - 0.5 * sj[a_el][0] * (1.0 - c);
                    let out = -g * rho;
                    report.mass_out += out;
                    for f in 0..FIELDS {
                        let val = q[a_el][f] - 0.5 * sj[a_el][f] * (1.0 - c);
                        content[a_el][f] += g * val;
                    }
                }
                continue;
            }
            let b_el = mesh.element(i, j - 1);
            if mesh.is_void(a_el) || mesh.is_void(b_el) {
                continue;
            }
            face_exchange(&mut content, q, &sj, &v_old, (a_el, b_el), g, &mut report.courant);
        }
    }
    for e in 0..ne {
        if v_new[e] > 0.0 {
            for f in 0..FIELDS {
                q[e][f] = content[e][f] / v_new[e];
            }
        }
    }
    report
}

/// Largest remap Courant number of one piece of `remap_in_pieces`.
pub const PIECE_COURANT: f64 = 0.5;

/// As `remap_rows`, with the node motion split into equal straight pieces, each remapped in turn,
/// as many as keep every piece's Courant number at most `PIECE_COURANT` (up to 64): a face that
/// sweeps more than its donor's volume in one remap would take more than the donor holds, and
/// the density would turn negative (clamped: mass created) and run away. Returns the outflow
/// summed over the pieces, the largest Courant number of a piece, and the number of pieces.
pub fn remap_in_pieces(
    mesh: &Mesh,
    x_old: &[[f64; 2]],
    x_new: &[[f64; 2]],
    q: &mut [[f64; FIELDS]],
    outlet_face: &[bool],
    rows: usize,
) -> (RemapReport, usize) {
    let q0 = q.to_vec();
    // one piece (nearly always): no intermediate meshes
    let total = remap_rows(mesh, x_old, x_new, q, outlet_face, rows);
    if total.courant <= PIECE_COURANT {
        return (total, 1);
    }
    q.copy_from_slice(&q0);
    let mut pieces = (total.courant / PIECE_COURANT).ceil().max(2.0) as usize;
    loop {
        let mut total = RemapReport::default();
        let mut from = x_old.to_vec();
        for k in 1..=pieces {
            let to: Vec<[f64; 2]> = if k == pieces {
                x_new.to_vec()
            } else {
                let t = k as f64 / pieces as f64;
                x_old
                    .iter()
                    .zip(x_new)
                    .map(|(a, b)| [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])])
                    .collect()
            };
            let rep = remap_rows(mesh, &from, &to, q, outlet_face, rows);
            total.mass_out += rep.mass_out;
            total.courant = total.courant.max(rep.courant);
            from = to;
        }
        if total.courant <= PIECE_COURANT || pieces >= 64 {
            return (total, pieces);
        }
        q.copy_from_slice(&q0);
        let more = (pieces as f64 * total.courant / PIECE_COURANT).ceil() as usize;
        pieces = more.max(2 * pieces).min(64);
    }
}

/// Nodal velocities at the new node positions by first-order upwind interpolation along the grid
/// lines: v(x_new) = v + c_i (v_up,i − v) + c_j (v_up,j − v), the upwind neighbours taken in the
/// direction of the move and c the fraction of the grid spacing moved (clamped to [0, 1]), so the
/// remapped velocities stay within their neighbours' range (monotone).
pub fn remap_velocity(mesh: &Mesh, x_old: &[[f64; 2]], x_new: &[[f64; 2]], v: &mut [[f64; 2]]) {
    let (nr, nz) = (mesh.nr, mesh.nz);
    let old_v = v.to_vec();
    for j in 0..=nz {
        for i in 0..=nr {
            let n = mesh.node(i, j);
            let d = [x_new[n][0] - x_old[n][0], x_new[n][1] - x_old[n][1]];
            if d[0] == 0.0 && d[1] == 0.0 {
                continue;
            }
            let mut acc = [0.0; 2];
            // along the grid line in i and in j: the neighbour that lies on the side of the move
            for (vertical, lo, hi) in [
                (false, (i > 0).then(|| mesh.node(i - 1, j)), (i < nr).then(|| mesh.node(i + 1, j))),
                (true, (j > 0).then(|| mesh.node(i, j - 1)), (j < nz).then(|| mesh.node(i, j + 1))),
            ] {
                let mut best: Option<(f64, usize)> = None;
                // the nodes inside the insert are fixed and massless. Along a column, the node
                // across the insert's flat underside or top stands for the insert's surface: a
                // node moved back towards it takes the surface's normal velocity, zero (the solid
                // does not pass through the insert), and keeps its tangential one (it slides).
                // Along a row (the insert's side) no upwind velocity is taken from inside.
                for m in [lo, hi]
                    .into_iter()
                    .flatten()
                    .filter(|&m| vertical || !mesh.inside_insert(m % (nr + 1), m / (nr + 1)))
                {
                    let e = [x_old[m][0] - x_old[n][0], x_old[m][1] - x_old[n][1]];
                    let len2 = e[0] * e[0] + e[1] * e[1];
                    if len2 <= 0.0 {
                        continue;
                    }
                    let c = (d[0] * e[0] + d[1] * e[1]) / len2;
                    if c > 0.0 && best.is_none_or(|(b, _)| c > b) {
                        best = Some((c, m));
                    }
                }
                if let Some((c, m)) = best {
                    let c = c.min(1.0);
                    if mesh.inside_insert(m % (nr + 1), m / (nr + 1)) {
                        // across a flat face of the insert: its normal velocity, zero; the
                        // tangential (radial) one slides on
                        acc[1] -= c * old_v[n][1];
                    } else {
                        acc[0] += c * (old_v[m][0] - old_v[n][0]);
                        acc[1] += c * (old_v[m][1] - old_v[n][1]);
                    }
                }
            }
            v[n] = [old_v[n][0] + acc[0], old_v[n][1] + acc[1]];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{Resolution, resolve_preset};

    fn mesh_and_nodes() -> (Mesh, Vec<[f64; 2]>) {
        let s = resolve_preset("edinburgh-flat").unwrap();
        let m = Mesh::build(&s.geometry, Resolution::Coarse, 2);
        let mut x = vec![[0.0; 2]; m.n_nodes()];
        for j in 0..=m.nz {
            for i in 0..=m.nr {
                x[m.node(i, j)] = m.reference_position(&s.geometry, i, j);
            }
        }
        (m, x)
    }

    /// The swept-face fluxes are exactly the change of each element's volume, so a uniform field
    /// stays uniform (and total content is conserved) under any interior node motion.
    #[test]
    fn a_uniform_field_survives_an_interior_shuffle_exactly() {
        let (m, x0) = mesh_and_nodes();
        let mut x1 = x0.clone();
        for j in 1..m.nz {
            for i in 1..m.nr {
                let n = m.node(i, j);
                x1[n][0] += 0.002 * ((i * 7 + j * 3) % 5) as f64 / 5.0;
                x1[n][1] -= 0.003 * ((i * 5 + j) % 3) as f64 / 3.0;
            }
        }
        let mut q = vec![[1500.0, -1.0, -2.0, -1.0, 0.1, 0.01]; m.n_elements()];
        let rep = remap(&m, &x0, &x1, &mut q, &vec![false; m.nr]);
        assert_eq!(rep.mass_out, 0.0);
        for e in 0..m.n_elements() {
            assert!((q[e][0] - 1500.0).abs() < 1e-9, "element {e}: {}", q[e][0]);
            assert!((q[e][2] + 2.0).abs() < 1e-12);
        }
    }

    /// The remap of the lowest rows only (`remap_rows`, the solver's remap between whole-mesh
    /// ones) must give what the whole-mesh remap gives for the same node motion, which moves no
    /// node of the rows above: the same fields in the rows remapped (to rounding) and the fields
    /// above untouched, bit for bit.
    #[test]
    fn remapping_the_lowest_rows_only_agrees_with_the_whole_mesh_remap() {
        let (m, x0) = mesh_and_nodes();
        let rows = m.nz / 3;
        let mut x1 = x0.clone();
        for j in 1..rows {
            for i in 1..m.nr {
                let n = m.node(i, j);
                x1[n][0] += 0.001 * ((i * 7 + j * 3) % 5) as f64 / 5.0;
                x1[n][1] -= 0.0015 * ((i * 5 + j) % 3) as f64 / 3.0;
            }
        }
        let mut outlet = vec![false; m.nr];
        outlet[0] = true;
        // the outlet face moves up at the axis: material leaves
        x1[m.node(0, 0)][1] += 0.001;
        let q0: Vec<[f64; FIELDS]> = (0..m.n_elements())
            .map(|e| {
                let f = ((e * 13) % 7) as f64;
                [1400.0 + 10.0 * f, -1e3 - 50.0 * f, -2e3 + 30.0 * f, -1e3, 20.0 * f, 0.01 * f]
            })
            .collect();
        let (mut whole, mut lower) = (q0.clone(), q0.clone());
        let rw = remap(&m, &x0, &x1, &mut whole, &outlet);
        let rl = remap_rows(&m, &x0, &x1, &mut lower, &outlet, rows);
        assert!(rw.mass_out > 0.0 && rw.mass_out == rl.mass_out);
        for e in 0..m.n_elements() {
            for f in 0..FIELDS {
                if e < rows * m.nr {
                    let tol = 1e-12 * q0[e][f].abs().max(1.0);
                    assert!((lower[e][f] - whole[e][f]).abs() <= tol, "element {e} field {f}");
                } else {
                    assert_eq!(lower[e][f], q0[e][f], "element {e} above the remapped rows");
                }
            }
        }
        // and the test moves something
        assert!((0..rows * m.nr).any(|e| (lower[e][0] - q0[e][0]).abs() > 1.0));
    }

    /// Regression: corn-hopper coarse diverged after 21 s of discharge (a rounding change had
    /// moved its trajectory): an outlet element squashed between remaps made a face sweep more
    /// than its donor held, the density turned negative, was clamped (mass created), and the
    /// outflow ran to 10³⁰⁰ kg. The remap now splits such a motion into pieces of Courant number
    /// at most ½. Here node rows 1–4 rise by 1.5 bottom-row heights at once (Courant 1.1 at the
    /// second row): split, the remap keeps the mass and the old density's bounds.
    #[test]
    fn a_remap_past_its_donors_volume_is_split_and_stays_monotone() {
        let (m, x0) = mesh_and_nodes();
        let h0 = x0[m.node(0, 1)][1] - x0[m.node(0, 0)][1];
        let mut x1 = x0.clone();
        for j in 1..=4 {
            for i in 0..=m.nr {
                x1[m.node(i, j)][1] += 1.5 * h0;
            }
        }
        let q0: Vec<[f64; FIELDS]> = (0..m.n_elements())
            .map(|e| [if (e / m.nr) % 2 == 0 { 1500.0 } else { 100.0 }, 0.0, 0.0, 0.0, 0.0, 0.0])
            .collect();
        let mass = |q: &[[f64; FIELDS]], x: &[[f64; 2]]| -> f64 {
            (0..m.n_elements()).map(|e| q[e][0] * element_volume(&m, x, e)).sum()
        };
        let outlet = vec![false; m.nr];
        let mut whole = q0.clone();
        let once = remap(&m, &x0, &x1, &mut whole, &outlet);
        // (the reported Courant number is capped at 1)
        assert!(once.courant >= 1.0, "the motion must outrun a donor: Courant {}", once.courant);
        let (lo, hi) = whole.iter().fold((f64::INFINITY, 0.0f64), |(a, b), v| (a.min(v[0]), b.max(v[0])));
        assert!(
            lo < 100.0 - 1e-6 || hi > 1500.0 + 1e-6,
            "one remap stays in bounds ({lo}, {hi}): the test is moot"
        );
        let mut split = q0.clone();
        let (rep, pieces) = remap_in_pieces(&m, &x0, &x1, &mut split, &outlet, m.nz);
        assert!(pieces > 2 && rep.courant <= PIECE_COURANT, "{pieces} pieces, Courant {}", rep.courant);
        assert!((mass(&split, &x1) / mass(&q0, &x0) - 1.0).abs() < 1e-12);
        assert!(split.iter().all(|v| v[0] >= 100.0 - 1e-9 && v[0] <= 1500.0 + 1e-9));
    }

    /// Regression: Edinburgh with an inverted cone 1.5 outlet diameters over the outlet diverged
    /// after 6 s (NaN). The node on the cone's flat underside at the axis, over the cavity under
    /// it, kept a downward velocity of 5–10 m/s for seconds: each Lagrangian interval carried it
    /// down, the remap put it back, and its velocity was kept because its upwind neighbour is
    /// inside the insert. That node now takes the insert's normal velocity, zero, in proportion
    /// to the distance it was moved back, and keeps its radial one (it slides).
    #[test]
    fn a_node_moved_back_to_the_inserts_underside_loses_its_normal_velocity_only() {
        let s = resolve_preset("corn-hopper-insert").unwrap();
        let m = Mesh::build(&s.geometry, Resolution::Coarse, 2);
        let cut = m.cut.clone().expect("the preset has an insert");
        let mut x_new = vec![[0.0; 2]; m.n_nodes()];
        for j in 0..=m.nz {
            for i in 0..=m.nr {
                x_new[m.node(i, j)] = m.reference_position(&s.geometry, i, j);
            }
        }
        let (i, j) = (cut.column / 2, cut.row_bottom);
        assert!(m.inside_insert(i, j + 1) && !m.inside_insert(i, j));
        let n = m.node(i, j);
        let delta = 0.002;
        let mut x_old = x_new.clone();
        x_old[n][1] -= delta;
        let mut v = vec![[0.0; 2]; m.n_nodes()];
        v[n] = [0.3, -2.0];
        remap_velocity(&m, &x_old, &x_new, &mut v);
        // the share of the way back to the insert's surface; the neighbours along the row (at
        // rest) take a little more, in both components (their share is δ² / Δr², under 1 %)
        let c = delta / (x_new[m.node(i, j + 1)][1] - x_old[n][1]);
        assert!(c > 0.02, "{c}");
        assert!(v[n][1] < 0.0 && -v[n][1] <= 2.0 * (1.0 - 0.95 * c), "v_z {} for a share {c}", v[n][1]);
        assert!((v[n][0] / 0.3 - 1.0).abs() < 0.01, "v_r {}", v[n][0]);
    }

    /// Moving the outlet face up by δ at the axis removes ρ ∫ r dA of the swept triangle
    /// (δ r_o² / 6) through the outlet, and
    /// the remapped density stays within the old range (monotone).
    #[test]
    fn lifting_the_outlet_face_sends_the_swept_mass_out_and_stays_monotone() {
        let (m, x_new) = mesh_and_nodes();
        let mut x_old = x_new.clone();
        let delta = 0.002;
        // the Lagrangian mesh had moved down by δ at the axis node; the rim node (i = 1) sits on
        // the floor edge
        x_old[m.node(0, 0)][1] -= delta;
        let mut q: Vec<[f64; FIELDS]> =
            (0..m.n_elements()).map(|e| [1400.0 + (e % 3) as f64 * 10.0, 0.0, 0.0, 0.0, 0.0, 0.0]).collect();
        let before: Vec<f64> = q.iter().map(|v| v[0]).collect();
        let mut outlet = vec![false; m.nr];
        outlet[0] = true;
        let rep = remap(&m, &x_old, &x_new, &mut q, &outlet);
        let r_out = x_new[m.node(1, 0)][0];
        let strip = r_out * r_out * delta / 6.0;
        assert!(rep.mass_out > 0.0);
        assert!(
            (rep.mass_out / (before[0] * strip) - 1.0).abs() < 0.05,
            "{}",
            rep.mass_out / (before[0] * strip)
        );
        let (lo, hi) = (1400.0, 1420.0);
        assert!(q.iter().all(|v| v[0] >= lo - 1e-9 && v[0] <= hi + 1e-9));
    }
}
