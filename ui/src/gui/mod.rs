//! The native window (feature `gui`): the silo to scale with a draggable insert, wall pressure and
//! discharge plots, the controls, and a what-if panel that sweeps the insert height.
//!
//! - [`GuiApp`] holds the window's state; its [`GuiApp::ui`] draws one frame into any `egui::Ui`
//!   (the eframe window, or egui_kittest's harness in the tests) and takes the input;
//! - the scene editing and the engine are the terminal UI's ([`crate::tui::App`]): the window adds
//!   panels, not a second copy of the model;
//! - [`run_window`] opens it with eframe (wgpu renderer).

mod app;
mod plots;
mod silo_view;
mod theme;
mod whatif;

pub use app::{GuiApp, Tab};
pub use plots::pressure_curves;
pub use silo_view::{SiloView, Transform};
pub use whatif::{PANELS, WhatIf};

use siloscope_solvers::engine::Rung;

/// How to open the window.
#[derive(Debug, Clone)]
pub struct WindowOptions {
    /// Preset name or scene TOML path.
    pub preset: String,
    pub rung: Rung,
}

/// Opens the window and runs it until it is closed; a one-line error when the scene cannot load or
/// no window can be made (no display, no GPU or GL driver).
pub fn run_window(opts: &WindowOptions) -> Result<(), String> {
    let scene = siloscope_solvers::scene::resolve_preset(&opts.preset).map_err(|e| e.to_string())?;
    let rung = opts.rung;
    let native = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_inner_size([1280.0, 800.0])
            .with_min_inner_size([800.0, 560.0])
            .with_title("siloscope"),
        ..Default::default()
    };
    eframe::run_native(
        "siloscope",
        native,
        Box::new(move |_cc| Ok(Box::new(Window(GuiApp::new(scene, rung))) as Box<dyn eframe::App>)),
    )
    .map_err(|e| format!("cannot open the window: {e}"))
}

/// The eframe shell around [`GuiApp`].
struct Window(GuiApp);

impl eframe::App for Window {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        self.0.ui(ui);
    }
}
