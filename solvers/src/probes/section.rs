//! The mean vertical stress across the silo's section per height band — Janssen's σ̄_v — and
//! the filling state it makes with the wall's profile: the lateral pressure ratio K = p_h / σ̄_v
//! and the mobilised wall friction μ = p_w / p_h that a rung produced, rather than the ones its
//! scene states (Janssen 1895; EN 1991-4 eq. (5.1)–(5.3) use the same three quantities).

use serde::Serialize;

use crate::scene::Geometry;
use crate::snapshot::{FillingBand, FillingState, WallProfile};

/// Height bands over the whole silo that collect σ_zz × volume (Pa m³), for the section mean.
#[derive(Debug, Clone)]
pub struct SectionStress {
    /// Band edges, m above the outlet plane, increasing (the wall bands' edges).
    edges: Vec<f64>,
    /// Volume inside the walls of each band, m³ (times the modelled sector fraction).
    volume: Vec<f64>,
    /// Σ σ_zz V of each band, compression positive, Pa m³.
    sum: Vec<f64>,
}

/// The section's mean vertical stress in one band.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SectionSample {
    /// Band centre, m above the outlet plane.
    pub z_m: f64,
    /// σ̄_zz over the band's whole volume inside the walls, compression positive, Pa.
    pub sigma_v_pa: f64,
}

impl SectionStress {
    /// `n` equal bands from the outlet plane to the top of the wall — the same bands as
    /// `WallBands::new(geometry, n, sector_fraction)` — for a model holding `sector_fraction` of
    /// the full circle.
    pub fn new(geometry: &Geometry, n: usize, sector_fraction: f64) -> Self {
        let n = n.max(1);
        let edges = super::wall::band_edges(geometry, n);
        let volume = edges
            .windows(2)
            .map(|w| {
                // a frustum: π h (r₁² + r₁ r₂ + r₂²) / 3
                let (r1, r2) = (geometry.wall_radius_at(w[0]), geometry.wall_radius_at(w[1]));
                std::f64::consts::PI * (w[1] - w[0]) * (r1 * r1 + r1 * r2 + r2 * r2) / 3.0 * sector_fraction
            })
            .collect();
        SectionStress { edges, volume, sum: vec![0.0; n] }
    }

    /// Adds σ_zz V (compression positive, Pa m³) at height `z`, m: an element's stress times its
    /// volume, or a contact's f_z l_z (Love–Weber: σ = (1/V) Σ f ⊗ l).
    pub fn add(&mut self, z: f64, sigma_zz_volume: f64) {
        if !sigma_zz_volume.is_finite() {
            return;
        }
        if let Some(i) = super::wall::band_of(&self.edges, z) {
            self.sum[i] += sigma_zz_volume;
        }
    }

    /// Adds σ_zz V (Pa m³) that acts over the heights `z_lo`..`z_hi`, m (an element's extent),
    /// split among the bands in proportion to the overlap; at `z_lo` for a zero-length extent.
    pub fn add_spread(&mut self, z_lo: f64, z_hi: f64, sigma_zz_volume: f64) {
        let (lo, hi) = (z_lo.min(z_hi), z_lo.max(z_hi));
        if !(lo.is_finite() && hi.is_finite() && sigma_zz_volume.is_finite()) {
            return;
        }
        if hi - lo <= 0.0 {
            self.add(lo, sigma_zz_volume);
            return;
        }
        for (i, w) in self.edges.windows(2).enumerate() {
            let overlap = (hi.min(w[1]) - lo.max(w[0])).max(0.0);
            self.sum[i] += sigma_zz_volume * overlap / (hi - lo);
        }
    }

    /// σ̄_zz of each band, Pa, at band centres.
    pub fn profile(&self) -> Vec<SectionSample> {
        self.edges
            .windows(2)
            .zip(self.sum.iter().zip(&self.volume))
            .map(|(w, (s, v))| SectionSample {
                z_m: 0.5 * (w[0] + w[1]),
                sigma_v_pa: if *v > 0.0 { s / v } else { 0.0 },
            })
            .collect()
    }
}

/// A running time average of section profiles (the same bands each time), for the discharge's
/// mean vertical stress beside its mean wall profile.
#[derive(Debug, Clone, Default)]
pub struct SectionAverage {
    sum: Vec<SectionSample>,
    count: u32,
}

