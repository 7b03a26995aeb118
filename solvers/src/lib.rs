//! siloscope-solvers: the scene model and the rungs of the model ladder (analytic now; FEM and DEM
//! as they land). Knows nothing of any user interface.

pub mod analytic;
pub mod dem;
pub mod engine;
pub mod fem;
pub mod probes;
pub mod scene;
