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
//! - discharge of a flat-floored silo flows: a discharging run refines the outlet to four elements
//!   across its radius (`FemOptions::discharge_outlet_elements`), the elements under Oldal's
//!   free-fall arch carry no stress and only their weight (`free_fall_zone`), the outlet nodes
//!   move at the arch's free-fall speed, and an element loosened below 80 % of the bulk density
//!   carries no stress until compacted back (`disconnect_density_fraction`: the contact-free state
//!   of granular matter, Dunatunga & Kamrin 2015). Each of these is named in the run's warnings.
//!   With one element across the outlet radius, or without the disconnected state, the mesh holds
//!   an element-scale arch (or a one-element rathole) over the outlet and the run ends "jammed".
//!   The outflow rate is bounded by the prescribed arch speed (Oldal's rate times the density of
//!   the outlet elements over the bulk's). Edinburgh coarse (690 elements): 0.73 kg/s (Beverloo
//!   0.80, Oldal 0.81), flow channel at the wall 0.5–0.7 m, discharge/filling wall pressure
//!   1.2–1.3, hourglass/elastic energy < 0.01, mass balance 1e-14. Not yet to 30 %: near 10 %
//!   discharged (~300 s) the stable step starts to shrink (2.8e-5 s from 7e-5 s; a first run
//!   collapsed there with the axis nodes of the lowest rows below the outlet plane), and the run
//!   is ~1.9 s of wall time per simulated second.
//! - Hopper discharges diverge within a fraction of a second and are stopped with a warning. The
//!   insert is not meshed yet.

pub mod ale;
pub mod contact;
pub mod element;
pub mod filling;
pub mod material;
pub mod mesh;
mod solver;

pub use solver::{FemOptions, FemSolver};
