//! Hertz–Mindlin no-slip contact (the model of EDEM and of LIGGGHTS `pair gran model hertz
//! tangential history rolling_friction cdt`), with restitution-based damping, and rolling
//! resistance as a constant directional torque (default) or an EPSD spring–dashpot.

use super::math::{V3, V3Ext};
use crate::scene::{ContactPair, RollingModel};

/// Material constants of one kind of contact (particle–particle or particle–wall).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactLaw {
    /// Effective Young's modulus E*, Pa: 1/E* = (1−ν₁²)/E₁ + (1−ν₂²)/E₂.
    pub e_star: f64,
    /// Effective shear modulus G*, Pa: 1/G* = 2(2−ν₁)(1+ν₁)/E₁ + 2(2−ν₂)(1+ν₂)/E₂.
    pub g_star: f64,
    /// Damping factor 2 √(5/6) (−β), β = ln e / √(ln² e + π²) (Tsuji et al. 1992 form, as in the
    /// LIGGGHTS hertz model and EDEM's Hertz–Mindlin): dimensionless, ≥ 0.
    pub damping: f64,
    /// Coulomb sliding friction coefficient μ_s.
    pub mu_s: f64,
    /// Rolling friction coefficient μ_r (constant directional torque, EDEM type A / LIGGGHTS cdt).
    pub mu_r: f64,
    /// Restitution coefficient e the damping was made from.
    pub restitution: f64,
    /// Precomputed normal damping 2√(5/6)(−β)·√(2E*), Pa^½, so that the damping of one contact
    /// needs the single root √(m* √(R*δ)).
    pub damping_n: f64,
    /// Precomputed tangential damping 2√(5/6)(−β)·√(8G*), Pa^½, likewise.
    pub damping_t: f64,
    /// Rolling resistance model.
    pub rolling: RollingModel,
}

impl ContactLaw {
    /// The law between materials (E₁, ν₁) and (E₂, ν₂), Pa, with the pair's coefficients.
    pub fn new(e1: f64, nu1: f64, e2: f64, nu2: f64, pair: &ContactPair) -> Self {
        let e_star = 1.0 / ((1.0 - nu1 * nu1) / e1 + (1.0 - nu2 * nu2) / e2);
        let g_star = 1.0 / (2.0 * (2.0 - nu1) * (1.0 + nu1) / e1 + 2.0 * (2.0 - nu2) * (1.0 + nu2) / e2);
        ContactLaw {
            e_star,
            g_star,
            damping: damping_from_restitution(pair.restitution),
            mu_s: pair.sliding_friction,
            mu_r: pair.rolling_friction,
            restitution: pair.restitution,
            damping_n: damping_from_restitution(pair.restitution) * (2.0 * e_star).sqrt(),
            damping_t: damping_from_restitution(pair.restitution) * (8.0 * g_star).sqrt(),
            rolling: RollingModel::ConstantTorque,
        }
    }

    /// The same law with another rolling resistance model.
    pub fn with_rolling(self, rolling: RollingModel) -> Self {
        ContactLaw { rolling, ..self }
    }
}

/// Viscous damping ratio ηᵣ of the EPSD rolling dashpot (Ai et al. 2011 recommend 0.3).
pub const EPSD_DAMPING_RATIO: f64 = 0.3;

/// 2 √(5/6) (−β) with β = ln e / √(ln² e + π²) (Tsuji, Tanaka & Ishida 1992; LIGGGHTS hertz).
/// For a Hertz contact with this damping (and no clamping of the small attractive force at the end
/// of a collision) the restitution is e, independent of impact speed.
pub fn damping_from_restitution(e: f64) -> f64 {
    if e >= 1.0 {
        return 0.0;
    }
    let e = e.max(1e-6);
    let beta = e.ln() / (e.ln().powi(2) + std::f64::consts::PI.powi(2)).sqrt();
    -2.0 * (5.0f64 / 6.0).sqrt() * beta
}

/// Hertz normal elastic force, N, for overlap δ (m) and effective radius R* (m):
/// Fₙ = 4/3 E* √R* δ^{3/2} (Hertz 1882; Johnson, Contact Mechanics, eq. 4.23).
#[inline]
pub fn hertz_normal_force(e_star: f64, r_eff: f64, overlap: f64) -> f64 {
    4.0 / 3.0 * e_star * (r_eff * overlap).sqrt() * overlap
}

