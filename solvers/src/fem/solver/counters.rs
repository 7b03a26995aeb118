//! `FemCounters`: the numerical events a FEM run counts — element updates, ALE remaps and what
//! they had to even out or split, skipped inverted elements, unstressed elements over emptied
//! cells — for its figures (`FemMetrics`) and its warnings.

use std::cell::Cell;
use std::fmt;

/// What a FEM run has counted since it started.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct FemCounters {
    /// Element updates made (an element on a coarser subcycling level counts once per update).
    pub element_steps: u64,
    /// ALE remaps made.
    pub remaps: u64,
    /// Remaps split into pieces: a face swept more than `ale::PIECE_COURANT` of its donor element.
    pub split_remaps: u64,
    /// ALE targets in which the free surface was steeper than the angle of repose somewhere and
    /// was evened out (counted while the target is built, hence a `Cell`).
    pub surface_avalanches: Cell<u64>,
    /// Element steps that found an inverted element and skipped it.
    pub inverted_element_steps: u64,
    /// Element updates over an emptied cell that carried no stress (`FemOptions::ceiling_fraction`).
    pub ceiling_updates: u64,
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
}
