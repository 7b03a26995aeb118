//! Bad input ends with exit status 2 and one line naming the file, the field and what is wrong —
//! never a panic or a backtrace.

use std::path::PathBuf;
use std::process::{Command, Output};

const VALID: &str = r#"
name = "t"
description = "test silo"

[geometry]
radius_m = 0.5
cylinder_height_m = 2.0
fill_height_m = 1.8
bottom = { kind = "hopper", half_angle_deg = 30.0, outlet_diameter_m = 0.1 }
insert = { kind = "cone-top-truncated-bottom", diameter_m = 0.25, height_m = 0.8, top_angle_deg = 60.0, bottom_angle_deg = 60.0, bottom_diameter_m = 0.05 }

[bulk]
density_kg_m3 = 800.0
youngs_modulus_pa = 5.0e6
poisson_ratio = 0.3
friction_angle_deg = 30.0
wall_friction_filling = 0.4
wall_friction_discharge = 0.35
grain_diameter_m = 0.004

[[levels]]
name = "C1"
z_m = 1.5

[numerics]
fem_stiffness_scale = 0.5
"#;

fn write(name: &str, text: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("bad_input");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, text).unwrap();
    path
}

fn analytic(arg: &str) -> Output {
    Command::new(env!("CARGO_BIN_EXE_siloscope"))
        .args(["analytic", "--preset", arg])
        .env("RUST_BACKTRACE", "1")
        .output()
        .expect("run siloscope")
}

/// Asserts exit status 2, nothing on stdout, and exactly one stderr line holding every fragment.
#[track_caller]
fn assert_rejected(out: &Output, fragments: &[&str]) {
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "stderr: {err}");
    assert!(out.stdout.is_empty(), "stdout must stay empty: {}", String::from_utf8_lossy(&out.stdout));
    assert_eq!(err.lines().count(), 1, "one line expected: {err}");
    assert!(!err.contains("panicked") && !err.contains("backtrace"), "{err}");
    assert!(err.starts_with("error: "), "{err}");
    for f in fragments {
        assert!(err.contains(f), "{f:?} missing from: {err}");
    }
}

#[test]
fn the_valid_base_scene_is_accepted() {
    let out = analytic(write("valid", VALID).to_str().unwrap());
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
}

#[test]
fn unknown_preset() {
    assert_rejected(&analytic("no-such-silo"), &["no-such-silo", "preset", "unknown preset", "classroom"]);
}

#[test]
fn unreadable_file() {
    assert_rejected(
        &analytic("/nonexistent/dir/scene.toml"),
        &["/nonexistent/dir/scene.toml", "cannot read"],
    );
}

#[test]
fn empty_file() {
    let p = write("empty", "  \n");
    assert_rejected(&analytic(p.to_str().unwrap()), &["empty.toml", "empty"]);
}

#[test]
fn malformed_toml() {
    let p = write("malformed", &VALID.replace("radius_m = 0.5", "radius_m = = 0.5"));
    assert_rejected(&analytic(p.to_str().unwrap()), &["malformed.toml", "line 6"]);
}

