//! `DemSetup`: everything a DEM run derives from its scene before the first step — the body
//! template at the level's coarse-graining, the contact laws at the level's moduli, the time step,
//! the body count and insertion volume, the walls and the system's parameters — with a warning for
//! each shortcut that biases a result.

use super::clump::BodyTemplate;
use super::contact::{ContactLaw, hertz_contact_time, rayleigh_time};
use super::filling::{InsertionVolume, LayeredFill, random_packing, slab_count};
use super::level;
use super::math::{Quat, V3};
use super::system::{ParticleSystem, SystemParams, Wedge};
use super::walls::{WallKind, WallSegment, blocked_by_insert};
use crate::scene::{Bottom, CoarseGrainOutlet, GRAVITY, ParticleMaterial, ParticleShape, Resolution, Scene};
use crate::solver::{RunOptions, SetupError};

/// Requested time steps above this fraction of the Rayleigh time are clamped to it (published silo
/// DEM uses 10–40 %, the León paper of docs/theory.md §5(c) 30 %; docs/numerics.md §2.3).
pub const MAX_RAYLEIGH_FRACTION: f64 = 0.4;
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
    /// The particle system's parameters: step, gravity, contact laws, the body template.
    pub params: SystemParams,
    /// The walls of revolution the bodies meet (the silo wall, the floor or hopper, the gate, the
    /// insert).
    pub walls: Vec<WallSegment>,
    /// Bodies in the modelled sector.
    pub count: usize,
    /// The volume above the bed the bodies are placed in before they fall.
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
    /// The outlet diameter the walls leave open, m: the scene's, or wider for a coarse grain
    /// (`level::modelled_outlet`).
    pub outlet_diameter_m: f64,
    /// Random seed of the filling (the scene's `numerics.seed`).
    pub seed: u64,
    /// The shortcuts of the setup that bias a result, in words.
    pub warnings: Vec<String>,
}

impl DemSetup {
    /// The setup of a run of `scene` at the level `opts.resolution` (or the scene's own); an
    /// error names the field that makes the scene unrunnable.
    pub fn from_scene(scene: &Scene, opts: &RunOptions) -> Result<DemSetup, SetupError> {
        let pm =
            scene.particles.as_ref().ok_or_else(|| SetupError::NoParticles { scene: scene.name.clone() })?;
        let g = &scene.geometry;
        let num = &scene.numerics;
        let mut warnings = Vec::new();
        // a stored solid's first guess is not a measured material: every result says so
        if let Some(why) = &pm.first_guess {
            warnings.push(format!("particles: {why}"));
        }
        let level = opts.resolution.unwrap_or(num.resolution);
        let base = body_template(scene, pm)?;
        // The level's shortcuts where the scene leaves them open (`level`): the sector, the
        // stiffness divisor and the coarse-graining factor.
        let sector_deg = level::sector_deg(num, level);
        let wedge = Wedge::from_degrees(sector_deg);
        if wedge.is_none() && sector_deg < 359.999 {
            warnings.push(format!("sector {sector_deg:.1}° does not divide 360°: running the full circle"));
        }
        let sector_fraction = wedge.map(|w| 1.0 / w.sectors as f64).unwrap_or(1.0);
        let level_reduction = level::stiffness_divisor(pm, level);
        let g_p = pm.shear_modulus_pa / level_reduction;
        let f = coarse_grain(scene, pm, &base, level, g_p, sector_fraction, &mut warnings);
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
        let dt = time_step(num.time_step_s, num.time_step_fraction, f, t_r, &mut warnings);
        // the outlet the bodies flow through: widened by a coarse grain's annulus (`level`)
        let outlet_d = level::modelled_outlet(scene, base.volume_equivalent_diameter(), f);
        if let Some(w) = wedge {
            warn_of_the_wedge_core(w, base.bounding_radius, f, outlet_d, &mut warnings);
        }
        let angle = wedge.map(|w| w.angle).unwrap_or(2.0 * std::f64::consts::PI);
        let b = template.bounding_radius;
        // Count: the preset's (full silo) or the bed of the fill height at a solid fraction of 0.6.
        let bodies = bodies_at(scene, pm, &base, f, sector_fraction).round().max(1.0);
        // refused before anything is allocated: a scene of fine grains in a large silo can ask for
        // more bodies than memory holds (each costs some hundreds of bytes with its contacts)
        if bodies > MAX_BODIES as f64 {
            return Err(SetupError::TooManyBodies {
                scene: scene.name.clone(),
                bodies,
                diameter_m: d_eq,
                coarse_grain: f,
                sector_deg: 360.0 * sector_fraction,
                cap: MAX_BODIES,
            });
        }
        let count = bodies as usize;
        let insertion =
            InsertionVolume::for_count(g.radius_m, angle, g.transition_z() + b, count, template.volume, b);
        if outlet_d < 6.0 * d_eq {
            warnings.push(format!(
                "outlet {:.1} mm is under six particle diameters ({:.2} d, d = {:.2} mm): expect arching",
                1e3 * outlet_d,
                outlet_d / d_eq,
                1e3 * d_eq
            ));
        }
        // Walls: the silo wall up to above the insertion volume (a virtual extension), the bottom.
        let wall_top = g.top_z().max(insertion.z_hi + 2.0 * b);
        let walls = silo_walls(g, wall_top, outlet_d);
        // Bodies a little below the outlet plane are in free fall: they leave and are counted.
        let catch_z = -2.5 * b;
        // Verlet skin: the cheapest per step measured here (spheres-200-30 90° wedge, 1 thread,
        // first 0.1 s of discharge: 0.8 b 3.37 M particle-steps/s against 2.95 M at 0.4 b; the
        // wheat clumps test nine sphere pairs per body pair and do best at 0.4 b).
        let skin = if template.is_sphere() { 0.8 * b } else { 0.4 * b };
        let (r_c, m) = (g.radius_m, 2.0 * b + skin);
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
            outlet_diameter_m: outlet_d,
            seed: num.seed,
            warnings,
        })
    }

    /// The number of the wall's height bands for this run's particles ([`wall_band_count`]).
    pub fn wall_band_count(&self, g: &crate::scene::Geometry) -> usize {
        wall_band_count(g, self.particle_diameter_m)
    }

    /// An empty system and the bodies that fill it: the random packing of the insertion volume,
    /// cut into slabs (`LayeredFill`; `layers` is the scene's `numerics.dem_fill_layers`, 0 for
    /// slabs of `filling::LAYER_SLAB_DIAMETERS`), and the number of bodies placed.
    pub fn build_system(&mut self, layers: u32) -> (ParticleSystem, LayeredFill, usize) {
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
        let sys = ParticleSystem::new(self.params.clone(), self.walls.clone());
        let spheres = self.params.template.is_sphere();
        let n = placed.len();
        let placed = placed.into_iter().map(|(p, q)| (p, if spheres { Quat::IDENTITY } else { q })).collect();
        let slabs = slab_count(layers, self.insertion.z_hi - self.insertion.z_lo, self.particle_diameter_m);
        (sys, LayeredFill::new(placed, &self.insertion, slabs, b), n)
    }
}

