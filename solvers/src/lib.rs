//! siloscope-solvers: the scene model and the rungs of the model ladder (analytic, FEM, DEM).
//! Knows nothing of any user interface.

// The numerical kernels index several parallel arrays (nodes, elements, spheres) by one counter;
// clippy's iterator rewrite would hide which arrays move together.
#![allow(clippy::needless_range_loop)]

pub mod analytic;
pub mod dem;
pub mod engine;
pub mod fem;
pub mod probes;
pub mod scene;
pub mod sweep;
