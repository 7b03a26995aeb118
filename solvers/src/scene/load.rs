//! Reading a `Scene` from TOML: the built-in presets, files on disk, and one-line errors.

use std::fmt;
use std::path::Path;

use super::presets::PRESETS;
use super::{Insert, InsertKind, Scene};
use serde::{Deserialize, Serialize};

/// Why a scene could not be loaded: names the file, the field and what is wrong, on one line.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneError {
    /// The preset name or file path the scene came from.
    pub source: String,
    /// The dotted field path (e.g. `geometry.radius_m`), or empty when no field applies.
    pub field: String,
    /// What is wrong, in words.
    pub message: String,
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.field.is_empty() {
            write!(f, "{}: {}", self.source, self.message)
        } else {
            write!(f, "{}: {}: {}", self.source, self.field, self.message)
        }
    }
}

impl std::error::Error for SceneError {}

impl SceneError {
    pub(crate) fn new(field: impl Into<String>, message: impl Into<String>) -> Self {
        SceneError { source: String::new(), field: field.into(), message: message.into() }
    }
}

/// The names of the built-in presets, in display order.
pub fn preset_names() -> Vec<&'static str> {
    PRESETS.iter().map(|(name, _)| *name).collect()
}

/// The built-in presets' names with their one-line descriptions, parsed once per process (the
/// front ends list them in every frame of their preset pickers).
pub fn preset_catalogue() -> &'static [(&'static str, String)] {
    static CATALOGUE: std::sync::OnceLock<Vec<(&'static str, String)>> = std::sync::OnceLock::new();
    CATALOGUE.get_or_init(|| {
        PRESETS
            .iter()
            .map(|(name, _)| (*name, resolve_preset(name).map(|s| s.description).unwrap_or_default()))
            .collect()
    })
}

/// Loads a built-in preset by name, or a TOML file if `name_or_path` is not a preset name.
pub fn resolve_preset(name_or_path: &str) -> Result<Scene, SceneError> {
    if let Some((_, text)) = PRESETS.iter().find(|(name, _)| *name == name_or_path) {
        return parse_scene(text, name_or_path);
    }
    let looks_like_path =
        name_or_path.ends_with(".toml") || name_or_path.contains('/') || Path::new(name_or_path).exists();
    if looks_like_path {
        return load_scene(Path::new(name_or_path));
    }
    Err(SceneError {
        source: name_or_path.to_string(),
        field: "preset".into(),
        message: format!(
            "unknown preset (known: {}; or give a path to a .toml file)",
            preset_names().join(", ")
        ),
    })
}

/// Loads and validates a scene from a TOML file.
pub fn load_scene(path: &Path) -> Result<Scene, SceneError> {
    let source = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| SceneError {
        source: source.clone(),
        field: String::new(),
        message: format!("cannot read file: {e}"),
    })?;
    parse_scene(&text, &source)
}

/// Parses and validates a scene from TOML text; `source` names it in errors.
pub fn parse_scene(text: &str, source: &str) -> Result<Scene, SceneError> {
    let with_source = |mut e: SceneError| {
        e.source = source.to_string();
        e
    };
    if text.trim().is_empty() {
        return Err(with_source(SceneError::new("", "file is empty")));
    }
    // a [bulk] that names a stored solid takes what it does not state from EN 1991-4 Table E.1
    let filled;
    let text = match with_stored_solid(text) {
        Ok(Some(t)) => {
            filled = t;
            filled.as_str()
        }
        Ok(None) => text,
        Err((field, message)) => return Err(with_source(SceneError::new(field, message))),
    };
    let deserializer =
        toml::Deserializer::parse(text).map_err(|e| with_source(toml_error(&e, text, String::new())))?;
    let scene: Scene = serde_path_to_error::deserialize(deserializer).map_err(|e| {
        let path = e.path().to_string();
        let path = if path == "." { String::new() } else { path };
        with_source(toml_error(e.inner(), text, path))
    })?;
    super::validate::validate(&scene).map_err(with_source)?;
    Ok(scene)
}

/// The scene text with its `[bulk]` filled from the stored solid it names; `None` when it names
/// none (or is not valid TOML, which the deserializer then reports with its line).
fn with_stored_solid(text: &str) -> Result<Option<String>, super::stored_solids::FillError> {
    // most scenes state their [bulk]: they are read once, not parsed here first
    if !text.contains("solid") && !text.contains("wall_type") {
        return Ok(None);
    }
    let Ok(mut root) = text.parse::<toml::Table>() else { return Ok(None) };
    let Some(toml::Value::Table(bulk)) = root.get_mut("bulk") else { return Ok(None) };
    if !bulk.contains_key("solid") && !bulk.contains_key("wall_type") {
        return Ok(None);
    }
    super::stored_solids::fill_bulk(bulk)?;
    if !root.contains_key("particles")
        && let Some(toml::Value::Table(bulk)) = root.get("bulk")
        && let Some(particles) = super::stored_solids::first_guess_particles(bulk)
    {
        root.insert("particles".into(), toml::Value::Table(particles));
    }
    toml::to_string(&root).map(Some).map_err(|e| ("bulk".into(), format!("cannot write the scene: {e}")))
}

