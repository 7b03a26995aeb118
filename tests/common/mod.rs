//! Helpers shared by the tests that run the `siloscope` binary (each test file uses some of them).
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Runs the binary with `args` and returns what it did.
pub fn siloscope(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_siloscope")).args(args).output().expect("run siloscope")
}

/// An empty scratch folder `CARGO_TARGET_TMPDIR/<group>/<name>` (an earlier one removed first).
pub fn fresh_dir(group: &str, name: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(group).join(name);
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// A JSON file, parsed.
pub fn read_json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// A small hopper silo (30° half-angle) of soft particles as scene TOML, for tests that run the
/// DEM or hand it to LIGGGHTS in seconds: `radius`, `cylinder`, `fill` and `outlet` in m, `shape`
/// the `[particles] shape` value; levels T1 at the transition and C1 above it.
pub fn small_particle_silo(radius: f64, cylinder: f64, fill: f64, outlet: f64, shape: &str) -> String {
    let z_t = (radius - 0.5 * outlet) / 30f64.to_radians().tan();
    format!(
        r#"name = "small-particle-silo"
description = "test"
[geometry]
radius_m = {radius}
cylinder_height_m = {cylinder}
fill_height_m = {fill}
bottom = {{ kind = "hopper", half_angle_deg = 30.0, outlet_diameter_m = {outlet} }}
[bulk]
density_kg_m3 = 1500.0
youngs_modulus_pa = 5.0e6
poisson_ratio = 0.3
friction_angle_deg = 30.0
wall_friction_filling = 0.3
wall_friction_discharge = 0.3
grain_diameter_m = 0.004
[particles]
shape = {shape}
density_kg_m3 = 2500.0
shear_modulus_pa = 2.0e6
poisson_ratio = 0.3
wall_shear_modulus_pa = 2.0e6
wall_poisson_ratio = 0.3
stiffness_reduction = 1000.0
particle_particle = {{ restitution = 0.5, sliding_friction = 0.5, rolling_friction = 0.02 }}
particle_wall = {{ restitution = 0.5, sliding_friction = 0.4, rolling_friction = 0.02 }}
[[levels]]
name = "T1"
z_m = {z_t:.4}
[[levels]]
name = "C1"
z_m = {c1:.4}
[numerics]
coarse_grain_factor = 1.0
seed = 7
"#,
        c1 = z_t + 0.5 * fill.max(0.01)
    )
}
