//! `DemSolver`: a scene's silo filled, stored and discharged with particles, reported through the
//! shared probes as a `Snapshot` for the full silo.

use std::time::{Duration, Instant};

use super::clump::BodyTemplate;
use super::contact::{ContactLaw, hertz_contact_time, rayleigh_time};
use super::filling::{InsertionVolume, random_packing};
use super::level;
use super::math::{Quat, QuatExt, V3, V3Ext};
use super::system::{OverlapStats, ParticleSystem, SystemParams, Wedge};
use super::walls::{WallKind, WallSegment, blocked_by_insert};
use crate::analytic::AnalyticModel;
use crate::probes::{
    JAMMED_SHARE, Outflow, OutflowWatch, THROTTLED_SHARE, VelocityAccumulator, WallAverage, WallBands,
    flow_channel, steady_rate,
};
use crate::scene::{Bottom, GRAVITY, ParticleShape, Resolution, Scene};
use crate::snapshot::{
    DemMetrics, EndReason, Material, ParticleDot, ParticleModel, Rung, RungMetrics, Snapshot, Stage,
    VelocityGrid, WallHistory, WallProfile,
};
use crate::solver::{RunOptions, Solver};

/// Requested time steps above this fraction of the Rayleigh time are clamped to it (published silo
/// DEM uses 10–40 %, the León paper of docs/theory.md §5(c) 30 %; docs/numerics.md §2.3).
pub const MAX_RAYLEIGH_FRACTION: f64 = 0.4;
/// The window over which the open outlet is judged jammed or throttled against Beverloo's rate
/// (`probes::OutflowWatch`), s: grains leave one by one, so a second with (almost) none is an
/// arch; the FEM's continuum needs 20 s (`fem::JAM_WINDOW_S`).
pub const JAM_WINDOW_S: f64 = 1.0;
/// Storage ends when the r.m.s. body speed falls below this fraction of √(g d).
pub const SETTLED_SPEED_RATIO: f64 = 0.01;
/// ... for this long without a break, s.
pub const SETTLED_FOR_S: f64 = 0.1;

/// The number of the wall's height bands for particles of diameter `d` (m): two diameters each,
/// 8 to 40 of them (the LIGGGHTS import bins its wall stresses into the same bands).
pub fn wall_band_count(g: &crate::scene::Geometry, d: f64) -> usize {
    ((g.top_z() / (2.0 * d)).round() as usize).clamp(8, 40)
}

/// The most bodies a DEM run may hold (about 1 GB with their contact lists); a scene that needs
/// more is refused with its estimate.
pub const MAX_BODIES: usize = 2_000_000;

/// Everything derived from a scene before the run: particles, laws, step, walls, volumes.
#[derive(Debug, Clone)]
pub struct DemSetup {
    pub params: SystemParams,
    pub walls: Vec<WallSegment>,
    /// Bodies in the modelled sector.
    pub count: usize,
    pub insertion: InsertionVolume,
    /// Coarse-graining factor f actually used (radius × f).
    pub coarse_grain: f64,
    /// Total stiffness reduction from the real material: the preset's stated reduction times the
    /// level's divisor (its moduli are the real ones divided by this).
    pub stiffness_reduction: f64,
    /// What this run divided the scene's shear moduli by (the level's divisor; 1 when the scene
    /// states its own reduction).
    pub moduli_divisor: f64,
    /// Rayleigh time of the (coarse) particles, s.
    pub rayleigh_time_s: f64,
    /// Modelled fraction of the full circle.
    pub sector_fraction: f64,
    /// Volume-equivalent particle diameter, m (coarse).
    pub particle_diameter_m: f64,
    pub seed: u64,
    pub warnings: Vec<String>,
}

