//! `Areas`: where each part of the screen goes, shared by drawing and by the mouse.

use ratatui::layout::{Constraint, Layout, Rect};

/// Smallest terminal the UI draws in, columns × rows.
pub const MIN_SIZE: (u16, u16) = (80, 24);

/// The screen split into its parts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Areas {
    pub silo: Rect,
    pub pressure: Rect,
    pub discharge: Rect,
    /// The controls row: insert toggle, the two sliders, the help hint.
    pub insert_toggle: Rect,
    pub height_slider: Rect,
    pub diameter_slider: Rect,
    pub hint: Rect,
    /// Two status lines at the bottom.
    pub status: Rect,
}

impl Areas {
    pub fn of(area: Rect) -> Areas {
        let [main, controls, status] =
            Layout::vertical([Constraint::Min(10), Constraint::Length(1), Constraint::Length(2)]).areas(area);
        let silo_width = (main.width * 34 / 100).clamp(24, 60);
        let [silo, charts] =
            Layout::horizontal([Constraint::Length(silo_width), Constraint::Min(30)]).areas(main);
        let [pressure, discharge] =
            Layout::vertical([Constraint::Percentage(62), Constraint::Percentage(38)]).areas(charts);
        let [insert_toggle, height_slider, diameter_slider, hint] = Layout::horizontal([
            Constraint::Length(12),
            Constraint::Fill(1),
            Constraint::Fill(1),
            Constraint::Length(9),
        ])
        .areas(controls);
        Areas { silo, pressure, discharge, insert_toggle, height_slider, diameter_slider, hint, status }
    }
}

/// Width of a slider's label ("height ↑↓ ") and value (" 0.121 m") around its bar.
pub const SLIDER_LABEL: u16 = 10;
pub const SLIDER_VALUE: u16 = 9;

/// The bar part of a slider row.
pub fn slider_bar(row: Rect) -> Rect {
    let w = row.width.saturating_sub(SLIDER_LABEL + SLIDER_VALUE);
    Rect::new(row.x + SLIDER_LABEL, row.y, w, row.height.min(1))
}
