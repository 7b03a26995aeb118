//! The figures particular to one rung: what a run counted and measured beyond the common
//! `Snapshot` fields. `summary.json` carries them flat, under the field names below; counts are
//! integers, the rest SI units as named. A figure a run could not form (a mean over no samples)
//! is written as `null`.

use serde::Serialize;

/// A rung's own figures (`Snapshot::metrics`).
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
#[serde(untagged)]
pub enum RungMetrics {
    /// None yet (a snapshot before its solver filled one in).
    #[default]
    None,
    /// The analytic rung's figures.
    Analytic(AnalyticMetrics),
    /// The FEM rung's figures.
    Fem(Box<FemMetrics>),
    /// The DEM rung's figures.
    Dem(Box<DemMetrics>),
    /// A particle run of another code read back (`import liggghts`): its model only.
    Imported(ParticleModel),
}

impl RungMetrics {
    /// The analytic rung's figures, if these are its.
    pub fn analytic(&self) -> Option<&AnalyticMetrics> {
        match self {
            RungMetrics::Analytic(m) => Some(m),
            _ => None,
        }
    }
    /// The FEM rung's figures, if these are its.
    pub fn fem(&self) -> Option<&FemMetrics> {
        match self {
            RungMetrics::Fem(m) => Some(m),
            _ => None,
        }
    }
    /// The DEM rung's figures, if these are its (not an imported run's).
    pub fn dem(&self) -> Option<&DemMetrics> {
        match self {
            RungMetrics::Dem(m) => Some(m),
            _ => None,
        }
    }
    /// The particle model of a DEM run, siloscope's or imported.
    pub fn particle_model(&self) -> Option<&ParticleModel> {
        match self {
            RungMetrics::Dem(m) => Some(&m.model),
            RungMetrics::Imported(m) => Some(m),
            _ => None,
        }
    }
    /// The load the solid puts on the insert now, N (a FEM run with an insert).
    pub fn insert_load_n(&self) -> Option<f64> {
        self.fem().and_then(|m| m.insert_load_n)
    }
}

/// The analytic rung's figures.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AnalyticMetrics {
    /// Beverloo's discharge rate (C 0.58, k 1.5), kg/s.
    pub beverloo_kg_s: f64,
    /// Height of the free surface's mean, m above the outlet plane.
    pub surface_z_m: f64,
}

/// The FEM rung's figures: its mesh and stepping, the energies and mass balance that check it,
/// the loads, and the numerical events it counted.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct FemMetrics {
    /// Elements of the mesh.
    pub elements: u64,
    /// Element updates made.
    pub element_steps: u64,
    /// Element updates per second of solver wall time.
    pub element_steps_per_s: f64,
    /// Highest subcycling level in use (0: every element at the fine step).
    pub subcycle_levels: u32,
    /// Subcycles that overshot: an element's stable step fell below the fine step during one.
    pub subcycle_overshoots: u64,
    /// The element updates had every element taken its own stable step (the floor of any local
    /// time stepping on this mesh).
    pub own_step_element_updates: f64,
    /// Element updates made as a fraction of elements × steps.
    pub element_update_fraction: f64,
    /// Volume of the solid that does not flow (under the RCV of the reference speed), m³, full circle.
    pub stagnant_volume_m3: f64,
    /// Reference speed of the relative-velocity criterion, m/s.
    pub rcv_reference_speed_m_s: f64,
    /// The relative-velocity criterion's ratio.
    pub rcv: f64,
    /// Scale on the bulk's Young's modulus (1: the scene's).
    pub stiffness_scale: f64,
    /// Stable time step of the fine level, s.
    pub time_step_limit_s: f64,
    /// Safety factor on the stable step.
    pub time_step_safety: f64,
    /// Column (radial index) of the element that set the stable step.
    pub dt_element_i: u64,
    /// Row (vertical index) of the element that set the stable step.
    pub dt_element_j: u64,
    /// That element's density, kg/m³.
    pub dt_element_density: f64,
    /// That element's characteristic length, m.
    pub dt_element_length_m: f64,
    /// That element's volumetric strain rate d_kk (which sets its bulk viscosity), 1/s.
    pub dt_element_dkk: f64,
    /// Kinetic energy of the solid, J (full circle).
    pub kinetic_energy_j: f64,
    /// Elastic energy of the solid, J (full circle).
    pub elastic_energy_j: f64,
    /// Hourglass energy over elastic energy (0 where there is no elastic energy).
    pub hourglass_energy_ratio: f64,
    /// Mass in the mesh, kg (full circle).
    pub mass_in_mesh_kg: f64,
    /// Mass out through the outlet, kg.
    pub mass_out_kg: f64,
    /// The error of mass in the mesh plus mass out against the filled mass, as a fraction of it
    /// (absent before the silo was filled).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mass_balance_error: Option<f64>,
    /// Largest face Courant number of an ALE remap.
    pub remap_courant_max: f64,
    /// Remaps the free surface's avalanche forced.
    pub surface_avalanche_remaps: u64,
    /// ALE remaps made.
    pub ale_remaps: u64,
    /// ALE remaps split into pieces (a face Courant number too large for one).
    pub ale_remaps_split: u64,
    /// Element steps that found an inverted element.
    pub inverted_element_steps: u64,
    /// Material tracer points.
    pub tracers: u64,
    /// Elements now cut off from the bulk.
    pub disconnected_elements: u64,
    /// Vertical load on the floor or hopper, N.
    pub support_load_n: f64,
    /// The solid's weight in the mesh, N (full circle).
    pub weight_n: f64,
    /// Vertical load on the insert now, N (a scene with an insert).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub insert_load_n: Option<f64>,
    /// Mean vertical load on the insert through filling and storage, N (a scene with an insert).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub insert_load_filling_n: Option<f64>,
    /// Mean vertical load on the insert through the discharge, N (a scene with an insert).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub insert_load_discharge_n: Option<f64>,
    /// Last time material left through the outlet, s of simulated time.
    pub last_outflow_time_s: f64,
    /// The outlet's free-fall arch flux times the bulk density, kg/s (Oldal's rate).
    pub free_fall_arch_rate_kg_s: f64,
}

