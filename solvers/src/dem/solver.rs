//! `DemSolver`: a scene's silo filled, stored and discharged with particles, reported through the
//! shared probes as a `Snapshot` for the full silo.

use std::time::{Duration, Instant};

use super::counters::DemCounters;
use super::filling::{LAYER_RELEASE_SPEED_RATIO, LayeredFill};
use super::math::{QuatExt, V3, V3Ext};
use super::probe_state::ProbeState;
use super::setup::DemSetup;
use super::system::ParticleSystem;
use crate::analytic::AnalyticModel;
use crate::probes::{
    JAMMED_SHARE, Outflow, OutflowWatch, SectionStress, THROTTLED_SHARE, VelocityAccumulator, WallBands,
    steady_rate,
};
use crate::scene::{GRAVITY, Scene};
use crate::snapshot::{
    DemMetrics, EndReason, Material, ParticleDot, ParticleModel, Rung, RungMetrics, Snapshot, Stage,
    WarningKind, Warnings,
};
use crate::solver::{RunOptions, SetupError, Solver};

/// The window over which the open outlet is judged jammed or throttled against Beverloo's rate
/// (`probes::OutflowWatch`), s: grains leave one by one, so a second with (almost) none is an
/// arch; the FEM's continuum needs 20 s (`fem::JAM_WINDOW_S`).
pub const JAM_WINDOW_S: f64 = 1.0;
/// Storage ends when the r.m.s. body speed falls below this fraction of √(g d).
pub const SETTLED_SPEED_RATIO: f64 = 0.01;
/// ... for this long without a break, s.
pub const SETTLED_FOR_S: f64 = 0.1;

/// Where a run stands in the silo's life: its stage, when the storage and the discharge began
/// (s simulated), since when the stored bed has been still, and whether and why it ended.
struct StageClock {
    stage: Stage,
    storage_start: f64,
    discharge_start: Option<f64>,
    /// Since when the bed's r.m.s. speed has stayed under the settled speed, s.
    settled_since: Option<f64>,
    finished: bool,
    /// Why the run ended.
    end: Option<EndReason>,
}

/// The bounds a run's options set: the discharged fraction (0: filling and storage only) and
/// the simulated discharge time, s after the gate opened.
struct RunBounds {
    until_fraction: f64,
    discharge_time_s: Option<f64>,
}

/// The discharge's outflow: mass out against time (s after the outlet opened, kg, full circle)
/// and the watch on it against Beverloo's rate (jammed, throttled).
struct OutflowRecord {
    series: Vec<(f64, f64)>,
    watch: OutflowWatch,
    /// Whether the outflow was reported throttled.
    throttle_warned: bool,
}

/// The run's cost: wall-clock time spent stepping, and the step rate of the last stretch, 1/s.
struct RunTiming {
    wall_time: Duration,
    steps_per_s: f64,
}

/// The particle rung on one scene.
pub struct DemSolver {
    setup: DemSetup,
    scene: Scene,
    sys: ParticleSystem,
    clock: StageClock,
    bounds: RunBounds,
    /// Full-silo mass at the start, kg.
    mass_total: f64,
    /// The probes sample every this many steps (5 ms of simulated time).
    sample_every: u64,
    /// The slabs of bodies still to pour, and when the pour has landed.
    fill: LayeredFill,
    outflow: OutflowRecord,
    /// The wall's, the section's, the overlaps' and the velocity's readings.
    probes: ProbeState,
    /// Settled bulk density, kg/m³, once storage has ended.
    bulk_density: Option<f64>,
    warnings: Warnings,
    timing: RunTiming,
}

impl DemSolver {
    /// A run of `scene` as `opts` asks, its bodies placed in the insertion volume; an error names
    /// what makes the scene unrunnable.
    pub fn new(scene: &Scene, opts: &RunOptions) -> Result<DemSolver, SetupError> {
        Self::from_setup(scene, opts, DemSetup::from_scene(scene, opts)?)
    }

