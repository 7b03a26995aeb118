//! `DischargeRecord`: what the FEM records of the mass leaving its outlet — the filled mass, the
//! mass out and its series against time, the last outflow — and its watch on whether the outlet
//! flows (jammed, throttled: `probes::OutflowWatch`).

use super::*;

/// The discharge as the FEM records it; masses in kg (full ring), times in s.
pub(super) struct DischargeRecord {
    /// The solid's mass when the silo was full.
    pub(super) mass_total: f64,
    /// Mass out through the outlet so far.
    pub(super) mass_out: f64,
    /// Mass out against time: (s after the outlet opened, kg).
    pub(super) discharge_series: Vec<(f64, f64)>,
    /// When mass last left, s of simulated time.
    pub(super) last_outflow_t: f64,
    /// Whether the open outlet flows (jammed, throttled), against the free-fall arch's rate.
    pub(super) outflow: OutflowWatch,
    /// Whether the outflow was reported throttled (under a tenth of the free-fall arch's).
    pub(super) throttle_warned: bool,
}
