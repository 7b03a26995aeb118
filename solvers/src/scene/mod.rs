//! `Scene`: the silo, its bulk solid, its particles and the numerics, as read from a preset TOML.
//!
//! Every rung (analytic, FEM, DEM) reads a `Scene`. Units are SI throughout (m, Pa, N/m³, kg/m³,
//! degrees for angles as they appear in the papers). Heights `z` are measured up from the outlet
//! plane: the flat floor of a flat-bottomed silo, or the outlet (the truncated hopper tip) of a
//! hopper silo.

mod calibration;
pub mod drucker_prager;
pub mod insert_edit;
mod load;
pub mod new_scene;
mod presets;
pub mod silo_edit;
pub mod solid_edit;
pub mod stored_solids;
mod validate;

pub use calibration::Calibration;
pub use load::{
    SceneError, load_scene, parse_scene, preset_catalogue, preset_names, resolve_preset, set_scene_field,
};

/// Checks an edited scene by the same rules as a loaded one (the first problem found).
pub fn validate_scene(scene: &Scene) -> Result<(), SceneError> {
    validate::validate(scene)
}

use serde::{Deserialize, Serialize};

/// EN 1991-4 (4.7): mean lateral pressure ratio K_m = 1.1 (1 − sin φ_im), φ in degrees — the bulk's
/// K when the scene gives none.
pub fn k_from_friction(phi_deg: f64) -> f64 {
    1.1 * (1.0 - phi_deg.to_radians().sin())
}

/// A whole silo scene: geometry, materials, measurement levels and numerics.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// Short name (the preset's file stem).
    pub name: String,
    /// One line a student can read: what silo this is.
    pub description: String,
    /// The paper or source the parameters come from.
    #[serde(default)]
    pub source: String,
    /// The silo's shape and size.
    pub geometry: Geometry,
    /// The bulk solid as a continuum.
    pub bulk: BulkMaterial,
    /// Particle material for the DEM rung (optional: analytic and FEM scenes may omit it).
    #[serde(default)]
    pub particles: Option<ParticleMaterial>,
    /// The silo wall as a structure (optional: only needed for wall membrane stresses).
    #[serde(default)]
    pub wall: Option<Wall>,
    /// Named measurement levels (pressure cells), heights above the outlet plane.
    #[serde(default)]
    pub levels: Vec<Level>,
    #[serde(default)]
    /// Resolution, time step and the other numerical settings (defaults when the table is absent).
    pub numerics: Numerics,
    /// Where the `[bulk]` values came from when `siloscope calibrate` derived them from the
    /// `[particles]` (absent for a scene whose bulk values are given).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub calibration: Option<Calibration>,
}

/// Silo geometry: a vertical cylinder over a flat floor or a conical hopper, with an optional insert.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Geometry {
    /// Cylinder (vertical-walled section) internal radius, m.
    pub radius_m: f64,
    /// Height of the vertical-walled section, m (from the transition, or the floor, to the top).
    pub cylinder_height_m: f64,
    /// Height of the level-filled solid above the transition (or the floor), m.
    /// Defaults to the cylinder height (silo full to the brim).
    #[serde(default)]
    pub fill_height_m: Option<f64>,
    /// The silo's bottom: a flat floor or a conical hopper, each with its outlet.
    pub bottom: Bottom,
    #[serde(default)]
    /// A flow-correcting insert above the outlet (none by default).
    pub insert: Option<Insert>,
}

/// The bottom of the silo.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum Bottom {
    /// A flat floor with a central circular outlet.
    Flat {
        /// Outlet diameter, m.
        outlet_diameter_m: f64,
    },
    /// A conical hopper with a central circular outlet at its (truncated) tip.
    Hopper {
        /// Hopper apex half-angle measured from the vertical, degrees (EN 1991-4 β).
        half_angle_deg: f64,
        /// Outlet diameter, m.
        outlet_diameter_m: f64,
    },
}

