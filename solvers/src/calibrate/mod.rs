//! `calibrate`: a scene's continuum material derived from its particles. The particle rung runs
//! tests on the scene's `[particles]` at the scene's level (`column`: a settled column, its
//! compaction and the heap it leaves), and the continuum's values follow from their figures
//! (`continuum`): the bulk density, K and the wall friction the particles make, the angle of
//! repose as φ, ν such that the FEM's own filling gives the particles' K, and E from the
//! compaction. The result is the scene with those `[bulk]` values, a comment on each naming its
//! test and figure, and a `[calibration]` record that runs of it report (docs/numerics.md §2.12).

mod column;
mod continuum;
mod write;

use std::sync::atomic::AtomicBool;
use std::time::Instant;

pub use column::{ColumnFigures, CompactionFigures, FlowFigures, GRAVITY_STEP, HeapFigures, column_scene};
pub use continuum::{POISSON_RANGE, fem_lateral_ratio, match_poisson, youngs_from_constrained};
pub use write::calibrated_toml;

use crate::scene::{Calibration, Resolution, Scene, SceneError};
use crate::solver::SetupError;

/// Why a calibration could not be made.
#[derive(Debug, thiserror::Error)]
pub enum CalibrateError {
    /// The scene (or the calibration column made from it) does not validate.
    #[error("{0}")]
    Scene(#[from] SceneError),
    /// The scene has no particles to calibrate from.
    #[error("{scene}: scene has no [particles] section to calibrate from")]
    NoParticles {
        /// The scene's name.
        scene: String,
    },
    /// A rung could not run the column.
    #[error("{0}")]
    Setup(SetupError),
    /// The column's filling state could not be read (no stress in its middle half).
    #[error("the column's middle half carries no stress: no K or wall friction to read")]
    NoFillingState,
    /// The compaction test found no compression.
    #[error(
        "the compaction test found no compression (strain {strain:.2e}, stress change {stress_change_pa:.1} Pa)"
    )]
    Compaction {
        /// The vertical strain measured (compression positive).
        strain: f64,
        /// The change of the section's mean vertical stress, Pa.
        stress_change_pa: f64,
    },
    /// The wall-in-flow test saw no solid slide along the wall.
    #[error(
        "the column's outlet opened, but no solid slid along its wall: no discharge wall friction to read"
    )]
    NoFlow,
    /// The heap test left too little on the floor for a slope.
    #[error("the heap test left {bodies} bodies on the floor, {bins} surface bins to fit: no slope")]
    Heap {
        /// The radial bins of the surface with bodies in them, within the fitted span.
        bins: usize,
        /// The bodies left on the floor.
        bodies: u64,
    },
    /// Cancelled by the caller.
    #[error("interrupted")]
    Interrupted,
}

/// A scene and the calibration that made its bulk values.
#[derive(Debug, Clone)]
pub struct Calibrated {
    /// The calibrated scene (its `calibration` set).
    pub scene: Scene,
    /// The column's figures (with its filling state's bands).
    pub column: ColumnFigures,
    /// The compaction test's figures.
    pub compaction: CompactionFigures,
    /// The wall-in-flow test's figures.
    pub flow: FlowFigures,
    /// The heap test's figures.
    pub heap: HeapFigures,
}

/// Calibrates `scene`'s bulk material from its particles at `level` (the scene's own when
/// `None`); `stop` cancels, `progress` hears each stage's name.
pub fn calibrate(
    scene: &Scene,
    level: Option<Resolution>,
    stop: &AtomicBool,
    mut progress: impl FnMut(&str),
) -> Result<Calibrated, CalibrateError> {
    if scene.particles.is_none() {
        return Err(CalibrateError::NoParticles { scene: scene.name.clone() });
    }
    crate::scene::validate_scene(scene)?;
    let start = Instant::now();
    let level = level.unwrap_or(scene.numerics.resolution);
    let (col, compaction, flow, heap) = column::run(scene, level, stop, &mut progress)?;
    let (k, mu) = (col.state.lateral_ratio, col.state.wall_friction);
    let mut out = scene.clone();
    out.name = format!("{}-calibrated", scene.name);
    out.description = format!("{} (bulk calibrated from its particles)", scene.description);
    let b = &mut out.bulk;
    b.density_kg_m3 = Some(col.bulk_density_kg_m3);
    b.unit_weight_n_m3 = None;
    b.lateral_pressure_ratio = Some(k);
    b.lateral_pressure_ratio_discharge = None;
    b.wall_friction_filling = mu;
    b.wall_friction_discharge = flow.wall_friction;
    b.hopper_wall_friction = Some(flow.wall_friction);
    // the flow is the shear test; a heap of nearly free-rolling spheres stands lower than the
    // bed's internal friction (docs/validation.md C1), and gives the surface's angle only
    let phi = if flow.internal_friction_deg.is_finite() {
        flow.internal_friction_deg
    } else {
        heap.repose_angle_deg
    };
    b.friction_angle_deg = phi;
    b.repose_angle_deg = Some(heap.repose_angle_deg);
    b.dilation_angle_deg = b.dilation_angle_deg.min(phi);
    progress("continuum: ν for the particles' K");
    let mut fem_column = column_scene(&out);
    // the FEM's fill at the scene's stiffness (E is set below from ν; K does not depend on E)
    fem_column.bulk.youngs_modulus_pa = scene.bulk.youngs_modulus_pa;
    let (nu, k_fem) = match_poisson(&fem_column, k, level, stop)?;
    out.bulk.poisson_ratio = nu;
    out.bulk.youngs_modulus_pa = youngs_from_constrained(compaction.constrained_modulus_pa, nu);
    // E is the particles' own compaction now: no further reduction of it
    out.numerics.fem_stiffness_scale = None;
    out.calibration = Some(Calibration {
        from_scene: scene.name.clone(),
        level,
        column_bodies: col.bodies,
        column_lateral_ratio: k,
        column_wall_friction: mu,
        column_bulk_density_kg_m3: col.bulk_density_kg_m3,
        compaction_stress_change_pa: compaction.stress_change_pa,
        compaction_strain: compaction.strain,
        compaction_gravity_factor: GRAVITY_STEP,
        constrained_modulus_pa: compaction.constrained_modulus_pa,
        flow_wall_friction: flow.wall_friction,
        flow_slip_m_s: flow.slip_m_s,
        flow_sliding_bands: flow.sliding_bands as u64,
        flow_internal_friction_deg: flow.internal_friction_deg,
        flow_rings: flow.flowing_cells as u64,
        heap_repose_angle_deg: heap.repose_angle_deg,
        heap_bodies: heap.bodies,
        continuum_poisson_ratio: nu,
        continuum_lateral_ratio: k_fem,
        wall_time_s: start.elapsed().as_secs_f64(),
    });
    crate::scene::validate_scene(&out)?;
    Ok(Calibrated { scene: out, column: col, compaction, flow, heap })
}
