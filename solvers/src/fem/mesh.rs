//! The structured (r, z) mesh of the silo's solid: `nr` × `nz` axisymmetric quadrilaterals mapped
//! onto the silo's section by r = ξ_i · R_wall(z), with rows that end on the filling layers' tops,
//! the hopper's transition and the insert's corners.
//!
//! Node (i, j) has index `j (nr + 1) + i`, element (i, j) index `j nr + i`; element nodes run
//! counter-clockwise in (r, z): (i, j), (i+1, j), (i+1, j+1), (i, j+1).
//!
//! An insert is cut out as a block of void elements (see `InsertCut`): one node column runs
//! along its outside, two node rows along its underside and its flat top, and the map becomes
//! r = (ξ_i / ξ_k) r_k(z) inside, r = r_k + (ξ_i − ξ_k)/(1 − ξ_k) (R_wall − r_k) outside, with
//! r_k(z) the insert's radius over its height and ξ_k R_wall(z) elsewhere.

use super::insert::InsertOutline;
use crate::scene::{Bottom, Geometry, Resolution};

/// The block of void elements an insert cuts out of the grid: elements (i, j) with
/// i < `column` and `row_bottom` ≤ j < `row_top`.
#[derive(Debug, Clone)]
pub struct InsertCut {
    /// The insert's section in (r, z) as meshed.
    pub outline: InsertOutline,
    /// The node column along the insert's outside (ξ_k R_wall(z_underside) = underside radius).
    pub column: usize,
    /// The node row of the insert's flat underside.
    pub row_bottom: usize,
    /// The node row of the insert's flat top.
    pub row_top: usize,
    /// Height over which column k returns from the top's rim to its regular radius ξ_k R_wall, m
    /// (the row above the top).
    pub blend_m: f64,
}

impl InsertCut {
    /// Radius of node column k at height z for the local wall radius r_wall, m.
    pub fn column_radius(&self, xi_k: f64, z: f64, r_wall: f64) -> f64 {
        let regular = xi_k * r_wall;
        let o = &self.outline;
        if z < o.bottom_z() {
            regular
        } else if z <= o.top_z() {
            o.radius_at(z)
        } else {
            let s = ((z - o.top_z()) / self.blend_m.max(1e-9)).min(1.0);
            o.top_radius() + s * (regular - o.top_radius())
        }
    }
}

/// Target element sizes of a resolution level.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshSizes {
    /// Elements across the outlet radius.
    pub outlet_elements: usize,
    /// Largest radial element size, as a fraction of the cylinder radius.
    pub dr_max_frac: f64,
    /// Largest vertical element size, as a multiple of the largest radial size.
    pub dz_over_dr: f64,
    /// Size growth factor from the outlet outwards and upwards.
    pub growth: f64,
    /// Height of the first element row over a hopper outlet, m (`None`: the resolution's rule,
    /// at least a quarter of the largest row height).
    pub hopper_first_row_m: Option<f64>,
    /// On a flat floor with at least two elements across the outlet radius, the heights between
    /// which the columns widen above the outlet (`Mesh::xi_top`), in outlet radii; `None`: no fan.
    pub fan_out: Option<[f64; 2]>,
}

impl MeshSizes {
    /// Coarse: about 7 elements across the radius; medium: 14; fine: 28.
    pub fn of(res: Resolution) -> Self {
        match res {
            Resolution::Coarse | Resolution::Live => MeshSizes {
                outlet_elements: 1,
                dr_max_frac: 1.0 / 7.0,
                dz_over_dr: 2.0,
                growth: 1.35,
                hopper_first_row_m: None,
                fan_out: None,
            },
            Resolution::Medium => MeshSizes {
                outlet_elements: 2,
                dr_max_frac: 1.0 / 14.0,
                dz_over_dr: 2.0,
                growth: 1.25,
                hopper_first_row_m: None,
                fan_out: None,
            },
            Resolution::Fine => MeshSizes {
                outlet_elements: 3,
                dr_max_frac: 1.0 / 28.0,
                dz_over_dr: 2.0,
                growth: 1.15,
                hopper_first_row_m: None,
                fan_out: None,
            },
        }
    }
}

