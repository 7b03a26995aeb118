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
    /// Outer radius, m.
    pub r_max: f64,
    /// Sector angle, rad (2π: the full circle).
    pub angle: f64,
    /// Bottom of the volume, m above the outlet plane.
    pub z_lo: f64,
    /// Top of the volume, m above the outlet plane.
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

/// A slab is released no sooner than this many free-fall times of a slab's height after the one
/// before (one brings that slab's top down to the bed).
pub const LAYER_WAIT_FALLS: f64 = 1.0;

/// ... and only once the bodies already in the silo have calmed below this r.m.s. speed, as a
/// fraction of √(g d): slabs released at a fixed period near the column's own (4H/c, some 0.05 s
/// in the classroom silos) pump its fundamental mode, and the shaken bed slides off its wall
/// friction (docs/validation.md D4).
pub const LAYER_RELEASE_SPEED_RATIO: f64 = 0.05;

/// A bed that stays above that speed (a chattering one) gets its next slab anyway this many
/// free-fall times of a slab's height after the last.
pub const LAYER_WAIT_MAX_FALLS: f64 = 10.0;

/// The loose height of a slab when the scene leaves the count to the filling
/// (`numerics.dem_fill_layers = 0`), body diameters: about one settled layer of bodies a slab
/// (thinner slabs moved the wall friction by under 5 %: docs/validation.md D4).
pub const LAYER_SLAB_DIAMETERS: f64 = 2.0;

/// The number of slabs of a packing `height` m tall of bodies `d` m across for the scene's
/// `dem_fill_layers` (0: slabs of `LAYER_SLAB_DIAMETERS`), at least one.
pub fn slab_count(dem_fill_layers: u32, height: f64, d: f64) -> usize {
    match dem_fill_layers {
        0 => ((height / (LAYER_SLAB_DIAMETERS * d)).ceil() as usize).max(1),
        n => n as usize,
    }
}

/// The order in which a packing's bodies enter the silo: one slab at a time, lowest first, each
/// moved down to stand just clear of the bed when its turn comes (the scene's
/// `numerics.dem_fill_layers`). One slab is the whole packing released at once where it was
/// placed.
#[derive(Debug, Clone)]
pub struct LayeredFill {
    /// The slabs still to release, lowest first.
    pending: std::collections::VecDeque<Vec<(V3, Quat)>>,
    /// Bounding radius of a body, m.
    radius: f64,
    /// When the next slab is due (or, with none left, when the filling has landed), s.
    due_s: f64,
    /// Height of each slab of the packing, m.
    slab_height: f64,
    /// The lowest a slab's bottom is moved to: the insertion volume's bottom, m.
    floor: f64,
}

impl LayeredFill {
    /// The packing `placed` (lowest first) of the volume `vol` cut into `layers` slabs of equal
    /// count; `radius` is the bodies' bounding radius, m.
    pub fn new(placed: Vec<(V3, Quat)>, vol: &InsertionVolume, layers: usize, radius: f64) -> Self {
        let layers = layers.clamp(1, placed.len().max(1));
        let per = placed.len().div_ceil(layers).max(1);
        let mut pending = std::collections::VecDeque::new();
        let mut rest = placed;
        while !rest.is_empty() {
            let tail = rest.split_off(per.min(rest.len()));
            pending.push_back(rest);
            rest = tail;
        }
        let slab_height = (vol.z_hi - vol.z_lo) / layers as f64;
        LayeredFill { pending, radius, due_s: 0.0, slab_height, floor: vol.z_lo }
    }