impl DemSetup {
    pub fn from_scene(scene: &Scene, opts: &RunOptions) -> Result<DemSetup, String> {
        let pm = scene
            .particles
            .as_ref()
            .ok_or_else(|| format!("{}: scene has no [particles] section", scene.name))?;
        let g = &scene.geometry;
        let num = &scene.numerics;
        let mut warnings = Vec::new();
        let level = opts.resolution.unwrap_or(num.resolution);
        let base = match &pm.shape {
            ParticleShape::Sphere { radius_m } => BodyTemplate::sphere(*radius_m, pm.density_kg_m3),
            ParticleShape::Clump { spheres } => {
                if spheres.is_empty() || spheres.len() > 8 {
                    return Err(format!("{}: particles.shape: a clump needs 1 to 8 spheres", scene.name));
                }
                BodyTemplate::clump(spheres, pm.density_kg_m3, 96)
            }
        };
        // The level's shortcuts where the scene leaves them open (`level`): the sector, the
        // stiffness divisor, and the coarse-graining factor, the last chosen against the coarse
        // level's budget from the bodies and steps each factor would need to empty 80 % of the
        // bed (a property of the scene, not of this run's bound, so every coarse run of a scene
        // models the same particles).
        let sector_deg = level::sector_deg(num, level);
        let wedge = Wedge::from_degrees(sector_deg);
        if wedge.is_none() && sector_deg < 359.999 {
            warnings.push(format!("sector {sector_deg:.1}° does not divide 360°: running the full circle"));
        }
        let sector_fraction = wedge.map(|w| 1.0 / w.sectors as f64).unwrap_or(1.0);
        let level_reduction = level::stiffness_divisor(pm, level);
        let g_p = pm.shear_modulus_pa / level_reduction;
        let t_r1 = rayleigh_time(base.min_radius(), pm.density_kg_m3, g_p, pm.poisson_ratio);
        let dt1 = num.time_step_s.unwrap_or(num.time_step_fraction * t_r1).min(MAX_RAYLEIGH_FRACTION * t_r1);
        let bodies_at = |f: f64| match pm.count {
            Some(c) => c as f64 / f.powi(3),
            None => scene.geometry.bed_volume() * 0.6 / (base.volume * f.powi(3)),
        } * sector_fraction;
        let d1 = base.volume_equivalent_diameter();
        let cost_s = |f: f64| {
            let t = level::expected_simulated_time(scene, f * d1, level::BUDGET_FRACTION, None);
            bodies_at(f) * t / (dt1 * f) / level::body_steps_per_s(base.centres.len())
        };
        let f = level::coarse_grain(num, level, cost_s);
        if level == Resolution::Coarse && cost_s(f) > level::COARSE_BUDGET_S {
            warnings.push(format!(
                "the coarse level's estimate is {:.0} s of one core to discharge 80 %, over its {:.0} s budget",
                cost_s(f),
                level::COARSE_BUDGET_S
            ));
        }
        if f > 1.0 && num.coarse_grain_factor.is_none() {
            warnings.push(format!(
                "coarse-grained × {f:.1} to fit the coarse level's budget: Beverloo's empty annulus puts the \
                 rate {:.0} % under the real grain's (run --resolution medium for real grains)",
                -100.0 * level::coarse_grain_rate_bias(g.outlet_diameter(), d1, f)
            ));
        }
        // Coarse-graining by similarity (Thakur, Ooi & Ahmadian 2016, Powder Technol. 293:130;
        // Nasato et al. 2015, Procedia Eng. 102:1484): radius × f with the same density, moduli,
        // friction, rolling friction and restitution, so bulk density and the dimensionless contact
        // behaviour are kept; each coarse body stands for f³ real ones.
        let template = base.scaled(f);
        let d_eq = template.volume_equivalent_diameter();
        let g_w = pm.wall_shear_modulus_pa / level_reduction;
        let e_p = 2.0 * g_p * (1.0 + pm.poisson_ratio);
        let e_w = 2.0 * g_w * (1.0 + pm.wall_poisson_ratio);
        let pp = ContactLaw::new(e_p, pm.poisson_ratio, e_p, pm.poisson_ratio, &pm.particle_particle)
            .with_rolling(pm.rolling_model);
        let pw = ContactLaw::new(e_p, pm.poisson_ratio, e_w, pm.wall_poisson_ratio, &pm.particle_wall)
            .with_rolling(pm.rolling_model);
        let t_r = rayleigh_time(template.min_radius(), pm.density_kg_m3, g_p, pm.poisson_ratio);
        let mut dt = match num.time_step_s {
            // A preset's fixed step is for its own particle size; coarse bodies allow f times more.
            Some(s) => s * f,
            None => num.time_step_fraction * t_r,
        };
        if dt > MAX_RAYLEIGH_FRACTION * t_r {
            warnings.push(format!(
                "time step {:.3e} s clamped to {:.0} % of the Rayleigh time ({:.3e} s)",
                dt,
                100.0 * MAX_RAYLEIGH_FRACTION,
                MAX_RAYLEIGH_FRACTION * t_r
            ));
            dt = MAX_RAYLEIGH_FRACTION * t_r;
        }
        if let Some(w) = wedge {
            // A body nearer the axis than d / (2 sin(Θ/2)) would overlap its own periodic images, so
            // the wedge keeps an empty core there; it blocks part of the outlet when Θ is small.
            let core = 2.0 * base.bounding_radius * f / (2.0 * (0.5 * w.angle).sin());
            if core > 0.25 * 0.5 * g.outlet_diameter() {
                warnings.push(format!(
                    "{:.0}° wedge: bodies cannot come within {:.1} mm of the axis (their own periodic images), \
                     {:.0} % of the outlet radius; expect a lower discharge rate than the full circle",
                    w.angle.to_degrees(),
                    1e3 * core,
                    100.0 * core / (0.5 * g.outlet_diameter())
                ));
            }
        }
        let angle = wedge.map(|w| w.angle).unwrap_or(2.0 * std::f64::consts::PI);
        let b = template.bounding_radius;
        let (r_c, z_t, top) = (g.radius_m, g.transition_z(), g.top_z());
        let r_out = 0.5 * g.outlet_diameter();
        // Count: the preset's (full silo) or the bed of the fill height at a solid fraction of 0.6.
        let bodies = bodies_at(f).round().max(1.0);
        // refused before anything is allocated: a scene of fine grains in a large silo can ask for
        // more bodies than memory holds (each costs some hundreds of bytes with its contacts)
        if bodies > MAX_BODIES as f64 {
            return Err(format!(
                "{}: the DEM would need about {bodies:.2e} bodies, more than its cap of {MAX_BODIES:.0e}: \
                 coarse-grain the particles (numerics.coarse_grain_factor), run a wedge \
                 (numerics.sector_angle_deg) or fill less (geometry.fill_height_m)",
                scene.name
            ));
        }
        let count = bodies as usize;
        let insertion = InsertionVolume::for_count(r_c, angle, z_t + b, count, template.volume, b);
        if g.outlet_diameter() < 6.0 * d_eq {
            warnings.push(format!(
                "outlet {:.1} mm is under six particle diameters ({:.2} d, d = {:.2} mm): expect arching",
                1e3 * g.outlet_diameter(),
                g.outlet_diameter() / d_eq,
                1e3 * d_eq
            ));
        }
        // Walls: the silo wall up to above the insertion volume (a virtual extension), the bottom.
        let wall_top = top.max(insertion.z_hi + 2.0 * b);
        let mut walls = vec![WallSegment::new(WallKind::Cylinder, [r_c, z_t], [r_c, wall_top])];
        match g.bottom {
            Bottom::Hopper { .. } => walls.push(WallSegment::new(WallKind::Hopper, [r_out, 0.0], [r_c, z_t])),
            Bottom::Flat { .. } => walls.push(WallSegment::new(WallKind::Floor, [r_out, 0.0], [r_c, 0.0])),
        }
        walls.push(WallSegment::new(WallKind::Gate, [0.0, 0.0], [r_out, 0.0]));
        if let Some(ins) = &g.insert {
            // the insert's outline (`scene::Insert`): the top cone, then its flat underside or the
            // CTC insert's truncated lower cone and the flat below it
            let (rw, h) = (ins.radius(), ins.height_m);
            walls.push(WallSegment::new(WallKind::Insert, [0.0, ins.tip_z()], [rw, h]));
            match ins.lower_cone() {
                None => walls.push(WallSegment::new(WallKind::Insert, [0.0, h], [rw, h])),
                Some(c) => {
                    walls.push(WallSegment::new(WallKind::Insert, [rw, h], [c.radius_m, c.bottom_z]));
                    if c.radius_m > 0.0 {
                        walls.push(WallSegment::new(
                            WallKind::Insert,
                            [0.0, c.bottom_z],
                            [c.radius_m, c.bottom_z],
                        ));
                    }
                }
            }
        }
        // Bodies a little below the outlet plane are in free fall: they leave and are counted.
        let catch_z = -2.5 * b;
        // Verlet skin: the cheapest per step measured here (spheres-200-30 90° wedge, 1 thread,
        // first 0.1 s of discharge: 0.8 b 3.37 M particle-steps/s against 2.95 M at 0.4 b; the
        // wheat clumps test nine sphere pairs per body pair and do best at 0.4 b).
        let skin = if template.is_sphere() { 0.8 * b } else { 0.4 * b };
        let m = 2.0 * b + skin;
        let params = SystemParams {
            template: template.clone(),
            particle_particle: pp,
            particle_wall: pw,
            dt,
            gravity: V3::new(0.0, 0.0, -GRAVITY),
            skin,
            wedge,
            grid_lo: V3::new(-r_c - m, -r_c - m, catch_z - m),
            grid_hi: V3::new(r_c + m, r_c + m, wall_top + m),
            catch_z,
        };
        // Check the step against the Hertz collision time at the largest fall speed.
        let v_fall = (2.0 * GRAVITY * (insertion.z_hi - 0.0)).sqrt();
        let t_c = hertz_contact_time(0.5 * template.mass, 0.5 * template.min_radius(), pp.e_star, v_fall);
        if dt > t_c / 5.0 {
            warnings.push(format!(
                "time step {:.2e} s is over a fifth of the Hertz collision time at {:.1} m/s ({:.2e} s)",
                dt, v_fall, t_c
            ));
        }
        Ok(DemSetup {
            params,
            walls,
            count,
            insertion,
            coarse_grain: f,
            stiffness_reduction: pm.stiffness_reduction.max(1.0) * level_reduction,
            moduli_divisor: level_reduction,
            rayleigh_time_s: t_r,
            sector_fraction,
            particle_diameter_m: d_eq,
            seed: num.seed,
            warnings,
        })
    }

