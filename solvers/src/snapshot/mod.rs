//! `Snapshot`: what a running solver shows the world — cheap to clone at the UI's frame rate.
//!
//! Every rung (analytic, FEM, DEM) fills the same structure; the UI and the headless writers read
//! only this. SI units inside (m, Pa, s, kg).

use serde::Serialize;

mod field;
mod filling;
mod metrics;
mod wall;
mod warning;

pub use field::{FieldArray, FieldCells, FieldFrame};
pub use filling::{FillingBand, FillingState};
pub use metrics::{AnalyticMetrics, DemMetrics, FemMetrics, ParticleModel, RungMetrics};
pub use wall::{PEAK_WINDOW_S, SteadyWindow, WallHistory, WallProfile, WallSample, interpolate_by};
pub use warning::{Warning, WarningKind, Warnings};

/// Which rung of the model ladder produced a snapshot.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[cfg_attr(feature = "clap", derive(clap::ValueEnum))]
#[serde(rename_all = "kebab-case")]
pub enum Rung {
    /// The closed forms (Janssen, EN 1991-4, Beverloo).
    Analytic,
    /// The axisymmetric finite-element continuum.
    Fem,
    /// The discrete-element particles.
    Dem,
}

impl Rung {
    /// The name used in output folders and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Rung::Analytic => "analytic",
            Rung::Fem => "fem",
            Rung::Dem => "dem",
        }
    }

    /// Where this rung's discharge rate comes from on `scene`.
    pub fn rate_basis(self, scene: &crate::scene::Scene) -> RateBasis {
        match self {
            Rung::Analytic => RateBasis::ClosedForm,
            Rung::Dem => RateBasis::Predicted,
            Rung::Fem if scene.numerics.fem_outlet.rate_is_imposed() => RateBasis::ImposedArch,
            Rung::Fem => RateBasis::Predicted,
        }
    }
}

/// Where a run's discharge rate comes from, so that no rate on screen or in a file passes for a
/// prediction when a boundary condition set it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum RateBasis {
    /// A closed form (Beverloo with the Rose–Tanaka factor).
    ClosedForm,
    /// The FEM's outlet moves at the free-fall arch's speed (Oldal et al. 2012): the rate is that
    /// speed times the density the continuum has at the outlet, an input more than a result.
    ImposedArch,
    /// The solid leaves through a free outlet (the DEM's grains, the FEM's `free` outlet): the
    /// rate is the model's prediction.
    Predicted,
}

impl RateBasis {
    /// The stable name written into `summary.json` and `sweep.csv`.
    pub fn name(self) -> &'static str {
        match self {
            RateBasis::ClosedForm => "closed-form",
            RateBasis::ImposedArch => "imposed-arch",
            RateBasis::Predicted => "predicted",
        }
    }

    /// A few words for a status line.
    pub fn label(self) -> &'static str {
        match self {
            RateBasis::ClosedForm => "rate: Beverloo",
            RateBasis::ImposedArch => "rate imposed (arch)",
            RateBasis::Predicted => "rate predicted",
        }
    }
}

/// The stage of a silo's life a simulation is in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Stage {
    /// The solid is being poured in.
    Filling,
    /// The silo is full and the outlet closed: the bed settles at rest.
    Storage,
    /// The outlet is open and the solid flows out.
    Discharge,
    /// The run reached its end (discharged to the requested fraction, or the analytic rung).
    Done,
}

impl Stage {
    /// The stage's name, as a status line and the outputs write it.
    pub fn name(self) -> &'static str {
        match self {
            Stage::Filling => "filling",
            Stage::Storage => "storage",
            Stage::Discharge => "discharge",
            Stage::Done => "done",
        }
    }
}

/// Why a run ended: the bound it reached or the trouble that stopped it. Serialised by its
/// [`EndReason::name`], the one table of its names.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EndReason {
    /// The requested discharged fraction left the silo (`until_fraction`).
    Fraction,
    /// The requested simulated discharge time passed (`discharge_time_s`).
    DischargeTime,
    /// Filling and storage only were asked for (`until_fraction` 0).
    Stored,
    /// A closed-form rung: its answer is complete at once.
    ClosedForm,
    /// The outlet stopped delivering (an arch over it): see the warnings.
    Jammed,
    /// The solver reached a limit of its own model (the free surface at the insert, a loosened
    /// remainder, its own longest discharge, an empty silo): see the warnings.
    ModelLimit,
    /// The solution diverged (NaN, runaway speed, collapsed step, lost mass): see the warnings.
    Diverged,
}

