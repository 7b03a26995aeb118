//! The command line's one error type: every subcommand returns it, and `main` turns it into the
//! line on stderr and the exit status in one place.

use std::process::ExitCode;

/// Exit status of a command stopped by Ctrl-C or SIGTERM (128 + SIGINT, as a shell reports it).
pub const INTERRUPTED: u8 = 130;

/// Why a subcommand did not succeed; the variant decides the exit status.
#[derive(Debug, Clone, PartialEq)]
pub enum CliError {
    /// Bad input (a field, a file, an option): exit status 2, the message names what to change.
    BadInput(String),
    /// A command that failed on its own (no display, an output it could not write) rather than on
    /// its input: exit status 1.
    Failed(String),
    /// Some of a sweep's cases failed, each reported on its own line and counted in the sweep's
    /// summary line: exit status 1 with no further line.
    CasesFailed,
    /// Stopped by Ctrl-C or SIGTERM after writing what was computed: exit status
    /// [`INTERRUPTED`]; the message, where there is one, says what was left undone (`None`: the
    /// command has said so itself).
    Interrupted(Option<String>),
}

impl CliError {
    /// The exit status: 2 for bad input, [`INTERRUPTED`] for an interrupt, 1 for the rest.
    pub fn exit_code(&self) -> ExitCode {
        ExitCode::from(match self {
            CliError::BadInput(_) => 2,
            CliError::Failed(_) | CliError::CasesFailed => 1,
            CliError::Interrupted(_) => INTERRUPTED,
        })
    }

    /// The line `error: …` on stderr, for the variants that carry a message.
    pub fn report(&self) {
        match self {
            CliError::CasesFailed | CliError::Interrupted(None) => {}
            _ => eprintln!("error: {self}"),
        }
    }
}

impl std::fmt::Display for CliError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            CliError::BadInput(m) | CliError::Failed(m) | CliError::Interrupted(Some(m)) => f.write_str(m),
            CliError::CasesFailed => f.write_str("some cases failed"),
            CliError::Interrupted(None) => f.write_str("interrupted"),
        }
    }
}

impl std::error::Error for CliError {}

/// Bad input from any error that prints as its one-line message.
pub fn bad_input(message: impl std::fmt::Display) -> CliError {
    CliError::BadInput(message.to_string())
}

/// A command's own failure from any error that prints as its one-line message.
pub fn failed(message: impl std::fmt::Display) -> CliError {
    CliError::Failed(message.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Bad input exits 2, an interrupt 130, every other failure 1; the message is the text given.
    #[test]
    fn the_variant_decides_the_exit_status() {
        assert_eq!(bad_input("x").exit_code(), ExitCode::from(2));
        assert_eq!(failed("x").exit_code(), ExitCode::from(1));
        assert_eq!(CliError::CasesFailed.exit_code(), ExitCode::from(1));
        assert_eq!(CliError::Interrupted(None).exit_code(), ExitCode::from(130));
        assert_eq!(CliError::Interrupted(Some("y".into())).exit_code(), ExitCode::from(130));
        assert_eq!(bad_input("--set: no such field").to_string(), "--set: no such field");
    }
}
