//! The EN 1991-4 load cases and the stored solid's sources in the analytic report: the
//! `load_cases` and `stored_solid` objects of `siloscope analytic --json` (kPa, m, t) and their
//! lines in its text table.

use serde_json::{Value, json};

use super::load_cases::{HopperCase, LoadCases, WallCase, WallLoad, load_cases};
use crate::scene::Scene;
use crate::scene::stored_solids::{BulkOrigin, DEFAULT_WALL_TYPE, bulk_sources};

const KPA: f64 = 1e-3;

/// Rounds a pressure in Pa to 4 decimals of kPa.
fn kpa(p: f64) -> Value {
    if p.is_finite() { json!((p * KPA * 1e4).round() / 1e4) } else { Value::Null }
}

fn wall_load_json(name: Option<&str>, l: &WallLoad) -> Value {
    let mut v = json!({
        "z_m": (l.z_m * 1e4).round() / 1e4,
        "p_hf_kpa": kpa(l.p_hf), "p_wf_kpa": kpa(l.p_wf), "p_vf_kpa": kpa(l.p_vf),
        "p_he_kpa": kpa(l.p_he), "p_we_kpa": kpa(l.p_we),
    });
    if let Some(n) = name {
        v["name"] = json!(n);
    }
    v
}

fn wall_case_json(c: &WallCase, names: &[Option<&str>]) -> Value {
    json!({
        "K": c.values.k, "mu": c.values.mu, "phi_deg": c.values.phi_deg, "z_o_m": c.z_o_m,
        "bottom_of_vertical_wall": wall_load_json(None, &c.at_bottom),
        "profile": c.profile.iter().zip(names.iter().chain(std::iter::repeat(&None)))
            .map(|(l, n)| wall_load_json(*n, l)).collect::<Vec<_>>(),
    })
}

fn hopper_case_json(c: &HopperCase) -> Value {
    json!({
        "K": c.values.k, "mu": c.values.mu, "phi_deg": c.values.phi_deg, "class": c.class.name(),
        "F": c.f, "p_vft_kpa": kpa(c.p_vft), "max_p_n_kpa": kpa(c.max_p_n),
        "profile": c.profile.iter().map(|l| json!({
            "z_m": (l.z_m * 1e4).round() / 1e4, "p_v_kpa": kpa(l.p_v), "p_n_kpa": kpa(l.p_n), "p_t_kpa": kpa(l.p_t),
        })).collect::<Vec<_>>(),
    })
}

/// The `load_cases` object: the cases at the scene's levels and at the `grid` heights, m
/// (`null` for a scene that names no stored solid).
pub fn load_cases_json(scene: &Scene, grid: &[f64]) -> Value {
    let heights: Vec<f64> = scene.levels.iter().map(|l| l.z_m).chain(grid.iter().copied()).collect();
    let Some(lc) = load_cases(scene, &heights) else { return Value::Null };
    let g = &scene.geometry;
    // the levels in the cylinder, in the order load_cases keeps them (their heights first)
    let names: Vec<Option<&str>> = scene
        .levels
        .iter()
        .filter(|l| l.z_m >= g.transition_z() && l.z_m <= g.surface_z())
        .map(|l| Some(l.name.as_str()))
        .collect();
    let wall: serde_json::Map<String, Value> =
        lc.wall.iter().map(|c| (c.spec.name.to_string(), wall_case_json(c, &names))).collect();
    let hopper: serde_json::Map<String, Value> =
        lc.hopper.iter().map(|c| (c.spec.name.to_string(), hopper_case_json(c))).collect();
    json!({
        "standard": "EN 1991-4:2006, Table 3.1, with the solid's values of Annex E, Table E.1",
        "solid": lc.solid.name,
        "wall_type": lc.wall_type.name(),
        "gamma_upper_kn_m3": lc.gamma_upper_n_m3 * 1e-3,
        "stored_mass_t": lc.stored_mass_t,
        "action_assessment_class": lc.class.number(),
        "slenderness": lc.slenderness.name(),
        "c_h": lc.factors.c_h,
        "c_w": lc.factors.c_w,
        "vertical_wall": wall,
        "hopper": if hopper.is_empty() { Value::Null } else { Value::Object(hopper) },
        "patch_loads": lc.patch.map(|p| json!({"c_pf": p.c_pf, "c_pe": p.c_pe, "zone_height_m": p.zone_height,
            "p_pf_kpa": kpa(p.p_pf), "p_pe_kpa": kpa(p.p_pe), "f_pf_kn": p.f_pf * 1e-3, "f_pe_kn": p.f_pe * 1e-3})),
        "notes": lc.notes,
    })
}

