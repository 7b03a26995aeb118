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