    /// A run of `scene` from a setup made for it and changed by the caller (the calibration's
    /// heap pours a narrower stream onto a floor without wall).
    pub fn from_setup(
        scene: &Scene,
        opts: &RunOptions,
        mut setup: DemSetup,
    ) -> Result<DemSolver, SetupError> {
        let (mut sys, mut fill, placed) = setup.build_system(scene.numerics.dem_fill_layers);
        if placed < setup.count {
            return Err(SetupError::Placement { scene: scene.name.clone(), placed, wanted: setup.count });
        }
        if let Some(slab) = fill.release(0.0, true, None) {
            sys.counters_mut().layer_released();
            for (p, q) in slab {
                sys.add_body(p, q, V3::ZERO, V3::ZERO);
            }
        }
        let g = &scene.geometry;
        let mass_total = placed as f64 * setup.params.template.mass / setup.sector_fraction;
        let bands = WallBands::new(g, setup.wall_band_count(g), setup.sector_fraction);
        let (nr, nz) = velocity_grid_dims(scene);
        let sample_every = ((0.005 / setup.params.dt).round() as u64).max(1);
        let warnings = Warnings::notes(setup.warnings.clone(), WarningKind::Setup);
        Ok(DemSolver {
            scene: scene.clone(),
            sys,
            clock: StageClock {
                stage: Stage::Filling,
                storage_start: 0.0,
                discharge_start: None,
                settled_since: None,
                finished: false,
                end: None,
            },
            bounds: RunBounds {
                until_fraction: opts.until_fraction,
                discharge_time_s: opts.discharge_time_s,
            },
            mass_total,
            sample_every,
            fill,
            outflow: OutflowRecord {
                series: Vec::new(),
                watch: OutflowWatch::new(JAM_WINDOW_S, AnalyticModel::new(scene).beverloo_kg_s),
                throttle_warned: false,
            },
            probes: ProbeState::new(bands, VelocityAccumulator::new(nr, nz, g.radius_m, g.top_z())),
            bulk_density: None,
            warnings,
            timing: RunTiming { wall_time: Duration::ZERO, steps_per_s: 0.0 },
            setup,
        })
    }

    /// What the run derived from its scene.
    pub fn setup(&self) -> &DemSetup {
        &self.setup
    }
    /// The bodies and their state.
    pub fn system(&self) -> &ParticleSystem {
        &self.sys
    }
    /// The bodies and their state, handed over to be stepped or changed outside the stage logic
    /// (the calibration's tests after storage): the run ends with it.
    pub fn into_system(self) -> ParticleSystem {
        self.sys
    }
    /// The stage of the silo's life the run is in.
    pub fn stage(&self) -> Stage {
        self.clock.stage
    }
    /// What the run has counted: steps, neighbour-list builds, bodies added, the fill's layers,
    /// bodies caught below the outlet.
    pub fn counters(&self) -> &DemCounters {
        self.sys.counters()
    }
    /// Settled bulk density (kg/m³), once storage has ended.
    pub fn bulk_density(&self) -> Option<f64> {
        self.bulk_density
    }
    /// Kinetic energy (J, modelled sector) below which the bed counts as settled.
    pub fn settled_kinetic_energy(&self) -> f64 {
        let v = SETTLED_SPEED_RATIO * (GRAVITY * self.setup.particle_diameter_m).sqrt();
        0.5 * self.sys.len() as f64 * self.setup.params.template.mass * v * v
    }
    /// Mass out against time: (t s after the outlet opened, kg, full circle).
    pub fn discharge_series(&self) -> &[(f64, f64)] {
        &self.outflow.series
    }
    /// Discharged fraction of the full mass.
    pub fn discharged_fraction(&self) -> f64 {
        self.sys.caught_mass() / self.setup.sector_fraction / self.mass_total
    }

    /// Runs one step and the stage logic.
    pub fn step(&mut self) {
        if self.clock.finished {
            return;
        }
        let sample = self.sys.counters().steps().is_multiple_of(self.sample_every);
        self.sys.set_sampling(sample);
        self.sys.step();
        if sample {
            self.after_sample();
        }
    }

    /// Bulk density from the body centres in a measuring cylinder in the middle of the bed
    /// (r < R − 3d, z_t + 0.2 h … z_t + 0.7 h; the same probe as the LIGGGHTS deck), kg/m³.
    fn measure_bulk_density(&self) -> f64 {
        let g = &self.scene.geometry;
        let d = self.setup.particle_diameter_m;
        let r_m = g.radius_m - 3.0 * d;
        let (z0, z1) = (g.transition_z() + 0.2 * g.fill_height(), g.transition_z() + 0.7 * g.fill_height());
        let n = self
            .sys
            .bodies()
            .filter(|b| {
                let p = b.pos;
                p.z >= z0 && p.z <= z1 && p.x * p.x + p.y * p.y <= r_m * r_m
            })
            .count();
        let vol = std::f64::consts::PI * r_m * r_m * (z1 - z0) * self.setup.sector_fraction;
        n as f64 * self.setup.params.template.mass / vol
    }

