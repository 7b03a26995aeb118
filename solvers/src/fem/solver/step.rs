//! One explicit central-difference step: element stresses (Jaumann rate, Drucker–Prager return,
//! bulk viscosity, stiffness damping, hourglass control), nodal forces, and the nodes' update with
//! the walls', the floor's, the outlet's and the insert's contact (NUMERICS.md, time integration).

use super::*;

impl FemSolver {
    pub(super) fn wall_mu(&self, z: f64) -> f64 {
        let b = &self.scene.bulk;
        let hopper = self.scene.geometry.hopper_half_angle().is_some() && z < self.wall.transition_z;
        if hopper {
            b.mu_hopper()
        } else if self.outlet_open {
            b.wall_friction_discharge
        } else {
            b.wall_friction_filling
        }
    }

    /// One explicit central-difference step (NUMERICS.md, time integration).
    pub(super) fn step(&mut self) {
        let dt = self.dt;
        for f in self.f.iter_mut() {
            *f = [0.0; 2];
        }
        let (b1, b2) = self.opts.bulk_viscosity;
        let m_mod = self.mat.p_wave_modulus();
        let kappa = self.opts.hourglass;
        let hg_visc = self.opts.hourglass_viscous;
        let free_fall_zone = self.outlet_open && self.opts.free_fall_zone;
        let hg_cap = if self.outlet_open { self.opts.hourglass_energy_cap } else { f64::INFINITY };
        let g2 = 2.0 * self.mat.shear;
        let xi_k = if self.outlet_open { self.opts.stiffness_damping } else { 0.0 };
        // the stable step with stiffness damping ξ: Δt ≤ (2/ω)(√(1 + ξ²) − ξ) (Belytschko et al.)
        let damp_dt = (1.0 + xi_k * xi_k).sqrt() - xi_k;
        let ms = self.opts.mass_scaling;
        let mut dt_min = f64::INFINITY;
        let mut dt_arg = 0;
        let mut dt_dkk = 0.0;
        let mut n_active = 0u64;
        let mut n_disconnected = 0u64;
        let rho_bulk = self.scene.bulk.density();
        for l in 0..self.gravity_scale.len() {
            self.gravity_scale[l] = if self.layer_ramp[l] > 0.0 && self.active_layer(l) {
                smooth_step((self.t - self.layer_start[l]) / self.layer_ramp[l])
            } else {
                0.0
            };
        }
        for e in 0..self.quads.len() {
            if !self.active[e] {
                continue;
            }
            n_active += 1;
            let q = self.quads[e];
            let r = [self.x[q[0]][0], self.x[q[1]][0], self.x[q[2]][0], self.x[q[3]][0]];
            let z = [self.x[q[0]][1], self.x[q[1]][1], self.x[q[2]][1], self.x[q[3]][1]];
            let vr = [self.v[q[0]][0], self.v[q[1]][0], self.v[q[2]][0], self.v[q[3]][0]];
            let vz = [self.v[q[0]][1], self.v[q[1]][1], self.v[q[2]][1], self.v[q[3]][1]];
            let k = Kinematics::of(&r, &z);
            if k.area <= 0.0 || k.r_bar <= 0.0 {
                self.inverted += 1;
                continue;
            }
            // only in the Eulerian lower part of the mesh (fixed control volumes, whose density is
            // the packing's): in the Lagrangian upper part an element's density also reflects the
            // mesh motion, and a loosened free-surface element would let its nodes fall freely
            let disconnected = self.outlet_open
                && self.opts.disconnect_density_fraction > 0.0
                && e / self.mesh.nr < self.eulerian_rows
                && self.emass[e] < self.opts.disconnect_density_fraction * rho_bulk * k.volume();
            if disconnected {
                n_disconnected += 1;
            }
            // a free-falling element compacted beyond the bulk density is in contact again (the
            // grains above the arch fall onto it): it carries stress, and sets the step
            let falling = free_fall_zone && self.free_fall[e] && self.emass[e] < rho_bulk * k.volume();
            if disconnected || falling {
                // below the free-fall arch, or loosened below the disconnection density, the grains
                // move without enduring contacts: no stress, no viscosity, no hourglass resistance;
                // only their weight acts on the nodes (and they set no stable-step limit)
                self.stress[e] = [0.0; 4];
                self.hg[e] = [0.0; 2];
                let wg = 0.25 * self.emass[e] * GRAVITY * self.gravity_scale[self.layer[e]];
                for &n in &q {
                    self.f[n][1] -= wg;
                }
                continue;
            }
            let vol = k.volume();
            // an element emptied at the outlet keeps a floor on its density for the wave speed
            let rho = (self.emass[e] / vol).max(0.05 * rho_bulk);
            let (d, w) = k.rates(&vr, &vz);
            // Jaumann rate: σ̇ = C:D + Wσ − σW
            let s = &mut self.stress[e];
            let (srr, szz, srz) = (s[0], s[1], s[3]);
            s[0] += dt * 2.0 * w * srz;
            s[1] -= dt * 2.0 * w * srz;
            s[3] += dt * w * (szz - srr);
            let de = [d[0] * dt, d[1] * dt, d[2] * dt, d[3] * dt];
            let (dl, _) = self.mat.update_at(s, &de, self.eps_p[e]);
            self.eps_p[e] += dl;
            let c = (m_mod / (rho * ms * self.mscale[e])).sqrt();
            let le = k.characteristic_length(&r, &z);
            let dkk = d[0] + d[1] + d[2];
            let qbv = bulk_viscosity(rho, le, c, dkk, b1, b2);
            // stiffness-proportional (Rayleigh β) damping stress β C:D, β = ξ L / c (ξ of critical
            // at the element's own frequency ω ≈ 2c/L): damps element-scale noise, not the flow
            let beta = xi_k * le / c;
            let lam_d = beta * (m_mod - 2.0 * g2) * dkk;
            let g2d = beta * g2;
            let sig = [
                s[0] - qbv + lam_d + g2d * d[0],
                s[1] - qbv + lam_d + g2d * d[1],
                s[2] - qbv + lam_d + g2d * d[2],
                s[3] + g2d * d[3],
            ];
            let (mut fr, mut fz) = k.internal_forces(&sig);
            // Flanagan–Belytschko stiffness hourglass control: Q̇ = k q, f_a = −Q γ_a
            let gam = k.hourglass_gamma(&r, &z);
            let mut qr = 0.0;
            let mut qz = 0.0;
            for a in 0..4 {
                qr += gam[a] * vr[a];
                qz += gam[a] * vz[a];
            }
            let kh = k.hourglass_stiffness(kappa, m_mod);
            let h = &mut self.hg[e];
            h[0] += dt * kh * qr;
            h[1] += dt * kh * qz;
            // keep the hourglass energy ½|Q|²/k below `hourglass_energy_cap` of the element's
            // elastic energy: where material streams through an Eulerian element the stiffness
            // history would otherwise grow without bound
            if hg_cap.is_finite() {
                let e_el = vol * self.mat.elastic_energy_density(s) + 1e-12 * m_mod * vol * 1e-6;
                let e_hg = 0.5 * (h[0] * h[0] + h[1] * h[1]) / kh.max(1e-300);
                if e_hg > hg_cap * e_el {
                    let f = (hg_cap * e_el / e_hg).sqrt();
                    h[0] *= f;
                    h[1] *= f;
                }
            }
            // viscous part (Flanagan–Belytschko viscous form, no state): ε_v ρ c r̄ L per radian
            let cv = hg_visc * rho * c * k.r_bar * le;
            let (hr, hz) = (h[0] + cv * qr, h[1] + cv * qz);
            let wg = 0.25 * self.emass[e] * GRAVITY * self.gravity_scale[self.layer[e]];
            for a in 0..4 {
                fr[a] -= hr * gam[a];
                fz[a] -= hz * gam[a] + wg;
                let n = q[a];
                self.f[n][0] += fr[a];
                self.f[n][1] += fz[a];
            }
            let dt_e = damp_dt * critical_step(le, c, dkk, b1, b2);
            if dt_e < dt_min {
                dt_min = dt_e;
                dt_arg = e;
                dt_dkk = dkk;
            }
        }
        self.dt_element = dt_arg;
        self.dt_element_dkk = dt_dkk;
        self.element_steps += n_active;
        self.disconnected_now = n_disconnected;
        // nodes: velocity, damping, contact, position
        let damp = 1.0 / (1.0 + self.damping * dt);
        let mu_floor = self.wall_mu(self.wall.transition_z + 1.0);
        let nz = self.mesh.nz;
        let stride = self.mesh.nr + 1;
        let mut floor_force = 0.0;
        let mut insert_force_z = 0.0;
        let mut support = 0.0;
        // the insert is taken as steel, like the hopper wall
        let mu_insert = self.scene.bulk.mu_hopper();
        let mut vmax2: f64 = 0.0;
        for n in 0..self.x.len() {
            let m = self.mass[n];
            if m <= 0.0 {
                continue;
            }
            let mi = self.imass[n] * ms;
            let mut vn = [
                (self.v[n][0] + dt * self.f[n][0] / mi) * damp,
                (self.v[n][1] + dt * self.f[n][1] / mi) * damp,
            ];
            let role = self.role[n];
            if role & AXIS != 0 {
                vn[0] = 0.0;
            }
            let free_vz = vn[1];
            if (role & FLOOR != 0 || (role & OUTLET != 0 && !self.outlet_open))
                && let Some(cf) =
                    kinematic_contact(self.x[n], &mut vn, mi, dt, [0.0, 0.0], [0.0, -1.0], mu_floor)
            {
                floor_force += cf.normal;
            }
            if role & OUTLET != 0 && self.outlet_open {
                // Eulerian outflow face: the free-fall arch speed (see `FreeFallOutlet`)
                vn[1] = -self.outlet_scale * self.outlet.speed_at(self.x[n][0]);
            }
            if role & WALL != 0 {
                let xp = [self.x[n][0] + dt * vn[0], self.x[n][1] + dt * vn[1]];
                let (c, nrm, _) = self.wall.closest(xp);
                let mu = self.wall_mu(self.x[n][1]);
                if let Some(cf) = kinematic_contact(self.x[n], &mut vn, mi, dt, c, nrm, mu) {
                    let j = n / stride;
                    if j <= nz {
                        self.acc_n[j] += cf.normal;
                        // friction on the wall, positive downwards (the solid drags the wall down)
                        self.acc_s[j] -= cf.shear;
                    }
                }
            }
            if role & INSERT != 0
                && let Some(o) = self.mesh.cut.as_ref().map(|c| &c.outline)
            {
                let xp = [self.x[n][0] + dt * vn[0], self.x[n][1] + dt * vn[1]];
                let (c, nrm, _) = o.closest(xp);
                let vz_before = vn[1];
                if kinematic_contact(self.x[n], &mut vn, mi, dt, c, nrm, mu_insert).is_some() {
                    // the insert takes what the contact takes from the node
                    insert_force_z -= mi * (vn[1] - vz_before) / dt;
                }
            }
            if role & AXIS != 0 {
                vn[0] = 0.0;
            }
            if role & OUTLET == 0 || !self.outlet_open {
                support += mi * (vn[1] - free_vz) / dt;
            }
            vmax2 = vmax2.max(vn[0] * vn[0] + vn[1] * vn[1]);
            self.v[n] = vn;
            self.x[n][0] += dt * vn[0];
            self.x[n][1] += dt * vn[1];
        }
        self.floor_force += floor_force;
        self.insert_force_z += insert_force_z;
        self.support_force += support;
        self.max_speed_estimate = vmax2.sqrt();
        self.acc_count += 1;
        self.t += dt;
        self.steps += 1;
        if dt_min.is_finite() && dt_min > 0.0 {
            self.dt_limit = self.safety * dt_min;
            self.dt = self.choose_dt(self.dt_limit);
        }
    }
}