/// Shape of a flow-correcting insert, with what that shape needs besides the widest section and
/// the top cone.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum InsertKind {
    /// An inverted cone: a conical roof with its widest section at the bottom (flat below).
    InvertedCone,
    /// Cone top over a truncated-cone bottom (CTC, the corn silo's, docs/theory.md §5(b)): a double
    /// cone whose lower cone is cut off at `bottom_diameter_m`.
    ConeTopTruncatedBottom {
        /// Inclination of the lower cone's surface to the horizontal, degrees (0–90).
        bottom_angle_deg: f64,
        /// Diameter of the lower cone's flat underside, m (0: a full cone to a point; a scene file
        /// may leave it out).
        bottom_diameter_m: f64,
    },
}

/// A centred, axisymmetric flow-correcting insert. A scene file writes it as one table: `kind`,
/// the fields below, and a CTC insert's `bottom_angle_deg` (required) and `bottom_diameter_m`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "load::InsertFields", into = "load::InsertFields")]
pub struct Insert {
    /// Shape of the insert, with what that shape needs.
    pub kind: InsertKind,
    /// Diameter of the widest section, m.
    pub diameter_m: f64,
    /// Height of the widest section above the outlet plane, m.
    pub height_m: f64,
    /// Inclination of the upper cone surface to the horizontal, degrees.
    pub top_angle_deg: f64,
}

/// The bulk solid as a continuum (for the analytic and FEM rungs).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BulkMaterial {
    /// Bulk unit weight γ, N/m³. Give this or `density_kg_m3`.
    #[serde(default)]
    pub unit_weight_n_m3: Option<f64>,
    /// Bulk density ρ_b, kg/m³. Give this or `unit_weight_n_m3`.
    #[serde(default)]
    pub density_kg_m3: Option<f64>,
    /// Young's modulus E, Pa.
    pub youngs_modulus_pa: f64,
    /// Poisson's ratio ν.
    pub poisson_ratio: f64,
    /// Angle of internal friction φ_i (Mohr–Coulomb), degrees.
    pub friction_angle_deg: f64,
    /// Dilation angle ψ (Drucker–Prager, in the p–q plane), degrees.
    #[serde(default)]
    pub dilation_angle_deg: f64,
    /// Cohesion c, Pa (a small value keeps the DP apex regular).
    #[serde(default)]
    pub cohesion_pa: f64,
    /// Lateral pressure ratio K for filling; default EN 1991-4 (4.7): K = 1.1 (1 − sin φ_i).
    #[serde(default)]
    pub lateral_pressure_ratio: Option<f64>,
    /// Lateral pressure ratio during discharge, if the source gives one (the León wheat,
    /// docs/theory.md §5(c): 0.724).
    #[serde(default)]
    pub lateral_pressure_ratio_discharge: Option<f64>,
    /// Wall friction coefficient μ on the vertical wall during filling and storage.
    pub wall_friction_filling: f64,
    /// Wall friction coefficient μ on the vertical wall during discharge.
    pub wall_friction_discharge: f64,
    /// Slip speed v_c, m/s, of a cylinder wall friction that decays with the solid's sliding
    /// speed v along it during discharge, μ = μ_d + (μ_f − μ_d) exp(−v / v_c), μ_f the filling's
    /// and μ_d the discharge's value (Abaqus' "exponential decay" friction; Oden & Martins 1985,
    /// *Comput. Methods Appl. Mech. Eng.* 52:527), so that where the solid sticks to the wall it
    /// keeps its filling friction and where it slides it has the discharge's: 0–100 (default:
    /// 1e-4; a stuck node of the FEM does not move along the wall at all, so any v_c from 1e-5 to
    /// 1e-3 gives the same run, docs/validation.md F13). 0 switches the whole wall to μ_d when
    /// the outlet opens. FEM only; no effect where μ_f = μ_d.
    #[serde(default = "default_wall_friction_decay")]
    pub wall_friction_decay_m_s: f64,
    /// Wall friction coefficient on the hopper wall; defaults to `wall_friction_filling`.
    #[serde(default)]
    pub hopper_wall_friction: Option<f64>,
    /// Angle of repose φ_r, degrees; defaults to φ_i (EN 1991-4 squat-silo surface).
    #[serde(default)]
    pub repose_angle_deg: Option<f64>,
    /// Representative grain diameter, m (Beverloo / Oldal; volume-equivalent for clumps).
    pub grain_diameter_m: f64,
    /// EN 1991-4 Annex E patch load reference factor C_op (wheat 0.5, maize 0.9, sand 0.4).
    #[serde(default)]
    pub patch_load_factor: Option<f64>,
    /// A stored solid of EN 1991-4 Table E.1 (`siloscope materials`: "maize", "wheat", …) that
    /// gives every value above the file does not state (`stored_solids::fill_bulk`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub solid: Option<String>,
    /// The wall's surface category for the solid's wall friction, EN 1991-4 Table 4.1 (default
    /// D2, smooth steel; only with `solid`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wall_type: Option<stored_solids::WallType>,
}