/// What one contact produced.
#[derive(Debug, Clone, Copy)]
pub struct ContactForce {
    /// Force on the body (normal + tangential), N.
    pub force: V3,
    /// Signed normal force along n (repulsion positive), N.
    pub normal: f64,
    /// Elastic normal force |4/3 E* √R* δ^{3/2}|, N (for rolling friction).
    pub normal_elastic: f64,
    /// Tangential force, N.
    pub tangential: V3,
    /// Normal contact stiffness Sₙ = 2 E* √(R* δ), N/m (for the EPSD rolling spring).
    pub normal_stiffness: f64,
}

/// Hertz–Mindlin no-slip force on body 1 from body 2 (docs/numerics.md §2.1; EDEM theory guide;
/// LIGGGHTS `normal_model_hertz.h`, `tangential_model_history.h`).
///
/// `n`: unit normal from 2 towards 1; `v_rel`: velocity of 1's contact point minus 2's, m/s;
/// `delta_t`: the contact's accumulated tangential displacement (m), updated in place.
#[cfg_attr(feature = "split-kernels", inline(never))]
#[cfg_attr(not(feature = "split-kernels"), inline(always))]
#[allow(clippy::too_many_arguments)]
pub fn hertz_mindlin(
    law: &ContactLaw,
    r_eff: f64,
    m_eff: f64,
    overlap: f64,
    n: V3,
    v_rel: V3,
    dt: f64,
    delta_t: &mut V3,
) -> ContactForce {
    let sqrt_rd = (r_eff * overlap).sqrt();
    // Sₜ = 8 G* √(R* δ) (and Sₙ = 2 E* √(R* δ), inside `damping_n`)
    let s_t = 8.0 * law.g_star * sqrt_rd;
    let vn = v_rel.dot(n);
    let f_el = 4.0 / 3.0 * law.e_star * sqrt_rd * overlap;
    // √(S m*) = √(2E* or 8G*) · √(m* √(R*δ))
    let root = (m_eff * sqrt_rd).sqrt();
    // Fₙᵈ = −2 √(5/6) β √(Sₙ m*) vₙ
    let f_n = f_el - law.damping_n * root * vn;
    let vt = v_rel - n * vn;
    // Tangential spring: keep the history in the current tangent plane (rotate, keep its length).
    let old = delta_t.norm2();
    let mut dtv = *delta_t - n * delta_t.dot(n);
    let now = dtv.norm2();
    if now > 0.0 && old > 0.0 {
        dtv *= (old / now).sqrt();
    }
    dtv += vt * dt;
    // Fₜ = −Sₜ δₜ − 2 √(5/6) β √(Sₜ m*) vₜ
    let mut ft = -(dtv * s_t) - vt * (law.damping_t * root);
    let ft_max = law.mu_s * f_n.abs();
    let ft_mag2 = ft.norm2();
    if ft_mag2 > ft_max * ft_max {
        // Coulomb slip: the force sits on the friction cone; the spring holds the same force.
        let ft_mag = ft_mag2.sqrt();
        ft *= ft_max / ft_mag;
        dtv = if s_t > 0.0 { -ft / s_t } else { V3::ZERO };
    }
    *delta_t = dtv;
    ContactForce {
        force: n * f_n + ft,
        normal: f_n,
        normal_elastic: f_el,
        tangential: ft,
        normal_stiffness: 2.0 * law.e_star * sqrt_rd,
    }
}

/// Rolling resistance, constant directional torque (EDEM type A, LIGGGHTS `cdt`):
/// τ = −μᵣ Fₙ R* ω̂_rel, the component along the contact normal removed. N m.
///
/// (Capping it at I* |ω|/Δt to stop the sign flip at rest was tried and rejected: the cap turns
/// the static resistance into a viscous one and settled bodies creep.)
#[cfg_attr(feature = "split-kernels", inline(never))]
#[cfg_attr(not(feature = "split-kernels"), inline(always))]
pub fn rolling_torque(law: &ContactLaw, normal_force: f64, r_eff: f64, omega_rel: V3, n: V3) -> V3 {
    let w = omega_rel - n * omega_rel.dot(n);
    let wm = w.norm();
    if wm <= 0.0 || law.mu_r <= 0.0 {
        return V3::ZERO;
    }
    -(w * (law.mu_r * normal_force.abs() * r_eff / wm))
}

