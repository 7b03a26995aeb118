//! The keys both front ends answer, as one table: a [`Key`] as either front end names it, the
//! [`Intent`] it asks for, and the line the help shows. The terminal translates crossterm's key
//! events into [`Key`]s and the window egui's; both look the intent up here ([`intent`]), the
//! model applies what it can ([`crate::model::Model::apply`]) and each front end the rest (its
//! overlays, its what-if view, quitting).

use siloscope_solvers::scene::Resolution;
use siloscope_solvers::scene::silo_edit::SiloValue;
use siloscope_solvers::snapshot::Rung;

/// A key, named as both front ends can produce it. Letters are the character typed (`'R'` is
/// Shift+r); Shift on the arrows is passed beside the key.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Key {
    /// A printable character: letters, digits, `+`, `-`, `?`, and `' '` for the space bar.
    Char(char),
    Up,
    Down,
    Left,
    Right,
    PageUp,
    PageDown,
    Tab,
    Esc,
    /// A function key, F1–F12.
    F(u8),
}

/// What an input asks of the model or of a front end: a key of [`KEYMAP`], or a slider, a click
/// or a drag (the intents that carry a value), which both front ends' mouse handling produces and
/// [`crate::model::Model::apply`] applies.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Intent {
    /// Moves the insert by this many height steps (`App::height_step`); Shift: five times as many.
    MoveInsert(f64),
    /// Widens the insert by this many diameter steps; Shift: five times as many.
    WidenInsert(f64),
    ToggleInsert,
    NextRung,
    SetRung(Rung),
    /// Opens the preset picker.
    PickPreset,
    TogglePause,
    Restart,
    /// Reads the `--reference` folder again.
    ReloadReference,
    /// The what-if view of insert heights on this rung, on and off.
    ToggleWhatIf,
    /// Runs the what-if sweep (again).
    RunWhatIf,
    /// Moves a value of the silo itself by this many of its steps (`scene::silo_edit`).
    Silo(SiloValue, f64),
    /// The continuum and the particles side by side on the same scene, on and off.
    ToggleCompare,
    /// A flat floor instead of the hopper, or the hopper back.
    ToggleFlatFloor,
    /// The next bulk solid of the list (`scene::solid_edit::BULK_SOLIDS`).
    NextBulkSolid,
    /// Sets the insert's height to this, m (a slider; a drag in the silo view).
    SetInsertHeight(f64),
    /// Sets the insert's diameter to this, m.
    SetInsertDiameter(f64),
    /// Sets the insert's top cone angle to the horizontal to this, degrees.
    SetInsertAngle(f64),
    /// Sets a value of the silo itself to this, in its unit (a slider).
    SetSilo(SiloValue, f64),
    /// A flat floor (true) or a hopper (false).
    SetFlatFloor(bool),
    /// The bulk solid of this index in `scene::solid_edit::BULK_SOLIDS`.
    SetBulkSolid(usize),
    /// Runs the scene at another resolution level.
    SetResolution(Resolution),
    /// Loads the preset of this index in `scene::preset_names()`.
    LoadPreset(usize),
    /// The keys' help.
    Help,
    Quit,
}

/// One line of the key table.
#[derive(Debug, Clone, Copy)]
pub struct Binding {
    pub keys: &'static [Key],
    pub intent: Intent,
    /// The keys as the help names them; empty for a binding whose neighbour's line covers it.
    pub label: &'static str,
    /// What they do, for the help.
    pub help: &'static str,
}

use Key::*;

