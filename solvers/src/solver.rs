//! The `Solver` trait every simulated rung implements, so the engine can drive any of them.

use std::time::Duration;

use crate::snapshot::{FieldFrame, Snapshot};

/// A simulation that advances in small pieces and can show its state at any time.
pub trait Solver: Send {
    /// Advances the simulation for roughly `budget` of wall-clock time (at least one step).
    fn advance(&mut self, budget: Duration);
    /// The current state for drawing and output.
    fn snapshot(&self) -> Snapshot;
    /// True once the run has reached its end; `advance` then does nothing.
    fn finished(&self) -> bool;
    /// Simulated time, s: `snapshot().time_s` without building the snapshot (a rung whose
    /// snapshot is costly overrides it).
    fn time_s(&self) -> f64 {
        self.snapshot().time_s
    }
    /// The full state as a field (points, cells, quantities) for a viewer; `None` for a rung
    /// without one (the analytic rung).
    fn field(&self) -> Option<FieldFrame> {
        None
    }
}

/// Advances `solver` in slices of about `slice` of wall-clock time until it finishes or `stop`
/// is set — the one loop of every headless run (`run`, `validate`, the bench's cases, a sweep's
/// cases, the calibration's FEM fillings): `before` runs ahead of each advance (its error ends the
/// loop with it), `after` follows each. True when the solver finished, false when `stop` ended it
/// first.
pub fn advance_until_done<E>(
    solver: &mut dyn Solver,
    slice: Duration,
    stop: &std::sync::atomic::AtomicBool,
    mut before: impl FnMut(&dyn Solver) -> Result<(), E>,
    mut after: impl FnMut(&dyn Solver),
) -> Result<bool, E> {
    while !solver.finished() && !stop.load(std::sync::atomic::Ordering::SeqCst) {
        before(&*solver)?;
        solver.advance(slice);
        after(&*solver);
    }
    Ok(solver.finished())
}

/// How far and how finely to run a simulated rung.
#[derive(Debug, Clone, PartialEq)]
pub struct RunOptions {
    /// Overrides the scene's resolution level.
    pub resolution: Option<crate::scene::Resolution>,
    /// Stop once this discharged mass fraction is reached (0: filling and storage only).
    pub until_fraction: f64,
    /// Stop the discharge after this much simulated time, s after the outlet opened, whatever has
    /// left by then (`None`: no bound but the fraction and the solver's own limits). The bound of
    /// a what-if: a slow outlet (corn: 0.09 kg/s) would otherwise take minutes per case.
    pub discharge_time_s: Option<f64>,
}

impl Default for RunOptions {
    fn default() -> Self {
        RunOptions { resolution: None, until_fraction: 1.0, discharge_time_s: None }
    }
}

/// Why a rung's solver could not be built for a scene. Every case is the scene's: the command
/// line reports it as bad input, naming the field to change.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SetupError {
    /// The scene does not validate.
    #[error("{0}")]
    Scene(#[from] crate::scene::SceneError),
    /// A particle rung for a scene without `[particles]`.
    #[error("{scene}: scene has no [particles] section")]
    NoParticles {
        /// The scene's name.
        scene: String,
    },
    /// A clump the DEM cannot build.
    #[error("{scene}: particles.shape: a clump needs 1 to 8 spheres")]
    Clump {
        /// The scene's name.
        scene: String,
    },
    /// A FEM mesh whose rows alone pass the element cap (checked before the mesh is built).
    #[error(
        "{scene}: the FEM mesh would have at least {rows:.2e} rows, more than its cap of {cap} elements: \
         use a shorter fill (geometry.fill_height_m)"
    )]
    MeshRows {
        /// The scene's name.
        scene: String,
        /// The least number of rows the mesh would have (its fill height over the tallest row).
        rows: f64,
        /// The element cap.
        cap: usize,
    },
    /// A FEM mesh over the element cap that bounds a run's memory and time.
    #[error(
        "{scene}: the FEM mesh would have {elements} elements, more than its cap of {cap}: use a coarser \
         resolution (numerics.resolution) or a shorter fill (geometry.fill_height_m)"
    )]
    MeshElements {
        /// The scene's name.
        scene: String,
        /// The elements the mesh would have.
        elements: usize,
        /// The element cap.
        cap: usize,
    },
    /// A particle model over the body cap: `bodies` in a `sector_deg` sector of bodies of
    /// `diameter_m` (the real grain coarse-grained by `coarse_grain`), so two levels' counts of the
    /// same scene can be told apart.
    #[error(
        "{scene}: the DEM would need about {bodies:.2e} bodies of {:.2} mm (the grain × {coarse_grain:.1}) in a \
         {sector_deg:.0}° sector, more than its cap of {cap:.0e}: coarse-grain the particles \
         (numerics.coarse_grain_factor), run a wedge (numerics.sector_angle_deg) or fill less \
         (geometry.fill_height_m)",
        1e3 * diameter_m
    )]
    TooManyBodies {
        /// The scene's name.
        scene: String,
        /// The bodies the modelled sector would need (the scene's count, or its bed at a solid
        /// fraction of 0.6).
        bodies: f64,
        /// Volume-equivalent diameter of a body, m.
        diameter_m: f64,
        /// The coarse-graining factor on the real grain.
        coarse_grain: f64,
        /// Angle of the modelled sector, degrees.
        sector_deg: f64,
        /// The body cap.
        cap: usize,
    },
    /// The insertion volume could not hold every body.
    #[error("{scene}: could place only {placed} of {wanted} particles in the insertion volume")]
    Placement {
        /// The scene's name.
        scene: String,
        /// The bodies placed.
        placed: usize,
        /// The bodies asked for.
        wanted: usize,
    },
}
