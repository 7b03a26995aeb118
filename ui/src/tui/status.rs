//! The controls row (insert toggle and sliders) and the two-line status bar.

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::style::{Color, Style, Stylize};
use ratatui::text::{Line, Span};
use ratatui::widgets::Paragraph;
use siloscope_solvers::dem::level;
use siloscope_solvers::engine::Update;
use siloscope_solvers::snapshot::{Rung, Snapshot, Stage};

use super::layout::{Areas, SLIDER_LABEL, SLIDER_VALUE, slider_bar};
use super::theme;
use crate::model::Model;
use crate::model::labels::{level_label, rate_label, stiffness_label};
use crate::model::pace::pace_label;

fn slider(frame: &mut Frame, row: Rect, label: &str, value: Option<f64>, range: (f64, f64)) {
    let bar = slider_bar(row);
    let w = bar.width as usize;
    let mut spans =
        vec![Span::styled(format!("{label:<w$}", w = SLIDER_LABEL as usize), Style::new().bold())];
    match value {
        Some(v) if w >= 2 => {
            let f =
                if range.1 > range.0 { ((v - range.0) / (range.1 - range.0)).clamp(0.0, 1.0) } else { 0.0 };
            let knob = (f * (w - 1) as f64).round() as usize;
            spans.push(Span::styled("━".repeat(knob), Style::new().fg(theme::INSERT)));
            spans.push(Span::styled("●", Style::new().fg(theme::KNOB).bold()));
            spans.push(Span::styled("─".repeat(w - 1 - knob), Style::new().dark_gray()));
            spans.push(Span::raw(format!("{:>w$}", format!("{v:.3} m"), w = SLIDER_VALUE as usize)));
        }
        _ => {
            spans.push(Span::styled("─".repeat(w), Style::new().dark_gray()));
            spans.push(Span::styled(
                format!("{:>w$}", "—", w = SLIDER_VALUE as usize),
                Style::new().dark_gray(),
            ));
        }
    }
    frame.render_widget(Paragraph::new(Line::from(spans)), row);
}

/// The controls row.
pub fn draw_controls(frame: &mut Frame, areas: &Areas, model: &Model) {
    let ins = model.scene.geometry.insert.as_ref();
    let toggle = match ins {
        Some(_) => Line::from(vec![" insert ".bold(), "ON ".fg(theme::INSERT).bold()]),
        None => Line::from(vec![" insert ".bold(), "off".dark_gray()]),
    };
    frame.render_widget(Paragraph::new(toggle), areas.insert_toggle);
    slider(frame, areas.height_slider, " height↕", ins.map(|i| i.height_m), model.height_range());
    slider(frame, areas.diameter_slider, " diam ↔", ins.map(|i| i.diameter_m), model.diameter_range());
    frame.render_widget(
        Paragraph::new(Line::from(vec![" ".into(), "?".bold().fg(theme::KEY), " help ".into()])),
        areas.hint,
    );
}

fn field(text: String) -> Span<'static> {
    Span::raw(text)
}

/// What a run is doing, in a word or two: "starting", "not running", its stage (paused).
fn stage_text(upd: Option<&Update>, paused: bool) -> String {
    match upd {
        Some(u) if u.starting => "starting".to_string(),
        Some(u) if u.error.is_some() => "not running".to_string(),
        Some(u) if paused && u.snapshot.stage != Stage::Done => {
            format!("{} (paused)", u.snapshot.stage.name())
        }
        Some(u) => u.snapshot.stage.name().to_string(),
        None => "starting".to_string(),
    }
}

/// The first line side by side: the scene, then each run's rung, stage, time, mass out and pace,
/// the left half's first.
fn compare_line(model: &Model, sides: &[(Rung, Option<&Update>); 2]) -> Vec<Span<'static>> {
    let mut line = vec![Span::styled(
        format!(" {} ", model.scene.name),
        Style::new().bold().fg(theme::BADGE_TEXT).bg(theme::SCENE_BADGE),
    )];
    for (i, (rung, upd)) in sides.iter().enumerate() {
        let colour = if *rung == Rung::Dem { theme::DEM } else { theme::FEM };
        line.push(Span::raw(if i == 0 { " " } else { " │ " }));
        line.push(Span::styled(
            format!(" {} ", rung.name()),
            Style::new().bold().fg(theme::BADGE_TEXT).bg(colour),
        ));
        line.push(Span::raw(" "));
        line.push(Span::styled(stage_text(*upd, model.paused), Style::new().bold()));
        if let Some(s) = upd.filter(|u| !u.starting && u.error.is_none()).map(|u| &u.snapshot) {
            line.push(field(format!(" t {:.3} s · {:.1} % out", s.time_s, 100.0 * s.discharged_fraction)));
            let pace = if *rung == model.rung {
                model.pace.ratio()
            } else {
                model.companion.as_ref().and_then(|c| c.pace.ratio())
            };
            if let Some(r) = pace {
                line.push(field(format!(" · {}", pace_label(r))));
            }
        }
    }
    line
}