impl BulkMaterial {
    /// Unit weight γ, N/m³ (γ = ρ_b g when only the density is given).
    pub fn unit_weight(&self) -> f64 {
        match (self.unit_weight_n_m3, self.density_kg_m3) {
            (Some(g), _) => g,
            (None, Some(rho)) => rho * GRAVITY,
            (None, None) => f64::NAN,
        }
    }
    /// Bulk density ρ_b, kg/m³.
    pub fn density(&self) -> f64 {
        match (self.density_kg_m3, self.unit_weight_n_m3) {
            (Some(rho), _) => rho,
            (None, Some(g)) => g / GRAVITY,
            (None, None) => f64::NAN,
        }
    }
    /// Lateral pressure ratio K for filling.
    pub fn k_filling(&self) -> f64 {
        self.lateral_pressure_ratio.unwrap_or_else(|| k_from_friction(self.friction_angle_deg))
    }
    /// Hopper wall friction coefficient μ_h.
    pub fn mu_hopper(&self) -> f64 {
        self.hopper_wall_friction.unwrap_or(self.wall_friction_filling)
    }
    /// Angle of repose, degrees.
    pub fn repose_angle(&self) -> f64 {
        self.repose_angle_deg.unwrap_or(self.friction_angle_deg)
    }
}

fn default_wall_friction_decay() -> f64 {
    1e-4
}

/// Standard gravity, m/s².
pub const GRAVITY: f64 = 9.81;

/// One sphere of a particle: centre (x, y, z) in the particle's frame and radius, all in m.
pub type ClumpSphere = [f64; 4];

/// Particle shape for the DEM rung.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum ParticleShape {
    /// A single sphere.
    Sphere {
        /// Sphere radius, m.
        radius_m: f64,
    },
    /// A rigid multi-sphere clump, spheres given as `[x, y, z, r]` in m.
    Clump {
        /// The clump's spheres in its own frame, m.
        spheres: Vec<ClumpSphere>,
    },
}

/// Contact parameters of one pair (particle–particle or particle–wall).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactPair {
    /// Coefficient of restitution e (0, 1].
    pub restitution: f64,
    /// Coefficient of sliding (static) friction μ_s.
    pub sliding_friction: f64,
    /// Coefficient of rolling friction μ_r.
    pub rolling_friction: f64,
}

