//! `Transform`: where the silo is on screen — metres to screen points and back — and the one
//! that fits the silo into a rectangle, shared by the silo view and the material's image.

use egui::{Pos2, Rect, Vec2, pos2};
use siloscope_solvers::scene::Geometry;

/// Metres to screen points: x = centre + r·s, y = bottom − z·s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transform {
    pub origin: Pos2,
    /// Points per metre.
    pub scale: f32,
}

impl Transform {
    pub fn to_screen(&self, r: f64, z: f64) -> Pos2 {
        pos2(self.origin.x + r as f32 * self.scale, self.origin.y - z as f32 * self.scale)
    }
    pub fn to_world(&self, p: Pos2) -> (f64, f64) {
        (((p.x - self.origin.x) / self.scale) as f64, ((self.origin.y - p.y) / self.scale) as f64)
    }
}

/// The transform that fits the silo into `rect` at `zoom`, shifted by `pan`.
pub fn fit(g: &Geometry, rect: Rect, zoom: f32, pan: Vec2) -> Transform {
    let margin = 24.0;
    let w = (rect.width() - 2.0 * margin).max(10.0);
    let h = (rect.height() - 2.0 * margin).max(10.0);
    let top = g.top_z().max(g.surface_z()) as f32;
    let scale = (w / (2.0 * g.radius_m as f32)).min(h / top.max(1e-3)) * zoom;
    let origin = pos2(rect.center().x, rect.center().y + 0.5 * top * scale) + pan;
    Transform { origin, scale }
}
