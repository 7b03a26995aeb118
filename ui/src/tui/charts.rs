//! The two charts: wall normal pressure against height (analytic curves and the live simulated
//! profiles), and mass discharged against time with the Beverloo line.

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::style::{Color, Style};
use ratatui::symbols::Marker;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Axis, Block, Chart, Dataset, GraphType};
use siloscope_solvers::snapshot::{Rung, Stage, WallProfile};

use super::app::App;

use super::theme::{
    BEVERLOO, EN_DISCHARGE, EN_FILL, JANSSEN, KINEMATIC, REFERENCE, REFERENCE_FILL, SIM_AVG, SIM_FILL,
    SIM_NOW,
};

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

/// Wall normal pressure (kPa) against height (m).
pub fn draw_pressure(frame: &mut Frame, area: Rect, app: &App) {
    let c = &app.curves;
    let sim = app.current_update().filter(|u| u.rung != Rung::Analytic).map(|u| &u.snapshot);
    let now = sim.map(|s| profile_kpa(&s.wall_now)).unwrap_or_default();
    let avg = sim.and_then(|s| s.wall_discharge_avg.as_ref()).map(profile_kpa).unwrap_or_default();
    let discharging = sim.is_some_and(|s| matches!(s.stage, Stage::Discharge | Stage::Done));
    let kept = sim
        .filter(|_| discharging)
        .and_then(|s| s.wall_filling.as_ref())
        .map(profile_kpa)
        .unwrap_or_default();
    let p_max = [&now, &avg, &kept]
        .iter()
        .flat_map(|v| v.iter().map(|p| p.0))
        .filter(|p| p.is_finite())
        .fold(c.p_max_kpa, f64::max)
        .max(1e-3)
        * 1.05;
    let z_max = app.scene.geometry.top_z();
    let (ref_fill, ref_avg) = app
        .reference
        .as_ref()
        .map(|r| (profile_kpa(&r.filling), profile_kpa(&r.discharge)))
        .unwrap_or_default();
    let liggghts = app.reference.as_ref().is_some_and(|r| r.solver == "liggghts");
    let ref_names = if liggghts { ("LIGGGHTS fill", "LIGGGHTS avg") } else { ("ref fill", "ref avg") };
    let p_max = [&ref_fill, &ref_avg]
        .iter()
        .flat_map(|v| v.iter().map(|p| p.0))
        .filter(|p| p.is_finite())
        .fold(p_max, f64::max);
    let all: [Curve; 9] = [
        ("Janssen", &c.janssen, JANSSEN),
        ("EN fill", &c.en_fill, EN_FILL),
        ("EN disch", &c.en_discharge, EN_DISCHARGE),
        ("kinematic", &c.kinematic, KINEMATIC),
        ("sim fill", &kept, SIM_FILL),
        ("sim avg", &avg, SIM_AVG),
        ("sim now", &now, SIM_NOW),
        (ref_names.0, &ref_fill, REFERENCE_FILL),
        (ref_names.1, &ref_avg, REFERENCE),
    ];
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

/// Mass discharged (kg) against time (s), with the Beverloo line.
pub fn draw_discharge(frame: &mut Frame, area: Rect, app: &App) {
    let c = &app.curves;
    let series: Vec<(f64, f64)> = app
        .current_update()
        .filter(|u| u.rung != Rung::Analytic)
        .map(|u| u.snapshot.discharge_series.clone())
        .unwrap_or_default();
    let reference = app.reference.as_ref().map(|r| r.mass_out.clone()).unwrap_or_default();
    let t_max = series.last().map_or(0.0, |p| p.0).max(c.t_empty_s).max(1e-3);
    let m_max = series.iter().map(|p| p.1).fold(c.mass_total_kg, f64::max).max(1e-6) * 1.05;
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
    if !series.is_empty() {
        datasets.push(
            Dataset::default()
                .name("sim")
                .marker(Marker::Braille)
                .graph_type(GraphType::Line)
                .style(Style::new().fg(SIM_NOW))
                .data(&series),
        );
        shown.push(("sim", SIM_NOW));
    }
    if let Some(r) = app.reference.as_ref().filter(|_| !reference.is_empty()) {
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
