//! Vectors and unit quaternions of the particle rung: glam's `DVec3` and `DQuat` (f64, SI units),
//! with the few helpers the rung names its own way, a 3×3 symmetric eigen-solver (glam has none)
//! and a seeded generator.

/// A 3-vector (position m, velocity m/s, force N, ... as the field says).
pub type V3 = glam::DVec3;

/// A unit quaternion: the orientation of a body (body frame → world frame).
pub type Quat = glam::DQuat;

/// The rung's names for a few vector operations.
pub trait V3Ext {
    /// |v|².
    fn norm2(self) -> f64;
    /// |v|.
    fn norm(self) -> f64;
    /// Rotation about the z axis by the angle whose cosine and sine are given.
    fn rot_z(self, cos: f64, sin: f64) -> V3;
    /// Largest absolute component.
    fn max_abs(self) -> f64;
}

impl V3Ext for V3 {
    #[inline]
    fn norm2(self) -> f64 {
        self.length_squared()
    }
    #[inline]
    fn norm(self) -> f64 {
        self.length()
    }
    #[inline]
    fn rot_z(self, cos: f64, sin: f64) -> V3 {
        V3::new(cos * self.x - sin * self.y, sin * self.x + cos * self.y, self.z)
    }
    #[inline]
    fn max_abs(self) -> f64 {
        self.abs().max_element()
    }
}

/// The rung's names for the quaternion operations it uses.
pub trait QuatExt {
    /// Rotation by the rotation vector `phi` (axis × angle, rad); exact for any size.
    fn from_rotation_vector(phi: V3) -> Quat;
    /// Rotates a body-frame vector into the world frame.
    fn rotate(self, v: V3) -> V3;
    /// Rotates a world-frame vector into the body frame.
    fn rotate_inv(self, v: V3) -> V3;
}

impl QuatExt for Quat {
    #[inline]
    fn from_rotation_vector(phi: V3) -> Quat {
        if phi.length() < 1e-300 { Quat::IDENTITY } else { Quat::from_scaled_axis(phi) }
    }
    #[inline]
    fn rotate(self, v: V3) -> V3 {
        self * v
    }
    #[inline]
    fn rotate_inv(self, v: V3) -> V3 {
        self.conjugate() * v
    }
}

/// A symmetric 3×3 matrix's eigen-decomposition by cyclic Jacobi rotations:
/// returns the eigenvalues and the eigenvectors as columns (`vecs[k]` is the k-th eigenvector).
pub fn symmetric_eigen(mut a: [[f64; 3]; 3]) -> ([f64; 3], [V3; 3]) {
    let mut v = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    for _sweep in 0..50 {
        let off = a[0][1].powi(2) + a[0][2].powi(2) + a[1][2].powi(2);
        let scale = a[0][0].powi(2) + a[1][1].powi(2) + a[2][2].powi(2);
        if off <= 1e-30 * scale.max(1e-300) {
            break;
        }
        for (p, q) in [(0, 1), (0, 2), (1, 2)] {
            if a[p][q].abs() < 1e-300 {
                continue;
            }
            let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
            let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
            let t = if theta == 0.0 { 1.0 } else { t };
            let c = 1.0 / (t * t + 1.0).sqrt();
            let s = t * c;
            for k in 0..3 {
                let (akp, akq) = (a[k][p], a[k][q]);
                a[k][p] = c * akp - s * akq;
                a[k][q] = s * akp + c * akq;
            }
            for k in 0..3 {
                let (apk, aqk) = (a[p][k], a[q][k]);
                a[p][k] = c * apk - s * aqk;
                a[q][k] = s * apk + c * aqk;
            }
            for row in v.iter_mut() {
                let (vkp, vkq) = (row[p], row[q]);
                row[p] = c * vkp - s * vkq;
                row[q] = s * vkp + c * vkq;
            }
        }
    }
    let vals = [a[0][0], a[1][1], a[2][2]];
    let vecs = [0, 1, 2].map(|k| V3::new(v[0][k], v[1][k], v[2][k]));
    (vals, vecs)
}

/// A quaternion whose rotation maps the body axes onto the orthonormal columns `e` (right-handed).
pub fn quat_from_frame(e: [V3; 3]) -> Quat {
    Quat::from_mat3(&glam::DMat3::from_cols(e[0], e[1], e[2])).normalize()
}

/// Deterministic pseudo-random numbers (SplitMix64, Steele et al. 2014): the same seed gives the
/// same filling on every machine and with every crate version (`rand`'s `StdRng` promises no
/// stable stream across versions, and a preset's filling must not change under a lock update).
#[derive(Debug, Clone)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    /// The stream of `seed` (any value).
    pub fn new(seed: u64) -> Self {
        SplitMix64(seed ^ 0x9E37_79B9_7F4A_7C15)
    }
    /// The next number, uniform over all of `u64`.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}
