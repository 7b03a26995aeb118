//! `Boundaries`: the rigid boundaries of the FEM mesh — the side wall (cylinder and hopper cone),
//! the floor, the outlet (a closed gate during storage, the free-fall arch once open) and the
//! insert — with their friction, and the kinematic contact of one node against them
//! (docs/numerics.md §1.7).

use super::{FLOOR, INSERT, OUTLET, WALL};
use crate::fem::contact::{ContactForce, FreeFallOutlet, SideWall, kinematic_contact};
use crate::fem::insert::InsertOutline;
use crate::scene::Scene;

/// The silo's rigid boundaries as the nodes meet them: their shapes, the outlet's state and the
/// Coulomb friction coefficients (dimensionless, ≥ 0) of the walls and the insert.
#[derive(Debug, Clone)]
pub(super) struct Boundaries {
    /// The side wall: the cylinder, and the hopper cone below `SideWall::transition_z`.
    wall: SideWall,
    /// The free-fall arch the open outlet's nodes fall at (`FemOutlet::Arch`).
    outlet: FreeFallOutlet,
    /// The factor on the arch speed that makes the piecewise-linear flux through the outlet nodes
    /// the arch's (`FreeFallOutlet::nodal_scale`); 1 until the outlet opens.
    outlet_scale: f64,
    /// Whether the outlet is open (before: a closed gate, a floor under the outlet nodes).
    outlet_open: bool,
    /// Whether the open outlet's nodes move at the arch's speed (`FemOutlet::Arch`) rather than as
    /// their forces say (`FemOutlet::Free`).
    imposed_outlet: bool,
    /// The insert's outline, if the silo has one.
    insert: Option<InsertOutline>,
    /// Whether the silo has a hopper (its cone is below `SideWall::transition_z`).
    has_hopper: bool,
    /// Friction of the hopper cone and of the insert (steel, like the hopper wall).
    mu_hopper: f64,
    /// Friction of the cylinder and the floor while the outlet is closed, and once it is open.
    mu_filling: f64,
    mu_discharge: f64,
    /// The slip speed v_c of a cylinder friction that decays from the filling's to the
    /// discharge's value with the node's sliding speed once the outlet is open, m/s
    /// (`BulkMaterial::wall_friction_decay_m_s`; `None`: the discharge's at once).
    friction_decay_m_s: Option<f64>,
}

/// What the boundaries did to one node on one step: the forces of the contacts that touched it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct NodeContact {
    /// The contact with the side wall, if the node touched it (forces on the wall, N/rad).
    pub wall: Option<ContactForce>,
    /// The change of the node's vertical velocity the insert's contact made, if the node touched
    /// the insert, m/s.
    pub insert_dvz: Option<f64>,
}

impl Boundaries {
    /// The boundaries of `scene`'s silo with the insert outline `insert` (the mesh's), the outlet
    /// closed.
    pub(super) fn of(scene: &Scene, insert: Option<&InsertOutline>) -> Boundaries {
        let g = &scene.geometry;
        let b = &scene.bulk;
        Boundaries {
            wall: SideWall::of(g),
            outlet: FreeFallOutlet {
                effective_diameter: (g.outlet_diameter() - b.grain_diameter_m).max(0.0),
                delta: crate::analytic::discharge_rate::OLDAL_DELTA,
            },
            outlet_scale: 1.0,
            outlet_open: false,
            imposed_outlet: scene.numerics.fem_outlet.rate_is_imposed(),
            insert: insert.cloned(),
            has_hopper: g.hopper_half_angle().is_some(),
            mu_hopper: b.mu_hopper(),
            mu_filling: b.wall_friction_filling,
            mu_discharge: b.wall_friction_discharge,
            friction_decay_m_s: (b.wall_friction_decay_m_s > 0.0).then_some(b.wall_friction_decay_m_s),
        }
    }

    /// Opens the outlet, whose nodes are at the radii `r` (sorted, axis first, the floor's first
    /// node or the hopper's rim last): their arch speeds are scaled to pass the arch's flux.
    pub(super) fn open_outlet(&mut self, r: &[f64]) {
        self.outlet_open = true;
        self.outlet_scale = self.outlet.nodal_scale(r);
    }

    /// Whether the outlet is open.
    #[inline(always)]
    pub(super) fn outlet_open(&self) -> bool {
        self.outlet_open
    }

    /// The side wall.
    pub(super) fn side_wall(&self) -> &SideWall {
        &self.wall
    }

    /// The open outlet's free-fall arch.
    pub(super) fn outlet(&self) -> &FreeFallOutlet {
        &self.outlet
    }

    /// The factor on the arch speed of the open outlet's nodes (1 while the outlet is closed).
    #[cfg(test)]
    pub(super) fn outlet_scale(&self) -> f64 {
        self.outlet_scale
    }

