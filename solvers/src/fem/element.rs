//! The axisymmetric 4-node quadrilateral with one-point (centroid) integration and
//! Flanagan–Belytschko hourglass control (the CAX4R of the FE-ALE papers of docs/theory.md
//! §5(a)–(b); docs/numerics.md §1.1).
//!
//! All element quantities are per radian of the ring: volume V = r̄ A (m³/rad), forces N/rad.

/// Shape-function gradients at the centroid of a quadrilateral in (r, z).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kinematics {
    /// Area A, m² (positive for counter-clockwise nodes).
    pub area: f64,
    /// Centroid radius r̄ = ¼ Σ r_a, m.
    pub r_bar: f64,
    /// 1 / A, 1/m² (0 where A is 0).
    pub inv_area: f64,
    /// 1 / r̄, 1/m (0 where r̄ is 0).
    pub inv_r_bar: f64,
    /// ∂N_a/∂r at the centroid, 1/m, one per node.
    pub br: [f64; 4],
    /// ∂N_a/∂z at the centroid, 1/m, one per node.
    pub bz: [f64; 4],
}

impl Kinematics {
    /// Flanagan & Belytschko 1981 (IJNME 17:679) eq. (16): b = ∂N/∂x at the centroid, with
    /// A = ½ [(r₃ − r₁)(z₄ − z₂) + (r₂ − r₄)(z₃ − z₁)].
    #[inline]
    pub fn of(r: &[f64; 4], z: &[f64; 4]) -> Kinematics {
        let area = 0.5 * ((r[2] - r[0]) * (z[3] - z[1]) + (r[1] - r[3]) * (z[2] - z[0]));
        let inv_area = if area != 0.0 { 1.0 / area } else { 0.0 };
        let inv = 0.5 * inv_area;
        let r_bar = 0.25 * (r[0] + r[1] + r[2] + r[3]);
        Kinematics {
            area,
            r_bar,
            inv_area,
            inv_r_bar: if r_bar > 0.0 { 1.0 / r_bar } else { 0.0 },
            br: [(z[1] - z[3]) * inv, (z[2] - z[0]) * inv, (z[3] - z[1]) * inv, (z[0] - z[2]) * inv],
            bz: [(r[3] - r[1]) * inv, (r[0] - r[2]) * inv, (r[1] - r[3]) * inv, (r[2] - r[0]) * inv],
        }
    }

    /// Volume per radian r̄ A, m³/rad.
    #[inline]
    pub fn volume(&self) -> f64 {
        self.r_bar * self.area
    }

    /// Rate of deformation `[D_rr, D_zz, D_θθ, D_rz]` (1/s, tensor shear) and spin
    /// W_rz = ½ (∂v_r/∂z − ∂v_z/∂r) from nodal velocities; hoop D_θθ = v̄_r / r̄.
    #[inline]
    pub fn rates(&self, vr: &[f64; 4], vz: &[f64; 4]) -> ([f64; 4], f64) {
        let mut drr = 0.0;
        let mut dzz = 0.0;
        let mut drz_a = 0.0;
        let mut drz_b = 0.0;
        for a in 0..4 {
            drr += self.br[a] * vr[a];
            dzz += self.bz[a] * vz[a];
            drz_a += self.bz[a] * vr[a];
            drz_b += self.br[a] * vz[a];
        }
        let vr_bar = 0.25 * (vr[0] + vr[1] + vr[2] + vr[3]);
        let dtt = vr_bar * self.inv_r_bar;
        ([drr, dzz, dtt, 0.5 * (drz_a + drz_b)], 0.5 * (drz_a - drz_b))
    }

    /// Nodal internal forces (N/rad) of a stress `[σ_rr, σ_zz, σ_θθ, σ_rz]`, from the virtual
    /// work ∫ σ : δε r dA at the centroid: f_r = r̄A (σ_rr b_r + σ_rz b_z) + A σ_θθ / 4,
    /// f_z = r̄A (σ_zz b_z + σ_rz b_r). Returned as the force the element exerts on the nodes
    /// (to be added to the external force): −f.
    #[inline]
    pub fn internal_forces(&self, s: &[f64; 4]) -> ([f64; 4], [f64; 4]) {
        let v = self.volume();
        let hoop = 0.25 * self.area * s[2];
        let mut fr = [0.0; 4];
        let mut fz = [0.0; 4];
        for a in 0..4 {
            fr[a] = -(v * (s[0] * self.br[a] + s[3] * self.bz[a]) + hoop);
            fz[a] = -(v * (s[1] * self.bz[a] + s[3] * self.br[a]));
        }
        (fr, fz)
    }