/// The logical grid and its reference (stress-free, as-filled) coordinates.
#[derive(Debug, Clone)]
pub struct Mesh {
    /// Element columns, axis to wall.
    pub nr: usize,
    /// Element rows, outlet plane up.
    pub nz: usize,
    /// Radial fractions ξ_i of the wall radius at the floor, 0 = axis … 1 = wall (nr + 1 values).
    pub xi: Vec<f64>,
    /// Radial fractions above the fan (see `xi_at`): on a flat floor with the outlet refined for
    /// discharge, the narrow columns over the outlet widen upwards to even ones, so that only the
    /// elements round the outlet need the outlet's short stable step.
    pub xi_top: Vec<f64>,
    /// Heights between which the columns fan out from `xi` to `xi_top`, m (equal: no fan).
    pub fan_z: [f64; 2],
    /// Reference node heights z_j, m (nz + 1 values, 0 = outlet plane, last = fill surface).
    pub z_ref: Vec<f64>,
    /// For each filling layer, the first element row above it (layer k = rows `layer_rows[k]..layer_rows[k+1]`).
    pub layer_rows: Vec<usize>,
    /// The insert's void block, if the geometry has an insert.
    pub cut: Option<InsertCut>,
}

impl Mesh {
    /// Builds the grid for a geometry at a resolution with `layers` filling layers.
    pub fn build(g: &Geometry, res: Resolution, layers: usize) -> Mesh {
        Self::build_with(g, MeshSizes::of(res), layers)
    }

    /// Builds the grid with explicit sizes (e.g. a resolution's sizes with more elements across
    /// the outlet).
    pub fn build_with(g: &Geometry, s: MeshSizes, layers: usize) -> Mesh {
        let radius = g.radius_m;
        let r_out = 0.5 * g.outlet_diameter();
        let dr_max = s.dr_max_frac * radius;
        let xi = match g.bottom {
            // Flat floor: nodes on the outlet edge, grading outwards to the wall.
            Bottom::Flat { .. } => {
                let d0 = r_out / s.outlet_elements as f64;
                let mut r: Vec<f64> = (0..=s.outlet_elements).map(|i| i as f64 * d0).collect();
                graded_to(&mut r, radius, d0, dr_max, s.growth);
                r.iter().map(|x| x / radius).collect()
            }
            // Hopper: the bottom row is the outlet itself; uniform fractions of the local radius.
            Bottom::Hopper { .. } => {
                let n = ((1.0 / s.dr_max_frac).round() as usize).max(3);
                (0..=n).map(|i| i as f64 / n as f64).collect::<Vec<f64>>()
            }
        };
        let outline = g.insert.as_ref().map(InsertOutline::of);
        let mut xi = xi;
        let column = outline.as_ref().map(|o| {
            let target = o.bottom_radius() / g.wall_radius_at(o.bottom_z());
            let rim = match g.bottom {
                Bottom::Flat { .. } => Some(s.outlet_elements),
                Bottom::Hopper { .. } => None,
            };
            snap_column(&mut xi, target, rim)
        });
        let nr = xi.len() - 1;
        // over a refined flat outlet the columns fan out to even widths between one and four
        // outlet diameters (the converging flow round the outlet keeps the fine columns)
        let (xi_top, fan_z) = match g.bottom {
            Bottom::Flat { .. } if s.outlet_elements >= 2 && s.fan_out.is_some() => {
                let k = column.unwrap_or(0);
                let top = (0..=nr)
                    .map(|i| match k {
                        0 => i as f64 / nr as f64,
                        _ if i <= k => i as f64 / k as f64 * xi[k],
                        _ => xi[k] + (i - k) as f64 / (nr - k) as f64 * (1.0 - xi[k]),
                    })
                    .collect();
                let [a, b] = s.fan_out.unwrap_or_default();
                (top, [a * r_out, b * r_out])
            }
            _ => (xi.clone(), [0.0, 0.0]),
        };
        let dz_max = s.dz_over_dr * dr_max;
        let dz0 = match g.bottom {
            Bottom::Flat { .. } => (r_out / s.outlet_elements as f64).min(dz_max),
            Bottom::Hopper { .. } => match s.hopper_first_row_m {
                Some(h) => h.min(dz_max),
                None => (2.0 * r_out / nr as f64).max(0.25 * dz_max).min(dz_max),
            },
        };
        let stops = row_stops(g, outline.as_ref(), layers, dz_max);
        let span = outline.as_ref().map(|o| (o.bottom_z(), o.top_z()));
        let (z_ref, layer_rows) = row_heights(&stops, span, dz0, dz_max, s.growth);
        let row_of = |z: f64| z_ref.iter().position(|&y| (y - z).abs() < 1e-9).unwrap_or(0);
        let cut = outline.zip(column).map(|(o, column)| {
            let (row_bottom, row_top) = (row_of(o.bottom_z()), row_of(o.top_z()));
            let blend_m = z_ref.get(row_top + 1).map_or(1.0, |z| z - z_ref[row_top]);
            InsertCut { outline: o, column, row_bottom, row_top, blend_m }
        });
        let nz = z_ref.len() - 1;
        Mesh { nr, nz, xi, xi_top, fan_z, z_ref, layer_rows, cut }
    }

