//! `FemSolver`: the explicit axisymmetric continuum rung — layered filling, storage to a
//! quasi-static state, discharge through the released outlet with uncoupled ALE — driving the
//! shared probes and filling a `Snapshot`.

use crate::snapshot::{WarningKind, Warnings};
use std::f64::consts::PI;
use std::time::{Duration, Instant};

use super::ale;
use super::element::Kinematics;
use super::filling::{critical_damping_rate, ramp_time};
use super::material::{DruckerPragerMaterial, Stress};
use super::mesh::Mesh;
use crate::scene::Scene;
use crate::snapshot::{EndReason, Snapshot, Stage};
use crate::solver::{RunOptions, SetupError, Solver};
use subcycle::Subcycles;

const AXIS: u8 = 1;
const WALL: u8 = 2;
const FLOOR: u8 = 4;
const OUTLET: u8 = 8;
/// On the insert's outline (rigid frictional contact).
const INSERT: u8 = 16;

mod ale_map;
mod boundaries;
mod counters;
mod discharge_record;
mod element_state;
mod nodal_mass;
mod node_state;
mod options;
mod probe_state;
mod sampling;
mod setup;
mod stages;
mod step;
mod step_constants;
mod subcycle;
#[cfg(test)]
mod tests;
mod tied_columns;
mod tracers;

use ale_map::AleRemapper;
use boundaries::Boundaries;
pub use counters::FemCounters;
use discharge_record::DischargeRecord;
use element_state::ElementState;
use node_state::NodeState;
pub use options::{FemOptionError, FemOptions};
use probe_state::ProbeState;

/// The most elements a FEM mesh may have (the fine Edinburgh mesh has 4 920); a scene that needs
/// more is refused with its count.
pub const MAX_ELEMENTS: usize = 100_000;

/// During discharge the rows in the lowest quarter of the mesh's reference height keep their
/// heights (Eulerian in z: the outlet's region, where the flow is fastest); those above stretch
/// to the free surface (see `ale_map`).
const EULERIAN_HEIGHT_FRACTION: f64 = 0.25;

/// The window over which the open outlet is judged jammed or throttled (`probes::OutflowWatch`),
/// s: the continuum's outflow comes in the bursts of its remaps, and a cavity ceiling can stand
/// for seconds before it falls, so the FEM waits 20 s where the DEM's grains need one.
pub const JAM_WINDOW_S: f64 = 20.0;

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
    /// The run's bound on simulated discharge time, s after the outlet opened.
    discharge_time_s: Option<f64>,
    /// Why the run ended (set with `Phase::Done`).
    end: Option<EndReason>,
    /// The probes' accumulators and their last readings (`sampling`).
    probes: ProbeState,
    mat: DruckerPragerMaterial,
    mesh: Mesh,
    /// The side wall, the floor, the outlet and the insert, and the nodes' contact with them.
    walls: Boundaries,
    /// The ALE remapper: when the next remap is due, the Eulerian rows, the largest Courant number.
    ale: AleRemapper,
    /// Fastest node of the solid (the outlet nodes left out) and fastest outlet node, m/s.
    max_speed_solid: f64,
    outlet_speed: f64,
    dt_initial: f64,
    quads: Vec<[usize; 4]>,
    // nodes
    /// The nodes: positions, velocities, forces, masses and roles.
    nodes: NodeState,
    // elements (per radian)
    /// The elements: their mass, material state and filling ramps.
    elements: ElementState,
    /// Whether an element over an emptied cell carries no stress (`FemOptions::ceiling_fraction`;
    /// set when the outlet opens, off for a cohesion that can arch over the outlet).
    ceilings_fall: bool,
    disconnected_now: u64,
    // state
    phase: Phase,
    t: f64,
    steps: u64,
    /// The numerical events counted so far.
    counters: FemCounters,
    dt: f64,
    dt_limit: f64,
    requested_dt: Option<f64>,
    safety: f64,
    damping: f64,
    wall_time: Duration,
    recent_rate: f64,
    /// The element that set the last stable step (for the diagnostics in the metrics).
    dt_element: usize,
    /// The mass out of the outlet and whether it flows.
    discharge: DischargeRecord,
    dt_element_dkk: f64,
    warnings: Warnings,
    tracers: Vec<tracers::Tracer>,
    /// When the tracers last moved, s.
    tracer_t: f64,
    /// Subcycling levels and the elements' held state (see `subcycle`).
    sub: Subcycles,
    /// The narrow columns tied into blocks above the outlet's converging flow (`tied_columns`).
    tied: tied_columns::TiedColumns,
}

