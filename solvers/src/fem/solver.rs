//! `FemSolver`: the explicit axisymmetric continuum rung — layered filling, storage to a
//! quasi-static state, discharge through the released outlet with uncoupled ALE — driving the
//! shared probes and filling a `Snapshot`.

use std::collections::BTreeMap;
use std::f64::consts::PI;
use std::time::{Duration, Instant};

use super::ale;
use super::contact::{FreeFallOutlet, SideWall, kinematic_contact};
use super::element::{Kinematics, bulk_viscosity, critical_step};
use super::filling::{critical_damping_rate, is_quasi_static, ramp_time, smooth_step};
use super::material::{DruckerPragerMaterial, Stress};
use super::mesh::Mesh;
use crate::engine::{Material, RunOptions, Rung, Snapshot, Solver, Stage, VelocityGrid, WallProfile};
use crate::probes::{VelocityAccumulator, WallAverage, WallBands, flow_channel};
use crate::scene::{Bottom, GRAVITY, Scene};

const AXIS: u8 = 1;
const WALL: u8 = 2;
const FLOOR: u8 = 4;
const OUTLET: u8 = 8;
/// On the insert's outline (rigid frictional contact).
const INSERT: u8 = 16;

/// Numerical knobs of the FEM rung beyond the scene's `numerics` (defaults are what the TUI runs).
#[derive(Debug, Clone, PartialEq)]
pub struct FemOptions {
    /// Flanagan–Belytschko hourglass stiffness coefficient κ.
    pub hourglass: f64,
    /// Stiffness-proportional damping during discharge, as a fraction ξ of critical damping at
    /// each element's highest frequency (0 = none).
    pub stiffness_damping: f64,
    /// During discharge, the largest hourglass energy of an element as a fraction of its elastic
    /// energy (NUMERICS.md: keep it under ~10 %).
    pub hourglass_energy_cap: f64,
    /// During discharge, the elements inside the free-fall arch of Oldal et al. (2012) over the
    /// open outlet carry no stress (the free-fall zone: grains there fall without contacts).
    pub free_fall_zone: bool,
    /// During discharge, an element whose density has fallen below this fraction of the bulk
    /// density carries no stress until it is compacted back (the disconnected, contact-free state
    /// of granular matter below its loosest packing; Dunatunga & Kamrin 2015, JFM 779:483).
    /// 0 = off.
    pub disconnect_density_fraction: f64,
    /// Elements across the outlet radius on a flat floor (`None` = the resolution's own, raised to
    /// `discharge_outlet_elements` when the run discharges).
    pub outlet_elements: Option<usize>,
    /// When the run discharges a flat-floored silo, at least this many elements across the outlet
    /// radius (graded refinement towards the outlet rim): one element across holds an
    /// element-scale arch over the outlet.
    pub discharge_outlet_elements: usize,
    /// When the run discharges a hopper, the first element row over the outlet is at most this
    /// fraction of the outlet radius high (graded upwards): a first row much taller than the
    /// outlet holds an element-scale arch (a plate) over the emptied outlet row.
    pub discharge_hopper_first_row: f64,
    /// Viscous hourglass coefficient ε_v (Flanagan–Belytschko viscous form).
    pub hourglass_viscous: f64,
    /// Linear and quadratic bulk viscosity coefficients b₁, b₂.
    pub bulk_viscosity: (f64, f64),
    /// Inertia (mass) scaling factor ≥ 1; 1 = none. Gravity always acts on the true mass.
    pub mass_scaling: f64,
    /// Selective (variable) mass scaling, on request only: the elements whose stable step is
    /// below this step get their inertia raised just enough to reach it (Abaqus/Explicit
    /// "variable mass scaling"); gravity acts on the true mass, and the added-mass fraction is
    /// stated in the warnings. `None` = off.
    pub mass_scaling_step_s: Option<f64>,
    /// Time-step safety factor α on the stable step L_e / c (L_e = area / longest diagonal, bulk
    /// viscosity included); `None` = the scene's `time_step_fraction` (0.25 by default, a DEM
    /// Rayleigh-step figure). Default 0.8, within the 0.6–0.9 of NUMERICS.md.
    pub safety: Option<f64>,
    /// Lagrangian steps between ALE remaps during discharge, at most ten times this.
    pub ale_interval: u64,
    /// Remap once the fastest outlet node has moved this fraction of the bottom row height.
    pub ale_fraction: f64,
    /// Kinetic/elastic energy ratio that ends a filling layer and the storage.
    pub layer_ke_ratio: f64,
    pub storage_ke_ratio: f64,
    /// Equivalent plastic strain beyond which the flow is isochoric (dilation cut-off).
    pub dilation_cutoff_strain: f64,
    /// Time scaling of the discharge (on request only, reported): the outlet's free-fall speed is
    /// multiplied by this factor, so the silo empties this many times faster. 1 = none.
    pub time_scaling: f64,
    /// Damping ratio of the fundamental mode kept during discharge (0 = none).
    pub discharge_damping: f64,
    /// Window over which the velocity field is averaged for the flow channel, s.
    pub fcb_window_s: f64,
    /// Give up the discharge after this much simulated time, s.
    pub max_discharge_time_s: f64,
}

impl Default for FemOptions {
    fn default() -> Self {
        FemOptions {
            hourglass: 0.05,
            hourglass_viscous: 0.0,
            free_fall_zone: true,
            outlet_elements: None,
            discharge_outlet_elements: 4,
            discharge_hopper_first_row: 0.2,
            disconnect_density_fraction: 0.8,
            hourglass_energy_cap: 0.1,
            stiffness_damping: 0.1,
            bulk_viscosity: (0.06, 1.2),
            mass_scaling: 1.0,
            mass_scaling_step_s: None,
            safety: Some(0.8),
            ale_interval: 5,
            ale_fraction: 0.03,
            layer_ke_ratio: 1e-3,
            storage_ke_ratio: 1e-4,
            time_scaling: 1.0,
            dilation_cutoff_strain: f64::INFINITY,
            discharge_damping: 0.0,
            fcb_window_s: 2.0,
            max_discharge_time_s: 3000.0,
        }
    }
}

/// Sub-stage of the end of storage: averaging the wall loads before the outlet opens.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Phase {
    Filling { layer: usize, since: f64 },
    Settling { since: f64 },
    Capturing { until_step: u64 },
    Discharging { since: f64 },
    Done,
}

/// The FEM rung (see the module docs of `fem`).
pub struct FemSolver {
    scene: Scene,
    opts: FemOptions,
    until_fraction: f64,
    mat: DruckerPragerMaterial,
    mesh: Mesh,
    wall: SideWall,
    /// Force of the solid on the insert accumulated since the last wall sample, (r, z) N/rad.
    insert_force: [f64; 2],
    /// Upward force of all rigid surfaces (walls, floor, closed outlet, insert) on the solid
    /// accumulated since the last wall sample, N/rad; and its last sample, N (full ring).
    support_force: f64,
    support_load_now: f64,
    /// Downward force of the solid on the insert over the last wall sample, N (full ring).
    insert_load_now: f64,
    /// Sums and counts of the insert load over the filling capture and over the discharge.
    insert_load_fill: (f64, u64),
    insert_load_discharge: (f64, u64),
    outlet: FreeFallOutlet,
    outlet_scale: f64,
    ale_due: f64,
    max_speed_estimate: f64,
    dt_initial: f64,
    min_row_height: f64,
    quads: Vec<[usize; 4]>,
    // nodes
    x: Vec<[f64; 2]>,
    v: Vec<[f64; 2]>,
    f: Vec<[f64; 2]>,
    mass: Vec<f64>,
    /// Nodal inertial mass (the lumped mass with the elements' selective mass scaling).
    imass: Vec<f64>,
    role: Vec<u8>,
    // elements (per radian)
    active: Vec<bool>,
    layer: Vec<usize>,
    emass: Vec<f64>,
    /// Selective mass scaling factor of each element's inertia (1 = none).
    mscale: Vec<f64>,
    /// Largest added (inertial) mass of the selective scaling seen, as a fraction of the mass.
    added_mass_max: f64,
    /// Elements scaled when the added mass was largest.
    scaled_elements_max: usize,
    stress: Vec<Stress>,
    eps_p: Vec<f64>,
    hg: Vec<[f64; 2]>,
    gravity_scale: Vec<f64>,
    layer_start: Vec<f64>,
    layer_ramp: Vec<f64>,
    outlet_face: Vec<bool>,
    /// Elements inside the free-fall arch over the outlet (set when the outlet opens).
    free_fall: Vec<bool>,
    disconnected_now: u64,
    /// Element rows of the fixed (Eulerian) lower part of the ALE mesh.
    eulerian_rows: usize,
    // state
    phase: Phase,
    outlet_open: bool,
    t: f64,
    steps: u64,
    element_steps: u64,
    dt: f64,
    dt_limit: f64,
    requested_dt: Option<f64>,
    safety: f64,
    damping: f64,
    wall_time: Duration,
    recent_rate: f64,
    inverted: u64,
    /// The element that set the last stable step (for the diagnostics in the metrics).
    dt_element: usize,
    /// ALE targets in which the free surface was steeper than the angle of repose somewhere.
    avalanche_count: std::cell::Cell<u64>,
    /// ALE remaps done.
    remaps: u64,
    dt_element_dkk: f64,
    // probes
    acc_n: Vec<f64>,
    acc_s: Vec<f64>,
    acc_count: u64,
    floor_force: f64,
    wall_now: WallProfile,
    wall_filling: Option<WallProfile>,
    capture: WallAverage,
    discharge_avg: WallAverage,
    velocity_window: VelocityAccumulator,
    velocity_window_start: f64,
    velocity: Option<VelocityGrid>,
    flow_channel: Vec<[f64; 2]>,
    fcb_wall_z: Option<f64>,
    stagnant_volume: f64,
    rcv_reference_speed: f64,
    mass_total: f64,
    mass_out: f64,
    discharge_series: Vec<(f64, f64)>,
    last_outflow_t: f64,
    /// (time, mass out) at the last jam check.
    jam_check: (f64, f64),
    max_courant: f64,
    warnings: Vec<String>,
    tracers: Vec<[f64; 2]>,
}