    /// The side wall's friction coefficient at height z, m, for a node sliding along it at
    /// `slip` m/s: the hopper's on its cone, else the cylinder's — the filling's while the outlet
    /// is closed; once it is open the discharge's, or with a decay speed v_c
    /// μ_d + (μ_f − μ_d) exp(−slip / v_c).
    #[inline(always)]
    pub(super) fn wall_mu(&self, z: f64, slip: f64) -> f64 {
        if self.has_hopper && z < self.wall.transition_z {
            self.mu_hopper
        } else if !self.outlet_open {
            self.mu_filling
        } else if let Some(v_c) = self.friction_decay_m_s {
            self.mu_discharge + (self.mu_filling - self.mu_discharge) * (-slip.abs() / v_c).exp()
        } else {
            self.mu_discharge
        }
    }

    /// The floor's (and the closed gate's) friction coefficient: the cylinder's.
    #[inline(always)]
    pub(super) fn floor_mu(&self) -> f64 {
        self.wall_mu(self.wall.transition_z + 1.0, 0.0)
    }

    /// Applies the boundaries' contacts to a node with the boundary role `role` (the bits `WALL`,
    /// `FLOOR`, `OUTLET`, `INSERT`), mass `m`, kg/rad, at `x`, m, whose velocity for the step `dt`,
    /// s, is `v`, m/s, and was `v_old` over the step before (its slip for a decaying friction): the floor and the closed gate stop it (Coulomb friction), the open outlet
    /// sets its vertical velocity to the arch's (where imposed), the side wall and the insert put
    /// it back on their surface with Coulomb friction (`kinematic_contact`). `v` is corrected in
    /// place; returns the side wall's and the insert's share.
    #[inline(always)]
    pub(super) fn contact(
        &self,
        role: u8,
        x: [f64; 2],
        v: &mut [f64; 2],
        v_old: [f64; 2],
        m: f64,
        dt: f64,
    ) -> NodeContact {
        let mut out = NodeContact { wall: None, insert_dvz: None };
        if role & FLOOR != 0 || (role & OUTLET != 0 && !self.outlet_open) {
            kinematic_contact(x, v, m, dt, [0.0, 0.0], [0.0, -1.0], self.floor_mu());
        }
        if role & OUTLET != 0 && self.outlet_open && self.imposed_outlet {
            // Eulerian outflow face: the free-fall arch speed (see `FreeFallOutlet`); a free
            // outlet's nodes move as their forces say (`FemOutlet::Free`)
            v[1] = -self.outlet_scale * self.outlet.speed_at(x[0]);
        }
        if role & WALL != 0 {
            let xp = [x[0] + dt * v[0], x[1] + dt * v[1]];
            let (cp, nrm, _) = self.wall.closest(xp);
            // the speed along the wall (its tangent is the normal turned a right angle)
            let slip = v_old[0] * -nrm[1] + v_old[1] * nrm[0];
            out.wall = kinematic_contact(x, v, m, dt, cp, nrm, self.wall_mu(x[1], slip));
        }
        if role & INSERT != 0
            && let Some(o) = &self.insert
        {
            let xp = [x[0] + dt * v[0], x[1] + dt * v[1]];
            let (cp, nrm, _) = o.closest(xp);
            let vz_before = v[1];
            if kinematic_contact(x, v, m, dt, cp, nrm, self.mu_hopper).is_some() {
                out.insert_dvz = Some(v[1] - vz_before);
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{GRAVITY, resolve_preset};

    /// A node on the cylinder wall moving into it (edinburgh-flat: a flat bottom, no hopper) has
    /// its normal velocity removed, with the normal force m v_n / dt on the wall, and slides on
    /// down against a Coulomb friction force μ N: the wall is dragged down by μ N, the node's
    /// downward speed falls by μ N dt / m, and it slides on at that speed. The friction is the
    /// filling's until the outlet opens, the discharge's after for a node that was sliding.
    #[test]
    fn a_node_pressed_into_the_side_wall_stops_and_slides_against_coulomb_friction() {
        let scene = resolve_preset("edinburgh-flat").unwrap();
        let mut b = Boundaries::of(&scene, None);
        let r_wall = scene.geometry.radius_m;
        let (m, dt, vn0, vt0) = (2.0, 1e-3, 0.2, -1.0);
        for (open, mu) in
            [(false, scene.bulk.wall_friction_filling), (true, scene.bulk.wall_friction_discharge)]
        {
            if open {
                b.open_outlet(&[0.0, 0.01]);
            }
            // the node was sliding down at 1 m/s (its friction the discharge's once open)
            assert!(mu > 0.0 && (b.wall_mu(0.5, vt0) - mu).abs() < 1e-12);
            let mut v = [vn0, vt0];
            let c = b.contact(WALL, [r_wall, 0.5], &mut v, [0.0, vt0], m, dt);
            let n = m * vn0 / dt;
            let f = c.wall.expect("the node touches the wall");
            assert!((f.normal / n - 1.0).abs() < 1e-12, "N = {} (closed form {n})", f.normal);
            // sliding: the stick force m |v_t| / dt is above μ N
            assert!(m * vt0.abs() / dt > mu * n);
            assert!((f.shear + mu * n).abs() < 1e-9 * n, "shear {} (closed form {})", f.shear, -mu * n);
            assert!(v[0].abs() < 1e-12, "normal velocity {} left", v[0]);
            assert!((v[1] - (vt0 + mu * n * dt / m)).abs() < 1e-12);
            // it slides down the wall at the speed it is left with
            assert!((f.slip + v[1]).abs() < 1e-12 && f.slip > 0.0, "slip {}", f.slip);
            assert_eq!(c.insert_dvz, None);
        }
        // moving away from the wall: no contact, the velocity kept
        let mut v = [-0.2, -1.0];
        assert_eq!(b.contact(WALL, [r_wall, 0.5], &mut v, [0.0; 2], m, dt).wall, None);
        assert_eq!(v, [-0.2, -1.0]);
    }

    /// A friction that decays with the slip (Edinburgh's 0.6 filling, 0.5 discharge, v_c 1 mm/s):
    /// before the outlet opens the filling's at any speed; once open a wall the solid does not
    /// slide along keeps 0.6, one it slides along at v_c has 0.5 + 0.1/e, and at 20 v_c the
    /// discharge's 0.5 within 1e-9; with v_c = 0 the discharge's at any speed.
    #[test]
    fn a_decaying_wall_friction_keeps_its_filling_value_where_the_solid_does_not_slide() {
        let mut scene = resolve_preset("edinburgh-flat").unwrap();
        scene.bulk.wall_friction_decay_m_s = 1e-3;
        let mut b = Boundaries::of(&scene, None);
        assert_eq!(b.wall_mu(1.0, 0.1), 0.6);
        b.open_outlet(&[0.0, 0.01]);
        assert_eq!(b.wall_mu(1.0, 0.0), 0.6);
        assert!((b.wall_mu(1.0, -1e-3) - (0.5 + 0.1 / std::f64::consts::E)).abs() < 1e-12);
        assert!((b.wall_mu(1.0, 0.02) - 0.5).abs() < 1e-9);
        scene.bulk.wall_friction_decay_m_s = 0.0;
        let mut plain = Boundaries::of(&scene, None);
        plain.open_outlet(&[0.0, 0.01]);
        assert_eq!(plain.wall_mu(1.0, 0.0), 0.5);
    }

    /// On a hopper's cone the wall friction is the hopper's, above the transition the cylinder's
    /// (classroom).
    #[test]
    fn the_hopper_cone_has_its_own_friction() {
        let scene = resolve_preset("classroom").unwrap();
        let b = Boundaries::of(&scene, None);
        let zt = b.side_wall().transition_z;
        assert!(zt > 0.0);
        assert_eq!(b.wall_mu(0.5 * zt, 0.0), scene.bulk.mu_hopper());
        assert_eq!(b.wall_mu(zt + 0.1, 0.0), scene.bulk.wall_friction_filling);
        assert_eq!(b.floor_mu(), scene.bulk.wall_friction_filling);
    }

    /// An outlet node falls onto the closed gate and stops there; once the outlet is open it falls
    /// at the scaled free-fall arch speed s √(2 g δ D_e (1 − (2r/D_e)²)) whatever its velocity was.
    #[test]
    fn an_outlet_node_stops_on_the_closed_gate_and_falls_at_the_arch_speed_once_open() {
        let scene = resolve_preset("edinburgh-flat").unwrap();
        let mut b = Boundaries::of(&scene, None);
        let dt = 1e-3;
        let mut v = [0.0, -0.5];
        let c = b.contact(OUTLET, [0.005, 1e-4], &mut v, [0.0; 2], 1.0, dt);
        assert_eq!(c, NodeContact { wall: None, insert_dvz: None });
        // it ends on the gate, z = 0
        assert!((1e-4 + dt * v[1]).abs() < 1e-15, "v = {v:?}");
        let de = scene.geometry.outlet_diameter() - scene.bulk.grain_diameter_m;
        let r_out = [0.0, 0.25 * de, 0.5 * de];
        b.open_outlet(&r_out);
        let s = b.outlet_scale();
        assert_eq!(s, b.outlet().nodal_scale(&r_out));
        assert!(s > 0.5 && s < 2.0, "scale {s}");
        let delta = crate::analytic::discharge_rate::OLDAL_DELTA;
        for r in [0.0, 0.1 * de, 0.3 * de] {
            let mut v = [0.01, 0.3];
            b.contact(OUTLET, [r, 0.0], &mut v, [0.0; 2], 1.0, dt);
            let arch = s * (2.0 * GRAVITY * delta * de * (1.0 - (2.0 * r / de).powi(2))).sqrt();
            assert!((v[1] + arch).abs() < 1e-12 * arch, "r = {r}: v_z = {} (closed form {})", v[1], -arch);
            assert_eq!(v[0], 0.01);
        }
    }
}
