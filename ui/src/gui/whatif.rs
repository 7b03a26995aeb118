//! The what-if tab of the window: the settings of the insert-height sweep (`crate::whatif`), its
//! run / cancel button and the four plots against insert height.

use egui_plot::{HLine, Line, LineStyle, MarkerShape, Plot, PlotPoints, Points};
use siloscope_solvers::engine::RunCurves;
use siloscope_solvers::scene::Scene;
use siloscope_solvers::snapshot::Rung;
use siloscope_solvers::sweep::CaseStatus;

use super::theme;
use crate::whatif::ended_early;
pub use crate::whatif::{PANELS, WhatIf};

impl WhatIf {
    /// The settings, the run / cancel button and the four plots.
    pub fn ui(&mut self, ui: &mut egui::Ui, scene: &Scene, reference: Option<&RunCurves>) {
        let running = self.running();
        ui.add_enabled_ui(!running, |ui| {
            egui::Grid::new("whatif settings").num_columns(2).show(ui, |ui| {
                ui.label("insert height from");
                ui.add(egui::DragValue::new(&mut self.from_m).speed(0.005).suffix(" m").fixed_decimals(3));
                ui.end_row();
                ui.label("to");
                ui.add(egui::DragValue::new(&mut self.to_m).speed(0.005).suffix(" m").fixed_decimals(3));
                ui.end_row();
                ui.label("heights");
                ui.add(egui::DragValue::new(&mut self.count).range(2..=20));
                ui.end_row();
                ui.label("rung");
                ui.horizontal(|ui| {
                    for r in [Rung::Analytic, Rung::Fem, Rung::Dem] {
                        ui.selectable_value(&mut self.rung, r, r.name());
                    }
                });
                ui.end_row();
                ui.label("discharge per case");
                ui.add(egui::DragValue::new(&mut self.discharge_s).range(0.1..=600.0).suffix(" s"));
                ui.end_row();
            });
        });
        ui.horizontal(|ui| {
            if running {
                if ui.button("cancel sweep").clicked() {
                    self.request_cancel();
                }
                ui.spinner();
            } else if ui.button("run sweep").clicked() {
                self.start(scene);
            }
            if self.total > 0 {
                ui.label(format!("{}/{} cases", self.rows.len(), self.total));
            }
        });
        if let Some(e) = &self.error {
            ui.colored_label(ui.visuals().error_fg_color, e);
        }
        // (a jammed or diverged case is failed, with its reason below)
        for r in self.rows.iter().filter(|r| r.status == CaseStatus::Ok) {
            if let (Some(e), Some(&(_, z))) = (ended_early(r), r.case.values.first()) {
                ui.colored_label(
                    ui.visuals().warn_fg_color,
                    format!("case {} (insert at {z:.3} m) ended early: {e}", r.case.index + 1),
                );
            }
        }
        for r in self.rows.iter().filter(|r| r.status == CaseStatus::Failed) {
            ui.colored_label(
                ui.visuals().warn_fg_color,
                format!("case {}: {}", r.case.index + 1, r.reason.clone().unwrap_or_default()),
            );
        }
        let other = reference.and_then(|r| self.reference_row(r, scene));
        ui.small(match &other {
            Some(r) => format!(
                "green: with the insert, by height; grey line: the silo without it; {}: {}",
                r.label,
                if r.row.case.insert { "the triangle" } else { "the dashed line" }
            ),
            None => "green: with the insert, by height; grey line: the silo without it".to_string(),
        });
        // four plots, each under its title line
        let h = ((ui.available_height() - 4.0 * 24.0) / 4.0).max(70.0);
        for panel in PANELS {
            ui.label(format!("{} [{}]", panel.title, panel.unit));
            let pts: Vec<[f64; 2]> = self.points(panel.value);
            let reference =
                self.rows.iter().find(|r| !r.case.insert && r.status == CaseStatus::Ok).and_then(panel.value);
            let mut chart =
                Plot::new(panel.title).show_background(false).height(h).x_axis_label("insert height [m]");
            if let Some(y) = reference {
                chart = chart.include_y(y);
            }
            chart.show(ui, |plot| {
                if let Some(y) = reference {
                    plot.hline(HLine::new("without the insert", y).color(theme::SIM_FILL));
                }
                plot.line(Line::new("with the insert", PlotPoints::from(pts.clone())).color(theme::SIM_AVG));
                plot.points(Points::new("cases", PlotPoints::from(pts)).radius(4.0).color(theme::SIM_AVG));
                if let Some(r) = &other
                    && let Some(y) = (panel.value)(&r.row)
                {
                    match r.row.case.values.first() {
                        Some(&(_, x)) => plot.points(
                            Points::new(r.label.as_str(), vec![[x, y]])
                                .shape(MarkerShape::Up)
                                .radius(6.0)
                                .color(theme::REFERENCE),
                        ),
                        None => plot.hline(
                            HLine::new(format!("{} without the insert", r.label), y)
                                .style(LineStyle::dashed_loose())
                                .color(theme::REFERENCE),
                        ),
                    }
                }
            });
        }
    }
}