impl EndReason {
    /// Every reason, in declaration order.
    pub const ALL: [EndReason; 7] = [
        EndReason::Fraction,
        EndReason::DischargeTime,
        EndReason::Stored,
        EndReason::ClosedForm,
        EndReason::Jammed,
        EndReason::ModelLimit,
        EndReason::Diverged,
    ];

    /// The reason whose [`EndReason::name`] is `name`; `None` for any other text (an interrupted
    /// run's `"interrupted"`, a folder's missing key).
    pub fn from_name(name: &str) -> Option<EndReason> {
        EndReason::ALL.into_iter().find(|e| e.name() == name)
    }

    /// The stable name written into `summary.json` and `sweep.csv`.
    pub fn name(self) -> &'static str {
        match self {
            EndReason::Fraction => "fraction",
            EndReason::DischargeTime => "discharge-time",
            EndReason::Stored => "stored",
            EndReason::ClosedForm => "closed-form",
            EndReason::Jammed => "jammed",
            EndReason::ModelLimit => "model-limit",
            EndReason::Diverged => "diverged",
        }
    }
}

/// By its stable name ([`EndReason::name`]).
impl Serialize for EndReason {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

/// The stable name (`EndReason::name`), as `summary.json` and `sweep.csv` write it.
impl std::fmt::Display for EndReason {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Speed of the solid on a regular (r, z) grid, cell centres from 0 to `r_max` and 0 to `z_max`.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct VelocityGrid {
    /// Number of cells across the radius.
    pub nr: usize,
    /// Number of cells up the height.
    pub nz: usize,
    /// Radial extent of the grid, m (from the axis).
    pub r_max: f64,
    /// Vertical extent of the grid, m (from the outlet plane).
    pub z_max: f64,
    /// Radial velocity, m/s, row-major by z then r (index `iz * nr + ir`); NaN where there is no
    /// material.
    pub v_r: Vec<f64>,
    /// Vertical velocity, m/s (upwards positive), laid out as `v_r`; NaN where there is no material.
    pub v_z: Vec<f64>,
}

/// A material tracer point of a continuum run, for flow-pattern pictures: where the material
/// that sat at the seeding point when the outlet opened is now.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TracerDot {
    /// Radius from the axis, m.
    pub r_m: f64,
    /// Height above the outlet plane, m.
    pub z_m: f64,
    /// The horizontal band it was seeded in, counted from the bottom (for colouring layers).
    pub band: u8,
    /// Its index in the seeding order (rows bottom up, each from the axis out).
    pub id: u32,
}

/// One particle projected onto the (r, z) half-plane for drawing.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ParticleDot {
    /// Radius of the particle's centre from the axis, m.
    pub r_m: f64,
    /// Height of the particle's centre above the outlet plane, m.
    pub z_m: f64,
    /// Radius to draw it with, m (half the DEM's particle diameter, the same for every dot).
    pub radius_m: f64,
    /// Magnitude of the particle's velocity, m/s.
    pub speed_m_s: f64,
}

/// The material as the solver holds it, for drawing.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub enum Material {
    /// Nothing to draw (the analytic rung, or before the first fill).
    #[default]
    None,
    /// DEM particles.
    Particles(Vec<ParticleDot>),
    /// FEM mesh: node positions (r, z) in m, quadrilaterals as node indices, speed per element m/s.
    Mesh {
        /// Node positions (r, z), m.
        nodes: Vec<[f64; 2]>,
        /// The active elements' quadrilaterals, as four indices into `nodes`.
        quads: Vec<[u32; 4]>,
        /// Speed of each quadrilateral (the mean of its nodes' velocities), m/s, one per `quads`.
        speed_m_s: Vec<f64>,
    },
}

impl Material {
    /// The largest finite speed of the material, m/s, the top of a speed scale (0 without
    /// material).
    pub fn speed_max(&self) -> f64 {
        let max = |v: &mut dyn Iterator<Item = f64>| v.filter(|v| v.is_finite()).fold(0.0, f64::max);
        match self {
            Material::Particles(dots) => max(&mut dots.iter().map(|d| d.speed_m_s)),
            Material::Mesh { speed_m_s, .. } => max(&mut speed_m_s.iter().copied()),
            Material::None => 0.0,
        }
    }
}

