//! Wall pressure per height band: contact forces summed over a band, divided by the band's wall area.

use crate::scene::Geometry;
use crate::snapshot::{WallProfile, WallSample};

/// The edges of `n` equal height bands from the outlet plane to the top of the wall, m, increasing
/// (`WallBands` and `SectionStress` share them, so that a wall band and its section band match).
pub(super) fn band_edges(geometry: &Geometry, n: usize) -> Vec<f64> {
    let top = geometry.top_z();
    (0..=n).map(|i| top * i as f64 / n as f64).collect()
}

/// The band of `edges` (from [`band_edges`]) that height `z`, m, falls in; `None` outside them.
#[inline]
pub(super) fn band_of(edges: &[f64], z: f64) -> Option<usize> {
    let n = edges.len().checked_sub(1).filter(|&n| n > 0)?;
    let top = edges[n];
    if !z.is_finite() || z < 0.0 || z > top {
        return None;
    }
    Some(((z / top * n as f64) as usize).min(n - 1))
}

/// Height bands along the wall (cylinder and hopper) that collect contact forces.
#[derive(Debug, Clone)]
pub struct WallBands {
    /// Band edges, m above the outlet plane, increasing.
    edges: Vec<f64>,
    /// Wall area of each band, m² (already multiplied by the modelled sector fraction).
    area: Vec<f64>,
    normal: Vec<f64>,
    shear: Vec<f64>,
    /// Σ N v_slip and Σ N over the contacts that report a slip, N m/s and N.
    slip: Vec<f64>,
    slip_weight: Vec<f64>,
}

impl WallBands {
    /// `n` equal bands from the outlet plane to the top of the wall, for a model that holds the
    /// fraction `sector_fraction` of the full circle (1 for axisymmetric FEM rings, θ/360° for a
    /// DEM wedge).
    pub fn new(geometry: &Geometry, n: usize, sector_fraction: f64) -> Self {
        let n = n.max(1);
        let edges = band_edges(geometry, n);
        let area = edges
            .windows(2)
            .map(|w| {
                // Lateral area of the frustum between the two heights: π (r1 + r2) × slant length.
                let (r1, r2) = (geometry.wall_radius_at(w[0]), geometry.wall_radius_at(w[1]));
                let slant = ((w[1] - w[0]).powi(2) + (r2 - r1).powi(2)).sqrt();
                std::f64::consts::PI * (r1 + r2) * slant * sector_fraction
            })
            .collect();
        WallBands {
            edges,
            area,
            normal: vec![0.0; n],
            shear: vec![0.0; n],
            slip: vec![0.0; n],
            slip_weight: vec![0.0; n],
        }
    }

    /// Clears the collected forces.
    pub fn clear(&mut self) {
        self.normal.iter_mut().for_each(|f| *f = 0.0);
        self.shear.iter_mut().for_each(|f| *f = 0.0);
        self.slip.iter_mut().for_each(|f| *f = 0.0);
        self.slip_weight.iter_mut().for_each(|f| *f = 0.0);
    }

    /// Adds a wall contact force at height z: normal (compression positive) and friction along
    /// the wall (`WallSample::p_shear_pa`'s sign), N, with the solid's slip speed there, m/s
    /// (positive downwards; NaN when unknown).
    pub fn add(&mut self, z: f64, f_normal: f64, f_shear: f64, slip: f64) {
        let Some(i) = band_of(&self.edges, z) else { return };
        self.normal[i] += f_normal;
        self.shear[i] += f_shear;
        self.add_slip(i, f_normal, slip);
    }

    /// Adds the slip `slip` (m/s) of a contact of normal force `f_normal` (N) to band `i`.
    #[inline]
    fn add_slip(&mut self, i: usize, f_normal: f64, slip: f64) {
        if slip.is_finite() && f_normal > 0.0 {
            self.slip[i] += f_normal * slip;
            self.slip_weight[i] += f_normal;
        }
    }

    /// Adds a wall contact force that acts over the wall between heights `z_lo` and `z_hi` (a
    /// node's tributary segment), split among the bands in proportion to the overlap, N, with its
    /// slip speed (m/s, as for `add`). Falls back to `add` at the low end for a zero-length segment.
    pub fn add_spread(&mut self, z_lo: f64, z_hi: f64, f_normal: f64, f_shear: f64, slip: f64) {
        let (lo, hi) = (z_lo.min(z_hi), z_lo.max(z_hi));
        if !(lo.is_finite() && hi.is_finite()) {
            return;
        }
        if hi - lo <= 0.0 {
            self.add(lo, f_normal, f_shear, slip);
            return;
        }
        let top = *self.edges.last().unwrap_or(&1.0);
        let (c_lo, c_hi) = (lo.max(0.0), hi.min(top));
        if c_hi <= c_lo {
            return;
        }
        let n = self.normal.len();
        let i0 = ((c_lo / top * n as f64) as usize).min(n - 1);
        let i1 = ((c_hi / top * n as f64) as usize).min(n - 1);
        for i in i0..=i1 {
            let overlap = (c_hi.min(self.edges[i + 1]) - c_lo.max(self.edges[i])).max(0.0);
            let w = overlap / (hi - lo);
            self.normal[i] += w * f_normal;
            self.shear[i] += w * f_shear;
            self.add_slip(i, w * f_normal, slip);
        }
    }

