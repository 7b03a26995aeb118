//! Editing the silo itself from a front end: the outlet, the hopper's half-angle, the fill height
//! and the wall friction, each within a range where the scene stays valid (as `insert_edit` does
//! for the insert), and the bottom switched between a flat floor and a hopper.
//!
//! A change of the outlet or of the half-angle moves the transition; the named levels move with
//! it (a level in the hopper keeps its share of the hopper's height, one in the cylinder its
//! height above the transition), and an insert is placed again at its height, clamped. Every
//! setter returns false and leaves the scene unchanged when no valid scene results.

use super::insert_edit;
use crate::scene::{Bottom, Level, Scene};

/// Half-angle from the vertical of the hopper a flat-floored silo gets when it has had none,
/// degrees: 30°, the classroom silo's, steep enough for mass flow of most solids (Jenike's chart,
/// docs/theory.md §3).
pub const DEFAULT_HALF_ANGLE_DEG: f64 = 30.0;

/// The hopper a flat floor replaced: its half-angle, degrees, and the named levels that were in
/// it, each with its share of the hopper's height (0–1), put back when the hopper returns.
#[derive(Debug, Clone, PartialEq)]
pub struct RememberedHopper {
    /// The hopper's half-angle from the vertical, degrees.
    pub half_angle_deg: f64,
    /// The levels below the transition, with their height as a share of the hopper's.
    pub levels: Vec<(Level, f64)>,
}

/// Switches the bottom to a flat floor (`flat`) or to a hopper: the outlet keeps its diameter,
/// the cylinder and the fill keep their heights above the transition and so do the named levels
/// there; the hopper's levels go with it into `remembered` and come back with it (a hopper that
/// was never there gets [`DEFAULT_HALF_ANGLE_DEG`] and no levels). False, and the scene
/// unchanged, when the bottom already is what is asked or no valid scene results.
pub fn set_flat_floor(scene: &mut Scene, flat: bool, remembered: &mut Option<RememberedHopper>) -> bool {
    let outlet = scene.geometry.outlet_diameter();
    let mut trial = scene.clone();
    let old_transition = trial.geometry.transition_z();
    let mut kept = None;
    match (&trial.geometry.bottom, flat) {
        (Bottom::Hopper { half_angle_deg, .. }, true) => {
            let hopper_levels = trial
                .levels
                .iter()
                .filter(|l| l.z_m < old_transition)
                .map(|l| (l.clone(), l.z_m / old_transition))
                .collect();
            kept = Some(RememberedHopper { half_angle_deg: *half_angle_deg, levels: hopper_levels });
            trial.levels.retain(|l| l.z_m >= old_transition);
            trial.geometry.bottom = Bottom::Flat { outlet_diameter_m: outlet };
        }
        (Bottom::Flat { .. }, false) => {
            let angle = remembered.as_ref().map_or(DEFAULT_HALF_ANGLE_DEG, |h| h.half_angle_deg);
            trial.geometry.bottom =
                Bottom::Hopper { half_angle_deg: angle.clamp(10.0, 70.0), outlet_diameter_m: outlet };
        }
        _ => return false,
    }
    let shift = trial.geometry.transition_z() - old_transition;
    for l in &mut trial.levels {
        l.z_m += shift;
    }
    if !flat && let Some(h) = remembered.as_ref() {
        let zt = trial.geometry.transition_z();
        trial
            .levels
            .extend(h.levels.iter().map(|(l, share)| Level { name: l.name.clone(), z_m: share * zt }));
        trial.levels.sort_by(|a, b| a.z_m.total_cmp(&b.z_m));
    }
    if let Some(z) = trial.geometry.insert.as_ref().map(|i| i.height_m)
        && !insert_edit::set_insert_height(&mut trial, z + shift)
    {
        return false;
    }
    if !insert_edit::scene_is_valid(&trial) {
        return false;
    }
    *scene = trial;
    if flat {
        *remembered = kept;
    } else {
        *remembered = None;
    }
    true
}

/// A value a front end offers for editing, with its range and a step for the keys.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SiloValue {
    /// Outlet diameter, m.
    OutletDiameter,
    /// Hopper half-angle from the vertical, degrees (hopper silos only).
    HopperHalfAngle,
    /// Fill height above the transition, m.
    FillHeight,
    /// Wall friction coefficient during filling (the continuum's and the analytic rung's; the
    /// particles' contact friction is their own, `particles.*`).
    WallFrictionFilling,
    /// Wall friction coefficient during discharge.
    WallFrictionDischarge,
}

