//! The continuum (FEM) rung: axisymmetric explicit finite elements of the bulk solid in a silo —
//! CAX4R-type quadrilaterals with hourglass control, Drucker–Prager plasticity, rigid frictional
//! walls, layered filling, storage, and discharge through an Eulerian outlet with uncoupled ALE
//! (seeds 000, 001; NUMERICS.md).
//!
//! Modules are named after the physical thing: `mesh`, `element`, `material` (Drucker–Prager),
//! `contact` (walls), `filling`, `ale` (smoothing and remap), `solver`.

pub mod ale;
pub mod contact;
pub mod element;
pub mod filling;
pub mod material;
pub mod mesh;
mod solver;

pub use solver::{FemOptions, FemSolver};
