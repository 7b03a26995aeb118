//! siloscope-solvers: the scene model and the rungs of the model ladder (analytic, FEM, DEM).
//! Knows nothing of any user interface.
//!
//! Layers, bottom up (a module uses only those below it): `scene` (what is simulated) →
//! `snapshot` (what a run shows: wall profiles, fields, the figures a front end draws) → `solver`
//! (the trait every simulated rung implements) → `analytic`, `probes` → `fem`, `dem` → `engine`
//! (builds and drives a solver, writes its outputs) → `sweep`, `calibrate` (a scene's continuum
//! derived from its particles).

// The numerical kernels index several parallel arrays (nodes, elements, spheres) by one counter;
// clippy's iterator rewrite would hide which arrays move together.
#![allow(clippy::needless_range_loop)]
#![warn(missing_docs)]

pub mod analytic;
pub mod calibrate;
pub mod dem;
pub mod engine;
pub mod fem;
pub mod probes;
pub mod scene;
pub mod snapshot;
pub mod solver;
pub mod sweep;