impl SiloValue {
    /// Every value, in the order the front ends list them.
    pub const ALL: [SiloValue; 5] = [
        SiloValue::OutletDiameter,
        SiloValue::HopperHalfAngle,
        SiloValue::FillHeight,
        SiloValue::WallFrictionFilling,
        SiloValue::WallFrictionDischarge,
    ];

    /// The label a front end shows, with its unit.
    pub fn label(self) -> &'static str {
        match self {
            SiloValue::OutletDiameter => "outlet [m]",
            SiloValue::HopperHalfAngle => "hopper half-angle [°]",
            SiloValue::FillHeight => "fill height [m]",
            SiloValue::WallFrictionFilling => "wall friction, filling",
            SiloValue::WallFrictionDischarge => "wall friction, discharge",
        }
    }
}

/// The value now, in its unit (m, degrees, or the coefficient); `None` where the scene has none
/// (a flat floor's half-angle).
pub fn value(scene: &Scene, v: SiloValue) -> Option<f64> {
    let g = &scene.geometry;
    match v {
        SiloValue::OutletDiameter => Some(g.outlet_diameter()),
        SiloValue::HopperHalfAngle => g.hopper_half_angle(),
        SiloValue::FillHeight => Some(g.fill_height()),
        SiloValue::WallFrictionFilling => Some(scene.bulk.wall_friction_filling),
        SiloValue::WallFrictionDischarge => Some(scene.bulk.wall_friction_discharge),
    }
}

/// The range a front end offers, (lowest, highest); `None` where the value does not apply. The
/// outlet: from 6 grain diameters (and 2 % of the silo's) to 60 % of the silo's diameter; the
/// half-angle 10–70°; the fill height from a fifth of the cylinder to all of it; the wall
/// friction 0.05–1.
pub fn range(scene: &Scene, v: SiloValue) -> Option<(f64, f64)> {
    let g = &scene.geometry;
    let d = g.diameter();
    match v {
        SiloValue::OutletDiameter => Some(((6.0 * scene.bulk.grain_diameter_m).max(0.02 * d), 0.6 * d)),
        SiloValue::HopperHalfAngle => g.hopper_half_angle().map(|_| (10.0, 70.0)),
        SiloValue::FillHeight => Some((0.2 * g.cylinder_height_m, g.cylinder_height_m)),
        SiloValue::WallFrictionFilling | SiloValue::WallFrictionDischarge => Some((0.05, 1.0)),
    }
}

/// A key's step: a fiftieth of the range.
pub fn step(scene: &Scene, v: SiloValue) -> Option<f64> {
    range(scene, v).map(|(lo, hi)| (hi - lo) / 50.0)
}

/// Sets `v` to `x` (clamped into [`range`]); false, and the scene unchanged, where the value does
/// not apply or no valid scene results.
pub fn set(scene: &mut Scene, v: SiloValue, x: f64) -> bool {
    let Some((lo, hi)) = range(scene, v) else { return false };
    if !x.is_finite() {
        return false;
    }
    let x = x.clamp(lo, hi);
    let mut trial = scene.clone();
    let old_transition = trial.geometry.transition_z();
    match v {
        SiloValue::OutletDiameter => match &mut trial.geometry.bottom {
            Bottom::Flat { outlet_diameter_m } | Bottom::Hopper { outlet_diameter_m, .. } => {
                *outlet_diameter_m = x
            }
        },
        SiloValue::HopperHalfAngle => match &mut trial.geometry.bottom {
            Bottom::Hopper { half_angle_deg, .. } => *half_angle_deg = x,
            Bottom::Flat { .. } => return false,
        },
        SiloValue::FillHeight => trial.geometry.fill_height_m = Some(x),
        SiloValue::WallFrictionFilling => trial.bulk.wall_friction_filling = x,
        SiloValue::WallFrictionDischarge => trial.bulk.wall_friction_discharge = x,
    }
    move_levels(&mut trial, old_transition);
    if let Some(z) = trial.geometry.insert.as_ref().map(|i| i.height_m)
        && !insert_edit::set_insert_height(&mut trial, z)
    {
        return false;
    }
    if !insert_edit::scene_is_valid(&trial) {
        return false;
    }
    *scene = trial;
    true
}

