//! The stages of a run — layered filling, storage to a quasi-static state, the wall-load capture,
//! discharge — and the health checks that end a run that went wrong.

use super::element_state::ElementState;
use super::node_state::NodeState;
use super::{EULERIAN_HEIGHT_FRACTION, FemSolver, JAM_WINDOW_S, OUTLET, Phase, ale_map};
use crate::fem::ale;
use crate::fem::filling::is_quasi_static;
use crate::fem::mesh::Mesh;
use crate::probes::{JAMMED_SHARE, Outflow, THROTTLED_SHARE};
use crate::scene::{GRAVITY, Geometry, Scene};
use crate::snapshot::EndReason;
use crate::snapshot::WarningKind;
use std::f64::consts::PI;

/// A filling layer ends at the latest this many of its gravity ramp times after it was placed,
/// quasi-static or not (a layer that keeps ringing still gets its successor).
const LAYER_MAX_RAMPS: f64 = 6.0;
/// Storage lasts at least one period T₁ = 4H/c of the column's fundamental mode, and at most this
/// many (then with a warning that the kinetic-energy criterion was not met).
const STORAGE_MAX_PERIODS: f64 = 20.0;
/// The filling wall pressure is the mean over one period T₁ after storage, in at least / at most
/// this many fine steps (a stiff short column has T₁ of a few steps, a soft tall one of 10⁵).
const CAPTURE_STEPS: (u64, u64) = (50, 5000);
/// A node faster than this many times the free-fall speed over the silo's height means the
/// solution has diverged.
const SPEED_CAP_FREE_FALLS: f64 = 20.0;

impl FemSolver {
    /// Stage logic, checked every few steps.
    pub(super) fn control(&mut self) {
        let rho = self.scene.bulk.density();
        match self.phase {
            Phase::Filling { layer, since } => {
                let elapsed = self.t - since;
                let ramp = self.elements.layer_ramp[layer];
                if elapsed < ramp {
                    return;
                }
                let (ke, el, _) = self.energies();
                if is_quasi_static(ke, el, self.opts.layer_ke_ratio) || elapsed > LAYER_MAX_RAMPS * ramp {
                    if layer + 1 < self.elements.layer_ramp.len() {
                        self.activate_layer(layer + 1);
                    } else {
                        self.phase = Phase::Settling { since: self.t };
                    }
                }
            }
            Phase::Settling { since } => {
                let (ke, el, _) = self.energies();
                let h = self.top_wall_z().max(1e-3);
                let t1 = 4.0 * h / self.wave_speed(rho);
                let elapsed = self.t - since;
                if (elapsed > t1 && is_quasi_static(ke, el, self.opts.storage_ke_ratio))
                    || elapsed > STORAGE_MAX_PERIODS * t1
                {
                    if elapsed > STORAGE_MAX_PERIODS * t1 {
                        self.warn(WarningKind::StorageByTime, format!(
                            "storage ended by time before the kinetic-energy criterion (KE/E_el = {:.1e})",
                            ke / el.max(1e-300)
                        ));
                    }
                    let n = ((t1 / self.dt).ceil() as u64).clamp(CAPTURE_STEPS.0, CAPTURE_STEPS.1);
                    self.sample_wall();
                    self.probes.start_capture();
                    self.phase = Phase::Capturing { until_step: self.steps + n };
                }
            }
            Phase::Capturing { until_step } => {
                if self.steps >= until_step {
                    let section = self.section_stress();
                    self.probes.end_capture(&self.scene.geometry, &section);
                    self.discharge.record_filled_mass(2.0 * PI * self.elements.emass.iter().sum::<f64>());
                    if self.until_fraction <= 0.0 {
                        self.end = Some(EndReason::Stored);
                        self.phase = Phase::Done;
                    } else {
                        self.open_outlet();
                    }
                }
            }
            Phase::Discharging { since } => {
                let frac = self.discharged_fraction();
                let z_surface_min = lowest_surface_z(&self.mesh, &self.nodes);
                if frac >= self.until_fraction {
                    self.finish(EndReason::Fraction);
                } else if self.discharge_time_s.is_some_and(|t| self.t - since >= t) {
                    self.finish(EndReason::DischargeTime);
                } else if !ale_map::insert_has_room(&self.mesh, z_surface_min) {
                    // the ALE map keeps the rows round the insert fixed; those above are squeezed
                    self.warn(WarningKind::SurfaceAtInsert, format!(
                        "discharge stopped at {:.1} % discharged: the free surface came down to the insert ({:.2} m), which the FEM mesh cannot follow",
                        100.0 * frac,
                        z_surface_min
                    ));
                    self.finish(EndReason::ModelLimit);
                } else if frac > 0.5
                    && let Some(rho_mean) = self.loosened_mean_density()
                {
                    // near the end of a discharge the solid left in the mesh loosens as a whole
                    // (a hopper empties into a granular gas): the continuum has nothing left to
                    // carry stress, and its remap runs away (classroom: NaN at 92.7 %)
                    self.warn(WarningKind::LoosenedRemainder, format!(
                        "discharge ended at {:.1} % discharged: the solid left in the mesh has loosened to {:.0} % of the bulk density on average (disconnected), which the continuum does not model",
                        100.0 * frac,
                        100.0 * rho_mean / rho
                    ));
                    self.finish(EndReason::ModelLimit);
                } else if self.t - since > self.opts.max_discharge_time_s {
                    self.warn(
                        WarningKind::DischargeTimeLimit,
                        format!(
                            "discharge stopped after {:.0} s simulated at {:.1} % discharged",
                            self.opts.max_discharge_time_s,
                            100.0 * frac
                        ),
                    );
                    self.finish(EndReason::ModelLimit);
                } else {
                    self.judge_outflow(self.t - since, frac);
                }
            }
            Phase::Done => {}
        }
    }

