//! The value parsers the subcommands' options share, and the solver threads' option.

use crate::error::CliError;

/// A simulated time in seconds: finite and positive.
pub fn parse_seconds(text: &str) -> Result<f64, String> {
    let t: f64 = text.trim().parse().map_err(|_| format!("{text:?} is not a number"))?;
    if !(t.is_finite() && t > 0.0) {
        return Err(format!("the time must be a positive number of seconds, got {t}"));
    }
    Ok(t)
}

/// The FEM's stiffness factor: a number in [0.001, 1].
pub fn parse_stiffness(text: &str) -> Result<f64, String> {
    let s: f64 = text.trim().parse().map_err(|_| format!("{text:?} is not a number"))?;
    if !(1e-3..=1.0).contains(&s) {
        return Err(format!("the stiffness factor must lie in [0.001, 1], got {s}"));
    }
    Ok(s)
}

/// A discharged mass fraction: a number in [0, 1].
pub fn parse_fraction(text: &str) -> Result<f64, String> {
    let f: f64 = text.trim().parse().map_err(|_| format!("{text:?} is not a number"))?;
    if !(0.0..=1.0).contains(&f) {
        return Err(format!("the fraction must lie in [0, 1], got {f}"));
    }
    Ok(f)
}

/// Sets the size of rayon's global pool (`--threads`; `None`: all cores); bad input names the
/// option.
pub fn set_threads(threads: Option<u16>) -> Result<(), CliError> {
    match threads {
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(usize::from(n))
            .build_global()
            .map_err(|e| CliError::BadInput(format!("--threads: {e}"))),
        None => Ok(()),
    }
}
