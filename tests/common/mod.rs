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