    /// Ends a discharge whose outlet has jammed (one definition for every rung, `probes::Outflow`)
    /// and warns once of a throttled one (`DischargeRecord::judge`); `t` s after the opening,
    /// `frac` discharged.
    fn judge_outflow(&mut self, t: f64, frac: f64) {
        match self.discharge.judge(t) {
            Some(Outflow::Emptied) => {
                self.warn(WarningKind::Emptied, format!(
                    "outflow stopped at {:.1} % discharged: the silo has emptied to what stays on the floor",
                    100.0 * frac
                ));
                self.finish(EndReason::ModelLimit);
            }
            Some(Outflow::Jammed { .. }) => {
                self.warn(WarningKind::Jammed, format!(
                    "outflow below {:.0} % of the free-fall arch rate for {JAM_WINDOW_S:.0} s: the mesh holds an arch over the outlet (jammed) at {:.2} % discharged",
                    100.0 * JAMMED_SHARE,
                    100.0 * frac
                ));
                self.finish(EndReason::Jammed);
            }
            Some(Outflow::Throttled { share }) => {
                // Edinburgh's low cone: 0.03 kg/s on the coarse mesh, 0.56 on the medium
                let insert = if self.mesh.cut.is_some() {
                    "; under an insert a mesh can hold a heap steeper than the angle of repose that seals the gap: check on a finer mesh"
                } else {
                    ""
                };
                self.warn(WarningKind::Throttled, format!(
                    "outflow {:.1} % of the free-fall arch rate over {JAM_WINDOW_S:.0} s (under {:.0} %): something throttles the outlet (an insert close over it, or an arch) at {:.2} % discharged{insert}",
                    100.0 * share,
                    100.0 * THROTTLED_SHARE,
                    100.0 * frac
                ));
            }
            _ => {}
        }
    }

