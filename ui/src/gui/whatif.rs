//! `WhatIf`: the insert-height sweep in the window — the sweep library's `run_sweep` on a
//! background thread, its cases filling in the four plots (transition discharge pressure,
//! flow-channel height at the wall, stagnant volume, discharge rate against insert height) as they
//! finish, with cancel.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::thread::JoinHandle;

use crossbeam_channel::{Receiver, unbounded};
use egui_plot::{HLine, Line, LineStyle, MarkerShape, Plot, PlotPoints, Points};
use siloscope_solvers::engine::RunCurves;
use siloscope_solvers::scene::{Resolution, Scene};
use siloscope_solvers::snapshot::Rung;
use siloscope_solvers::solver::RunOptions;
use siloscope_solvers::sweep::{
    CaseRow, CaseStatus, DISCHARGE_RATE, FLOW_CHANNEL_HEIGHT, Figure, Parameter, ReferenceRow,
    STAGNANT_VOLUME, SweepSpec, TRANSITION_PRESSURE, Vary, run_sweep,
};

use super::theme;

/// The sweep's settings and its rows so far.
pub struct WhatIf {
    /// Lowest and highest insert height, m, and the number of heights (2–20).
    pub from_m: f64,
    pub to_m: f64,
    pub count: usize,
    /// Simulated discharge per case, s (the FEM and DEM bound).
    pub discharge_s: f64,
    pub rung: Rung,
    /// The rows that have come in, in case order once all are in.
    pub rows: Vec<CaseRow>,
    /// Cases in the running or last sweep.
    pub total: usize,
    /// A sweep that could not start, in one line.
    pub error: Option<String>,
    cancel: Arc<AtomicBool>,
    events: Option<Receiver<CaseRow>>,
    worker: Option<JoinHandle<()>>,
}

impl WhatIf {
    /// Settings for `scene`: the insert's whole height range, 6 heights, 5 s of discharge, the
    /// analytic rung (instant); a scene without insert gets the default insert's range.
    pub fn for_scene(scene: &Scene) -> WhatIf {
        let ins = scene
            .geometry
            .insert
            .clone()
            .unwrap_or_else(|| siloscope_solvers::scene::insert_edit::default_insert(scene));
        let (lo, hi) = valid_heights(scene, &ins).unwrap_or((ins.height_m, ins.height_m));
        WhatIf {
            from_m: lo,
            to_m: hi,
            count: 6,
            discharge_s: 5.0,
            rung: Rung::Analytic,
            rows: Vec::new(),
            total: 0,
            error: None,
            cancel: Arc::new(AtomicBool::new(false)),
            events: None,
            worker: None,
        }
    }

    /// True while a sweep runs.
    pub fn running(&self) -> bool {
        self.worker.as_ref().is_some_and(|w| !w.is_finished())
    }

    /// Starts a sweep of `scene` (with its insert, or the default one) over the settings.
    pub fn start(&mut self, scene: &Scene) {
        self.cancel_and_join();
        let mut scene = scene.clone();
        if scene.geometry.insert.is_none() {
            scene.geometry.insert = Some(siloscope_solvers::scene::insert_edit::default_insert(&scene));
        }
        let spec = SweepSpec {
            scene,
            rung: self.rung,
            run: RunOptions {
                resolution: Some(Resolution::Coarse),
                until_fraction: 1.0,
                discharge_time_s: Some(self.discharge_s),
            },
            vary: vec![Vary {
                parameter: Parameter::InsertHeight,
                from: self.from_m,
                to: self.to_m,
                count: self.count.clamp(1, 100),
            }],
            no_insert_case: true,
            jobs: std::thread::available_parallelism().map_or(1, |n| n.get()),
        };
        self.total = match siloscope_solvers::sweep::cases(&spec) {
            Ok(c) => c.len(),
            Err(e) => {
                self.error = Some(e.to_string());
                return;
            }
        };
        self.error = None;
        self.rows.clear();
        let (tx, rx) = unbounded();
        let cancel = Arc::new(AtomicBool::new(false));
        self.cancel = cancel.clone();
        self.events = Some(rx);
        self.worker = Some(std::thread::spawn(move || {
            let send = move |row: &CaseRow| {
                let _ = tx.send(row.clone());
            };
            let _ = run_sweep(&spec, None, &cancel, &send);
        }));
    }

    /// Takes the rows that finished since the last frame.
    pub fn poll(&mut self) {
        let Some(rx) = &self.events else { return };
        while let Ok(row) = rx.try_recv() {
            self.rows.push(row);
        }
        if !self.running() {
            self.rows.sort_by_key(|r| r.case.index);
        }
    }

    /// Stops a running sweep (each case within one solver advance) and waits for its thread.
    pub fn cancel_and_join(&mut self) {
        self.cancel.store(true, Ordering::SeqCst);
        if let Some(w) = self.worker.take() {
            let _ = w.join();
        }
        self.poll();
    }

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
                    self.cancel.store(true, Ordering::SeqCst);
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
            let mut chart = Plot::new(panel.title).height(h).x_axis_label("insert height [m]");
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

    /// The reference run (`--reference`) as a row of this sweep, when it is a run of `scene` that
    /// says its insert.
    pub fn reference_row(&self, run: &RunCurves, scene: &Scene) -> Option<ReferenceRow> {
        let height =
            Vary { parameter: Parameter::InsertHeight, from: self.from_m, to: self.to_m, count: self.count };
        (run.preset == scene.name && run.insert_recorded).then(|| ReferenceRow::of(run, 0, &[height], None))
    }

    /// (insert height, figure) of the finished cases with an insert, by height.
    pub fn points(&self, value: fn(&CaseRow) -> Option<f64>) -> Vec<[f64; 2]> {
        let mut pts: Vec<[f64; 2]> = self
            .rows
            .iter()
            .filter(|r| r.case.insert && r.status == CaseStatus::Ok)
            .filter_map(|r| Some([r.case.values.first()?.1, value(r)?]))
            .collect();
        pts.sort_by(|a, b| a[0].total_cmp(&b[0]));
        pts
    }
}

/// The lowest and highest height of the insert's widest section at which the scene passes its
/// validation, m, found on 200 heights across the slider's range (the range's lower end can put a
/// lower cone against a hopper wall).
fn valid_heights(scene: &Scene, ins: &siloscope_solvers::scene::Insert) -> Option<(f64, f64)> {
    let (lo, hi) = siloscope_solvers::scene::insert_edit::insert_height_range(scene, ins);
    if !(lo.is_finite() && hi > lo) {
        return None;
    }
    let valid = |z: f64| {
        let mut s = scene.clone();
        s.geometry.insert = Some(siloscope_solvers::scene::Insert { height_m: z, ..ins.clone() });
        siloscope_solvers::scene::validate_scene(&s).is_ok()
    };
    let zs: Vec<f64> = (0..=200).map(|k| lo + (hi - lo) * k as f64 / 200.0).filter(|&z| valid(z)).collect();
    Some((*zs.first()?, *zs.last()?))
}

/// The four what-if plots.
pub const PANELS: [Figure; 4] = [TRANSITION_PRESSURE, FLOW_CHANNEL_HEIGHT, STAGNANT_VOLUME, DISCHARGE_RATE];

impl Drop for WhatIf {
    fn drop(&mut self) {
        self.cancel_and_join();
    }
}
