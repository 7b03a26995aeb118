//! The wall's loads in a snapshot: one profile along the wall, and its history through a discharge
//! binned in time, from which the steady window's mean and peak are read.

use serde::{Deserialize, Serialize};

/// Width of the windows whose mean wall pressure gives a level's peak discharge pressure, s of
/// simulated time (the flow channel's velocity window; the source papers of docs/theory.md §5
/// report 2 s means likewise).
pub const PEAK_WINDOW_S: f64 = 2.0;

/// Narrowest time bin of [`WallHistory`], s; bins double in width as a discharge grows long.
const FIRST_BIN_S: f64 = 0.25;

/// Most bins a [`WallHistory`] keeps before it merges pairs (bounds its memory at a few hundred kB).
const MAX_BINS: usize = 256;

/// The part of a discharge that the steady figures are taken over, s after the outlet opened.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SteadyWindow {
    /// Start of the window, s after the outlet opened.
    pub start_s: f64,
    /// End of the window, s after the outlet opened.
    pub end_s: f64,
}

impl SteadyWindow {
    /// Duration of the window, s.
    pub fn duration_s(&self) -> f64 {
        self.end_s - self.start_s
    }
}

/// Wall loads at one height.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct WallSample {
    /// Height above the outlet plane, m.
    pub z_m: f64,
    /// Wall normal pressure, Pa (compression positive).
    pub p_normal_pa: f64,
    /// Wall friction traction along the wall's meridian, Pa: positive when the solid drags the wall
    /// down (towards the outlet on a hopper), as EN 1991-4's p_w.
    pub p_shear_pa: f64,
    /// The solid's sliding speed along the wall's meridian, m/s, positive downwards: the mean over
    /// the band's contacts weighted by their normal forces (NaN where the rung does not say, as an
    /// imported run).
    pub slip_m_s: f64,
}

/// Wall loads along the wall, ordered by height.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct WallProfile {
    /// The wall loads, one per height, increasing in height.
    pub samples: Vec<WallSample>,
}

impl WallProfile {
    /// The normal pressure at height `z`, m, linear between samples and clamped to the ends, Pa;
    /// `None` for an empty profile.
    pub fn normal_pressure_at(&self, z: f64) -> Option<f64> {
        interpolate_by(&self.samples, z, |s| (s.z_m, s.p_normal_pa))
    }
}

/// Wall normal pressure and friction along the wall through a discharge, summed into bins of simulated time so
/// that the mean over any window, and the peak of its 2 s means, can be read afterwards at bounded
/// memory: bins start 0.25 s wide and double (pairs merged) whenever there would be more than 256.
/// Heights are kept one by one: a profile may leave some out (the FEM drops the bands above the
/// sinking free surface), and each height's mean counts the profiles that had it.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct WallHistory {
    /// Every height seen, m, increasing.
    z_m: Vec<f64>,
    /// Width of every bin, s (0 before the first profile).
    bin_s: f64,
    /// Per bin and height: summed normal pressure and friction, Pa, and the number of profiles
    /// summed.
    bins: Vec<Vec<(f64, f64, u32)>>,
}

impl WallHistory {
    /// Adds the profile seen `t_s` after the outlet opened.
    pub fn add(&mut self, t_s: f64, profile: &WallProfile) {
        if !t_s.is_finite() || t_s < 0.0 || profile.samples.is_empty() {
            return;
        }
        if self.bin_s == 0.0 {
            self.bin_s = FIRST_BIN_S;
        }
        let mut k = (t_s / self.bin_s) as usize;
        while k >= MAX_BINS {
            self.merge_pairs();
            k = (t_s / self.bin_s) as usize;
        }
        let n = self.z_m.len();
        if self.bins.len() <= k {
            self.bins.resize(k + 1, vec![(0.0, 0.0, 0); n]);
        }
        for s in profile.samples.iter().filter(|s| s.z_m.is_finite()) {
            let i = match self.z_m.binary_search_by(|z| z.total_cmp(&s.z_m)) {
                Ok(i) => i,
                Err(i) => {
                    self.z_m.insert(i, s.z_m);
                    self.bins.iter_mut().for_each(|b| b.insert(i, (0.0, 0.0, 0)));
                    i
                }
            };
            let cell = &mut self.bins[k][i];
            cell.0 += s.p_normal_pa;
            cell.1 += s.p_shear_pa;
            cell.2 += 1;
        }
    }

    fn merge_pairs(&mut self) {
        let merged = self
            .bins
            .chunks(2)
            .map(|pair| {
                let mut sum = pair[0].clone();
                if let Some(b) = pair.get(1) {
                    sum.iter_mut().zip(b).for_each(|(a, x)| {
                        a.0 += x.0;
                        a.1 += x.1;
                        a.2 += x.2;
                    });
                }
                sum
            })
            .collect();
        self.bins = merged;
        self.bin_s *= 2.0;
    }

    /// Width of the time bins now, s (the resolution of window starts and ends).
    pub fn bin_s(&self) -> f64 {
        self.bin_s
    }

    /// Mean normal pressure per height over the bins whose middle lies in `[a, b]`, `(z m, Pa)`,
    /// for the heights seen there; `None` when no profile fell there.
    pub fn mean_between(&self, a: f64, b: f64) -> Option<Vec<(f64, f64)>> {
        self.profile_between(a, b).map(|p| p.samples.iter().map(|s| (s.z_m, s.p_normal_pa)).collect())
    }

