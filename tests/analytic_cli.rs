//! `siloscope analytic` as scripts use it: its JSON keys, checked against docs/theory.md §5(a).

mod common;
use common::siloscope;

fn json(args: &[&str]) -> serde_json::Value {
    let out = siloscope(args);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).expect("valid JSON")
}

/// Janssen p_hf at the seven Edinburgh pressure cells, μ = 0.6, K = 0.46 (docs/theory.md §5(a), computed
/// independently): within 0.5 %.
#[test]
fn edinburgh_flat_janssen_at_the_seven_cells_matches_theory() {
    let v = json(&["analytic", "--preset", "edinburgh-flat", "--json"]);
    let expected =
        [(0.35, 4.13), (0.70, 4.12), (1.05, 4.10), (1.40, 4.07), (2.10, 3.93), (2.80, 3.52), (3.50, 2.26)];
    let levels = v["levels"].as_array().expect("levels");
    assert_eq!(levels.len(), 7);
    for (level, (z, p)) in levels.iter().zip(expected) {
        assert!((level["z_m"].as_f64().unwrap() - z).abs() < 1e-9);
        let got = level["janssen"]["p_hf_kpa"].as_f64().unwrap();
        assert!((got / p - 1.0).abs() < 0.005, "{}: {got} kPa vs theory {p} kPa", level["name"]);
        // slender silo: EN discharge = 1.15 × filling (docs/theory.md §5(a), column "1.15·p_hf μ=0.6")
        let dis = level["en1991"]["p_discharge_kpa"].as_f64().unwrap();
        assert!((dis / (1.15 * got) - 1.0).abs() < 1e-3);
    }
    assert_eq!(v["flow_pattern"], "funnel");
    assert_eq!(v["preset"], "edinburgh-flat");
    // Beverloo, ρ_b = 1448 kg/m³, d = 0.5 mm, C = 0.58, k = 1.5: ≈ 0.80 kg/s (docs/theory.md §5(a))
    let w = v["discharge_rate_kg_s"]["beverloo"].as_f64().unwrap();
    assert!((w - 0.80).abs() < 0.01, "{w}");
    assert!(v["discharge_rate_kg_s"]["oldal"].as_f64().unwrap() > 0.0);
    assert_eq!(v["grid"].as_array().unwrap().len(), 21);
}

/// The table names every level and says which slenderness class applies.
#[test]
fn the_table_lists_the_levels_in_kpa() {
    let out = siloscope(&["analytic", "--preset", "edinburgh-flat"]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    for name in ["A5", "B5", "C5", "D5", "F5", "G5", "H5"] {
        assert!(text.contains(name), "{name} missing");
    }
    assert!(text.contains("slender"));
    assert!(text.contains("kPa"));
}

/// `presets` lists every preset with a description, and each one's analytic JSON has the keys that
/// scripts rely on.
#[test]
fn every_preset_gives_the_stable_json_keys() {
    let out = siloscope(&["presets"]);
    assert!(out.status.success());
    let list = String::from_utf8(out.stdout).unwrap();
    let names: Vec<&str> = list.lines().filter_map(|l| l.split_whitespace().next()).collect();
    assert!(names.contains(&"classroom") && names.contains(&"edinburgh-flat"), "{list}");
    for name in names {
        let v = json(&["analytic", "--preset", name, "--json"]);
        for key in ["preset", "levels", "grid", "flow_pattern", "discharge_rate_kg_s"] {
            assert!(!v[key].is_null(), "{name}: {key} missing");
        }
        for l in v["levels"].as_array().unwrap() {
            assert!(l["en1991"]["p_fill_kpa"].as_f64().unwrap() >= 0.0, "{name}");
            assert!(l["en1991"]["p_discharge_kpa"].as_f64().unwrap() >= 0.0, "{name}");
        }
        assert!(v["discharge_rate_kg_s"]["beverloo"].is_number());
        assert!(v["discharge_rate_kg_s"]["oldal"].is_number());
    }
}
