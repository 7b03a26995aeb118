//! `Calibration`: the record a calibrated scene keeps of where its `[bulk]` values came from — the
//! tests the particle rung ran on the scene's `[particles]` (`siloscope calibrate`) and their
//! figures — so that a run of the scene can say its continuum was derived, not given.

use serde::{Deserialize, Serialize};

use super::Resolution;

/// The DEM tests behind a calibrated scene's bulk material, and what each measured. SI units.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Calibration {
    /// The scene the particles and the geometry came from.
    pub from_scene: String,
    /// The DEM level the tests ran at (the scene's own unless asked otherwise).
    pub level: Resolution,
    /// Bodies of the settled column, in its modelled sector.
    pub column_bodies: u64,
    /// Settled column: lateral pressure ratio K = Σ p_h / Σ σ̄_v over the cylinder's middle half.
    pub column_lateral_ratio: f64,
    /// Settled column: mobilised wall friction Σ p_w / Σ p_h over the same bands.
    pub column_wall_friction: f64,
    /// Settled column: bulk density of the bed, kg/m³.
    pub column_bulk_density_kg_m3: f64,
    /// Compaction of the column under 1 → `compaction_gravity_factor` × g: the section's mean
    /// vertical stress change over the middle half, Pa.
    pub compaction_stress_change_pa: f64,
    /// Compaction: the vertical strain over the middle half (compression positive, dimensionless).
    pub compaction_strain: f64,
    /// Compaction: the factor gravity was raised to, × g (`calibrate::GRAVITY_STEP`).
    pub compaction_gravity_factor: f64,
    /// Constrained (oedometric) modulus M = Δσ̄_v / Δε, Pa.
    pub constrained_modulus_pa: f64,
    /// The column's outlet opened: the wall friction Σ p_w / Σ p_h the flow mobilises over the
    /// bands whose solid slides (at least half the fastest band's slip).
    pub flow_wall_friction: f64,
    /// Flow: the mean slip speed of the sliding bands along the wall, m/s.
    pub flow_slip_m_s: f64,
    /// Flow: the number of sliding bands.
    pub flow_sliding_bands: u64,
    /// The friction angle the flowing bed mobilises, sin φ = (σ₁ − σ₃)/(σ₁ + σ₃) of its Love–Weber
    /// stress, the median over the rings that flow, degrees.
    pub flow_internal_friction_deg: f64,
    /// Flow: the number of rings the friction angle was read in.
    pub flow_rings: u64,
    /// The heap the particles form poured onto a floor without wall: the slope of its surface,
    /// degrees (the angle of repose).
    pub heap_repose_angle_deg: f64,
    /// Heap: the bodies left on the floor, in the modelled sector.
    pub heap_bodies: u64,
    /// The continuum's Poisson's ratio chosen so that its own filling of the column gives the
    /// particles' K.
    pub continuum_poisson_ratio: f64,
    /// The K the continuum's filling gives at `continuum_poisson_ratio`.
    pub continuum_lateral_ratio: f64,
    /// Wall-clock seconds the tests took.
    pub wall_time_s: f64,
}
