//! The steady discharge window and the wall pressure over it: the one place that says which part of
//! a discharge the reported figures (rate, discharge pressure, its peak) are taken over (the
//! window itself, and the wall history it is read from, are `snapshot` types).
//!
//! The window runs from a fifth of the way into the discharge to its end, or to the moment 80 % of
//! the mass had left if the run went that far (the emptying silo's last fifth has a falling rate).
//! The start matches the flow channel's steady median (`steady_start_s`): the first fifth holds the
//! start-up transient of the outlet opening.

use super::discharge::SteadyRate;
use crate::snapshot::SteadyWindow;

/// The steady window of a mass-out series `(t s after opening, kg out)` of a silo holding
/// `total_kg`; `None` before the discharge has lasted longer than zero.
pub fn steady_window(series: &[(f64, f64)], total_kg: f64) -> Option<SteadyWindow> {
    let t_last = series.last()?.0;
    let t80 = series.iter().find(|(_, m)| total_kg > 0.0 && *m >= 0.8 * total_kg).map(|p| p.0);
    let end_s = t80.unwrap_or(t_last).min(t_last);
    (end_s > 0.0).then_some(SteadyWindow { start_s: 0.2 * end_s, end_s })
}

/// Least-squares slope of mass out against time over the samples inside `window`, kg/s; `None`
/// with fewer than three samples there.
pub fn rate_over(series: &[(f64, f64)], window: SteadyWindow) -> Option<SteadyRate> {
    let pts: Vec<(f64, f64)> =
        series.iter().copied().filter(|(t, _)| *t >= window.start_s && *t <= window.end_s).collect();
    super::discharge::fit_line(&pts)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A run to 10 % at a constant rate: the window is its last four fifths; one past 80 % ends
    /// where 80 % had left.
    #[test]
    fn the_steady_window_is_the_last_four_fifths_up_to_80_percent_out() {
        let series: Vec<(f64, f64)> = (0..=100).map(|i| (0.1 * i as f64, 0.1 * i as f64)).collect();
        let w = steady_window(&series, 100.0).unwrap();
        assert_eq!((w.start_s, w.end_s), (2.0, 10.0));
        let w = steady_window(&series, 10.0).unwrap();
        assert!((w.end_s - 8.0).abs() < 1e-9 && (w.start_s - 1.6).abs() < 1e-9, "{w:?}");
        let fit = rate_over(&series, w).unwrap();
        assert!((fit.rate_kg_s - 1.0).abs() < 1e-12);
        assert!(steady_window(&[(0.0, 0.0)], 1.0).is_none());
    }
}
