//! The LIGGGHTS hand-off for real: a small silo exported, run by Debian's `liggghts` for a bounded
//! time (spheres on one process, three-sphere clumps with `mpirun -np 2`), and imported back. `.ci/run`
//! installs `liggghts` and `openmpi-bin` and sets `SILOSCOPE_REQUIRE_LIGGGHTS=1`, which makes a
//! missing `liggghts` a failure; elsewhere these tests say they were skipped and pass.

mod common;

use std::path::Path;
use std::process::Command;

use common::{fresh_dir, read_json, siloscope};

/// A hopper silo of 60 mm with a 24 mm outlet and a shallow fill, about a thousand bodies of
/// 4 mm: seconds of LIGGGHTS.
fn small_scene(shape: &str) -> String {
    common::small_particle_silo(0.03, 0.04, 0.012, 0.024, shape)
}

fn liggghts_present() -> bool {
    let found =
        Command::new("sh").args(["-c", "command -v liggghts"]).output().is_ok_and(|o| o.status.success());
    if !found {
        assert!(
            std::env::var_os("SILOSCOPE_REQUIRE_LIGGGHTS").is_none(),
            "liggghts is required here (SILOSCOPE_REQUIRE_LIGGGHTS) but not installed: apt-get install liggghts openmpi-bin"
        );
        eprintln!("skipped: no liggghts on PATH (Debian: apt-get install liggghts openmpi-bin)");
    }
    found
}

/// Exports the small scene of `shape` (changed by `edit`), runs the deck with `launcher` +
/// `liggghts`, imports it; returns the summary.
fn hand_off(
    name: &str,
    shape: &str,
    edit: impl Fn(String) -> String,
    launcher: &[&str],
) -> serde_json::Value {
    let dir = fresh_dir("liggghts", name);
    std::fs::create_dir_all(&dir).unwrap();
    let scene = dir.join("scene.toml");
    let text = edit(small_scene(shape));
    std::fs::write(&scene, &text).unwrap();
    let deck = dir.join("deck");
    let s = scene.to_str().unwrap();
    let out = siloscope(&[
        "export",
        "liggghts",
        "--preset",
        s,
        "--settle-s",
        "0.15",
        "--discharge-s",
        "0.15",
        "--out",
        deck.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "export: {}", String::from_utf8_lossy(&out.stderr));
    let mut cmd = Command::new(launcher.first().copied().unwrap_or("liggghts"));
    cmd.args(&launcher[1.min(launcher.len())..]);
    if !launcher.is_empty() {
        cmd.arg("liggghts");
    }
    let run = cmd
        .args(["-in", "in.siloscope", "-log", "log.liggghts", "-screen", "screen.txt"])
        .env("OMPI_ALLOW_RUN_AS_ROOT", "1")
        .env("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
        .current_dir(&deck)
        .output()
        .expect("start liggghts");
    let screen = std::fs::read_to_string(deck.join("screen.txt")).unwrap_or_default();
    assert!(
        run.status.success(),
        "liggghts failed: {}\n{}",
        String::from_utf8_lossy(&run.stderr),
        tail(&screen)
    );
    assert!(!screen.lines().any(|l| l.starts_with("ERROR")), "{}", tail(&screen));
    // the bodies were inserted: the insertion's report names as many as the export asked for
    let meta = read_json(&deck.join("siloscope-export.json"));
    let bodies = meta["bodies"].as_u64().unwrap();
    assert!(bodies > 100, "{bodies}");
    let inserted: u64 = screen
        .lines()
        .filter_map(|l| l.strip_prefix("INFO: Particle insertion ins"))
        .filter_map(|l| l.split_once(": inserted ").map(|(_, n)| n))
        .filter_map(|l| l.split_whitespace().next()?.parse::<u64>().ok())
        .sum();
    assert!(inserted as f64 >= 0.95 * bodies as f64, "inserted {inserted} of {bodies}:\n{}", tail(&screen));
    let imported = dir.join("imported");
    let out = siloscope(&[
        "import",
        "liggghts",
        deck.to_str().unwrap(),
        "--preset",
        s,
        "--out",
        imported.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "import: {}", String::from_utf8_lossy(&out.stderr));
    for f in ["summary.json", "wall_pressure.csv", "discharge.csv"] {
        assert!(Path::new(&imported.join(f)).exists(), "{f}");
    }
    read_json(&imported.join("summary.json"))
}

fn tail(s: &str) -> String {
    s.lines().rev().take(15).collect::<Vec<_>>().into_iter().rev().collect::<Vec<_>>().join("\n")
}

/// What every imported run must hold: siloscope's keys, filled from LIGGGHTS' files — a mass
/// out that 0.15 s of an open 6-diameter outlet makes non-zero, a settled bulk density
/// between loose random packing (0.55) and the densest (0.74) of the grain density, a filling
/// pressure at the transition level.
fn check(summary: &serde_json::Value) {
    assert_eq!(summary["solver"], "liggghts");
    let fraction = summary["discharged_fraction"].as_f64().unwrap();
    assert!(fraction > 0.01 && fraction < 1.0, "{fraction}");
    let rho = summary["bulk_density_kg_m3"].as_f64().unwrap();
    assert!(rho > 0.5 * 2500.0 && rho < 0.74 * 2500.0, "{rho}");
    let t1 = summary["levels"].as_array().unwrap().iter().find(|l| l["name"] == "T1").cloned();
    let p = t1.and_then(|l| l["p_fill_kpa"].as_f64());
    assert!(p.is_some_and(|p| p > 0.0), "{:?}", summary["levels"]);
}

#[test]
fn a_sphere_scene_runs_in_liggghts_and_comes_back() {
    if !liggghts_present() {
        return;
    }
    check(&hand_off("spheres", r#"{ kind = "sphere", radius_m = 0.002 }"#, |s| s, &[]));
}

/// The clumps stand in steel walls (G = 80 GPa): LIGGGHTS refuses a Young's modulus over 1 GPa
/// unless a deck declares `hard_particles yes`, and decks without it stopped at their first
/// `fix` for every scene with real walls (the wheat presets), while the soft-walled small silo
/// went through.
#[test]
fn a_clump_scene_in_steel_walls_runs_in_liggghts_on_two_processes_and_comes_back() {
    if !liggghts_present() {
        return;
    }
    let clump = r#"{ kind = "clump", spheres = [[-0.001, 0.0, 0.0, 0.0018], [0.0, 0.0, 0.0, 0.002], [0.001, 0.0, 0.0, 0.0018]] }"#;
    let steel = |scene: String| {
        assert!(scene.contains("wall_shear_modulus_pa = 2.0e6"), "the small silo's walls moved");
        scene.replace("wall_shear_modulus_pa = 2.0e6", "wall_shear_modulus_pa = 8.0e10")
    };
    check(&hand_off("clumps", clump, steel, &["mpirun", "--oversubscribe", "-np", "2"]));
}
