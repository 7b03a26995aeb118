//! `ProbeState`: the FEM's probes between samples — the wall and support forces accumulated per
//! band since the last sample, the wall profiles read from them (now, at the end of storage,
//! averaged over the discharge, binned in time), the insert's load, and the velocity window with
//! the flow channel and stagnant zone read from it.

use super::*;

/// What the FEM's probes have gathered: forces per radian while they accumulate (N/rad), loads of
/// the full ring (N), pressures (Pa), speeds (m/s), heights (m).
pub(super) struct ProbeState {
    /// Normal and shear contact force on each wall node (by row) summed over the steps since the
    /// last sample, N/rad, and the number of steps summed.
    pub(super) acc_n: Vec<f64>,
    pub(super) acc_s: Vec<f64>,
    pub(super) acc_count: u64,
    /// Force on the floor and the closed outlet over the same steps (N/rad), then its mean (N).
    pub(super) floor_force: f64,
    /// Vertical force of the solid on the insert accumulated since the last wall sample, N/rad (the
    /// radial part cancels round the ring).
    pub(super) insert_force_z: f64,
    /// Upward force of all rigid surfaces (walls, floor, closed outlet, insert) on the solid
    /// accumulated since the last wall sample, N/rad; and its last sample, N (full ring).
    pub(super) support_force: f64,
    pub(super) support_load_now: f64,
    /// Downward force of the solid on the insert over the last wall sample, N (full ring).
    pub(super) insert_load_now: f64,
    /// Sums and counts of the insert load over the filling capture and over the discharge.
    pub(super) insert_load_fill: (f64, u64),
    pub(super) insert_load_discharge: (f64, u64),
    /// The wall profile of the last sample, and the one at the end of storage.
    pub(super) wall_now: WallProfile,
    pub(super) wall_filling: Option<WallProfile>,
    /// Wall profiles averaged over the end-of-storage capture and over the discharge.
    pub(super) capture: WallAverage,
    pub(super) discharge_avg: WallAverage,
    /// Wall normal pressure through the discharge, binned in time.
    pub(super) wall_history: WallHistory,
    /// The velocity grid averaged over the current window (opened at `velocity_window_start`, s),
    /// and the last closed window's grid.
    pub(super) velocity_window: VelocityAccumulator,
    pub(super) velocity_window_start: f64,
    pub(super) velocity: Option<VelocityGrid>,
    /// The flow channel boundary read from the last grid, (r, z) bottom to top, and where it meets
    /// the wall.
    pub(super) flow_channel: Vec<[f64; 2]>,
    pub(super) fcb_wall_z: Option<f64>,
    /// Each closed velocity window's wall intersection: (end after the outlet opened, s; m).
    pub(super) fcb_windows: Vec<(f64, Option<f64>)>,
    /// Volume of the solid that does not flow, m³ (full ring), and the reference speed of the
    /// relative-velocity criterion that decides it, m/s.
    pub(super) stagnant_volume: f64,
    pub(super) rcv_reference_speed: f64,
}
