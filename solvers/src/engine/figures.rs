//! `RunFigures`: the few numbers a what-if compares between runs — rate, wall pressure at the
//! named levels over the steady window, the largest overpressure, the flow channel, the insert's
//! load — read from a finished (or stopped) run's `Snapshot` with one set of definitions for
//! every rung. `summary.json` and the sweep's rows both carry them.

use serde::{Deserialize, Serialize};

use crate::analytic::AnalyticModel;
use crate::probes::{rate_over, steady_start_s, steady_wall_intersection, steady_window};
use crate::scene::Scene;
use crate::snapshot::{Rung, Snapshot, SteadyWindow, WallProfile};

/// Heights where the filling pressure is below this fraction of its peak are left out of the
/// discharge/filling ratio (near the free surface both pressures go to zero and their ratio is
/// noise).
const RATIO_FLOOR: f64 = 0.25;

/// Wall normal pressure at one named level, kPa.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LevelFigures {
    /// The level's name, as the scene gives it.
    pub name: String,
    /// Height above the outlet plane, m.
    pub z_m: f64,
    /// At the end of storage.
    pub p_fill_kpa: Option<f64>,
    /// Mean over the steady window.
    pub p_discharge_mean_kpa: Option<f64>,
    /// Largest 2 s mean within the steady window (`probes::PEAK_WINDOW_S`), at least the mean.
    pub p_discharge_peak_kpa: Option<f64>,
}

/// The largest ratio of steady discharge to filling pressure along the wall, and where.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PeakRatio {
    /// Steady discharge over filling wall normal pressure, at heights where the filling pressure
    /// is at least a quarter of its peak.
    pub ratio: f64,
    /// Height of the ratio, m above the outlet plane.
    pub z_m: f64,
}

/// The flow channel's meeting with the wall over the steady windows, m.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FlowChannelHeight {
    /// Median height over the windows, m above the outlet plane.
    pub median_m: f64,
    /// Least height over the windows, m above the outlet plane.
    pub min_m: f64,
    /// Greatest height over the windows, m above the outlet plane.
    pub max_m: f64,
}

/// The comparable figures of one run.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct RunFigures {
    /// The part of the discharge the rate and discharge pressures are taken over; `None` for a
    /// run that did not discharge, and for the analytic rung (its curves are steady by
    /// definition).
    pub steady_window: Option<SteadyWindow>,
    /// Simulated discharge time, s after the outlet opened (0 without discharge).
    pub discharge_time_s: f64,
    /// Steady discharge rate, kg/s: the slope over the steady window (the analytic rung: Beverloo).
    pub discharge_rate_kg_s: Option<f64>,
    /// Coefficient of determination of that slope (`None` for the analytic rung).
    pub discharge_rate_r_squared: Option<f64>,
    /// The named levels, bottom up as the scene lists them.
    pub levels: Vec<LevelFigures>,
    /// The named level nearest the transition (the hopper's top, or a flat floor), by name.
    pub transition_level: Option<String>,
    /// The largest ratio of steady discharge to filling pressure along the wall, and its height
    /// (`None` without a steady discharge profile or a filling one).
    pub peak_ratio: Option<PeakRatio>,
    /// Where the flow channel meets the wall: the steady median and range of the FEM's velocity
    /// windows, or the one figure of a rung without windows (min = max = median).
    pub flow_channel: Option<FlowChannelHeight>,
    /// `"mass"` when the flow channel meets the wall at the transition (within 5 % of the radius),
    /// else `"funnel"`; `None` before any discharge or without a flow channel.
    pub flow_pattern: Option<&'static str>,
    /// Volume of stagnant solid, m³ (the FEM's and the DEM's velocity grids by the same
    /// criterion; `None` for the analytic rung and before the discharge).
    pub stagnant_volume_m3: Option<f64>,
    /// Mean downward load on the insert during the discharge, N (FEM with an insert).
    pub insert_load_discharge_n: Option<f64>,
    /// The same at the end of storage, N.
    pub insert_load_filling_n: Option<f64>,
}

