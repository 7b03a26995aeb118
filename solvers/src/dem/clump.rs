//! Rigid particles made of spheres: a single sphere or a multi-sphere clump (the wheat grain of
//! docs/theory.md §5(d)).
//!
//! Mass, centre of mass and principal moments of inertia are integrated over the union of the
//! spheres (overlapping lenses counted once) on a fine midpoint grid, then the spheres are moved into
//! the principal frame, so the body frame's axes are the principal axes.

use super::math::{QuatExt, V3, V3Ext, quat_from_frame, symmetric_eigen};

/// The shape and mass properties of one kind of rigid particle, in its principal body frame.
#[derive(Debug, Clone, PartialEq)]
pub struct BodyTemplate {
    /// Sphere centres in the body frame (principal axes, origin at the centre of mass), m.
    pub centres: Vec<V3>,
    /// Sphere radii, m.
    pub radii: Vec<f64>,
    /// Mass, kg.
    pub mass: f64,
    /// Volume of the union of the spheres, m³.
    pub volume: f64,
    /// Principal moments of inertia about the centre of mass, kg m².
    pub inertia: V3,
    /// Radius of a sphere around the centre of mass that contains every sphere, m.
    pub bounding_radius: f64,
}

impl BodyTemplate {
    /// A solid sphere of radius `r` (m) and density `rho` (kg/m³): I = 2/5 m r².
    pub fn sphere(r: f64, rho: f64) -> Self {
        let volume = 4.0 / 3.0 * std::f64::consts::PI * r.powi(3);
        let mass = rho * volume;
        let i = 0.4 * mass * r * r;
        BodyTemplate {
            centres: vec![V3::ZERO],
            radii: vec![r],
            mass,
            volume,
            inertia: V3::new(i, i, i),
            bounding_radius: r,
        }
    }

    /// A rigid clump of spheres `[x, y, z, r]` (m) of density `rho`, integrated on a grid of
    /// `cells` midpoints along the longest side of the bounding box (overlaps counted once).
    pub fn clump(spheres: &[[f64; 4]], rho: f64, cells: usize) -> Self {
        if spheres.len() == 1 {
            return BodyTemplate::sphere(spheres[0][3], rho);
        }
        let lo = V3::new(
            spheres.iter().map(|s| s[0] - s[3]).fold(f64::INFINITY, f64::min),
            spheres.iter().map(|s| s[1] - s[3]).fold(f64::INFINITY, f64::min),
            spheres.iter().map(|s| s[2] - s[3]).fold(f64::INFINITY, f64::min),
        );
        let hi = V3::new(
            spheres.iter().map(|s| s[0] + s[3]).fold(f64::NEG_INFINITY, f64::max),
            spheres.iter().map(|s| s[1] + s[3]).fold(f64::NEG_INFINITY, f64::max),
            spheres.iter().map(|s| s[2] + s[3]).fold(f64::NEG_INFINITY, f64::max),
        );
        let ext = hi - lo;
        let h = ext.max_abs() / cells.max(8) as f64;
        let n = [(ext.x / h).ceil() as usize, (ext.y / h).ceil() as usize, (ext.z / h).ceil() as usize];
        // Moments of the union: ∫dV, ∫x dV, ∫x xᵀ dV by the midpoint rule.
        let (mut vol, mut first, mut second) = (0.0, V3::ZERO, [[0.0f64; 3]; 3]);
        let dv = h * h * h;
        for ix in 0..n[0] {
            let x = lo.x + (ix as f64 + 0.5) * h;
            for iy in 0..n[1] {
                let y = lo.y + (iy as f64 + 0.5) * h;
                for iz in 0..n[2] {
                    let z = lo.z + (iz as f64 + 0.5) * h;
                    let inside = spheres
                        .iter()
                        .any(|s| (x - s[0]).powi(2) + (y - s[1]).powi(2) + (z - s[2]).powi(2) <= s[3] * s[3]);
                    if inside {
                        let p = [x, y, z];
                        vol += dv;
                        first += V3::new(x, y, z) * dv;
                        for a in 0..3 {
                            for b in 0..3 {
                                second[a][b] += p[a] * p[b] * dv;
                            }
                        }
                    }
                }
            }
        }
        let c = first / vol;
        let cc = [c.x, c.y, c.z];
        // Inertia tensor about the centre of mass: I = ρ ∫ (|x|² 1 − x xᵀ) dV, shifted by parallel axes.
        let mut cov = [[0.0; 3]; 3];
        for a in 0..3 {
            for b in 0..3 {
                cov[a][b] = second[a][b] - vol * cc[a] * cc[b];
            }
        }
        let tr = cov[0][0] + cov[1][1] + cov[2][2];
        let mut inertia = [[0.0; 3]; 3];
        for a in 0..3 {
            for b in 0..3 {
                inertia[a][b] = rho * (if a == b { tr } else { 0.0 } - cov[a][b]);
            }
        }
        let (vals, mut vecs) = symmetric_eigen(inertia);
        if vecs[0].cross(vecs[1]).dot(vecs[2]) < 0.0 {
            vecs[2] = -vecs[2];
        }
        let q = quat_from_frame(vecs);
        let centres: Vec<V3> = spheres.iter().map(|s| q.rotate_inv(V3::new(s[0], s[1], s[2]) - c)).collect();
        let radii: Vec<f64> = spheres.iter().map(|s| s[3]).collect();
        let bounding_radius = centres.iter().zip(&radii).map(|(p, r)| p.norm() + r).fold(0.0, f64::max);
        BodyTemplate {
            centres,
            radii,
            mass: rho * vol,
            volume: vol,
            inertia: V3::new(vals[0], vals[1], vals[2]),
            bounding_radius,
        }
    }

    /// Diameter of the sphere of the same volume, m.
    pub fn volume_equivalent_diameter(&self) -> f64 {
        (6.0 * self.volume / std::f64::consts::PI).cbrt()
    }

    /// Smallest sphere radius, m (sets the Rayleigh time).
    pub fn min_radius(&self) -> f64 {
        self.radii.iter().copied().fold(f64::INFINITY, f64::min)
    }

    /// True for a single sphere (rotation needs no orientation).
    pub fn is_sphere(&self) -> bool {
        self.radii.len() == 1
    }

    /// The same body scaled in size by `f` (coarse-graining: radius × f, same density).
    pub fn scaled(&self, f: f64) -> Self {
        let f5 = f.powi(5);
        BodyTemplate {
            centres: self.centres.iter().map(|c| *c * f).collect(),
            radii: self.radii.iter().map(|r| r * f).collect(),
            mass: self.mass * f.powi(3),
            volume: self.volume * f.powi(3),
            inertia: self.inertia * f5,
            bounding_radius: self.bounding_radius * f,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_single_sphere_clump_is_the_exact_sphere() {
        let t = BodyTemplate::clump(&[[0.0, 0.0, 0.0, 0.002]], 1000.0, 64);
        assert_eq!(t, BodyTemplate::sphere(0.002, 1000.0));
    }
}