impl FemSolver {
    /// Sets up the rung for a validated scene with the default numerical options.
    pub fn new(scene: &Scene, opts: &RunOptions) -> Result<FemSolver, String> {
        Self::with_options(scene, opts, FemOptions::default())
    }

    /// Sets up the rung with explicit numerical options.
    pub fn with_options(scene: &Scene, run: &RunOptions, opts: FemOptions) -> Result<FemSolver, String> {
        crate::scene::validate_scene(scene).map_err(|e| e.to_string())?;
        let g = &scene.geometry;
        let res = run.resolution.unwrap_or(scene.numerics.resolution);
        let layers = scene.numerics.fill_layers.max(1) as usize;
        let mut sizes = super::mesh::MeshSizes::of(res);
        if let Some(n) = opts.outlet_elements {
            sizes.outlet_elements = n.max(1);
        } else if run.until_fraction > 0.0 && matches!(g.bottom, Bottom::Flat { .. }) {
            sizes.outlet_elements = sizes.outlet_elements.max(opts.discharge_outlet_elements);
        }
        if run.until_fraction > 0.0 && matches!(g.bottom, Bottom::Hopper { .. }) {
            sizes.hopper_first_row_m = Some(opts.discharge_hopper_first_row * 0.5 * g.outlet_diameter());
        }
        let mesh = Mesh::build_with(g, sizes, layers);
        let mut mat = DruckerPragerMaterial::from_bulk(&scene.bulk);
        mat.dilation_cutoff_strain = opts.dilation_cutoff_strain;
        let mut warnings = Vec::new();
        if let Some(c) = &mesh.cut {
            warnings.extend(c.outline.simplifications.iter().cloned());
        }
        if opts.time_scaling != 1.0 {
            warnings.push(format!(
                "time scaling ×{}: the outlet speed is {}× the free-fall arch speed, the discharge runs that much faster",
                opts.time_scaling, opts.time_scaling
            ));
        }
        if opts.mass_scaling > 1.0 {
            warnings
                .push(format!("mass scaling ×{} on inertia (gravity on the true mass)", opts.mass_scaling));
        }
        let nn = mesh.n_nodes();
        let ne = mesh.n_elements();
        let mut x = vec![[0.0; 2]; nn];
        let mut role = vec![0u8; nn];
        let r_out = 0.5 * g.outlet_diameter();
        for j in 0..=mesh.nz {
            for i in 0..=mesh.nr {
                let n = mesh.node(i, j);
                x[n] = mesh.reference_position(g, i, j);
                if i == 0 {
                    role[n] |= AXIS;
                }
                if i == mesh.nr {
                    role[n] |= WALL;
                }
                if mesh.on_insert(i, j) {
                    role[n] |= INSERT;
                }
                if j == 0 {
                    match g.bottom {
                        Bottom::Flat { .. } => {
                            role[n] |= if x[n][0] < r_out - 1e-9 { OUTLET } else { FLOOR };
                        }
                        Bottom::Hopper { .. } => role[n] |= OUTLET,
                    }
                }
            }
        }
        let outlet_face = (0..mesh.nr)
            .map(|i| {
                let a = role[mesh.node(i, 0)];
                let b = role[mesh.node(i + 1, 0)];
                (a & OUTLET != 0) || (b & OUTLET != 0 && b & FLOOR == 0)
            })
            .collect();
        let quads = (0..ne).map(|e| mesh.quad(e)).collect();
        let layer = (0..ne).map(|e| mesh.layer_of_row(e / mesh.nr)).collect();
        let safety = opts.safety.unwrap_or(scene.numerics.time_step_fraction).clamp(1e-3, 1.0);
        let r_grid = g.radius_m;
        let z_grid = g.top_z().max(g.surface_z());
        let nr_g = (2 * mesh.nr).max(10);
        let nz_g = ((z_grid / r_grid * nr_g as f64) / 2.0).round().max(20.0) as usize;
        let mut s = FemSolver {
            scene: scene.clone(),
            until_fraction: run.until_fraction,
            mat,
            wall: SideWall::of(g),
            insert_force: [0.0; 2],
            support_force: 0.0,
            support_load_now: 0.0,
            insert_load_now: 0.0,
            insert_load_fill: (0.0, 0),
            insert_load_discharge: (0.0, 0),
            outlet: FreeFallOutlet {
                effective_diameter: (g.outlet_diameter() - scene.bulk.grain_diameter_m).max(0.0),
                delta: crate::analytic::discharge_rate::OLDAL_DELTA,
            },
            outlet_scale: 1.0,
            ale_due: 0.0,
            max_speed_estimate: 0.0,
            dt_initial: 0.0,
            min_row_height: 0.0,
            quads,
            x,
            v: vec![[0.0; 2]; nn],
            f: vec![[0.0; 2]; nn],
            mass: vec![0.0; nn],
            imass: vec![0.0; nn],
            role,
            active: vec![false; ne],
            layer,
            emass: vec![0.0; ne],
            mscale: vec![1.0; ne],
            added_mass_max: 0.0,
            scaled_elements_max: 0,
            stress: vec![[0.0; 4]; ne],
            eps_p: vec![0.0; ne],
            hg: vec![[0.0; 2]; ne],
            gravity_scale: vec![0.0; layers],
            layer_start: vec![0.0; layers],
            layer_ramp: vec![1.0; layers],
            outlet_face,
            free_fall: vec![false; ne],
            disconnected_now: 0,
            eulerian_rows: 0,
            phase: Phase::Filling { layer: 0, since: 0.0 },
            outlet_open: false,
            t: 0.0,
            steps: 0,
            element_steps: 0,
            dt: 0.0,
            dt_limit: 0.0,
            requested_dt: scene.numerics.time_step_s,
            safety,
            damping: 0.0,
            wall_time: Duration::ZERO,
            recent_rate: 0.0,
            inverted: 0,
            dt_element: 0,
            avalanche_count: std::cell::Cell::new(0),
            remaps: 0,
            dt_element_dkk: 0.0,
            acc_n: vec![0.0; mesh.nz + 1],
            acc_s: vec![0.0; mesh.nz + 1],
            acc_count: 0,
            floor_force: 0.0,
            wall_now: WallProfile::default(),
            wall_filling: None,
            capture: WallAverage::default(),
            discharge_avg: WallAverage::default(),
            velocity_window: VelocityAccumulator::new(nr_g, nz_g, r_grid, z_grid),
            velocity_window_start: 0.0,
            velocity: None,
            flow_channel: Vec::new(),
            fcb_wall_z: None,
            stagnant_volume: 0.0,
            rcv_reference_speed: 0.0,
            mass_total: 0.0,
            mass_out: 0.0,
            discharge_series: Vec::new(),
            last_outflow_t: 0.0,
            jam_check: (0.0, 0.0),
            max_courant: 0.0,
            warnings,
            tracers: Vec::new(),
            mesh,
            opts,
        };
        s.activate_layer(0);
        s.dt = s.stable_step_from_mesh();
        s.update_mass_scaling();
        s.dt_initial = s.dt_limit;
        Ok(s)
    }

    fn wave_speed(&self, rho: f64) -> f64 {
        (self.mat.p_wave_modulus() / (rho * self.opts.mass_scaling)).sqrt()
    }

    /// The stable step of the current mesh at rest, s (before the first step).
    fn stable_step_from_mesh(&mut self) -> f64 {
        let rho = self.scene.bulk.density();
        let c = self.wave_speed(rho);
        let mut dt = f64::INFINITY;
        for e in 0..self.quads.len() {
            if !self.active[e] {
                continue;
            }
            let (r, z) = self.coords(e);
            let k = Kinematics::of(&r, &z);
            dt = dt.min(k.characteristic_length(&r, &z) / c);
        }
        self.dt_limit = self.safety * dt;
        self.choose_dt(self.dt_limit)
    }