    /// Index of node (i, j): column i from the axis, row j from the bottom.
    pub fn node(&self, i: usize, j: usize) -> usize {
        j * (self.nr + 1) + i
    }
    /// Index of element (i, j): column i from the axis, row j from the bottom.
    pub fn element(&self, i: usize, j: usize) -> usize {
        j * self.nr + i
    }
    /// Number of nodes, (nr + 1) × (nz + 1).
    pub fn n_nodes(&self) -> usize {
        (self.nr + 1) * (self.nz + 1)
    }
    /// Number of elements, nr × nz (void ones of an insert included).
    pub fn n_elements(&self) -> usize {
        self.nr * self.nz
    }
    /// The four node indices of element (i, j), counter-clockwise.
    pub fn quad(&self, e: usize) -> [usize; 4] {
        let (i, j) = (e % self.nr, e / self.nr);
        [self.node(i, j), self.node(i + 1, j), self.node(i + 1, j + 1), self.node(i, j + 1)]
    }
    /// Reference position of node (i, j): r = ξ_i R_wall(z_j) (mapped around the insert).
    pub fn reference_position(&self, g: &Geometry, i: usize, j: usize) -> [f64; 2] {
        let z = self.z_ref[j];
        [self.radius_at(i, z, g.wall_radius_at(z)), z]
    }
    /// Radial fraction of node column i at height z: `xi` below the fan, `xi_top` above it, a
    /// smooth (C¹) blend between.
    #[inline]
    pub fn xi_at(&self, i: usize, z: f64) -> f64 {
        let [a, b] = self.fan_z;
        if b <= a || z <= a {
            return self.xi[i];
        }
        let t = ((z - a) / (b - a)).min(1.0);
        let s = t * t * (3.0 - 2.0 * t);
        self.xi[i] + s * (self.xi_top[i] - self.xi[i])
    }

