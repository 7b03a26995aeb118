//! Hostile scenes: the presets with their numbers replaced at random (NaN, ±∞, zero, negative,
//! 1e±300, arbitrary floats). Parsing and checking a scene, the analytic model, the DEM's setup
//! and the FEM's construction must each end with a result or an error — never a panic, never a
//! hang or an allocation the size of the input's numbers (the rungs refuse a run beyond their
//! body and element caps before allocating it).
//!
//! CI runs 48 cases; a longer run: `SCENE_FUZZ_CASES=20000 cargo test --release -p
//! siloscope-solvers --test scene_fuzz`.

use proptest::prelude::*;
use siloscope_solvers::analytic::AnalyticModel;
use siloscope_solvers::dem::DemSetup;
use siloscope_solvers::fem::FemSolver;
use siloscope_solvers::scene::{Resolution, parse_scene};
use siloscope_solvers::solver::RunOptions;

const PRESETS: [&str; 6] = [
    include_str!("../../presets/classroom.toml"),
    include_str!("../../presets/edinburgh-flat.toml"),
    include_str!("../../presets/corn-hopper-insert.toml"),
    include_str!("../../presets/leon-wheat.toml"),
    include_str!("../../presets/spheres-200-30.toml"),
    include_str!("../../presets/wheat-105-30.toml"),
];

/// Byte ranges of the numbers written as `key = number` (also inside inline tables), outside
/// comments.
fn number_spans(text: &str) -> Vec<(usize, usize)> {
    let mut spans = Vec::new();
    let mut offset = 0;
    for line in text.split_inclusive('\n') {
        let code = line.split('#').next().unwrap_or("");
        let bytes = code.as_bytes();
        let mut i = 0;
        while i + 1 < bytes.len() {
            if bytes[i] == b'=' && bytes[i + 1] == b' ' {
                let start = i + 2;
                let mut end = start;
                while end < bytes.len() && (bytes[end].is_ascii_digit() || b".eE+-_".contains(&bytes[end])) {
                    end += 1;
                }
                if end > start && bytes[start] != b'"' {
                    spans.push((offset + start, offset + end));
                }
                i = end;
            } else {
                i += 1;
            }
        }
        offset += line.len();
    }
    spans
}

fn hostile_number() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("nan".to_string()),
        Just("inf".to_string()),
        Just("-inf".to_string()),
        Just("0.0".to_string()),
        Just("0".to_string()),
        Just("-1.0".to_string()),
        Just("1e300".to_string()),
        Just("1e-300".to_string()),
        Just("4294967296".to_string()),
        // near the preset's own value: scenes that pass the checks and reach the rungs
        (0.25f64..4.0).prop_map(|x| format!("×{x}")),
        (0.25f64..4.0).prop_map(|x| format!("×{x}")),
        (0.25f64..4.0).prop_map(|x| format!("×{x}")),
        (-1e4f64..1e4).prop_map(|x| format!("{x:e}")),
        (0.0f64..2.0).prop_map(|x| format!("{x}")),
        any::<f64>().prop_map(|x| if x.is_finite() { format!("{x:e}") } else { "nan".to_string() }),
    ]
}

fn cases() -> u32 {
    std::env::var("SCENE_FUZZ_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(48)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(), ..ProptestConfig::default() })]

    #[test]
    fn a_hostile_scene_gets_a_result_or_an_error(
        preset in 0..PRESETS.len(),
        edits in proptest::collection::vec((any::<prop::sample::Index>(), hostile_number()), 1..4),
    ) {
        let mut text = PRESETS[preset].to_string();
        // replace from the last span backwards so the earlier spans stay where they are
        let spans = number_spans(&text);
        let mut chosen: Vec<(usize, String)> = edits.into_iter().map(|(i, v)| (i.index(spans.len()), v)).collect();
        chosen.sort_by_key(|c| std::cmp::Reverse(c.0));
        chosen.dedup_by_key(|c| c.0);
        for (k, value) in chosen {
            let (a, b) = spans[k];
            let value = match value.strip_prefix('×') {
                Some(f) => {
                    let own: f64 = text[a..b].replace('_', "").parse().unwrap_or(1.0);
                    format!("{:e}", own * f.parse::<f64>().unwrap_or(1.0))
                }
                None => value,
            };
            text.replace_range(a..b, &value);
        }
        let Ok(scene) = parse_scene(&text, "fuzz") else { return Ok(()) };
        let model = AnalyticModel::new(&scene);
        for f in [0.0, 0.3, 0.7, 1.0] {
            let _ = model.at(f * scene.geometry.top_z());
        }
        let run = RunOptions { resolution: Some(Resolution::Coarse), until_fraction: 0.3, discharge_time_s: None };
        if scene.particles.is_some() {
            let _ = DemSetup::from_scene(&scene, &run);
        }
        let _ = FemSolver::new(&scene, &run);
    }
}

#[test]
fn the_spans_are_the_presets_numbers() {
    let text = PRESETS[0];
    let spans = number_spans(text);
    let values: Vec<&str> = spans.iter().map(|&(a, b)| &text[a..b]).collect();
    assert!(values.contains(&"0.1") && values.contains(&"0.06") && values.contains(&"5.0e6"), "{values:?}");
    assert!(values.iter().all(|v| v.parse::<f64>().is_ok()), "{values:?}");
}
