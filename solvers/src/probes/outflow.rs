//! Whether an open outlet flows: one definition of a jammed and of a throttled outlet for every
//! rung, judged from the mass that left over a sliding window against the rung's free-flow rate
//! (the FEM's free-fall arch, the DEM's Beverloo rate).

use std::collections::VecDeque;

/// Below this share of the reference rate over a whole window the outlet is jammed: an arch
/// holds over it (1 %: a trickle of stray grains or of remapped mass is not flow).
pub const JAMMED_SHARE: f64 = 0.01;
/// Below this share (and above [`JAMMED_SHARE`]) the outlet is throttled: something — an insert
/// close over it, a partial arch — holds most of the flow back (10 %).
pub const THROTTLED_SHARE: f64 = 0.10;
/// Past this discharged fraction an outlet without outflow has emptied the silo rather than
/// jammed: what is left lies on the floor beside the outlet or in the hopper's dead corners.
pub const EMPTYING_FRACTION: f64 = 0.9;

/// How an open outlet flows over the last window.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Outflow {
    /// Less than a whole window since the outlet opened: nothing to judge yet.
    Starting,
    /// At least [`THROTTLED_SHARE`] of the reference rate.
    Flowing,
    /// Between [`JAMMED_SHARE`] and [`THROTTLED_SHARE`] of it (`share`: the measured share).
    Throttled {
        /// Mass out over the window as a share of the reference rate's, 0–1.
        share: f64,
    },
    /// Under [`JAMMED_SHARE`] of it.
    Jammed {
        /// Mass out over the window as a share of the reference rate's, 0–1.
        share: f64,
    },
    /// Under [`JAMMED_SHARE`] of it past [`EMPTYING_FRACTION`] discharged: the silo has emptied.
    Emptied,
}

/// The outlet's watch: the mass out at a few hundred moments of the last window, and the
/// reference rate it is judged against.
#[derive(Debug, Clone)]
pub struct OutflowWatch {
    /// The window, s (each rung's: see its `JAM_WINDOW_S`).
    window_s: f64,
    /// The free-flow rate the outflow is compared with, kg/s (> 0).
    reference_kg_s: f64,
    /// (time since the outlet opened s, mass out kg), oldest first; the first sample is the
    /// latest one at least a window old.
    samples: VecDeque<(f64, f64)>,
}

impl OutflowWatch {
    /// A watch over `window_s` seconds against `reference_kg_s` (both > 0), from the opening.
    pub fn new(window_s: f64, reference_kg_s: f64) -> OutflowWatch {
        let mut samples = VecDeque::new();
        samples.push_back((0.0, 0.0));
        OutflowWatch { window_s, reference_kg_s: reference_kg_s.max(f64::MIN_POSITIVE), samples }
    }

    /// The window, s.
    pub fn window_s(&self) -> f64 {
        self.window_s
    }

    /// Records the mass out `mass_kg` at `t_s` seconds after the opening (non-decreasing), with
    /// `discharged` the share of the silo's mass that has left, and judges the last window.
    pub fn observe(&mut self, t_s: f64, mass_kg: f64, discharged: f64) -> Outflow {
        // a sample every 1/200 of the window is resolution enough for a 1 % threshold
        if self.samples.back().is_none_or(|&(t, _)| t_s - t >= self.window_s / 200.0) {
            self.samples.push_back((t_s, mass_kg));
        }
        while self.samples.len() > 1 && self.samples[1].0 <= t_s - self.window_s {
            self.samples.pop_front();
        }
        let (t0, m0) = self.samples[0];
        if t_s - t0 < self.window_s {
            return Outflow::Starting;
        }
        let share = (mass_kg - m0) / (self.reference_kg_s * (t_s - t0));
        if share < JAMMED_SHARE && discharged >= EMPTYING_FRACTION {
            Outflow::Emptied
        } else if share < JAMMED_SHARE {
            Outflow::Jammed { share }
        } else if share < THROTTLED_SHARE {
            Outflow::Throttled { share }
        } else {
            Outflow::Flowing
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Samples of a flow at `rate` kg/s from `from` to `to` s, every 10 ms, from `m0` kg out.
    fn flow(w: &mut OutflowWatch, from: f64, to: f64, m0: f64, rate: f64) -> Vec<(f64, Outflow)> {
        (0..=((to - from) / 0.01).round() as usize)
            .map(|k| {
                let t = from + 0.01 * k as f64;
                (t, w.observe(t, m0 + rate * (t - from), 0.5))
            })
            .collect()
    }

    /// A steady flow at the reference rate flows; one that stops is jammed only once the window
    /// holds less than 1 % of the reference's mass, about a window after the last grain left.
    #[test]
    fn an_outlet_that_stops_is_jammed_a_window_after_its_flow_ended() {
        let mut w = OutflowWatch::new(1.0, 2.0);
        let a = flow(&mut w, 0.0, 2.0, 0.0, 2.0);
        assert_eq!(a[50].1, Outflow::Starting);
        assert_eq!(a.last().unwrap().1, Outflow::Flowing);
        let b = flow(&mut w, 2.01, 4.0, 4.0, 0.0);
        let first_jam = b.iter().find(|(_, o)| matches!(o, Outflow::Jammed { .. })).unwrap().0;
        assert!((2.97..=3.01).contains(&first_jam), "jammed at {first_jam} s");
        assert!(matches!(b.last().unwrap().1, Outflow::Jammed { share } if share == 0.0));
        // the same stop past 90 % out is an emptied silo
        assert_eq!(w.observe(4.01, 4.0, 0.95), Outflow::Emptied);
    }

    /// A flow at 5 % of the reference is throttled, at 50 % it flows.
    #[test]
    fn a_flow_at_a_twentieth_of_the_reference_is_throttled() {
        let mut w = OutflowWatch::new(1.0, 2.0);
        let slow = flow(&mut w, 0.0, 2.0, 0.0, 0.1);
        assert!(
            matches!(slow.last().unwrap().1, Outflow::Throttled { share } if (share - 0.05).abs() < 1e-9)
        );
        let mut w = OutflowWatch::new(1.0, 2.0);
        assert_eq!(flow(&mut w, 0.0, 2.0, 0.0, 1.0).last().unwrap().1, Outflow::Flowing);
    }
}