impl SectionAverage {
    /// Adds one profile.
    pub fn add(&mut self, profile: &[SectionSample]) {
        if self.sum.len() != profile.len() {
            self.sum = profile.iter().map(|s| SectionSample { z_m: s.z_m, sigma_v_pa: 0.0 }).collect();
            self.count = 0;
        }
        self.sum.iter_mut().zip(profile).for_each(|(a, s)| a.sigma_v_pa += s.sigma_v_pa);
        self.count += 1;
    }

    /// The mean so far (empty before the first profile).
    pub fn mean(&self) -> Vec<SectionSample> {
        let n = f64::from(self.count.max(1));
        self.sum.iter().map(|s| SectionSample { z_m: s.z_m, sigma_v_pa: s.sigma_v_pa / n }).collect()
    }
}

/// The fraction of the cylinder's fill over which [`FillingState`]'s K and μ are taken: from
/// `FILL_WINDOW.0` to `FILL_WINDOW.1` of the fill height above the transition.
pub const FILL_WINDOW: (f64, f64) = (0.25, 0.75);

/// The filling state from the end-of-storage wall profile and section stresses (the same bands) —
/// or, given the discharge's mean wall profile and section stresses, the discharge's; `None`
/// when no band of the cylinder's middle half carries a stress.
pub fn filling_state(g: &Geometry, wall: &WallProfile, section: &[SectionSample]) -> Option<FillingState> {
    let (z_t, h) = (g.transition_z(), g.fill_height());
    let (lo, hi) = (z_t + FILL_WINDOW.0 * h, z_t + FILL_WINDOW.1 * h);
    let bands: Vec<FillingBand> = wall
        .samples
        .iter()
        .zip(section)
        .filter(|(w, s)| (w.z_m - s.z_m).abs() < 1e-9 && w.z_m <= g.surface_z())
        .map(|(w, s)| FillingBand {
            z_m: w.z_m,
            sigma_v_pa: s.sigma_v_pa,
            p_normal_pa: w.p_normal_pa,
            p_shear_pa: w.p_shear_pa,
        })
        .collect();
    let mid = || bands.iter().filter(|b| b.z_m >= lo && b.z_m <= hi);
    let (p_h, sigma_v, p_w) =
        mid().fold((0.0, 0.0, 0.0), |(a, b, c), x| (a + x.p_normal_pa, b + x.sigma_v_pa, c + x.p_shear_pa));
    (sigma_v > 0.0 && p_h > 0.0).then(|| FillingState {
        lateral_ratio: p_h / sigma_v,
        wall_friction: p_w / p_h,
        bands,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::snapshot::WallSample;

    /// A Janssen column (K = 0.5, μ = 0.4, γ = 15 kN/m³, R = 0.35 m): σ̄_v(z) put into the bands
    /// as σ_zz V, p_h = K σ̄_v and p_w = μ p_h on the wall, read back as K and μ exactly; the band
    /// volume is the cylinder's π R² Δz.
    #[test]
    fn a_janssen_column_reads_back_its_own_k_and_wall_friction() {
        let g = crate::scene::resolve_preset("edinburgh-flat").unwrap().geometry;
        let n = 40;
        let mut s = SectionStress::new(&g, n, 1.0);
        let (k, mu, gamma, r) = (0.5, 0.4, 15e3, g.radius_m);
        let z0 = r / (2.0 * mu * k);
        let sigma = |z: f64| gamma * z0 * (1.0 - (-(g.surface_z() - z).max(0.0) / z0).exp());
        let dz = g.top_z() / n as f64;
        let vol = std::f64::consts::PI * r * r * dz;
        let mut wall = WallProfile::default();
        for i in 0..n {
            let z = (i as f64 + 0.5) * dz;
            // split the band's σ V into two contributions, as many contacts would
            s.add(z - 0.1 * dz, 0.3 * sigma(z) * vol);
            s.add(z + 0.2 * dz, 0.7 * sigma(z) * vol);
            wall.samples.push(WallSample {
                z_m: z,
                p_normal_pa: k * sigma(z),
                p_shear_pa: mu * k * sigma(z),
                slip_m_s: 0.0,
            });
        }
        let prof = s.profile();
        assert!((prof[3].sigma_v_pa / sigma(prof[3].z_m) - 1.0).abs() < 1e-12);
        let st = filling_state(&g, &wall, &prof).unwrap();
        assert!((st.lateral_ratio - k).abs() < 1e-12, "K {}", st.lateral_ratio);
        assert!((st.wall_friction - mu).abs() < 1e-12, "μ {}", st.wall_friction);
        assert!(st.bands.iter().all(|b| b.z_m <= g.surface_z()));
    }
}
