//! A scene from a few numbers (`siloscope new`): the silo's sizes, its bottom and outlet, a stored
//! solid of EN 1991-4 Table E.1 and an optional insert, written as a commented scene file that
//! every rung runs and read back through the loader, so that an impossible combination is
//! refused with the loader's one-line error.
//!
//! The measurement levels are placed by one rule: in a hopper H1 at half its height, T1 just
//! above the transition (2 % of the diameter), and C1, C2, C3 at a quarter, a half and three
//! quarters of the fill above the transition. Numerics are left to the resolution levels.

use std::fmt::Write;

use super::stored_solids::{DEFAULT_WALL_TYPE, WallType, bulk_sources, stored_solid};
use super::{Scene, SceneError, parse_scene};

/// The bottom of a new silo.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum NewBottom {
    /// A conical hopper with this half-angle from the vertical, degrees.
    Hopper {
        /// Half-angle from the vertical, degrees.
        half_angle_deg: f64,
    },
    /// A flat floor.
    Flat,
}

/// The shape of a new silo's insert.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NewInsertKind {
    /// An inverted cone (flat below).
    InvertedCone,
    /// A cone top over a truncated-cone bottom (the corn silo's CTC).
    ConeTopTruncatedBottom,
}

/// A new silo's insert: its shape and widest section's height, and optionally its sizes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewInsert {
    /// The shape.
    pub kind: NewInsertKind,
    /// Height of the widest section above the outlet plane, m.
    pub height_m: f64,
    /// Diameter of the widest section, m (default: a quarter of the silo's).
    pub diameter_m: Option<f64>,
    /// The top cone's angle to the horizontal, degrees (default 60°).
    pub top_angle_deg: Option<f64>,
    /// A CTC's lower cone's angle to the horizontal, degrees (default 60°).
    pub bottom_angle_deg: Option<f64>,
}

/// What `siloscope new` is told.
#[derive(Debug, Clone, PartialEq)]
pub struct NewSilo {
    /// The scene's name (the file's stem).
    pub name: String,
    /// Cylinder diameter, m.
    pub diameter_m: f64,
    /// Height of the vertical wall above the transition (or the floor), m.
    pub height_m: f64,
    /// The bottom.
    pub bottom: NewBottom,
    /// Outlet diameter, m.
    pub outlet_m: f64,
    /// A stored solid of Table E.1 (its key or name).
    pub solid: String,
    /// The wall's surface category (default D2).
    pub wall_type: Option<WallType>,
    /// Fill height above the transition, m (default: full).
    pub fill_height_m: Option<f64>,
    /// Grain diameter, m (default: the table's typical grain, where it has one).
    pub grain_diameter_m: Option<f64>,
    /// An insert.
    pub insert: Option<NewInsert>,
}

/// The part of the diameter T1 sits above the transition.
const T1_ABOVE_TRANSITION: f64 = 0.02;