    /// The number of the wall's height bands for this run's particles ([`wall_band_count`]).
    pub fn wall_band_count(&self, g: &crate::scene::Geometry) -> usize {
        wall_band_count(g, self.particle_diameter_m)
    }

    /// A system filled with the scene's bodies at rest in the insertion volume.
    pub fn build_system(&mut self) -> ParticleSystem {
        let b = self.params.template.bounding_radius;
        // no body starts in or against the insert (the insertion volume holds it when the insert
        // stands in the cylinder): one placed inside was trapped there, pressed to 76 % of its radius
        let walls = &self.walls;
        let keep_out = |p: V3| blocked_by_insert(walls, p, b);
        let mut placed = random_packing(&self.insertion, b, self.count, self.seed, keep_out);
        // Random addition can fall a little short of the target fraction: make the volume taller.
        for _ in 0..6 {
            if placed.len() >= self.count {
                break;
            }
            self.insertion.z_hi += 0.15 * (self.insertion.z_hi - self.insertion.z_lo);
            placed = random_packing(&self.insertion, b, self.count, self.seed, keep_out);
        }
        for w in &mut self.walls {
            if w.kind == WallKind::Cylinder {
                w.b[1] = w.b[1].max(self.insertion.z_hi + 2.0 * b);
            }
        }
        self.params.grid_hi.z = self.params.grid_hi.z.max(self.insertion.z_hi + 4.0 * b);
        let mut sys = ParticleSystem::new(self.params.clone(), self.walls.clone());
        for (p, q) in placed {
            let q = if self.params.template.is_sphere() { Quat::IDENTITY } else { q };
            sys.add_body(p, q, V3::ZERO, V3::ZERO);
        }
        sys
    }
}