fn toml_error(e: &toml::de::Error, text: &str, field: String) -> SceneError {
    let message = e.message().lines().next().unwrap_or("invalid TOML").trim().to_string();
    let message = match e.span() {
        Some(span) => {
            let line = text[..span.start.min(text.len())].matches('\n').count() + 1;
            format!("{message} (line {line})")
        }
        None => message,
    };
    SceneError::new(field, message)
}

/// The scene with one field set as a scene file would set it: `path` is the field's dotted path
/// (`bulk.wall_friction_discharge`, `numerics.fem_outlet`, `geometry.bottom.outlet_diameter_m`),
/// `value` a TOML value (`0.6`, `true`, `"free"`; a bare word is read as a string). The result is
/// read and validated like a file, so an unknown field or a bad value is refused naming it.
pub fn set_scene_field(scene: &Scene, path: &str, value: &str) -> Result<Scene, SceneError> {
    let err = |message: String| SceneError { source: scene.name.clone(), field: path.to_string(), message };
    let mut root = toml::Table::try_from(scene).map_err(|e| err(format!("cannot write the scene: {e}")))?;
    let value = match toml::from_str::<toml::Table>(&format!("v = {value}")) {
        Ok(mut t) => t.remove("v").unwrap_or(toml::Value::String(value.to_string())),
        Err(_) => toml::Value::String(value.to_string()),
    };
    let keys: Vec<&str> = path.split('.').collect();
    if keys.iter().any(|k| k.is_empty()) {
        return Err(err("must be a dotted field path such as bulk.density_kg_m3".into()));
    }
    let (leaf, tables) = keys.split_last().expect("split gives one key at least");
    let mut table = &mut root;
    for (i, k) in tables.iter().enumerate() {
        table = match table.entry(k.to_string()).or_insert_with(|| toml::Value::Table(toml::Table::new())) {
            toml::Value::Table(t) => t,
            _ => return Err(err(format!("{} is not a table", keys[..=i].join(".")))),
        };
    }
    table.insert(leaf.to_string(), value);
    let text = toml::to_string(&root).map_err(|e| err(format!("cannot write the scene: {e}")))?;
    // (a line number would point into the rewritten scene, not into anything the user wrote)
    parse_scene(&text, &scene.name).map_err(|mut e| {
        if let Some(i) = e.message.rfind(" (line ") {
            e.message.truncate(i);
        }
        e
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every preset survives being written as TOML and read back unchanged, which
    /// `set_scene_field` relies on.
    #[test]
    fn every_preset_reads_back_as_it_was_written() {
        for name in preset_names() {
            let scene = resolve_preset(name).unwrap();
            let text = toml::to_string(&toml::Table::try_from(&scene).unwrap()).unwrap();
            assert_eq!(parse_scene(&text, name).unwrap(), scene, "{name}");
        }
    }

    /// A 6 m maize silo that names its solid and wall type takes φ_im, K_m, μ_m (D2), γ and C_op
    /// from EN 1991-4 Table E.1 (maize: 31°, 0.53, 0.36, (7 + 8)/2 kN/m³, 0.9) and keeps the
    /// modulus its file states; the summary of sources says which is which. An unknown solid or
    /// wall type is refused naming its field.
    #[test]
    fn a_scene_that_names_a_stored_solid_takes_the_table_s_values() {
        use crate::scene::stored_solids::{BulkOrigin, bulk_sources};
        let text = |bulk: &str| {
            format!(
                "name = \"maize-6m\"\ndescription = \"d\"\n[geometry]\nradius_m = 2.0\ncylinder_height_m = 6.0\n\
                 bottom = {{ kind = \"hopper\", half_angle_deg = 30.0, outlet_diameter_m = 0.3 }}\n[bulk]\n{bulk}\n"
            )
        };
        let s = parse_scene(&text("solid = \"maize\"\nwall_type = \"D2\"\nyoungs_modulus_pa = 8.0e6"), "m")
            .unwrap();
        let b = &s.bulk;
        assert_eq!(
            (b.friction_angle_deg, b.lateral_pressure_ratio, b.wall_friction_filling),
            (31.0, Some(0.53), 0.36)
        );
        assert_eq!(
            (b.unit_weight(), b.patch_load_factor, b.repose_angle_deg),
            (7500.0, Some(0.9), Some(35.0))
        );
        assert_eq!((b.youngs_modulus_pa, b.grain_diameter_m), (8.0e6, 0.0035));
        let sources = bulk_sources(&s);
        let origin = |f: &str| sources.iter().find(|x| x.field == f).map(|x| x.origin.clone()).unwrap();
        assert_eq!(origin("youngs_modulus_pa"), BulkOrigin::File);
        assert!(matches!(origin("lateral_pressure_ratio"), BulkOrigin::Table { .. }));
        assert!(matches!(origin("poisson_ratio"), BulkOrigin::Rule { .. }));
        let d3 = parse_scene(&text("solid = \"maize\"\nwall_type = \"D3\""), "m").unwrap();
        assert_eq!(d3.bulk.wall_friction_discharge, 0.53);
        for (bulk, field) in [
            ("solid = \"marzipan\"", "bulk.solid"),
            ("solid = \"maize\"\nwall_type = \"D9\"", "bulk.wall_type"),
            ("solid = \"coal\"", "bulk.grain_diameter_m"),
        ] {
            let e = parse_scene(&text(bulk), "m").unwrap_err();
            assert_eq!(e.field, field, "{e}");
        }
    }

    /// A field set by its dotted path changes that field alone; a bare word is a string; an
    /// unknown field or a bad value is refused naming the field.
    #[test]
    fn a_field_set_by_its_path_changes_that_field_only() {
        let scene = resolve_preset("edinburgh-flat").unwrap();
        let s = set_scene_field(&scene, "bulk.wall_friction_discharge", "0.6").unwrap();
        assert_eq!(s.bulk.wall_friction_discharge, 0.6);
        assert_eq!(Scene { bulk: scene.bulk.clone(), ..s.clone() }, scene);
        let s = set_scene_field(&scene, "numerics.fem_outlet", "free").unwrap();
        assert_eq!(s.numerics.fem_outlet, crate::scene::FemOutlet::Free);
        let s = set_scene_field(&scene, "geometry.bottom.outlet_diameter_m", "0.08").unwrap();
        assert_eq!(s.geometry.outlet_diameter(), 0.08);
        let e = set_scene_field(&scene, "bulk.no_such_field", "1").unwrap_err();
        assert!(e.to_string().contains("no_such_field"), "{e}");
        let e = set_scene_field(&scene, "bulk.poisson_ratio", "0.7").unwrap_err();
        assert!(e.to_string().contains("bulk.poisson_ratio"), "{e}");
        assert!(set_scene_field(&scene, "bulk..x", "1").is_err());
    }
}

/// An insert as a scene file writes it: one table holding `kind` and the fields of every kind
/// ([`Insert`] keeps only its kind's).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct InsertFields {
    kind: InsertKindName,
    diameter_m: f64,
    height_m: f64,
    top_angle_deg: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    bottom_angle_deg: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    bottom_diameter_m: Option<f64>,
}

#[derive(Debug, Clone, Copy, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
enum InsertKindName {
    InvertedCone,
    ConeTopTruncatedBottom,
}

impl TryFrom<InsertFields> for Insert {
    type Error = String;
    /// A CTC insert without its lower cone's angle, or an inverted cone given one, is refused
    /// naming the field.
    fn try_from(f: InsertFields) -> Result<Insert, String> {
        let kind = match (f.kind, f.bottom_angle_deg, f.bottom_diameter_m) {
            (InsertKindName::InvertedCone, None, None) => InsertKind::InvertedCone,
            (InsertKindName::InvertedCone, _, _) => {
                return Err("bottom_angle_deg and bottom_diameter_m belong to a cone-top-truncated-bottom \
                            insert, not an inverted cone"
                    .into());
            }
            (InsertKindName::ConeTopTruncatedBottom, Some(angle), d) => InsertKind::ConeTopTruncatedBottom {
                bottom_angle_deg: angle,
                bottom_diameter_m: d.unwrap_or(0.0),
            },
            (InsertKindName::ConeTopTruncatedBottom, None, _) => {
                return Err("bottom_angle_deg is required for a cone-top-truncated-bottom insert".into());
            }
        };
        Ok(Insert { kind, diameter_m: f.diameter_m, height_m: f.height_m, top_angle_deg: f.top_angle_deg })
    }
}

impl From<Insert> for InsertFields {
    fn from(i: Insert) -> InsertFields {
        let (kind, bottom_angle_deg, bottom_diameter_m) = match i.kind {
            InsertKind::InvertedCone => (InsertKindName::InvertedCone, None, None),
            InsertKind::ConeTopTruncatedBottom { bottom_angle_deg, bottom_diameter_m } => {
                (InsertKindName::ConeTopTruncatedBottom, Some(bottom_angle_deg), Some(bottom_diameter_m))
            }
        };
        InsertFields {
            kind,
            diameter_m: i.diameter_m,
            height_m: i.height_m,
            top_angle_deg: i.top_angle_deg,
            bottom_angle_deg,
            bottom_diameter_m,
        }
    }
}