    /// After each sampling step: the wall's band profile, the overlap statistics and the velocity
    /// field read off the particles, then the stage's own test — the end of the pour, the bed at
    /// rest (the outlet opens), the discharge's bounds, a jam or a throttled outlet.
    fn after_sample(&mut self) {
        let ke = self.take_samples();
        let t = self.sys.time();
        match self.clock.stage {
            Stage::Filling => {
                let n = self.sys.len().max(1) as f64;
                let v_rms = (2.0 * ke / (n * self.setup.params.template.mass)).sqrt();
                let calm =
                    v_rms < LAYER_RELEASE_SPEED_RATIO * (GRAVITY * self.setup.particle_diameter_m).sqrt();
                if self.fill.pending() > 0 {
                    let bed_top = self.sys.bodies().map(|b| b.pos.z).fold(f64::NEG_INFINITY, f64::max);
                    if let Some(slab) = self.fill.release(t, calm, Some(bed_top)) {
                        self.sys.counters_mut().layer_released();
                        for (p, q) in slab {
                            self.sys.add_body(p, q, V3::ZERO, V3::ZERO);
                        }
                    }
                } else if self.fill.landed(t) {
                    self.clock.stage = Stage::Storage;
                    self.clock.storage_start = t;
                }
            }
            Stage::Storage => self.storage_sample(t, ke),
            Stage::Discharge => self.discharge_sample(t),
            Stage::Done => {}
        }
    }

    /// Reads the sampled wall contacts into the band profile, the overlaps into their statistics
    /// and the particles' velocities into the velocity grid (and the discharge's average);
    /// returns the kinetic energy, J.
    fn take_samples(&mut self) -> f64 {
        let (hits, stats) = self.sys.sampled();
        let ke = self.sys.kinetic_energy();
        let (nr, nz) = velocity_grid_dims(&self.scene);
        let g = &self.scene.geometry;
        let grid = VelocityAccumulator::new(nr, nz, g.radius_m, g.top_z());
        let discharging = self.clock.stage == Stage::Discharge;
        self.probes.take_sample(&hits, stats, ke, self.sys.bodies(), grid, discharging);
        ke
    }

    /// A sample of the storage: once the bed has been at rest for `SETTLED_FOR_S` (or after 3 s),
    /// the bulk density and the filling's wall profile are taken and the gate opens (or the run
    /// ends, for a run to storage only).
    fn storage_sample(&mut self, t: f64, ke: f64) {
        let n = self.sys.len().max(1) as f64;
        let d = self.setup.particle_diameter_m;
        let v_settled = SETTLED_SPEED_RATIO * (GRAVITY * d).sqrt();
        let v_rms = (2.0 * ke / (n * self.setup.params.template.mass)).sqrt();
        let waited = t - self.clock.storage_start;
        if v_rms >= v_settled {
            self.clock.settled_since = None;
        } else if self.clock.settled_since.is_none() {
            self.clock.settled_since = Some(t);
        }
        // Settled: below the threshold without a break for SETTLED_FOR_S.
        let settled = self.clock.settled_since.is_some_and(|t0| t - t0 >= SETTLED_FOR_S);
        if settled || waited > 3.0 {
            if v_rms >= v_settled {
                self.warnings.raise(WarningKind::BedNotSettled, format!(
                    "bed not settled after 3 s of storage (r.m.s. speed {v_rms:.2e} m/s): discharging anyway"
                ));
            }
            self.bulk_density = Some(self.measure_bulk_density());
            let section = self.section_stress();
            self.probes.end_storage(&self.scene.geometry, &section);
            if self.bounds.until_fraction <= 0.0 {
                self.clock.stage = Stage::Done;
                self.clock.finished = true;
                self.clock.end = Some(EndReason::Stored);
                return;
            }
            self.sys.open_gate();
            self.clock.stage = Stage::Discharge;
            self.clock.discharge_start = Some(t);
            self.outflow.series.push((0.0, 0.0));
        }
    }