/// The particle rung on one scene.
pub struct DemSolver {
    setup: DemSetup,
    scene: Scene,
    sys: ParticleSystem,
    stage: Stage,
    until_fraction: f64,
    /// The run's bound on simulated discharge time, s after the gate opened.
    discharge_time_s: Option<f64>,
    /// Why the run ended.
    end: Option<EndReason>,
    /// Wall normal pressure through the discharge, binned in time.
    wall_history: WallHistory,
    /// Full-silo mass at the start, kg.
    mass_total: f64,
    sample_every: u64,
    pour_time: f64,
    storage_start: f64,
    discharge_start: Option<f64>,
    /// Whether the open outlet flows (jammed, throttled), against Beverloo's rate.
    outflow: OutflowWatch,
    /// Whether the outflow was reported throttled.
    throttle_warned: bool,
    series: Vec<(f64, f64)>,
    bands: WallBands,
    wall_now: WallProfile,
    wall_filling: Option<WallProfile>,
    wall_avg: WallAverage,
    vel_now: VelocityGrid,
    vel_avg: VelocityAccumulator,
    vel_avg_samples: usize,
    overlap: OverlapStats,
    overlap_max_seen: f64,
    bulk_density: Option<f64>,
    jammed: bool,
    finished: bool,
    warnings: Vec<String>,
    wall_time: Duration,
    steps_per_s: f64,
    ke_last: f64,
    settled_since: Option<f64>,
}