    /// Flanagan–Belytschko hourglass shape vector γ_a = ¼ [h_a − (h·r) b_r,a − (h·z) b_z,a],
    /// h = (1, −1, 1, −1) (their eq. (40)).
    #[inline]
    pub fn hourglass_gamma(&self, r: &[f64; 4], z: &[f64; 4]) -> [f64; 4] {
        let h = [1.0, -1.0, 1.0, -1.0];
        let hr = r[0] - r[1] + r[2] - r[3];
        let hz = z[0] - z[1] + z[2] - z[3];
        let mut g = [0.0; 4];
        for a in 0..4 {
            g[a] = 0.25 * (h[a] - hr * self.br[a] - hz * self.bz[a]);
        }
        g
    }

    /// Hourglass stiffness per unit hourglass displacement, N/(m rad): κ (K + 4G/3) r̄ A b·b
    /// (Flanagan–Belytschko stiffness form, κ a few per cent).
    #[inline]
    pub fn hourglass_stiffness(&self, kappa: f64, p_wave_modulus: f64) -> f64 {
        let bb: f64 = (0..4).map(|a| self.br[a] * self.br[a] + self.bz[a] * self.bz[a]).sum();
        kappa * p_wave_modulus * self.volume() * bb
    }

    /// The square of the characteristic length, L_e² = A² / (longest diagonal)², m² (no square
    /// root: the stable step needs L_e / c = √(L_e² ρ / M)).
    #[inline]
    pub fn characteristic_length_sq(&self, r: &[f64; 4], z: &[f64; 4]) -> f64 {
        self.area * self.area / longest_diagonal_sq(r, z)
    }

    /// Characteristic length L_e = A / longest diagonal, m (docs/numerics.md §1.3).
    #[inline]
    pub fn characteristic_length(&self, r: &[f64; 4], z: &[f64; 4]) -> f64 {
        // one square root: √ is monotone and correctly rounded, so √max = max √
        self.area / longest_diagonal_sq(r, z).sqrt()
    }
}

/// The square of a quadrilateral's longer diagonal, m².
#[inline]
fn longest_diagonal_sq(r: &[f64; 4], z: &[f64; 4]) -> f64 {
    let d1 = (r[2] - r[0]).powi(2) + (z[2] - z[0]).powi(2);
    let d2 = (r[3] - r[1]).powi(2) + (z[3] - z[1]).powi(2);
    d1.max(d2)
}

/// The linear bulk viscosity pressure of an expanding element (D_kk > 0), as Abaqus/Explicit
/// applies it, Pa (compression positive, so a tension here): q = −b₁ ρ (c L) D_kk; 0 in
/// compression, where [`bulk_viscosity`] acts.
#[inline]
pub fn bulk_viscosity_in_expansion(rho: f64, c_times_length: f64, d_kk: f64, b1: f64) -> f64 {
    if d_kk > 0.0 { -rho * d_kk * b1 * c_times_length } else { 0.0 }
}

/// Linear + quadratic bulk viscosity pressure (compression positive), Pa:
/// q = ρ L (b₁ c |D_kk| + b₂ L D_kk²) when the element is compressed (D_kk < 0), else 0
/// (von Neumann–Richtmyer quadratic and Landshoff linear terms, as in common explicit codes),
/// from the products the step has at hand: q = ρ |D_kk| (b₁ (c L) + b₂ L² |D_kk|).
#[inline]
pub fn bulk_viscosity(rho: f64, c_times_length: f64, length_sq: f64, d_kk: f64, b1: f64, b2: f64) -> f64 {
    if d_kk < 0.0 { rho * (-d_kk) * (b1 * c_times_length + b2 * length_sq * (-d_kk)) } else { 0.0 }
}

/// The critical time step of an element with bulk viscosity from its transit time τ = L / c, s:
/// `critical_step` divided through by c, Δt = τ / (Q + √(Q² + 1)), Q = b₁ + b₂ τ |D_kk|.
#[inline]
pub fn critical_step_of_transit(transit: f64, d_kk: f64, b1: f64, b2: f64) -> f64 {
    if d_kk < 0.0 {
        let q = b1 + b2 * transit * (-d_kk);
        transit / (q + (q * q + 1.0).sqrt())
    } else {
        transit
    }
}