    /// The mean density of the solid left in the mesh, kg/m³, if it has fallen below the
    /// disconnection density (`FemOptions::disconnect_density_fraction` of the bulk's).
    fn loosened_mean_density(&self) -> Option<f64> {
        let f = self.opts.disconnect_density_fraction;
        let FemSolver { quads, mesh, nodes, elements, .. } = self;
        let volume = solid_volume(quads.len(), mesh, nodes, elements);
        let rho_mean = self.mass_in_mesh() / (2.0 * PI * volume).max(1e-300);
        (f > 0.0 && rho_mean < f * self.scene.bulk.density()).then_some(rho_mean)
    }

    pub(super) fn open_outlet(&mut self) {
        let arch = cohesive_arch_span(&self.scene);
        let d0 = self.scene.geometry.outlet_diameter();
        self.ceilings_fall = self.opts.ceiling_fraction > 0.0 && arch.is_none_or(|(bc, _)| bc <= d0);
        set_cell_densities(&mut self.elements, &self.mesh, &self.nodes);
        if let Some((bc, sigma_c)) = arch
            && bc > d0
        {
            self.warn(WarningKind::CohesiveArch, format!(
                "the bulk's cohesion {:.0} Pa can hold an arch over the outlet (Jenike: unconfined strength {:.1} kPa, critical outlet {:.2} m > {:.3} m): the continuum may jam",
                self.scene.bulk.cohesion_pa,
                1e-3 * sigma_c,
                bc,
                d0
            ));
        }
        self.walls.open_outlet(&outlet_radii(&self.mesh, &self.nodes));
        // the smallest grid spacing at the outlet, vertical or radial
        let dr0 = self.mesh.xi[1] * self.scene.geometry.wall_radius_at(0.0);
        let min_row_height = (self.mesh.z_ref[1] - self.mesh.z_ref[0]).min(dr0);
        // the filling's mass-proportional damping ends with the storage: the discharge's own is
        // the stiffness-proportional damping of the elements (`FemOptions::stiffness_damping`)
        self.damping = 0.0;
        let z_fix = EULERIAN_HEIGHT_FRACTION * self.mesh.z_ref[self.mesh.nz];
        let eulerian_rows = (0..self.mesh.nz).take_while(|&j| self.mesh.z_ref[j + 1] <= z_fix).count();
        self.ale.open(min_row_height, eulerian_rows);
        if self.opts.disconnect_density_fraction > 0.0 {
            self.warn(WarningKind::Disconnected, format!(
                "elements below {:.0} % of the bulk density in the lowest {:.2} m carry no stress (disconnected granular state)",
                100.0 * self.opts.disconnect_density_fraction,
                self.mesh.z_ref[eulerian_rows]
            ));
        }
        if self.opts.free_fall_zone {
            // the Eulerian elements whose centroid lies below Oldal's arch z < δ D_e (1 − (2r/D_e)²),
            // and at least those on the outlet face
            let (de, delta) = (self.walls.outlet().effective_diameter, self.walls.outlet().delta);
            let n = mark_free_fall(&mut self.elements, &self.mesh, &self.scene.geometry, de, delta);
            self.warn(WarningKind::FreeFall, format!(
                "free-fall zone: {n} elements under the Oldal arch (apex {:.1} mm) over the outlet carry no stress",
                1e3 * delta * de
            ));
        }
        self.phase = Phase::Discharging { since: self.t };
        self.discharge.open(self.t, self.walls.outlet().flux() * self.scene.bulk.density());
        self.probes.restart_velocity_window_at(self.t);
        self.seed_tracers();
    }

    /// Ends the run for `reason` (closing the last velocity window).
    pub(super) fn finish(&mut self, reason: EndReason) {
        self.end = Some(reason);
        // the mass-out curve ends where the discharge did, not at the last sample before it
        if let Phase::Discharging { since } = self.phase {
            self.discharge.close_series(self.t - since);
        }
        if self.probes.velocity_window_holds_flow() {
            self.close_velocity_window();
        }
        if self.counters.ceiling_updates() > 0 {
            self.warn(WarningKind::CavityCeiling, format!(
                "{} element updates over a cell emptied below {:.0} % of the bulk density carried no stress (a cohesionless solid holds no cavity ceiling)",
                self.counters.ceiling_updates(),
                100.0 * self.opts.ceiling_fraction
            ));
        }
        self.phase = Phase::Done;
    }

