//! What a FEM run warns of, as kinds: a run keeps one warning of each kind, with the latest
//! figures, so that a warning whose count grows (inverted element-steps, cavity ceilings) is one
//! line that says the last count, not one line per count.

/// The kind of a warning the FEM raises while it runs (its setup's notes are kept as they come).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FemWarning {
    /// Storage ended by its time bound before the kinetic-energy criterion.
    StorageByTime,
    /// The free surface came down to the insert.
    SurfaceAtInsert,
    /// The solid left in the mesh has loosened below the bulk density.
    LoosenedRemainder,
    /// The discharge reached its own longest simulated time.
    DischargeTimeLimit,
    /// The silo emptied to what stays on the floor.
    Emptied,
    /// The outflow fell below the jam share of the free-fall arch rate.
    Jammed,
    /// The outflow is throttled (an insert close over the outlet, or an arch).
    Throttled,
    /// The bulk's cohesion can hold an arch over the outlet (Jenike).
    CohesiveArch,
    /// Elements below the disconnection density carry no stress.
    Disconnected,
    /// Elements under the Oldal arch over the outlet carry no stress.
    FreeFall,
    /// Element updates over an emptied cell carried no stress.
    CavityCeiling,
    /// The solution turned NaN or infinite.
    NonFinite,
    /// A node's speed ran away.
    Runaway,
    /// The mass balance is off: the ALE remap ran away.
    MassBalance,
    /// The stable time step collapsed.
    StepCollapsed,
    /// The discharge results were dropped after a divergence.
    ResultsDropped,
    /// Inverted element-steps were skipped.
    InvertedElements,
    /// A requested time step was clamped to the stability limit.
    StepClamped,
    /// The ALE remap's Courant number is above its bound.
    RemapCourant,
    /// Subcycling was switched off.
    SubcyclingOff,
}

/// A run's warnings: the setup's notes, then one of each [`FemWarning`] kind in the order first
/// raised.
#[derive(Debug, Clone, Default)]
pub struct Warnings {
    /// The texts, in order (what the snapshot shows).
    texts: Vec<String>,
    /// The kind of each text raised while running (`None` for a setup note).
    kinds: Vec<Option<FemWarning>>,
}

impl Warnings {
    /// The setup's notes, kept as they are.
    pub fn from_notes(notes: Vec<String>) -> Warnings {
        let kinds = vec![None; notes.len()];
        Warnings { texts: notes, kinds }
    }

    /// Raises a warning of `kind`: a new kind is added, a kind raised before takes the new text
    /// (its latest figures) in its place.
    pub fn raise(&mut self, kind: FemWarning, text: String) {
        match self.kinds.iter().position(|k| *k == Some(kind)) {
            Some(i) => self.texts[i] = text,
            None => {
                self.kinds.push(Some(kind));
                self.texts.push(text);
            }
        }
    }

    /// The texts, in order.
    pub fn texts(&self) -> &[String] {
        &self.texts
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A kind raised twice is one line with the latest figures; another kind is a line of its
    /// own, even when its text begins as the first's; setup notes stay as they came.
    #[test]
    fn one_warning_per_kind_with_its_latest_figures() {
        let mut w = Warnings::from_notes(vec!["a setup note".into()]);
        w.raise(FemWarning::InvertedElements, "3 inverted element-steps (skipped): mesh distorted".into());
        w.raise(FemWarning::InvertedElements, "12 inverted element-steps (skipped): mesh distorted".into());
        w.raise(FemWarning::Jammed, "outflow below 10 % of the free-fall arch rate".into());
        w.raise(FemWarning::Throttled, "outflow 50 % of the free-fall arch rate".into());
        assert_eq!(
            w.texts(),
            [
                "a setup note",
                "12 inverted element-steps (skipped): mesh distorted",
                "outflow below 10 % of the free-fall arch rate",
                "outflow 50 % of the free-fall arch rate"
            ]
        );
    }
}
