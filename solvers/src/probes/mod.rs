//! Probes: turn a solver's state into what the user asks about — wall pressure per height band,
//! the velocity field on an (r, z) grid, the flow channel boundary, and the discharge curve.
//! Shared by the FEM and DEM rungs so both answer with the same definitions.

mod discharge;
mod flow_channel;
mod steady;
mod velocity;
mod wall;

pub use discharge::{SteadyRate, steady_rate};
pub use flow_channel::{
    FlowChannel, SteadyWallIntersection, flow_channel, steady_start_s, steady_wall_intersection,
};
pub use steady::{PEAK_WINDOW_S, SteadyWindow, WallHistory, interpolate_by, rate_over, steady_window};
pub use velocity::VelocityAccumulator;
pub use wall::{WallAverage, WallBands};