/// Each mutation of the valid scene, the field the message must name, and a fragment of the reason.
const CASES: &[(&str, &str, &str, &str, &str)] = &[
    (
        "unknown_key",
        "poisson_ratio = 0.3",
        "poisson_ratio = 0.3\ncolour = 3",
        "bulk",
        "unknown field `colour`",
    ),
    ("missing_field", "friction_angle_deg = 30.0\n", "", "bulk", "missing field `friction_angle_deg`"),
    ("negative_radius", "radius_m = 0.5", "radius_m = -0.5", "geometry.radius_m", "must be positive"),
    (
        "zero_height",
        "cylinder_height_m = 2.0",
        "cylinder_height_m = 0.0",
        "geometry.cylinder_height_m",
        "must be positive",
    ),
    (
        "negative_outlet",
        "outlet_diameter_m = 0.1",
        "outlet_diameter_m = -0.1",
        "geometry.bottom.outlet_diameter_m",
        "must be positive",
    ),
    (
        "outlet_too_wide",
        "outlet_diameter_m = 0.1",
        "outlet_diameter_m = 1.2",
        "geometry.bottom.outlet_diameter_m",
        "smaller than the silo",
    ),
    (
        "insert_too_wide",
        "diameter_m = 0.25",
        "diameter_m = 1.5",
        "geometry.insert.diameter_m",
        "narrower than the silo",
    ),
    (
        "insert_above_solid",
        "height_m = 0.8",
        "height_m = 3.5",
        "geometry.insert.height_m",
        "not inside the solid",
    ),
    // the insert's kind decides which fields it has: a CTC insert cannot lack its lower cone's
    // angle, an inverted cone cannot be given one
    (
        "ctc_insert_without_its_angle",
        "bottom_angle_deg = 60.0, ",
        "",
        "geometry.insert",
        "bottom_angle_deg is required for a cone-top-truncated-bottom insert",
    ),
    (
        "inverted_cone_with_a_lower_cone",
        "kind = \"cone-top-truncated-bottom\"",
        "kind = \"inverted-cone\"",
        "geometry.insert",
        "bottom_angle_deg and bottom_diameter_m belong to a cone-top-truncated-bottom insert",
    ),
    (
        "insert_below_outlet",
        "bottom_angle_deg = 60.0",
        "bottom_angle_deg = 89.0",
        "geometry.insert.bottom_angle_deg",
        "below the outlet",
    ),
    ("insert_in_hopper_wall", "height_m = 0.8", "height_m = 0.1", "geometry.insert.height_m", "hopper wall"),
    (
        "hopper_angle_90",
        "half_angle_deg = 30.0",
        "half_angle_deg = 90.0",
        "geometry.bottom.half_angle_deg",
        "between 0 and 90",
    ),
    (
        "hopper_angle_0",
        "half_angle_deg = 30.0",
        "half_angle_deg = 0.0",
        "geometry.bottom.half_angle_deg",
        "between 0 and 90",
    ),
    (
        "friction_angle_95",
        "friction_angle_deg = 30.0",
        "friction_angle_deg = 95.0",
        "bulk.friction_angle_deg",
        "between 0 and 90",
    ),
    (
        "wall_friction_above_internal",
        "wall_friction_filling = 0.4",
        "wall_friction_filling = 0.9",
        "bulk.wall_friction_filling",
        "exceeds the internal friction angle",
    ),
    ("nan_density", "density_kg_m3 = 800.0", "density_kg_m3 = nan", "bulk.density_kg_m3", "finite"),
    (
        "infinite_modulus",
        "youngs_modulus_pa = 5.0e6",
        "youngs_modulus_pa = inf",
        "bulk.youngs_modulus_pa",
        "finite",
    ),
    ("wrong_type", "radius_m = 0.5", "radius_m = \"wide\"", "geometry.radius_m", "invalid type"),
    ("unknown_bottom", "kind = \"hopper\"", "kind = \"funnel\"", "geometry.bottom", "unknown variant"),
    (
        "fill_above_the_top",
        "fill_height_m = 1.8",
        "fill_height_m = 2.5",
        "geometry.fill_height_m",
        "above the cylinder top",
    ),
    (
        "stiffness_above_one",
        "fem_stiffness_scale = 0.5",
        "fem_stiffness_scale = 2.0",
        "numerics.fem_stiffness_scale",
        "must lie in [0.001, 1]",
    ),
    (
        "unknown_outlet",
        "fem_stiffness_scale = 0.5",
        "fem_stiffness_scale = 0.5\nfem_outlet = \"open\"",
        "numerics.fem_outlet",
        "unknown variant",
    ),
    (
        "level_above_top",
        "z_m = 1.5",
        "z_m = 9.0",
        "levels[0].z_m",
        "between the outlet plane and the silo top",
    ),
];