    pub(super) fn discharged_fraction(&self) -> f64 {
        self.discharge.discharged_fraction()
    }

    /// A node speed beyond which the solution has diverged: 20 times the free-fall speed over
    /// the silo's height, m/s.
    pub(super) fn speed_cap(&self) -> f64 {
        let h = self.scene.geometry.top_z().max(self.scene.geometry.radius_m);
        SPEED_CAP_FREE_FALLS * (2.0 * GRAVITY * h).sqrt()
    }

    /// The step's largest node speed (the solid's or the outlet's) when it is NaN or beyond
    /// `speed_cap`; `None` while the run is sound (`f64::max` would drop a NaN).
    pub(super) fn runaway_speed(&self) -> Option<f64> {
        let (solid, outlet) = (self.max_speed_solid, self.outlet_speed);
        if solid.is_nan() || outlet.is_nan() {
            return Some(f64::NAN);
        }
        Some(solid.max(outlet)).filter(|&v| v > self.speed_cap())
    }

    pub(super) fn healthy(&mut self) -> bool {
        let nan = any_non_finite(&self.nodes);
        // blow-up: speeds far beyond free fall over the silo's height, or a collapsed time step
        let v_cap = self.speed_cap();
        let runaway = self.runaway_speed();
        let fast = runaway.is_some();
        let collapsed = self.dt_limit > 0.0 && self.dt_limit < 1e-3 * self.dt_initial;
        // the remap conserves mass to rounding: a balance off by a millionth is a remap that
        // ran away (mass created where a density was clamped at zero)
        let balance = self.discharge.balance_error(self.mass_in_mesh()).unwrap_or(0.0);
        let lost_mass = balance.is_nan() || balance.abs() > 1e-6;
        let bad = nan || fast || collapsed || lost_mass;
        if nan {
            self.warn(WarningKind::NonFinite, "the solution turned NaN/infinite: run stopped".to_string());
        } else if fast {
            self.warn(
                WarningKind::Runaway,
                format!(
                    "node speed {:.1} m/s > {v_cap:.0} m/s: the solution diverged, run stopped",
                    runaway.unwrap_or(f64::NAN)
                ),
            );
        } else if lost_mass {
            self.warn(
                WarningKind::MassBalance,
                format!(
                    "mass balance off by {:.1e} of the total: the ALE remap ran away, run stopped",
                    balance
                ),
            );
        } else if collapsed {
            self.warn(
                WarningKind::StepCollapsed,
                format!(
                    "stable time step collapsed to {:.2e} s: the mesh is degenerate, run stopped",
                    self.dt_limit
                ),
            );
        }
        if bad {
            self.end = Some(EndReason::Diverged);
            // what was averaged while the solution ran away is not a result
            if matches!(self.phase, Phase::Discharging { .. }) {
                self.probes.drop_discharge_results();
                self.warn(
                    WarningKind::ResultsDropped,
                    "discharge results dropped: the run diverged".to_string(),
                );
            }
            self.phase = Phase::Done;
        }
        if self.counters.inverted_element_steps() > 0 {
            self.warn(
                WarningKind::InvertedElements,
                format!(
                    "{} inverted element-steps (skipped): mesh distorted",
                    self.counters.inverted_element_steps()
                ),
            );
        }
        !bad
    }
}