    fn choose_dt(&mut self, limit: f64) -> f64 {
        match self.requested_dt {
            Some(req) if req > limit => {
                self.warn(format!(
                    "requested time step {req:.3e} s is above the stability limit {limit:.3e} s: clamped"
                ));
                limit
            }
            Some(req) => req,
            None => limit,
        }
    }

    fn warn(&mut self, w: String) {
        let key: String = w.chars().take(24).collect();
        if !self.warnings.iter().any(|x| x.starts_with(&key)) {
            self.warnings.push(w);
        }
    }

    #[inline]
    fn coords(&self, e: usize) -> ([f64; 4], [f64; 4]) {
        let q = self.quads[e];
        (
            [self.x[q[0]][0], self.x[q[1]][0], self.x[q[2]][0], self.x[q[3]][0]],
            [self.x[q[0]][1], self.x[q[1]][1], self.x[q[2]][1], self.x[q[3]][1]],
        )
    }

    /// Activates filling layer k stress-free on top of the settled ones: its nodes are placed on
    /// the current top of the solid with their reference spacing.
    fn activate_layer(&mut self, k: usize) {
        let g = self.scene.geometry.clone();
        let (j0, j1) = (self.mesh.layer_rows[k], self.mesh.layer_rows[k + 1]);
        for j in (j0 + 1)..=j1 {
            for i in 0..=self.mesh.nr {
                let n = self.mesh.node(i, j);
                let base = self.x[self.mesh.node(i, j0)];
                let rb = self.mesh.reference_position(&g, i, j0);
                let rj = self.mesh.reference_position(&g, i, j);
                self.x[n] = [base[0] + rj[0] - rb[0], base[1] + rj[1] - rb[1]];
                if self.mesh.on_insert(i, j) || self.mesh.inside_insert(i, j) {
                    // the insert does not settle with the solid under it
                    self.x[n] = rj;
                }
                if i == self.mesh.nr {
                    self.x[n][0] = self.wall.radius_at(self.x[n][1]);
                }
                self.v[n] = [0.0; 2];
            }
        }
        let rho = self.scene.bulk.density();
        for j in j0..j1 {
            for i in 0..self.mesh.nr {
                let e = self.mesh.element(i, j);
                if self.mesh.is_void(e) {
                    continue;
                }
                self.active[e] = true;
                self.stress[e] = [0.0; 4];
                self.eps_p[e] = 0.0;
                self.hg[e] = [0.0; 2];
                let (r, z) = self.coords(e);
                self.emass[e] = rho * Kinematics::of(&r, &z).volume();
            }
        }
        self.recompute_nodal_mass();
        let height = self.x[self.mesh.node(0, j1)][1].max(1e-3);
        let c = self.wave_speed(rho);
        self.layer_start[k] = self.t;
        self.layer_ramp[k] = ramp_time(height, c).max(0.02);
        self.damping = critical_damping_rate(height, c);
        self.phase = Phase::Filling { layer: k, since: self.t };
    }

    fn recompute_nodal_mass(&mut self) {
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
    }