/// Particle material for the DEM rung.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParticleMaterial {
    /// Shape of one particle: a sphere or a rigid clump of spheres.
    pub shape: ParticleShape,
    /// Particle (solid) density, kg/m³.
    pub density_kg_m3: f64,
    /// Particle shear modulus G, Pa.
    pub shear_modulus_pa: f64,
    /// Particle Poisson's ratio ν.
    pub poisson_ratio: f64,
    /// Wall shear modulus G, Pa.
    pub wall_shear_modulus_pa: f64,
    /// Wall Poisson's ratio ν.
    pub wall_poisson_ratio: f64,
    /// Contact parameters between two particles.
    pub particle_particle: ContactPair,
    /// Contact parameters between a particle and the wall.
    pub particle_wall: ContactPair,
    /// Number of particles to fill with (before any wedge reduction).
    #[serde(default)]
    pub count: Option<u64>,
    /// Factor by which the moduli above are already reduced from the real material (1 = real).
    #[serde(default = "one")]
    pub stiffness_reduction: f64,
    /// Rolling resistance model (default the constant directional torque of EDEM and LIGGGHTS
    /// `cdt`, which the EDEM papers of docs/theory.md §5(c)–(d) and the LIGGGHTS comparison use).
    #[serde(default)]
    pub rolling_model: RollingModel,
    /// Why these values are a first guess rather than a calibrated material (set by the loader
    /// for a stored solid without `[particles]`: `stored_solids::first_guess_particles`); the DEM
    /// reports it among its warnings. Absent for a measured material.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub first_guess: Option<String>,
}

/// How rolling resistance acts at a contact.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum RollingModel {
    /// τ = −μᵣ R* Fₙ ω̂_rel (EDEM type A, LIGGGHTS `cdt`): flips sign with ω at rest, so a settled
    /// bed chatters.
    #[default]
    ConstantTorque,
    /// Elastic–plastic spring–dashpot (Ai, Chen, Rotter & Ooi 2011, model C; LIGGGHTS `epsd`):
    /// a rolling spring capped at μᵣ R* Fₙ, so a settled bed holds still.
    Epsd,
}

fn one() -> f64 {
    1.0
}

/// The silo wall as a structure (for membrane stresses).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Wall {
    /// Wall thickness t, m.
    pub thickness_m: f64,
    /// Wall Young's modulus, Pa.
    #[serde(default)]
    pub youngs_modulus_pa: Option<f64>,
}

/// A named measurement level (pressure cell).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Level {
    /// Name of the level (as printed in tables and figures).
    pub name: String,
    /// Height above the outlet plane, m.
    pub z_m: f64,
}

/// Mesh or particle resolution level (`dem::level` says what each takes for the particles).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "clap", derive(clap::ValueEnum))]
#[serde(rename_all = "kebab-case")]
pub enum Resolution {
    /// What a what-if answer can afford: a 90° wedge, moduli ÷ 100, a coarse grain to fit three
    /// minutes of one core; the FEM's coarse mesh.
    #[default]
    Coarse,
    /// Real grains in the wedge, moduli ÷ 10; the FEM's medium mesh.
    Medium,
    /// The full model: real grains in the full circle at the scene's moduli; the FEM's fine mesh.
    Fine,
    /// What the live views run: the coarse level with the grain coarsened, as far as the outlet
    /// allows, towards a quarter of real time on two cores; the FEM's coarse mesh.
    Live,
}