impl FemSolver {
    /// Sets up the rung for a validated scene with the default numerical options.
    pub fn new(scene: &Scene, opts: &RunOptions) -> Result<FemSolver, SetupError> {
        Self::with_options(scene, opts, FemOptions::default())
    }

    /// Sets up the rung with explicit numerical options.
    pub fn with_options(
        scene: &Scene,
        run: &RunOptions,
        mut opts: FemOptions,
    ) -> Result<FemSolver, SetupError> {
        crate::scene::validate_scene(scene)?;
        // the free-fall zone is the imposed arch's: a free outlet finds its own stress-free zone
        if !scene.numerics.fem_outlet.rate_is_imposed() {
            opts.free_fall_zone = false;
        }
        let g = &scene.geometry;
        let layers = scene.numerics.fill_layers.max(1) as usize;
        let sizes = setup::mesh_sizes(scene, run, &opts);
        let mesh = setup::build_mesh(scene, sizes, layers)?;
        let mut warnings = Vec::new();
        let mat = setup::material(scene, &opts, &mut warnings);
        if let Some(c) = &mesh.cut {
            warnings.extend(c.outline.simplifications.iter().cloned());
        }
        let nodes = NodeState::at_reference(&mesh, g);
        let elements = ElementState::new(&mesh, &nodes.role, layers);
        let quads = (0..mesh.n_elements()).map(|e| mesh.quad(e)).collect();
        let safety = opts.safety.unwrap_or(scene.numerics.time_step_fraction).clamp(1e-3, 1.0);
        let subcycle_levels = setup::subcycle_levels(scene, &opts);
        let tied = setup::tie_columns(scene, run, &opts, &mesh, sizes, subcycle_levels, &mut warnings);
        let mut s = FemSolver {
            scene: scene.clone(),
            until_fraction: run.until_fraction,
            discharge_time_s: run.discharge_time_s,
            end: None,
            probes: ProbeState::new(mesh.nz + 1, ProbeState::velocity_grid_for(g, mesh.nr)),
            mat,
            walls: Boundaries::of(scene, mesh.cut.as_ref().map(|c| &c.outline)),
            ale: AleRemapper::new(scene.bulk.repose_angle()),
            max_speed_solid: 0.0,
            outlet_speed: 0.0,
            dt_initial: 0.0,
            quads,
            nodes,
            elements,
            ceilings_fall: false,
            disconnected_now: 0,
            phase: Phase::Filling { layer: 0, since: 0.0 },
            t: 0.0,
            steps: 0,
            counters: FemCounters::default(),
            dt: 0.0,
            dt_limit: 0.0,
            requested_dt: scene.numerics.time_step_s,
            safety,
            damping: 0.0,
            wall_time: Duration::ZERO,
            recent_rate: 0.0,
            dt_element: 0,
            discharge: DischargeRecord::new(),
            dt_element_dkk: 0.0,
            warnings: Warnings::notes(warnings, WarningKind::Setup),
            tracers: Vec::new(),
            tracer_t: 0.0,
            sub: Subcycles::new(subcycle_levels, mesh.n_elements()),
            tied,
            mesh,
            opts,
        };
        s.activate_layer(0);
        s.dt = s.stable_step_from_mesh();
        s.dt_initial = s.dt_limit;
        Ok(s)
    }

    fn wave_speed(&self, rho: f64) -> f64 {
        (self.mat.p_wave_modulus() / rho).sqrt()
    }