/// The `stored_solid` object: the solid, the wall type and where each `[bulk]` value came from
/// (`null` for a scene that names none).
pub fn stored_solid_json(scene: &Scene) -> Value {
    let Some(solid) = scene.bulk.solid.as_deref() else { return Value::Null };
    json!({
        "solid": solid,
        "wall_type": scene.bulk.wall_type.unwrap_or(DEFAULT_WALL_TYPE).name(),
        "sources": bulk_sources(scene),
    })
}

/// The text table's lines of the load cases and of the stored solid's sources (nothing for a
/// scene that names no stored solid).
pub fn write_load_cases(o: &mut String, scene: &Scene) {
    use std::fmt::Write;
    let z_bottom = scene.geometry.transition_z();
    let Some(lc) = load_cases(scene, &[z_bottom]) else { return };
    let _ = writeln!(
        o,
        "\nstored solid: {} on a {} wall (EN 1991-4 Table E.1); its [bulk] values:",
        lc.solid.name,
        lc.wall_type.name()
    );
    for s in bulk_sources(scene) {
        let from = match &s.origin {
            BulkOrigin::File => "the scene file".to_string(),
            BulkOrigin::Table { what } => format!("Table E.1: {what}"),
            BulkOrigin::Rule { what } => (*what).to_string(),
        };
        let _ = writeln!(o, "  {:<24} {:>12.6}  {from}", s.field, s.value);
    }
    write_cases(o, &lc);
}

fn write_cases(o: &mut String, lc: &LoadCases) {
    use std::fmt::Write;
    let _ = writeln!(
        o,
        "EN 1991-4 load cases (characteristic values, γ_u = {:.2} kN/m³; {:.1} t stored: action assessment class {}; {}, C_h = {:.3}, C_w = {:.3}):",
        lc.gamma_upper_n_m3 * 1e-3,
        lc.stored_mass_t,
        lc.class.number(),
        lc.slenderness.name(),
        lc.factors.c_h,
        lc.factors.c_w
    );
    let _ = writeln!(
        o,
        "  {:<22} {:>6} {:>6} {:>6}  at the bottom of the vertical wall [kPa]: {:>8} {:>8} {:>8} {:>8} {:>8}",
        "case", "K", "μ", "φ_i", "p_hf", "p_wf", "p_vf", "p_he", "p_we"
    );
    for c in &lc.wall {
        let b = &c.at_bottom;
        let _ = writeln!(
            o,
            "  {:<22} {:>6.3} {:>6.3} {:>6.2}  {:>42} {:>8.3} {:>8.3} {:>8.3} {:>8.3} {:>8.3}",
            c.spec.name,
            c.values.k,
            c.values.mu,
            c.values.phi_deg,
            "",
            b.p_hf * KPA,
            b.p_wf * KPA,
            b.p_vf * KPA,
            b.p_he * KPA,
            b.p_we * KPA
        );
    }
    for c in &lc.hopper {
        let _ = writeln!(
            o,
            "  {:<22} {:>6.3} {:>6.3} {:>6.2}  {}, F = {:.3}, p_vft = {:.3} kPa, p_n at the transition = {:.3} kPa",
            c.spec.name,
            c.values.k,
            c.values.mu,
            c.values.phi_deg,
            c.class.name(),
            c.f,
            c.p_vft * KPA,
            c.f * c.p_vft * KPA
        );
    }
    if let Some(p) = &lc.patch {
        let _ = writeln!(
            o,
            "  patch loads: C_pf = {:.3}, C_pe = {:.3}, p_pf = {:.3} kPa, p_pe = {:.3} kPa over s = {:.3} m",
            p.c_pf,
            p.c_pe,
            p.p_pf * KPA,
            p.p_pe * KPA,
            p.zone_height
        );
    }
    for n in &lc.notes {
        let _ = writeln!(o, "  note: {n}");
    }
}
