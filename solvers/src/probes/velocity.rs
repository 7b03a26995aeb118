//! Builds the (r, z) velocity grid from point samples (DEM particles, FEM nodes or element centres).

use crate::snapshot::VelocityGrid;

/// Collects velocity samples into the cells of a regular (r, z) grid and averages them.
#[derive(Debug, Clone)]
pub struct VelocityAccumulator {
    nr: usize,
    nz: usize,
    r_max: f64,
    z_max: f64,
    sum_r: Vec<f64>,
    sum_z: Vec<f64>,
    weight: Vec<f64>,
}

impl VelocityAccumulator {
    /// A grid of `nr` × `nz` cells over 0 ≤ r ≤ r_max, 0 ≤ z ≤ z_max (m).
    pub fn new(nr: usize, nz: usize, r_max: f64, z_max: f64) -> Self {
        let n = nr.max(1) * nz.max(1);
        VelocityAccumulator {
            nr: nr.max(1),
            nz: nz.max(1),
            r_max,
            z_max,
            sum_r: vec![0.0; n],
            sum_z: vec![0.0; n],
            weight: vec![0.0; n],
        }
    }

    /// Adds a sample at (r, z) m with velocity (v_r, v_z) m/s and a weight (mass or volume).
    pub fn add(&mut self, r: f64, z: f64, v_r: f64, v_z: f64, weight: f64) {
        if !(r.is_finite() && z.is_finite()) || r < 0.0 || z < 0.0 || r > self.r_max || z > self.z_max {
            return;
        }
        let ir = ((r / self.r_max * self.nr as f64) as usize).min(self.nr - 1);
        let iz = ((z / self.z_max * self.nz as f64) as usize).min(self.nz - 1);
        let k = iz * self.nr + ir;
        self.sum_r[k] += weight * v_r;
        self.sum_z[k] += weight * v_z;
        self.weight[k] += weight;
    }

    /// The averaged grid; cells without samples are NaN.
    pub fn grid(&self) -> VelocityGrid {
        let avg = |s: &Vec<f64>| {
            s.iter().zip(&self.weight).map(|(v, w)| if *w > 0.0 { v / w } else { f64::NAN }).collect()
        };
        VelocityGrid {
            nr: self.nr,
            nz: self.nz,
            r_max: self.r_max,
            z_max: self.z_max,
            v_r: avg(&self.sum_r),
            v_z: avg(&self.sum_z),
        }
    }
}
