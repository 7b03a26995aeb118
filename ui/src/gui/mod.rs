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

use siloscope_solvers::snapshot::Rung;

/// How to open the window.
#[derive(Debug, Clone)]
pub struct WindowOptions {
    /// Preset name or scene TOML path.
    pub preset: String,
    pub rung: Rung,
    /// Another run's curves to draw beside the live one.
    pub reference: Option<siloscope_solvers::engine::RunCurves>,
    /// The folder they were read from (the "reload reference" button reads it again).
    pub reference_dir: Option<std::path::PathBuf>,
}

/// Why the window did not run.
#[derive(Debug, thiserror::Error)]
pub enum WindowError {
    /// The scene could not be loaded (bad input).
    #[error(transparent)]
    Scene(#[from] siloscope_solvers::scene::SceneError),
    /// No window could be made (no display, no GPU or GL driver), or eframe failed while it ran.
    #[error("cannot open the window: {0}")]
    Open(#[from] eframe::Error),
}

/// Opens the window and runs it until it is closed; an error when the scene cannot load or no
/// window can be made.
pub fn run_window(opts: &WindowOptions) -> Result<(), WindowError> {
    let scene = siloscope_solvers::scene::resolve_preset(&opts.preset)?;
    let rung = opts.rung;
    let reference = opts.reference.clone();
    let reference_dir = opts.reference_dir.clone();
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
        Box::new(move |_cc| {
            let mut app = GuiApp::new(scene, rung);
            app.model.reference = reference;
            app.model.reference_dir = reference_dir;
            Ok(Box::new(Window(app, FrameStats::default())) as Box<dyn eframe::App>)
        }),
    )
    .map_err(WindowError::from)
}

/// The eframe shell around [`GuiApp`]; with `SILOSCOPE_FRAME_STATS` set it prints, every 300
/// frames, the time spent drawing the frame's widgets and the interval between frames (the whole
/// frame: widgets, tessellation, the renderer and the wait for the next repaint).
struct Window(GuiApp, FrameStats);

#[derive(Default)]
struct FrameStats {
    last: Option<std::time::Instant>,
    draw_ms: Vec<f64>,
    interval_ms: Vec<f64>,
}

fn mean_p99(v: &mut [f64]) -> (f64, f64) {
    v.sort_by(f64::total_cmp);
    let mean = v.iter().sum::<f64>() / v.len().max(1) as f64;
    (mean, v.get((v.len() * 99 / 100).min(v.len().saturating_sub(1))).copied().unwrap_or(0.0))
}

impl eframe::App for Window {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        let start = std::time::Instant::now();
        self.0.ui(ui);
        if std::env::var_os("SILOSCOPE_FRAME_STATS").is_none() {
            return;
        }
        let s = &mut self.1;
        s.draw_ms.push(start.elapsed().as_secs_f64() * 1e3);
        if let Some(last) = s.last {
            s.interval_ms.push((start - last).as_secs_f64() * 1e3);
        }
        s.last = Some(start);
        if s.draw_ms.len() >= 300 {
            let (d, dp) = mean_p99(&mut s.draw_ms);
            let (i, ip) = mean_p99(&mut s.interval_ms);
            eprintln!(
                "{} frames: widgets mean {d:.2} ms, p99 {dp:.2} ms; frame interval mean {i:.1} ms, p99 {ip:.1} ms",
                s.draw_ms.len()
            );
            s.draw_ms.clear();
            s.interval_ms.clear();
        }
    }
}