/// Everything a front end needs to draw one frame of a run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Snapshot {
    /// The rung that produced it.
    pub rung: Rung,
    /// The scene's name.
    pub preset: String,
    /// The stage of the silo's life the run is in.
    pub stage: Stage,
    /// Simulated time, s.
    pub time_s: f64,
    /// Solver steps taken.
    pub steps: u64,
    /// Wall-clock time spent in the solver, s.
    pub wall_time_s: f64,
    /// Recent solver steps per wall-clock second.
    pub steps_per_s: f64,
    /// Current time step, s (0 for the analytic rung).
    pub time_step_s: f64,
    /// Discharged mass fraction, 0–1.
    pub discharged_fraction: f64,
    /// Total mass of solid when the silo was full, kg.
    pub mass_total_kg: f64,
    /// Wall loads now.
    pub wall_now: WallProfile,
    /// Wall loads at the end of storage (kept for comparison once discharge starts).
    pub wall_filling: Option<WallProfile>,
    /// Wall loads averaged over the discharge so far.
    pub wall_discharge_avg: Option<WallProfile>,
    /// The stored bed's K and mobilised wall friction (`probes::filling_state`), once storage
    /// has ended; `None` for the analytic rung, which is told both.
    pub filling_state: Option<FillingState>,
    /// The same of the discharge so far: its mean wall profile over its mean section stress.
    pub discharge_state: Option<FillingState>,
    /// Wall normal pressure through the discharge, binned in time (for the steady window's mean
    /// and peak, `probes::steady_window`).
    pub wall_history: WallHistory,
    /// Velocity of the solid on the (r, z) grid (`None` for the analytic rung, and until a
    /// simulated rung has sampled one).
    pub velocity: Option<VelocityGrid>,
    /// The material as the solver holds it, for drawing.
    pub material: Material,
    /// Flow channel boundary as an (r, z) polyline, m, bottom to top.
    pub flow_channel: Vec<[f64; 2]>,
    /// Height where the flow channel boundary meets the wall, m.
    pub fcb_wall_z_m: Option<f64>,
    /// The same for each closed velocity window of the discharge: (end of the window after the
    /// outlet opened, s; height, m). Empty for a rung that averages over the whole discharge.
    pub fcb_windows: Vec<(f64, Option<f64>)>,
    /// Material tracer points (FEM discharge; empty otherwise).
    pub tracers: Vec<TracerDot>,
    /// Mass out against time: (t s, kg).
    pub discharge_series: Vec<(f64, f64)>,
    /// Numerical trouble, one line per kind with its figures (clamped time step, jammed outlet,
    /// distorted mesh, ...), and the setup's notes.
    pub warnings: Warnings,
    /// Why the run ended; `None` while it runs.
    pub end: Option<EndReason>,
    /// The rung's own figures (`summary.json` carries them flat).
    pub metrics: RungMetrics,
}

impl Snapshot {
    /// Whether the open outlet jammed: under 1 % of the rung's free-flow rate over its window
    /// (`probes::OutflowWatch`), which ends the run with `EndReason::Jammed` — the one definition
    /// both rungs use.
    pub fn jammed(&self) -> bool {
        self.end == Some(EndReason::Jammed)
    }

    /// An empty snapshot of a rung for a scene, at time zero.
    pub fn empty(rung: Rung, preset: &str) -> Self {
        Snapshot {
            rung,
            preset: preset.to_string(),
            stage: Stage::Filling,
            time_s: 0.0,
            steps: 0,
            wall_time_s: 0.0,
            steps_per_s: 0.0,
            time_step_s: 0.0,
            discharged_fraction: 0.0,
            mass_total_kg: 0.0,
            wall_now: WallProfile::default(),
            wall_filling: None,
            wall_discharge_avg: None,
            filling_state: None,
            discharge_state: None,
            wall_history: WallHistory::default(),
            velocity: None,
            material: Material::None,
            flow_channel: Vec::new(),
            fcb_wall_z_m: None,
            fcb_windows: Vec::new(),
            tracers: Vec::new(),
            discharge_series: Vec::new(),
            warnings: Warnings::default(),
            end: None,
            metrics: RungMetrics::None,
        }
    }
}
