//! The analytic rung: Janssen and EN 1991-4 wall and hopper pressures, flow pattern, discharge
//! rate, Drucker–Prager matching and wall membrane stresses. Microseconds per scene.

pub mod discharge_rate;
/// The Drucker–Prager ↔ Mohr–Coulomb matching, a property of the bulk material (it lives with the
/// scene, which validates with it).
pub use crate::scene::drucker_prager;
pub mod en1991;
pub mod flow_pattern;
pub mod hopper;
pub mod janssen;
pub mod kinematic;
pub mod load_case_report;
pub mod load_cases;
mod profile;
pub mod report;
pub mod wall_stress;

pub use profile::{AnalyticModel, HopperModel, Region, WallPoint};
