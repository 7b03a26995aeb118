//! The bed's stress on an (r, z) grid of rings — Love–Weber's σ = (1/V) Σ f ⊗ l over the body
//! pairs whose midpoint falls in a ring, in cylindrical components — and the friction it
//! mobilises, sin φ = (σ₁ − σ₃) / (σ₁ + σ₃) (Mohr–Coulomb), for the calibration's reading of the
//! particles' internal friction where they flow.

use super::math::V3;

/// Axisymmetric stress `[σ_rr, σ_zz, σ_θθ, σ_rz]`, Pa, compression positive.
pub type CylStress = [f64; 4];

/// Rings of the bed, `nr` × `nz` cells over 0 ≤ r ≤ `r_max`, 0 ≤ z ≤ `z_max`, collecting
/// Σ f ⊗ l (N m) and the samples summed, for a model of `sector_fraction` of the full circle.
#[derive(Debug, Clone)]
pub struct StressGrid {
    /// Number of rings across the radius.
    pub nr: usize,
    /// Number of rings up the height.
    pub nz: usize,
    /// Radial extent of the grid, m (from the axis).
    pub r_max: f64,
    /// Vertical extent of the grid, m (from the outlet plane).
    pub z_max: f64,
    sector_fraction: f64,
    sum: Vec<CylStress>,
    samples: u64,
}

impl StressGrid {
    /// An empty grid of `nr` × `nz` rings (at least one each) over 0 ≤ r ≤ `r_max`,
    /// 0 ≤ z ≤ `z_max` (m), for a model of `sector_fraction` of the full circle.
    pub fn new(nr: usize, nz: usize, r_max: f64, z_max: f64, sector_fraction: f64) -> Self {
        let (nr, nz) = (nr.max(1), nz.max(1));
        StressGrid { nr, nz, r_max, z_max, sector_fraction, sum: vec![[0.0; 4]; nr * nz], samples: 0 }
    }

    /// The cell of (r, z), if inside the grid.
    pub fn cell(&self, r: f64, z: f64) -> Option<usize> {
        if !(r >= 0.0 && r < self.r_max && z >= 0.0 && z < self.z_max) {
            return None;
        }
        let i = ((r / self.r_max * self.nr as f64) as usize).min(self.nr - 1);
        let k = ((z / self.z_max * self.nz as f64) as usize).min(self.nz - 1);
        Some(k * self.nr + i)
    }

    /// Adds a pair's force `f` on body 1 (N) and branch `l` = x₁ − x₂ (m) at the midpoint `m`.
    pub fn add_pair(&mut self, m: V3, f: V3, l: V3) {
        let r = (m.x * m.x + m.y * m.y).sqrt();
        let Some(c) = self.cell(r, m.z) else { return };
        let (ux, uy) = if r > 1e-12 { (m.x / r, m.y / r) } else { (1.0, 0.0) };
        let (fr, lr) = (f.x * ux + f.y * uy, l.x * ux + l.y * uy);
        let (ft, lt) = (-f.x * uy + f.y * ux, -l.x * uy + l.y * ux);
        let s = &mut self.sum[c];
        s[0] += fr * lr;
        s[1] += f.z * l.z;
        s[2] += ft * lt;
        s[3] += 0.5 * (fr * l.z + f.z * lr);
    }

    /// Counts one sample (a step's pairs added).
    pub fn count_sample(&mut self) {
        self.samples += 1;
    }

    /// The mean stress of cell `c` over the samples, Pa (its ring's volume in the modelled sector).
    pub fn stress(&self, c: usize) -> CylStress {
        let (i, k) = (c % self.nr, c / self.nr);
        let dr = self.r_max / self.nr as f64;
        let dz = self.z_max / self.nz as f64;
        let (r0, r1) = (i as f64 * dr, (i + 1) as f64 * dr);
        let _ = k;
        let v = std::f64::consts::PI
            * (r1 * r1 - r0 * r0)
            * dz
            * self.sector_fraction
            * self.samples.max(1) as f64;
        self.sum[c].map(|x| x / v)
    }
}

/// The principal stresses of an axisymmetric stress, largest first, Pa.
pub fn principal(s: &CylStress) -> [f64; 3] {
    let (a, b, t) = (s[0], s[1], s[3]);
    let mid = 0.5 * (a + b);
    let rad = (0.25 * (a - b) * (a - b) + t * t).sqrt();
    let mut p = [mid + rad, mid - rad, s[2]];
    p.sort_by(|x, y| y.total_cmp(x));
    p
}

/// The friction angle a stress mobilises, degrees: sin φ = (σ₁ − σ₃) / (σ₁ + σ₃) (Mohr–Coulomb,
/// cohesionless); `None` for a stress that is not compressive throughout.
pub fn mobilised_friction_deg(s: &CylStress) -> Option<f64> {
    let [s1, _, s3] = principal(s);
    (s3 > 0.0).then(|| ((s1 - s3) / (s1 + s3)).asin().to_degrees())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A triaxial state σ_zz = 3, σ_rr = σ_θθ = 1 mobilises sin φ = 2/4, φ = 30°; rotating it in
    /// the meridian plane does not change that; a pair pressed along z fills σ_zz alone.
    #[test]
    fn a_triaxial_state_mobilises_its_mohr_coulomb_angle() {
        assert!((mobilised_friction_deg(&[1.0, 3.0, 1.0, 0.0]).unwrap() - 30.0).abs() < 1e-9);
        let (c, s) = (0.3f64.cos(), 0.3f64.sin());
        // rotate diag(1, 3) in the (r, z) plane by 0.3 rad
        let (rr, zz, rz) = (c * c * 1.0 + s * s * 3.0, s * s * 1.0 + c * c * 3.0, c * s * (3.0 - 1.0));
        assert!((mobilised_friction_deg(&[rr, zz, 1.0, rz]).unwrap() - 30.0).abs() < 1e-9);
        let mut g = StressGrid::new(2, 2, 0.1, 0.1, 1.0);
        g.add_pair(V3::new(0.02, 0.0, 0.02), V3::new(0.0, 0.0, 1.0), V3::new(0.0, 0.0, 0.01));
        g.count_sample();
        let st = g.stress(0);
        let v = std::f64::consts::PI * 0.05 * 0.05 * 0.05;
        assert!((st[1] - 0.01 / v).abs() < 1e-9 && st[0] == 0.0 && st[3] == 0.0);
        assert_eq!(mobilised_friction_deg(&[-1.0, 1.0, 1.0, 0.0]), None);
    }
}