/// The scene file `siloscope new` writes for `silo`, with the scene it reads back as; an unknown
/// solid or an impossible combination is refused with the loader's one-line error (naming the
/// scene file's field).
pub fn new_scene_text(silo: &NewSilo) -> Result<(String, Scene), SceneError> {
    let solid = stored_solid(&silo.solid).ok_or_else(|| SceneError {
        source: silo.name.clone(),
        field: "bulk.solid".into(),
        message: format!(
            "{}: not a solid of EN 1991-4 Table E.1 (`siloscope materials` lists them)",
            silo.solid
        ),
    })?;
    let wall = silo.wall_type.unwrap_or(DEFAULT_WALL_TYPE);
    let r = 0.5 * silo.diameter_m;
    let mut t = String::new();
    let _ = writeln!(
        t,
        "# A scene written by `siloscope new`: a {} silo, D {} m, {} m of wall.",
        solid.name.to_lowercase(),
        silo.diameter_m,
        silo.height_m
    );
    let _ = writeln!(
        t,
        "# Heights are metres above the outlet plane; every rung runs it (siloscope run --preset THIS.toml --rung R)."
    );
    let _ = writeln!(t, "name = {:?}", silo.name);
    let _ = writeln!(
        t,
        "description = {:?}",
        format!("{} in a {} m by {} m silo", solid.name, silo.diameter_m, silo.height_m)
    );
    let _ = writeln!(
        t,
        "source = \"siloscope new; the solid's values from EN 1991-4:2006 Annex E, Table E.1\"\n"
    );
    let _ = writeln!(t, "[geometry]\nradius_m = {r}\ncylinder_height_m = {}", silo.height_m);
    if let Some(h) = silo.fill_height_m {
        let _ = writeln!(t, "fill_height_m = {h}");
    }
    let _ = match silo.bottom {
        NewBottom::Hopper { half_angle_deg } => writeln!(
            t,
            "bottom = {{ kind = \"hopper\", half_angle_deg = {half_angle_deg}, outlet_diameter_m = {} }}",
            silo.outlet_m
        ),
        NewBottom::Flat => {
            writeln!(t, "bottom = {{ kind = \"flat\", outlet_diameter_m = {} }}", silo.outlet_m)
        }
    };
    if let Some(i) = &silo.insert {
        let d = i.diameter_m.unwrap_or(0.25 * silo.diameter_m);
        let top = i.top_angle_deg.unwrap_or(60.0);
        let _ = match i.kind {
            NewInsertKind::InvertedCone => writeln!(
                t,
                "insert = {{ kind = \"inverted-cone\", diameter_m = {d}, height_m = {}, top_angle_deg = {top} }}",
                i.height_m
            ),
            NewInsertKind::ConeTopTruncatedBottom => writeln!(
                t,
                "insert = {{ kind = \"cone-top-truncated-bottom\", diameter_m = {d}, height_m = {}, top_angle_deg = {top}, \
                 bottom_angle_deg = {} }}",
                i.height_m,
                i.bottom_angle_deg.unwrap_or(60.0)
            ),
        };
    }
    let _ = writeln!(t, "\n[bulk]");
    let _ = writeln!(
        t,
        "# EN 1991-4 Table E.1's {} on a {} wall gives every value this table does not state;",
        solid.name,
        wall.name()
    );
    let _ = writeln!(
        t,
        "# a value written here wins (`siloscope analytic --preset THIS.toml` lists where each came from)."
    );
    let _ = writeln!(t, "solid = {:?}\nwall_type = \"{}\"", solid.key, wall.name());
    if let Some(d) = silo.grain_diameter_m {
        let _ = writeln!(t, "grain_diameter_m = {d}");
    }
    // read it back once without levels, to place the levels on the loader's own geometry
    let bare = parse_scene(&t, &silo.name)?;
    let g = &bare.geometry;
    let (zt, fill) = (g.transition_z(), g.fill_height());
    let mut levels: Vec<(&str, f64)> = Vec::new();
    if zt > 0.0 {
        levels.push(("H1", 0.5 * zt));
        levels.push(("T1", zt + T1_ABOVE_TRANSITION * silo.diameter_m));
    }
    levels.extend([("C1", zt + 0.25 * fill), ("C2", zt + 0.5 * fill), ("C3", zt + 0.75 * fill)]);
    let _ = writeln!(t, "\n# The bulk's values as read (the table's unless stated above):");
    for s in bulk_sources(&bare) {
        let _ = writeln!(t, "#   {} = {}", s.field, s.value);
    }
    let _ = writeln!(
        t,
        "\n# Measurement levels: H1 half-way up the hopper, T1 just above the transition, C1–C3 at a quarter,\n\
         # a half and three quarters of the fill above it."
    );
    for (name, z) in levels {
        let _ = writeln!(t, "[[levels]]\nname = \"{name}\"\nz_m = {:.4}\n", z);
    }
    let scene = parse_scene(&t, &silo.name)?;
    Ok((t, scene))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn maize() -> NewSilo {
        NewSilo {
            name: "my-silo".into(),
            diameter_m: 3.0,
            height_m: 6.0,
            bottom: NewBottom::Hopper { half_angle_deg: 30.0 },
            outlet_m: 0.3,
            solid: "maize".into(),
            wall_type: None,
            fill_height_m: None,
            grain_diameter_m: None,
            insert: None,
        }
    }

    /// A 6 m maize silo over a 30° hopper reads back as written: the table's maize on a D2 wall,
    /// five levels by the rule (H1 at half of the 2.338 m hopper, T1 6 cm above it, C1–C3 at
    /// 1.5, 3 and 4.5 m above the transition), and the text names its solid.
    #[test]
    fn a_maize_silo_from_a_few_numbers_reads_back_with_its_levels() {
        let (text, s) = new_scene_text(&maize()).unwrap();
        assert!(text.contains("solid = \"maize\"") && text.contains("wall_type = \"D2\""), "{text}");
        assert_eq!(s.bulk.wall_friction_filling, 0.36);
        let zt = s.geometry.transition_z();
        assert!((zt - (1.5 - 0.15) / 30f64.to_radians().tan()).abs() < 1e-9);
        let z: Vec<(String, f64)> = s.levels.iter().map(|l| (l.name.clone(), l.z_m)).collect();
        let want =
            [("H1", 0.5 * zt), ("T1", zt + 0.06), ("C1", zt + 1.5), ("C2", zt + 3.0), ("C3", zt + 4.5)];
        assert_eq!(z.len(), want.len());
        for ((n, z), (wn, wz)) in z.iter().zip(want) {
            assert!(n == wn && (z - wz).abs() < 1e-4, "{n} {z} against {wn} {wz}");
        }
        assert!(s.particles.as_ref().is_some_and(|p| p.first_guess.is_some()), "the DEM's first guess");
        // a first guess of maize: ρ_p = 7500 / 9.81 / 0.6, sliding friction tan 35°, spheres of 3.5 mm
        let p = s.particles.as_ref().unwrap();
        assert!((p.density_kg_m3 - 7500.0 / 9.81 / 0.6).abs() < 1e-9);
        assert!((p.particle_particle.sliding_friction - 35f64.to_radians().tan()).abs() < 1e-12);
        assert_eq!(p.particle_wall.sliding_friction, 0.36);
        // and the DEM's setup of a classroom-sized one says so among its warnings
        let small = NewSilo { diameter_m: 0.2, height_m: 0.3, outlet_m: 0.06, ..maize() };
        let (_, small) = new_scene_text(&small).unwrap();
        let setup =
            crate::dem::setup::DemSetup::from_scene(&small, &crate::solver::RunOptions::default()).unwrap();
        assert!(setup.warnings.iter().any(|w| w.contains("first guess")), "{:?}", setup.warnings);
    }

    /// Impossible combinations are refused with the loader's field: an outlet as wide as the silo,
    /// a fill above the wall, an insert above the solid, an unknown solid, coal without a grain.
    #[test]
    fn impossible_silos_are_refused_naming_the_field() {
        let cases: Vec<(NewSilo, &str)> = vec![
            (NewSilo { outlet_m: 3.0, ..maize() }, "geometry.bottom.outlet_diameter_m"),
            (NewSilo { fill_height_m: Some(7.0), ..maize() }, "geometry.fill_height_m"),
            (
                NewSilo {
                    insert: Some(NewInsert {
                        kind: NewInsertKind::InvertedCone,
                        height_m: 20.0,
                        diameter_m: None,
                        top_angle_deg: None,
                        bottom_angle_deg: None,
                    }),
                    ..maize()
                },
                "geometry.insert",
            ),
            (NewSilo { solid: "marzipan".into(), ..maize() }, "bulk.solid"),
            (NewSilo { solid: "coal".into(), ..maize() }, "bulk.grain_diameter_m"),
        ];
        for (silo, field) in cases {
            let e = new_scene_text(&silo).unwrap_err();
            assert!(e.field.starts_with(field), "{field}: {e}");
        }
        let flat = NewSilo {
            bottom: NewBottom::Flat,
            solid: "coal".into(),
            grain_diameter_m: Some(0.01),
            ..maize()
        };
        let (_, s) = new_scene_text(&flat).unwrap();
        assert_eq!(s.levels.len(), 3, "a flat floor has no hopper levels");
    }
}