    /// The mean wall profile — normal pressure and friction per height — over the bins whose
    /// middle lies in `[a, b]` (the slip is not kept: NaN); `None` when no profile fell there.
    pub fn profile_between(&self, a: f64, b: f64) -> Option<WallProfile> {
        let mut sum = vec![(0.0, 0.0, 0u32); self.z_m.len()];
        for (k, bin) in self.bins.iter().enumerate() {
            let mid = (k as f64 + 0.5) * self.bin_s;
            if mid >= a && mid <= b {
                sum.iter_mut().zip(bin).for_each(|(acc, x)| {
                    acc.0 += x.0;
                    acc.1 += x.1;
                    acc.2 += x.2;
                });
            }
        }
        let samples: Vec<WallSample> = self
            .z_m
            .iter()
            .zip(&sum)
            .filter(|(_, s)| s.2 > 0)
            .map(|(z, s)| WallSample {
                z_m: *z,
                p_normal_pa: s.0 / f64::from(s.2),
                p_shear_pa: s.1 / f64::from(s.2),
                slip_m_s: f64::NAN,
            })
            .collect();
        (!samples.is_empty()).then_some(WallProfile { samples })
    }

    /// Mean over `window` and the largest of its consecutive `PEAK_WINDOW_S` means (from the
    /// window's start), or the window's mean where that is larger (a window shorter than two
    /// of them holds one, which can read below the whole), of the normal pressure at height `z`
    /// (linear between band centres), Pa: `(mean, peak)`.
    pub fn level_mean_and_peak(&self, z: f64, window: SteadyWindow) -> Option<(f64, f64)> {
        let at = |profile: &[(f64, f64)]| interpolate(profile, z);
        let mean = at(&self.mean_between(window.start_s, window.end_s)?)?;
        let width = PEAK_WINDOW_S.max(self.bin_s);
        let mut peak = f64::NEG_INFINITY;
        let mut a = window.start_s;
        while a + width <= window.end_s + 1e-9 {
            if let Some(p) = self.mean_between(a, a + width).and_then(|p| at(&p)) {
                peak = peak.max(p);
            }
            a += width;
        }
        Some((mean, peak.max(mean)))
    }
}

/// Linear interpolation in a profile `(z, p)` ordered by height, clamped to its ends.
fn interpolate(profile: &[(f64, f64)], z: f64) -> Option<f64> {
    interpolate_by(profile, z, |p| *p)
}

/// Linear interpolation at height `z` in items ordered by height, each read as `(z, value)` by
/// `at`, clamped to the ends; `None` when there are none.
pub fn interpolate_by<T>(items: &[T], z: f64, at: impl Fn(&T) -> (f64, f64)) -> Option<f64> {
    let first = at(items.first()?);
    if z <= first.0 {
        return Some(first.1);
    }
    for w in items.windows(2) {
        let (a, b) = (at(&w[0]), at(&w[1]));
        if z <= b.0 {
            let t = (z - a.0) / (b.0 - a.0);
            return Some(a.1 + t * (b.1 - a.1));
        }
    }
    items.last().map(|p| at(p).1)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn flat(p: f64) -> WallProfile {
        WallProfile {
            samples: (0..3)
                .map(|i| WallSample { z_m: i as f64, p_normal_pa: p, p_shear_pa: 0.0, slip_m_s: 0.0 })
                .collect(),
        }
    }

    /// Pressure 1 kPa for 4 s then 3 kPa for 2 s, sampled every 0.01 s: the mean over 0–6 s is
    /// 5/3 kPa and the peak 2 s mean 3 kPa; past 64 s the bins double and the means hold.
    #[test]
    fn window_mean_and_peak_of_a_step_in_pressure() {
        let mut h = WallHistory::default();
        for i in 0..600 {
            let t = 0.01 * i as f64 + 0.005;
            h.add(t, &flat(if t < 4.0 { 1000.0 } else { 3000.0 }));
        }
        let (mean, peak) = h.level_mean_and_peak(0.5, SteadyWindow { start_s: 0.0, end_s: 6.0 }).unwrap();
        assert!((mean - 5000.0 / 3.0).abs() < 1e-6, "{mean}");
        assert!((peak - 3000.0).abs() < 1e-6, "{peak}");
        for i in 600..10_000 {
            h.add(0.01 * i as f64 + 0.005, &flat(2000.0));
        }
        assert_eq!(h.bin_s(), 0.5);
        let (mean, _) = h.level_mean_and_peak(1.0, SteadyWindow { start_s: 0.0, end_s: 6.0 }).unwrap();
        assert!((mean - 5000.0 / 3.0).abs() < 1e-6, "{mean}");
    }

    /// The free surface sinks below the top band after 1 s (the FEM then drops it from its
    /// profiles): the bands below keep their whole history, the top band its first second.
    #[test]
    fn a_dropped_top_band_does_not_restart_the_history() {
        let mut h = WallHistory::default();
        for i in 0..400 {
            let t = 0.01 * i as f64 + 0.005;
            let mut p = flat(if t < 2.0 { 1000.0 } else { 2000.0 });
            if t >= 1.0 {
                p.samples.pop();
            }
            h.add(t, &p);
        }
        let m = h.mean_between(0.0, 4.0).unwrap();
        assert_eq!(m.len(), 3);
        assert!((m[0].1 - 1500.0).abs() < 1e-9, "{m:?}");
        assert!((m[2].1 - 1000.0).abs() < 1e-9, "{m:?}");
    }
}
