//! The controls row (insert toggle and sliders) and the two-line status bar.

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::style::{Color, Style, Stylize};
use ratatui::text::{Line, Span};
use ratatui::widgets::Paragraph;
use siloscope_solvers::dem::level;
use siloscope_solvers::scene::{Resolution, Scene};
use siloscope_solvers::snapshot::{RateBasis, Rung, Snapshot, Stage};

use super::app::App;
use super::layout::{Areas, SLIDER_LABEL, SLIDER_VALUE, slider_bar};
use super::pace::pace_label;
use super::theme;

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
pub fn draw_controls(frame: &mut Frame, areas: &Areas, app: &App) {
    let ins = app.scene.geometry.insert.as_ref();
    let toggle = match ins {
        Some(_) => Line::from(vec![" insert ".bold(), "ON ".fg(theme::INSERT).bold()]),
        None => Line::from(vec![" insert ".bold(), "off".dark_gray()]),
    };
    frame.render_widget(Paragraph::new(toggle), areas.insert_toggle);
    slider(frame, areas.height_slider, " height↕", ins.map(|i| i.height_m), app.height_range());
    slider(frame, areas.diameter_slider, " diam ↔", ins.map(|i| i.diameter_m), app.diameter_range());
    frame.render_widget(
        Paragraph::new(Line::from(vec![" ".into(), "?".bold().fg(theme::KEY), " help ".into()])),
        areas.hint,
    );
}

fn field(text: String) -> Span<'static> {
    Span::raw(text)
}

/// "E × s" when the FEM runs with a reduced stiffness (`numerics.fem_stiffness_scale` below 1),
/// so that no figure on screen hides that its continuum is softer than the scene's solid.
pub fn stiffness_label(snap: &Snapshot) -> Option<String> {
    snap.metrics.fem().map(|m| m.stiffness_scale).filter(|s| *s < 1.0).map(|s| format!("E × {s}"))
}

/// For the DEM at the live level, what it gives up for its pace: "live: grain × 1.4" (the
/// short form, for the status line's first row) and, in the long form, the error measured on the
/// classroom against its coarse level (`dem::level`), so that no figure on screen hides that it
/// is not the model `run` runs; `None` otherwise.
pub fn level_label(rung: Rung, scene: &Scene, snap: &Snapshot, long: bool) -> Option<String> {
    let m =
        snap.metrics.dem().filter(|_| rung == Rung::Dem && scene.numerics.resolution == Resolution::Live)?;
    let short = format!("live: grain × {:.1}", m.model.coarse_grain_factor);
    Some(if long { format!("{short} ({})", level::LIVE_MEASURED_ERROR) } else { short })
}

/// For the FEM, where its discharge rate comes from ("rate imposed (arch)" under the default
/// outlet, "rate predicted" with `numerics.fem_outlet = "free"`), so that an imposed rate is never
/// read as a prediction; `None` for the other rungs, whose basis does not change.
pub fn rate_label(rung: Rung, scene: &Scene) -> Option<(&'static str, bool)> {
    (rung == Rung::Fem).then(|| {
        let basis = rung.rate_basis(scene);
        (basis.label(), basis == RateBasis::ImposedArch)
    })
}

/// The status bar: figures on the first line, warnings on the second.
pub fn draw_status(frame: &mut Frame, area: Rect, app: &App) {
    let upd = app.current_update();
    let snap = upd.map(|u| &u.snapshot);
    let sep = || Span::styled(" │ ", Style::new().dark_gray());
    let stage = match (upd, snap) {
        (Some(u), _) if u.starting => "starting".to_string(),
        (Some(u), _) if u.error.is_some() => "not running".to_string(),
        (_, Some(s)) if app.paused && s.stage != Stage::Done => format!("{} (paused)", s.stage.name()),
        (_, Some(s)) => s.stage.name().to_string(),
        (_, None) => "starting".to_string(),
    };
    let simulated = app.rung != Rung::Analytic && snap.is_some();
    let mut first = vec![
        Span::styled(
            format!(" {} ", app.scene.name),
            Style::new().bold().fg(theme::BADGE_TEXT).bg(theme::SCENE_BADGE),
        ),
        Span::styled(
            format!(" {} ", app.rung.name()),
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
    if let Some(r) = app.pace.ratio().filter(|_| s.is_some()) {
        first.push(sep());
        first.push(field(pace_label(r)));
    }
    if let Some(label) = s.and_then(stiffness_label) {
        first.push(sep());
        first.push(Span::styled(label, Style::new().fg(theme::WARNING)));
    }
    let level = s.and_then(|s| level_label(app.rung, &app.scene, s, false));
    if let Some(label) = level.clone() {
        first.push(sep());
        first.push(Span::styled(label, Style::new().fg(theme::WARNING)));
    }
    if let Some((label, imposed)) = rate_label(app.rung, &app.scene) {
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

    let mut warnings: Vec<(String, Color)> = Vec::new();
    if let Some(e) = upd.and_then(|u| u.error.as_ref()) {
        warnings.push((e.clone(), theme::ERROR));
    }
    if let Some(n) = &app.note {
        warnings.push((n.clone(), theme::NOTE));
    }
    if level.is_some() {
        warnings.push((format!("live level: {}", level::LIVE_MEASURED_ERROR), theme::NOTE));
    }
    if s.is_some_and(Snapshot::jammed) {
        warnings.push(("jammed outlet".into(), theme::ERROR));
    }
    if let Some(s) = snap {
        for w in &s.warnings {
            warnings.push((w.clone(), theme::WARNING));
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

#[cfg(test)]
mod tests {
    use super::*;
    use siloscope_solvers::scene::{FemOutlet, resolve_preset};

    /// The FEM's status names where its rate comes from: imposed (and marked) under the default
    /// arch outlet, predicted with a free outlet; the other rungs' basis never changes, so they
    /// show nothing.
    #[test]
    fn the_fem_status_says_whether_its_rate_is_imposed() {
        let mut scene = resolve_preset("classroom").unwrap();
        assert_eq!(rate_label(Rung::Fem, &scene), Some(("rate imposed (arch)", true)));
        assert_eq!(rate_label(Rung::Dem, &scene), None);
        assert_eq!(rate_label(Rung::Analytic, &scene), None);
        scene.numerics.fem_outlet = FemOutlet::Free;
        assert_eq!(rate_label(Rung::Fem, &scene), Some(("rate predicted", false)));
    }
}