/// `p` Pa in kPa rounded to 0.1 Pa (`None` when not finite), as the run files write it.
pub(super) fn kpa(p: Option<f64>) -> Option<f64> {
    p.filter(|v| v.is_finite()).map(|v| (v * 1e-3 * 1e4).round() / 1e4)
}

impl RunFigures {
    /// Reads the figures of `snap`, a run of `scene`.
    pub fn of(scene: &Scene, snap: &Snapshot) -> RunFigures {
        let simulated = snap.rung != Rung::Analytic;
        let window = if simulated { steady_window(&snap.discharge_series, snap.mass_total_kg) } else { None };
        let discharge_time_s =
            if simulated { snap.discharge_series.last().map_or(0.0, |p| p.0) } else { 0.0 };
        let fit = window.and_then(|w| rate_over(&snap.discharge_series, w));
        let rate = match fit {
            Some(f) => Some(f.rate_kg_s),
            None if !simulated => snap.metrics.analytic().map(|m| m.beverloo_kg_s),
            None => None,
        };
        let history = |z: f64| window.and_then(|w| snap.wall_history.level_mean_and_peak(z, w));
        // the analytic rung is evaluated at the level itself, not read off its plotted profile
        let model = (!simulated).then(|| AnalyticModel::new(scene));
        let levels = scene
            .levels
            .iter()
            .map(|l| {
                let fill = snap.wall_filling.as_ref().and_then(|p| p.normal_pressure_at(l.z_m));
                let (fill, mean, peak) = match (&model, history(l.z_m)) {
                    (Some(m), _) => {
                        let a = m.at(l.z_m);
                        (Some(a.en_fill), Some(a.kinematic_discharge), Some(a.kinematic_discharge))
                    }
                    (None, Some((m, p))) => (fill, Some(m), Some(p)),
                    (None, None) => (fill, None, None),
                };
                LevelFigures {
                    name: l.name.clone(),
                    z_m: l.z_m,
                    p_fill_kpa: kpa(fill),
                    p_discharge_mean_kpa: kpa(mean),
                    p_discharge_peak_kpa: kpa(peak),
                }
            })
            .collect();
        let tz = scene.geometry.transition_z();
        let transition_level = scene
            .levels
            .iter()
            .min_by(|a, b| (a.z_m - tz).abs().total_cmp(&(b.z_m - tz).abs()))
            .map(|l| l.name.clone());
        let steady_profile: Option<Vec<(f64, f64)>> = match window {
            Some(w) => snap.wall_history.mean_between(w.start_s, w.end_s),
            None if !simulated => snap
                .wall_discharge_avg
                .as_ref()
                .map(|p| p.samples.iter().map(|s| (s.z_m, s.p_normal_pa)).collect()),
            None => None,
        };
        let peak_ratio = match (&steady_profile, &snap.wall_filling) {
            (Some(d), Some(f)) => peak_ratio(d, f),
            _ => None,
        };
        let steady_fcb = steady_wall_intersection(&snap.fcb_windows, steady_start_s(&snap.fcb_windows));
        let flow_channel = match steady_fcb {
            Some(s) => Some(FlowChannelHeight { median_m: s.median_m, min_m: s.min_m, max_m: s.max_m }),
            None if snap.discharged_fraction > 0.0 || !simulated => {
                snap.fcb_wall_z_m.map(|z| FlowChannelHeight { median_m: z, min_m: z, max_m: z })
            }
            None => None,
        };
        let g = &scene.geometry;
        let flow_pattern = match flow_channel.map(|f| f.median_m) {
            _ if simulated && snap.discharged_fraction <= 0.0 => None,
            Some(z) if z <= g.transition_z() + 0.05 * g.radius_m => Some("mass"),
            _ if snap.flow_channel.is_empty() => None,
            _ => Some("funnel"),
        };
        let fem = snap.metrics.fem();
        let finite = |v: Option<f64>| v.filter(|v| v.is_finite());
        RunFigures {
            steady_window: window,
            discharge_time_s,
            discharge_rate_kg_s: rate,
            discharge_rate_r_squared: fit.map(|f| f.r_squared),
            levels,
            transition_level,
            peak_ratio,
            flow_channel,
            flow_pattern,
            stagnant_volume_m3: finite(fem.map(|m| m.stagnant_volume_m3))
                .or(finite(snap.metrics.dem().and_then(|m| m.stagnant_volume_m3)))
                .filter(|_| snap.discharged_fraction > 0.0),
            insert_load_discharge_n: finite(fem.and_then(|m| m.insert_load_discharge_n)),
            insert_load_filling_n: finite(fem.and_then(|m| m.insert_load_filling_n)),
        }
    }