    /// Radius of node column i at height z for the local wall radius `r_wall`, m.
    pub fn radius_at(&self, i: usize, z: f64, r_wall: f64) -> f64 {
        let xi = self.xi_at(i, z);
        match &self.cut {
            None => xi * r_wall,
            Some(c) => {
                let xk = self.xi_at(c.column, z);
                let rk = c.column_radius(xk, z, r_wall);
                if i <= c.column { xi / xk * rk } else { rk + (xi - xk) / (1.0 - xk) * (r_wall - rk) }
            }
        }
    }
    /// Whether element e lies inside the insert (void: no material, never active).
    pub fn is_void(&self, e: usize) -> bool {
        let (i, j) = (e % self.nr, e / self.nr);
        self.cut.as_ref().is_some_and(|c| i < c.column && j >= c.row_bottom && j < c.row_top)
    }
    /// Whether node (i, j) lies on the insert's outline.
    pub fn on_insert(&self, i: usize, j: usize) -> bool {
        self.cut.as_ref().is_some_and(|c| {
            (i == c.column && j >= c.row_bottom && j <= c.row_top)
                || (i <= c.column && (j == c.row_bottom || j == c.row_top))
        })
    }
    /// Whether node (i, j) lies strictly inside the insert (fixed, massless).
    pub fn inside_insert(&self, i: usize, j: usize) -> bool {
        self.cut.as_ref().is_some_and(|c| i < c.column && j > c.row_bottom && j < c.row_top)
    }
    /// The filling layer an element row belongs to.
    pub fn layer_of_row(&self, j: usize) -> usize {
        self.layer_rows.windows(2).position(|w| j >= w[0] && j < w[1]).unwrap_or(0)
    }
}

/// Moves one interior node of the radial fractions `xi` onto `target` (the nearest movable one;
/// `rim`, if any, stays where it is, as do the axis and the wall) and stretches the nodes between
/// it and its fixed neighbours linearly. Returns its index.
fn snap_column(xi: &mut Vec<f64>, target: f64, rim: Option<usize>) -> usize {
    let n = xi.len() - 1;
    let fixed = |i: usize| i == 0 || i == n || Some(i) == rim;
    let lo_of = |k: usize| (0..k).rev().find(|&i| fixed(i)).unwrap_or(0);
    let hi_of = |k: usize| (k + 1..=n).find(|&i| fixed(i)).unwrap_or(n);
    let k = (1..n)
        .filter(|&i| !fixed(i) && xi[lo_of(i)] < target && target < xi[hi_of(i)])
        .min_by(|&a, &b| (xi[a] - target).abs().total_cmp(&(xi[b] - target).abs()));
    let Some(k) = k else {
        // no movable node between the fixed ones around the target: a new column there
        let k = xi.partition_point(|&x| x < target);
        xi.insert(k, target);
        return k;
    };
    let (lo, hi) = (lo_of(k), hi_of(k));
    let old = xi[k];
    for i in lo + 1..k {
        xi[i] = xi[lo] + (xi[i] - xi[lo]) * (target - xi[lo]) / (old - xi[lo]);
    }
    for i in k + 1..hi {
        xi[i] = xi[hi] - (xi[hi] - xi[i]) * (xi[hi] - target) / (xi[hi] - old);
    }
    xi[k] = target;
    k
}