/// Rolling resistance, elastic–plastic spring–dashpot (Ai, Chen, Rotter & Ooi 2011, Powder
/// Technol. 206:269, §2.3 model C), N m. The spring torque `spring` (history, N m, world axes)
/// grows by −kᵣ ω_rel Δt with kᵣ = 2.25 Sₙ μᵣ² R*² (their eq. 13, Sₙ the normal
/// stiffness); it is capped at Mₘ = μᵣ R* Fₙ (eq. 14). Below the cap a dashpot −Cᵣ ω_rel acts with
/// Cᵣ = 2 ηᵣ √(Iᵣ kᵣ) (eq. 16–18, ηᵣ = 0.3); at the cap it is off (their f = 0). The twisting
/// component along n is treated alike. `inertia_r` is the
/// equivalent rolling inertia Iᵣ = [1/(Iᵢ + mᵢ rᵢ²) + 1/(Iⱼ + mⱼ rⱼ²)]⁻¹ (eq. 17), kg m²; Sₙ and Fₙ
/// come from the contact's `ContactForce`.
#[cfg_attr(feature = "split-kernels", inline(never))]
#[cfg_attr(not(feature = "split-kernels"), inline)]
pub fn rolling_torque_epsd(
    law: &ContactLaw,
    cf: &ContactForce,
    r_eff: f64,
    inertia_r: f64,
    omega_rel: V3,
    dt: f64,
    spring: &mut V3,
) -> V3 {
    let (normal_stiffness, normal_force) = (cf.normal_stiffness, cf.normal_elastic);
    if law.mu_r <= 0.0 {
        *spring = V3::ZERO;
        return V3::ZERO;
    }
    // Rolling and twisting alike: the whole relative rotation loads the spring (a point contact
    // has no other resistance to spin about its normal; Luding 2008, Granular Matter 10:235,
    // gives torsion the same spring-and-cap form). The spring is kept in world axes: the turn of
    // the contact frame during the spring's short memory (it saturates within μᵣR*Fₙ/kᵣ of
    // rotation) is neglected.
    let w = omega_rel;
    let mut m = *spring;
    let k_r = 2.25 * normal_stiffness * law.mu_r * law.mu_r * r_eff * r_eff;
    m -= w * (k_r * dt);
    let m_max = law.mu_r * r_eff * normal_force.abs();
    let m2 = m.norm2();
    if m2 > m_max * m_max {
        m *= m_max / m2.sqrt();
        *spring = m;
        return m;
    }
    *spring = m;
    m - w * (2.0 * EPSD_DAMPING_RATIO * (inertia_r * k_r).sqrt())
}

/// Rolling resistance of one contact under the law's model, N m (`spring`: the EPSD history,
/// untouched by the constant-torque model).
#[cfg_attr(feature = "split-kernels", inline(never))]
#[cfg_attr(not(feature = "split-kernels"), inline(always))]
#[allow(clippy::too_many_arguments)]
pub fn rolling_resistance(
    law: &ContactLaw,
    cf: &ContactForce,
    r_eff: f64,
    inertia_r: f64,
    omega_rel: V3,
    n: V3,
    dt: f64,
    spring: &mut V3,
) -> V3 {
    match law.rolling {
        RollingModel::ConstantTorque => rolling_torque(law, cf.normal_elastic, r_eff, omega_rel, n),
        RollingModel::Epsd => rolling_torque_epsd(law, cf, r_eff, inertia_r, omega_rel, dt, spring),
    }
}

/// Rayleigh time step, s: T_R = π R √(ρ/G) / (0.1631 ν + 0.8766)
/// (Ning & Thornton; Li, Xu & Thornton 2005, Powder Technol. 160:219; EDEM and LIGGGHTS convention).
pub fn rayleigh_time(radius: f64, density: f64, shear_modulus: f64, poisson: f64) -> f64 {
    std::f64::consts::PI * radius * (density / shear_modulus).sqrt() / (0.1631 * poisson + 0.8766)
}

/// Hertz collision duration, s, at impact speed v (Johnson 1985 §11.4):
/// t_c = 2.868 (m*² / (R* E*² v))^{1/5}.
pub fn hertz_contact_time(m_eff: f64, r_eff: f64, e_star: f64, v: f64) -> f64 {
    2.868 * (m_eff * m_eff / (r_eff * e_star * e_star * v.max(1e-9))).powf(0.2)
}