    /// The next slab if it is due at time `t`, s — `LAYER_WAIT_FALLS` after the last with the bed
    /// `calm` (`LAYER_RELEASE_SPEED_RATIO`), or `LAYER_WAIT_MAX_FALLS` after it whatever the bed
    /// does — moved to stand clear of the bed whose highest body centre is at `bed_top`, m (the
    /// first slab stays where it was placed).
    pub fn release(&mut self, t: f64, calm: bool, bed_top: Option<f64>) -> Option<Vec<(V3, Quat)>> {
        let fall = (2.0 * self.slab_height / crate::scene::GRAVITY).sqrt();
        let late = t >= self.due_s + (LAYER_WAIT_MAX_FALLS - LAYER_WAIT_FALLS) * fall;
        if t < self.due_s || !(calm || late) {
            return None;
        }
        let mut slab = self.pending.pop_front()?;
        if let (Some(bed), Some(lowest)) = (bed_top, slab.first().map(|b| b.0.z)) {
            // the slab's lowest centre two radii above the bed's highest, so that no body starts
            // pressed, but never below the volume's bottom: a slab is as wide as the cylinder,
            // and over a hopper that is still filling it falls from the transition
            let target = (bed + 2.0 * self.radius).max(self.floor + self.radius);
            let shift = target - lowest;
            slab.iter_mut().for_each(|(p, _)| p.z += shift);
        }
        // the last slab (the whole packing, for one) is in once it has fallen its height
        let falls = if self.pending.is_empty() { 1.0 } else { LAYER_WAIT_FALLS };
        self.due_s = t + falls * fall;
        Some(slab)
    }

    /// Whether every slab has been released and the last has landed by time `t`, s.
    pub fn landed(&self, t: f64) -> bool {
        self.pending.is_empty() && t >= self.due_s
    }

    /// The lowest a slab is moved: the bottom of the insertion volume (over a hopper its slabs
    /// are as wide as the cylinder, and must not come down into the cone), m.
    pub fn floor(&self) -> f64 {
        self.floor
    }

    /// Slabs not yet released.
    pub fn pending(&self) -> usize {
        self.pending.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// 100 bodies in 4 slabs of 25: the first is released at once where it was placed; the next
    /// waits one free fall of a slab's height and a calm bed (or ten falls), and stands two radii
    /// over the bed's top, never below the volume's bottom; the fill has landed one fall after the
    /// last slab.
    #[test]
    fn slabs_come_one_at_a_time_over_the_bed_and_only_onto_a_calm_one() {
        let vol = InsertionVolume { r_max: 0.1, angle: 1.0, z_lo: 0.2, z_hi: 1.0 };
        let placed: Vec<(V3, Quat)> =
            (0..100).map(|i| (V3::new(0.01, 0.01, 0.205 + 0.0079 * i as f64), Quat::IDENTITY)).collect();
        let (b, h) = (0.004, 0.2);
        let mut fill = LayeredFill::new(placed.clone(), &vol, 4, b);
        let fall = (2.0 * h / crate::scene::GRAVITY).sqrt();
        let first = fill.release(0.0, true, None).unwrap();
        assert_eq!(first, placed[..25].to_vec());
        assert_eq!(fill.pending(), 3);
        assert!(fill.release(0.99 * fall, true, Some(0.3)).is_none(), "too early");
        assert!(fill.release(1.01 * fall, false, Some(0.3)).is_none(), "the bed is not calm");
        let second = fill.release(1.01 * fall, true, Some(0.3)).unwrap();
        assert!((second[0].0.z - (0.3 + 2.0 * b)).abs() < 1e-12, "{}", second[0].0.z);
        assert!((second[24].0.z - second[0].0.z - 24.0 * 0.0079).abs() < 1e-12, "the slab keeps its packing");
        // a bed still in the hopper: the slab stays at the volume's bottom
        let third = fill.release(1.01 * fall + 10.0 * fall, false, Some(0.05)).unwrap();
        assert!((third[0].0.z - (vol.z_lo + b)).abs() < 1e-12, "late, and over the floor: {}", third[0].0.z);
        assert!(fill.release(100.0, true, Some(0.4)).is_some());
        assert!(!fill.landed(100.0 + 0.99 * fall) && fill.landed(100.0 + 1.01 * fall));
        assert_eq!(fill.pending(), 0);
        assert_eq!(slab_count(0, 0.8, 0.01), 40);
        assert_eq!(slab_count(7, 0.8, 0.01), 7);
    }
}
