//! `siloscope new`: a scene file from a few numbers (`scene::new_scene`) — the silo's sizes, its
//! bottom and outlet, a stored solid of EN 1991-4 Table E.1, an optional insert — written where
//! `--out` says, refused with the loader's one-line error when the combination cannot be built.

use std::path::PathBuf;

use siloscope_solvers::scene::new_scene::{NewBottom, NewInsert, NewInsertKind, NewSilo, new_scene_text};
use siloscope_solvers::scene::stored_solids::WallType;

use crate::error::{CliError, bad_input};

/// A wall type on the command line (EN 1991-4 Table 4.1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum WallTypeArg {
    /// Slippery: polished or cold-rolled stainless steel, polished aluminium, UHMW polyethylene.
    D1,
    /// Smooth: smooth mild carbon steel, galvanised or coated steel (the default).
    D2,
    /// Rough: shot-blasted or weathered carbon steel, concrete.
    D3,
}

/// An insert's shape on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum InsertArg {
    /// An inverted cone (flat below).
    InvertedCone,
    /// A cone top over a truncated-cone bottom (the corn silo's).
    Ctc,
}

/// What `siloscope new` is told.
#[derive(Debug, Clone, clap::Args)]
pub struct NewArgs {
    /// Cylinder diameter, m.
    #[arg(long)]
    pub diameter: f64,
    /// Height of the vertical wall above the transition (or the floor), m.
    #[arg(long)]
    pub height: f64,
    /// A conical hopper with this half-angle from the vertical, degrees.
    #[arg(long, conflicts_with = "flat", required_unless_present = "flat")]
    pub hopper_angle: Option<f64>,
    /// A flat floor instead of a hopper.
    #[arg(long)]
    pub flat: bool,
    /// Outlet diameter, m.
    #[arg(long)]
    pub outlet: f64,
    /// A stored solid of EN 1991-4 Table E.1 (`siloscope materials` lists them).
    #[arg(long)]
    pub solid: String,
    /// The wall's surface category, EN 1991-4 Table 4.1.
    #[arg(long, value_enum, default_value = "d2")]
    pub wall_type: WallTypeArg,
    /// Fill height above the transition, m (default: full to the top of the wall).
    #[arg(long)]
    pub fill_height: Option<f64>,
    /// Grain diameter, m (default: the table's typical grain, where it has one).
    #[arg(long)]
    pub grain_diameter: Option<f64>,
    /// A flow-correcting insert of this shape.
    #[arg(long, value_enum, requires = "insert_height")]
    pub insert: Option<InsertArg>,
    /// Height of the insert's widest section above the outlet plane, m.
    #[arg(long, requires = "insert")]
    pub insert_height: Option<f64>,
    /// Diameter of the insert's widest section, m (default: a quarter of the silo's).
    #[arg(long, requires = "insert")]
    pub insert_diameter: Option<f64>,
    /// The scene file to write (its stem names the scene).
    #[arg(long, value_name = "FILE")]
    pub out: PathBuf,
}

/// Writes the scene file; a combination the loader refuses is bad input (exit status 2).
pub fn new_command(args: &NewArgs) -> Result<(), CliError> {
    let name = args.out.file_stem().and_then(|s| s.to_str()).unwrap_or("my-silo").to_string();
    let silo = NewSilo {
        name,
        diameter_m: args.diameter,
        height_m: args.height,
        bottom: match args.hopper_angle {
            Some(a) => NewBottom::Hopper { half_angle_deg: a },
            None => NewBottom::Flat,
        },
        outlet_m: args.outlet,
        solid: args.solid.clone(),
        wall_type: Some(match args.wall_type {
            WallTypeArg::D1 => WallType::D1,
            WallTypeArg::D2 => WallType::D2,
            WallTypeArg::D3 => WallType::D3,
        }),
        fill_height_m: args.fill_height,
        grain_diameter_m: args.grain_diameter,
        insert: args.insert.map(|kind| NewInsert {
            kind: match kind {
                InsertArg::InvertedCone => NewInsertKind::InvertedCone,
                InsertArg::Ctc => NewInsertKind::ConeTopTruncatedBottom,
            },
            height_m: args.insert_height.unwrap_or(0.0),
            diameter_m: args.insert_diameter,
            top_angle_deg: None,
            bottom_angle_deg: None,
        }),
    };
    let (text, scene) = new_scene_text(&silo).map_err(bad_input)?;
    std::fs::write(&args.out, text)
        .map_err(|e| CliError::Failed(format!("--out {}: cannot write: {e}", args.out.display())))?;
    println!(
        "wrote {}: {} in a {} m by {} m silo, {} levels; run it with `siloscope run --preset {} --rung fem --out DIR`",
        args.out.display(),
        scene.bulk.solid.as_deref().unwrap_or(""),
        args.diameter,
        args.height,
        scene.levels.len(),
        args.out.display()
    );
    Ok(())
}
