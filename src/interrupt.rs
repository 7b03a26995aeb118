//! Ctrl-C and SIGTERM on the command line: the first sets a cancel flag that the long commands
//! (`run`, `validate`, `sweep`, `bench`, `calibrate`) check between two solver advances, so they
//! write what they have; a second one exits at once.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use crate::error::INTERRUPTED;

/// How long after the first interrupt a second one is taken as "exit now, drop the partial
/// results": `timeout`, batch schedulers and `kill -INT -<pgid>` deliver one interrupt to the
/// process and to its group, twice within microseconds, and that pair must still write the run.
pub const SECOND_SIGNAL_GRACE: Duration = Duration::from_secs(1);

/// The command line's cancel flag, made once in `main` and handed to each subcommand. It stays
/// unset until [`Interrupt::catch`] has installed the handler and a signal came.
#[derive(Debug, Clone, Default)]
pub struct Interrupt {
    flag: Arc<AtomicBool>,
}

impl Interrupt {
    /// A flag that nothing has set.
    pub fn new() -> Interrupt {
        Interrupt::default()
    }

    /// Installs the Ctrl-C / SIGTERM handler that sets the flag (it runs on a thread of its own,
    /// so it may print). A second signal exits with [`INTERRUPTED`] at once, but only one that
    /// comes at least [`SECOND_SIGNAL_GRACE`] after the first was acknowledged. Commands that
    /// never call it (the terminal UI, the window) keep the default handling of Ctrl-C.
    pub fn catch(&self) {
        let flag = Arc::clone(&self.flag);
        let mut first: Option<Instant> = None;
        let _ = ctrlc::set_handler(move || {
            let now = Instant::now();
            match first {
                None => {
                    first = Some(now);
                    flag.store(true, Ordering::SeqCst);
                    eprintln!("interrupted: writing what was computed (interrupt again to exit at once)");
                }
                Some(t) if now.duration_since(t) >= SECOND_SIGNAL_GRACE => {
                    std::process::exit(i32::from(INTERRUPTED));
                }
                // the same interrupt delivered to the process and to its group
                Some(_) => {}
            }
        });
    }

    /// The flag itself, for the solvers' loops that take an `&AtomicBool`.
    pub fn flag(&self) -> &AtomicBool {
        &self.flag
    }

    /// True once an interrupt came.
    pub fn is_set(&self) -> bool {
        self.flag.load(Ordering::SeqCst)
    }
}
