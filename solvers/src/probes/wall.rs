//! Wall pressure per height band: contact forces summed over a band, divided by the band's wall area.

use crate::engine::{WallProfile, WallSample};
use crate::scene::Geometry;

/// Height bands along the wall (cylinder and hopper) that collect contact forces.
#[derive(Debug, Clone)]
pub struct WallBands {
    /// Band edges, m above the outlet plane, increasing.
    edges: Vec<f64>,
    /// Wall area of each band, m² (already multiplied by the modelled sector fraction).
    area: Vec<f64>,
    normal: Vec<f64>,
    shear: Vec<f64>,
}

impl WallBands {
    /// `n` equal bands from the outlet plane to the top of the wall, for a model that holds the
    /// fraction `sector_fraction` of the full circle (1 for axisymmetric FEM rings, θ/360° for a
    /// DEM wedge).
    pub fn new(geometry: &Geometry, n: usize, sector_fraction: f64) -> Self {
        let n = n.max(1);
        let top = geometry.top_z();
        let edges: Vec<f64> = (0..=n).map(|i| top * i as f64 / n as f64).collect();
        let area = edges
            .windows(2)
            .map(|w| {
                // Lateral area of the frustum between the two heights: π (r1 + r2) × slant length.
                let (r1, r2) = (geometry.wall_radius_at(w[0]), geometry.wall_radius_at(w[1]));
                let slant = ((w[1] - w[0]).powi(2) + (r2 - r1).powi(2)).sqrt();
                std::f64::consts::PI * (r1 + r2) * slant * sector_fraction
            })
            .collect();
        WallBands { edges, area, normal: vec![0.0; n], shear: vec![0.0; n] }
    }

    /// Clears the collected forces.
    pub fn clear(&mut self) {
        self.normal.iter_mut().for_each(|f| *f = 0.0);
        self.shear.iter_mut().for_each(|f| *f = 0.0);
    }

    /// Adds a wall contact force at height z: normal (compression positive) and shear magnitude, N.
    pub fn add(&mut self, z: f64, f_normal: f64, f_shear: f64) {
        let n = self.normal.len();
        let top = *self.edges.last().unwrap_or(&1.0);
        if !(z.is_finite()) || z < 0.0 || z > top {
            return;
        }
        let i = ((z / top * n as f64) as usize).min(n - 1);
        self.normal[i] += f_normal;
        self.shear[i] += f_shear;
    }

    /// Pressure per band (force over area), at band centres.
    pub fn profile(&self) -> WallProfile {
        let samples = self
            .edges
            .windows(2)
            .enumerate()
            .map(|(i, w)| WallSample {
                z_m: 0.5 * (w[0] + w[1]),
                p_normal_pa: self.normal[i] / self.area[i],
                p_shear_pa: self.shear[i] / self.area[i],
            })
            .collect();
        WallProfile { samples }
    }
}

/// Running time average of wall profiles that share the same heights.
#[derive(Debug, Clone, Default)]
pub struct WallAverage {
    sum: Vec<WallSample>,
    count: usize,
}

impl WallAverage {
    /// Adds one profile to the average (profiles must have the same heights).
    pub fn add(&mut self, p: &WallProfile) {
        if self.count == 0 || self.sum.len() != p.samples.len() {
            self.sum = p.samples.clone();
            self.count = 1;
            return;
        }
        for (s, x) in self.sum.iter_mut().zip(&p.samples) {
            s.p_normal_pa += x.p_normal_pa;
            s.p_shear_pa += x.p_shear_pa;
        }
        self.count += 1;
    }

    /// The average so far, or `None` before the first profile.
    pub fn mean(&self) -> Option<WallProfile> {
        (self.count > 0).then(|| WallProfile {
            samples: self
                .sum
                .iter()
                .map(|s| WallSample {
                    z_m: s.z_m,
                    p_normal_pa: s.p_normal_pa / self.count as f64,
                    p_shear_pa: s.p_shear_pa / self.count as f64,
                })
                .collect(),
        })
    }

    /// Number of profiles averaged.
    pub fn count(&self) -> usize {
        self.count
    }
}
