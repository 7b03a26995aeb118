//! The continuum (FEM) rung: axisymmetric explicit finite elements of the bulk solid in a silo —
//! CAX4R-type quadrilaterals with hourglass control, Drucker–Prager plasticity, rigid frictional
//! walls, layered filling, storage, and discharge through an Eulerian outlet with uncoupled ALE
//! (seeds 000, 001; NUMERICS.md).
//!
//! Modules are named after the physical thing: `mesh`, `element`, `material` (Drucker–Prager),
//! `contact` (walls and the outlet), `filling`, `ale` (smoothing and remap), `solver`.
//!
//! State of the rung (see the branch's closing note for the figures):
//! - filling and storage are validated: the coarse, medium and fine meshes reproduce Janssen on
//!   the Edinburgh silo within 5 % (tests/fem_physics.rs pins the coarse one within 15 %);
//! - discharge runs without NaN on a flat floor but the outlet jams: a mesh whose elements are as
//!   big as the outlet holds an element-scale arch over it (the one-point element carries shear at
//!   the free face), and once hourglass energy is kept below 10 % of the elastic energy no flow
//!   develops; the run ends with a "jammed" warning. Hopper discharges diverge within a fraction
//!   of a second and are stopped with a warning. The insert is not meshed yet.

pub mod ale;
pub mod contact;
pub mod element;
pub mod filling;
pub mod material;
pub mod mesh;
mod solver;

pub use solver::{FemOptions, FemSolver};
