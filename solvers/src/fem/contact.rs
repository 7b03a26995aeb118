//! Rigid walls — the cylinder, the hopper cone, the flat floor and the outlet gate — and
//! node-to-surface kinematic contact with Coulomb friction (docs/numerics.md §1.7): a penetrating
//! node is put back on the wall with the momentum that takes, the tangential impulse is capped at
//! μ times the normal one, and a node whose contact force would pull separates (no tie).

use super::polygon::polyline_closest;
use crate::scene::{Bottom, Geometry};

/// The side wall as a polyline in (r, z) from the outlet rim up past the top of the cylinder;
/// the solid lies at r < R_wall(z).
#[derive(Debug, Clone)]
pub struct SideWall {
    /// Polyline vertices (r, z), m, bottom to top.
    pub points: Vec<[f64; 2]>,
    /// Height of the transition (0 for a flat bottom), m.
    pub transition_z: f64,
}

/// The result of one contact correction on one node.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactForce {
    /// Normal force on the wall, N/rad (compression positive).
    pub normal: f64,
    /// Tangential (friction) force on the wall, N/rad, signed along the wall's upward tangent.
    pub shear: f64,
    /// The node's sliding speed along the wall after the contact, m/s, positive downwards.
    pub slip: f64,
}

impl SideWall {
    /// The side wall of `g`: a hopper's cone, extended a little below the outlet plane so that the
    /// outlet rim's nodes meet it (a flat bottom's cylinder, one radius below the floor), then the
    /// cylinder up to one radius above its top.
    pub fn of(g: &Geometry) -> SideWall {
        let top = g.top_z() + g.radius_m;
        let mut points = Vec::new();
        if let Bottom::Hopper { .. } = g.bottom {
            points.push([g.wall_radius_at(0.0), 0.0]);
            // extend the cone a little below the outlet plane so outlet rim nodes see a wall
            let tz = g.transition_z();
            let below = [g.wall_radius_at(0.0) - (g.radius_m - g.wall_radius_at(0.0)) * 0.1, -0.1 * tz];
            points.insert(0, below);
        } else {
            points.push([g.radius_m, -g.radius_m]);
        }
        points.push([g.radius_m, g.transition_z()]);
        points.push([g.radius_m, top]);
        SideWall { points, transition_z: g.transition_z() }
    }

    /// Closest point on the polyline to x, the outward unit normal there (pointing from the solid
    /// into the wall) and the signed gap (positive inside the solid, negative = penetration), m.
    pub fn closest(&self, x: [f64; 2]) -> ([f64; 2], [f64; 2], f64) {
        polyline_closest(&self.points, x)
    }

    /// Wall radius at height z, m (the polyline read as r(z)).
    pub fn radius_at(&self, z: f64) -> f64 {
        for w in self.points.windows(2) {
            if z <= w[1][1] {
                let s = ((z - w[0][1]) / (w[1][1] - w[0][1])).clamp(0.0, 1.0);
                return w[0][0] + s * (w[1][0] - w[0][0]);
            }
        }
        self.points.last().map_or(0.0, |p| p[0])
    }
}

/// The open outlet as an Eulerian outflow boundary with the free-fall arch of Oldal et al. (2012)
/// (docs/theory.md §3.3): over the effective outlet of diameter D_e = D − d_p, grains fall freely from a
/// paraboloid arch of apex height δ D_e, so the outlet-plane speed is v(r) = √(2 g h(r)),
/// h(r) = δ D_e [1 − (2r/D_e)²]. A continuum mesh whose elements are as big as the outlet holds a
/// spurious element-scale arch over a stress-free outlet (the one-point element carries shear at
/// the free face); prescribing this speed on the outlet nodes replaces the unresolved free-fall
/// zone (the default outlet, `FemOutlet::Arch`). The outflow rate is then this speed times the
/// density the continuum keeps at the outlet: imposed, at most Oldal's, not a prediction; the FEM
/// answers the pressures and the flow pattern above it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FreeFallOutlet {
    /// Effective outlet diameter D − d_p, m.
    pub effective_diameter: f64,
    /// Arch height factor δ.
    pub delta: f64,
}

impl FreeFallOutlet {
    /// Volume flux of the arch, ∫ v 2π r dr = 2π v₀ (D_e/2)² / 3, m³/s (v₀ the centre speed).
    pub fn flux(&self) -> f64 {
        let a = 0.5 * self.effective_diameter;
        2.0 * std::f64::consts::PI * self.speed_at(0.0) * a * a / 3.0
    }

    /// The factor that makes the piecewise-linear flux through outlet nodes at radii `r` (sorted,
    /// axis first, the rim last) equal the arch's flux.
    pub fn nodal_scale(&self, r: &[f64]) -> f64 {
        let mut f = 0.0;
        for w in r.windows(2) {
            let (r0, r1) = (w[0], w[1]);
            let (v0, v1) = (self.speed_at(r0), self.speed_at(r1));
            // 2π ∫ (v0 + Δv s)(r0 + h s) h ds over s ∈ [0, 1] = 2π h [v0 r0 + (v0 h + Δv r0)/2 + Δv h/3]
            let (h, dv) = (r1 - r0, v1 - v0);
            f += 2.0 * std::f64::consts::PI * h * (v0 * r0 + 0.5 * (v0 * h + dv * r0) + dv * h / 3.0);
        }
        if f > 0.0 { self.flux() / f } else { 1.0 }
    }

