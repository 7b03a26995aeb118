//! Running the app on a real terminal (crossterm): raw mode, alternate screen, mouse; the terminal
//! is restored on every exit path — normal quit, error, or panic.

use std::io::{IsTerminal, Stdout, stdout};
use std::time::{Duration, Instant};

use ratatui::Terminal;
use ratatui::backend::CrosstermBackend;
use ratatui::crossterm::event::{self, DisableMouseCapture, EnableMouseCapture};
use ratatui::crossterm::execute;
use ratatui::crossterm::terminal::{
    EnterAlternateScreen, LeaveAlternateScreen, disable_raw_mode, enable_raw_mode,
};
use siloscope_solvers::scene::{SceneError, resolve_preset};
use siloscope_solvers::snapshot::Rung;

use super::app::{Action, App, handle};
use super::draw::draw;

/// What to run on the terminal.
#[derive(Debug, Clone)]
pub struct TerminalOptions {
    pub preset: String,
    pub rung: Rung,
    /// Another run's curves to draw beside the live one.
    pub reference: Option<siloscope_solvers::engine::RunCurves>,
    /// The folder it was read from (the `o` key reads it again).
    pub reference_dir: Option<std::path::PathBuf>,
    /// A second rung run beside `rung` on the same scene (`--compare`).
    pub compare: Option<Rung>,
}

/// Time between two frames.
const FRAME: Duration = Duration::from_millis(33);

/// Why there is no usable terminal here (piped, CI, dumb terminal), or None if there is one.
pub fn no_tty_reason() -> Option<String> {
    if !stdout().is_terminal() {
        return Some("standard output is not a terminal".into());
    }
    if !std::io::stdin().is_terminal() {
        return Some("standard input is not a terminal".into());
    }
    match std::env::var("TERM") {
        Ok(t) if t == "dumb" => Some("the terminal is dumb (TERM=dumb)".into()),
        Err(_) if cfg!(unix) => Some("TERM is not set".into()),
        _ => None,
    }
}

fn restore() {
    let _ = disable_raw_mode();
    let _ = execute!(stdout(), DisableMouseCapture, LeaveAlternateScreen, ratatui::crossterm::cursor::Show);
}

/// Restores the terminal when dropped (covers `?` returns and unwinding).
struct Restore;

impl Drop for Restore {
    fn drop(&mut self) {
        restore();
    }
}

fn setup() -> std::io::Result<Terminal<CrosstermBackend<Stdout>>> {
    enable_raw_mode()?;
    execute!(stdout(), EnterAlternateScreen, EnableMouseCapture)?;
    let mut t = Terminal::new(CrosstermBackend::new(stdout()))?;
    t.hide_cursor()?;
    t.clear()?;
    Ok(t)
}

/// Why the terminal UI could not run.
#[derive(Debug, thiserror::Error)]
pub enum TerminalError {
    /// The scene could not be loaded.
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// No terminal could be set up (raw mode, the alternate screen): the caller may fall back to
    /// a headless frame.
    #[error("cannot set up the terminal: {0}")]
    Setup(std::io::Error),
    /// The terminal failed while the UI ran.
    #[error("terminal error: {0}")]
    Io(std::io::Error),
}

/// Opens the terminal UI and runs it until the user quits. Errors before the UI is up (no terminal
/// could be set up) come back as `Err` with the terminal left as it was.
pub fn run_terminal(opts: &TerminalOptions) -> Result<(), TerminalError> {
    let scene = resolve_preset(&opts.preset)?;
    let previous = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        restore();
        previous(info);
    }));
    let _restore = Restore;
    let mut terminal = setup().map_err(TerminalError::Setup)?;
    let mut app = App::new(scene, opts.rung);
    app.model.reference = opts.reference.clone();
    app.model.compare_with(opts.compare);
    app.model.reference_dir = opts.reference_dir.clone();
    let result = event_loop(&mut terminal, &mut app);
    app.shutdown();
    result.map_err(TerminalError::Io)
}

fn event_loop(terminal: &mut Terminal<CrosstermBackend<Stdout>>, app: &mut App) -> std::io::Result<()> {
    let mut dirty = true;
    let mut next_frame = Instant::now();
    loop {
        if app.poll_engine() {
            dirty = true;
        }
        if dirty && Instant::now() >= next_frame {
            let size = terminal.size()?;
            app.size = (size.width, size.height);
            terminal.draw(|f| draw(f, app))?;
            dirty = false;
            next_frame = Instant::now() + FRAME;
        }
        let wait = next_frame.saturating_duration_since(Instant::now()).max(Duration::from_millis(5));
        if event::poll(wait)? {
            // Take every pending event before drawing again.
            loop {
                match handle(app, event::read()?) {
                    Action::Quit => return Ok(()),
                    Action::Redraw => dirty = true,
                    Action::None => {}
                }
                if !event::poll(Duration::ZERO)? {
                    break;
                }
            }
        }
    }
}
