//! The built-in presets: the TOML files of `presets/`, compiled into the binary.

/// (name, TOML text) of every built-in preset, in the order `siloscope presets` lists them.
pub(crate) const PRESETS: &[(&str, &str)] = &[
    ("classroom", include_str!("../../../presets/classroom.toml")),
    ("edinburgh-flat", include_str!("../../../presets/edinburgh-flat.toml")),
    ("flat-model", include_str!("../../../presets/flat-model.toml")),
    ("corn-hopper", include_str!("../../../presets/corn-hopper.toml")),
    ("corn-hopper-insert", include_str!("../../../presets/corn-hopper-insert.toml")),
    ("leon-wheat", include_str!("../../../presets/leon-wheat.toml")),
    ("wheat-200-30", include_str!("../../../presets/wheat-200-30.toml")),
    ("wheat-200-60", include_str!("../../../presets/wheat-200-60.toml")),
    ("wheat-105-30", include_str!("../../../presets/wheat-105-30.toml")),
    ("wheat-105-60", include_str!("../../../presets/wheat-105-60.toml")),
    ("spheres-200-30", include_str!("../../../presets/spheres-200-30.toml")),
];