/// The scene's body at the real grain: a sphere, or a clump of 1 to 8 spheres.
fn body_template(scene: &Scene, pm: &ParticleMaterial) -> Result<BodyTemplate, SetupError> {
    Ok(match &pm.shape {
        ParticleShape::Sphere { radius_m } => BodyTemplate::sphere(*radius_m, pm.density_kg_m3),
        ParticleShape::Clump { spheres } => {
            if spheres.is_empty() || spheres.len() > 8 {
                return Err(SetupError::Clump { scene: scene.name.clone() });
            }
            BodyTemplate::clump(spheres, pm.density_kg_m3, 96)
        }
    })
}

/// Bodies of the modelled sector (`sector_fraction` of the circle) at coarse-graining `f`: the
/// scene's count (full silo), or its bed at a solid fraction of 0.6.
fn bodies_at(scene: &Scene, pm: &ParticleMaterial, base: &BodyTemplate, f: f64, sector_fraction: f64) -> f64 {
    let full = match pm.count {
        Some(c) => c as f64 / f.powi(3),
        None => scene.geometry.bed_volume() * 0.6 / (base.volume * f.powi(3)),
    };
    full * sector_fraction
}

/// The level's coarse-graining factor, chosen against the coarse level's budget from the bodies
/// and steps each factor would need to empty 80 % of the bed (a property of the scene, not of a
/// run's bound, so every coarse run of a scene models the same particles); warns when the
/// estimate is over budget and of the rate bias a coarse grain brings.
fn coarse_grain(
    scene: &Scene,
    pm: &ParticleMaterial,
    base: &BodyTemplate,
    level: Resolution,
    g_p: f64,
    sector_fraction: f64,
    warnings: &mut Vec<String>,
) -> f64 {
    let num = &scene.numerics;
    let t_r1 = rayleigh_time(base.min_radius(), pm.density_kg_m3, g_p, pm.poisson_ratio);
    let dt1 = num.time_step_s.unwrap_or(num.time_step_fraction * t_r1).min(MAX_RAYLEIGH_FRACTION * t_r1);
    let d1 = base.volume_equivalent_diameter();
    let cost_s = |f: f64| {
        let grain = (f * d1, level::modelled_outlet(scene, d1, f));
        let t = level::expected_body_time(scene, grain, level::BUDGET_FRACTION, None);
        bodies_at(scene, pm, base, f, sector_fraction) * t
            / (dt1 * f)
            / level::body_steps_per_s(base.centres.len())
    };
    let pace = |f: f64| {
        level::live_pace(bodies_at(scene, pm, base, f, sector_fraction), base.centres.len(), dt1 * f)
    };
    let outlet_diameters = |f: f64| level::modelled_outlet(scene, d1, f) / (f * d1);
    let f = level::coarse_grain(num, level, cost_s, pace, outlet_diameters);
    if level == Resolution::Live && pace(f) < level::LIVE_PACE {
        warnings.push(format!(
            "the live level's estimated pace is {:.2}× real time on {:.0} cores with the bed full, under its \
             {:.2}×",
            pace(f),
            level::LIVE_CORES,
            level::LIVE_PACE
        ));
    }
    if level == Resolution::Coarse && cost_s(f) > level::COARSE_BUDGET_S {
        warnings.push(format!(
            "the coarse level's estimate is {:.0} s of one core to discharge 80 %, over its {:.0} s budget",
            cost_s(f),
            level::COARSE_BUDGET_S
        ));
    }
    if f > 1.0 && num.coarse_grain_factor.is_none() && num.coarse_grain_outlet == CoarseGrainOutlet::Real {
        warnings.push(format!(
            "coarse-grained × {f:.1} to fit the coarse level's budget: Beverloo's empty annulus puts the \
             rate {:.0} % under the real grain's (run --resolution medium for real grains)",
            -100.0 * level::coarse_grain_rate_bias(scene.geometry.outlet_diameter(), d1, f)
        ));
    }
    f
}

