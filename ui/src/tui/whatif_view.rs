//! The terminal's what-if view: a sweep of the insert's height (`crate::whatif::WhatIf`) on the rung
//! shown, drawn as a table over the two charts — one row per height as its case finishes, the silo
//! without the insert, and the `--reference` run at its own insert's height.

use ratatui::Frame;
use ratatui::layout::{Constraint, Rect};
use ratatui::style::{Style, Stylize};
use ratatui::text::{Line, Text};
use ratatui::widgets::{Block, Cell, Clear, Row, Table};
use siloscope_solvers::scene::Scene;
use siloscope_solvers::snapshot::Rung;
use siloscope_solvers::sweep::{CaseRow, CaseStatus};

use super::theme;
use crate::model::Model;
use crate::whatif::{PANELS, WhatIf, ended_early};

/// The what-if view's state: whether it is shown, and the sweep with the scene and rung it ran on.
#[derive(Default)]
pub struct WhatIfView {
    /// Whether the table is drawn over the charts (`w`).
    pub shown: bool,
    /// The sweep, made on the first `w` (its settings come from the scene then).
    pub sweep: Option<WhatIf>,
    /// The scene and rung of the last sweep started.
    swept: Option<(Scene, Rung)>,
    /// The sweep's rows and whether it ran, at the last `poll`.
    seen: (usize, bool),
}

impl WhatIfView {
    /// Shows or hides the table; showing it starts a sweep when none has run on this scene
    /// (its insert's height aside) and rung.
    pub fn toggle(&mut self, scene: &Scene, rung: Rung) {
        self.shown = !self.shown;
        let running = self.sweep.as_ref().is_some_and(WhatIf::running);
        if self.shown && !running && self.stale(scene, rung) {
            self.run(scene, rung);
        }
    }

    /// Starts a sweep of `scene` on `rung` over the heights at which its insert (or the default
    /// insert) fits, a running one cancelled first; shows the table.
    pub fn run(&mut self, scene: &Scene, rung: Rung) {
        let mut sweep = WhatIf::for_scene(scene);
        sweep.rung = rung;
        if let Some(old) = &mut self.sweep {
            old.cancel_and_join();
        }
        sweep.start(scene);
        self.sweep = Some(sweep);
        self.swept = Some((scene.clone(), rung));
        self.shown = true;
    }

    /// Whether the last sweep was of another scene (the insert's height aside: that is what it
    /// varies) or rung, or none has run.
    pub fn stale(&self, scene: &Scene, rung: Rung) -> bool {
        let Some((swept, swept_rung)) = &self.swept else { return true };
        let mut now = scene.clone();
        if let (Some(a), Some(b)) = (&mut now.geometry.insert, &swept.geometry.insert) {
            a.height_m = b.height_m;
        }
        *swept_rung != rung || now != *swept
    }

    /// Takes the cases that finished since the last call; true when there were any, or when the
    /// sweep has ended since (its title then says so).
    pub fn poll(&mut self) -> bool {
        let Some(s) = &mut self.sweep else { return false };
        s.poll();
        let now = (s.rows.len(), s.running());
        let changed = now != self.seen;
        self.seen = now;
        changed
    }
}

/// The table of the sweep over `area` (the two charts): its progress line, one row per finished
/// case by height, the silo without the insert, and the reference run.
pub fn draw_whatif(frame: &mut Frame, area: Rect, view: &WhatIfView, model: &Model) {
    let Some(sweep) = &view.sweep else { return };
    let mut rows: Vec<Row> = Vec::new();
    let mut cases: Vec<&CaseRow> = sweep.rows.iter().collect();
    cases.sort_by(|a, b| {
        let h = |r: &CaseRow| r.case.values.first().map_or(f64::INFINITY, |v| v.1);
        h(a).total_cmp(&h(b))
    });
    // heights whose case ended before its bound, by reason
    let mut early: std::collections::BTreeMap<&str, Vec<String>> = Default::default();
    for r in cases {
        let height = r.case.values.first().map_or("no insert".to_string(), |v| format!("{:.3}", v.1));
        let style = match ended_early(r) {
            Some(e) => {
                early.entry(e.name()).or_default().push(height.clone());
                Style::new().fg(theme::WARNING)
            }
            None => Style::new(),
        };
        rows.push(table_row(height, r, style));
    }
    let other = model.reference.as_ref().and_then(|run| sweep.reference_row(run, &model.scene));
    if let Some(other) = &other {
        let at = other.row.case.values.first().map_or("no insert".to_string(), |v| format!("{:.3}", v.1));
        rows.push(table_row(format!("▲ {at}"), &other.row, Style::new().fg(theme::REFERENCE)));
    }
    let mut header = vec![Cell::from(Text::from(vec![Line::from("insert at"), Line::from("m")]))];
    header
        .extend(PANELS.iter().map(|p| Cell::from(Text::from(vec![Line::from(p.short), Line::from(p.unit)]))));
    let state = if sweep.running() {
        "running"
    } else if sweep.rows.len() < sweep.total {
        "stopped"
    } else {
        "done"
    };
    let mut title = format!(
        " what-if · insert height on the {} rung · {}/{} cases {state} ",
        sweep.rung.name(),
        sweep.rows.len(),
        sweep.total
    );
    if let Some(other) = &other {
        title.push_str(&format!("· ▲ {} ", other.label));
    }
    let bottom = match &sweep.error {
        Some(e) => Line::from(format!(" {e} ")).fg(theme::ERROR),
        None if view.stale(&model.scene, model.rung) => {
            Line::from(" the insert or the rung changed since: W runs it again · w closes ")
                .fg(theme::WARNING)
        }
        None if !early.is_empty() => {
            let said: Vec<String> = early.iter().map(|(e, hs)| format!("{e} at {}", hs.join(", "))).collect();
            Line::from(format!(" ended early: {} · w closes ", said.join("; "))).fg(theme::WARNING)
        }
        None => Line::from(" w closes · W runs it again ").dark_gray(),
    };
    let mut widths = vec![Constraint::Length(11)];
    widths.extend(PANELS.iter().map(|_| Constraint::Fill(1)));
    let block = Block::bordered().title(title).title_bottom(bottom);
    frame.render_widget(Clear, area);
    frame.render_widget(
        Table::new(rows, widths).header(Row::new(header).height(2).style(Style::new().bold())).block(block),
        area,
    );
}

/// One row: the height label, then each panel's figure (or the case's status when it has none).
fn table_row(height: String, r: &CaseRow, style: Style) -> Row<'static> {
    let mut cells = vec![Cell::from(height)];
    for p in PANELS {
        let text = match (r.status, (p.value)(r)) {
            (CaseStatus::Ok, Some(v)) => format!("{v:.prec$}", prec = p.decimals),
            (CaseStatus::Ok, None) => "—".to_string(),
            (status, _) => status.name().to_string(),
        };
        cells.push(Cell::from(text));
    }
    Row::new(cells).style(style)
}
