//! The headless surface of the TUI: `siloscope tui --headless`, and the bare command with no TTY
//! (as under `cargo test`, where stdout is a pipe).

mod common;
use common::siloscope;

#[test]
fn headless_prints_the_frames_as_text() {
    let out = siloscope(&["tui", "--headless", "--frames", "3", "--size", "80x24", "--frame-ms", "10"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    assert_eq!(text.matches("── frame ").count(), 3);
    assert_eq!(text.lines().count(), 3 * 25);
    assert!(text.contains("wall pressure"));
    assert!(text.contains("classroom"));
}

#[test]
fn headless_takes_preset_and_solver() {
    let out =
        siloscope(&["tui", "--headless", "--preset", "edinburgh-flat", "--rung", "fem", "--size", "100x30"]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("edinburgh-flat"));
    assert!(text.contains(" fem "));
}

#[test]
fn bare_command_without_a_tty_prints_one_frame() {
    let out = siloscope(&[]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    let first = text.lines().next().unwrap();
    assert!(first.starts_with("siloscope: no terminal"), "{first}");
    assert_eq!(text.matches("── frame ").count(), 1);
    let out = siloscope(&["tui"]);
    assert!(out.status.success());
}

#[test]
fn headless_bad_input_is_one_line_exit_2() {
    let out = siloscope(&["tui", "--headless", "--preset", "no-such-silo"]);
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(String::from_utf8_lossy(&out.stderr).lines().count(), 1);
    let out = siloscope(&["tui", "--headless", "--size", "80by24"]);
    assert_eq!(out.status.code(), Some(2));
}

/// `--reference DIR` draws another run's curves beside the live run: a LIGGGHTS run brought in
/// by `import liggghts` is named so in both charts' legends; a folder that is not a run is refused
/// in one line naming the flag and the file, exit 2.
#[test]
fn a_reference_run_is_drawn_beside_the_live_one() {
    let dir = common::fresh_dir("tui", "reference");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("summary.json"), r#"{"solver": "liggghts"}"#).unwrap();
    std::fs::write(
        dir.join("wall_pressure.csv"),
        "stage,z_m,p_normal_kpa,p_shear_kpa,janssen_kpa,en1991_kpa\nfilling,0.1,1.0,0.2,,\nfilling,0.2,0.8,0.2,,\ndischarge,0.1,1.3,0.3,,\ndischarge,0.2,0.9,0.2,,\n",
    )
    .unwrap();
    std::fs::write(dir.join("discharge.csv"), "t_s,mass_out_kg\n0,0\n1,1.5\n").unwrap();
    let d = dir.to_str().unwrap();
    let out = siloscope(&["tui", "--headless", "--reference", d, "--size", "160x40"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    for name in ["LIGGGHTS fill", "LIGGGHTS avg", "━LIGGGHTS "] {
        assert!(text.contains(name), "{name} missing:\n{text}");
    }
    std::fs::remove_file(dir.join("discharge.csv")).unwrap();
    let out = siloscope(&["tui", "--headless", "--reference", d]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(
        err.contains("--reference") && err.contains("discharge.csv") && err.lines().count() == 1,
        "{err}"
    );
}
