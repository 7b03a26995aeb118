//! `WhatIf`: the insert-height sweep of a front end — the sweep library's `run_sweep` on a
//! background thread, its cases coming in as they finish (transition discharge pressure,
//! flow-channel height at the wall, stagnant volume, discharge rate against insert height), with
//! cancel. The window draws it as four plots (`gui`), the terminal as a table (`tui`).

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::thread::JoinHandle;

use crossbeam_channel::{Receiver, unbounded};
use siloscope_solvers::engine::RunCurves;
use siloscope_solvers::scene::{Resolution, Scene};
use siloscope_solvers::snapshot::{EndReason, Rung};
use siloscope_solvers::solver::RunOptions;
use siloscope_solvers::sweep::{
    CaseRow, CaseStatus, DISCHARGE_RATE, FLOW_CHANNEL_HEIGHT, Figure, Parameter, ReferenceRow,
    STAGNANT_VOLUME, SweepSpec, TRANSITION_PRESSURE, Vary, run_sweep,
};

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

    /// Asks a running sweep to stop (each case within one solver advance), without waiting.
    pub fn request_cancel(&self) {
        self.cancel.store(true, Ordering::SeqCst);
    }

    /// Stops a running sweep (each case within one solver advance) and waits for its thread.
    pub fn cancel_and_join(&mut self) {
        self.cancel.store(true, Ordering::SeqCst);
        if let Some(w) = self.worker.take() {
            let _ = w.join();
        }
        self.poll();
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

/// Why a case ended before its bound — jammed, diverged, or the rung's own model limit (the
/// FEM's free surface reaching the insert, an emptied silo) — or `None` for a case that ran to
/// its bound (or has not ended).
pub fn ended_early(row: &CaseRow) -> Option<EndReason> {
    row.end_reason.filter(|e| matches!(e, EndReason::ModelLimit | EndReason::Jammed | EndReason::Diverged))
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
