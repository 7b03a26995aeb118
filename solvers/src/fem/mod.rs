//! The continuum (FEM) rung: axisymmetric explicit finite elements of the bulk solid in a silo —
//! CAX4R-type quadrilaterals with hourglass control, Drucker–Prager plasticity, rigid frictional
//! walls, layered filling, storage, and discharge through an Eulerian outlet with uncoupled ALE
//! (seeds 000, 001; NUMERICS.md).
//!
//! Modules are named after the physical thing: `mesh`, `element`, `material` (Drucker–Prager),
//! `contact` (walls and the outlet), `insert`, `filling`, `ale` (smoothing and remap), `solver`.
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
//!   With one element across the outlet radius, or without the disconnected state, the mesh
//!   holds an element-scale arch (or a one-element rathole) over the outlet and the run ends
//!   "jammed". With two or three, the elements over the emptied outlet cells stood as a dome one
//!   element thick (at yield, at rest) and jammed too, as did the short test column with four
//!   (0.08 kg out, then nothing). A cohesionless solid holds no cavity ceiling: an Eulerian
//!   element over a cell emptied below 30 % of the bulk density now carries no stress
//!   (`ceiling_fraction`; off where Jenike's cohesive arch spans the outlet). The column then
//!   flows at Beverloo's rate (0.79 kg/s), Edinburgh with four elements is unchanged (to 30 %:
//!   the 2 s means within 0.01 kPa, 668.5 kg in 947 s), and two / three elements flow at 0.59 /
//!   0.65 kg/s to 10 % against 0.71, their discharge pressures within 2.2 % / 0.7 %, 1.8× / 1.4×
//!   faster (`FemOptions::outlet_elements`).
//!   The outflow rate is bounded by the prescribed arch speed (Oldal's rate times the density of
//!   the outlet elements over the bulk's).
//! - The refined outlet makes the axis column as thin as an outlet element up to the free surface;
//!   the centre line drains fastest, and a one-element pit at the axis of the free surface sheared
//!   the top elements of that column until the stable step collapsed near 10 % discharged. The ALE
//!   targets now even out any free-surface slope steeper than the angle of repose (volume kept,
//!   the fields of the targets without the limiter carried over, so the avalanche neither
//!   compacts nor loosens; `limit_surface_slope`, `avalanche_fields`), reported in the warnings.
//!   Edinburgh coarse (690 elements) discharges to 30 % (668 kg in 941 s, 0.71 kg/s; Beverloo
//!   0.80, Oldal 0.82) with no NaN and no inverted element; the step stays within 6.0–6.8e-5 s;
//!   mass balance 8e-13; hourglass/elastic energy 0.06 at the end. The flow channel meets the
//!   wall at 0.47–0.70 m (median 0.61 m over the 2 s windows sampled after 10 % discharged; seed
//!   001: 0.7 m). Discharge/filling wall pressure averaged from the opening to 10 %: 1.18–1.21 at
//!   A5…H5; averaged to 30 % it falls to 0.96–1.07 at A5…F5 as the fill level sinks.
//! - Hoppers: a discharging hopper run grades its rows from a first row of 0.2 outlet radii
//!   (`FemOptions::discharge_hopper_first_row`; a first row taller than the outlet held an
//!   element-scale plate over the emptied outlet row and jammed), and a free-fall element
//!   compacted beyond the bulk density carries stress again. corn-hopper coarse (175 elements)
//!   then flows at 0.09 kg/s over the first 20 s (Beverloo 0.080, Oldal 0.099) without NaN;
//!   the classroom hopper at 1.63 kg/s to 30 % (medium 1.66; Beverloo 1.67, the DEM 1.69);
//!   leon-wheat with the preset's c = 2 kPa jams (below); with c = 1 Pa it flows at 89 kg/s
//!   (Oldal 110, Beverloo 125) to 10 % in 1.7 s.
//!   A cohesion that bridges the outlet by Jenike's criterion (B_c = H(θ) σ_c / γ) is named in
//!   the warnings: the León wheat's 2 kPa bridges 0.35 m and the continuum jams, as it should.
//!   Near the end of a hopper's discharge the solid left in the mesh loosens as a whole; once its
//!   mean density is below the disconnection density (past half discharged) the discharge ends
//!   with a warning and its results stand: classroom at 85.6 %, leon-wheat (c = 1 Pa) at 83.4 %.
//!   Before, the remap ran away there (classroom: NaN at 92.7 %, the discharge average dropped).
//! - Damping: the stiffness-proportional damping of the discharge (`stiffness_damping`, ξ = 0.1
//!   of critical at each element's frequency) acts on the elastic strain rate only, β σ̇. On the
//!   whole strain rate, β C:D, it was a viscous stress ξ ρ c L D of the order of the yield stress
//!   in the fast flow over an outlet: the classroom hopper flowed at 0.72 kg/s instead of 1.63,
//!   leon-wheat (c = 1 Pa) at 56 kg/s instead of 89, and Edinburgh with E ×100 hardly at all
//!   (0.01 against 0.71 kg/s over 5 s). Edinburgh's own discharge pressures moved by < 1 %.
//! - Tracers (`solver::tracers`, for flow-pattern pictures: the TUI's left half during a FEM
//!   discharge, `tracers.csv`): seeded in 24 rows when the outlet opens and moved with the
//!   material velocity, bilinear in the element that holds them, every 0.01 s. The volume whose
//!   tracers have left the classroom hopper at 30 % discharged is 29.8 % (it was 19 %: they were
//!   moved for five fine steps at each remap, however long the remap interval).
//! - Speed: ~9e6 element updates/s on one core. The step is set by the few elements round the
//!   outlet, so elements are subcycled (`solver::subcycle`, nodal partition: each node takes 2^L
//!   fine steps at once where all its elements allow it, an element is updated at its finest
//!   node's rate and reads coarser nodes interpolated; three levels on a flat floor, two in a
//!   hopper, whose outlet elements are compressed in bursts that outran a longer cycle). A cycle
//!   in which an element's stable step fell below the fine step is followed by 64 single steps,
//!   and after 100 such overshoots the run single-steps to the end (stated in the warnings):
//!   corn's hopper overshot 74 000 times in 40 s and once diverged after 21 s, on nothing more
//!   than a rounding change. The classroom hopper reaches 100 by 3 s and its 30 % takes 1.2 s
//!   instead of 1.0; corn single-stepped most of the time anyway.
//!   Edinburgh coarse filling + storage + discharge to 10 %: 130 s in `siloscope bench` on one
//!   core (4.9e6 fine steps, 1.05e9 element updates, 8.0e6 per second) — four times the 30 s
//!   asked; every element at its own stable step would still need 6.2e8 updates (77 s at this
//!   cost per update). Above 10 outlet radii (0.21 m) the narrow columns that the outlet's refinement
//!   carries up the structured mesh are tied into blocks up to eight outlet elements wide
//!   (`solver::tied_columns`, `FemOptions::tie_columns_above`: a tied node moves with its row's
//!   two block-edge nodes, linearly in the reference radius, its mass and force going to them),
//!   and a block's elements take the block's stable step: half the element updates (1.05e9
//!   against 2.11e9), the own-step floor from 1.40e9 to 6.2e8; paired to 10 %, 268 s untied
//!   against 189 s with blocks four outlet elements wide and 156 s with eight,
//!   with the mean discharge pressures at A5…H5 within 0.8 % of the untied mesh (5.04 5.06 5.04
//!   4.95 4.83 4.26 2.70 against 5.06 5.04 5.03 4.95 4.83 4.26 2.68 kPa) and the flow channel
//!   meeting the wall at 0.68 against 0.70 m; the filling is the same to 0.01 kPa. Tied from 5
//!   outlet radii instead, the blocks sit in the converging flow: 100 cycles overshot, the run
//!   single-stepped and took longer (268 s paired), and the flow channel met the wall at 1.05 m.
//!   With E ×100 the outlet's elements (untied) overshoot 100 times and the run single-steps to
//!   the end (33.5 s for 5 s of discharge against 36.8 s untied, which did not overshoot).
//!   Seven ALE steps in eight remap only the mesh's Eulerian lower part
//!   (`FemSolver::ale_step_lower`: the rows at their reference heights, up to 1 m in
//!   Edinburgh), where the outlet's fast flow makes the remap due every cycle; the rows above,
//!   whose material moves a hundredth as fast, and the free surface's avalanche limiter wait
//!   for the whole-mesh step. That took 16 % off (paired, to 1 %: 30.2 → 25.4 s), and the
//!   mean discharge pressures to 10 % at A5…H5 moved by at most 0.5 %. A remap in which a face
//!   would sweep more than half its donor is split into up to 64 pieces (`ale::remap_in_pieces`).
//!   The floor of local time stepping on the untied mesh (every element at its own stable step,
//!   counted by the solver as `own_step_element_updates`) is 1.40e9 updates to 10 %, two thirds
//!   of the subcycled count: the 5 mm axis columns need nearly the outlet's step all the way up,
//!   and even with them gone the bulk's elements at their own step would need of the order of
//!   2.6e8 updates (an estimate: some 500 elements of stable step ≈ 6e-4 s for 318 s), 25 s at
//!   this cost per update. From 5 % discharged the step is
//!   set not by the outlet but by the top element of the axis column, loosened in the surface's
//!   crater to 55 % of the bulk density (faster waves): 5.7e-5 s instead of 6.5e-5. The medium
//!   mesh (1720 elements, 807 s) agrees with it to 0.4–2.3 % at A5…G5 and 6 % at H5 (mean
//!   discharge pressures to 10 %); its flow channel meets the wall at 0.56 m against 0.77 m.
//!   Untied, on the refined flat outlet the axis columns run up to the surface, so half the
//!   elements keep the outlet's step; letting the columns fan out above the outlet (`FemOptions::fan_out`,
//!   on request) updates a third of the element-steps and is 1.5× faster, but lowers the wall
//!   pressure averaged to 10 % by 5–7 % at 0.35, 0.70 and 3.5 m and the flow channel's wall
//!   height from 0.77 to 0.47 m (see `FemOptions::fan_out`); against the medium mesh it is
//!   1.2–7.4 % low at A5…G5 and 11.5 % at H5 (with this stop's remap, to 10 %: 162 s against
//!   236 s paired, A5 4.61 and B5 4.89 kPa against the medium mesh's 5.09 and 5.16, and the
//!   hourglass energy 3.3 % of the elastic against 0.3 %: the trapezoids of the fan hourglass).
//!   Selective mass scaling
//!   (`FemOptions::mass_scaling_step_s`, on request, stated in the warnings) does not help: the
//!   outflow is inertia-driven in the converging zone over the outlet, so doubling the step
//!   (4× inertia on 68 outlet elements, 1 % of the mass) halves the rate (0.35 against
//!   0.69 kg/s) and the wall time to 1 % is unchanged (54 s); wall pressures within 2 %, flow
//!   channel 0.68 against 0.63 m. Scaling the inertia of the bulk instead, away from the outlet
//!   (tried, not kept), fails too: the material over the outlet loses its support as it drains,
//!   and mass-scaled material falls at g/S — a void opened in the axis column and the step
//!   collapsed (at ×2000 near the axis), and even ×4 lowered the discharge pressure by 2 % for
//!   a 1.2× gain. Scaling the outlet speed (`outlet_speed_factor`) does not change the
//!   rate either (the supply above the arch limits it). Remapping less often does not pay:
//!   the fastest node of the solid is inside the free-fall zone and triggers a remap every
//!   cycle, and `ale_fraction` 0.15 instead of 0.03 halves the remaps but saves under 5 % of the
//!   wall time per simulated second, at −3 % rate (a remap costs about one sweep of element
//!   updates, once per 8-step cycle).
//! - The insert (`insert`) is cut out of the structured mesh as a block of void elements: one
//!   node column runs along its outside, two node rows along its flat underside and its top (a
//!   cone tip is flattened at a quarter of the insert's radius, stated in the warnings), the rows
//!   end on its corners and on the hopper's transition, and its outline is a rigid frictional
//!   surface (the hopper's μ) for the nodes on it; the remap exchanges nothing with the void, and
//!   the rows around the insert stay Eulerian. Its load is measured from the contact impulses.
//!   Rows along the insert are at most half a face high (two rows per face at least): with one
//!   row per face the coarse corn insert was two elements and its stored load 144 N against
//!   274 N (coarse, two rows), 238 N (medium) and 328 N (fine). corn-hopper against
//!   corn-hopper-insert, 40 s of discharge (2 s means after the first 2 s): T1's discharge
//!   pressure is lower with the insert, as in seed 000's experiment: mean / peak 3.12 / 4.03
//!   against 5.13 / 5.67 kPa (coarse), 3.65 / 4.33 against 5.53 / 5.98 (medium), a third lower;
//!   stored 3.20 against 4.70 (coarse). The insert takes load off the transition and raises the
//!   hopper wall's pressure below it (H4 6.69 against 5.92). The wall profile used to be read in
//!   bands half the radius tall (0.2 m here), which averaged T1, 0.05 mm above the transition,
//!   with the hopper below it, and showed T1 6 % higher with the insert (6.36 against 6.00): it is
//!   now read in 120 bands, finer than the wall's rows (`sampling::WALL_BANDS`).
//!   An inverted cone 1.5 outlet diameters over Edinburgh's outlet (its flat underside 60 mm
//!   over the floor) throttles the outflow to 0.03 kg/s over 30 s, with a warning, and runs
//!   without NaN or inverted elements. Until this stop it flowed at 0.60–0.62 kg/s, and on a
//!   trajectory moved by a rounding change it diverged after 6 s: the underside's nodes over
//!   the cavity under the cone kept downward velocities of 5–10 m/s while the remap put them
//!   back every cycle (their upwind neighbour is inside the insert, so no velocity was taken
//!   from it). The velocity remap now gives a node moved back towards an insert's flat face the
//!   face's normal velocity, zero. The medium mesh flowed at 0.12 kg/s and turned NaN after 32 s:
//!   a node on the underside over the drained cavity kept a subnormal mass (4.9e-313 kg/rad), and
//!   Δt / m overflowed; such a node now stays put like a massless one. With the cavity-ceiling
//!   rule the medium mesh flows at 0.56 kg/s over 60 s (0.72 without the insert), without NaN.
//!   The coarse mesh stays at 0.03 kg/s: under the cone's rim a heap stands at about 42°, steeper
//!   than the angle of repose, and seals the gap that a 35° heap would leave. That is a mesh
//!   artefact, not the continuum's answer (a repose limiter for the Eulerian cells is not done).

pub mod ale;
pub mod contact;
pub mod element;
pub mod filling;
pub mod insert;
pub mod material;
pub mod mesh;
mod solver;

pub use solver::{FemOptions, FemSolver};