/// Every key both front ends answer, in the order the help lists them.
pub const KEYMAP: &[Binding] = &[
    Binding {
        keys: &[Up, Char('k')],
        intent: Intent::MoveInsert(1.0),
        label: "↑ ↓  k j",
        help: "move the insert up / down (Shift: 5 steps, PgUp/PgDn too)",
    },
    Binding { keys: &[Down, Char('j')], intent: Intent::MoveInsert(-1.0), label: "", help: "" },
    Binding { keys: &[PageUp], intent: Intent::MoveInsert(5.0), label: "", help: "" },
    Binding { keys: &[PageDown], intent: Intent::MoveInsert(-5.0), label: "", help: "" },
    Binding {
        keys: &[Right, Char('l'), Char('+')],
        intent: Intent::WidenInsert(1.0),
        label: "← →  h l",
        help: "insert narrower / wider (- + too)",
    },
    Binding { keys: &[Left, Char('h'), Char('-')], intent: Intent::WidenInsert(-1.0), label: "", help: "" },
    Binding {
        keys: &[Char('i')],
        intent: Intent::ToggleInsert,
        label: "i",
        help: "insert on / off (none in the scene: a cone at the transition)",
    },
    Binding {
        keys: &[Char('r'), Tab],
        intent: Intent::NextRung,
        label: "r  Tab",
        help: "next rung: analytic → fem → dem",
    },
    Binding {
        keys: &[Char('1'), Char('a')],
        intent: Intent::SetRung(Rung::Analytic),
        label: "1 2 3",
        help: "pick a rung: analytic, fem, dem (a f d too)",
    },
    Binding { keys: &[Char('2'), Char('f')], intent: Intent::SetRung(Rung::Fem), label: "", help: "" },
    Binding { keys: &[Char('3'), Char('d')], intent: Intent::SetRung(Rung::Dem), label: "", help: "" },
    Binding {
        keys: &[Char('c')],
        intent: Intent::ToggleCompare,
        label: "c",
        help: "the FEM and the DEM side by side on this scene, on / off",
    },
    Binding {
        keys: &[Char(']')],
        intent: Intent::Silo(SiloValue::OutletDiameter, 1.0),
        label: "[ ]",
        help: "outlet narrower / wider",
    },
    Binding {
        keys: &[Char('[')],
        intent: Intent::Silo(SiloValue::OutletDiameter, -1.0),
        label: "",
        help: "",
    },
    Binding {
        keys: &[Char('.')],
        intent: Intent::Silo(SiloValue::HopperHalfAngle, 1.0),
        label: ", .",
        help: "hopper half-angle smaller / larger",
    },
    Binding {
        keys: &[Char(',')],
        intent: Intent::Silo(SiloValue::HopperHalfAngle, -1.0),
        label: "",
        help: "",
    },
    Binding {
        keys: &[Char('}')],
        intent: Intent::Silo(SiloValue::FillHeight, 1.0),
        label: "{ }",
        help: "fill height lower / higher",
    },
    Binding { keys: &[Char('{')], intent: Intent::Silo(SiloValue::FillHeight, -1.0), label: "", help: "" },
    Binding {
        keys: &[Char('\'')],
        intent: Intent::Silo(SiloValue::WallFrictionFilling, 1.0),
        label: "; ' : \"",
        help: "wall friction, filling · discharge: lower / higher",
    },
    Binding {
        keys: &[Char(';')],
        intent: Intent::Silo(SiloValue::WallFrictionFilling, -1.0),
        label: "",
        help: "",
    },
    Binding {
        keys: &[Char('"')],
        intent: Intent::Silo(SiloValue::WallFrictionDischarge, 1.0),
        label: "",
        help: "",
    },
    Binding {
        keys: &[Char(':')],
        intent: Intent::Silo(SiloValue::WallFrictionDischarge, -1.0),
        label: "",
        help: "",
    },
    Binding {
        keys: &[Char('b')],
        intent: Intent::ToggleFlatFloor,
        label: "b  m",
        help: "flat floor / hopper · next bulk solid: sand, wheat, maize",
    },
    Binding { keys: &[Char('m')], intent: Intent::NextBulkSolid, label: "", help: "" },
    Binding {
        keys: &[Char('p')], intent: Intent::PickPreset, label: "p", help: "preset picker (↑ ↓ Enter)"
    },
    Binding { keys: &[Char(' ')], intent: Intent::TogglePause, label: "Space", help: "pause / resume" },
    Binding { keys: &[Char('R'), F(5)], intent: Intent::Restart, label: "R  F5", help: "restart the run" },
    Binding {
        keys: &[Char('o')],
        intent: Intent::ReloadReference,
        label: "o",
        help: "read the --reference folder again",
    },
    Binding {
        keys: &[Char('w')],
        intent: Intent::ToggleWhatIf,
        label: "w  W",
        help: "what-if of insert heights on this rung / sweep again",
    },
    Binding { keys: &[Char('W')], intent: Intent::RunWhatIf, label: "", help: "" },
    Binding {
        keys: &[Char('?'), F(1)],
        intent: Intent::Help,
        label: "?  F1",
        help: "this help (any key closes it)",
    },
    Binding { keys: &[Char('q'), Esc], intent: Intent::Quit, label: "q Esc ^C", help: "quit" },
];

/// The intent of `key` (Shift held: `shift`), if it has one: the moves and widenings of an arrow
/// or a letter are five steps with Shift.
pub fn intent(key: Key, shift: bool) -> Option<Intent> {
    let b = KEYMAP.iter().find(|b| b.keys.contains(&key))?;
    let big = if shift && !matches!(key, PageUp | PageDown | Char('+') | Char('-')) { 5.0 } else { 1.0 };
    Some(match b.intent {
        Intent::MoveInsert(s) => Intent::MoveInsert(s * big),
        Intent::WidenInsert(s) => Intent::WidenInsert(s * big),
        other => other,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// No key has two meanings, and every intent has a key.
    #[test]
    fn each_key_means_one_thing_and_each_intent_has_a_key() {
        let keys: Vec<Key> = KEYMAP.iter().flat_map(|b| b.keys.iter().copied()).collect();
        for (i, k) in keys.iter().enumerate() {
            assert!(!keys[i + 1..].contains(k), "{k:?} bound twice");
        }
        assert_eq!(intent(Up, true), Some(Intent::MoveInsert(5.0)));
        assert_eq!(intent(PageDown, true), Some(Intent::MoveInsert(-5.0)));
        assert_eq!(intent(Char('d'), false), Some(Intent::SetRung(Rung::Dem)));
        assert_eq!(intent(Char('x'), false), None);
    }
}