    /// Downward outlet-plane speed at radius r, m/s (≥ 0).
    pub fn speed_at(&self, r: f64) -> f64 {
        let de = self.effective_diameter;
        if de <= 0.0 {
            return 0.0;
        }
        let h = self.delta * de * (1.0 - (2.0 * r / de).powi(2));
        if h > 0.0 { (2.0 * crate::scene::GRAVITY * h).sqrt() } else { 0.0 }
    }
}

/// Kinematic contact of one node (mass m per radian, kg/rad) against a plane through `on` with
/// outward normal `n`, given its predicted velocity `v` (m/s) for the step `dt` from position `x`.
/// Corrects `v` so the node ends on the wall if it would penetrate, with friction coefficient μ.
#[inline]
pub fn kinematic_contact(
    x: [f64; 2],
    v: &mut [f64; 2],
    m: f64,
    dt: f64,
    on: [f64; 2],
    n: [f64; 2],
    mu: f64,
) -> Option<ContactForce> {
    // predicted gap after the step (positive = inside the solid, off the wall)
    let xp = [x[0] + dt * v[0], x[1] + dt * v[1]];
    let gap = (on[0] - xp[0]) * n[0] + (on[1] - xp[1]) * n[1];
    if gap >= 0.0 {
        return None;
    }
    // normal velocity change that puts the node on the wall: Δv_n = gap / dt (inwards)
    let dvn = gap / dt;
    v[0] += dvn * n[0];
    v[1] += dvn * n[1];
    let f_n = -m * dvn / dt;
    // tangential: stick if the impulse to stop sliding is within the friction cone
    let t = [-n[1], n[0]];
    let vt = v[0] * t[0] + v[1] * t[1];
    let f_stick = m * vt.abs() / dt;
    let f_cap = mu * f_n;
    let (dvt, f_t) = if f_stick <= f_cap {
        (-vt, m * vt / dt)
    } else {
        (-vt.signum() * f_cap * dt / m, vt.signum() * f_cap)
    };
    v[0] += dvt * t[0];
    v[1] += dvt * t[1];
    // the force on the wall along the upward tangent t' (t' points up for the side wall)
    let up = if t[1] >= 0.0 { 1.0 } else { -1.0 };
    Some(ContactForce { normal: f_n, shear: up * f_t, slip: -up * (vt + dvt) })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_node_pressed_into_a_wall_is_stopped_and_a_node_pulled_away_separates() {
        let mut v = [1.0, -0.1];
        let f = kinematic_contact([0.999, 1.0], &mut v, 2.0, 0.01, [1.0, 0.0], [1.0, 0.0], 0.5).unwrap();
        // ends exactly on the wall
        assert!((0.999 + 0.01 * v[0] - 1.0).abs() < 1e-12);
        assert!(f.normal > 0.0);
        // sliding down: friction on the wall points down, at most μ F_n
        assert!(f.shear.abs() <= 0.5 * f.normal + 1e-12);
        let mut v2 = [-1.0, 0.0];
        assert!(kinematic_contact([1.0, 1.0], &mut v2, 2.0, 0.01, [1.0, 0.0], [1.0, 0.0], 0.5).is_none());
        assert_eq!(v2, [-1.0, 0.0]);
    }

    /// The scaled piecewise-linear flux through the outlet nodes equals the arch's flux, and the
    /// arch's flux times the bulk density is Oldal's rate (docs/theory.md §3.3).
    #[test]
    fn the_outlet_nodes_pass_the_oldal_flux() {
        let o = FreeFallOutlet { effective_diameter: 0.0395, delta: 0.614 };
        let rho = 1448.0;
        let oldal = crate::analytic::discharge_rate::oldal(0.614, rho, 0.04, 0.0005);
        assert!((o.flux() * rho / oldal - 1.0).abs() < 1e-9);
        let r = [0.0, 0.01, 0.02];
        let s = o.nodal_scale(&r);
        // numerically integrate the scaled linear interpolant
        let mut f = 0.0;
        let n = 20000;
        for k in 0..n {
            let x = (k as f64 + 0.5) / n as f64 * 0.02;
            let (i, t) = if x < 0.01 { (0, x / 0.01) } else { (1, (x - 0.01) / 0.01) };
            let v = s * (o.speed_at(r[i]) * (1.0 - t) + o.speed_at(r[i + 1]) * t);
            f += 2.0 * std::f64::consts::PI * x * v * 0.02 / n as f64;
        }
        assert!((f / o.flux() - 1.0).abs() < 1e-6, "{}", f / o.flux());
    }

    #[test]
    fn the_hopper_wall_normal_points_out_of_the_solid() {
        let g = crate::scene::resolve_preset("classroom").unwrap().geometry;
        let w = SideWall::of(&g);
        let z = 0.5 * g.transition_z();
        let (_, n, gap) = w.closest([0.0, z]);
        assert!(gap > 0.0 && n[0] > 0.0 && n[1] < 0.0, "n = {n:?}");
        assert!((w.radius_at(z) - g.wall_radius_at(z)).abs() < 1e-12);
    }
}