    /// The stable step of the current mesh at rest, s (before the first step).
    fn stable_step_from_mesh(&mut self) -> f64 {
        let rho = self.scene.bulk.density();
        let c = self.wave_speed(rho);
        let mut dt = f64::INFINITY;
        for e in 0..self.quads.len() {
            if !self.elements.active[e] {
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
                self.warn(
                    WarningKind::StepClamped,
                    format!(
                        "requested time step {req:.3e} s is above the stability limit {limit:.3e} s: clamped"
                    ),
                );
                limit
            }
            Some(req) => req,
            None => limit,
        }
    }

    fn warn(&mut self, kind: WarningKind, text: String) {
        self.warnings.raise(kind, text);
    }

    #[inline]
    fn coords(&self, e: usize) -> ([f64; 4], [f64; 4]) {
        quad_coords(self.quads[e], &self.nodes.x)
    }

    /// Activates filling layer k stress-free on top of the settled ones: its nodes are placed on
    /// the current top of the solid with their reference spacing.
    fn activate_layer(&mut self, k: usize) {
        let g = self.scene.geometry.clone();
        let (j0, j1) = (self.mesh.layer_rows[k], self.mesh.layer_rows[k + 1]);
        for j in (j0 + 1)..=j1 {
            for i in 0..=self.mesh.nr {
                let n = self.mesh.node(i, j);
                let base = self.nodes.x[self.mesh.node(i, j0)];
                let rb = self.mesh.reference_position(&g, i, j0);
                let rj = self.mesh.reference_position(&g, i, j);
                self.nodes.x[n] = [base[0] + rj[0] - rb[0], base[1] + rj[1] - rb[1]];
                if self.mesh.on_insert(i, j) || self.mesh.inside_insert(i, j) {
                    // the insert does not settle with the solid under it
                    self.nodes.x[n] = rj;
                }
                if i == self.mesh.nr {
                    self.nodes.x[n][0] = self.walls.side_wall().radius_at(self.nodes.x[n][1]);
                }
                self.nodes.v[n] = [0.0; 2];
            }
        }
        let rho = self.scene.bulk.density();
        for j in j0..j1 {
            for i in 0..self.mesh.nr {
                let e = self.mesh.element(i, j);
                if self.mesh.is_void(e) {
                    continue;
                }
                self.elements.active[e] = true;
                self.elements.stress[e] = [0.0; 4];
                self.elements.eps_p[e] = 0.0;
                self.elements.hg[e] = [0.0; 2];
                let (r, z) = self.coords(e);
                self.elements.emass[e] = rho * Kinematics::of(&r, &z).volume();
                // a new element sets the fine step until it has been updated once
                self.sub.t_last[e] = self.t;
                self.sub.dt_stable[e] = 0.0;
            }
        }
        self.reset_element_history(self.mesh.element(0, j0)..self.mesh.element(0, j1));
        self.recompute_nodal_mass();
        let height = self.nodes.x[self.mesh.node(0, j1)][1].max(1e-3);
        let c = self.wave_speed(rho);
        self.elements.layer_start[k] = self.t;
        self.elements.layer_ramp[k] = ramp_time(height, c).max(0.02);
        self.damping = critical_damping_rate(height, c);
        self.phase = Phase::Filling { layer: k, since: self.t };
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

    /// Simulated time since the first layer was placed, s.
    pub fn time_s(&self) -> f64 {
        self.t
    }

    /// Runs until the end (for tests and the validation example).
    pub fn run_to_end(&mut self) {
        while !self.finished() {
            self.advance(Duration::from_secs(3600));
        }
    }

    /// Positions and velocities of the nodes of row j (i = 0 … nr), for inspection.
    pub fn node_row(&self, j: usize) -> Vec<([f64; 2], [f64; 2])> {
        if j > self.mesh.nz {
            return Vec::new();
        }
        (0..=self.mesh.nr)
            .map(|i| {
                let n = self.mesh.node(i, j);
                (self.nodes.x[n], self.nodes.v[n])
            })
            .collect()
    }

    /// Density of the elements of row j, kg/m³, for inspection.
    pub fn density_row(&self, j: usize) -> Vec<f64> {
        (0..self.mesh.nr)
            .map(|i| {
                let e = self.mesh.element(i, j);
                self.elements.emass[e] / ale::element_volume(&self.mesh, &self.nodes.x, e).max(1e-300)
            })
            .collect()
    }

    /// Number of elements in the mesh.
    pub fn elements(&self) -> usize {
        self.quads.len()
    }

    /// The numerical events counted so far.
    pub fn counters(&self) -> &FemCounters {
        &self.counters
    }

    /// Mass in the mesh now, kg (full ring).
    pub fn mass_in_mesh(&self) -> f64 {
        2.0 * PI
            * self
                .elements
                .emass
                .iter()
                .zip(&self.elements.active)
                .filter(|(_, a)| **a)
                .map(|(m, _)| m)
                .sum::<f64>()
    }

    /// Stresses and positions of element centroids: (r, z, σ) for inspection and tests.
    pub fn element_states(&self) -> Vec<([f64; 2], Stress)> {
        (0..self.quads.len())
            .filter(|&e| self.elements.active[e])
            .map(|e| {
                let (r, z) = self.coords(e);
                ([0.25 * r.iter().sum::<f64>(), 0.25 * z.iter().sum::<f64>()], self.elements.stress[e])
            })
            .collect()
    }
}

/// The radii and heights of the four nodes `q` of a quadrilateral at the node positions `x`, m.
#[inline]
fn quad_coords(q: [usize; 4], x: &[[f64; 2]]) -> ([f64; 4], [f64; 4]) {
    ([x[q[0]][0], x[q[1]][0], x[q[2]][0], x[q[3]][0]], [x[q[0]][1], x[q[1]][1], x[q[2]][1], x[q[3]][1]])
}

/// Every this many ALE steps the whole mesh is remapped, the others remap only its Eulerian lower
/// part (see `FemSolver::ale_step_lower`).
const WHOLE_REMAP_EVERY: u64 = 8;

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
            let before = self.steps;
            self.step();
            // a diverging node is caught at once, before a remap spreads it over the mesh (the
            // full check below runs every hundred steps)
            if self.runaway_speed().is_some() {
                self.healthy();
                break;
            }
            // a (subcycled) step may take several fine steps: every `n` fine steps means each time
            // the count passes a multiple of n
            let after = self.steps;
            let passed = |n: u64| after / n > before / n;
            if matches!(self.phase, Phase::Discharging { .. }) {
                // remap when the fastest node of the solid has moved `ale_fraction` of the bottom
                // row height, when the outlet nodes (which fall at the prescribed free-fall speed
                // through the stress-free elements over the outlet) have moved a quarter of it (the
                // outlet face's remap Courant number), or after `ale_interval` × 10 steps
                let elapsed = self.dt * (self.steps - before) as f64;
                self.ale.add_travel(elapsed, self.max_speed_solid, self.outlet_speed);
                if self.ale.due(self.opts.ale_fraction) || passed(10 * self.opts.ale_interval) {
                    // the whole mesh every `WHOLE_REMAP_EVERY`-th time, else its Eulerian lower part
                    if self.counters.remaps().is_multiple_of(WHOLE_REMAP_EVERY) {
                        self.ale_step();
                    } else {
                        self.ale_step_lower();
                    }
                }
            }
            if passed(SAMPLE_EVERY) {
                self.every_sample();
            }
            if passed(CONTROL_EVERY) {
                self.control();
                if passed(CONTROL_EVERY * 5) && !self.healthy() {
                    break;
                }
            }
            if self.finished() {
                self.healthy();
                break;
            }
            if passed(64) && start.elapsed() >= budget {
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
        self.build_snapshot()
    }

    fn finished(&self) -> bool {
        matches!(self.phase, Phase::Done)
    }

    fn field(&self) -> Option<crate::snapshot::FieldFrame> {
        Some(self.field_frame())
    }

    fn time_s(&self) -> f64 {
        self.t
    }
}