/// The status bar: figures on the first line, warnings on the second; side by side, both runs'
/// figures and both runs' warnings.
pub fn draw_status(frame: &mut Frame, area: Rect, model: &Model) {
    let upd = model.current_update();
    let snap = upd.map(|u| &u.snapshot);
    let sep = || Span::styled(" │ ", Style::new().dark_gray());
    let stage = stage_text(upd, model.paused);
    let simulated = model.rung != Rung::Analytic && snap.is_some();
    let mut first = vec![
        Span::styled(
            format!(" {} ", model.scene.name),
            Style::new().bold().fg(theme::BADGE_TEXT).bg(theme::SCENE_BADGE),
        ),
        Span::styled(
            format!(" {} ", model.rung.name()),
            Style::new().bold().fg(theme::BADGE_TEXT).bg(theme::RUNG_BADGE),
        ),
        Span::raw(" "),
        Span::styled(stage, Style::new().bold()),
    ];
    let s = snap.filter(|_| simulated && upd.is_some_and(|u| u.error.is_none()));
    first.push(sep());
    first.push(field(match s {
        Some(s) => format!("t {:.3} s", s.time_s),
        None => "t —".into(),
    }));
    first.push(sep());
    first.push(field(match s {
        Some(s) => format!("{:.1} % out", 100.0 * s.discharged_fraction),
        None => "— % out".into(),
    }));
    first.push(sep());
    first.push(field(match s {
        Some(s) => format!("{:.0} steps/s", s.steps_per_s),
        None => "— steps/s".into(),
    }));
    first.push(sep());
    first.push(field(match s {
        Some(s) if s.time_step_s > 0.0 => format!("dt {:.2e} s", s.time_step_s),
        _ => "dt —".into(),
    }));
    if let Some(r) = model.pace.ratio().filter(|_| s.is_some()) {
        first.push(sep());
        first.push(field(pace_label(r)));
    }
    if let Some(label) = s.and_then(stiffness_label) {
        first.push(sep());
        first.push(Span::styled(label, Style::new().fg(theme::WARNING)));
    }
    let level = s.and_then(|s| level_label(model.rung, &model.scene, s, false));
    if let Some(label) = level.clone() {
        first.push(sep());
        first.push(Span::styled(label, Style::new().fg(theme::WARNING)));
    }
    if let Some((label, imposed)) = rate_label(model.rung, &model.scene) {
        first.push(sep());
        first.push(if imposed {
            Span::styled(label, Style::new().fg(theme::WARNING))
        } else {
            field(label.into())
        });
    }
    // the load the solid puts on the insert (the FEM rung measures it from the contact impulses)
    if let Some(load) = s.and_then(|s| s.metrics.insert_load_n()).filter(|f| f.is_finite()) {
        first.push(sep());
        first.push(field(if load.abs() < 1e4 {
            format!("insert load {load:.0} N")
        } else {
            format!("insert load {:.1} kN", 1e-3 * load)
        }));
    }

    let sides = model.sides();
    if let Some(sides) = &sides {
        first = compare_line(model, sides);
    }
    let mut warnings: Vec<(String, Color)> = Vec::new();
    if let Some(e) = upd.and_then(|u| u.error.as_ref()) {
        warnings.push((e.clone(), theme::ERROR));
    }
    let companion = model.companion_update();
    if let Some(e) = companion.and_then(|u| u.error.as_ref()) {
        warnings.push((format!("{}: {e}", companion.map_or("", |u| u.rung.name())), theme::ERROR));
    }
    if let Some(n) = &model.note {
        warnings.push((n.clone(), theme::NOTE));
    }
    let companion_level = companion.and_then(|u| level_label(u.rung, &model.scene, &u.snapshot, false));
    if level.is_some() || companion_level.is_some() {
        warnings.push((format!("live level: {}", level::LIVE_MEASURED_ERROR), theme::NOTE));
    }
    if s.is_some_and(Snapshot::jammed) || companion.is_some_and(|u| u.snapshot.jammed()) {
        warnings.push(("jammed outlet".into(), theme::ERROR));
    }
    // side by side, each warning names the run it is from
    let prefix = |u: &Update| if sides.is_some() { format!("{}: ", u.rung.name()) } else { String::new() };
    for u in upd.into_iter().chain(companion) {
        for w in &u.snapshot.warnings {
            warnings.push((format!("{}{w}", prefix(u)), theme::WARNING));
        }
    }
    let second = if warnings.is_empty() {
        Line::from(Span::styled(" no warnings", Style::new().dark_gray()))
    } else {
        let mut spans = vec![Span::styled(" ⚠ ", Style::new().fg(theme::WARNING).bold())];
        for (i, (w, c)) in warnings.into_iter().enumerate() {
            if i > 0 {
                spans.push(Span::styled(" · ", Style::new().dark_gray()));
            }
            spans.push(Span::styled(w, Style::new().fg(c)));
        }
        Line::from(spans)
    };
    frame.render_widget(Paragraph::new(vec![Line::from(first), second]), area);
}