/// The heights the element rows of a mesh of `g` end on, m, each with whether it tops a filling
/// layer: the tops of the `layers` layers, the insert's corners (`outline`) and a hopper's
/// transition; a layer top within half a row (`dz_max`, m) of a corner moves onto it.
fn row_stops(g: &Geometry, outline: Option<&InsertOutline>, layers: usize, dz_max: f64) -> Vec<(f64, bool)> {
    let top = g.surface_z();
    let layers = layers.max(1);
    // the rows end on the layer tops and on the insert's corners; a layer top within half a
    // row of a corner moves onto it
    let mut stops: Vec<(f64, bool)> =
        (0..layers).map(|k| (top * (k + 1) as f64 / layers as f64, true)).collect();
    // the hopper's transition is a corner of the wall: a row ends there too
    // (unless an insert corner is within a tenth of a row of it: no sliver rows)
    let mut corners: Vec<f64> = outline.iter().flat_map(|o| o.corner_heights()).collect();
    let tz = g.transition_z();
    if matches!(g.bottom, Bottom::Hopper { .. })
        && tz < top
        && corners.iter().all(|z| (z - tz).abs() >= 0.1 * dz_max)
    {
        corners.push(tz);
    }
    corners.sort_by(f64::total_cmp);
    corners.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
    let mut moved = vec![false; layers];
    for &zc in &corners {
        let near = (0..layers - 1)
            .filter(|&k| !moved[k])
            .min_by(|&a, &b| (stops[a].0 - zc).abs().total_cmp(&(stops[b].0 - zc).abs()))
            .filter(|&k| (stops[k].0 - zc).abs() < 0.5 * dz_max);
        match near {
            Some(k) => {
                stops[k].0 = zc;
                moved[k] = true;
            }
            None => stops.push((zc, false)),
        }
    }
    stops.sort_by(|a, b| a.0.total_cmp(&b.0));
    stops.dedup_by(|a, b| {
        (a.0 - b.0).abs() < 1e-9 && {
            b.1 |= a.1;
            true
        }
    });
    stops
}

/// The rows' reference heights from the outlet up, m, graded from the first row's `dz0` to at
/// most `dz_max` (`growth` the ratio of neighbouring rows) and ending on each of `stops`, at least
/// two rows per face along the insert's span `span` (bottom, top), m; and the row that tops each
/// filling layer.
fn row_heights(
    stops: &[(f64, bool)],
    span: Option<(f64, f64)>,
    dz0: f64,
    dz_max: f64,
    growth: f64,
) -> (Vec<f64>, Vec<usize>) {
    let mut z_ref = vec![0.0];
    let mut layer_rows = vec![0];
    for &(z1, layer_top) in stops {
        let h_last = if z_ref.len() > 1 { z_ref[z_ref.len() - 1] - z_ref[z_ref.len() - 2] } else { dz0 };
        let start = z_ref.len();
        let z0 = z_ref[start - 1];
        // along the insert, at least two rows per face between its corners
        let h_max = match span {
            Some((lo, hi)) if z0 >= lo - 1e-9 && z1 <= hi + 1e-9 => dz_max.min(0.5 * (z1 - z0)),
            _ => dz_max,
        };
        graded_to(&mut z_ref, z1, h_last.min(h_max), h_max, growth);
        debug_assert!(z_ref.len() > start);
        if layer_top {
            layer_rows.push(z_ref.len() - 1);
        }
    }
    (z_ref, layer_rows)
}

