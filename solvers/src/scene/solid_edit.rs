//! Picking the bulk solid from a short list in a front end: sand, wheat and maize, each the
//! continuum of the paper that measured it (its preset's `[bulk]`). The particles of a scene's
//! DEM are their own (`[particles]`) and do not change with it.

use std::sync::OnceLock;

use super::insert_edit;
use super::silo_edit::{self, SiloValue};
use crate::scene::{BulkMaterial, Scene, resolve_preset};

/// A bulk solid a front end offers, named with the preset whose `[bulk]` it takes and the
/// paper that preset's values come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BulkSolid {
    /// The name shown ("sand", "wheat", "maize").
    pub name: &'static str,
    /// The preset whose `[bulk]` section is taken.
    pub preset: &'static str,
    /// Where that preset's values come from, author, year and venue.
    pub source: &'static str,
}

/// The solids offered, in the order the front ends list them.
pub const BULK_SOLIDS: [BulkSolid; 3] = [
    BulkSolid {
        name: "sand",
        preset: "edinburgh-flat",
        source: "Wang, Lu & Ooi 2015, Powder Technology 282:43–54 (the Edinburgh silo)",
    },
    BulkSolid {
        name: "wheat",
        preset: "leon-wheat",
        source: "Houhamdi, Gallego Vázquez & Djeghaba 2021 (the University of León silo)",
    },
    BulkSolid {
        name: "maize",
        preset: "corn-hopper",
        source: "the corn silo of Studia Geotechnica et Mechanica 2019, doi:10.2478/sgem-2019-0022",
    },
];

/// The `[bulk]` of a listed solid, read from its preset once per process (a front end asks which
/// solid a scene has in every frame); `None` for a solid not in the list or a preset that cannot
/// be read.
fn bulk_of(solid: BulkSolid) -> Option<&'static BulkMaterial> {
    static BULKS: OnceLock<Vec<Option<BulkMaterial>>> = OnceLock::new();
    let bulks = BULKS
        .get_or_init(|| BULK_SOLIDS.iter().map(|b| resolve_preset(b.preset).ok().map(|p| p.bulk)).collect());
    BULK_SOLIDS.iter().position(|b| *b == solid).and_then(|i| bulks[i].as_ref())
}

/// The listed solid whose `[bulk]` the scene has, if it is one of them.
pub fn bulk_solid_of(scene: &Scene) -> Option<BulkSolid> {
    BULK_SOLIDS.into_iter().find(|&b| bulk_of(b) == Some(&scene.bulk))
}

/// Gives the scene `solid`'s `[bulk]` (its density, stiffness, friction, K, wall friction and
/// grain), the outlet clamped into the range the new grain allows (`silo_edit::range`); the
/// scene's calibration, which named where its old `[bulk]` came from, is dropped. False, and the
/// scene unchanged, when the solid's preset cannot be read or no valid scene results.
pub fn set_bulk_solid(scene: &mut Scene, solid: BulkSolid) -> bool {
    let Some(bulk) = bulk_of(solid) else { return false };
    let mut trial = scene.clone();
    trial.bulk = bulk.clone();
    trial.calibration = None;
    let outlet = trial.geometry.outlet_diameter();
    if let Some((lo, hi)) = silo_edit::range(&trial, SiloValue::OutletDiameter)
        && !(lo..=hi).contains(&outlet)
        && !silo_edit::set(&mut trial, SiloValue::OutletDiameter, outlet)
    {
        return false;
    }
    if !insert_edit::scene_is_valid(&trial) {
        return false;
    }
    *scene = trial;
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::preset_names;

    /// Every listed solid can be given to every preset: the scene stays valid, takes the solid's
    /// density and wall friction exactly (its preset's), and is then recognised as that solid.
    #[test]
    fn every_solid_fits_every_preset_and_is_recognised() {
        for name in preset_names() {
            for solid in BULK_SOLIDS {
                let mut s = resolve_preset(name).unwrap();
                assert!(set_bulk_solid(&mut s, solid), "{name} with {}", solid.name);
                assert!(insert_edit::scene_is_valid(&s), "{name} with {}", solid.name);
                let from = resolve_preset(solid.preset).unwrap();
                assert_eq!(s.bulk.unit_weight(), from.bulk.unit_weight());
                assert_eq!(s.bulk.wall_friction_filling, from.bulk.wall_friction_filling);
                assert_eq!(bulk_solid_of(&s), Some(solid), "{name} with {}", solid.name);
                let (lo, hi) = silo_edit::range(&s, SiloValue::OutletDiameter).unwrap();
                let d = s.geometry.outlet_diameter();
                assert!(
                    d >= lo - 1e-12 && d <= hi + 1e-12,
                    "{name} with {}: outlet {d} outside {lo}–{hi}",
                    solid.name
                );
            }
        }
    }
}
