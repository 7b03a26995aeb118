//! Filling: bodies placed at random, non-overlapping positions in a virtual volume above the bed,
//! at rest (as the wheat DEM paper of docs/theory.md §5(d): "generated randomly in the virtual
//! volume ... allowed to fall under gravity").

use std::collections::HashMap;

use super::math::{Quat, SplitMix64, V3, V3Ext};

/// Solid fraction of the insertion volume (random sequential addition stays well below its
/// jamming limit of about 0.38 here). `tools/liggghts/make_deck.py` uses the same constant.
pub const FILL_FRACTION: f64 = 0.28;

/// A vertical cylinder sector 0 ≤ r ≤ `r_max`, 0 ≤ azimuth < `angle`, `z_lo` ≤ z ≤ `z_hi` (m, rad).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InsertionVolume {
    pub r_max: f64,
    pub angle: f64,
    pub z_lo: f64,
    pub z_hi: f64,
}

/// Sector angles below this are wedges (the full circle is 2π, rad).
const FULL_CIRCLE: f64 = std::f64::consts::TAU - 1e-3;

impl InsertionVolume {
    /// The volume above `z_lo` that holds `count` bodies of volume `body_volume` at `FILL_FRACTION`.
    /// `radius` (m) is the bodies' bounding radius: centres keep that far from the wall and the cuts.
    pub fn for_count(r_max: f64, angle: f64, z_lo: f64, count: usize, body_volume: f64, radius: f64) -> Self {
        let r_in = (r_max - radius).max(0.0);
        let cuts = if angle < FULL_CIRCLE { 2.0 * radius * r_in } else { 0.0 };
        let area = (0.5 * angle * r_in * r_in - cuts).max(0.1 * r_in * r_in);
        let h = count as f64 * body_volume / FILL_FRACTION / area;
        InsertionVolume { r_max, angle, z_lo, z_hi: z_lo + h }
    }
}

/// Places up to `count` bounding spheres of radius `radius` (m) without overlap (random sequential
/// addition), with random orientations, none at a centre for which `keep_out` is true (an insert
/// standing in the volume); returns (centre, orientation) pairs, lowest first.
pub fn random_packing(
    vol: &InsertionVolume,
    radius: f64,
    count: usize,
    seed: u64,
    keep_out: impl Fn(V3) -> bool,
) -> Vec<(V3, Quat)> {
    let mut rng = SplitMix64::new(seed);
    let cell = 2.0 * radius;
    let mut grid: HashMap<(i64, i64, i64), Vec<V3>> = HashMap::new();
    let key = |p: V3| ((p.x / cell).floor() as i64, (p.y / cell).floor() as i64, (p.z / cell).floor() as i64);
    let mut out = Vec::with_capacity(count);
    let r_in = (vol.r_max - radius).max(0.0);
    let max_tries = 200 * count.max(1) + 10_000;
    let mut tries = 0;
    while out.len() < count && tries < max_tries {
        tries += 1;
        // Uniform in the sector: r = R √u.
        let r = r_in * rng.uniform().sqrt();
        let phi = vol.angle * rng.uniform();
        let z = vol.z_lo + radius + (vol.z_hi - vol.z_lo - 2.0 * radius).max(0.0) * rng.uniform();
        let p = V3::new(r * phi.cos(), r * phi.sin(), z);
        // Keep the body off the sector's cut planes so it does not overlap its own periodic image.
        if vol.angle < FULL_CIRCLE {
            let d0 = p.y; // distance to the plane at azimuth 0 (for azimuths below 90°)
            let d1 = -(vol.angle.sin() * p.x) + vol.angle.cos() * p.y;
            if d0 < radius || -d1 < radius {
                continue;
            }
        }
        if keep_out(p) {
            continue;
        }
        let (kx, ky, kz) = key(p);
        let mut free = true;
        'scan: for dx in -1..=1 {
            for dy in -1..=1 {
                for dz in -1..=1 {
                    if let Some(v) = grid.get(&(kx + dx, ky + dy, kz + dz))
                        && v.iter().any(|q| (*q - p).norm2() < cell * cell)
                    {
                        free = false;
                        break 'scan;
                    }
                }
            }
        }
        if !free {
            continue;
        }
        grid.entry((kx, ky, kz)).or_default().push(p);
        // Random orientation: uniform unit quaternion (Shoemake 1992).
        let (u1, u2, u3) = (rng.uniform(), rng.uniform(), rng.uniform());
        let (a, b) = ((1.0 - u1).sqrt(), u1.sqrt());
        let tau = 2.0 * std::f64::consts::PI;
        let q = Quat::from_xyzw(
            a * (tau * u2).cos(),
            b * (tau * u3).sin(),
            b * (tau * u3).cos(),
            a * (tau * u2).sin(),
        );
        out.push((p, q.normalize()));
    }
    out.sort_by(|a, b| a.0.z.total_cmp(&b.0.z));
    out
}