/// A particle model: what a DEM run of a scene simulated.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct ParticleModel {
    /// Bodies simulated (in the modelled sector).
    pub particles: u64,
    /// Volume-equivalent diameter of a body, m.
    pub particle_diameter_m: f64,
    /// Coarse-graining factor on the scene's grain (1: the real grain).
    pub coarse_grain_factor: f64,
    /// Divisor on the shear moduli (1: the real ones).
    pub stiffness_reduction: f64,
    /// Angle of the modelled sector, degrees (360: the full circle).
    pub sector_angle_deg: f64,
    /// Outlet diameter the bodies flow through, m: the scene's, or widened for a coarse grain
    /// (`numerics.coarse_grain_outlet`).
    pub outlet_diameter_m: f64,
    /// Bulk density of the settled bed, kg/m³ (absent before it settled).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bulk_density_kg_m3: Option<f64>,
}

/// The DEM rung's figures: its model, where the bodies are, its cost and the overlaps that check
/// its stiffness.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct DemMetrics {
    /// What the run simulated (written flat beside the other figures).
    #[serde(flatten)]
    pub model: ParticleModel,
    /// Bodies inserted.
    pub bodies_inserted: u64,
    /// Bodies in the silo.
    pub bodies_in_silo: u64,
    /// Bodies out below the catch plane.
    pub bodies_out: u64,
    /// Bodies escaped elsewhere (none should).
    pub bodies_escaped: u64,
    /// Bodies the full circle would hold (the sector's count over its share).
    pub particles_full_silo: f64,
    /// Body updates per second of solver wall time.
    pub particle_steps_per_s: f64,
    /// Mean contact overlap over the smaller contacting sphere's radius (its own at a wall).
    pub mean_overlap_ratio: f64,
    /// Largest contact overlap over the smaller contacting sphere's radius.
    pub max_overlap_ratio: f64,
    /// Rayleigh time of a body, s.
    pub rayleigh_time_s: f64,
    /// The time step as a fraction of the Rayleigh time.
    pub time_step_rayleigh_fraction: f64,
    /// Kinetic energy of the full circle's bodies, J.
    pub kinetic_energy_j: f64,
    /// Neighbour list rebuilds.
    pub neighbour_rebuilds: u64,
    /// Volume of the solid the discharge's mean velocity grid holds still (the flow channel's
    /// criterion, `probes::flow_channel`), m³ (full circle; absent before the discharge).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stagnant_volume_m3: Option<f64>,
    /// The steady discharge rate, kg/s (absent before the discharge).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub discharge_rate_kg_s: Option<f64>,
    /// R² of the steady discharge rate's fit (absent before the discharge).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub r_squared: Option<f64>,
}
