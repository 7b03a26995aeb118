//! The two charts: wall normal pressure against height (analytic curves and the live simulated
//! profiles), and mass discharged against time with the Beverloo line.

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::style::{Color, Style};
use ratatui::symbols::Marker;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Axis, Block, Chart, Dataset, GraphType};
use siloscope_solvers::engine::Update;
use siloscope_solvers::snapshot::{Rung, Stage, WallProfile};

use crate::model::Model;

use super::theme::{
    BEVERLOO, DEM, DEM_FILL, EN_DISCHARGE, EN_ENVELOPE, EN_FILL, FEM, FEM_FILL, JANSSEN, KINEMATIC,
    REFERENCE, REFERENCE_FILL, SIM_AVG, SIM_FILL, SIM_NOW,
};

/// A run's mass-out curve: its legend name, its (t s, m kg) points, its colour.
type MassOut = (&'static str, Vec<(f64, f64)>, Color);

/// A named, coloured curve of (x, y) points.
type Curve<'a> = (&'static str, &'a [(f64, f64)], Color);

/// Three axis labels from 0 to `max` with `decimals` decimals.
fn labels(max: f64, decimals: usize) -> Vec<Line<'static>> {
    [0.0, 0.5 * max, max].iter().map(|v| Line::from(format!("{v:.decimals$}"))).collect()
}

/// Decimals that show a value of this size with about three significant digits.
fn decimals_for(max: f64) -> usize {
    match max {
        m if m >= 100.0 => 0,
        m if m >= 10.0 => 1,
        m if m >= 1.0 => 2,
        _ => 3,
    }
}

fn profile_kpa(p: &WallProfile) -> Vec<(f64, f64)> {
    p.samples.iter().filter(|s| s.p_normal_pa.is_finite()).map(|s| (s.p_normal_pa * 1e-3, s.z_m)).collect()
}