/// The time step, s: the scene's fixed step (for its own grain, so × `f` for coarse bodies) or its
/// fraction of the Rayleigh time `t_r`, clamped to `MAX_RAYLEIGH_FRACTION` of it with a warning.
fn time_step(fixed_s: Option<f64>, fraction: f64, f: f64, t_r: f64, warnings: &mut Vec<String>) -> f64 {
    let dt = match fixed_s {
        Some(s) => s * f,
        None => fraction * t_r,
    };
    if dt > MAX_RAYLEIGH_FRACTION * t_r {
        warnings.push(format!(
            "time step {:.3e} s clamped to {:.0} % of the Rayleigh time ({:.3e} s)",
            dt,
            100.0 * MAX_RAYLEIGH_FRACTION,
            MAX_RAYLEIGH_FRACTION * t_r
        ));
        return MAX_RAYLEIGH_FRACTION * t_r;
    }
    dt
}

/// Warns when the wedge's empty core — a body of bounding radius `b` × `f` nearer the axis than
/// b f / sin(Θ/2) would overlap its own periodic images — blocks a quarter of the outlet radius
/// or more (expect a lower rate than the full circle's).
fn warn_of_the_wedge_core(w: Wedge, b: f64, f: f64, outlet_d: f64, warnings: &mut Vec<String>) {
    let core = 2.0 * b * f / (2.0 * (0.5 * w.angle).sin());
    if core > 0.25 * 0.5 * outlet_d {
        warnings.push(format!(
            "{:.0}° wedge: bodies cannot come within {:.1} mm of the axis (their own periodic images), \
             {:.0} % of the outlet radius; expect a lower discharge rate than the full circle",
            w.angle.to_degrees(),
            1e3 * core,
            100.0 * core / (0.5 * outlet_d)
        ));
    }
}

/// The silo's walls as segments swept about the axis: the cylinder up to `wall_top`, m, the
/// hopper or the flat floor round an outlet of diameter `outlet_d`, m (the modelled one:
/// `level::modelled_outlet`), the outlet gate, and the insert's outline (`scene::Insert`: the top
/// cone, then its flat underside or the CTC insert's truncated lower cone and the flat below it).
fn silo_walls(g: &crate::scene::Geometry, wall_top: f64, outlet_d: f64) -> Vec<WallSegment> {
    let (r_c, z_t, r_out) = (g.radius_m, g.transition_z(), 0.5 * outlet_d);
    let mut walls = vec![WallSegment::new(WallKind::Cylinder, [r_c, z_t], [r_c, wall_top])];
    match g.bottom {
        Bottom::Hopper { .. } => walls.push(WallSegment::new(WallKind::Hopper, [r_out, 0.0], [r_c, z_t])),
        Bottom::Flat { .. } => walls.push(WallSegment::new(WallKind::Floor, [r_out, 0.0], [r_c, 0.0])),
    }
    walls.push(WallSegment::new(WallKind::Gate, [0.0, 0.0], [r_out, 0.0]));
    if let Some(ins) = &g.insert {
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
    walls
}
