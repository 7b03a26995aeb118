//! Filling in layers (Wang, Lu & Ooi 2015, Powder Technol. 282:43–54, §3: eight layers, each
//! activated stress-free and loaded by its gravity through a smooth amplitude, brought to
//! equilibrium before the next), and the kinetic-energy criterion that says when the solid is
//! quasi-static (docs/numerics.md §1.8).

/// Abaqus "smooth step" amplitude between 0 and 1 over ξ ∈ [0, 1]:
/// a(ξ) = ξ³ (10 − 15 ξ + 6 ξ²) (Abaqus Analysis User's Guide, *AMPLITUDE, DEFINITION=SMOOTH STEP).
#[inline]
pub fn smooth_step(xi: f64) -> f64 {
    let x = xi.clamp(0.0, 1.0);
    x * x * x * (10.0 - 15.0 * x + 6.0 * x * x)
}

/// Time over which a new layer's gravity is ramped, s: a few periods of the fundamental
/// (quarter-wave) mode of the column filled so far, T₁ = 4 H / c.
pub fn ramp_time(height_m: f64, wave_speed_m_s: f64) -> f64 {
    2.0 * 4.0 * height_m / wave_speed_m_s
}

/// Mass-proportional damping rate that critically damps the column's fundamental mode,
/// η = 2 ω₁ with ω₁ = π c / (2 H), 1/s.
pub fn critical_damping_rate(height_m: f64, wave_speed_m_s: f64) -> f64 {
    2.0 * std::f64::consts::PI * wave_speed_m_s / (2.0 * height_m)
}

/// Quasi-static when the kinetic energy is below `ratio` times the elastic strain energy.
#[inline]
pub fn is_quasi_static(kinetic: f64, elastic: f64, ratio: f64) -> bool {
    elastic > 0.0 && kinetic <= ratio * elastic
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_smooth_step_starts_and_ends_flat() {
        assert_eq!(smooth_step(0.0), 0.0);
        assert_eq!(smooth_step(1.0), 1.0);
        assert!((smooth_step(0.5) - 0.5).abs() < 1e-12);
        let h = 1e-6;
        assert!((smooth_step(h) - smooth_step(0.0)) / h < 1e-9);
        assert!((smooth_step(1.0) - smooth_step(1.0 - h)) / h < 1e-9);
    }
}