/// Moves the named levels with a transition that moved from `old` (m above the outlet plane): a
/// level in the hopper keeps its share of the hopper's height, one above it its height above
/// the transition.
fn move_levels(scene: &mut Scene, old: f64) {
    let new = scene.geometry.transition_z();
    if (new - old).abs() < 1e-12 {
        return;
    }
    for l in &mut scene.levels {
        l.z_m = if l.z_m < old && old > 0.0 { l.z_m * new / old } else { l.z_m + (new - old) };
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{preset_names, resolve_preset};

    /// Every preset's bottom switches to the other kind and back: the scene stays valid each way,
    /// the outlet keeps its diameter, the fill its height above the transition, and a hopper that
    /// comes back has its half-angle and its levels where they were (to 1e-12 m).
    #[test]
    fn a_flat_floor_and_back_restores_the_hopper_and_its_levels() {
        for name in preset_names() {
            let base = resolve_preset(name).unwrap();
            let was_flat = matches!(base.geometry.bottom, Bottom::Flat { .. });
            let mut s = base.clone();
            let mut memory = None;
            assert!(set_flat_floor(&mut s, !was_flat, &mut memory), "{name}");
            assert!(insert_edit::scene_is_valid(&s), "{name}");
            assert_eq!(s.geometry.outlet_diameter(), base.geometry.outlet_diameter(), "{name}");
            let above = |s: &Scene| s.geometry.surface_z() - s.geometry.transition_z();
            assert!((above(&s) - above(&base)).abs() < 1e-12, "{name}: the fill above the transition");
            assert!(!set_flat_floor(&mut s, !was_flat, &mut memory), "{name}: already so");
            assert!(set_flat_floor(&mut s, was_flat, &mut memory), "{name}: back");
            if !was_flat {
                assert_eq!(s.geometry.bottom, base.geometry.bottom, "{name}");
                assert_eq!(s.levels.len(), base.levels.len(), "{name}");
                for (a, b) in s.levels.iter().zip(&base.levels) {
                    assert!(a.name == b.name && (a.z_m - b.z_m).abs() < 1e-12, "{name}: {a:?} against {b:?}");
                }
            }
        }
        let mut s = resolve_preset("edinburgh-flat").unwrap();
        assert!(set_flat_floor(&mut s, false, &mut None));
        assert_eq!(s.geometry.hopper_half_angle(), Some(DEFAULT_HALF_ANGLE_DEG));
    }

    /// Every value of every preset can be taken to both ends of its range and stays valid; a
    /// hopper's transition level stays at the transition as the outlet and the angle move it.
    #[test]
    fn every_value_reaches_both_ends_of_its_range_and_the_scene_stays_valid() {
        for name in preset_names() {
            let base = resolve_preset(name).unwrap();
            for v in SiloValue::ALL {
                let Some((lo, hi)) = range(&base, v) else {
                    assert!(value(&base, v).is_none(), "{name} {v:?}");
                    continue;
                };
                for x in [lo, hi, 0.5 * (lo + hi), -1.0, 1e9] {
                    let mut s = base.clone();
                    assert!(set(&mut s, v, x), "{name} {v:?} = {x}");
                    assert!(insert_edit::scene_is_valid(&s), "{name} {v:?} = {x}");
                    let got = value(&s, v).unwrap();
                    assert!((got - x.clamp(lo, hi)).abs() < 1e-12, "{name} {v:?}: {got} for {x}");
                }
            }
        }
        let mut s = resolve_preset("classroom").unwrap();
        let at = |s: &Scene, n: &str| s.levels.iter().find(|l| l.name == n).unwrap().z_m;
        let (t1, h1, zt) = (at(&s, "T1"), at(&s, "H1"), s.geometry.transition_z());
        assert!(h1 < zt && t1 >= zt);
        assert!(set(&mut s, SiloValue::OutletDiameter, 0.09));
        assert!(set(&mut s, SiloValue::HopperHalfAngle, 40.0));
        let zt2 = s.geometry.transition_z();
        assert!((zt2 - zt).abs() > 0.01, "the transition moved: {zt} → {zt2}");
        assert!((at(&s, "T1") - zt2 - (t1 - zt)).abs() < 1e-9, "T1 keeps its height above the transition");
        assert!((at(&s, "H1") / zt2 - h1 / zt).abs() < 1e-9, "H1 keeps its share of the hopper");
    }
}
