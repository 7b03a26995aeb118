//! A run's warnings as a typed list: each a kind (what it is about) and its text (with the
//! figures); a kind raised again replaces its text with the latest figures, so that a warning
//! whose count grows is one line saying the last count. Serialised as the texts, in order.

use serde::Serialize;

/// What a warning is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WarningKind {
    /// A note of a solver's setup (a level's shortcut, a clamped option, a simplified outline):
    /// each its own line.
    Setup,
    /// Where a scene leaves the closed forms' range (the analytic rung): each its own line.
    ClosedFormRange,
    /// How another code's deck differs from siloscope's model (an imported run): each its own line.
    DeckDifference,
    /// Storage ended by its time bound before the kinetic-energy criterion (FEM).
    StorageByTime,
    /// The bed had not settled when its storage ended (DEM).
    BedNotSettled,
    /// The free surface came down to the insert (FEM).
    SurfaceAtInsert,
    /// The solid left in the mesh has loosened below the bulk density (FEM).
    LoosenedRemainder,
    /// The discharge reached the solver's own longest simulated time (FEM).
    DischargeTimeLimit,
    /// The silo emptied to what stays on the floor (FEM).
    Emptied,
    /// The outflow fell below the jam share of its reference rate: an arch over the outlet.
    Jammed,
    /// The outflow is throttled (an insert close over the outlet, or an arch).
    Throttled,
    /// The bulk's cohesion can hold an arch over the outlet (Jenike; FEM).
    CohesiveArch,
    /// Elements below the disconnection density carry no stress (FEM).
    Disconnected,
    /// Elements under the Oldal arch over the outlet carry no stress (FEM).
    FreeFall,
    /// Element updates over an emptied cell carried no stress (FEM).
    CavityCeiling,
    /// The solution turned NaN or infinite.
    NonFinite,
    /// A node's speed ran away (FEM).
    Runaway,
    /// The mass balance is off: the ALE remap ran away (FEM).
    MassBalance,
    /// The stable time step collapsed (FEM).
    StepCollapsed,
    /// The discharge results were dropped after a divergence (FEM).
    ResultsDropped,
    /// Inverted element-steps were skipped (FEM).
    InvertedElements,
    /// A requested time step was clamped to the stability limit (FEM).
    StepClamped,
    /// The ALE remap's Courant number is above its bound (FEM).
    RemapCourant,
    /// Subcycling was switched off (FEM).
    SubcyclingOff,
    /// The free surface was evened out to the angle of repose (FEM).
    SurfaceAvalanche,
    /// ALE remaps were split into pieces (FEM).
    SplitRemaps,
    /// The particles' overlaps are large for their reduced stiffness (DEM).
    OverlapLarge,
}

impl WarningKind {
    /// Whether each warning of this kind is its own line (notes) rather than one line per kind.
    fn is_note(self) -> bool {
        matches!(self, WarningKind::Setup | WarningKind::ClosedFormRange | WarningKind::DeckDifference)
    }
}

/// One warning: its kind and its text.
#[derive(Debug, Clone, PartialEq)]
pub struct Warning {
    /// What it is about.
    pub kind: WarningKind,
    /// What it says, with its figures.
    pub text: String,
}

/// The text.
impl std::fmt::Display for Warning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.text)
    }
}

/// Reads as its text (`w.contains("jammed")`).
impl std::ops::Deref for Warning {
    type Target = str;
    fn deref(&self) -> &str {
        &self.text
    }
}

/// A run's warnings, in the order first raised.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Warnings(Vec<Warning>);

impl Warnings {
    /// Setup notes, each its own line.
    pub fn notes(texts: impl IntoIterator<Item = String>, kind: WarningKind) -> Warnings {
        Warnings(texts.into_iter().map(|text| Warning { kind, text }).collect())
    }

    /// Raises a warning of `kind`: a note kind is added as a line of its own; any other kind is
    /// added once, and raised again takes the new text (its latest figures) in its place.
    pub fn raise(&mut self, kind: WarningKind, text: String) {
        match self.0.iter().position(|w| w.kind == kind && !kind.is_note()) {
            Some(i) => self.0[i].text = text,
            None => self.0.push(Warning { kind, text }),
        }
    }

    /// Whether a warning of `kind` was raised.
    pub fn has(&self, kind: WarningKind) -> bool {
        self.0.iter().any(|w| w.kind == kind)
    }

    /// The warnings, in order.
    pub fn iter(&self) -> std::slice::Iter<'_, Warning> {
        self.0.iter()
    }

    /// How many there are.
    pub fn len(&self) -> usize {
        self.0.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// The last one raised.
    pub fn last(&self) -> Option<&Warning> {
        self.0.last()
    }

    /// The texts, in order.
    pub fn texts(&self) -> Vec<String> {
        self.0.iter().map(|w| w.text.clone()).collect()
    }
}

impl<'a> IntoIterator for &'a Warnings {
    type Item = &'a Warning;
    type IntoIter = std::slice::Iter<'a, Warning>;
    fn into_iter(self) -> Self::IntoIter {
        self.0.iter()
    }
}

/// As the list of texts (`summary.json`'s `warnings`).
impl Serialize for Warnings {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_seq(self.0.iter().map(|w| w.text.as_str()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A kind raised twice is one line with the latest figures; another kind is a line of its
    /// own even when its text begins as the first's; notes stay one line each.
    #[test]
    fn one_warning_per_kind_with_its_latest_figures() {
        let mut w = Warnings::notes(["a setup note".to_string(), "another".to_string()], WarningKind::Setup);
        w.raise(WarningKind::InvertedElements, "3 inverted element-steps (skipped): mesh distorted".into());
        w.raise(WarningKind::InvertedElements, "12 inverted element-steps (skipped): mesh distorted".into());
        w.raise(WarningKind::Jammed, "outflow below 10 % of the free-fall arch rate".into());
        w.raise(WarningKind::Throttled, "outflow below 50 % of the free-fall arch rate".into());
        w.raise(WarningKind::Setup, "a third note".into());
        assert_eq!(
            w.texts(),
            [
                "a setup note",
                "another",
                "12 inverted element-steps (skipped): mesh distorted",
                "outflow below 10 % of the free-fall arch rate",
                "outflow below 50 % of the free-fall arch rate",
                "a third note"
            ]
        );
        assert!(w.has(WarningKind::Jammed) && !w.has(WarningKind::Runaway));
        assert!(w.iter().any(|x| x.contains("12 inverted")), "a warning reads as its text");
        assert_eq!(
            serde_json::to_value(&w).unwrap()[2],
            "12 inverted element-steps (skipped): mesh distorted"
        );
    }
}
