//! The continuum (FEM) rung: axisymmetric explicit finite elements of the bulk solid in a silo —
//! CAX4R-type quadrilaterals with hourglass control, Drucker–Prager plasticity, rigid frictional
//! walls, layered filling, storage to rest, and discharge through an Eulerian outlet with uncoupled
//! ALE, as in the FE-ALE papers of docs/theory.md §5(a) and §5(b).
//!
//! Contract: `FemSolver` implements `solver::Solver` for any valid `Scene`; it reports wall
//! pressures, the velocity field, the flow channel, tracers and the mass out through the shared
//! probes, names in the run's warnings the discharge rules it applies (free-fall zone,
//! disconnected state, surface slope limiter, …), and ends a run it cannot carry on (jammed,
//! model limit, diverged) with the reason. SI units; element quantities are per
//! radian of the ring. The discharge rate is imposed by the outlet (Oldal's free-fall arch), so it
//! is an input of this rung, not a result.
//!
//! Modules are named after the physical thing: `mesh` (structured (r, z) mesh), `element`
//! (one-point quadrilateral, hourglass control, stable step), `material` (Drucker–Prager),
//! `contact` (walls and the outlet), `insert` (the insert cut out of the mesh), `filling` (layers,
//! quasi-static criterion), `ale` (remap), `polygon` ((r, z) plane geometry), `solver` (stages,
//! time step, subcycling, tied columns, nodal masses, sampling, tracers). `FemSolver` owns its
//! state in parts: `NodeState`, `ElementState`, `ProbeState`, `DischargeRecord`, `FemCounters`
//! beside the mesh, the walls and the subcycling levels. Options and their defaults: `FemOptions`.
//!
//! Methods and their sources: docs/numerics.md §1. Measured behaviour (mesh convergence, the
//! discharge rules, speed, the insert): docs/validation.md, "The FEM rung: measured behaviour".

pub mod ale;
pub mod contact;
pub mod element;
pub mod filling;
pub mod insert;
pub mod material;
pub mod mesh;
pub mod polygon;
mod solver;

pub use solver::{FemCounters, FemOptionError, FemOptions, FemSolver, JAM_WINDOW_S};