impl DemSolver {
    pub fn new(scene: &Scene, opts: &RunOptions) -> Result<DemSolver, String> {
        let mut setup = DemSetup::from_scene(scene, opts)?;
        let sys = setup.build_system();
        if sys.pos.len() < setup.count {
            return Err(format!(
                "{}: could place only {} of {} particles in the insertion volume",
                scene.name,
                sys.pos.len(),
                setup.count
            ));
        }
        let g = &scene.geometry;
        let mass_total = sys.pos.len() as f64 * setup.params.template.mass / setup.sector_fraction;
        let bands = WallBands::new(g, setup.wall_band_count(g), setup.sector_fraction);
        let (nr, nz) = velocity_grid_dims(scene);
        let sample_every = ((0.005 / setup.params.dt).round() as u64).max(1);
        let pour_time = (2.0 * (setup.insertion.z_hi - setup.insertion.z_lo) / GRAVITY).sqrt();
        let warnings = setup.warnings.clone();
        Ok(DemSolver {
            scene: scene.clone(),
            sys,
            stage: Stage::Filling,
            until_fraction: opts.until_fraction,
            discharge_time_s: opts.discharge_time_s,
            end: None,
            wall_history: WallHistory::default(),
            mass_total,
            sample_every,
            pour_time,
            storage_start: 0.0,
            discharge_start: None,
            outflow: OutflowWatch::new(JAM_WINDOW_S, AnalyticModel::new(scene).beverloo_kg_s),
            throttle_warned: false,
            series: Vec::new(),
            bands,
            wall_now: WallProfile::default(),
            wall_filling: None,
            wall_avg: WallAverage::default(),
            vel_now: VelocityGrid::default(),
            vel_avg: VelocityAccumulator::new(nr, nz, g.radius_m, g.top_z()),
            vel_avg_samples: 0,
            overlap: OverlapStats::default(),
            overlap_max_seen: 0.0,
            bulk_density: None,
            jammed: false,
            finished: false,
            warnings,
            wall_time: Duration::ZERO,
            steps_per_s: 0.0,
            ke_last: 0.0,
            settled_since: None,
            setup,
        })
    }

