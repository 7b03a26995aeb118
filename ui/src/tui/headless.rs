//! Headless runs: the same app drawn on ratatui's `TestBackend`, no terminal needed; frames come
//! out as text.

use std::io::Write;
use std::time::{Duration, Instant};

use ratatui::Terminal;
use ratatui::backend::TestBackend;
use ratatui::buffer::Buffer;
use siloscope_solvers::scene::{SceneError, resolve_preset};
use siloscope_solvers::snapshot::Rung;

use super::app::App;
use super::draw::draw;

/// What to run headless.
#[derive(Debug, Clone)]
pub struct HeadlessOptions {
    pub frames: usize,
    /// Columns × rows.
    pub size: (u16, u16),
    pub preset: String,
    pub rung: Rung,
    /// Wall-clock time the simulation advances between two frames.
    pub frame_period: Duration,
    /// Another run's curves to draw beside the live one.
    pub reference: Option<siloscope_solvers::engine::RunCurves>,
    /// A second rung run beside `rung` on the same scene (`--compare`).
    pub compare: Option<Rung>,
}

/// Timings of a headless run.
#[derive(Debug, Clone, Default)]
pub struct HeadlessStats {
    /// From the call to the first frame drawn (scene loaded, engine started, first update in).
    pub first_frame: Duration,
    /// Time to draw each frame.
    pub draw_times: Vec<Duration>,
}

/// The buffer as text: one line per row, trailing blanks removed.
pub fn buffer_text(buf: &Buffer) -> String {
    let mut out = String::new();
    for y in 0..buf.area.height {
        let mut line = String::new();
        for x in 0..buf.area.width {
            line.push_str(buf[(buf.area.x + x, buf.area.y + y)].symbol());
        }
        out.push_str(line.trim_end());
        out.push('\n');
    }
    out
}

/// Draws `app` once on a `TestBackend` of `w`×`h` and returns the buffer.
pub fn render_app(app: &App, w: u16, h: u16) -> Buffer {
    let mut terminal = Terminal::new(TestBackend::new(w, h)).expect("TestBackend never fails");
    terminal.draw(|f| draw(f, app)).expect("TestBackend never fails");
    terminal.backend().buffer().clone()
}

/// Why a headless run stopped early.
#[derive(Debug, thiserror::Error)]
pub enum HeadlessError {
    /// The scene could not be loaded (bad input).
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// A frame could not be written to the output.
    #[error("cannot write the frame: {0}")]
    Write(#[from] std::io::Error),
}

/// Runs the app for `frames` frames and writes each as text to `out`, the simulation advancing in
/// the background between frames.
pub fn run_headless(opts: &HeadlessOptions, out: &mut dyn Write) -> Result<HeadlessStats, HeadlessError> {
    let t0 = Instant::now();
    let scene = resolve_preset(&opts.preset)?;
    let mut app = App::new(scene, opts.rung);
    app.model.reference = opts.reference.clone();
    app.model.compare_with(opts.compare);
    app.size = opts.size;
    app.model.wait_for_engine(Duration::from_secs(2));
    let (w, h) = opts.size;
    let mut terminal = Terminal::new(TestBackend::new(w, h)).expect("TestBackend never fails");
    let mut stats = HeadlessStats::default();
    for i in 0..opts.frames {
        if i > 0 {
            std::thread::sleep(opts.frame_period);
            app.poll_engine();
        }
        let t = Instant::now();
        terminal.draw(|f| draw(f, &app)).expect("TestBackend never fails");
        stats.draw_times.push(t.elapsed());
        if i == 0 {
            stats.first_frame = t0.elapsed();
        }
        let text = buffer_text(terminal.backend().buffer());
        let sim_t = app.model.current_update().map_or(0.0, |u| u.snapshot.time_s);
        writeln!(out, "── frame {}/{} ({w}×{h}, simulated t {sim_t:.3} s) ──", i + 1, opts.frames)
            .and_then(|_| out.write_all(text.as_bytes()))?;
    }
    app.shutdown();
    Ok(stats)
}
