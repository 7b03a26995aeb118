//! The built-in presets: the TOML files of `presets/`, compiled into the binary.

/// (name, TOML text) of every built-in preset, in the order `siloscope presets` lists them.
pub(crate) const PRESETS: &[(&str, &str)] = &[
    ("classroom", include_str!("../../../presets/classroom.toml")),
    ("edinburgh-flat", include_str!("../../../presets/edinburgh-flat.toml")),
];