    pub fn setup(&self) -> &DemSetup {
        &self.setup
    }
    pub fn system(&self) -> &ParticleSystem {
        &self.sys
    }
    pub fn system_mut(&mut self) -> &mut ParticleSystem {
        &mut self.sys
    }
    pub fn stage(&self) -> Stage {
        self.stage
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
    pub fn discharge_series(&self) -> &[(f64, f64)] {
        &self.series
    }
    pub fn jammed(&self) -> bool {
        self.jammed
    }
    /// Discharged fraction of the full mass.
    pub fn discharged_fraction(&self) -> f64 {
        self.sys.caught_mass / self.setup.sector_fraction / self.mass_total
    }

    /// Runs one step and the stage logic.
    pub fn step(&mut self) {
        if self.finished {
            return;
        }
        let sample = self.sys.steps.is_multiple_of(self.sample_every);
        self.sys.sample = sample;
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
        let n = (0..self.sys.pos.len())
            .filter(|&i| {
                let p = self.sys.pos[i];
                self.sys.active[i] && p.z >= z0 && p.z <= z1 && p.x * p.x + p.y * p.y <= r_m * r_m
            })
            .count();
        let vol = std::f64::consts::PI * r_m * r_m * (z1 - z0) * self.setup.sector_fraction;
        n as f64 * self.setup.params.template.mass / vol
    }

    fn after_sample(&mut self) {
        let (hits, stats) = self.sys.sampled();
        self.bands.clear();
        for h in &hits {
            self.bands.add(h.z, h.normal, h.shear);
        }
        self.wall_now = self.bands.profile();
        self.overlap.sum_ratio += stats.sum_ratio;
        self.overlap.contacts += stats.contacts;
        self.overlap.max_ratio = stats.max_ratio;
        self.overlap_max_seen = self.overlap_max_seen.max(stats.max_ratio);
        let t = self.sys.time;
        let ke = self.sys.kinetic_energy();
        self.ke_last = ke;
        let (nr, nz) = velocity_grid_dims(&self.scene);
        let g = &self.scene.geometry;
        let mut acc = VelocityAccumulator::new(nr, nz, g.radius_m, g.top_z());
        for i in 0..self.sys.pos.len() {
            if !self.sys.active[i] {
                continue;
            }
            let (p, v) = (self.sys.pos[i], self.sys.vel[i]);
            let r = (p.x * p.x + p.y * p.y).sqrt();
            let v_r = if r > 0.0 { (p.x * v.x + p.y * v.y) / r } else { 0.0 };
            acc.add(r, p.z, v_r, v.z, 1.0);
            if self.stage == Stage::Discharge {
                self.vel_avg.add(r, p.z, v_r, v.z, 1.0);
            }
        }
        if self.stage == Stage::Discharge {
            self.vel_avg_samples += 1;
        }
        self.vel_now = acc.grid();
        let n = self.sys.len().max(1) as f64;
        let d = self.setup.particle_diameter_m;
        let v_settled = SETTLED_SPEED_RATIO * (GRAVITY * d).sqrt();
        match self.stage {
            Stage::Filling => {
                if t >= self.pour_time {
                    self.stage = Stage::Storage;
                    self.storage_start = t;
                }
            }
            Stage::Storage => {
                let v_rms = (2.0 * ke / (n * self.setup.params.template.mass)).sqrt();
                let waited = t - self.storage_start;
                if v_rms >= v_settled {
                    self.settled_since = None;
                } else if self.settled_since.is_none() {
                    self.settled_since = Some(t);
                }
                // Settled: below the threshold without a break for SETTLED_FOR_S.
                let settled = self.settled_since.is_some_and(|t0| t - t0 >= SETTLED_FOR_S);
                if settled || waited > 3.0 {
                    if v_rms >= v_settled {
                        self.warnings.push(format!(
                            "bed not settled after 3 s of storage (r.m.s. speed {v_rms:.2e} m/s): discharging anyway"
                        ));
                    }
                    self.bulk_density = Some(self.measure_bulk_density());
                    self.wall_filling = Some(self.wall_now.clone());
                    if self.until_fraction <= 0.0 {
                        self.stage = Stage::Done;
                        self.finished = true;
                        self.end = Some(EndReason::Stored);
                        return;
                    }
                    for w in &mut self.sys.walls {
                        if w.kind == WallKind::Gate {
                            w.active = false;
                        }
                    }
                    self.stage = Stage::Discharge;
                    self.discharge_start = Some(t);
                    self.series.push((0.0, 0.0));
                }
            }
            Stage::Discharge => {
                let t0 = self.discharge_start.unwrap_or(t);
                let out = self.sys.caught_mass / self.setup.sector_fraction;
                self.series.push((t - t0, out));
                if t - t0 > 0.2 {
                    self.wall_avg.add(&self.wall_now);
                }
                self.wall_history.add(t - t0, &self.wall_now);
                let frac = self.discharged_fraction();
                let outflow = self.outflow.observe(t - t0, out, frac);
                if frac >= self.until_fraction.min(1.0) - 1e-12 || self.sys.is_empty() {
                    self.stage = Stage::Done;
                    self.finished = true;
                    self.end = Some(if self.sys.is_empty() && frac < self.until_fraction - 1e-12 {
                        EndReason::ModelLimit
                    } else {
                        EndReason::Fraction
                    });
                } else if self.discharge_time_s.is_some_and(|d| t - t0 >= d) {
                    self.stage = Stage::Done;
                    self.finished = true;
                    self.end = Some(EndReason::DischargeTime);
                } else if let Outflow::Jammed { .. } | Outflow::Emptied = outflow {
                    let emptied = outflow == Outflow::Emptied;
                    self.end = Some(if emptied { EndReason::ModelLimit } else { EndReason::Jammed });
                    if !emptied {
                        self.jammed = true;
                        self.warnings.push(format!(
                            "jammed: outflow below {:.0} % of Beverloo's rate for {JAM_WINDOW_S} s at {:.1} % discharged (an arch over the outlet)",
                            100.0 * JAMMED_SHARE,
                            100.0 * frac
                        ));
                    }
                    self.stage = Stage::Done;
                    self.finished = true;
                } else if let Outflow::Throttled { share } = outflow
                    && !self.throttle_warned
                {
                    self.throttle_warned = true;
                    self.warnings.push(format!(
                        "outflow {:.1} % of Beverloo's rate over {JAM_WINDOW_S} s (under {:.0} %): something throttles the outlet (an insert close over it, or a partial arch) at {:.1} % discharged",
                        100.0 * share,
                        100.0 * THROTTLED_SHARE,
                        100.0 * frac
                    ));
                }
            }
            Stage::Done => {}
        }
    }

    /// Runs until the run is finished or `max_time_s` of simulated time has passed.
    pub fn run_to_end(&mut self, max_time_s: f64) {
        let start = Instant::now();
        let s0 = self.sys.steps;
        while !self.finished && self.sys.time < max_time_s {
            self.step();
        }
        self.account(start.elapsed(), self.sys.steps - s0);
    }

    fn account(&mut self, spent: Duration, steps: u64) {
        self.wall_time += spent;
        if spent.as_secs_f64() > 0.0 {
            self.steps_per_s = steps as f64 / spent.as_secs_f64();
        }
    }

    /// The steady discharge rate fit (20–80 % discharged), if there are enough samples.
    pub fn steady_rate(&self) -> Option<crate::probes::SteadyRate> {
        steady_rate(&self.series, self.mass_total, 0.2, 0.8)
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
        let s0 = self.sys.steps;
        loop {
            self.step();
            if self.finished || ((self.sys.steps - s0).is_multiple_of(8) && start.elapsed() >= budget) {
                break;
            }
        }
        self.account(start.elapsed(), self.sys.steps - s0);
    }

    fn snapshot(&self) -> Snapshot {
        let mut s = Snapshot::empty(Rung::Dem, &self.scene.name);
        s.stage = self.stage;
        s.time_s = self.sys.time;
        s.steps = self.sys.steps;
        s.wall_time_s = self.wall_time.as_secs_f64();
        s.steps_per_s = self.steps_per_s;
        s.time_step_s = self.setup.params.dt;
        s.discharged_fraction = self.discharged_fraction();
        s.mass_total_kg = self.mass_total;
        s.wall_now = self.wall_now.clone();
        s.wall_filling = self.wall_filling.clone();
        s.wall_discharge_avg = self.wall_avg.mean();
        s.wall_history = self.wall_history.clone();
        s.end = self.end;
        let grid = if self.vel_avg_samples > 0 { self.vel_avg.grid() } else { self.vel_now.clone() };
        let fc = flow_channel(&grid, self.scene.numerics.rcv, 1e-3);
        s.flow_channel = fc.boundary;
        s.fcb_wall_z_m = fc.wall_intersection_z;
        s.velocity = Some(grid);
        let r_dot = 0.5 * self.setup.particle_diameter_m;
        s.material = Material::Particles(
            (0..self.sys.pos.len())
                .filter(|&i| self.sys.active[i])
                .map(|i| {
                    let p = self.sys.pos[i];
                    ParticleDot {
                        r_m: (p.x * p.x + p.y * p.y).sqrt(),
                        z_m: p.z,
                        radius_m: r_dot,
                        speed_m_s: self.sys.vel[i].norm(),
                    }
                })
                .collect(),
        );
        s.discharge_series = self.series.clone();
        s.warnings = self.warnings.clone();
        let mean_overlap = if self.overlap.contacts > 0 {
            self.overlap.sum_ratio / self.overlap.contacts as f64
        } else {
            0.0
        };
        if mean_overlap > 0.01 || self.overlap_max_seen > 0.1 {
            s.warnings.push(format!(
                "overlap large for the reduced stiffness: mean {:.2} %, max {:.1} % of the radius",
                100.0 * mean_overlap,
                100.0 * self.overlap_max_seen
            ));
        }
        s.jammed = self.jammed;
        let n = self.sys.len() as f64;
        // where every inserted body is: in the silo (within its wall, above the catch plane), out
        // below the catch plane, or escaped elsewhere (through a wall: none should)
        let g = &self.scene.geometry;
        let reach = g.radius_m + 2.0 * self.setup.params.template.bounding_radius;
        let z_top = g.top_z().max(self.setup.insertion.z_hi) + reach;
        let (mut inside, mut escaped) = (0u64, 0u64);
        for (p, &on) in self.sys.pos.iter().zip(&self.sys.active) {
            if on {
                let r = (p.x * p.x + p.y * p.y).sqrt();
                if r <= reach && p.z >= self.setup.params.catch_z && p.z <= z_top {
                    inside += 1;
                } else {
                    escaped += 1;
                }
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
                bulk_density_kg_m3: self.bulk_density,
            },
            bodies_inserted: self.setup.count as u64,
            bodies_in_silo: inside,
            bodies_out: self.sys.caught,
            bodies_escaped: escaped,
            particles_full_silo: n / self.setup.sector_fraction,
            particle_steps_per_s: self.steps_per_s * n,
            mean_overlap_ratio: mean_overlap,
            max_overlap_ratio: self.overlap_max_seen,
            rayleigh_time_s: self.setup.rayleigh_time_s,
            time_step_rayleigh_fraction: self.setup.params.dt / self.setup.rayleigh_time_s,
            kinetic_energy_j: self.ke_last / self.setup.sector_fraction,
            neighbour_rebuilds: self.sys.rebuilds,
            discharge_rate_kg_s: fit.map(|f| f.rate_kg_s),
            r_squared: fit.map(|f| f.r_squared),
        }));
        s
    }

    fn finished(&self) -> bool {
        self.finished
    }

    fn time_s(&self) -> f64 {
        self.sys.time
    }

    /// Every sphere of every body in the modelled sector (a wedge's bodies only): its centre, its
    /// radius, its body's velocity (m/s) and id.
    fn field(&self) -> Option<crate::snapshot::FieldFrame> {
        use crate::snapshot::{FieldArray, FieldCells, FieldFrame};
        let t = &self.setup.params.template;
        let s = &self.sys;
        let bodies: Vec<usize> = (0..s.pos.len()).filter(|&i| s.active[i]).collect();
        let mut points = Vec::with_capacity(bodies.len() * t.centres.len());
        let (mut vel, mut radius, mut id) = (Vec::new(), Vec::new(), Vec::new());
        for &i in &bodies {
            for (c, r) in t.centres.iter().zip(&t.radii) {
                let p = s.pos[i] + s.quat[i].rotate(*c);
                points.push([p.x, p.y, p.z]);
                vel.extend([s.vel[i].x, s.vel[i].y, s.vel[i].z]);
                radius.push(*r);
                id.push(s.id[i] as f64);
            }
        }
        Some(FieldFrame {
            time_s: s.time,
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
