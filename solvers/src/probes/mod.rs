//! Probes: turn a solver's state into what the user asks about — wall pressure per height band,
//! the section's mean vertical stress and the filling state it gives (K and the mobilised wall friction),
//! the velocity field on an (r, z) grid, the flow channel boundary, the discharge curve, and whether the outlet flows.
//! Shared by the FEM and DEM rungs so both answer with the same definitions.

mod discharge;
mod flow_channel;
mod outflow;
mod section;
mod steady;
mod velocity;
mod wall;

pub use discharge::{SteadyRate, steady_rate};
pub use flow_channel::{
    FlowChannel, SteadyWallIntersection, flow_channel, steady_start_s, steady_wall_intersection,
};
pub use outflow::{EMPTYING_FRACTION, JAMMED_SHARE, Outflow, OutflowWatch, THROTTLED_SHARE};
pub use section::{FILL_WINDOW, SectionAverage, SectionSample, SectionStress, filling_state};
pub use steady::{rate_over, steady_window};
pub use velocity::VelocityAccumulator;
pub use wall::{WallAverage, WallBands};
