//! `DischargeRecord`: the FEM's discharge monitor — the filled mass, the mass out and its series
//! against time, the last outflow — and its judgement of whether the open outlet flows (emptied,
//! jammed, throttled: `probes::OutflowWatch`), the throttled outlet reported once.

use super::JAM_WINDOW_S;
use crate::probes::{Outflow, OutflowWatch};

/// The discharge as the FEM records it; masses in kg (full ring), times in s.
pub(super) struct DischargeRecord {
    /// The solid's mass when the silo was full (0 until storage has ended).
    mass_total: f64,
    /// Mass out through the outlet so far.
    mass_out: f64,
    /// Mass out against time: (s after the outlet opened, kg), in time order.
    series: Vec<(f64, f64)>,
    /// When mass last left, s of simulated time.
    last_outflow_t: f64,
    /// Whether the open outlet flows (jammed, throttled), against the free-fall arch's rate.
    outflow: OutflowWatch,
    /// Whether the outflow was reported throttled (under a tenth of the free-fall arch's).
    throttle_warned: bool,
}

impl DischargeRecord {
    /// The record of a silo whose outlet is closed: no filled mass yet, nothing out.
    pub(super) fn new() -> DischargeRecord {
        DischargeRecord {
            mass_total: 0.0,
            mass_out: 0.0,
            series: Vec::new(),
            last_outflow_t: 0.0,
            outflow: OutflowWatch::new(JAM_WINDOW_S, 1.0),
            throttle_warned: false,
        }
    }

    /// Records the filled silo's mass, kg (> 0 for a silo that holds solid), against which the
    /// discharged fraction and the mass balance are taken.
    pub(super) fn record_filled_mass(&mut self, mass_kg: f64) {
        self.mass_total = mass_kg;
    }

    /// Opens the outlet at `t_s` of simulated time: the series starts at (0, 0) and the outflow is
    /// watched over `JAM_WINDOW_S` against `reference_kg_s` (the free-fall arch's rate, > 0).
    pub(super) fn open(&mut self, t_s: f64, reference_kg_s: f64) {
        self.last_outflow_t = t_s;
        self.outflow = OutflowWatch::new(JAM_WINDOW_S, reference_kg_s);
        self.series.push((0.0, 0.0));
    }

    /// Adds `mass_kg` (≥ 0) that left through the outlet at `t_s` of simulated time; a positive
    /// mass moves the last outflow to `t_s`.
    pub(super) fn record_outflow(&mut self, t_s: f64, mass_kg: f64) {
        if mass_kg > 0.0 {
            self.last_outflow_t = t_s;
        }
        self.mass_out += mass_kg;
    }

    /// Appends the mass out now to the series, `since_open_s` s after the outlet opened.
    pub(super) fn append_sample(&mut self, since_open_s: f64) {
        self.series.push((since_open_s, self.mass_out));
    }

    /// Ends the series where the discharge ended, `since_open_s` s after the outlet opened: the
    /// mass out then is appended unless the last point is already that late (or there is none).
    pub(super) fn close_series(&mut self, since_open_s: f64) {
        if self.series.last().is_some_and(|p| p.0 < since_open_s) {
            self.append_sample(since_open_s);
        }
    }

    /// Judges the outflow `since_open_s` s after the outlet opened (non-decreasing from call to
    /// call) and returns what the solver must act on: `Emptied` or `Jammed` (the discharge ends),
    /// or `Throttled` the first time only; `None` while the outlet flows, before a whole window has
    /// passed, and for a throttled outlet already reported.
    pub(super) fn judge(&mut self, since_open_s: f64) -> Option<Outflow> {
        let frac = self.discharged_fraction();
        match self.outflow.observe(since_open_s, self.mass_out, frac) {
            o @ (Outflow::Emptied | Outflow::Jammed { .. }) => Some(o),
            o @ Outflow::Throttled { .. } if !self.throttle_warned => {
                self.throttle_warned = true;
                Some(o)
            }
            _ => None,
        }
    }