#[test]
fn each_bad_field_is_named_with_exit_status_2() {
    for (name, from, to, field, reason) in CASES {
        assert!(VALID.contains(from), "{name}: the base scene lacks {from:?}");
        let path = write(name, &VALID.replacen(from, to, 1));
        let out = analytic(path.to_str().unwrap());
        let file = format!("{name}.toml");
        assert_rejected(&out, &[&file, field, reason]);
    }
}

#[test]
fn bad_command_line_arguments_exit_with_status_2() {
    // each bad command line, and the word its error must name ("" for clap's own usage error)
    let cases: [(&[&str], &str); 14] = [
        (&["analytic", "--grid", "1"], ""),
        (&["no-such-command"], ""),
        (&["run", "--rung", "fem", "--stiffness-scale", "0", "--out", "unused"], "--stiffness-scale"),
        (&["run", "--rung", "fem", "--outlet", "open", "--out", "unused"], "--outlet"),
        (&["run", "--rung", "fem", "--set", "bulk.poisson=0.3", "--out", "unused"], "bulk.poisson"),
        (&["run", "--rung", "fem", "--set", "bulk.poisson_ratio", "--out", "unused"], "PATH=VALUE"),
        (&["validate", "--rung", "fem", "--fem", "hourglas=1", "--out", "unused"], "hourglas"),
        (&["validate", "--rung", "fem", "--fem", "stiffness_damping=7", "--out", "unused"], "outside 0–1"),
        (&["validate", "--rung", "dem", "--fem", "hourglass=1", "--out", "unused"], "--fem"),
        // calibrate: a scene without particles, a folder that is not there, a bad field
        (&["calibrate", "--preset", "edinburgh-flat", "--out", "unused.toml"], "[particles]"),
        (&["calibrate", "--out", "no/such/folder/x.toml"], "--out"),
        (
            &["calibrate", "--set", "numerics.dem_fill_layers=500", "--out", "unused.toml"],
            "numerics.dem_fill_layers",
        ),
        // compare: a folder that holds no run
        (&["compare", "no-such-run-a", "no-such-run-b"], "A:"),
        (
            &["run", "--rung", "fem", "--set", "bulk.wall_friction_decay_m_s=-1", "--out", "unused"],
            "bulk.wall_friction_decay_m_s",
        ),
    ];
    for (args, names) in cases {
        let out = Command::new(env!("CARGO_BIN_EXE_siloscope")).args(args).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(String::from_utf8_lossy(&out.stderr).contains(names), "{args:?}");
    }
}

/// A DEM scene's rolling resistance model must be one the particle rung knows.
#[test]
fn an_unknown_rolling_model_is_refused_naming_its_field() {
    let scene = include_str!("../presets/classroom.toml")
        .replace("stiffness_reduction = 1000.0", "stiffness_reduction = 1000.0\nrolling_model = \"sticky\"");
    assert!(scene.contains("sticky"));
    let p = write("bad_rolling_model", &scene);
    assert_rejected(&analytic(p.to_str().unwrap()), &["particles.rolling_model", "unknown variant `sticky`"]);
}

/// A DEM scene whose bodies would not fit in memory is refused before anything is allocated, with
/// its estimate and what to change: 0.1 mm grains in the classroom silo would be 3.4·10⁸ bodies
/// (the cap is 2·10⁶); the run used to start allocating them.
#[test]
fn a_dem_scene_beyond_the_body_cap_is_refused_with_its_estimate() {
    let text = include_str!("../presets/classroom.toml").replace("radius_m = 0.004 }", "radius_m = 0.0001 }");
    let path = write("fine_grains", &text);
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("bad_input").join("fine_grains_out");
    let out = Command::new(env!("CARGO_BIN_EXE_siloscope"))
        .args(["run", "--preset", path.to_str().unwrap(), "--rung", "dem", "--out", dir.to_str().unwrap()])
        .output()
        .unwrap();
    assert_rejected(&out, &["bodies", "cap of 2e6", "coarse_grain_factor"]);
    assert!(!dir.join("summary.json").exists());
}
