//! siloscope-ui: the model both front ends edit (`model`), the terminal front end (`tui`) and,
//! with the feature `gui`, the native window (`gui`), both reading the engine's `Snapshot`s.

#[cfg(feature = "gui")]
pub mod gui;
pub mod keymap;
pub mod model;
pub mod tui;
pub mod whatif;

/// The ratatui version this crate draws with (for tools that render its buffers, e.g. to PNG).
pub use ratatui;
