//! Two runs of one scene set side by side, band by band — the filling and the steady-discharge wall
//! pressure and their ratio in wall bands wide enough to average a particle run's contacts, where
//! the flow channel meets the wall, the stagnant volume, the rate — with what each run cost. The
//! first run is the one compared (the continuum), the second the reference (the particles).

use std::fmt::Write as _;

use super::run_files::RunCurves;
use crate::scene::Geometry;
use crate::snapshot::WallProfile;

/// How many bands a comparison splits the cylinder's fill into by default (bands as tall as a
/// radius on the flat model silo: about ten 2 d particle bands each); a hopper's wall gets two.
pub const CYLINDER_BANDS: usize = 4;
/// How many bands a comparison splits a hopper's wall into.
pub const HOPPER_BANDS: usize = 2;

/// A band of the wall, (name, lowest z, highest z), m: `H1`… up the hopper, `C1`… up the cylinder.
#[derive(Debug, Clone, PartialEq)]
pub struct Band {
    /// The band's name: `H1`… up the hopper, `C1`… up the cylinder.
    pub name: String,
    /// Lowest height of the band, m above the outlet plane (included).
    pub z_lo: f64,
    /// Highest height of the band, m above the outlet plane (excluded).
    pub z_hi: f64,
}

/// The wall bands of a comparison on `g`: the hopper's wall (if any) in `HOPPER_BANDS`, the
/// cylinder from the transition to the level surface in `cylinder_bands` equal bands.
pub fn comparison_bands(g: &Geometry, cylinder_bands: usize) -> Vec<Band> {
    let mut out = Vec::new();
    let z_t = g.transition_z();
    let split = |name: &str, lo: f64, hi: f64, n: usize, out: &mut Vec<Band>| {
        for i in 0..n {
            let (a, b) = (lo + (hi - lo) * i as f64 / n as f64, lo + (hi - lo) * (i + 1) as f64 / n as f64);
            out.push(Band { name: format!("{name}{}", i + 1), z_lo: a, z_hi: b });
        }
    };
    if z_t > 0.0 {
        split("H", 0.0, z_t, HOPPER_BANDS, &mut out);
    }
    split("C", z_t, g.surface_z(), cylinder_bands.max(1), &mut out);
    out
}

/// The mean normal pressure of a profile's samples in `[lo, hi)`, Pa; `None` when none lies there.
pub fn band_mean(profile: &WallProfile, lo: f64, hi: f64) -> Option<f64> {
    let p: Vec<f64> = profile
        .samples
        .iter()
        .filter(|s| s.z_m >= lo && s.z_m < hi && s.p_normal_pa.is_finite())
        .map(|s| s.p_normal_pa)
        .collect();
    (!p.is_empty()).then(|| p.iter().sum::<f64>() / p.len() as f64)
}

/// The height of the level surface the bed of `g` sinks to when `fraction` of it has left, m: a
/// band above it has the sinking surface pass through it in the steady window, and its steady
/// pressure is not a steady one.
pub fn surface_after(g: &Geometry, fraction: f64) -> f64 {
    g.level_height_of_volume((1.0 - fraction.clamp(0.0, 1.0)) * g.bed_volume())
}

/// One run's figures in one band, Pa.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BandFigures {
    /// Mean wall normal pressure at the end of filling and storage, Pa (`None`: no sample there).
    pub fill_pa: Option<f64>,
    /// Mean wall normal pressure of the steady discharge, Pa (`None`: no sample there).
    pub steady_pa: Option<f64>,
}

impl BandFigures {
    /// Steady discharge over filling pressure.
    pub fn ratio(&self) -> Option<f64> {
        match (self.steady_pa, self.fill_pa) {
            (Some(d), Some(f)) if f > 0.0 => Some(d / f),
            _ => None,
        }
    }
}

/// A band of both runs.
#[derive(Debug, Clone, PartialEq)]
pub struct BandRow {
    /// The band of the wall.
    pub band: Band,
    /// The compared run's figures in it.
    pub a: BandFigures,
    /// The reference run's figures in it.
    pub b: BandFigures,
    /// Whether the sinking surface passes through the band before either run ends
    /// ([`surface_after`]): its steady figures are shown but not compared.
    pub swept: bool,
}

/// The relative difference of `a` from the reference `b`, (a − b) / b.
fn rel(a: Option<f64>, b: Option<f64>) -> Option<f64> {
    match (a, b) {
        (Some(a), Some(b)) if b.abs() > 0.0 => Some((a - b) / b),
        _ => None,
    }
}

/// Two runs side by side.
#[derive(Debug, Clone)]
pub struct RunComparison {
    /// The runs' labels (their rung, or "LIGGGHTS").
    pub labels: [String; 2],
    /// The wall bands, bottom up.
    pub rows: Vec<BandRow>,
    /// Where the flow channel meets the wall (steady median, or once), m.
    pub flow_channel_m: [Option<f64>; 2],
    /// Stagnant volume, m³.
    pub stagnant_m3: [Option<f64>; 2],
    /// Steady discharge rate, kg/s.
    pub rate_kg_s: [Option<f64>; 2],
    /// Wall-clock cost, s.
    pub wall_time_s: [Option<f64>; 2],
}