fn legend(items: &[(&'static str, Color)]) -> Line<'static> {
    let mut spans = vec![Span::raw(" ")];
    for (name, c) in items {
        spans.push(Span::styled("━", Style::new().fg(*c)));
        spans.push(Span::raw(format!("{name} ")));
    }
    Line::from(spans)
}

/// A run's wall pressure curves, kPa against m: now, its discharge average and, once it
/// discharges, its profile at the end of storage.
struct SimCurves {
    now: Vec<(f64, f64)>,
    avg: Vec<(f64, f64)>,
    kept: Vec<(f64, f64)>,
    discharging: bool,
}

impl SimCurves {
    fn of(u: Option<&Update>) -> SimCurves {
        let sim = u.filter(|u| u.rung != Rung::Analytic).map(|u| &u.snapshot);
        let discharging = sim.is_some_and(|s| matches!(s.stage, Stage::Discharge | Stage::Done));
        SimCurves {
            now: sim.map(|s| profile_kpa(&s.wall_now)).unwrap_or_default(),
            avg: sim.and_then(|s| s.wall_discharge_avg.as_ref()).map(profile_kpa).unwrap_or_default(),
            kept: sim
                .filter(|_| discharging)
                .and_then(|s| s.wall_filling.as_ref())
                .map(profile_kpa)
                .unwrap_or_default(),
            discharging,
        }
    }
}

/// A rung's legend names and colours side by side: (now, average, filling).
fn side_names(rung: Rung) -> ([&'static str; 3], Color, Color) {
    match rung {
        Rung::Dem => (["dem now", "dem avg", "dem fill"], DEM, DEM_FILL),
        _ => (["fem now", "fem avg", "fem fill"], FEM, FEM_FILL),
    }
}

/// Wall normal pressure (kPa) against height (m): the theory, the run shown and, side by side,
/// the other rung's run; each run's filling profile and discharge average once it discharges,
/// its profile now before.
pub fn draw_pressure(frame: &mut Frame, area: Rect, model: &Model) {
    let c = &model.curves;
    let main = SimCurves::of(model.current_update());
    let sides: Vec<(Rung, SimCurves)> = match model.sides() {
        Some(sides) => sides.into_iter().map(|(r, u)| (r, SimCurves::of(u))).collect(),
        None => Vec::new(),
    };
    let p_max = std::iter::once(&main)
        .chain(sides.iter().map(|(_, s)| s))
        .flat_map(|s| [&s.now, &s.avg, &s.kept])
        .flat_map(|v| v.iter().map(|p| p.0))
        .filter(|p| p.is_finite())
        .fold(c.p_max_kpa, f64::max)
        .max(1e-3)
        * 1.05;
    let z_max = model.scene.geometry.top_z();
    let (ref_fill, ref_avg) = model
        .reference
        .as_ref()
        .map(|r| (profile_kpa(&r.filling), profile_kpa(&r.discharge)))
        .unwrap_or_default();
    let liggghts = model.reference.as_ref().is_some_and(|r| r.solver == "liggghts");
    let ref_names = if liggghts { ("LIGGGHTS fill", "LIGGGHTS avg") } else { ("ref fill", "ref avg") };
    let p_max = [&ref_fill, &ref_avg]
        .iter()
        .flat_map(|v| v.iter().map(|p| p.0))
        .filter(|p| p.is_finite())
        .fold(p_max, f64::max);
    let mut all: Vec<Curve> = vec![
        ("Janssen", &c.janssen, JANSSEN),
        ("EN fill", &c.en_fill, EN_FILL),
        ("EN disch", &c.en_discharge, EN_DISCHARGE),
        ("EN char.", &c.en_envelope, EN_ENVELOPE),
        ("kinematic", &c.kinematic, KINEMATIC),
    ];
    if sides.is_empty() {
        all.extend([
            ("sim fill", &main.kept[..], SIM_FILL),
            ("sim avg", &main.avg[..], SIM_AVG),
            ("sim now", &main.now[..], SIM_NOW),
        ]);
    }
    for (rung, s) in &sides {
        let ([now, avg, fill], colour, fill_colour) = side_names(*rung);
        if s.discharging {
            all.push((fill, &s.kept[..], fill_colour));
            all.push(if s.avg.is_empty() { (now, &s.now[..], colour) } else { (avg, &s.avg[..], colour) });
        } else {
            all.push((now, &s.now[..], colour));
        }
    }
    all.extend([(ref_names.0, &ref_fill[..], REFERENCE_FILL), (ref_names.1, &ref_avg[..], REFERENCE)]);
    let datasets: Vec<Dataset> = all
        .iter()
        .filter(|(_, d, _)| !d.is_empty())
        .map(|(n, d, col)| {
            Dataset::default()
                .name(*n)
                .marker(Marker::Braille)
                .graph_type(GraphType::Line)
                .style(Style::new().fg(*col))
                .data(d)
        })
        .collect();
    let shown: Vec<(&'static str, Color)> =
        all.iter().filter(|(_, d, _)| !d.is_empty()).map(|(n, _, col)| (*n, *col)).collect();
    let pattern = c.flow_pattern.name();
    let room = area.width.saturating_sub(4) as usize;
    let title = match c.effective_transition_z {
        Some(z) => [
            format!(" wall normal pressure · {pattern} flow · eff. transition {z:.2} m "),
            format!(" wall pressure · {pattern} flow · eff. transition {z:.2} m "),
            format!(" wall pressure · eff. transition {z:.2} m "),
        ]
        .into_iter()
        .find(|t| t.chars().count() <= room)
        .unwrap_or_else(|| " wall pressure ".into()),
        None => format!(" wall normal pressure · {pattern} flow "),
    };
    let block = Block::bordered().title(title).title_bottom(legend(&shown));
    let chart = Chart::new(datasets)
        .block(block)
        .legend_position(None)
        .x_axis(axis("kPa", p_max))
        .y_axis(axis("z m", z_max));
    frame.render_widget(chart, area);
}

/// Mass discharged (kg) against time (s), with the Beverloo line: the run shown or, side by side,
/// both runs.
pub fn draw_discharge(frame: &mut Frame, area: Rect, model: &Model) {
    let c = &model.curves;
    let series_of = |u: Option<&Update>| -> Vec<(f64, f64)> {
        u.filter(|u| u.rung != Rung::Analytic)
            .map(|u| u.snapshot.discharge_series.clone())
            .unwrap_or_default()
    };
    let runs: Vec<MassOut> = match model.sides() {
        Some(sides) => sides
            .into_iter()
            .map(|(r, u)| {
                let (names, colour, _) = side_names(r);
                (names[0].split(' ').next().unwrap_or("sim"), series_of(u), colour)
            })
            .collect(),
        None => vec![("sim", series_of(model.current_update()), SIM_NOW)],
    };
    let reference = model.reference.as_ref().map(|r| r.mass_out.clone()).unwrap_or_default();
    let t_max = runs.iter().filter_map(|r| r.1.last()).map(|p| p.0).fold(c.t_empty_s, f64::max).max(1e-3);
    let m_max =
        runs.iter().flat_map(|r| r.1.iter().map(|p| p.1)).fold(c.mass_total_kg, f64::max).max(1e-6) * 1.05;
    let beverloo = [(0.0, 0.0), (c.t_empty_s, c.mass_total_kg)];
    let mut datasets = vec![
        Dataset::default()
            .name("Beverloo")
            .marker(Marker::Braille)
            .graph_type(GraphType::Line)
            .style(Style::new().fg(BEVERLOO))
            .data(&beverloo),
    ];
    let mut shown = vec![("Beverloo", BEVERLOO)];
    for (name, series, colour) in runs.iter().filter(|r| !r.1.is_empty()) {
        datasets.push(
            Dataset::default()
                .name(*name)
                .marker(Marker::Braille)
                .graph_type(GraphType::Line)
                .style(Style::new().fg(*colour))
                .data(series),
        );
        shown.push((*name, *colour));
    }
    if let Some(r) = model.reference.as_ref().filter(|_| !reference.is_empty()) {
        let name = if r.solver == "liggghts" { "LIGGGHTS" } else { "ref" };
        datasets.push(
            Dataset::default()
                .name(name)
                .marker(Marker::Braille)
                .graph_type(GraphType::Line)
                .style(Style::new().fg(REFERENCE))
                .data(&reference),
        );
        shown.push((name, REFERENCE));
    }
    let title = format!(" mass out · Beverloo {:.3} kg/s ", c.beverloo_kg_s);
    let block = Block::bordered().title(title).title_bottom(legend(&shown));
    let chart = Chart::new(datasets)
        .block(block)
        .legend_position(None)
        .x_axis(axis("t s", t_max))
        .y_axis(axis("kg", m_max));
    frame.render_widget(chart, area);
}

/// A chart axis from 0 to `max` with a unit title and evenly spaced labels.
fn axis(title: &'static str, max: f64) -> Axis<'static> {
    Axis::default()
        .title(title)
        .bounds([0.0, max])
        .labels(labels(max, decimals_for(max)))
        .style(Style::new().dark_gray())
}