    /// Selective mass scaling (on request, `FemOptions::mass_scaling_step_s`): every element whose
    /// stable step (bulk viscosity and stiffness damping at rest included) is below the requested
    /// step gets its inertia scaled by (Δt_req / Δt_e)² (Δt ∝ √m), 5 % beyond; the others keep
    /// their true mass. Elements that carry no stress (free-fall, disconnected) keep their true
    /// inertia. Re-evaluated every few steps as the ALE mesh and the densities change; the step
    /// itself stays the true stable step of the scaled system.
    fn update_mass_scaling(&mut self) {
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
            let c = (m_mod / (rho * self.opts.mass_scaling)).sqrt();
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

    fn wall_mu(&self, z: f64) -> f64 {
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
    fn step(&mut self) {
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
        let mut insert_force = [0.0; 2];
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
                let before = vn;
                if kinematic_contact(self.x[n], &mut vn, mi, dt, c, nrm, mu_insert).is_some() {
                    // the insert takes what the contact takes from the node
                    insert_force[0] -= mi * (vn[0] - before[0]) / dt;
                    insert_force[1] -= mi * (vn[1] - before[1]) / dt;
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
        self.insert_force[0] += insert_force[0];
        self.insert_force[1] += insert_force[1];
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

    fn active_layer(&self, l: usize) -> bool {
        // the wall column: never inside an insert
        let e = self.mesh.element(self.mesh.nr - 1, self.mesh.layer_rows[l]);
        self.active[e]
    }

    /// Kinetic and elastic strain energy, J (full ring).
    fn energies(&self) -> (f64, f64, f64) {
        let ke: f64 =
            self.v.iter().zip(&self.imass).map(|(v, m)| 0.5 * m * (v[0] * v[0] + v[1] * v[1])).sum::<f64>();
        let mut el = 0.0;
        let mut hg = 0.0;
        let m_mod = self.mat.p_wave_modulus();
        for e in 0..self.quads.len() {
            if !self.active[e] {
                continue;
            }
            let (r, z) = self.coords(e);
            let k = Kinematics::of(&r, &z);
            el += k.volume().max(0.0) * self.mat.elastic_energy_density(&self.stress[e]);
            let kh = k.hourglass_stiffness(self.opts.hourglass, m_mod);
            if kh > 0.0 {
                hg += 0.5 * (self.hg[e][0].powi(2) + self.hg[e][1].powi(2)) / kh;
            }
        }
        (2.0 * PI * ke * self.opts.mass_scaling, 2.0 * PI * el, 2.0 * PI * hg)
    }

    /// Turns the accumulated wall contact forces into a wall pressure profile (full ring).
    fn sample_wall(&mut self) {
        if self.acc_count == 0 {
            return;
        }
        let g = &self.scene.geometry;
        let n_bands = ((g.top_z() / (0.5 * g.radius_m)).round() as usize).clamp(8, 120);
        let mut bands = WallBands::new(g, n_bands, 1.0);
        let nz = self.mesh.nz;
        let nr = self.mesh.nr;
        let zs: Vec<f64> = (0..=nz).map(|j| self.x[self.mesh.node(nr, j)][1]).collect();
        let inv = 2.0 * PI / self.acc_count as f64;
        for j in 0..=nz {
            if self.mass[self.mesh.node(nr, j)] <= 0.0 {
                continue;
            }
            let lo = if j == 0 { zs[0] } else { 0.5 * (zs[j - 1] + zs[j]) };
            let hi = if j == nz { zs[nz] } else { 0.5 * (zs[j] + zs[j + 1]) };
            bands.add_spread(lo, hi, self.acc_n[j] * inv, self.acc_s[j] * inv);
        }
        // only bands below the solid surface at the wall carry a pressure
        let top = self.top_wall_z();
        let mut p = bands.profile();
        p.samples.retain(|s| s.z_m <= top + 1e-9 || s.p_normal_pa != 0.0);
        self.wall_now = p;
        self.floor_force *= 2.0 * PI / self.acc_count as f64;
        self.insert_load_now = -self.insert_force[1] * inv;
        self.insert_force = [0.0; 2];
        self.support_load_now = self.support_force * inv;
        self.support_force = 0.0;
        self.acc_n.iter_mut().for_each(|x| *x = 0.0);
        self.acc_s.iter_mut().for_each(|x| *x = 0.0);
        self.acc_count = 0;
        self.floor_force = 0.0;
    }

    fn top_wall_z(&self) -> f64 {
        let nr = self.mesh.nr;
        (0..=self.mesh.nz)
            .rev()
            .map(|j| self.mesh.node(nr, j))
            .find(|&n| self.mass[n] > 0.0)
            .map_or(0.0, |n| self.x[n][1])
    }

    fn sample_velocity(&mut self) {
        const PTS: [f64; 3] = [-2.0 / 3.0, 0.0, 2.0 / 3.0];
        let xi = [-1.0, 1.0, 1.0, -1.0];
        let eta = [-1.0, -1.0, 1.0, 1.0];
        for e in 0..self.quads.len() {
            if !self.active[e] {
                continue;
            }
            let q = self.quads[e];
            let w = self.emass[e] / 9.0;
            for &a in &PTS {
                for &b in &PTS {
                    let mut p = [0.0; 4];
                    for n in 0..4 {
                        let sh = 0.25 * (1.0 + a * xi[n]) * (1.0 + b * eta[n]);
                        p[0] += sh * self.x[q[n]][0];
                        p[1] += sh * self.x[q[n]][1];
                        p[2] += sh * self.v[q[n]][0];
                        p[3] += sh * self.v[q[n]][1];
                    }
                    self.velocity_window.add(p[0], p[1], p[2], p[3], w);
                }
            }
        }
    }

    fn close_velocity_window(&mut self) {
        let grid = self.velocity_window.grid();
        let fc = flow_channel(&grid, self.scene.numerics.rcv, 1e-7);
        self.fcb_wall_z = fc.wall_intersection_z;
        self.stagnant_volume = fc.stagnant_volume_m3;
        self.flow_channel = fc.boundary;
        // reference: the centre-line (row-maximum) speed in the row where the boundary meets the
        // wall, or the lowest row with material
        let dz = grid.z_max / grid.nz as f64;
        let row = self.fcb_wall_z.map_or(0, |z| ((z / dz) as usize).min(grid.nz - 1));
        self.rcv_reference_speed = (0..grid.nr)
            .map(|i| {
                let k = row * grid.nr + i;
                (grid.v_r[k].powi(2) + grid.v_z[k].powi(2)).sqrt()
            })
            .filter(|s| s.is_finite())
            .fold(0.0, f64::max);
        self.velocity = Some(grid);
        let g = &self.scene.geometry;
        let z_grid = g.top_z().max(g.surface_z());
        let nr_g = (2 * self.mesh.nr).max(10);
        let nz_g = ((z_grid / g.radius_m * nr_g as f64) / 2.0).round().max(20.0) as usize;
        self.velocity_window = VelocityAccumulator::new(nr_g, nz_g, g.radius_m, z_grid);
        self.velocity_window_start = self.t;
    }

    /// The regular target mesh of the ALE smoothing step (see `ale`).
    #[cfg(test)]
    fn ale_targets(&self) -> Vec<[f64; 2]> {
        self.ale_targets_with(true).0
    }

    /// The ALE targets, with or without the free surface's angle-of-repose limiter, and the
    /// number of limiter corrections.
    fn ale_targets_with(&self, limit_slope: bool) -> (Vec<[f64; 2]>, u64) {
        let m = &self.mesh;
        let (nr, nz) = (m.nr, m.nz);
        let x = &self.x;
        let mut t = x.clone();
        // wall nodes keep their (horizontal) gap to the wall: they slide along it
        let gap: Vec<f64> = (0..=nz)
            .map(|j| {
                let p = x[m.node(nr, j)];
                (self.wall.radius_at(p[1]) - p[0]).max(0.0)
            })
            .collect();
        // free surface: Lagrangian heights, read at the regular radii
        let mut surf: Vec<[f64; 2]> = (0..=nr).map(|i| x[m.node(i, nz)]).collect();
        surf.sort_by(|a, b| a[0].total_cmp(&b[0]));
        let interp = |r: f64| -> f64 {
            if r <= surf[0][0] {
                return surf[0][1];
            }
            for w in surf.windows(2) {
                if r <= w[1][0] {
                    let s = if w[1][0] > w[0][0] { (r - w[0][0]) / (w[1][0] - w[0][0]) } else { 0.0 };
                    return w[0][1] + s * (w[1][1] - w[0][1]);
                }
            }
            surf[surf.len() - 1][1]
        };
        let z_wall_top = x[m.node(nr, nz)][1];
        let r_wall_top = self.wall.radius_at(z_wall_top) - gap[nz];
        let mut z_top: Vec<f64> = (0..=nr)
            .map(|i| if i == nr { z_wall_top } else { interp(m.radius_at(i, z_wall_top, r_wall_top)) })
            .collect();
        let r_top: Vec<f64> = (0..=nr).map(|i| m.radius_at(i, z_wall_top, r_wall_top)).collect();
        let avalanches = if limit_slope {
            limit_surface_slope(&r_top, &mut z_top, self.scene.bulk.repose_angle())
        } else {
            0
        };
        if avalanches > 0 {
            self.avalanche_count.set(self.avalanche_count.get() + 1);
        }
        let h_ref = m.z_ref[nz];
        let z_min_top = z_top.iter().copied().fold(f64::INFINITY, f64::min);
        // rows up to z_fix keep their reference heights (Eulerian in z), those above stretch to the
        // surface; round an insert z_fix stays above it while the rows above keep a fifth of their
        // reference height (see `insert_has_room`)
        let mut z_fix = (0.25 * h_ref).min(0.5 * z_min_top).max(0.0);
        if m.cut.is_some() {
            z_fix = z_fix.max(self.insert_fixed_z()).min(z_min_top);
        }
        for j in 0..=nz {
            for i in 0..=nr {
                let n = m.node(i, j);
                let zeta = m.z_ref[j];
                let mut z = if j == nz {
                    z_top[i]
                } else if zeta <= z_fix {
                    zeta
                } else {
                    z_fix + (zeta - z_fix) * (z_top[i] - z_fix) / (h_ref - z_fix)
                };
                if j == 0 {
                    // the outlet is Eulerian; the floor keeps the solid's height (it may lift off)
                    z = if self.role[n] & OUTLET != 0 { 0.0 } else { x[n][1].max(0.0) };
                }
                let r_w = self.wall.radius_at(z) - gap[j];
                // (the insert's outline nodes go back onto it: where the solid lifts off the
                // insert, under its flat underside above all, the elements there lose density
                // instead — an Eulerian cavity — and the nodes never drift into the rows below)
                t[n] = [m.radius_at(i, z, r_w), z];
            }
        }
        (t, avalanches)
    }

    /// The height up to which the ALE mesh is Eulerian in z at least: the row above an insert's
    /// top (the rows around the insert stay where the insert is), m.
    fn insert_fixed_z(&self) -> f64 {
        self.mesh.cut.as_ref().map_or(0.0, |c| self.mesh.z_ref[(c.row_top + 1).min(self.mesh.nz)] + 1e-9)
    }

    /// Whether the rows between the insert's fixed rows and the lowest point of the free surface
    /// `z_min_top` still have a fifth of their reference height.
    fn insert_has_room(&self, z_min_top: f64) -> bool {
        let z_fix = self.insert_fixed_z();
        let h_ref = self.mesh.z_ref[self.mesh.nz];
        self.mesh.cut.is_none() || z_min_top - z_fix >= 0.2 * (h_ref - z_fix)
    }

    fn ale_step(&mut self) {
        let (target, avalanches) = self.ale_targets_with(true);
        self.remaps += 1;
        let ne = self.quads.len();
        let mut q: Vec<[f64; ale::FIELDS]> = (0..ne)
            .map(|e| {
                let vol = ale::element_volume(&self.mesh, &self.x, e).max(1e-300);
                let s = self.stress[e];
                [self.emass[e] / vol, s[0], s[1], s[2], s[3], self.eps_p[e]]
            })
            .collect();
        // where the limiter evened out the free surface (an avalanche), the material keeps the
        // state it has on the targets without the limiter: the fields are remapped onto those,
        // and carried over to the limited mesh with the mass kept (see `avalanche_fields`)
        let unlimited = if avalanches > 0 {
            let u = self.ale_targets_with(false).0;
            let mut qu = q.clone();
            ale::remap(&self.mesh, &self.x, &u, &mut qu, &self.outlet_face);
            Some((u, qu))
        } else {
            None
        };
        let rep = ale::remap(&self.mesh, &self.x, &target, &mut q, &self.outlet_face);
        ale::remap_velocity(&self.mesh, &self.x, &target, &mut self.v);
        self.advect_tracers(&target);
        if let Some((u, qu)) = unlimited {
            avalanche_fields(&self.mesh, &target, &u, &qu, &mut q);
        }
        self.x = target;
        for e in 0..ne {
            let vol = ale::element_volume(&self.mesh, &self.x, e);
            if q[e][0].is_finite() && vol > 0.0 {
                self.emass[e] = q[e][0].max(0.0) * vol;
                self.stress[e] = [q[e][1], q[e][2], q[e][3], q[e][4]];
                self.eps_p[e] = q[e][5];
            }
        }
        self.recompute_nodal_mass();
        if rep.mass_out > 0.0 {
            self.last_outflow_t = self.t;
        }
        self.mass_out += 2.0 * PI * rep.mass_out;
        self.max_courant = self.max_courant.max(rep.courant);
        if rep.courant > 0.5 {
            self.warn(format!("ALE remap Courant number {:.2} > 0.5: remap more often", rep.courant));
        }
    }

    /// Tracer points ride with the material: moved by the material displacement between remaps.
    fn advect_tracers(&mut self, _target: &[[f64; 2]]) {
        if self.tracers.is_empty() {
            return;
        }
        let dt_ale = self.dt * self.opts.ale_interval as f64;
        let grid = {
            let mut acc = VelocityAccumulator::new(
                self.mesh.nr.max(4),
                self.mesh.nz.max(4),
                self.scene.geometry.radius_m,
                self.scene.geometry.top_z(),
            );
            for (n, p) in self.x.iter().enumerate() {
                if self.mass[n] > 0.0 {
                    acc.add(p[0], p[1], self.v[n][0], self.v[n][1], self.mass[n]);
                }
            }
            acc.grid()
        };
        let (dr, dz) = (grid.r_max / grid.nr as f64, grid.z_max / grid.nz as f64);
        for p in self.tracers.iter_mut() {
            let ir = ((p[0] / dr) as usize).min(grid.nr - 1);
            let iz = ((p[1].max(0.0) / dz) as usize).min(grid.nz - 1);
            let k = iz * grid.nr + ir;
            if grid.v_r[k].is_finite() {
                p[0] = (p[0] + dt_ale * grid.v_r[k]).max(0.0);
                p[1] += dt_ale * grid.v_z[k];
            }
        }
        if let Some(c) = &self.mesh.cut {
            // a tracer carried into the insert by the interpolated velocity goes back onto its outline
            for p in self.tracers.iter_mut().filter(|p| c.outline.contains(**p)) {
                *p = c.outline.closest(*p).0;
            }
        }
        self.tracers.retain(|p| p[1] > 0.0);
    }

    fn seed_tracers(&mut self) {
        let g = &self.scene.geometry;
        let (nr, nz) = (8, 16);
        let top = g.surface_z();
        for j in 0..nz {
            for i in 0..nr {
                let z = (j as f64 + 0.5) / nz as f64 * top;
                let r = (i as f64 + 0.5) / nr as f64 * g.wall_radius_at(z);
                if !self.mesh.cut.as_ref().is_some_and(|c| c.outline.contains([r, z])) {
                    self.tracers.push([r, z]);
                }
            }
        }
    }

    /// Stage logic, checked every few steps.
    fn control(&mut self) {
        self.update_mass_scaling();
        let rho = self.scene.bulk.density();
        match self.phase {
            Phase::Filling { layer, since } => {
                let elapsed = self.t - since;
                let ramp = self.layer_ramp[layer];
                if elapsed < ramp {
                    return;
                }
                let (ke, el, _) = self.energies();
                if is_quasi_static(ke, el, self.opts.layer_ke_ratio) || elapsed > 6.0 * ramp {
                    if layer + 1 < self.layer_ramp.len() {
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
                    || elapsed > 20.0 * t1
                {
                    if elapsed > 20.0 * t1 {
                        self.warn(format!(
                            "storage ended by time before the kinetic-energy criterion (KE/E_el = {:.1e})",
                            ke / el.max(1e-300)
                        ));
                    }
                    let n = ((t1 / self.dt).ceil() as u64).clamp(50, 5000);
                    self.sample_wall();
                    self.capture = WallAverage::default();
                    self.phase = Phase::Capturing { until_step: self.steps + n };
                }
            }
            Phase::Capturing { until_step } => {
                if self.steps >= until_step {
                    self.wall_filling = self.capture.mean();
                    self.mass_total = 2.0 * PI * self.emass.iter().sum::<f64>();
                    if self.until_fraction <= 0.0 {
                        self.phase = Phase::Done;
                    } else {
                        self.open_outlet();
                    }
                }
            }
            Phase::Discharging { since } => {
                let frac = self.discharged_fraction();
                let z_surface_min = (0..=self.mesh.nr)
                    .map(|i| self.x[self.mesh.node(i, self.mesh.nz)][1])
                    .fold(f64::INFINITY, f64::min);
                if frac >= self.until_fraction {
                    self.finish();
                } else if !self.insert_has_room(z_surface_min) {
                    // the ALE map keeps the rows round the insert fixed; those above are squeezed
                    self.warn(format!(
                        "discharge stopped at {:.1} % discharged: the free surface came down to the insert ({:.2} m), which the FEM mesh cannot follow",
                        100.0 * frac,
                        z_surface_min
                    ));
                    self.finish();
                } else if self.t - since > self.opts.max_discharge_time_s {
                    self.warn(format!(
                        "discharge stopped after {:.0} s simulated at {:.1} % discharged",
                        self.opts.max_discharge_time_s,
                        100.0 * frac
                    ));
                    self.finish();
                } else if self.t - self.jam_check.0 >= 20.0 {
                    // jammed: less than 1 % of the free-fall arch's outflow over the last 20 s
                    let expected =
                        self.outlet.flux() * self.scene.bulk.density() * (self.t - self.jam_check.0);
                    if self.mass_out - self.jam_check.1 < 0.01 * expected {
                        self.warn(format!(
                            "outflow below 1 % of the free-fall arch rate for 20 s: the mesh holds an arch over the outlet (jammed) at {:.2} % discharged",
                            100.0 * frac
                        ));
                        self.finish();
                    }
                    self.jam_check = (self.t, self.mass_out);
                }
            }
            Phase::Done => {}
        }
    }

    fn open_outlet(&mut self) {
        self.outlet_open = true;
        if let Some((bc, sigma_c)) = cohesive_arch_span(&self.scene) {
            let d0 = self.scene.geometry.outlet_diameter();
            if bc > d0 {
                self.warn(format!(
                    "the bulk's cohesion {:.0} Pa can hold an arch over the outlet (Jenike: unconfined strength {:.1} kPa, critical outlet {:.2} m > {:.3} m): the continuum may jam",
                    self.scene.bulk.cohesion_pa,
                    1e-3 * sigma_c,
                    bc,
                    d0
                ));
            }
        }
        let mut r: Vec<f64> = (0..=self.mesh.nr)
            .map(|i| self.mesh.node(i, 0))
            .filter(|&n| self.role[n] & OUTLET != 0)
            .map(|n| self.x[n][0])
            .collect();
        if let Some(&rim) = (0..=self.mesh.nr)
            .map(|i| self.mesh.node(i, 0))
            .find(|&n| self.role[n] & OUTLET == 0)
            .map(|n| self.x[n][0])
            .as_ref()
        {
            r.push(rim);
        }
        self.outlet_scale = self.outlet.nodal_scale(&r) * self.opts.time_scaling.max(1e-6);
        // the smallest grid spacing at the outlet, vertical or radial
        let dr0 = self.mesh.xi[1] * self.scene.geometry.wall_radius_at(0.0);
        self.min_row_height = (self.mesh.z_ref[1] - self.mesh.z_ref[0]).min(dr0);
        let h = self.top_wall_z().max(1e-3);
        let c = self.wave_speed(self.scene.bulk.density());
        self.damping = self.opts.discharge_damping * critical_damping_rate(h, c);
        let z_fix = 0.25 * self.mesh.z_ref[self.mesh.nz];
        self.eulerian_rows = (0..self.mesh.nz).take_while(|&j| self.mesh.z_ref[j + 1] <= z_fix).count();
        if self.opts.disconnect_density_fraction > 0.0 {
            self.warn(format!(
                "elements below {:.0} % of the bulk density in the lowest {:.2} m carry no stress (disconnected granular state)",
                100.0 * self.opts.disconnect_density_fraction,
                self.mesh.z_ref[self.eulerian_rows]
            ));
        }
        if self.opts.free_fall_zone {
            // the Eulerian elements whose centroid lies below Oldal's arch z < δ D_e (1 − (2r/D_e)²),
            // and at least those on the outlet face
            let g = self.scene.geometry.clone();
            let (de, delta) = (self.outlet.effective_diameter, self.outlet.delta);
            let mut n = 0;
            for e in 0..self.quads.len() {
                let (i, j) = (e % self.mesh.nr, e / self.mesh.nr);
                let a = self.mesh.reference_position(&g, i, j);
                let b = self.mesh.reference_position(&g, i + 1, j + 1);
                let (rc, zc) = (0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]));
                let h = delta * de * (1.0 - (2.0 * rc / de.max(1e-12)).powi(2));
                self.free_fall[e] = (j == 0 && self.outlet_face[i]) || zc < h;
                n += self.free_fall[e] as usize;
            }
            self.warn(format!(
                "free-fall zone: {n} elements under the Oldal arch (apex {:.1} mm) over the outlet carry no stress",
                1e3 * delta * de
            ));
        }
        self.phase = Phase::Discharging { since: self.t };
        self.last_outflow_t = self.t;
        self.jam_check = (self.t, 0.0);
        self.discharge_series.push((0.0, 0.0));
        self.velocity_window_start = self.t;
        self.seed_tracers();
    }

    fn finish(&mut self) {
        if self.velocity_window.grid().v_r.iter().any(|v| v.is_finite()) {
            self.close_velocity_window();
        }
        self.phase = Phase::Done;
    }

    fn discharged_fraction(&self) -> f64 {
        if self.mass_total > 0.0 { self.mass_out / self.mass_total } else { 0.0 }
    }

    fn every_sample(&mut self) {
        self.sample_wall();
        match self.phase {
            Phase::Capturing { .. } => {
                self.capture.add(&self.wall_now.clone());
                self.insert_load_fill.0 += self.insert_load_now;
                self.insert_load_fill.1 += 1;
            }
            Phase::Discharging { since } => {
                self.discharge_avg.add(&self.wall_now.clone());
                self.insert_load_discharge.0 += self.insert_load_now;
                self.insert_load_discharge.1 += 1;
                self.discharge_series.push((self.t - since, self.mass_out));
                self.sample_velocity();
                if self.t - self.velocity_window_start >= self.opts.fcb_window_s {
                    self.close_velocity_window();
                }
            }
            _ => {}
        }
    }

    fn healthy(&mut self) -> bool {
        let nan = self.x.iter().chain(self.v.iter()).any(|p| !(p[0].is_finite() && p[1].is_finite()));
        // blow-up: speeds far beyond free fall over the silo's height, or a collapsed time step
        let h = self.scene.geometry.top_z().max(self.scene.geometry.radius_m);
        let v_cap = 20.0 * (2.0 * GRAVITY * h).sqrt() * self.opts.time_scaling.max(1.0);
        let fast = self.max_speed_estimate > v_cap;
        let collapsed = self.dt_limit > 0.0 && self.dt_limit < 1e-3 * self.dt_initial;
        let bad = nan || fast || collapsed;
        if nan {
            self.warn("the solution turned NaN/infinite: run stopped".to_string());
        } else if fast {
            self.warn(format!(
                "node speed {:.1} m/s > {v_cap:.0} m/s: the solution diverged, run stopped",
                self.max_speed_estimate
            ));
        } else if collapsed {
            self.warn(format!(
                "stable time step collapsed to {:.2e} s: the mesh is degenerate, run stopped",
                self.dt_limit
            ));
        }
        if bad {
            // what was averaged while the solution ran away is not a result
            if matches!(self.phase, Phase::Discharging { .. }) {
                self.discharge_avg = WallAverage::default();
                self.warn("discharge results dropped: the run diverged".to_string());
            }
            self.phase = Phase::Done;
        }
        if self.inverted > 0 {
            self.warn(format!("{} inverted element-steps (skipped): mesh distorted", self.inverted));
        }
        !bad
    }

    /// The current stage.
    pub fn stage(&self) -> Stage {
        match self.phase {
            Phase::Filling { .. } => Stage::Filling,
            Phase::Settling { .. } | Phase::Capturing { .. } => Stage::Storage,
            Phase::Discharging { .. } => Stage::Discharge,
            Phase::Done => Stage::Done,
        }
    }

    /// Runs until the end (for tests and the validation example).
    pub fn run_to_end(&mut self) {
        while !self.finished() {
            self.advance(Duration::from_secs(3600));
        }
    }

    /// Tracer points (r, z), m, advected with the flow since the outlet opened.
    pub fn tracers(&self) -> &[[f64; 2]] {
        &self.tracers
    }

    /// Positions and velocities of the nodes of row j (i = 0 … nr), for inspection.
    pub fn node_row(&self, j: usize) -> Vec<([f64; 2], [f64; 2])> {
        if j > self.mesh.nz {
            return Vec::new();
        }
        (0..=self.mesh.nr)
            .map(|i| {
                let n = self.mesh.node(i, j);
                (self.x[n], self.v[n])
            })
            .collect()
    }

    /// Density of the elements of row j, kg/m³, for inspection.
    pub fn density_row(&self, j: usize) -> Vec<f64> {
        (0..self.mesh.nr)
            .map(|i| {
                let e = self.mesh.element(i, j);
                self.emass[e] / ale::element_volume(&self.mesh, &self.x, e).max(1e-300)
            })
            .collect()
    }

    /// Number of elements in the mesh.
    pub fn elements(&self) -> usize {
        self.quads.len()
    }

    /// Mass in the mesh now, kg (full ring).
    pub fn mass_in_mesh(&self) -> f64 {
        2.0 * PI * self.emass.iter().zip(&self.active).filter(|(_, a)| **a).map(|(m, _)| m).sum::<f64>()
    }

    /// Stresses and positions of element centroids: (r, z, σ) for inspection and tests.
    pub fn element_states(&self) -> Vec<([f64; 2], Stress)> {
        (0..self.quads.len())
            .filter(|&e| self.active[e])
            .map(|e| {
                let (r, z) = self.coords(e);
                ([0.25 * r.iter().sum::<f64>(), 0.25 * z.iter().sum::<f64>()], self.stress[e])
            })
            .collect()
    }
}

impl Solver for FemSolver {
    fn advance(&mut self, budget: Duration) {
        if self.finished() {
            return;
        }
        let start = Instant::now();
        let steps0 = self.steps;
        const CONTROL_EVERY: u64 = 20;
        const SAMPLE_EVERY: u64 = 40;
        loop {
            self.step();
            if matches!(self.phase, Phase::Discharging { .. }) {
                // remap when the fastest node has moved `ale_fraction` of the bottom row height, or
                // after `ale_interval` × 10 steps
                self.ale_due += self.dt * self.max_speed_estimate;
                if self.ale_due >= self.opts.ale_fraction * self.min_row_height
                    || self.steps.is_multiple_of(10 * self.opts.ale_interval)
                {
                    self.ale_step();
                    self.ale_due = 0.0;
                }
            }
            if self.steps.is_multiple_of(SAMPLE_EVERY) {
                self.every_sample();
            }
            if self.steps.is_multiple_of(CONTROL_EVERY) {
                self.control();
                if self.steps.is_multiple_of(CONTROL_EVERY * 5) && !self.healthy() {
                    break;
                }
            }
            if self.finished() {
                self.healthy();
                break;
            }
            if self.steps.is_multiple_of(64) && start.elapsed() >= budget {
                break;
            }
        }
        let el = start.elapsed();
        self.wall_time += el;
        if el.as_secs_f64() > 0.0 {
            self.recent_rate = (self.steps - steps0) as f64 / el.as_secs_f64();
        }
    }

    fn snapshot(&self) -> Snapshot {
        let mut s = Snapshot::empty(Rung::Fem, &self.scene.name);
        s.stage = self.stage();
        s.time_s = self.t;
        s.steps = self.steps;
        s.wall_time_s = self.wall_time.as_secs_f64();
        s.steps_per_s = self.recent_rate;
        s.time_step_s = self.dt;
        s.discharged_fraction = self.discharged_fraction();
        s.mass_total_kg = if self.mass_total > 0.0 { self.mass_total } else { self.mass_in_mesh() };
        s.wall_now = self.wall_now.clone();
        s.wall_filling = self.wall_filling.clone();
        s.wall_discharge_avg = self.discharge_avg.mean();
        s.velocity = self.velocity.clone();
        let quads: Vec<[u32; 4]> = (0..self.quads.len())
            .filter(|&e| self.active[e])
            .map(|e| self.quads[e].map(|n| n as u32))
            .collect();
        let speed = (0..self.quads.len())
            .filter(|&e| self.active[e])
            .map(|e| {
                let q = self.quads[e];
                let (a, b) = q
                    .iter()
                    .fold((0.0, 0.0), |(a, b), &n| (a + 0.25 * self.v[n][0], b + 0.25 * self.v[n][1]));
                (a * a + b * b).sqrt()
            })
            .collect();
        s.material = Material::Mesh { nodes: self.x.clone(), quads, speed_m_s: speed };
        s.flow_channel = self.flow_channel.clone();
        s.fcb_wall_z_m = self.fcb_wall_z;
        s.discharge_series = self.discharge_series.clone();
        s.warnings = self.warnings.clone();
        if self.avalanche_count.get() > 0 {
            s.warnings.push(format!(
                "free surface steeper than the angle of repose ({:.0}°) evened out in {} of {} ALE remaps (mass-conserving avalanche)",
                self.scene.bulk.repose_angle(),
                self.avalanche_count.get(),
                self.remaps.max(self.avalanche_count.get())
            ));
        }
        if let Some(step) = self.opts.mass_scaling_step_s {
            s.warnings.push(format!(
                "selective mass scaling to a {step:.1e} s step (on request): up to {:.2} % added inertia on {} elements (gravity on the true mass)",
                100.0 * self.added_mass_max,
                self.scaled_elements_max
            ));
        }
        s.jammed = self.warnings.iter().any(|w| w.contains("jammed"));
        let wall = self.wall_time.as_secs_f64();
        let (ke, el, hg) = self.energies();
        let mut m = BTreeMap::new();
        m.insert("elements".to_string(), self.quads.len() as f64);
        m.insert("element_steps".to_string(), self.element_steps as f64);
        m.insert(
            "element_steps_per_s".to_string(),
            if wall > 0.0 { self.element_steps as f64 / wall } else { 0.0 },
        );
        m.insert("stagnant_volume_m3".to_string(), self.stagnant_volume);
        m.insert("rcv_reference_speed_m_s".to_string(), self.rcv_reference_speed);
        m.insert("rcv".to_string(), self.scene.numerics.rcv);
        m.insert("time_step_limit_s".to_string(), self.dt_limit);
        m.insert("time_step_safety".to_string(), self.safety);
        {
            // where the stable step is set: the element's (i, j), density and length
            let e = self.dt_element.min(self.quads.len() - 1);
            let (r, z) = self.coords(e);
            let k = Kinematics::of(&r, &z);
            m.insert("dt_element_i".to_string(), (e % self.mesh.nr) as f64);
            m.insert("dt_element_j".to_string(), (e / self.mesh.nr) as f64);
            m.insert("dt_element_density".to_string(), self.emass[e] / k.volume().max(1e-300));
            m.insert("dt_element_length_m".to_string(), k.characteristic_length(&r, &z));
            m.insert("dt_element_dkk".to_string(), self.dt_element_dkk);
        }
        m.insert("mass_scaling".to_string(), self.opts.mass_scaling);
        m.insert("added_mass_fraction_max".to_string(), self.added_mass_max);
        m.insert("kinetic_energy_j".to_string(), ke);
        m.insert("elastic_energy_j".to_string(), el);
        m.insert("hourglass_energy_ratio".to_string(), if el > 0.0 { hg / el } else { 0.0 });
        m.insert("mass_in_mesh_kg".to_string(), self.mass_in_mesh());
        m.insert("mass_out_kg".to_string(), self.mass_out);
        if self.mass_total > 0.0 {
            m.insert(
                "mass_balance_error".to_string(),
                (self.mass_in_mesh() + self.mass_out - self.mass_total) / self.mass_total,
            );
        }
        m.insert("remap_courant_max".to_string(), self.max_courant);
        m.insert("surface_avalanche_remaps".to_string(), self.avalanche_count.get() as f64);
        m.insert("ale_remaps".to_string(), self.remaps as f64);
        m.insert("inverted_element_steps".to_string(), self.inverted as f64);
        m.insert("tracers".to_string(), self.tracers.len() as f64);
        m.insert("disconnected_elements".to_string(), self.disconnected_now as f64);
        m.insert("support_load_n".to_string(), self.support_load_now);
        m.insert("weight_n".to_string(), 2.0 * PI * GRAVITY * self.emass.iter().sum::<f64>());
        if self.mesh.cut.is_some() {
            let mean = |(sum, n): (f64, u64)| if n > 0 { sum / n as f64 } else { f64::NAN };
            m.insert("insert_load_n".to_string(), self.insert_load_now);
            m.insert("insert_load_filling_n".to_string(), mean(self.insert_load_fill));
            m.insert("insert_load_discharge_n".to_string(), mean(self.insert_load_discharge));
        }
        m.insert("last_outflow_time_s".to_string(), self.last_outflow_t);
        m.insert(
            "free_fall_arch_rate_kg_s".to_string(),
            self.outlet.flux() * self.scene.bulk.density() * self.opts.time_scaling,
        );
        s.metrics = m;
        s
    }

    fn finished(&self) -> bool {
        matches!(self.phase, Phase::Done)
    }
}

/// The widest outlet a cohesive bulk solid can bridge and its unconfined yield strength, (m, Pa):
/// Jenike (1964, Utah Eng. Exp. Stn. Bull. 123) B_c = H(θ) σ_c / (ρ_b g) with H(θ) = 2 + θ/60
/// (θ the hopper half-angle in degrees, 0 for a flat floor), σ_c = 2c cos φ / (1 − sin φ) the
/// Mohr–Coulomb unconfined compressive strength. `None` without cohesion.
fn cohesive_arch_span(scene: &Scene) -> Option<(f64, f64)> {
    let b = &scene.bulk;
    if b.cohesion_pa <= 0.0 {
        return None;
    }
    let phi = b.friction_angle_deg.to_radians();
    let sigma_c = 2.0 * b.cohesion_pa * phi.cos() / (1.0 - phi.sin());
    let theta = scene.geometry.hopper_half_angle().unwrap_or(0.0);
    Some(((2.0 + theta / 60.0) * sigma_c / (b.density() * GRAVITY), sigma_c))
}

/// A surface avalanche in the remap: the fields `q` on the mesh `limited` (the ALE targets with
/// the free surface evened out to the angle of repose) are replaced by `qu`, the fields remapped
/// onto the targets without the limiter (`lagrangian`), so the columns the limiter raised or
/// lowered keep the density and stress the material has, and the density of the elements whose
/// volume the limiter changed is scaled by one factor so that the mass is that of `qu` exactly:
/// the material of the heights fills the pit without compacting or loosening.
fn avalanche_fields(
    mesh: &Mesh,
    limited: &[[f64; 2]],
    lagrangian: &[[f64; 2]],
    qu: &[[f64; ale::FIELDS]],
    q: &mut [[f64; ale::FIELDS]],
) {
    let ne = mesh.n_elements();
    let (mut m_u, mut m_l, mut m_changed) = (0.0, 0.0, 0.0);
    let mut changed = vec![false; ne];
    for e in 0..ne {
        let (vl, vu) = (ale::element_volume(mesh, limited, e), ale::element_volume(mesh, lagrangian, e));
        if !qu[e][0].is_finite() || vl <= 0.0 || vu <= 0.0 {
            continue;
        }
        q[e] = qu[e];
        m_u += qu[e][0] * vu;
        m_l += qu[e][0] * vl;
        if (vl - vu).abs() > 1e-12 * vu {
            changed[e] = true;
            m_changed += qu[e][0] * vl;
        }
    }
    if m_changed > 0.0 {
        let f = (1.0 + (m_u - m_l) / m_changed).max(0.0);
        for e in 0..ne {
            if changed[e] {
                q[e][0] *= f;
            }
        }
    }
}

/// Evens out a free-surface profile z(r) (nodes at radii `r`, axis first) wherever it is steeper
/// than the angle of repose: cohesionless grains avalanche down such a slope. Each too steep
/// segment moves its two nodes towards each other, the upper one down and the lower one up in the
/// inverse ratio of their volume weights ∫ N_i r dr, so the volume under the surface is kept; repeated
/// until no segment is steeper (or 200 sweeps). A crater one element wide at the axis otherwise
/// deepens without bound in the ALE targets and shears the thin axis column (the step collapse
/// near 10 % discharged). Returns the number of corrections.
fn limit_surface_slope(r: &[f64], z: &mut [f64], repose_deg: f64) -> u64 {
    let n = r.len();
    if n < 2 {
        return 0;
    }
    let tan = repose_deg.to_radians().tan();
    // the volume (per radian) a unit rise of node i adds under the piecewise-linear surface:
    // ∫ N_i r dr = [(r_i − r_{i−1})(r_{i−1} + 2 r_i) + (r_{i+1} − r_i)(2 r_i + r_{i+1})] / 6
    let area: Vec<f64> = (0..n)
        .map(|i| {
            let lo = if i == 0 { 0.0 } else { (r[i] - r[i - 1]) * (r[i - 1] + 2.0 * r[i]) };
            let hi = if i + 1 == n { 0.0 } else { (r[i + 1] - r[i]) * (2.0 * r[i] + r[i + 1]) };
            ((lo + hi) / 6.0).max(1e-15)
        })
        .collect();
    let mut count = 0;
    for _ in 0..200 {
        let mut changed = false;
        for i in 0..n - 1 {
            let dz = z[i + 1] - z[i];
            let max = tan * (r[i + 1] - r[i]);
            let excess = dz.abs() - max;
            if excess > 1e-9 * (1.0 + max) {
                let (hi, lo) = if dz > 0.0 { (i + 1, i) } else { (i, i + 1) };
                // A_hi δ_hi = A_lo δ_lo, δ_hi + δ_lo = excess
                let d_hi = excess * area[lo] / (area[hi] + area[lo]);
                z[hi] -= d_hi;
                z[lo] += excess - d_hi;
                changed = true;
                count += 1;
            }
        }
        if !changed {
            break;
        }
    }
    count
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{Resolution, resolve_preset};

    fn edinburgh_discharging() -> FemSolver {
        let scene = resolve_preset("edinburgh-flat").unwrap();
        let run = RunOptions { resolution: Some(Resolution::Coarse), until_fraction: 0.3 };
        let mut s = FemSolver::with_options(&scene, &run, FemOptions::default()).unwrap();
        s.open_outlet();
        s
    }

    /// A discharging flat-floored run refines the outlet to four elements across its radius, and
    /// the free-fall zone is the elements under Oldal's arch: all over the outlet, the outlet row
    /// among them, none above the arch's apex.
    #[test]
    fn the_free_fall_zone_is_the_elements_under_the_oldal_arch() {
        let s = edinburgh_discharging();
        let r_out = 0.5 * s.scene.geometry.outlet_diameter();
        assert!((s.mesh.xi[4] * s.scene.geometry.radius_m - r_out).abs() < 1e-12);
        let apex = s.outlet.delta * s.outlet.effective_diameter;
        let marked: Vec<usize> = (0..s.quads.len()).filter(|&e| s.free_fall[e]).collect();
        assert!(marked.len() >= 4, "{marked:?}");
        for i in 0..4 {
            assert!(s.free_fall[s.mesh.element(i, 0)]);
        }
        for &e in &marked {
            let (r, z) = s.coords(e);
            assert!(
                r.iter().all(|&r| r <= r_out + 1e-12) && z.iter().copied().fold(0.0, f64::max) < 2.0 * apex
            );
        }
        assert!(s.warnings.iter().any(|w| w.contains("free-fall zone")));
        assert!(s.warnings.iter().any(|w| w.contains("disconnected")));
    }

    /// Selective mass scaling, when requested, raises the stable step of the refined outlet mesh
    /// to the requested one by scaling only the inertia of the small elements: the true (gravity)
    /// mass is unchanged, the large elements keep their true inertia, and the result states the
    /// added-mass fraction. Without the request nothing is scaled.
    #[test]
    fn selective_mass_scaling_reaches_the_requested_step_on_the_small_elements_only() {
        let scene = resolve_preset("edinburgh-flat").unwrap();
        let run = RunOptions { resolution: Some(Resolution::Coarse), until_fraction: 0.3 };
        let plain = FemSolver::with_options(&scene, &run, FemOptions::default()).unwrap();
        let target = 3.0 * plain.dt_limit;
        let opts = FemOptions { mass_scaling_step_s: Some(target), ..FemOptions::default() };
        let mut s = FemSolver::with_options(&scene, &run, opts).unwrap();
        s.step();
        assert!(s.dt_limit >= 0.99 * target, "{} < {target}", s.dt_limit);
        let (m_true, m_plain): (f64, f64) = (s.mass.iter().sum(), plain.mass.iter().sum());
        assert!((m_true / m_plain - 1.0).abs() < 1e-12);
        assert!(s.imass.iter().sum::<f64>() > m_true);
        let scaled = s.mscale.iter().filter(|&&f| f > 1.0).count();
        assert!(scaled > 0 && scaled < s.active.iter().filter(|&&a| a).count());
        assert!(plain.mscale.iter().all(|&f| f == 1.0));
        let w = s.snapshot().warnings;
        assert!(w.iter().any(|w| w.contains("selective mass scaling")), "{w:?}");
        assert!(!plain.snapshot().warnings.iter().any(|w| w.contains("mass scaling")));
    }

    /// Regression: the step collapse near 10 % discharged of edinburgh-flat coarse. The refined
    /// outlet makes the axis column 5 mm wide up to the free surface; the centre line drains
    /// fastest, so the Lagrangian surface node on the axis sank into a one-element pit that the ALE
    /// targets kept (free-surface heights were taken as they were), the top elements of the axis
    /// column sheared, their characteristic length fell and the stable step shrank (6.9e-5 s to
    /// 2.8e-5 s, then "collapsed"). The targets now even out any surface slope steeper than the
    /// angle of repose, keeping the volume under the surface.
    #[test]
    fn a_pit_at_the_axis_of_the_free_surface_does_not_shear_the_axis_column() {
        let mut s = edinburgh_discharging();
        let (nr, nz) = (s.mesh.nr, s.mesh.nz);
        let top_axis = s.mesh.node(0, nz);
        s.x[top_axis][1] -= 0.05;
        let t = s.ale_targets();
        let tan = s.scene.bulk.repose_angle().to_radians().tan();
        let surf: Vec<[f64; 2]> = (0..=nr).map(|i| t[s.mesh.node(i, nz)]).collect();
        for w in surf.windows(2) {
            assert!((w[1][1] - w[0][1]).abs() <= tan * (w[1][0] - w[0][0]) * (1.0 + 1e-6) + 1e-9, "{w:?}");
        }
        // the pit's volume went to its neighbours: the mean surface height is the Lagrangian one
        let vol = |p: &[[f64; 2]]| -> f64 {
            p.windows(2).map(|w| 0.5 * (w[0][1] + w[1][1]) * (w[1][0].powi(2) - w[0][0].powi(2))).sum()
        };
        let lagr: Vec<[f64; 2]> = (0..=nr).map(|i| s.x[s.mesh.node(i, nz)]).collect();
        assert!((vol(&surf) / vol(&lagr) - 1.0).abs() < 2e-3, "{} vs {}", vol(&surf), vol(&lagr));
        // the top element of the axis column keeps (nearly) its width as characteristic length
        let q = s.quads[s.mesh.element(0, nz - 1)];
        let (r, z) = (q.map(|n| t[n][0]), q.map(|n| t[n][1]));
        let width = t[s.mesh.node(1, nz)][0];
        let le = Kinematics::of(&r, &z).characteristic_length(&r, &z);
        assert!(le > 0.9 * width, "L = {le} for a column {width} wide");
        assert!(s.snapshot().warnings.iter().any(|w| w.contains("angle of repose")));
        // the remap onto those targets moves the pit's neighbours' mass into it: mass conserved,
        // and the raised axis element keeps the bulk density instead of loosening
        let rho = s.scene.bulk.density();
        for e in 0..s.quads.len() {
            s.active[e] = true;
            s.emass[e] = rho * ale::element_volume(&s.mesh, &s.x, e);
        }
        let m0 = s.mass_in_mesh();
        s.ale_step();
        let m1 = s.mass_in_mesh() + s.mass_out;
        assert!((m1 / m0 - 1.0).abs() < 1e-12, "{m1} vs {m0}, out {}", s.mass_out);
        let d = s.density_row(nz - 1);
        assert!((d[0] / rho - 1.0).abs() < 0.05, "axis top density {} of {rho}", d[0]);
        assert!(d.iter().all(|&x| x > 0.9 * rho && x < 1.1 * rho), "{d:?}");
    }

    /// The slope limiter keeps the ring-area-weighted surface height and leaves a gentle
    /// surface alone.
    #[test]
    fn the_surface_slope_limiter_conserves_volume_and_leaves_gentle_slopes() {
        let r = [0.0, 0.005, 0.01, 0.02, 0.05, 0.1];
        let mut z = [3.0, 3.5, 3.5, 3.5, 3.52, 3.54];
        // ∫ z(r) r dr of the piecewise-linear profile
        let vol = |z: &[f64]| -> f64 {
            (0..r.len() - 1)
                .map(|i| {
                    (r[i + 1] - r[i]) * (z[i] * (2.0 * r[i] + r[i + 1]) + z[i + 1] * (r[i] + 2.0 * r[i + 1]))
                        / 6.0
                })
                .sum()
        };
        let v0 = vol(&z);
        assert!(limit_surface_slope(&r, &mut z, 35.0) > 0);
        let v1 = vol(&z);
        assert!((v1 / v0 - 1.0).abs() < 1e-12);
        let tan = 35f64.to_radians().tan();
        assert!(
            z.windows(2).zip(r.windows(2)).all(|(z, r)| (z[1] - z[0]).abs() <= tan * (r[1] - r[0]) + 1e-9)
        );
        let mut gentle = [3.5, 3.501, 3.502, 3.5, 3.49, 3.48];
        let before = gentle;
        assert_eq!(limit_surface_slope(&r, &mut gentle, 35.0), 0);
        assert_eq!(gentle, before);
    }

    /// Jenike's cohesive arching criterion: the León wheat's 2 kPa cohesion bridges its 0.35 m
    /// outlet (the FEM run jams), the Edinburgh sand's 1 Pa does not bridge 40 mm.
    #[test]
    fn the_cohesive_arch_criterion_flags_the_leon_cohesion_only() {
        let leon = resolve_preset("leon-wheat").unwrap();
        let (bc, sc) = cohesive_arch_span(&leon).unwrap();
        // σ_c = 2 · 2000 · cos 30.17° / (1 − sin 30.17°) = 6.95 kPa; B = (2 + 34.1/60) σ_c / γ
        assert!((sc - 6950.0).abs() < 20.0, "{sc}");
        assert!((bc - 2.568 * sc / 8397.0).abs() < 1e-2 && bc > 0.35, "{bc}");
        let ed = resolve_preset("edinburgh-flat").unwrap();
        assert!(cohesive_arch_span(&ed).unwrap().0 < 0.04);
    }

    /// Regression: corn-hopper jammed at once when the outlet opened. Its first row over the
    /// 25 mm outlet was 34 mm tall (a quarter of the largest row), the free-fall zone emptied it,
    /// and the 1.8 mm × 46 mm elements of the next row held as a plate over the outlet. A
    /// discharging hopper run now grades its rows from 0.2 outlet radii; a filling-only run keeps
    /// the coarse rows.
    #[test]
    fn a_discharging_hopper_mesh_starts_with_a_row_a_fraction_of_the_outlet_radius() {
        let scene = resolve_preset("corn-hopper").unwrap();
        let r_out = 0.5 * scene.geometry.outlet_diameter();
        let discharging = RunOptions { resolution: Some(Resolution::Coarse), until_fraction: 0.3 };
        let s = FemSolver::with_options(&scene, &discharging, FemOptions::default()).unwrap();
        // the grading's first step is the start height times the growth factor (1.35)
        assert!(s.mesh.z_ref[1] <= 0.3 * r_out, "{} m", s.mesh.z_ref[1]);
        let filling = RunOptions { resolution: Some(Resolution::Coarse), until_fraction: 0.0 };
        let f = FemSolver::with_options(&scene, &filling, FemOptions::default()).unwrap();
        assert!(f.mesh.z_ref[1] > r_out);
    }

    /// An element loosened below the disconnection density carries no stress during discharge;
    /// a dense one keeps its stress.
    #[test]
    fn a_loosened_element_carries_no_stress() {
        let mut s = edinburgh_discharging();
        for e in 0..s.quads.len() {
            s.active[e] = true;
            let (r, z) = s.coords(e);
            s.emass[e] = s.scene.bulk.density() * Kinematics::of(&r, &z).volume();
            s.stress[e] = [-1000.0, -2000.0, -1000.0, 0.0];
        }
        let (loose, dense) = (s.mesh.element(6, 5), s.mesh.element(7, 5));
        s.emass[loose] *= 0.5;
        s.recompute_nodal_mass();
        s.step();
        assert_eq!(s.stress[loose], [0.0; 4]);
        assert!(s.stress[dense][1] < -1000.0);
        assert!(s.disconnected_now >= 1);
    }
}
