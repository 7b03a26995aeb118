//! The terminal UI's colours, one name per thing on screen: the charts' curves, the silo view's
//! parts, the status bar's badges and messages. Change a colour here and every view follows.

use ratatui::style::Color;

// the pressure and discharge charts
/// Janssen's filling pressure.
pub const JANSSEN: Color = Color::Blue;
/// EN 1991-4's filling pressure.
pub const EN_FILL: Color = Color::Cyan;
/// EN 1991-4's discharge pressure.
pub const EN_DISCHARGE: Color = Color::Red;
/// EN 1991-4's characteristic envelope over its load cases (a scene with a stored solid).
pub const EN_ENVELOPE: Color = Color::Rgb(170, 60, 60);
/// The insert-aware kinematic discharge curve.
pub const KINEMATIC: Color = Color::LightMagenta;
/// The simulated wall pressure now.
pub const SIM_NOW: Color = Color::Yellow;
/// The simulated discharge average.
pub const SIM_AVG: Color = Color::Green;
/// The simulated pressure at the end of storage.
pub const SIM_FILL: Color = Color::Gray;
/// Side by side (`--compare`): the FEM's pressure now or its discharge average, and its mass out.
pub const FEM: Color = Color::LightGreen;
/// Side by side: the FEM's pressure at the end of storage.
pub const FEM_FILL: Color = Color::Rgb(60, 130, 60);
/// Side by side: the DEM's pressure now or its discharge average, and its mass out.
pub const DEM: Color = Color::Yellow;
/// Side by side: the DEM's pressure at the end of storage.
pub const DEM_FILL: Color = Color::Rgb(150, 125, 30);
/// Beverloo's discharge line.
pub const BEVERLOO: Color = Color::Cyan;
/// Another run's curves drawn beside the live one (`--reference`, e.g. a LIGGGHTS run).
pub const REFERENCE: Color = Color::LightRed;
/// The reference run's filling profile.
pub const REFERENCE_FILL: Color = Color::Rgb(150, 80, 60);

// the silo view
/// The silo's walls and hopper.
pub const WALL: Color = Color::White;
/// The insert, in the view and on the controls.
pub const INSERT: Color = Color::LightMagenta;
/// The flow channel boundary.
pub const CHANNEL: Color = Color::Yellow;
/// The stagnant zone's shading.
pub const STAGNANT: Color = Color::DarkGray;
/// The flowing solid of the analytic zones.
pub const FLOWING: Color = Color::Rgb(194, 160, 96);
/// The open outlet.
pub const OUTLET: Color = Color::Red;
/// The measurement levels' marks and names.
pub const LEVEL: Color = Color::LightBlue;
/// Alternate tracer bands (the flow pattern's layers).
pub const TRACER_BANDS: [Color; 2] = [Color::White, Color::LightRed];
/// Speed colours, slow to fast.
pub const SPEED: [Color; 5] = [Color::Blue, Color::Cyan, Color::Green, Color::Yellow, Color::Red];

// the status bar, the controls and the overlays
/// The scene's name badge (on `BADGE_TEXT`).
pub const SCENE_BADGE: Color = Color::Cyan;
/// The rung's badge, a selected list entry (on `BADGE_TEXT`).
pub const RUNG_BADGE: Color = Color::Yellow;
/// Text on a badge.
pub const BADGE_TEXT: Color = Color::Black;
/// A key name in the help, the help hint.
pub const KEY: Color = Color::Yellow;
/// A slider's knob.
pub const KNOB: Color = Color::White;
/// A caveat on a figure (reduced stiffness, an imposed rate) and the run's warnings.
pub const WARNING: Color = Color::Yellow;
/// An error or a jammed outlet.
pub const ERROR: Color = Color::LightRed;
/// A note from the front end (what a key did).
pub const NOTE: Color = Color::LightCyan;