    /// A sample of the discharge: the outflow series and the wall's averages, then the run's
    /// bounds (fraction, simulated time), a jammed or emptied outlet, a throttled one (a warning).
    fn discharge_sample(&mut self, t: f64) {
        let t0 = self.clock.discharge_start.unwrap_or(t);
        let out = self.sys.caught_mass() / self.setup.sector_fraction;
        self.outflow.series.push((t - t0, out));
        let section = ProbeState::averages_due(t - t0).then(|| self.section_stress());
        self.probes.add_discharge_sample(t - t0, section.as_deref());
        let frac = self.discharged_fraction();
        let outflow = self.outflow.watch.observe(t - t0, out, frac);
        if frac >= self.bounds.until_fraction.min(1.0) - 1e-12 || self.sys.is_empty() {
            self.clock.stage = Stage::Done;
            self.clock.finished = true;
            self.clock.end = Some(if self.sys.is_empty() && frac < self.bounds.until_fraction - 1e-12 {
                EndReason::ModelLimit
            } else {
                EndReason::Fraction
            });
        } else if self.bounds.discharge_time_s.is_some_and(|d| t - t0 >= d) {
            self.clock.stage = Stage::Done;
            self.clock.finished = true;
            self.clock.end = Some(EndReason::DischargeTime);
        } else if let Outflow::Jammed { .. } | Outflow::Emptied = outflow {
            let emptied = outflow == Outflow::Emptied;
            self.clock.end = Some(if emptied { EndReason::ModelLimit } else { EndReason::Jammed });
            if !emptied {
                self.warnings.raise(WarningKind::Jammed, format!(
                    "jammed: outflow below {:.0} % of Beverloo's rate for {JAM_WINDOW_S} s at {:.1} % discharged (an arch over the outlet)",
                    100.0 * JAMMED_SHARE,
                    100.0 * frac
                ));
            }
            self.clock.stage = Stage::Done;
            self.clock.finished = true;
        } else if let Outflow::Throttled { share } = outflow
            && !self.outflow.throttle_warned
        {
            self.outflow.throttle_warned = true;
            self.warnings.raise(WarningKind::Throttled, format!(
                "outflow {:.1} % of Beverloo's rate over {JAM_WINDOW_S} s (under {:.0} %): something throttles the outlet (an insert close over it, or a partial arch) at {:.1} % discharged",
                100.0 * share,
                100.0 * THROTTLED_SHARE,
                100.0 * frac
            ));
        }
    }

    /// The section's mean vertical stress now, in the wall profile's bands.
    fn section_stress(&self) -> Vec<crate::probes::SectionSample> {
        let g = &self.scene.geometry;
        let mut section = SectionStress::new(g, self.setup.wall_band_count(g), self.setup.sector_fraction);
        self.sys.add_vertical_stress(&mut section);
        section.profile()
    }

    /// Runs until the run is finished or `max_time_s` of simulated time has passed.
    pub fn run_to_end(&mut self, max_time_s: f64) {
        let start = Instant::now();
        let s0 = self.sys.counters().steps();
        while !self.clock.finished && self.sys.time() < max_time_s {
            self.step();
        }
        self.account(start.elapsed(), self.sys.counters().steps() - s0);
    }

    fn account(&mut self, spent: Duration, steps: u64) {
        self.timing.wall_time += spent;
        if spent.as_secs_f64() > 0.0 {
            self.timing.steps_per_s = steps as f64 / spent.as_secs_f64();
        }
    }

    /// The steady discharge rate fit (20–80 % discharged), if there are enough samples.
    pub fn steady_rate(&self) -> Option<crate::probes::SteadyRate> {
        steady_rate(&self.outflow.series, self.mass_total, 0.2, 0.8)
    }
}

fn velocity_grid_dims(scene: &Scene) -> (usize, usize) {
    let g = &scene.geometry;
    let nr = 20;
    let nz = ((nr as f64 * g.top_z() / g.radius_m).round() as usize).clamp(4, 400);
    (nr, nz)
}

impl Solver for DemSolver {
    fn advance(&mut self, budget: Duration) {
        let start = Instant::now();
        let s0 = self.sys.counters().steps();
        loop {
            self.step();
            if self.clock.finished
                || ((self.sys.counters().steps() - s0).is_multiple_of(8) && start.elapsed() >= budget)
            {
                break;
            }
        }
        self.account(start.elapsed(), self.sys.counters().steps() - s0);
    }