/// The critical time step of an element with bulk viscosity, s:
/// Δt = L / (Q + √(Q² + c²)), Q = b₁ c + b₂ L |D_kk| (LS-DYNA theory manual §22, bulk viscosity).
#[inline]
pub fn critical_step(length: f64, c: f64, d_kk: f64, b1: f64, b2: f64) -> f64 {
    if d_kk < 0.0 {
        let q = b1 * c + b2 * length * (-d_kk);
        length / (q + (q * q + c * c).sqrt())
    } else {
        // without viscosity L / c (the same number as L / (0 + √(c²)): √(c²) = c exactly)
        length / c
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A rigid translation makes no strain rate, no spin and no hourglass rate.
    #[test]
    fn rigid_translation_is_strain_free() {
        let r = [1.0, 1.2, 1.25, 0.95];
        let z = [0.0, 0.05, 0.3, 0.25];
        let k = Kinematics::of(&r, &z);
        let (d, w) = k.rates(&[0.0; 4], &[-1.0; 4]);
        assert!(d.iter().all(|x| x.abs() < 1e-12) && w.abs() < 1e-12);
        let g = k.hourglass_gamma(&r, &z);
        // γ is orthogonal to linear fields: Σ γ_a = 0, Σ γ_a r_a = 0, Σ γ_a z_a = 0.
        for f in [[1.0; 4], r, z] {
            let s: f64 = (0..4).map(|a| g[a] * f[a]).sum();
            assert!(s.abs() < 1e-12);
        }
    }

    /// A uniform radial expansion v_r = ε̇ r gives D_rr = D_θθ = ε̇ and a constant stress gives
    /// forces in equilibrium with the hoop term (Σ f_r = −A σ_θθ for σ_rr = σ_θθ... checked on
    /// a patch through the virtual work of a linear field).
    #[test]
    fn uniform_radial_expansion_gives_equal_radial_and_hoop_rates() {
        let r = [0.5, 0.6, 0.6, 0.5];
        let z = [0.0, 0.0, 0.1, 0.1];
        let k = Kinematics::of(&r, &z);
        let vr = r.map(|x| 0.01 * x);
        let (d, _) = k.rates(&vr, &[0.0; 4]);
        assert!((d[0] - 0.01).abs() < 1e-12 && (d[2] - 0.01).abs() < 1e-12 && d[1].abs() < 1e-12);
        // Power of the internal forces equals σ : D V.
        let s = [-3.0, -7.0, -2.0, 1.5];
        let (fr, fz) = k.internal_forces(&s);
        let vz = [0.002, -0.001, 0.003, 0.0];
        let (d, _) = k.rates(&vr, &vz);
        let power: f64 = -(0..4).map(|a| fr[a] * vr[a] + fz[a] * vz[a]).sum::<f64>();
        let sd = s[0] * d[0] + s[1] * d[1] + s[2] * d[2] + 2.0 * s[3] * d[3];
        // one-point hoop term uses v̄_r / r̄ consistently with A σ_θθ / 4
        assert!((power - sd * k.volume()).abs() < 1e-12, "{power} vs {}", sd * k.volume());
    }

    #[test]
    fn bulk_viscosity_shortens_the_step_only_in_compression() {
        let dt0 = critical_step(0.05, 40.0, 0.0, 0.06, 1.2);
        assert!((dt0 - 0.05 / 40.0).abs() < 1e-15);
        assert!(critical_step(0.05, 40.0, -10.0, 0.06, 1.2) < dt0);
        assert_eq!(bulk_viscosity(1500.0, 0.05 * 40.0, 0.05 * 0.05, 1.0, 0.06, 1.2), 0.0);
        // ρ L (b₁ c |D| + b₂ L D²)
        let q = bulk_viscosity(1500.0, 0.05 * 40.0, 0.05 * 0.05, -2.0, 0.06, 1.2);
        assert!((q - 1500.0 * 0.05 * (0.06 * 40.0 * 2.0 + 1.2 * 0.05 * 4.0)).abs() < 1e-9 * q);
    }

    /// The step from the transit time alone is the same number as the step from L and c: the
    /// solver takes it so, with one division fewer per element update.
    #[test]
    fn the_step_from_the_transit_time_is_the_step_from_length_and_wave_speed() {
        for (le, c, dkk) in [(0.005, 43.0, -2.0), (0.05, 43.0, -300.0), (0.02, 400.0, 0.0), (0.01, 60.0, 5.0)]
        {
            let a = critical_step(le, c, dkk, 0.06, 1.2);
            let b = critical_step_of_transit(le / c, dkk, 0.06, 1.2);
            assert!((a - b).abs() <= 1e-14 * a, "{a} vs {b}");
        }
        // and L_e² is the square of L_e
        let (r, z) = ([0.1, 0.13, 0.12, 0.09], [0.0, 0.01, 0.2, 0.21]);
        let k = Kinematics::of(&r, &z);
        let le = k.characteristic_length(&r, &z);
        assert!((k.characteristic_length_sq(&r, &z) - le * le).abs() < 1e-15 * le * le);
    }
}