/// Numerical settings shared by the simulated rungs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Numerics {
    #[serde(default)]
    /// Mesh or particle resolution level (default: coarse).
    pub resolution: Resolution,
    /// DEM coarse-graining factor f in [1, 100] (particle radius × f); unset, the resolution
    /// level chooses it (`dem::level`: 1 at fine and medium, the least that fits the coarse
    /// level's budget at coarse).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub coarse_grain_factor: Option<f64>,
    /// DEM: the outlet a coarse-grained run models (default: `widened`, by the annulus the coarse
    /// grain adds, so Beverloo's rate is the real grain's; `real`: the scene's outlet, and a rate
    /// that falls with the factor). See [`CoarseGrainOutlet`].
    #[serde(default)]
    pub coarse_grain_outlet: CoarseGrainOutlet,
    /// Time step as a fraction of the stability limit (CFL for FEM, Rayleigh for DEM), (0, 1].
    #[serde(default = "default_dt_fraction")]
    pub time_step_fraction: f64,
    /// Requested fixed time step, s (clamped to the stability limit and reported if above it).
    #[serde(default)]
    pub time_step_s: Option<f64>,
    /// DEM sector angle, degrees in [1, 360] (360 = the full circle; a divisor of 360 such as 30,
    /// 60, 90 runs a periodic wedge); unset, the resolution level chooses it (`dem::level`: the
    /// full circle at fine, a 90° wedge at medium and coarse).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sector_angle_deg: Option<f64>,
    /// Random seed for filling.
    #[serde(default)]
    pub seed: u64,
    /// Number of filling layers (FEM).
    #[serde(default = "default_layers")]
    pub fill_layers: u32,
    /// DEM: the number of slabs the bodies are poured in, 0–200 (default: 0). 0 cuts the loose
    /// packing of the insertion volume by height into slabs about two body diameters tall; n
    /// into n slabs of equal count. Each slab is released just above the bed once the one before
    /// has landed and the bed is calm, so bodies fall a slab's height onto a bed at rest, as in a
    /// slow filling. 1 releases the whole packing at once (LIGGGHTS' `insert/pack` decks): the
    /// column lands at speed and its wall friction stays unmobilised (docs/validation.md D4).
    #[serde(default = "default_dem_layers")]
    pub dem_fill_layers: u32,
    /// Velocity-ratio criterion threshold for the flow channel boundary (Wang, Lu & Ooi 2015,
    /// Powder Technol. 282:43–54: 0.001; docs/theory.md §6).
    #[serde(default = "default_rcv")]
    pub rcv: f64,
    /// FEM: factor s on the bulk's Young's modulus, (0, 1] — the continuum's counterpart of the
    /// DEM's soft particles. The stable step grows as 1/√s while Janssen-type wall pressures depend
    /// on K and μ, not on E; the elastic compaction grows as 1/s. `None`: 1, the bulk's E as given
    /// (see [`Numerics::fem_stiffness`]).
    #[serde(default)]
    pub fem_stiffness_scale: Option<f64>,
    /// FEM: what the open outlet is (default: `arch`, the free-fall arch's speed imposed, so the
    /// rate is an input; `free`: the outlet left stress-free, so the rate is a prediction). See
    /// [`FemOutlet`].
    #[serde(default)]
    pub fem_outlet: FemOutlet,
}

/// The outlet a coarse-grained DEM run models.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CoarseGrainOutlet {
    /// The outlet widened by the empty annulus a coarse grain adds, D' = D + k (f − 1) d (Beverloo,
    /// Leniger & van de Velde 1961, Chem. Eng. Sci. 15:260, eq. 1, k = 1.5; d the real grain, f the
    /// factor): Beverloo's rate of the coarse grain through D' is the real grain's through D. A
    /// hopper keeps its transition and meets the wider outlet at a slightly smaller half-angle.
    #[default]
    Widened,
    /// The scene's outlet: the coarse grain's annulus takes its share of the rate (−17 % at
    /// f = 1.4 for 10-diameter outlets; docs/validation.md D1).
    Real,
}

/// The FEM's boundary condition on the open outlet.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "clap", derive(clap::ValueEnum))]
#[serde(rename_all = "kebab-case")]
pub enum FemOutlet {
    /// The outlet-plane speed of the free-fall arch of Oldal et al. (2012, Adv. Powder Technol. 23)
    /// imposed on the outlet nodes, and the elements under the arch stress-free: the discharge
    /// rate is that speed times the density the continuum keeps at the outlet — an input, at most
    /// Oldal's rate — and the continuum answers the pressures and the flow pattern above it. The
    /// default: a free outlet's rate is 18 % under Beverloo's on Edinburgh and throttles in flat
    /// hoppers (docs/validation.md F12).
    #[default]
    #[cfg_attr(
        feature = "clap",
        value(help = "the free-fall arch's speed imposed at the outlet: the rate is an input")
    )]
    Arch,
    /// The outlet nodes left unconstrained (the constraints removed, as in Wang, Lu & Ooi 2015):
    /// the solid falls through the outlet under gravity and its own stress, elements loosened
    /// below the disconnection density carry none (Dunatunga & Kamrin 2015, J. Fluid Mech. 779),
    /// and the rate emerges from the model.
    #[cfg_attr(feature = "clap", value(help = "the outlet left stress-free: the rate is predicted"))]
    Free,
}

