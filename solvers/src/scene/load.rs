//! Reading a `Scene` from TOML: the built-in presets, files on disk, and one-line errors.

use std::fmt;
use std::path::Path;

use super::Scene;
use super::presets::PRESETS;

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