/// Appends points to `x` (ending at its last value) up to `end`, with steps growing by `growth`
/// from `h0` to at most `h_max`, the last steps evened out so that `end` is hit exactly.
fn graded_to(x: &mut Vec<f64>, end: f64, h0: f64, h_max: f64, growth: f64) {
    let start = *x.last().unwrap_or(&0.0);
    let mut steps = Vec::new();
    let mut h = h0;
    let mut pos = start;
    while pos + 0.5 * h < end {
        h = (h * growth).min(h_max);
        steps.push(h);
        pos += h;
    }
    if steps.is_empty() {
        steps.push(end - start);
    }
    let scale = (end - start) / steps.iter().sum::<f64>();
    let mut p = start;
    for s in steps {
        p += s * scale;
        x.push(p);
    }
    *x.last_mut().unwrap() = end;
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::resolve_preset;

    #[test]
    fn the_coarse_edinburgh_mesh_has_the_outlet_edge_as_a_node_and_eight_layers() {
        let s = resolve_preset("edinburgh-flat").unwrap();
        let m = Mesh::build(&s.geometry, Resolution::Coarse, 8);
        let r_out = 0.02 / 0.35;
        assert!(m.xi.iter().any(|x| (x - r_out).abs() < 1e-12));
        assert_eq!(m.layer_rows.len(), 9);
        assert!((m.z_ref[m.layer_rows[4]] - 2.0).abs() < 1e-12);
        assert!((m.z_ref[m.nz] - 4.0).abs() < 1e-12);
        assert!(m.z_ref.windows(2).all(|w| w[1] > w[0]));
        assert!(m.n_elements() < 800, "{} elements", m.n_elements());
    }

    /// The insert cut out of the grid: every non-void element is a valid (convex,
    /// counter-clockwise) quadrilateral, the void block is the insert's, and the solid's reference
    /// volume is the silo's less the meshed insert's — exactly on a flat floor (straight edges in
    /// (r, z) make the Pappus volumes exact); in the corn hopper to 1e-5, because the insert's
    /// widest section, 0.05 mm above the transition, takes the row the transition would have, and
    /// the wall edge cuts that 0.05 mm corner. Storage and discharge meshes both, the latter with
    /// and without the columns fanning out over the outlet.
    #[test]
    fn the_insert_is_cut_out_of_the_grid_with_the_exact_volume_left_for_the_solid() {
        let corn = resolve_preset("corn-hopper-insert").unwrap().geometry;
        insert_cut_volume(&corn, 1e-5);
        let mut flat = resolve_preset("edinburgh-flat").unwrap().geometry;
        flat.insert = Some(crate::scene::Insert {
            kind: crate::scene::InsertKind::InvertedCone,
            diameter_m: 0.175,
            height_m: 0.06,
            top_angle_deg: 45.0,
        });
        insert_cut_volume(&flat, 1e-12);
    }

    fn insert_cut_volume(g: &Geometry, tolerance: f64) {
        use crate::fem::polygon::polygon_moment;
        let pi = std::f64::consts::PI;
        let (r0, h) = (0.5 * g.outlet_diameter(), g.transition_z());
        let silo = pi * g.radius_m.powi(2) * (g.surface_z() - h)
            + pi * h * (g.radius_m.powi(2) + g.radius_m * r0 + r0 * r0) / 3.0;
        for (first_row, outlet_elements, fan) in
            [(None, 1, None), (Some(0.0025), 4, None), (Some(0.0025), 4, Some([4.0, 16.0]))]
        {
            let mut sizes = MeshSizes::of(Resolution::Coarse);
            sizes.hopper_first_row_m = first_row;
            sizes.outlet_elements = outlet_elements;
            sizes.fan_out = fan;
            let m = Mesh::build_with(g, sizes, 8);
            let c = m.cut.as_ref().expect("an insert cut");
            assert!(c.column >= 1 && c.row_top > c.row_bottom);
            assert_eq!(m.layer_rows.len(), 9);
            let x: Vec<[f64; 2]> =
                (0..m.n_nodes()).map(|n| m.reference_position(g, n % (m.nr + 1), n / (m.nr + 1))).collect();
            let mut solid = 0.0;
            let mut void = 0;
            for e in 0..m.n_elements() {
                let q = m.quad(e);
                let v = polygon_moment(&[x[q[0]], x[q[1]], x[q[2]], x[q[3]]]);
                if m.is_void(e) {
                    void += 1;
                    continue;
                }
                // every corner convex: the element is valid
                for a in 0..4 {
                    let (p, o, n) = (x[q[(a + 3) % 4]], x[q[a]], x[q[(a + 1) % 4]]);
                    let cross = (o[0] - p[0]) * (n[1] - o[1]) - (o[1] - p[1]) * (n[0] - o[0]);
                    assert!(cross > 0.0, "element {e} corner {a}: {p:?} {o:?} {n:?}");
                }
                solid += 2.0 * pi * v;
            }
            assert!(void >= 2, "{void} void elements");
            let expected = silo - c.outline.volume();
            assert!((solid / expected - 1.0).abs() < tolerance, "{solid} vs {expected}");
            // the outline's nodes are on it
            for j in c.row_bottom..=c.row_top {
                let p = x[m.node(c.column, j)];
                assert!(c.outline.closest(p).2.abs() < 1e-12, "node ({}, {j}) at {p:?}", c.column);
            }
        }
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(64))]
        /// Wherever the TUI's slider puts an insert (any preset, either insert kind, any height and
        /// diameter the slider allows, cone angles 5–85°, discharge meshes with and without the
        /// columns fanning out over a flat outlet), the cut grid is valid: the insert's void block is not
        /// empty, every element of the solid is convex and counter-clockwise at its reference
        /// position, the outline's nodes lie on the outline, and the layer rows still rise.
        #[test]
        fn any_insert_the_slider_allows_cuts_a_valid_grid(
            preset in 0usize..4,
            ctc in proptest::bool::ANY,
            height in 0.0f64..1.0,
            diameter in 0.0f64..1.0,
            discharge in proptest::bool::ANY,
            fan in proptest::bool::ANY,
            top_angle in 5.0f64..85.0,
            bottom_angle in 20.0f64..85.0,
            bottom_fraction in 0.0f64..0.9,
        ) {
            use crate::scene::insert_edit::*;
            let name = ["classroom", "corn-hopper", "edinburgh-flat", "leon-wheat"][preset];
            let mut scene = resolve_preset(name).unwrap();
            let mut ins = default_insert(&scene);
            ins.top_angle_deg = top_angle;
            if ctc {
                ins.kind = crate::scene::InsertKind::ConeTopTruncatedBottom {
                    bottom_angle_deg: bottom_angle,
                    bottom_diameter_m: bottom_fraction * ins.diameter_m,
                };
            }
            scene.geometry.insert = Some(ins);
            let (d_lo, d_hi) = (min_insert_diameter(&scene), max_insert_diameter(&scene));
            set_insert_diameter(&mut scene, d_lo + diameter * (d_hi - d_lo));
            let ins = scene.geometry.insert.clone().unwrap();
            let (z_lo, z_hi) = insert_height_range(&scene, &ins);
            proptest::prop_assume!(z_lo.is_finite() && z_hi > z_lo);
            set_insert_height(&mut scene, z_lo + height * (z_hi - z_lo));
            proptest::prop_assume!(crate::scene::validate_scene(&scene).is_ok());
            let g = &scene.geometry;
            let mut sizes = MeshSizes::of(Resolution::Coarse);
            if discharge {
                sizes.outlet_elements = 4;
                sizes.hopper_first_row_m = Some(0.1 * g.outlet_diameter());
                sizes.fan_out = fan.then_some([8.0, 30.0]);
            }
            let m = Mesh::build_with(g, sizes, 8);
            let c = m.cut.as_ref().unwrap();
            proptest::prop_assert!(c.column >= 1 && c.row_top > c.row_bottom);
            proptest::prop_assert!(m.layer_rows.windows(2).all(|w| w[1] > w[0]) && m.layer_rows.len() == 9);
            proptest::prop_assert!(m.z_ref.windows(2).all(|w| w[1] > w[0]));
            let x: Vec<[f64; 2]> = (0..m.n_nodes())
                .map(|n| m.reference_position(g, n % (m.nr + 1), n / (m.nr + 1)))
                .collect();
            for e in (0..m.n_elements()).filter(|&e| !m.is_void(e)) {
                let q = m.quad(e);
                for a in 0..4 {
                    let (p, o, n) = (x[q[(a + 3) % 4]], x[q[a]], x[q[(a + 1) % 4]]);
                    let cross = (o[0] - p[0]) * (n[1] - o[1]) - (o[1] - p[1]) * (n[0] - o[0]);
                    proptest::prop_assert!(cross > 0.0, "{name}: element {e} corner {a}: {p:?} {o:?} {n:?}");
                }
            }
            for j in c.row_bottom..=c.row_top {
                let p = x[m.node(c.column, j)];
                proptest::prop_assert!(c.outline.closest(p).2.abs() < 1e-9);
            }
        }
    }
}