impl FemOutlet {
    /// Whether the discharge rate is imposed by the boundary condition rather than predicted.
    pub fn rate_is_imposed(self) -> bool {
        self == FemOutlet::Arch
    }

    /// The name used in scene files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            FemOutlet::Arch => "arch",
            FemOutlet::Free => "free",
        }
    }
}

fn default_dt_fraction() -> f64 {
    0.25
}
fn default_layers() -> u32 {
    8
}
fn default_dem_layers() -> u32 {
    0
}
fn default_rcv() -> f64 {
    0.001
}

impl Default for Numerics {
    fn default() -> Self {
        Numerics {
            resolution: Resolution::Coarse,
            coarse_grain_factor: None,
            coarse_grain_outlet: CoarseGrainOutlet::Widened,
            time_step_fraction: default_dt_fraction(),
            time_step_s: None,
            sector_angle_deg: None,
            seed: 0,
            fill_layers: default_layers(),
            dem_fill_layers: default_dem_layers(),
            rcv: default_rcv(),
            fem_stiffness_scale: None,
            fem_outlet: FemOutlet::Arch,
        }
    }
}

impl Numerics {
    /// The FEM's stiffness factor s: the scene's `fem_stiffness_scale`, or 1 (the bulk's E as
    /// given).
    pub fn fem_stiffness(&self) -> f64 {
        self.fem_stiffness_scale.unwrap_or(1.0)
    }
}

impl Insert {
    /// The widest section's radius, m.
    pub fn radius(&self) -> f64 {
        0.5 * self.diameter_m
    }

    /// Height of the top cone's tip, m.
    pub fn tip_z(&self) -> f64 {
        self.height_m + self.radius() * self.top_angle_deg.to_radians().tan()
    }

    /// A CTC insert's truncated lower cone, `None` for an inverted cone (flat underside at the
    /// widest section).
    pub fn lower_cone(&self) -> Option<LowerCone> {
        match self.kind {
            InsertKind::InvertedCone => None,
            InsertKind::ConeTopTruncatedBottom { bottom_angle_deg, bottom_diameter_m } => {
                let radius_m = 0.5 * bottom_diameter_m;
                let bottom_z =
                    self.height_m - (self.radius() - radius_m).max(0.0) * bottom_angle_deg.to_radians().tan();
                Some(LowerCone { radius_m, bottom_z, angle_deg: bottom_angle_deg })
            }
        }
    }

    /// Height of the insert's underside, m (the widest section for an inverted cone).
    pub fn bottom_z(&self) -> f64 {
        self.lower_cone().map_or(self.height_m, |c| c.bottom_z)
    }

    /// The insert's volume, m³: the top cone over the widest section and a CTC insert's truncated
    /// lower cone below it.
    pub fn volume(&self) -> f64 {
        let pi = std::f64::consts::PI;
        let r = self.radius();
        let top = pi * r * r * (self.tip_z() - self.height_m) / 3.0;
        let lower = self.lower_cone().map_or(0.0, |c| {
            let rb = c.radius_m;
            pi * (self.height_m - c.bottom_z) / 3.0 * (r * r + r * rb + rb * rb)
        });
        top + lower
    }

    /// The insert's radius at height z, m (0 above its tip and below its underside).
    pub fn radius_at(&self, z: f64) -> f64 {
        let (r, h, tip) = (self.radius(), self.height_m, self.tip_z());
        if z >= h && z <= tip {
            return r * (tip - z) / (tip - h).max(1e-12);
        }
        match self.lower_cone() {
            Some(c) if z < h && z >= c.bottom_z => {
                c.radius_m + (r - c.radius_m) * (z - c.bottom_z) / (h - c.bottom_z).max(1e-12)
            }
            _ => 0.0,
        }
    }

