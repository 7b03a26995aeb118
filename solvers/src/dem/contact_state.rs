//! What a contact keeps from step to step and what a step's contacts leave behind: each
//! contact's tangential and rolling springs keyed by its partner and spheres, and each body's
//! force and torque sums, wall hits and overlap statistics, written by the force loop
//! (`force_loop`) and read by the time step (`system`).

use super::math::V3;

/// Tangential history of one contact, keyed by (partner, image, my sphere, partner sphere).
#[derive(Debug, Clone, Copy)]
pub(super) struct History {
    /// The contact's key (`key`).
    pub key: u64,
    /// Tangential spring displacement, m.
    pub delta_t: V3,
    /// EPSD rolling spring torque, N m (zero for the constant-torque model).
    pub m_roll: V3,
}

/// The partner id of a wall contact's key (the wall's index takes the image's place).
pub(super) const WALL_PARTNER: u64 = 0xFFFF_FFFF;

/// The key of a contact's history: its partner's id (or `WALL_PARTNER`), the partner's periodic
/// image (or the wall's index), and the two spheres.
#[inline]
pub(super) fn key(partner: u64, image: u8, a: usize, b: usize) -> u64 {
    (partner << 32) | ((image as u64) << 16) | ((a as u64 & 0xFF) << 8) | (b as u64 & 0xFF)
}

/// Contact statistics sampled on a step with `sample` set.
#[derive(Debug, Clone, Copy, Default)]
pub struct OverlapStats {
    /// Sum over the contacts of the overlap over the smaller sphere radius.
    pub sum_ratio: f64,
    /// Largest overlap over the smaller sphere radius.
    pub max_ratio: f64,
    /// Contacts counted.
    pub contacts: u64,
}

/// A contact with the silo wall, for the wall-pressure probe.
#[derive(Debug, Clone, Copy)]
pub struct WallHit {
    /// Height of the contact point, m.
    pub z: f64,
    /// Normal force, N (compression positive).
    pub normal: f64,
    /// Friction force on the wall along its meridian, N: positive down the wall (the solid
    /// hangs on it), the sign convention of the FEM's wall traction.
    pub shear: f64,
    /// Sliding speed of the body's contact point along the wall's meridian, m/s, positive
    /// downwards.
    pub slip: f64,
}

/// Per-body output of the force loop.
#[derive(Debug, Clone, Default)]
pub(super) struct Accumulator {
    /// Force, N, and torque, N m, on the body.
    pub force: V3,
    pub torque: V3,
    /// Its wall-contact histories (and, during a rebuild, its pair histories by key).
    pub hist: Vec<History>,
    /// Its silo-wall contacts on a sampled step.
    pub wall_hits: Vec<WallHit>,
    /// Its contacts' overlaps on a sampled step.
    pub stats: OverlapStats,
}