    fn snapshot(&self) -> Snapshot {
        let mut s = Snapshot::empty(Rung::Dem, &self.scene.name);
        s.stage = self.clock.stage;
        s.time_s = self.sys.time();
        s.steps = self.sys.counters().steps();
        s.wall_time_s = self.timing.wall_time.as_secs_f64();
        s.steps_per_s = self.timing.steps_per_s;
        s.time_step_s = self.setup.params.dt;
        s.discharged_fraction = self.discharged_fraction();
        s.mass_total_kg = self.mass_total;
        let stagnant_volume_m3 =
            self.probes.write_snapshot(&mut s, &self.scene.geometry, self.scene.numerics.rcv);
        s.end = self.clock.end;
        let r_dot = 0.5 * self.setup.particle_diameter_m;
        s.material = Material::Particles(
            self.sys
                .bodies()
                .map(|b| ParticleDot {
                    r_m: (b.pos.x * b.pos.x + b.pos.y * b.pos.y).sqrt(),
                    z_m: b.pos.z,
                    radius_m: r_dot,
                    speed_m_s: b.vel.norm(),
                })
                .collect(),
        );
        s.discharge_series = self.outflow.series.clone();
        s.warnings = self.warnings.clone();
        let mean_overlap = self.probes.mean_overlap();
        if mean_overlap > 0.01 || self.probes.overlap_max_seen() > 0.1 {
            s.warnings.raise(
                WarningKind::OverlapLarge,
                format!(
                    "overlap large for the reduced stiffness: mean {:.2} %, max {:.1} % of the radius",
                    100.0 * mean_overlap,
                    100.0 * self.probes.overlap_max_seen()
                ),
            );
        }
        let n = self.sys.len() as f64;
        // where every inserted body is: in the silo (within its wall, above the catch plane), out
        // below the catch plane, or escaped elsewhere (through a wall: none should)
        let g = &self.scene.geometry;
        let reach = g.radius_m + 2.0 * self.setup.params.template.bounding_radius;
        let z_top = g.top_z().max(self.setup.insertion.z_hi) + reach;
        let (mut inside, mut escaped) = (0u64, 0u64);
        for p in self.sys.bodies().map(|b| b.pos) {
            let r = (p.x * p.x + p.y * p.y).sqrt();
            if r <= reach && p.z >= self.setup.params.catch_z && p.z <= z_top {
                inside += 1;
            } else {
                escaped += 1;
            }
        }
        let fit = self.steady_rate();
        s.metrics = RungMetrics::Dem(Box::new(DemMetrics {
            model: ParticleModel {
                particles: self.sys.len() as u64,
                particle_diameter_m: self.setup.particle_diameter_m,
                coarse_grain_factor: self.setup.coarse_grain,
                stiffness_reduction: self.setup.stiffness_reduction,
                sector_angle_deg: 360.0 * self.setup.sector_fraction,
                outlet_diameter_m: self.setup.outlet_diameter_m,
                bulk_density_kg_m3: self.bulk_density,
            },
            bodies_inserted: self.setup.count as u64,
            bodies_in_silo: inside,
            bodies_out: self.sys.counters().bodies_caught(),
            bodies_escaped: escaped,
            particles_full_silo: n / self.setup.sector_fraction,
            particle_steps_per_s: self.timing.steps_per_s * n,
            mean_overlap_ratio: mean_overlap,
            max_overlap_ratio: self.probes.overlap_max_seen(),
            rayleigh_time_s: self.setup.rayleigh_time_s,
            time_step_rayleigh_fraction: self.setup.params.dt / self.setup.rayleigh_time_s,
            kinetic_energy_j: self.probes.ke_last() / self.setup.sector_fraction,
            neighbour_rebuilds: self.sys.counters().rebuilds(),
            stagnant_volume_m3,
            discharge_rate_kg_s: fit.map(|f| f.rate_kg_s),
            r_squared: fit.map(|f| f.r_squared),
        }));
        s
    }

    fn finished(&self) -> bool {
        self.clock.finished
    }

    fn time_s(&self) -> f64 {
        self.sys.time()
    }

    /// Every sphere of every body in the modelled sector (a wedge's bodies only): its centre, its
    /// radius, its body's velocity (m/s) and id.
    fn field(&self) -> Option<crate::snapshot::FieldFrame> {
        use crate::snapshot::{FieldArray, FieldCells, FieldFrame};
        let t = &self.setup.params.template;
        let s = &self.sys;
        let mut points = Vec::with_capacity(s.len() * t.centres.len());
        let (mut vel, mut radius, mut id) = (Vec::new(), Vec::new(), Vec::new());
        for b in s.bodies() {
            for (c, r) in t.centres.iter().zip(&t.radii) {
                let p = b.pos + b.quat.rotate(*c);
                points.push([p.x, p.y, p.z]);
                vel.extend([b.vel.x, b.vel.y, b.vel.z]);
                radius.push(*r);
                id.push(b.id as f64);
            }
        }
        Some(FieldFrame {
            time_s: s.time(),
            points,
            cells: FieldCells::Points,
            point_data: vec![
                FieldArray { name: "velocity", components: 3, values: vel },
                FieldArray { name: "radius", components: 1, values: radius },
                FieldArray { name: "body_id", components: 1, values: id },
            ],
            cell_data: vec![],
        })
    }
}
