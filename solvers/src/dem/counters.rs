//! `DemCounters`: the numerical events a DEM run counts — time steps and the sampled ones,
//! neighbour-list builds and the re-sorts by cell among them, bodies added and the fill's layers
//! released, bodies caught below the outlet — for its figures (`DemMetrics`) and its log.

use std::fmt;

/// What a DEM run (or a particle system stepped on its own) has counted since it started: each
/// event is counted by its own method and read back by the accessor of the same name; all counts
/// start at 0 and only grow.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct DemCounters {
    /// Velocity-Verlet time steps taken.
    steps: u64,
    /// Steps that collected wall hits and overlap statistics (the probes' samples).
    sampled_steps: u64,
    /// Neighbour-list builds (a body moved half the Verlet skin since the last one).
    rebuilds: u64,
    /// Builds that also dropped the caught bodies and sorted the rest by cell (every 16th).
    resorts: u64,
    /// Bodies added to the system.
    bodies_added: u64,
    /// Slabs of the layered fill released into the silo.
    layers_released: u64,
    /// Bodies that left below the catch plane (through the outlet).
    bodies_caught: u64,
}

impl DemCounters {
    /// Counts one time step, sampled or not.
    #[inline]
    pub(super) fn step(&mut self, sampled: bool) {
        self.steps += 1;
        self.sampled_steps += sampled as u64;
    }

    /// Counts one neighbour-list build, and whether it re-sorted the bodies by cell.
    #[inline]
    pub(super) fn rebuilt(&mut self, resorted: bool) {
        self.rebuilds += 1;
        self.resorts += resorted as u64;
    }

    /// Counts one body added to the system.
    #[inline]
    pub(super) fn body_added(&mut self) {
        self.bodies_added += 1;
    }

    /// Counts one slab of the layered fill released.
    #[inline]
    pub(super) fn layer_released(&mut self) {
        self.layers_released += 1;
    }

    /// Counts one body caught below the catch plane.
    #[inline]
    pub(super) fn body_caught(&mut self) {
        self.bodies_caught += 1;
    }

    /// Time steps taken so far.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Steps that collected wall hits and overlap statistics so far (at most `steps`).
    pub fn sampled_steps(&self) -> u64 {
        self.sampled_steps
    }

    /// Neighbour-list builds so far.
    pub fn rebuilds(&self) -> u64 {
        self.rebuilds
    }

    /// Neighbour-list builds that re-sorted the bodies by cell so far (at most `rebuilds`).
    pub fn resorts(&self) -> u64 {
        self.resorts
    }

    /// Bodies added so far.
    pub fn bodies_added(&self) -> u64 {
        self.bodies_added
    }

    /// Slabs of the layered fill released so far.
    pub fn layers_released(&self) -> u64 {
        self.layers_released
    }

    /// Bodies caught below the catch plane so far (at most `bodies_added`).
    pub fn bodies_caught(&self) -> u64 {
        self.bodies_caught
    }
}

impl fmt::Display for DemCounters {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} steps ({} sampled), {} neighbour-list builds ({} re-sorting by cell), {} bodies added \
             ({} fill layers released), {} caught below the outlet",
            self.steps,
            self.sampled_steps,
            self.rebuilds,
            self.resorts,
            self.bodies_added,
            self.layers_released,
            self.bodies_caught
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each event method counts its own event and no other, and the counters read back as one
    /// line, each under its name.
    #[test]
    fn each_event_counts_under_its_own_name() {
        let mut c = DemCounters::default();
        assert_eq!(c, DemCounters::default());
        for k in 0..10 {
            c.step(k % 5 == 0);
        }
        c.rebuilt(true);
        c.rebuilt(false);
        c.rebuilt(false);
        for _ in 0..4 {
            c.body_added();
        }
        c.layer_released();
        c.body_caught();
        assert_eq!(c.steps(), 10);
        assert_eq!(c.sampled_steps(), 2);
        assert_eq!(c.rebuilds(), 3);
        assert_eq!(c.resorts(), 1);
        assert_eq!(c.bodies_added(), 4);
        assert_eq!(c.layers_released(), 1);
        assert_eq!(c.bodies_caught(), 1);
        assert_eq!(
            c.to_string(),
            "10 steps (2 sampled), 3 neighbour-list builds (1 re-sorting by cell), 4 bodies added (1 fill \
             layers released), 1 caught below the outlet"
        );
    }
}
