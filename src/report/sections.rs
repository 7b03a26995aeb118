//! The report's HTML: one `<section>` per part (`id` scene, load-cases, theory, run, bench,
//! sweep), tables whose numeric cells carry their source value in `data-value`, and inline SVG
//! plots.

use std::fmt::Write;

use plotters::style::RGBColor;
use siloscope_solvers::analytic::AnalyticModel;
use siloscope_solvers::analytic::load_cases::load_cases;
use siloscope_solvers::scene::stored_solids::{BulkOrigin, bulk_sources};
use siloscope_solvers::scene::{Bottom, Scene};
use siloscope_solvers::snapshot::WallProfile;

use super::svg::{Series, plot};
use super::{ReportInput, RunInput, SweepInput};

/// Escapes text for HTML.
fn esc(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// A numeric cell: the number rounded to `decimals`, and in `data-value` as it was read (as its
/// source writes it; `null` where there is none).
fn num(value: f64, decimals: usize) -> String {
    if value.is_finite() {
        format!("<td class=\"n\" data-value=\"{value}\">{value:.decimals$}</td>")
    } else {
        "<td class=\"n\" data-value=\"null\">—</td>".into()
    }
}

/// A text cell.
fn txt(s: &str) -> String {
    format!("<td>{}</td>", esc(s))
}

fn table(out: &mut String, id: &str, head: &[&str], rows: &[Vec<String>]) {
    let _ = write!(out, "<table id=\"{id}\"><thead><tr>");
    for h in head {
        let _ = write!(out, "<th>{}</th>", esc(h));
    }
    let _ = write!(out, "</tr></thead><tbody>");
    for r in rows {
        let _ = write!(out, "<tr>{}</tr>", r.join(""));
    }
    let _ = writeln!(out, "</tbody></table>");
}

const STYLE: &str = "body{font-family:sans-serif;max-width:1000px;margin:2em auto;color:#222;line-height:1.4}\
h1{font-size:1.6em}h2{border-bottom:1px solid #aaa;margin-top:2em}table{border-collapse:collapse;margin:1em 0}\
td,th{border:1px solid #ccc;padding:2px 8px}td.n{text-align:right;font-variant-numeric:tabular-nums}\
th{background:#eee}.note{color:#555;font-size:.9em}.warn{color:#a40}svg{max-width:100%;height:auto}";

/// The whole report.
pub fn html(input: &ReportInput) -> String {
    let s = &input.scene;
    let mut o = String::new();
    let _ = writeln!(
        o,
        "<!DOCTYPE html><html lang=\"en\"><head><meta charset=\"utf-8\"><title>siloscope report: {}</title>\
         <style>{STYLE}</style></head><body>",
        esc(&s.name)
    );
    let _ = writeln!(o, "<h1>siloscope report: {}</h1><p>{}</p>", esc(&s.name), esc(&s.description));
    if !s.source.is_empty() {
        let _ = writeln!(o, "<p class=\"note\">source: {}</p>", esc(&s.source));
    }
    let _ = writeln!(
        o,
        "<p class=\"note\">siloscope {}; heights in m above the outlet plane, pressures in kPa.</p>",
        env!("CARGO_PKG_VERSION")
    );
    // the mean-value theory, once: its figures, the load cases' plot and the run's plot use it
    let (model, curves) = theory_curves(s);
    scene_section(&mut o, s);
    theory_section(&mut o, &model);
    load_case_section(&mut o, s, &model, &curves);
    if let Some(r) = &input.run {
        run_section(&mut o, r, &model, &curves);
    }
    if let Some(b) = &input.bench {
        bench_section(&mut o, b);
    }
    if let Some(w) = &input.sweep {
        sweep_section(&mut o, w);
    }
    let _ = writeln!(o, "</body></html>");
    o
}

fn scene_section(o: &mut String, s: &Scene) {
    let g = &s.geometry;
    let _ = writeln!(o, "<section id=\"scene\"><h2>The silo</h2>");
    let bottom = match g.bottom {
        Bottom::Flat { .. } => "flat floor".to_string(),
        Bottom::Hopper { half_angle_deg, .. } => {
            format!("conical hopper, half-angle {half_angle_deg}° from the vertical")
        }
    };
    let mut rows = vec![
        vec![txt("diameter [m]"), num(g.diameter(), 3)],
        vec![txt("vertical wall [m]"), num(g.cylinder_height_m, 3)],
        vec![txt("fill above the transition [m]"), num(g.fill_height(), 3)],
        vec![txt("bottom"), txt(&bottom)],
        vec![txt("outlet diameter [m]"), num(g.outlet_diameter(), 3)],
        vec![txt("transition [m]"), num(g.transition_z(), 3)],
    ];
    if let Some(i) = &g.insert {
        rows.push(vec![txt("insert: widest section's diameter [m]"), num(i.diameter_m, 3)]);
        rows.push(vec![txt("insert: its height [m]"), num(i.height_m, 3)]);
    }
    table(o, "geometry", &["", "value"], &rows);
    let b = &s.bulk;
    let sources = bulk_sources(s);
    let from = |field: &str| match sources.iter().find(|x| x.field == field).map(|x| &x.origin) {
        Some(BulkOrigin::Table { what }) => format!("EN 1991-4 Table E.1: {what}"),
        Some(BulkOrigin::Rule { what }) => (*what).to_string(),
        Some(BulkOrigin::File) => "the scene file".into(),
        None => "the scene file".into(),
    };
    let rows: Vec<Vec<String>> = [
        ("unit weight γ [kN/m³]", "unit_weight_n_m3", 1e-3 * b.unit_weight(), 2),
        ("angle of internal friction φ_i [°]", "friction_angle_deg", b.friction_angle_deg, 1),
        ("lateral pressure ratio K", "lateral_pressure_ratio", b.k_filling(), 3),
        ("wall friction, filling μ", "wall_friction_filling", b.wall_friction_filling, 3),
        ("wall friction, discharge μ", "wall_friction_discharge", b.wall_friction_discharge, 3),
        ("Young's modulus E [MPa]", "youngs_modulus_pa", 1e-6 * b.youngs_modulus_pa, 2),
        ("Poisson's ratio ν", "poisson_ratio", b.poisson_ratio, 3),
        ("grain diameter [mm]", "grain_diameter_m", 1e3 * b.grain_diameter_m, 2),
    ]
    .iter()
    .map(|(label, field, v, d)| vec![txt(label), num(*v, *d), txt(&from(field))])
    .collect();
    let _ = writeln!(
        o,
        "<h3>The bulk solid{}</h3>",
        b.solid.as_deref().map(|x| format!(": {}", esc(x))).unwrap_or_default()
    );
    table(o, "bulk", &["", "value", "from"], &rows);
    let _ = writeln!(o, "</section>");
}

/// A profile as (p kPa, z m) points.
fn kpa_points(p: &WallProfile) -> Vec<(f64, f64)> {
    p.samples.iter().map(|s| (1e-3 * s.p_normal_pa, s.z_m)).collect()
}

const BLUE: RGBColor = RGBColor(40, 90, 200);
const CYAN: RGBColor = RGBColor(0, 150, 170);
const RED: RGBColor = RGBColor(200, 40, 40);
const DARK_RED: RGBColor = RGBColor(120, 20, 20);
const GREY: RGBColor = RGBColor(120, 120, 120);
const GREEN: RGBColor = RGBColor(30, 150, 60);
const ORANGE: RGBColor = RGBColor(220, 140, 0);

/// The mean-value theory: Janssen and EN 1991-4 at the scene's mean values, and the figures the
/// simulated rungs are compared with.
fn theory_curves(s: &Scene) -> (AnalyticModel, Vec<Series>) {
    let m = AnalyticModel::new(s);
    let pts: Vec<_> = m.grid_heights(61).into_iter().map(|z| m.at(z)).collect();
    let series = vec![
        Series {
            name: "Janssen (mean K, μ)".into(),
            colour: BLUE,
            points: false,
            data: pts.iter().filter_map(|p| p.janssen.map(|j| (1e-3 * j.p_hf, p.z))).collect(),
        },
        Series {
            name: "EN 1991-4 filling (mean)".into(),
            colour: CYAN,
            points: false,
            data: pts.iter().map(|p| (1e-3 * p.en_fill, p.z)).collect(),
        },
        Series {
            name: "EN 1991-4 discharge (mean)".into(),
            colour: RED,
            points: false,
            data: pts.iter().map(|p| (1e-3 * p.en_discharge, p.z)).collect(),
        },
    ];
    (m, series)
}

fn theory_section(o: &mut String, m: &AnalyticModel) {
    let _ = writeln!(o, "<section id=\"theory\"><h2>The theory at mean values</h2>");
    let rows = vec![
        vec![txt("slenderness h_c/d_c"), num(m.hc_over_dc, 2), txt(m.slenderness.name())],
        vec![txt("discharge factor C_h"), num(m.factors.c_h, 3), txt("EN 1991-4 §5.2.2")],
        vec![txt("Janssen z_o [m]"), num(m.z_o, 3), txt("EN 1991-4 (5.5)")],
        vec![txt("flow pattern"), txt(m.flow_pattern.name()), txt("Jenike's boundary")],
        vec![
            txt("Beverloo discharge rate [kg/s]"),
            num(m.beverloo_kg_s, 3),
            txt("Beverloo et al. 1961, C 0.58, k 1.5"),
        ],
    ];
    table(o, "theory-figures", &["", "value", ""], &rows);
    let _ = writeln!(o, "</section>");
}

fn load_case_section(o: &mut String, s: &Scene, m: &AnalyticModel, theory: &[Series]) {
    let _ = writeln!(o, "<section id=\"load-cases\"><h2>EN 1991-4 load cases</h2>");
    let mut series = theory.to_vec();
    let grid = m.grid_heights(61);
    let Some(lc) = load_cases(s, &grid) else {
        let _ = writeln!(
            o,
            "<p>The scene names no stored solid of EN 1991-4 Annex E, Table E.1 (<code>bulk.solid</code>): its \
             characteristic values, and so its load cases, are not defined. The mean-value curves follow.</p>"
        );
        if let Some(svg) = plot("wall normal pressure", "p [kPa]", "z [m]", &series) {
            o.push_str(&svg);
        }
        let _ = writeln!(o, "</section>");
        return;
    };
    let _ = writeln!(
        o,
        "<p>{} on a {} wall, γ_u = {:.2} kN/m³; {:.1} t stored: action assessment class {}; {}, C_h = {:.3}, C_w = {:.3} \
         (EN 1991-4:2006, Table 3.1 with Annex E, Table E.1).</p>",
        esc(&lc.solid.name),
        lc.wall_type.name(),
        1e-3 * lc.gamma_upper_n_m3,
        lc.stored_mass_t,
        lc.class.number(),
        lc.slenderness.name(),
        lc.factors.c_h,
        lc.factors.c_w
    );
    let rows: Vec<Vec<String>> = lc
        .wall
        .iter()
        .map(|c| {
            let b = &c.at_bottom;
            vec![
                txt(c.spec.name),
                num(c.values.k, 3),
                num(c.values.mu, 3),
                num(c.values.phi_deg, 2),
                num(1e-3 * b.p_hf, 3),
                num(1e-3 * b.p_wf, 3),
                num(1e-3 * b.p_vf, 3),
                num(1e-3 * b.p_he, 3),
                num(1e-3 * b.p_we, 3),
            ]
        })
        .collect();
    let _ = writeln!(o, "<h3>Vertical wall, at its bottom</h3>");
    table(o, "wall-cases", &["case", "K", "μ", "φ_i [°]", "p_hf", "p_wf", "p_vf", "p_he", "p_we"], &rows);
    if !lc.hopper.is_empty() {
        let rows: Vec<Vec<String>> = lc
            .hopper
            .iter()
            .map(|c| {
                vec![
                    txt(c.spec.name),
                    num(c.values.k, 3),
                    num(c.values.mu, 3),
                    num(c.values.phi_deg, 2),
                    txt(c.class.name()),
                    num(c.f, 4),
                    num(1e-3 * c.p_vft, 3),
                    num(1e-3 * c.max_p_n, 3),
                ]
            })
            .collect();
        let _ = writeln!(o, "<h3>Hopper</h3>");
        table(o, "hopper-cases", &["case", "K", "μ", "φ_i [°]", "class", "F", "p_vft", "max p_n"], &rows);
    }
    if let Some(p) = &lc.patch {
        let rows = vec![vec![
            num(p.c_pf, 4),
            num(p.c_pe, 4),
            num(1e-3 * p.p_pf, 3),
            num(1e-3 * p.p_pe, 3),
            num(p.zone_height, 3),
        ]];
        let _ = writeln!(o, "<h3>Patch loads</h3>");
        table(o, "patch", &["C_pf", "C_pe", "p_pf", "p_pe", "zone height s [m]"], &rows);
    }
    for n in &lc.notes {
        let _ = writeln!(o, "<p class=\"note\">{}</p>", esc(n));
    }
    series.push(Series {
        name: "EN 1991-4 characteristic envelope".into(),
        colour: DARK_RED,
        points: false,
        data: lc.normal_pressure_envelope().into_iter().map(|(z, p)| (1e-3 * p, z)).collect(),
    });
    if let Some(svg) = plot(
        "wall normal pressure: the load cases' envelope and the mean values",
        "p [kPa]",
        "z [m]",
        &series,
    ) {
        o.push_str(&svg);
    }
    let _ = writeln!(o, "</section>");
}

fn run_section(o: &mut String, r: &RunInput, m: &AnalyticModel, theory: &[Series]) {
    let c = &r.curves;
    let f = &c.figures;
    let sum = &r.summary;
    let _ = writeln!(
        o,
        "<section id=\"run\"><h2>The {} run</h2><p class=\"note\">{}</p>",
        esc(&c.solver.to_uppercase()),
        esc(&r.dir.display().to_string())
    );
    let mut series = theory.to_vec();
    series.push(Series {
        name: format!("{} filling", c.solver),
        colour: GREY,
        points: true,
        data: kpa_points(&c.filling),
    });
    series.push(Series {
        name: format!("{} discharge (average)", c.solver),
        colour: GREEN,
        points: true,
        data: kpa_points(&c.discharge),
    });
    if !c.steady.samples.is_empty() {
        series.push(Series {
            name: format!("{} discharge (steady)", c.solver),
            colour: ORANGE,
            points: true,
            data: kpa_points(&c.steady),
        });
    }
    if let Some(svg) = plot("wall normal pressure: the run against the theory", "p [kPa]", "z [m]", &series) {
        o.push_str(&svg);
    }
    let rows: Vec<Vec<String>> = f
        .levels
        .iter()
        .map(|l| {
            let theory = m.at(l.z_m);
            vec![
                txt(&l.name),
                num(l.z_m, 3),
                num(l.p_fill_kpa.unwrap_or(f64::NAN), 3),
                num(1e-3 * theory.en_fill, 3),
                num(l.p_discharge_mean_kpa.unwrap_or(f64::NAN), 3),
                num(1e-3 * theory.en_discharge, 3),
            ]
        })
        .collect();
    let _ = writeln!(o, "<h3>At the measurement levels [kPa]</h3>");
    table(
        o,
        "run-levels",
        &["level", "z [m]", "filling", "EN filling", "discharge mean", "EN discharge"],
        &rows,
    );
    let val = |k: &str| sum[k].as_f64().unwrap_or(f64::NAN);
    let mut rows = vec![
        vec![
            txt("discharge rate [kg/s]"),
            num(val("discharge_rate_kg_s"), 4),
            txt(sum["discharge_rate_basis"].as_str().unwrap_or("")),
        ],
        vec![txt("Beverloo [kg/s]"), num(m.beverloo_kg_s, 4), txt("the theory")],
        vec![txt("discharged fraction"), num(val("discharged_fraction"), 4), txt("")],
        vec![
            txt("flow pattern"),
            txt(sum["flow_pattern"].as_str().unwrap_or("—")),
            txt("where the flow channel meets the wall"),
        ],
        vec![
            txt("flow channel meets the wall [m]"),
            num(f.flow_channel.map_or(f64::NAN, |c| c.median_m), 3),
            txt("steady median"),
        ],
        vec![txt("stagnant volume [m³]"), num(val("stagnant_volume_m3"), 4), txt("")],
        vec![txt("simulated time [s]"), num(val("simulated_time_s"), 3), txt("")],
        vec![txt("wall-clock cost [s]"), num(val("wall_time_s"), 2), txt("the run's own")],
        vec![txt("steps"), num(val("steps"), 0), txt("")],
    ];
    if let Some(load) = f.insert_load_discharge_n {
        rows.push(vec![txt("insert load in discharge [N]"), num(load, 1), txt("mean downward load")]);
    }
    if let Some(load) = f.insert_load_filling_n {
        rows.push(vec![txt("insert load at rest [N]"), num(load, 1), txt("end of storage")]);
    }
    let _ = writeln!(o, "<h3>Flow, cost</h3>");
    table(o, "run-figures", &["", "value", ""], &rows);
    let _ = writeln!(o, "<h3>Warnings</h3>");
    if c.warnings.is_empty() {
        let _ = writeln!(o, "<p id=\"warnings\">none</p>");
    } else {
        let _ = writeln!(o, "<ul id=\"warnings\">");
        for w in &c.warnings {
            let _ = writeln!(o, "<li class=\"warn\">{}</li>", esc(w));
        }
        let _ = writeln!(o, "</ul>");
    }
    let _ = writeln!(o, "</section>");
}

fn bench_section(o: &mut String, rows: &super::BenchRows) {
    let _ =
        writeln!(o, "<section id=\"bench\"><h2>The rung's measured cost and error (siloscope bench)</h2>");
    if rows.is_empty() {
        let _ = writeln!(o, "<p>The bench has no row of this scene and rung.</p></section>");
        return;
    }
    let get = |r: &std::collections::BTreeMap<String, String>, k: &str| r.get(k).cloned().unwrap_or_default();
    let cells: Vec<Vec<String>> = rows
        .iter()
        .map(|r| {
            let n =
                |k: &str, d: usize| get(r, k).parse::<f64>().map_or_else(|_| txt(&get(r, k)), |v| num(v, d));
            vec![
                txt(&get(r, "case")),
                n("wall_time_s", 2),
                n("error", 4),
                txt(&get(r, "reference")),
                txt(&get(r, "note")),
            ]
        })
        .collect();
    table(o, "bench-rows", &["case", "wall time [s]", "error (fraction)", "reference", "note"], &cells);
    let _ = writeln!(o, "</section>");
}

fn sweep_section(o: &mut String, w: &SweepInput) {
    let _ = writeln!(
        o,
        "<section id=\"sweep\"><h2>The sweep</h2><p class=\"note\">{} ({} on {})</p>",
        esc(&w.dir.display().to_string()),
        esc(w.json["solver"].as_str().unwrap_or("")),
        esc(w.json["preset"].as_str().unwrap_or(""))
    );
    let col = |name: &str| w.header.iter().position(|h| h == name);
    // the varied parameters are the columns between `status` and `insert`
    let varied: Vec<usize> = match (col("status"), col("insert")) {
        (Some(a), Some(b)) if b > a + 1 => (a + 1..b).collect(),
        _ => Vec::new(),
    };
    let shown: Vec<&str> = [
        "discharge_rate_kg_s",
        "transition_p_discharge_mean_kpa",
        "fcb_wall_median_m",
        "stagnant_volume_m3",
        "peak_ratio",
    ]
    .into_iter()
    .filter(|c| col(c).is_some())
    .collect();
    let mut head: Vec<&str> = vec!["case", "status"];
    head.extend(varied.iter().map(|&i| w.header[i].as_str()));
    head.extend(shown.iter().copied());
    let cell = |row: &[String], i: usize| {
        let t = row.get(i).map(String::as_str).unwrap_or("");
        t.parse::<f64>().map_or_else(|_| txt(t), |v| num(v, 4))
    };
    let rows: Vec<Vec<String>> = w
        .rows
        .iter()
        .map(|r| {
            let mut cells = vec![cell(r, 0), cell(r, 1)];
            cells.extend(varied.iter().map(|&i| cell(r, i)));
            cells.extend(shown.iter().map(|c| cell(r, col(c).unwrap_or(usize::MAX))));
            cells
        })
        .collect();
    table(o, "sweep-rows", &head, &rows);
    if let Some(&x) = varied.first() {
        for figure in &shown {
            let y = col(figure).unwrap_or(usize::MAX);
            let data: Vec<(f64, f64)> = w
                .rows
                .iter()
                .filter_map(|r| Some((r.get(x)?.parse().ok()?, r.get(y)?.parse().ok()?)))
                .collect();
            let series = [Series { name: figure.to_string(), colour: GREEN, points: true, data }];
            if let Some(svg) = plot(figure, &w.header[x], figure, &series) {
                o.push_str(&svg);
            }
        }
    }
    let _ = writeln!(o, "</section>");
}
