//! The steady discharge rate: a least-squares line through mass-out against time between 20 % and
//! 80 % discharged (the wheat DEM paper of docs/theory.md §5(d) reports a constant rate there).

/// A fitted steady discharge rate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteadyRate {
    /// Slope of mass out against time, kg/s.
    pub rate_kg_s: f64,
    /// Coefficient of determination of the linear fit.
    pub r_squared: f64,
    /// Number of samples in the fit.
    pub samples: usize,
}

/// Fits mass out (kg) against time (s) over the samples with `lo·total ≤ m ≤ hi·total`; `None` when
/// fewer than three samples fall in the window.
pub fn steady_rate(series: &[(f64, f64)], total_kg: f64, lo: f64, hi: f64) -> Option<SteadyRate> {
    let pts: Vec<(f64, f64)> =
        series.iter().copied().filter(|(_, m)| *m >= lo * total_kg && *m <= hi * total_kg).collect();
    fit_line(&pts)
}

/// Least-squares line through `(t s, m kg)` points; `None` with fewer than three points or no spread
/// in time.
pub(super) fn fit_line(pts: &[(f64, f64)]) -> Option<SteadyRate> {
    if pts.len() < 3 {
        return None;
    }
    let n = pts.len() as f64;
    let (mt, mm) = pts.iter().fold((0.0, 0.0), |(a, b), (t, m)| (a + t / n, b + m / n));
    let (sxy, sxx, syy) = pts.iter().fold((0.0, 0.0, 0.0), |(a, b, c), (t, m)| {
        (a + (t - mt) * (m - mm), b + (t - mt).powi(2), c + (m - mm).powi(2))
    });
    if sxx <= 0.0 {
        return None;
    }
    let slope = sxy / sxx;
    let r2 = if syy > 0.0 { sxy * sxy / (sxx * syy) } else { 1.0 };
    Some(SteadyRate { rate_kg_s: slope, r_squared: r2, samples: pts.len() })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_straight_line_fits_exactly_between_20_and_80_percent() {
        let series: Vec<(f64, f64)> = (0..=100).map(|i| (i as f64 * 0.1, 0.5 * i as f64 * 0.1)).collect();
        let fit = steady_rate(&series, 5.0, 0.2, 0.8).unwrap();
        assert!((fit.rate_kg_s - 0.5).abs() < 1e-12);
        assert!((fit.r_squared - 1.0).abs() < 1e-12);
        assert_eq!(fit.samples, 61);
    }
}