impl RunComparison {
    /// `a` against the reference `b` on the silo `g`, in [`comparison_bands`] with
    /// `cylinder_bands` in the cylinder. The steady profile is a run's mean over its steady window
    /// (the whole discharge's mean for a folder that does not hold it).
    pub fn of(g: &Geometry, a: &RunCurves, b: &RunCurves, cylinder_bands: usize) -> RunComparison {
        let steady =
            |c: &RunCurves| if c.steady.samples.is_empty() { c.discharge.clone() } else { c.steady.clone() };
        let (sa, sb) = (steady(a), steady(b));
        let surface = surface_after(g, a.discharged_fraction.max(b.discharged_fraction));
        let rows = comparison_bands(g, cylinder_bands)
            .into_iter()
            .map(|band| {
                let of = |c: &RunCurves, s: &WallProfile| BandFigures {
                    fill_pa: band_mean(&c.filling, band.z_lo, band.z_hi),
                    steady_pa: band_mean(s, band.z_lo, band.z_hi),
                };
                BandRow { a: of(a, &sa), b: of(b, &sb), swept: band.z_hi > surface + 1e-9, band }
            })
            .collect();
        let both = |f: &dyn Fn(&RunCurves) -> Option<f64>| [f(a), f(b)];
        RunComparison {
            labels: [a.label().to_string(), b.label().to_string()],
            rows,
            flow_channel_m: both(&|c| c.figures.flow_channel.map(|f| f.median_m)),
            stagnant_m3: both(&|c| c.figures.stagnant_volume_m3),
            rate_kg_s: both(&|c| c.figures.discharge_rate_kg_s),
            wall_time_s: both(&|c| c.wall_time_s),
        }
    }

    /// The band where the filling pressures differ most, and by how much, (a − b) / b.
    pub fn worst_filling(&self) -> Option<(&str, f64)> {
        self.worst(|r| rel(r.a.fill_pa, r.b.fill_pa))
    }

    /// The band below the sinking surface where the discharge/filling ratios differ most, and by
    /// how much, (a − b) / b.
    pub fn worst_ratio(&self) -> Option<(&str, f64)> {
        self.worst(|r| if r.swept { None } else { rel(r.a.ratio(), r.b.ratio()) })
    }

    /// The band below the sinking surface where the steady discharge pressures differ most, and
    /// by how much.
    pub fn worst_steady(&self) -> Option<(&str, f64)> {
        self.worst(|r| if r.swept { None } else { rel(r.a.steady_pa, r.b.steady_pa) })
    }

    fn worst(&self, f: impl Fn(&BandRow) -> Option<f64>) -> Option<(&str, f64)> {
        self.rows
            .iter()
            .filter_map(|r| f(r).map(|d| (r.band.name.as_str(), d)))
            .max_by(|x, y| x.1.abs().total_cmp(&y.1.abs()))
    }

    /// `compare.csv`: `band,z_lo_m,z_hi_m,a_fill_kpa,b_fill_kpa,a_steady_kpa,b_steady_kpa,a_ratio,b_ratio`
    /// (empty where a run has no value).
    pub fn csv(&self) -> String {
        let v = |x: Option<f64>, k: f64| x.map_or(String::new(), |x| format!("{:.4}", x * k));
        let mut out = String::from(
            "band,z_lo_m,z_hi_m,a_fill_kpa,b_fill_kpa,a_steady_kpa,b_steady_kpa,a_ratio,b_ratio\n",
        );
        for r in &self.rows {
            let _ = writeln!(
                out,
                "{},{:.4},{:.4},{},{},{},{},{},{}",
                r.band.name,
                r.band.z_lo,
                r.band.z_hi,
                v(r.a.fill_pa, 1e-3),
                v(r.b.fill_pa, 1e-3),
                v(r.a.steady_pa, 1e-3),
                v(r.b.steady_pa, 1e-3),
                v(r.a.ratio(), 1.0),
                v(r.b.ratio(), 1.0),
            );
        }
        out
    }

