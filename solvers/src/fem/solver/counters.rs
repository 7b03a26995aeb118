//! `FemCounters`: the numerical events a FEM run counts — element updates, ALE remaps and what
//! they had to even out or split, skipped inverted elements, unstressed elements over emptied
//! cells — for its figures (`FemMetrics`) and its warnings.

use std::cell::Cell;
use std::fmt;

/// What a FEM run has counted since it started: each event is counted by its own method and
/// read back by the accessor of the same name; all counts start at 0 and only grow.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct FemCounters {
    /// Element updates made (an element on a coarser subcycling level counts once per update).
    element_steps: u64,
    /// ALE remaps made.
    remaps: u64,
    /// Remaps split into pieces: a face swept more than `ale::PIECE_COURANT` of its donor element.
    split_remaps: u64,
    /// ALE targets in which the free surface was steeper than the angle of repose somewhere and
    /// was evened out (counted while the target is built, from a shared reference, hence a
    /// `Cell`).
    surface_avalanches: Cell<u64>,
    /// Element steps that found an inverted element and skipped it.
    inverted_element_steps: u64,
    /// Element updates over an emptied cell that carried no stress (`FemOptions::ceiling_fraction`).
    ceiling_updates: u64,
}

impl FemCounters {
    /// Counts `n` element updates (one step's, all subcycling levels together).
    #[inline]
    pub(super) fn add_element_updates(&mut self, n: u64) {
        self.element_steps += n;
    }

    /// Counts `n` element updates over an emptied cell that carried no stress.
    #[inline]
    pub(super) fn add_ceiling_updates(&mut self, n: u64) {
        self.ceiling_updates += n;
    }

    /// Counts one element step that found its element inverted and skipped it.
    #[inline]
    pub(super) fn inverted_element_step(&mut self) {
        self.inverted_element_steps += 1;
    }

    /// Counts one ALE remap (of the whole mesh or of its Eulerian lower part).
    #[inline]
    pub(super) fn remapped(&mut self) {
        self.remaps += 1;
    }

    /// Counts one ALE remap that had to be split into pieces.
    #[inline]
    pub(super) fn split_remap(&mut self) {
        self.split_remaps += 1;
    }

    /// Counts one ALE target whose free surface the angle-of-repose limiter evened out (callable
    /// through a shared reference, while the target is built).
    #[inline]
    pub(super) fn surface_evened_out(&self) {
        self.surface_avalanches.set(self.surface_avalanches.get() + 1);
    }

    /// Element updates made so far.
    pub fn element_steps(&self) -> u64 {
        self.element_steps
    }

    /// ALE remaps made so far.
    pub fn remaps(&self) -> u64 {
        self.remaps
    }

    /// ALE remaps split into pieces so far (at most `remaps`).
    pub fn split_remaps(&self) -> u64 {
        self.split_remaps
    }

    /// ALE targets whose free surface the angle-of-repose limiter evened out so far.
    pub fn surface_avalanches(&self) -> u64 {
        self.surface_avalanches.get()
    }

    /// Element steps that skipped an inverted element so far.
    pub fn inverted_element_steps(&self) -> u64 {
        self.inverted_element_steps
    }

    /// Element updates over an emptied cell that carried no stress so far (at most
    /// `element_steps`).
    pub fn ceiling_updates(&self) -> u64 {
        self.ceiling_updates
    }
}

impl fmt::Display for FemCounters {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} element updates, {} ALE remaps ({} split, {} evening out the surface), {} inverted and {} \
             unstressed element steps",
            self.element_steps,
            self.remaps,
            self.split_remaps,
            self.surface_avalanches.get(),
            self.inverted_element_steps,
            self.ceiling_updates
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The counters read back as one line, each under its name.
    #[test]
    fn the_counters_read_as_one_line() {
        let c = FemCounters {
            element_steps: 779_076,
            remaps: 1084,
            split_remaps: 2,
            surface_avalanches: Cell::new(3),
            inverted_element_steps: 0,
            ceiling_updates: 5,
        };
        assert_eq!(
            c.to_string(),
            "779076 element updates, 1084 ALE remaps (2 split, 3 evening out the surface), 0 inverted and 5 \
             unstressed element steps"
        );
    }

    /// Each event method counts its own event and no other, and the accessors read the counts.
    #[test]
    fn each_event_counts_under_its_own_name() {
        let mut c = FemCounters::default();
        assert_eq!(c, FemCounters::default());
        c.add_element_updates(40);
        c.add_element_updates(2);
        c.add_ceiling_updates(7);
        c.inverted_element_step();
        for _ in 0..3 {
            c.remapped();
        }
        c.split_remap();
        let shared = &c;
        shared.surface_evened_out();
        shared.surface_evened_out();
        assert_eq!(c.element_steps(), 42);
        assert_eq!(c.ceiling_updates(), 7);
        assert_eq!(c.inverted_element_steps(), 1);
        assert_eq!(c.remaps(), 3);
        assert_eq!(c.split_remaps(), 1);
        assert_eq!(c.surface_avalanches(), 2);
        assert_eq!(
            c.to_string(),
            "42 element updates, 3 ALE remaps (1 split, 2 evening out the surface), 1 inverted and 7 \
             unstressed element steps"
        );
    }
}
