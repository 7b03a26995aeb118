//! The structured (r, z) mesh of the silo's solid: `nr` × `nz` axisymmetric quadrilaterals mapped
//! onto the silo's section by r = ξ_i · R_wall(z), with rows that end on the filling layers' tops.
//!
//! Node (i, j) has index `j (nr + 1) + i`, element (i, j) index `j nr + i`; element nodes run
//! counter-clockwise in (r, z): (i, j), (i+1, j), (i+1, j+1), (i, j+1).

use crate::scene::{Bottom, Geometry, Resolution};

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
}

impl MeshSizes {
    /// Coarse: about 7 elements across the radius; medium: 14; fine: 28.
    pub fn of(res: Resolution) -> Self {
        match res {
            Resolution::Coarse => MeshSizes {
                outlet_elements: 1,
                dr_max_frac: 1.0 / 7.0,
                dz_over_dr: 2.0,
                growth: 1.35,
                hopper_first_row_m: None,
            },
            Resolution::Medium => MeshSizes {
                outlet_elements: 2,
                dr_max_frac: 1.0 / 14.0,
                dz_over_dr: 2.0,
                growth: 1.25,
                hopper_first_row_m: None,
            },
            Resolution::Fine => MeshSizes {
                outlet_elements: 3,
                dr_max_frac: 1.0 / 28.0,
                dz_over_dr: 2.0,
                growth: 1.15,
                hopper_first_row_m: None,
            },
        }
    }
}

/// The logical grid and its reference (stress-free, as-filled) coordinates.
#[derive(Debug, Clone)]
pub struct Mesh {
    pub nr: usize,
    pub nz: usize,
    /// Radial fractions ξ_i of the wall radius, 0 = axis … 1 = wall (nr + 1 values).
    pub xi: Vec<f64>,
    /// Reference node heights z_j, m (nz + 1 values, 0 = outlet plane, last = fill surface).
    pub z_ref: Vec<f64>,
    /// For each filling layer, the first element row above it (layer k = rows layer_rows[k]..layer_rows[k+1]).
    pub layer_rows: Vec<usize>,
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
        let nr = xi.len() - 1;
        let dz_max = s.dz_over_dr * dr_max;
        let dz0 = match g.bottom {
            Bottom::Flat { .. } => (r_out / s.outlet_elements as f64).min(dz_max),
            Bottom::Hopper { .. } => match s.hopper_first_row_m {
                Some(h) => h.min(dz_max),
                None => (2.0 * r_out / nr as f64).max(0.25 * dz_max).min(dz_max),
            },
        };
        let top = g.surface_z();
        let layers = layers.max(1);
        let mut z_ref = vec![0.0];
        let mut layer_rows = vec![0];
        for k in 0..layers {
            let z1 = top * (k + 1) as f64 / layers as f64;
            let h_last = if z_ref.len() > 1 { z_ref[z_ref.len() - 1] - z_ref[z_ref.len() - 2] } else { dz0 };
            let start = z_ref.len();
            graded_to(&mut z_ref, z1, h_last.min(dz_max), dz_max, s.growth);
            debug_assert!(z_ref.len() > start);
            layer_rows.push(z_ref.len() - 1);
        }
        let nz = z_ref.len() - 1;
        Mesh { nr, nz, xi, z_ref, layer_rows }
    }

    pub fn node(&self, i: usize, j: usize) -> usize {
        j * (self.nr + 1) + i
    }
    pub fn element(&self, i: usize, j: usize) -> usize {
        j * self.nr + i
    }
    pub fn n_nodes(&self) -> usize {
        (self.nr + 1) * (self.nz + 1)
    }
    pub fn n_elements(&self) -> usize {
        self.nr * self.nz
    }
    /// The four node indices of element (i, j), counter-clockwise.
    pub fn quad(&self, e: usize) -> [usize; 4] {
        let (i, j) = (e % self.nr, e / self.nr);
        [self.node(i, j), self.node(i + 1, j), self.node(i + 1, j + 1), self.node(i, j + 1)]
    }
    /// Reference position of node (i, j): r = ξ_i R_wall(z_j).
    pub fn reference_position(&self, g: &Geometry, i: usize, j: usize) -> [f64; 2] {
        let z = self.z_ref[j];
        [self.xi[i] * g.wall_radius_at(z), z]
    }
    /// The filling layer an element row belongs to.
    pub fn layer_of_row(&self, j: usize) -> usize {
        self.layer_rows.windows(2).position(|w| j >= w[0] && j < w[1]).unwrap_or(0)
    }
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
}