    /// The comparison as a Markdown table (kPa, the differences in % of the reference), with the
    /// flow channel, stagnant volume, rate and cost lines under it.
    pub fn table(&self) -> String {
        let [la, lb] = &self.labels;
        let kpa = |p: Option<f64>| p.map_or("—".into(), |p| format!("{:.2}", p * 1e-3));
        let pct = |d: Option<f64>| d.map_or("—".into(), |d| format!("{:+.0} %", 100.0 * d));
        let two = |x: Option<f64>| x.map_or("—".into(), |x| format!("{x:.2}"));
        let mut t = format!(
            "| band | z, m | filling {la} / {lb}, kPa | diff. | steady discharge {la} / {lb}, kPa | diff. | ratio {la} / {lb} | diff. |\n| --- | --- | --- | --- | --- | --- | --- | --- |\n"
        );
        for r in &self.rows {
            let _ = writeln!(
                t,
                "| {}{} | {:.3}–{:.3} | {} / {} | {} | {} / {} | {} | {} / {} | {} |",
                r.band.name,
                if r.swept { " †" } else { "" },
                r.band.z_lo,
                r.band.z_hi,
                kpa(r.a.fill_pa),
                kpa(r.b.fill_pa),
                pct(rel(r.a.fill_pa, r.b.fill_pa)),
                kpa(r.a.steady_pa),
                kpa(r.b.steady_pa),
                pct(rel(r.a.steady_pa, r.b.steady_pa)),
                two(r.a.ratio()),
                two(r.b.ratio()),
                pct(rel(r.a.ratio(), r.b.ratio())),
            );
        }
        let m = |x: Option<f64>, unit: &str, digits: usize| {
            x.map_or("—".into(), |x| format!("{x:.digits$} {unit}"))
        };
        if self.rows.iter().any(|r| r.swept) {
            t.push_str("\n† the sinking surface passes through the band before the runs end: its steady figures are not compared\n");
        }
        let _ = writeln!(
            t,
            "\nflow channel at the wall: {} / {}; stagnant volume: {} / {}; rate: {} / {}; cost: {} / {} wall",
            m(self.flow_channel_m[0], "m", 3),
            m(self.flow_channel_m[1], "m", 3),
            m(self.stagnant_m3[0].map(|v| v * 1e3), "l", 2),
            m(self.stagnant_m3[1].map(|v| v * 1e3), "l", 2),
            m(self.rate_kg_s[0], "kg/s", 3),
            m(self.rate_kg_s[1], "kg/s", 3),
            m(self.wall_time_s[0], "s", 1),
            m(self.wall_time_s[1], "s", 1),
        );
        t
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::snapshot::WallSample;

    fn linear(p_per_m: f64, n: usize, top: f64) -> WallProfile {
        WallProfile {
            samples: (0..n)
                .map(|i| {
                    let z = (i as f64 + 0.5) * top / n as f64;
                    WallSample {
                        z_m: z,
                        p_normal_pa: p_per_m * (top - z),
                        p_shear_pa: 0.0,
                        slip_m_s: f64::NAN,
                    }
                })
                .collect(),
        }
    }

    /// The flat model silo's cylinder in four bands of a radius each; the band mean of a linear
    /// profile is its value at the band's middle, whatever the sampling (120 FEM bands or 23 DEM
    /// ones); a run 10 % above the reference everywhere reads +10 % in every band and a ratio
    /// difference of 0.
    #[test]
    fn two_linear_profiles_compare_band_by_band() {
        let g = crate::scene::resolve_preset("flat-model").unwrap().geometry;
        let bands = comparison_bands(&g, 4);
        assert_eq!(bands.len(), 4);
        assert!((bands[1].z_lo - 0.1).abs() < 1e-12 && (bands[3].z_hi - 0.4).abs() < 1e-12);
        let fine = linear(10e3, 120, 0.45);
        let coarse = linear(10e3, 23, 0.45);
        let mid = 10e3 * (0.45 - 0.15);
        assert!((band_mean(&fine, 0.1, 0.2).unwrap() / mid - 1.0).abs() < 1e-9);
        assert!((band_mean(&coarse, 0.1, 0.2).unwrap() / mid - 1.0).abs() < 0.02);
        let run = |fill: &WallProfile, steady: &WallProfile| RunCurves {
            solver: "fem".into(),
            filling: fill.clone(),
            steady: steady.clone(),
            ..RunCurves::default()
        };
        let a = run(&linear(11e3, 120, 0.45), &linear(13.2e3, 120, 0.45));
        let b = run(&linear(10e3, 120, 0.45), &linear(12e3, 120, 0.45));
        let c = RunComparison::of(&g, &a, &b, 4);
        assert!(c.rows.iter().all(|r| !r.swept), "no discharge, no band swept");
        let (_, fill) = c.worst_filling().unwrap();
        assert!((fill - 0.1).abs() < 1e-9, "{fill}");
        assert!(c.worst_ratio().unwrap().1.abs() < 1e-9);
        assert!(c.table().contains("| C2 | 0.100–0.200 |"), "{}", c.table());
        // a third out: the level surface sinks from 0.4 to 0.267 m, through C3 and C4
        assert!((surface_after(&g, 1.0 / 3.0) - 0.4 * 2.0 / 3.0).abs() < 1e-9);
        let (a3, b3) =
            (RunCurves { discharged_fraction: 1.0 / 3.0, ..a }, RunCurves { discharged_fraction: 0.2, ..b });
        let swept: Vec<bool> = RunComparison::of(&g, &a3, &b3, 4).rows.iter().map(|r| r.swept).collect();
        assert_eq!(swept, [false, false, true, true]);
    }
}
