//! The terminal UI: a silo view, wall pressure and discharge charts, a status bar and controls,
//! drawn with ratatui from the engine's snapshots.
//!
//! - [`App`] holds the state, [`handle`] turns input into changes, [`draw`] draws a frame as a pure
//!   function of the app;
//! - [`run_terminal`] runs it on a real terminal (crossterm), restoring the terminal on every exit
//!   path; [`run_headless`] runs it on ratatui's `TestBackend` and returns the frames as text.

mod app;
mod charts;
mod draw;
mod headless;
mod layout;
mod silo_view;
pub(crate) mod status;
mod terminal;
pub mod theme;
mod whatif_view;

pub use crate::model::{Curves, Model, RUNGS};
pub use app::{Action, App, Overlay, handle, key_of};
pub use draw::draw;
pub use headless::{HeadlessError, HeadlessOptions, buffer_text, render_app, run_headless};
pub use layout::{Areas, MIN_SIZE};
pub use terminal::{TerminalError, TerminalOptions, no_tty_reason, run_terminal};
pub use whatif_view::WhatIfView;
