//! The particle rung (DEM): spheres and rigid multi-sphere clumps with Hertz–Mindlin contacts,
//! analytic walls, a periodic wedge, coarse-graining and reduced stiffness, filled, stored and
//! discharged as in seeds 002 and 003 (EDEM), checked against closed forms and LIGGGHTS.

pub mod broad_phase;
pub mod clump;
pub mod contact;
pub mod filling;
pub mod math;
pub mod solver;
pub mod system;
pub mod walls;

pub use solver::{DemSetup, DemSolver};
