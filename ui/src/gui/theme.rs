//! One colour per meaning in the window, matching the terminal UI's (`tui::charts`): theory blue,
//! EN 1991-4 cyan and red, the kinematic curve magenta, the simulation yellow, green and grey.

use egui::Color32;

pub const JANSSEN: Color32 = Color32::from_rgb(70, 110, 230);
pub const EN_FILL: Color32 = Color32::from_rgb(0, 170, 190);
pub const EN_DISCHARGE: Color32 = Color32::from_rgb(210, 50, 50);
/// EN 1991-4's characteristic envelope over its load cases (a scene with a stored solid).
pub const EN_ENVELOPE: Color32 = Color32::from_rgb(150, 40, 40);
pub const KINEMATIC: Color32 = Color32::from_rgb(200, 80, 200);
pub const SIM_NOW: Color32 = Color32::from_rgb(230, 180, 0);
pub const SIM_AVG: Color32 = Color32::from_rgb(40, 160, 60);
pub const SIM_FILL: Color32 = Color32::from_rgb(140, 140, 140);
/// Side by side (`--compare`): the FEM's pressure now or its discharge average, and its mass out.
pub const FEM: Color32 = Color32::from_rgb(90, 200, 110);
/// Side by side: the FEM's pressure at the end of storage.
pub const FEM_FILL: Color32 = Color32::from_rgb(50, 120, 60);
/// Side by side: the DEM's pressure now or its discharge average, and its mass out.
pub const DEM: Color32 = Color32::from_rgb(240, 170, 30);
/// Side by side: the DEM's pressure at the end of storage.
pub const DEM_FILL: Color32 = Color32::from_rgb(150, 105, 20);
pub const BEVERLOO: Color32 = EN_FILL;
/// Another run's curves drawn beside the live one (`--reference`, e.g. a LIGGGHTS run).
pub const REFERENCE: Color32 = Color32::from_rgb(240, 110, 90);
pub const WALL: Color32 = Color32::from_rgb(120, 120, 130);
pub const OUTLET: Color32 = Color32::from_rgb(220, 40, 40);
pub const INSERT: Color32 = Color32::from_rgb(200, 60, 200);
pub const FLOW_CHANNEL: Color32 = Color32::from_rgb(240, 200, 0);
/// The stagnant zone's shade (translucent, over the material).
pub const STAGNANT: Color32 = Color32::from_rgba_premultiplied(60, 60, 60, 90);
pub const LEVEL: Color32 = Color32::from_rgb(110, 150, 110);
pub const TRACER_LIGHT: Color32 = Color32::from_rgb(235, 235, 235);
pub const TRACER_DARK: Color32 = Color32::from_rgb(200, 40, 40);

/// Colour of a speed on the silo view's scale (0 → dark blue, `v_max` → yellow).
pub fn speed(v: f64, v_max: f64) -> Color32 {
    let t = if v_max > 0.0 && v.is_finite() { (v / v_max).clamp(0.0, 1.0) } else { 0.0 } as f32;
    // a short viridis-like ramp: dark blue → teal → green → yellow
    let stops = [(40.0, 40.0, 110.0), (30.0, 130.0, 140.0), (90.0, 190.0, 90.0), (250.0, 230.0, 40.0)];
    let x = t * (stops.len() - 1) as f32;
    let i = (x as usize).min(stops.len() - 2);
    let f = x - i as f32;
    let (a, b) = (stops[i], stops[i + 1]);
    let mix = |p: f32, q: f32| (p + (q - p) * f).round() as u8;
    Color32::from_rgb(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}