    /// The share of the filled mass that has left, 0–1 (0 before the filled mass is known).
    pub(super) fn discharged_fraction(&self) -> f64 {
        if self.mass_total > 0.0 { self.mass_out / self.mass_total } else { 0.0 }
    }

    /// The relative mass balance error with `mass_in_mesh_kg` left in the mesh: (in the mesh +
    /// out − filled) / filled; `None` before the filled mass is known.
    pub(super) fn balance_error(&self, mass_in_mesh_kg: f64) -> Option<f64> {
        (self.mass_total > 0.0).then(|| (mass_in_mesh_kg + self.mass_out - self.mass_total) / self.mass_total)
    }

    /// The filled silo's mass, kg (0 until storage has ended).
    pub(super) fn mass_total(&self) -> f64 {
        self.mass_total
    }

    /// Mass out through the outlet so far, kg.
    pub(super) fn mass_out(&self) -> f64 {
        self.mass_out
    }

    /// Mass out against time: (s after the outlet opened, kg).
    pub(super) fn series(&self) -> &[(f64, f64)] {
        &self.series
    }

    /// When mass last left, s of simulated time (the opening's time until the first outflow).
    pub(super) fn last_outflow_t(&self) -> f64 {
        self.last_outflow_t
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::probes::{JAMMED_SHARE, THROTTLED_SHARE};

    /// The reference rate of these tests, kg/s, and their step, s.
    const REFERENCE: f64 = 2.0;
    const DT: f64 = 0.01;

    /// A record of a 1 000 kg silo opened at t = 3 s.
    fn opened() -> DischargeRecord {
        let mut d = DischargeRecord::new();
        d.record_filled_mass(1000.0);
        d.open(3.0, REFERENCE);
        d
    }

    /// Lets `rate` kg/s out from `from` to `to` s after the opening, in steps of `DT`, judging
    /// after each; returns each step's (time after the opening, judgement).
    fn flow(d: &mut DischargeRecord, from: f64, to: f64, rate: f64) -> Vec<(f64, Option<Outflow>)> {
        let steps = ((to - from) / DT).round() as usize;
        (1..=steps)
            .map(|k| {
                let t = from + DT * k as f64;
                d.record_outflow(3.0 + t, rate * DT);
                (t, d.judge(t))
            })
            .collect()
    }

    /// Before the outlet opens nothing has left, and without a filled mass there is no fraction
    /// and no balance.
    #[test]
    fn a_closed_outlet_has_let_nothing_out() {
        let d = DischargeRecord::new();
        assert_eq!((d.mass_out(), d.discharged_fraction()), (0.0, 0.0));
        assert_eq!(d.balance_error(12.0), None);
        assert!(d.series().is_empty());
    }

    /// A steady outflow at the reference rate for 60 s (three windows) is never judged: 120 kg
    /// out, 12 % of the silo, the last outflow at the last step, and the balance closes with
    /// 880 kg left in the mesh.
    #[test]
    fn a_steady_outflow_is_not_jammed() {
        let mut d = opened();
        let judged = flow(&mut d, 0.0, 60.0, REFERENCE);
        assert!(judged.iter().all(|(_, j)| j.is_none()), "{:?}", judged.iter().find(|(_, j)| j.is_some()));
        assert!((d.mass_out() - 120.0).abs() < 1e-9, "{}", d.mass_out());
        assert!((d.discharged_fraction() - 0.12).abs() < 1e-12);
        assert!((d.last_outflow_t() - 63.0).abs() < 1e-9, "{}", d.last_outflow_t());
        assert!(d.balance_error(880.0).unwrap().abs() < 1e-12);
    }

    /// Flow at the reference rate for 5 s, then none. The window (20 s) holds 10 % of the
    /// reference's 40 kg, 4 kg or the last 2 s of flow, once its start passes 3 s, and 1 %, 0.4 kg
    /// or the last 0.2 s, once it passes 4.8 s: the stopping outlet is reported throttled once at
    /// 23 s after the opening and judged jammed at 24.8 s (each to the watch's sampling of a
    /// two-hundredth of the window, 0.1 s), and the last outflow stays at the end of the flow.
    #[test]
    fn no_outflow_for_longer_than_the_window_is_jammed() {
        let mut d = opened();
        assert!(flow(&mut d, 0.0, 5.0, REFERENCE).iter().all(|(_, j)| j.is_none()));
        let stopped = flow(&mut d, 5.0, 30.0, 0.0);
        let reported: Vec<_> = stopped.iter().filter(|(_, j)| j.is_some()).collect();
        let (t_throttled, throttled) = reported[0];
        assert!(matches!(throttled, Some(Outflow::Throttled { share }) if *share < THROTTLED_SHARE));
        assert!((22.9..=23.2).contains(t_throttled), "throttled at {t_throttled} s");
        let (t_jam, jam) = reported[1];
        assert!(matches!(jam, Some(Outflow::Jammed { share }) if *share < JAMMED_SHARE), "{jam:?}");
        assert!((24.7..=25.0).contains(t_jam), "jammed at {t_jam} s");
        // from then on every judgement is a jam (the solver ends the run at the first)
        let t_end = stopped.last().unwrap().0;
        assert_eq!(reported.len(), 2 + ((t_end - t_jam) / DT).round() as usize);
        assert!(reported[2..].iter().all(|(_, j)| matches!(j, Some(Outflow::Jammed { .. }))));
        assert!((d.last_outflow_t() - 8.0).abs() < 1e-9, "{}", d.last_outflow_t());
        assert!((d.mass_out() - 10.0).abs() < 1e-9, "{}", d.mass_out());
    }

    /// No outflow for a window past 90 % discharged is an emptied silo, not a jam.
    #[test]
    fn no_outflow_past_nine_tenths_out_is_an_emptied_silo() {
        let mut d = opened();
        d.record_outflow(3.0, 950.0);
        let judged = flow(&mut d, 0.0, 21.0, 0.0);
        assert_eq!(judged.iter().find_map(|(_, j)| *j), Some(Outflow::Emptied));
    }

    /// A twentieth of the reference rate (between the jammed 1 % and the throttled 10 %) is
    /// reported throttled exactly once, once the first whole window (20 s) has passed, with its
    /// share; a tenth and a half of it (15 %) is never reported.
    #[test]
    fn a_twentieth_of_the_reference_rate_is_reported_throttled_once() {
        let mut d = opened();
        let judged = flow(&mut d, 0.0, 60.0, 0.05 * REFERENCE);
        let reported: Vec<_> = judged.iter().filter(|(_, j)| j.is_some()).collect();
        assert_eq!(reported.len(), 1, "{reported:?}");
        let (t, j) = reported[0];
        assert!((19.99..=20.01).contains(t), "reported at {t} s");
        assert!(matches!(j, Some(Outflow::Throttled { share }) if (share - 0.05).abs() < 1e-9), "{j:?}");
        let mut d = opened();
        let judged = flow(&mut d, 0.0, 60.0, 1.5 * THROTTLED_SHARE * REFERENCE);
        assert!(judged.iter().all(|(_, j)| j.is_none()));
    }

    /// The series starts at the opening with nothing out, takes the mass out at each sample, and
    /// is closed at the discharge's end once: a close no later than the last point adds nothing.
    #[test]
    fn the_series_runs_from_the_opening_to_the_end_of_the_discharge() {
        let mut d = opened();
        d.record_outflow(3.5, 1.25);
        d.append_sample(0.5);
        d.record_outflow(3.7, 0.5);
        d.close_series(0.7);
        d.close_series(0.7);
        d.close_series(0.6);
        assert_eq!(d.series(), &[(0.0, 0.0), (0.5, 1.25), (0.7, 1.75)]);
        // a record that never opened has no series to close
        let mut closed = DischargeRecord::new();
        closed.close_series(1.0);
        assert!(closed.series().is_empty());
    }
}
