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
//!   the outlet elements over the bulk's).
//! - The refined outlet makes the axis column as thin as an outlet element up to the free surface;
//!   the centre line drains fastest, and a one-element pit at the axis of the free surface sheared
//!   the top elements of that column until the stable step collapsed near 10 % discharged. The ALE
//!   targets now even out any free-surface slope steeper than the angle of repose (volume kept,
//!   the fields of the targets without the limiter carried over, so the avalanche neither
//!   compacts nor loosens; `limit_surface_slope`, `avalanche_fields`), reported in the warnings.
//!   FIGURES_EDINBURGH
//! - Hoppers: a discharging hopper run grades its rows from a first row of 0.2 outlet radii
//!   (`FemOptions::discharge_hopper_first_row`; a first row taller than the outlet held an
//!   element-scale plate over the emptied outlet row and jammed), and a free-fall element
//!   compacted beyond the bulk density carries stress again. FIGURES_HOPPER
//!   A cohesion that bridges the outlet by Jenike's criterion (B_c = H(θ) σ_c / γ) is named in
//!   the warnings: the León wheat's 2 kPa bridges 0.35 m and the continuum jams, as it should.
//! - Speed: FIGURES_SPEED
//! - The insert is not meshed yet.

pub mod ale;
pub mod contact;
pub mod element;
pub mod filling;
pub mod material;
pub mod mesh;
mod solver;

pub use solver::{FemOptions, FemSolver};