    /// Pressure per band (force over area), at band centres.
    pub fn profile(&self) -> WallProfile {
        let samples = self
            .edges
            .windows(2)
            .enumerate()
            .map(|(i, w)| WallSample {
                z_m: 0.5 * (w[0] + w[1]),
                p_normal_pa: self.normal[i] / self.area[i],
                p_shear_pa: self.shear[i] / self.area[i],
                slip_m_s: if self.slip_weight[i] > 0.0 {
                    self.slip[i] / self.slip_weight[i]
                } else {
                    f64::NAN
                },
            })
            .collect();
        WallProfile { samples }
    }
}

/// Running time average of wall profiles, height by height: a profile may leave out heights (the
/// FEM drops the bands above the sinking free surface), and each height is averaged over the
/// profiles that had it.
#[derive(Debug, Clone, Default)]
pub struct WallAverage {
    /// Per height seen, by height: (z m, summed normal Pa, summed shear Pa, profiles counted,
    /// summed slip m/s, profiles with a slip).
    sum: Vec<(f64, f64, f64, u32, f64, u32)>,
    count: usize,
}

impl WallAverage {
    /// Adds one profile to the average.
    pub fn add(&mut self, p: &WallProfile) {
        for s in &p.samples {
            if !s.z_m.is_finite() {
                continue;
            }
            let k = match self.sum.binary_search_by(|e| e.0.total_cmp(&s.z_m)) {
                Ok(k) => k,
                Err(k) => {
                    self.sum.insert(k, (s.z_m, 0.0, 0.0, 0, 0.0, 0));
                    k
                }
            };
            let e = &mut self.sum[k];
            e.1 += s.p_normal_pa;
            e.2 += s.p_shear_pa;
            e.3 += 1;
            if s.slip_m_s.is_finite() {
                e.4 += s.slip_m_s;
                e.5 += 1;
            }
        }
        self.count += 1;
    }

    /// The average so far, or `None` before the first profile.
    pub fn mean(&self) -> Option<WallProfile> {
        (self.count > 0).then(|| WallProfile {
            samples: self
                .sum
                .iter()
                .filter(|e| e.3 > 0)
                .map(|&(z_m, n, t, c, v, cv)| WallSample {
                    z_m,
                    p_normal_pa: n / f64::from(c),
                    p_shear_pa: t / f64::from(c),
                    slip_m_s: if cv > 0 { v / f64::from(cv) } else { f64::NAN },
                })
                .collect(),
        })
    }

    /// Number of profiles averaged.
    pub fn count(&self) -> usize {
        self.count
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A force spread over exactly one band's height gives that band's pressure; spread over two
    /// half bands it splits evenly; nothing is lost inside the wall's height.
    #[test]
    fn a_spread_force_splits_by_overlap_and_sums_to_the_whole() {
        let g = crate::scene::resolve_preset("edinburgh-flat").unwrap().geometry;
        let mut b = WallBands::new(&g, 4, 1.0);
        b.add_spread(1.5, 2.5, 10.0, 4.0, 0.01);
        let p = b.profile();
        let area = 2.0 * std::f64::consts::PI * 0.35 * 1.0;
        assert!((p.samples[1].p_normal_pa * area - 5.0).abs() < 1e-9);
        assert!((p.samples[2].p_normal_pa * area - 5.0).abs() < 1e-9);
        assert!((p.samples[2].p_shear_pa * area - 2.0).abs() < 1e-9);
        assert_eq!(p.samples[0].p_normal_pa, 0.0);
    }

    /// A free surface sinking through the top band (the FEM drops bands above it): the average
    /// keeps every profile of the bands below, instead of starting over when the band set changes.
    #[test]
    fn the_average_keeps_going_when_a_profile_drops_its_top_band() {
        let profile = |n: usize, p: f64| WallProfile {
            samples: (0..n)
                .map(|i| WallSample { z_m: i as f64, p_normal_pa: p, p_shear_pa: 0.0, slip_m_s: 0.0 })
                .collect(),
        };
        let mut avg = WallAverage::default();
        avg.add(&profile(3, 1000.0));
        avg.add(&profile(3, 2000.0));
        avg.add(&profile(2, 3000.0));
        let m = avg.mean().unwrap();
        assert_eq!(m.samples.len(), 3);
        assert!((m.samples[0].p_normal_pa - 2000.0).abs() < 1e-9);
        assert!((m.samples[2].p_normal_pa - 1500.0).abs() < 1e-9);
        assert_eq!(avg.count(), 3);
    }
}