/// The widest outlet a cohesive bulk solid can bridge and its unconfined yield strength, (m, Pa):
/// Jenike (1964, Utah Eng. Exp. Stn. Bull. 123) B_c = H(θ) σ_c / (ρ_b g) with H(θ) = 2 + θ/60
/// (θ the hopper half-angle in degrees, 0 for a flat floor), σ_c = 2c cos φ / (1 − sin φ) the
/// Mohr–Coulomb unconfined compressive strength. `None` without cohesion.
pub(super) fn cohesive_arch_span(scene: &Scene) -> Option<(f64, f64)> {
    let b = &scene.bulk;
    if b.cohesion_pa <= 0.0 {
        return None;
    }
    let phi = b.friction_angle_deg.to_radians();
    let sigma_c = 2.0 * b.cohesion_pa * phi.cos() / (1.0 - phi.sin());
    let theta = scene.geometry.hopper_half_angle().unwrap_or(0.0);
    Some(((2.0 + theta / 60.0) * sigma_c / (b.density() * GRAVITY), sigma_c))
}

/// The lowest height of the free surface (the top node row of `mesh`), m.
fn lowest_surface_z(mesh: &Mesh, nodes: &NodeState) -> f64 {
    (0..=mesh.nr).map(|i| nodes.x[mesh.node(i, mesh.nz)][1]).fold(f64::INFINITY, f64::min)
}

/// The volume of the solid per radian: the active `elements` of the first `n_elements` of
/// `mesh` outside the insert at the positions of `nodes` (inverted ones counted 0), m³/rad.
fn solid_volume(n_elements: usize, mesh: &Mesh, nodes: &NodeState, elements: &ElementState) -> f64 {
    (0..n_elements)
        .filter(|&e| elements.active[e] && !mesh.is_void(e))
        .map(|e| ale::element_volume(mesh, &nodes.x, e).max(0.0))
        .sum()
}

/// Sets each element's cell density to its density at the positions of `nodes` in `mesh`,
/// kg/m³ (0 for a cell of no volume): the fill of the cells when the outlet opens.
fn set_cell_densities(elements: &mut ElementState, mesh: &Mesh, nodes: &NodeState) {
    for e in 0..mesh.n_elements() {
        let vol = ale::element_volume(mesh, &nodes.x, e);
        elements.cell_density[e] = if vol > 0.0 { elements.emass[e] / vol } else { 0.0 };
    }
}

/// The radii of the bottom row's outlet nodes of `mesh`, and of the first node beyond them (the
/// outlet's rim), m.
fn outlet_radii(mesh: &Mesh, nodes: &NodeState) -> Vec<f64> {
    let mut r: Vec<f64> = (0..=mesh.nr)
        .map(|i| mesh.node(i, 0))
        .filter(|&n| nodes.role[n] & OUTLET != 0)
        .map(|n| nodes.x[n][0])
        .collect();
    if let Some(&rim) = (0..=mesh.nr)
        .map(|i| mesh.node(i, 0))
        .find(|&n| nodes.role[n] & OUTLET == 0)
        .map(|n| nodes.x[n][0])
        .as_ref()
    {
        r.push(rim);
    }
    r
}

/// Marks the `elements` of `mesh` (in the silo `g`) inside the free-fall zone: those whose
/// reference centroid lies below Oldal's arch z < δ D_e (1 − (2r/D_e)²) over the outlet (of
/// effective diameter `de`, m, and arch height factor `delta`), and at least those on the outlet
/// face; returns how many.
fn mark_free_fall(elements: &mut ElementState, mesh: &Mesh, g: &Geometry, de: f64, delta: f64) -> usize {
    let mut n = 0;
    for e in 0..mesh.n_elements() {
        let (i, j) = (e % mesh.nr, e / mesh.nr);
        let a = mesh.reference_position(g, i, j);
        let b = mesh.reference_position(g, i + 1, j + 1);
        let (rc, zc) = (0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]));
        let h = delta * de * (1.0 - (2.0 * rc / de.max(1e-12)).powi(2));
        elements.free_fall[e] = (j == 0 && elements.outlet_face[i]) || zc < h;
        n += elements.free_fall[e] as usize;
    }
    n
}

/// Whether a position or a velocity of `nodes` is NaN or infinite.
fn any_non_finite(nodes: &NodeState) -> bool {
    nodes.x.iter().chain(nodes.v.iter()).any(|p| !(p[0].is_finite() && p[1].is_finite()))
}