    /// The insert's half cross-section as a closed outline of (r, z) points, m: from the tip of the
    /// top cone down the rim to the axis below (a flat underside for an inverted cone, the
    /// truncated lower cone's flat underside for a CTC insert).
    pub fn outline(&self) -> Vec<[f64; 2]> {
        let (r, h, tip) = (self.radius(), self.height_m, self.tip_z());
        match self.lower_cone() {
            None => vec![[0.0, tip], [r, h], [0.0, h]],
            Some(c) => vec![[0.0, tip], [r, h], [c.radius_m, c.bottom_z], [0.0, c.bottom_z]],
        }
    }
}

/// The truncated lower cone of a CTC insert.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LowerCone {
    /// Radius of its flat underside, m (0: a full cone to a point).
    pub radius_m: f64,
    /// Height of its underside, m.
    pub bottom_z: f64,
    /// Inclination of its surface to the horizontal, degrees.
    pub angle_deg: f64,
}

impl Geometry {
    /// Internal diameter d_c of the cylinder, m.
    pub fn diameter(&self) -> f64 {
        2.0 * self.radius_m
    }
    /// Outlet diameter, m.
    pub fn outlet_diameter(&self) -> f64 {
        match self.bottom {
            Bottom::Flat { outlet_diameter_m } | Bottom::Hopper { outlet_diameter_m, .. } => {
                outlet_diameter_m
            }
        }
    }
    /// Hopper half-angle β from the vertical in degrees, or `None` for a flat bottom.
    pub fn hopper_half_angle(&self) -> Option<f64> {
        match self.bottom {
            Bottom::Flat { .. } => None,
            Bottom::Hopper { half_angle_deg, .. } => Some(half_angle_deg),
        }
    }
    /// Height of the hopper from the outlet plane to the transition, m (0 for a flat bottom).
    pub fn hopper_height(&self) -> f64 {
        match self.bottom {
            Bottom::Flat { .. } => 0.0,
            Bottom::Hopper { half_angle_deg, outlet_diameter_m } => {
                (self.radius_m - 0.5 * outlet_diameter_m) / half_angle_deg.to_radians().tan()
            }
        }
    }
    /// Height of the transition (cylinder bottom) above the outlet plane, m.
    pub fn transition_z(&self) -> f64 {
        self.hopper_height()
    }
    /// Height of the level solid surface above the outlet plane, m.
    pub fn surface_z(&self) -> f64 {
        self.transition_z() + self.fill_height()
    }
    /// Height of the top of the cylinder above the outlet plane, m.
    pub fn top_z(&self) -> f64 {
        self.transition_z() + self.cylinder_height_m
    }
    /// Fill height above the transition, m.
    pub fn fill_height(&self) -> f64 {
        self.fill_height_m.unwrap_or(self.cylinder_height_m)
    }
    /// Volume inside the walls up to the level surface, m³: the hopper's frustum (none on a flat
    /// floor) and the cylinder to the fill height, the insert not taken off.
    pub fn bed_volume(&self) -> f64 {
        let pi = std::f64::consts::PI;
        let (r, r_o, h_h) = (self.radius_m, 0.5 * self.outlet_diameter(), self.transition_z());
        pi * h_h / 3.0 * (r * r + r * r_o + r_o * r_o) + pi * r * r * self.fill_height()
    }
    /// The height of a level surface over `volume` m³ in the silo (the hopper's frustum, then the
    /// cylinder; the insert not taken off), m; the fill's own surface for [`Geometry::bed_volume`].
    pub fn level_height_of_volume(&self, volume: f64) -> f64 {
        let pi = std::f64::consts::PI;
        let frustum = |z: f64| {
            let (r0, r1) = (self.wall_radius_at(0.0), self.wall_radius_at(z));
            pi * z / 3.0 * (r0 * r0 + r0 * r1 + r1 * r1)
        };
        let z_t = self.transition_z();
        if volume >= frustum(z_t) {
            return z_t + (volume - frustum(z_t)) / (pi * self.radius_m * self.radius_m);
        }
        let (mut lo, mut hi) = (0.0, z_t);
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if frustum(mid) < volume { lo = mid } else { hi = mid }
        }
        0.5 * (lo + hi)
    }
    /// Volume of the solid in the silo when full, m³: [`Geometry::bed_volume`] less the insert's.
    pub fn solid_volume(&self) -> f64 {
        (self.bed_volume() - self.insert.as_ref().map_or(0.0, Insert::volume)).max(0.0)
    }
    /// Wall radius at height z above the outlet plane, m.
    pub fn wall_radius_at(&self, z: f64) -> f64 {
        match self.bottom {
            Bottom::Flat { .. } => self.radius_m,
            Bottom::Hopper { half_angle_deg, outlet_diameter_m } => {
                if z >= self.transition_z() {
                    self.radius_m
                } else {
                    0.5 * outlet_diameter_m + z.max(0.0) * half_angle_deg.to_radians().tan()
                }
            }
        }
    }
}

