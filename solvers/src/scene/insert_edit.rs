//! Editing a scene's insert from a front end: a default insert, and moves that keep the scene valid.
//!
//! Every function here returns a scene that passes the scene's own validation: a requested height
//! or diameter is clamped into the range where the insert stays inside the solid and clear of the
//! wall, with a margin of a few grain diameters.

use crate::scene::{Insert, InsertKind, Scene};

/// The insert added when a front end switches the insert on in a scene that has none: an inverted
/// cone of diameter 0.25 × the silo diameter, its widest section at the transition (a little above
/// the floor for a flat-bottomed silo), top angle 60°.
pub fn default_insert(scene: &Scene) -> Insert {
    let g = &scene.geometry;
    let d = 0.25 * g.diameter();
    let z = if g.transition_z() > 0.0 { g.transition_z() } else { 0.1 * g.fill_height() };
    Insert { kind: InsertKind::InvertedCone, diameter_m: d, height_m: z, top_angle_deg: 60.0 }
}

/// True when the scene passes validation.
pub fn scene_is_valid(scene: &Scene) -> bool {
    crate::scene::validate_scene(scene).is_ok()
}

/// Gap kept between the insert and the wall or the surface, m.
fn margin(scene: &Scene) -> f64 {
    (2.0 * scene.bulk.grain_diameter_m).max(0.01 * scene.geometry.diameter())
}

/// The range of heights of the widest section at which an insert of this shape fits, m.
pub fn insert_height_range(scene: &Scene, insert: &Insert) -> (f64, f64) {
    let g = &scene.geometry;
    let m = margin(scene);
    let r = insert.radius();
    let hi = g.surface_z() - (insert.tip_z() - insert.height_m) - m;
    let below = insert.height_m - insert.bottom_z();
    // Lowest height at which the wall is at least r + m away (the hopper widens upwards).
    let mut lo = (below + m).max(m);
    let need = r + m;
    if g.wall_radius_at(lo) < need {
        let (mut a, mut b) = (lo, g.transition_z().max(lo));
        if g.wall_radius_at(b) < need {
            return (f64::NAN, f64::NAN);
        }
        for _ in 0..60 {
            let mid = 0.5 * (a + b);
            if g.wall_radius_at(mid) < need {
                a = mid;
            } else {
                b = mid;
            }
        }
        lo = b;
    }
    (lo, hi)
}

/// The largest insert diameter allowed, m (leaves room for flow between insert and wall).
pub fn max_insert_diameter(scene: &Scene) -> f64 {
    0.8 * scene.geometry.diameter()
}

/// The smallest insert diameter allowed, m.
pub fn min_insert_diameter(scene: &Scene) -> f64 {
    (0.05 * scene.geometry.diameter()).max(2.0 * scene.bulk.grain_diameter_m)
}

/// Places `insert` in `scene` with its height clamped into range; if it cannot fit at any
/// height, shrinks it until it does. Returns false (scene unchanged) if no valid placement exists.
fn place(scene: &mut Scene, mut insert: Insert) -> bool {
    for _ in 0..40 {
        let (lo, hi) = insert_height_range(scene, &insert);
        if lo.is_finite() && hi.is_finite() && lo <= hi {
            insert.height_m = insert.height_m.clamp(lo, hi);
            let mut trial = scene.clone();
            trial.geometry.insert = Some(insert.clone());
            if scene_is_valid(&trial) {
                *scene = trial;
                return true;
            }
        }
        insert.diameter_m *= 0.9;
        if insert.diameter_m < min_insert_diameter(scene) * 0.5 {
            break;
        }
    }
    false
}

/// Switches the insert on (the default insert if the scene has none, or the last one used) or off.
/// `remembered` keeps the insert that was switched off, so that switching it on again restores it.
pub fn set_insert_enabled(scene: &mut Scene, on: bool, remembered: &mut Option<Insert>) -> bool {
    match (on, scene.geometry.insert.take()) {
        (true, Some(ins)) => {
            scene.geometry.insert = Some(ins);
            true
        }
        (true, None) => {
            let ins = remembered.take().unwrap_or_else(|| default_insert(scene));
            place(scene, ins)
        }
        (false, Some(ins)) => {
            *remembered = Some(ins);
            true
        }
        (false, None) => true,
    }
}

/// Moves the insert's widest section to height `z_m` (clamped). No-op without an insert.
pub fn set_insert_height(scene: &mut Scene, z_m: f64) -> bool {
    let Some(mut ins) = scene.geometry.insert.clone() else { return false };
    if !z_m.is_finite() {
        return false;
    }
    ins.height_m = z_m;
    place(scene, ins)
}

/// Sets the insert's widest diameter to `d_m` (clamped), keeping its height where it can.
pub fn set_insert_diameter(scene: &mut Scene, d_m: f64) -> bool {
    let Some(mut ins) = scene.geometry.insert.clone() else { return false };
    if !d_m.is_finite() {
        return false;
    }
    ins.diameter_m = d_m.clamp(min_insert_diameter(scene), max_insert_diameter(scene));
    let widest = ins.diameter_m;
    if let InsertKind::ConeTopTruncatedBottom { bottom_diameter_m, .. } = &mut ins.kind {
        *bottom_diameter_m = bottom_diameter_m.min(0.9 * widest);
    }
    place(scene, ins)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{preset_names, resolve_preset};

    #[test]
    fn default_insert_is_valid_in_every_preset() {
        for name in preset_names() {
            let mut s = resolve_preset(name).unwrap();
            s.geometry.insert = None;
            let mut mem = None;
            assert!(set_insert_enabled(&mut s, true, &mut mem), "{name}");
            assert!(scene_is_valid(&s), "{name}");
        }
    }

    #[test]
    fn moves_are_clamped_and_stay_valid() {
        for name in preset_names() {
            let mut s = resolve_preset(name).unwrap();
            let mut mem = None;
            set_insert_enabled(&mut s, true, &mut mem);
            for z in [-10.0, 0.0, 0.05, 1.0, 100.0] {
                assert!(set_insert_height(&mut s, z), "{name} z={z}");
                assert!(scene_is_valid(&s));
            }
            for d in [-1.0, 0.0, 0.01, 0.3, 10.0] {
                assert!(set_insert_diameter(&mut s, d), "{name} d={d}");
                assert!(scene_is_valid(&s));
            }
            set_insert_enabled(&mut s, false, &mut mem);
            assert!(s.geometry.insert.is_none());
            set_insert_enabled(&mut s, true, &mut mem);
            assert!(s.geometry.insert.is_some());
        }
    }
}
