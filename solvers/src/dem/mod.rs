//! The particle rung (DEM): spheres and rigid multi-sphere clumps with Hertz–Mindlin contacts,
//! analytic walls, a periodic wedge, coarse-graining and reduced stiffness, filled, stored and
//! discharged as in the EDEM studies of docs/theory.md §5(c)–(d), checked against closed forms and
//! LIGGGHTS. Methods and their sources: docs/numerics.md §2.
//!
//! Shape: `contact` (Hertz–Mindlin, rolling resistance: constant torque or EPSD) → `clump` (mass
//! and inertia of a union of spheres) → `walls` (analytic segments swept about the axis) →
//! `broad_phase` (cell list, Verlet skin) → `contact_state` (the springs a contact keeps between
//! steps, each body's sums) → `force_loop` (one body's pairs, walls and gravity) → `system`
//! (bodies, half neighbour list with history slots, one step of velocity Verlet; its events in
//! `counters`) → `level` and `setup` (what a resolution level models; the template, laws, step,
//! count and walls a run derives from its scene) → `solver` (filling, storage, discharge,
//! probes); `stress` (the bed's Love–Weber stress on a grid of rings, for the calibration).
//!
//! Each pair is computed once by its owner (the lower id) and the reaction gathered by the
//! partner through a precomputed list, so no thread writes another body's sums and a run is
//! bitwise identical for any rayon pool size (`tests/dem_runs.rs`). Measured figures: docs/validation.md
//! ("The bench", D5) and `tools/liggghts/` (commands in its README, logs in `results/`).

pub mod broad_phase;
pub mod clump;
pub mod contact;
pub mod contact_state;
pub mod counters;
pub mod filling;
mod force_loop;
pub mod level;
pub mod math;
mod probe_state;
pub mod setup;
pub mod solver;
pub mod stress;
pub mod system;
pub mod walls;

pub use counters::DemCounters;
pub use setup::{DemSetup, wall_band_count};
pub use solver::DemSolver;