#[cfg(test)]
mod insert_tests {
    use super::*;

    /// The insert's radius at a height agrees with its outline: the rim at the widest section,
    /// nothing at the tip, the underside's radius at the underside, linear in between (corn's CTC
    /// insert: 45° top, 60° lower cone to a flat underside).
    #[test]
    fn the_radius_at_a_height_follows_the_outline() {
        let ins = Insert {
            kind: InsertKind::ConeTopTruncatedBottom { bottom_angle_deg: 60.0, bottom_diameter_m: 0.05 },
            diameter_m: 0.2,
            height_m: 0.5,
            top_angle_deg: 45.0,
        };
        let o = ins.outline();
        assert_eq!(o.len(), 4);
        for p in &o[..3] {
            assert!((ins.radius_at(p[1]) - p[0]).abs() < 1e-12, "{p:?}");
        }
        assert!((ins.tip_z() - 0.6).abs() < 1e-12);
        let c = ins.lower_cone().unwrap();
        assert!((c.bottom_z - (0.5 - 0.075 * 3f64.sqrt())).abs() < 1e-12);
        assert!((ins.radius_at(0.55) - 0.05).abs() < 1e-12);
        assert_eq!(ins.radius_at(0.61), 0.0);
        assert_eq!(ins.radius_at(c.bottom_z - 1e-3), 0.0);
        // the volume is the integral of π r(z)² over the insert's height (midpoint rule)
        let n = 200_000;
        let (lo, hi) = (c.bottom_z, ins.tip_z());
        let dz = (hi - lo) / n as f64;
        let integral: f64 = (0..n)
            .map(|k| std::f64::consts::PI * ins.radius_at(lo + (k as f64 + 0.5) * dz).powi(2) * dz)
            .sum();
        assert!((integral / ins.volume() - 1.0).abs() < 1e-6, "{integral} vs {}", ins.volume());
        let cone = Insert { kind: InsertKind::InvertedCone, ..ins };
        assert_eq!(cone.lower_cone(), None);
        assert_eq!(cone.bottom_z(), 0.5);
        assert!((cone.volume() - std::f64::consts::PI * 0.1f64.powi(3) / 3.0).abs() < 1e-15);
    }

    /// The solid's volume is the bed's less the insert's; the classroom hopper's bed is its
    /// frustum (30°, outlet 60 mm, radius 0.1 m) plus the cylinder to 0.25 m.
    #[test]
    fn the_solid_volume_is_the_bed_less_the_insert() {
        let mut g = crate::scene::resolve_preset("classroom").unwrap().geometry;
        let pi = std::f64::consts::PI;
        let h = (0.1 - 0.03) / 30f64.to_radians().tan();
        let bed = pi * h / 3.0 * (0.01 + 0.003 + 0.0009) + pi * 0.01 * 0.25;
        assert!((g.bed_volume() - bed).abs() < 1e-12 && g.solid_volume() == g.bed_volume());
        g.insert = Some(Insert {
            kind: InsertKind::InvertedCone,
            diameter_m: 0.08,
            height_m: 0.2,
            top_angle_deg: 45.0,
        });
        let v = g.insert.as_ref().unwrap().volume();
        assert!((g.solid_volume() - (bed - v)).abs() < 1e-15);
    }
}
