//! The native window (feature `gui`): the silo to scale with a draggable insert, wall pressure and
//! discharge plots, the controls, and a what-if panel that sweeps the insert height.
//!
//! - [`GuiApp`] holds the window's state; its [`GuiApp::ui`] draws one frame into any `egui::Ui`
//!   (the eframe window, or egui_kittest's harness in the tests) and takes the input;
//! - the scene editing and the engines are the model both front ends share
//!   ([`crate::model::Model`]): the window adds panels, not a second copy of the model;
//! - [`run_window`] opens it with eframe (glow by default, or wgpu: [`Renderer`]).

mod app;
mod material_image;
mod plots;
mod silo_view;
mod theme;
mod transform;
mod whatif;

pub use app::{GuiApp, Tab, key_of};
pub use plots::{mass_out_curves, pressure_curves};
pub use silo_view::SiloView;
pub use transform::Transform;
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
    /// A second rung run beside `rung` on the same scene (`--compare`).
    pub compare: Option<Rung>,
    /// How the window draws.
    pub renderer: Renderer,
}

/// The window's renderer: both run on any GPU; on a software renderer (Mesa's llvmpipe, where
/// there is no GPU) glow draws a frame in about a sixth of wgpu's CPU time (docs/validation.md,
/// the window), so it is the default.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Renderer {
    /// OpenGL through glow.
    #[default]
    Glow,
    /// wgpu (Vulkan, Metal, DirectX 12, OpenGL ES).
    Wgpu,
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
    let compare = opts.compare;
    let native = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_inner_size([1280.0, 800.0])
            .with_min_inner_size([800.0, 560.0])
            .with_title("siloscope"),
        renderer: match opts.renderer {
            Renderer::Glow => eframe::Renderer::Glow,
            Renderer::Wgpu => eframe::Renderer::Wgpu,
        },
        ..Default::default()
    };
    eframe::run_native(
        "siloscope",
        native,
        Box::new(move |cc| {
            let mut app = GuiApp::new(scene, rung);
            // one frame when a snapshot arrives (the engine's frame period caps them at 30 Hz; a
            // zero delay would have egui paint two)
            let ctx = cc.egui_ctx.clone();
            app.model.wake_on_update(move || ctx.request_repaint_after(std::time::Duration::from_millis(1)));
            app.model.reference = reference;
            app.model.reference_dir = reference_dir;
            app.model.compare_with(compare);
            Ok(Box::new(Window(app, FrameStats::default())) as Box<dyn eframe::App>)
        }),
    )
    .map_err(WindowError::from)
}

/// The eframe shell around [`GuiApp`]; with `SILOSCOPE_FRAME_STATS` set it prints, every 300
/// frames or 10 s, the time spent drawing the frame's widgets and the interval between frames (the whole
/// frame: widgets, tessellation, the renderer and the wait for the next repaint).
struct Window(GuiApp, FrameStats);

#[derive(Default)]
struct FrameStats {
    last: Option<std::time::Instant>,
    /// When the current batch of figures began (a batch ends at 300 frames or after 10 s).
    first: Option<std::time::Instant>,
    draw_ms: Vec<f64>,
    interval_ms: Vec<f64>,
    /// eframe's own figure for the frame before: its widgets, tessellation and rendering.
    work_ms: Vec<f64>,
    /// The window's count of updates when the current batch began.
    updates_before: u64,
}

fn mean_p99(v: &mut [f64]) -> (f64, f64) {
    v.sort_by(f64::total_cmp);
    let mean = v.iter().sum::<f64>() / v.len().max(1) as f64;
    (mean, v.get((v.len() * 99 / 100).min(v.len().saturating_sub(1))).copied().unwrap_or(0.0))
}

impl eframe::App for Window {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        let start = std::time::Instant::now();
        if let Some(c) = frame.info().cpu_usage {
            self.1.work_ms.push(c as f64 * 1e3);
        }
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
        let flush = s.first.get_or_insert(start).elapsed().as_secs_f64() >= 10.0;
        if s.draw_ms.len() >= 300 || flush {
            s.first = Some(start);
            let (d, dp) = mean_p99(&mut s.draw_ms);
            let (i, ip) = mean_p99(&mut s.interval_ms);
            let (w, wp) = mean_p99(&mut s.work_ms);
            eprintln!(
                "{} frames ({} with a new update): widgets mean {d:.2} ms, p99 {dp:.2} ms; frame work mean {w:.1} ms, p99 {wp:.1} ms; frame interval mean {i:.1} ms, p99 {ip:.1} ms",
                s.draw_ms.len(),
                self.0.updates - s.updates_before
            );
            s.updates_before = self.0.updates;
            s.draw_ms.clear();
            s.interval_ms.clear();
            s.work_ms.clear();
        }
    }
}