    /// The figures of the level named `name`.
    pub fn level(&self, name: &str) -> Option<&LevelFigures> {
        self.levels.iter().find(|l| l.name == name)
    }
}

/// The largest discharge/filling ratio along the wall over the heights where the filling pressure
/// reaches `RATIO_FLOOR` of its peak.
fn peak_ratio(discharge: &[(f64, f64)], filling: &WallProfile) -> Option<PeakRatio> {
    let fill_peak =
        filling.samples.iter().map(|s| s.p_normal_pa).filter(|p| p.is_finite()).reduce(f64::max)?;
    if fill_peak <= 0.0 {
        return None;
    }
    discharge
        .iter()
        .filter_map(|&(z, pd)| {
            let pf = filling.normal_pressure_at(z)?;
            (pf >= RATIO_FLOOR * fill_peak && pd.is_finite()).then_some(PeakRatio { ratio: pd / pf, z_m: z })
        })
        .max_by(|a, b| a.ratio.total_cmp(&b.ratio))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::resolve_preset;
    use crate::snapshot::{Stage, WallSample};

    fn linear(p_per_m: f64) -> WallProfile {
        WallProfile {
            samples: (0..9)
                .map(|i| WallSample {
                    z_m: 0.5 * i as f64,
                    p_normal_pa: p_per_m * 0.5 * i as f64,
                    p_shear_pa: 0.0,
                    slip_m_s: 0.0,
                })
                .collect(),
        }
    }

    /// A FEM-like run of 10 s at 2 kg/s whose wall pressure is 1.2× the filling pressure for the
    /// first 6 s and 1.5× after: the window is 2–10 s, the rate 2 kg/s, A5's mean the time-weighted
    /// 4/8 × 1.2 + 4/8 × 1.5 of its filling pressure and its peak the 1.5×; the steady mean is 1.35× along the whole wall.
    #[test]
    fn figures_over_the_steady_window() {
        let scene = resolve_preset("edinburgh-flat").unwrap();
        let mut snap = Snapshot::empty(Rung::Fem, "edinburgh-flat");
        snap.stage = Stage::Done;
        snap.mass_total_kg = 1000.0;
        snap.discharged_fraction = 0.02;
        snap.wall_filling = Some(linear(1000.0));
        snap.discharge_series = (0..=1000).map(|i| (0.01 * i as f64, 0.02 * i as f64)).collect();
        for i in 0..1000 {
            let t = 0.01 * i as f64 + 0.005;
            snap.wall_history.add(t, &linear(if t < 6.0 { 1200.0 } else { 1500.0 }));
        }
        let f = RunFigures::of(&scene, &snap);
        let w = f.steady_window.unwrap();
        assert!((w.start_s - 2.0).abs() < 1e-9 && (w.end_s - 10.0).abs() < 1e-9, "{w:?}");
        assert!((f.discharge_rate_kg_s.unwrap() - 2.0).abs() < 1e-9);
        let a5 = f.level("A5").unwrap();
        let z = a5.z_m;
        assert!((a5.p_fill_kpa.unwrap() - z).abs() < 1e-4);
        assert!((a5.p_discharge_mean_kpa.unwrap() - z * 1.35).abs() < 1e-4, "{a5:?}");
        assert!((a5.p_discharge_peak_kpa.unwrap() - z * 1.5).abs() < 1e-4, "{a5:?}");
        assert!((f.peak_ratio.unwrap().ratio - 1.35).abs() < 1e-9);
        assert_eq!(f.transition_level.as_deref(), Some("A5"));
    }
}
