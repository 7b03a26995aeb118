//! siloscope-ui: the terminal front end (`tui`), reading the engine's `Snapshot`s.

pub mod tui;

/// The ratatui version this crate draws with (for tools that render its buffers, e.g. to PNG).
pub use ratatui;
