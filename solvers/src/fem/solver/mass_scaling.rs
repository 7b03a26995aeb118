//! Nodal masses and the selective (variable) mass scaling on request.

use super::*;

impl FemSolver {
    pub(super) fn recompute_nodal_mass(&mut self) {
        self.mass.iter_mut().for_each(|m| *m = 0.0);
        self.imass.iter_mut().for_each(|m| *m = 0.0);
        for e in 0..self.quads.len() {
            if self.active[e] {
                for n in self.quads[e] {
                    self.mass[n] += 0.25 * self.emass[e];
                    self.imass[n] += 0.25 * self.emass[e] * self.mscale[e];
                }
            }
        }
        self.tie_masses();
    }

    /// Selective mass scaling (on request, `FemOptions::mass_scaling_step_s`): every element whose
    /// stable step (bulk viscosity and stiffness damping at rest included) is below the requested
    /// step gets its inertia scaled by (Δt_req / Δt_e)² (Δt ∝ √m), 5 % beyond; the others keep
    /// their true mass. Elements that carry no stress (free-fall, disconnected) keep their true
    /// inertia. Re-evaluated every few steps as the ALE mesh and the densities change; the step
    /// itself stays the true stable step of the scaled system.
    pub(super) fn update_mass_scaling(&mut self) {
        let Some(target) = self.opts.mass_scaling_step_s else {
            return;
        };
        let rho_bulk = self.scene.bulk.density();
        let m_mod = self.mat.p_wave_modulus();
        let xi_k = if self.outlet_open { self.opts.stiffness_damping } else { 0.0 };
        let damp_dt = (1.0 + xi_k * xi_k).sqrt() - xi_k;
        let (b1, _) = self.opts.bulk_viscosity;
        let need = 1.05 * target / self.safety;
        let (mut added, mut total) = (0.0, 0.0);
        let mut dt_min = f64::INFINITY;
        let mut scaled = 0;
        for e in 0..self.quads.len() {
            if !self.active[e] {
                continue;
            }
            let (r, z) = self.coords(e);
            let k = Kinematics::of(&r, &z);
            let vol = k.volume();
            if vol <= 0.0 {
                continue;
            }
            let rho = (self.emass[e] / vol).max(0.05 * rho_bulk);
            let c = (m_mod / rho).sqrt();
            let dt_e = damp_dt * critical_step(k.characteristic_length(&r, &z), c, 0.0, b1, 0.0);
            let carries_stress = !(self.outlet_open
                && self.opts.free_fall_zone
                && self.free_fall[e]
                && self.emass[e] < rho_bulk * vol);
            let s = if carries_stress && dt_e < need { (need / dt_e).powi(2) } else { 1.0 };
            self.mscale[e] = s;
            scaled += (s > 1.0) as usize;
            if carries_stress {
                dt_min = dt_min.min(dt_e * s.sqrt());
            }
            added += (s - 1.0) * self.emass[e];
            total += self.emass[e];
        }
        self.recompute_nodal_mass();
        if total > 0.0 && added / total >= self.added_mass_max {
            self.added_mass_max = added / total;
            self.scaled_elements_max = scaled;
        }
        // the step taken next must be stable for the new inertia
        if dt_min.is_finite() {
            let limit = self.safety * dt_min;
            if limit < self.dt_limit {
                self.dt_limit = limit;
                self.dt = self.choose_dt(limit);
            }
        }
    }
}
