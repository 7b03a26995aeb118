//! `draw`: one frame as a pure function of the `App`, plus the help overlay, the preset picker and
//! the "enlarge the terminal" message.

use ratatui::Frame;
use ratatui::layout::{Alignment, Constraint, Flex, Layout, Rect};
use ratatui::style::{Style, Stylize};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Clear, Paragraph, Wrap};
use siloscope_solvers::scene::preset_catalogue;

use super::app::{App, Overlay};
use super::charts::{draw_discharge, draw_pressure};
use super::layout::{Areas, MIN_SIZE};
use super::silo_view::draw_silo;
use super::status::{draw_controls, draw_status};
use super::theme;
use super::whatif_view::draw_whatif;

/// Draws one frame.
pub fn draw(frame: &mut Frame, app: &App) {
    let area = frame.area();
    if area.width < MIN_SIZE.0 || area.height < MIN_SIZE.1 {
        return draw_too_small(frame, area);
    }
    let areas = Areas::of(area);
    draw_silo(frame, areas.silo, &app.model);
    draw_pressure(frame, areas.pressure, &app.model);
    draw_discharge(frame, areas.discharge, &app.model);
    if app.whatif.shown {
        draw_whatif(frame, areas.pressure.union(areas.discharge), &app.whatif, &app.model);
    }
    draw_controls(frame, &areas, &app.model);
    draw_status(frame, areas.status, &app.model);
    match app.overlay {
        Overlay::None => {}
        Overlay::Help => draw_help(frame, area),
        Overlay::Presets { selected } => draw_presets(frame, area, selected),
    }
}

fn draw_too_small(frame: &mut Frame, area: Rect) {
    let text = vec![
        Line::from("enlarge the terminal".bold()),
        Line::from(format!(
            "siloscope needs {}×{}; this one is {}×{}",
            MIN_SIZE.0, MIN_SIZE.1, area.width, area.height
        )),
        Line::from("q quits".dark_gray()),
    ];
    let [mid] = Layout::vertical([Constraint::Length(3)]).flex(Flex::Center).areas(area);
    frame.render_widget(Paragraph::new(text).alignment(Alignment::Center).wrap(Wrap { trim: true }), mid);
}

fn centered(area: Rect, w: u16, h: u16) -> Rect {
    let [row] = Layout::vertical([Constraint::Length(h.min(area.height))]).flex(Flex::Center).areas(area);
    let [cell] = Layout::horizontal([Constraint::Length(w.min(area.width))]).flex(Flex::Center).areas(row);
    cell
}

fn draw_help(frame: &mut Frame, area: Rect) {
    // the key table both front ends answer (`keymap::KEYMAP`), and the terminal's mouse
    let rows = crate::keymap::KEYMAP.iter().filter(|b| !b.label.is_empty()).map(|b| (b.label, b.help));
    let mut lines: Vec<Line> = rows
        .chain([("mouse", "drag the sliders; wheel over the silo moves the insert")])
        .map(|(k, what)| {
            Line::from(vec![
                Span::styled(format!(" {k:<10}"), Style::new().fg(theme::KEY).bold()),
                Span::raw(what),
            ])
        })
        .collect();
    // the legend's notes, where the terminal has the rows for them after every key
    let notes = [
        "",
        " Pressures in kPa, heights in m above the outlet plane.",
        " Curves: Janssen, EN 1991-4 filling / discharge, kinematic (insert-aware);",
        " sim now / avg / fill: the running FEM or DEM (fem / dem side by side).",
    ];
    if area.height as usize >= lines.len() + notes.len() + 2 {
        lines.extend(notes.iter().map(|n| Line::from(n.dark_gray())));
    }
    let h = lines.len() as u16 + 2;
    let rect = centered(area, 76, h);
    frame.render_widget(Clear, rect);
    frame.render_widget(
        Paragraph::new(lines)
            .block(Block::bordered().title(" siloscope — keys ").title_alignment(Alignment::Center)),
        rect,
    );
}

fn draw_presets(frame: &mut Frame, area: Rect, selected: usize) {
    let names = preset_catalogue();
    let lines: Vec<Line> = names
        .iter()
        .enumerate()
        .map(|(i, (n, desc))| {
            let style = if i == selected {
                Style::new().fg(theme::BADGE_TEXT).bg(theme::RUNG_BADGE)
            } else {
                Style::new()
            };
            Line::from(vec![
                Span::styled(format!(" {n:<16}"), style.bold()),
                Span::styled(format!(" {desc}"), style),
            ])
        })
        .collect();
    let rect = centered(area, area.width.saturating_sub(4).min(110), names.len() as u16 + 2);
    frame.render_widget(Clear, rect);
    frame.render_widget(
        Paragraph::new(lines).block(Block::bordered().title(" preset: ↑ ↓ Enter, Esc cancels ")),
        rect,
    );
}
