//! `SiloView`: the silo's cross-section to scale — walls, hopper, outlet, the insert (drag it up and
//! down; its rim handle sets the diameter), the material coloured by speed with a colour bar, FEM
//! tracer layers on the left half, the flow channel and the stagnant zone beside it (shaded), the
//! named levels. Side by side (`--compare`), the lower rung's run on the left of the axis and the
//! higher's on the right (the FEM left, the DEM right), each with its own flow channel. Wheel: zoom; right drag: pan; double click: reset.

use egui::{Align2, Color32, FontId, Mesh, Pos2, Rect, Sense, Shape, Stroke, Vec2, pos2, vec2};
use siloscope_solvers::scene::Geometry;
use siloscope_solvers::snapshot::Snapshot;

use super::material_image::{Halves, MaterialImage};
use super::theme;
use super::transform::{Transform, fit};
use crate::keymap::Intent;
use crate::model::Model;

/// What the pointer is dragging in the silo view.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Drag {
    None,
    /// The insert, grabbed this far (m) above its widest section.
    InsertHeight {
        grab_dz: f64,
    },
    /// The insert's rim handle.
    InsertDiameter,
}

/// The silo view's own state: zoom, pan, the drag in progress and the material's image.
#[derive(Debug, Clone)]
pub struct SiloView {
    /// Magnification over the fitted view, 0.5–20.
    pub zoom: f32,
    /// Offset of the view in screen points.
    pub pan: Vec2,
    pub drag: Drag,
    /// The transform of the last frame drawn (where the silo is on screen), for tools and tests.
    pub last: Option<Transform>,
    /// The material rasterised for the last snapshot and view.
    pub material: MaterialImage,
}

impl Default for SiloView {
    fn default() -> Self {
        SiloView {
            zoom: 1.0,
            pan: Vec2::ZERO,
            drag: Drag::None,
            last: None,
            material: MaterialImage::default(),
        }
    }
}

impl SiloView {
    /// Draws the view into the rest of `ui` and applies drags to `model`'s insert.
    pub fn ui(&mut self, ui: &mut egui::Ui, model: &mut Model) {
        let (response, painter) = ui.allocate_painter(ui.available_size(), Sense::click_and_drag());
        let rect = response.rect;
        let g = model.scene.geometry.clone();
        if response.hovered() {
            let scroll = ui.input(|i| i.smooth_scroll_delta.y);
            if scroll != 0.0 {
                self.zoom = (self.zoom * (1.0 + scroll * 0.002)).clamp(0.5, 20.0);
            }
        }
        if response.double_clicked() {
            (self.zoom, self.pan, self.drag) = (1.0, Vec2::ZERO, Drag::None);
        }
        if response.dragged_by(egui::PointerButton::Secondary) {
            self.pan += response.drag_delta();
        }
        let t = fit(&g, rect, self.zoom, self.pan);
        self.last = Some(t);
        self.drag_insert(&response, &t, model);
        // from here on the model is only read: the snapshot is borrowed, not copied each frame
        let model: &Model = model;
        let g = &model.scene.geometry;
        let snapshot = model.current_update().map(|u| &u.snapshot);
        let sides = model.sides();
        let snap_of = |i: usize| sides.and_then(|s| s[i].1).map(|u| &u.snapshot);
        let halves = match sides {
            Some(_) => Halves::Two(snap_of(0), snap_of(1)),
            None => Halves::One(snapshot),
        };
        let v_max = self.material.paint(&painter, &t, halves);
        if let (Some(s), None) = (snapshot, sides) {
            for d in &s.tracers {
                let c = if d.band % 2 == 0 { theme::TRACER_LIGHT } else { theme::TRACER_DARK };
                painter.circle_filled(t.to_screen(-d.r_m, d.z_m), 1.6, c);
            }
        }
        draw_walls(&painter, &t, g);
        // each half its run's flow channel (the analytic one until the run has its own)
        let analytic = &model.curves.flow_channel;
        fn channel_of<'a>(s: Option<&'a Snapshot>, analytic: &'a Vec<[f64; 2]>) -> &'a Vec<[f64; 2]> {
            match s {
                Some(s) if !s.flow_channel.is_empty() => &s.flow_channel,
                _ => analytic,
            }
        }
        let channels = match sides {
            Some(_) => [channel_of(snap_of(0), analytic), channel_of(snap_of(1), analytic)],
            None => [channel_of(snapshot, analytic), channel_of(snapshot, analytic)],
        };
        for (channel, side) in channels.iter().zip([-1.0, 1.0]) {
            stagnant_zone(&painter, &t, g, channel, side);
            // a channel that reaches the wall is drawn along it (a probe's band edge may lie
            // beyond a hopper's sloping wall)
            let pts: Vec<Pos2> =
                channel.iter().map(|p| t.to_screen(side * p[0].min(g.wall_radius_at(p[1])), p[1])).collect();
            painter.add(Shape::line(pts, Stroke::new(2.0, theme::FLOW_CHANNEL)));
        }
        if let Some([(l, _), (r, _)]) = sides {
            let top = t.to_screen(0.0, g.top_z());
            let font = FontId::proportional(14.0);
            let c = ui.visuals().strong_text_color();
            painter.text(
                top + vec2(-12.0, -6.0),
                Align2::RIGHT_BOTTOM,
                l.name().to_uppercase(),
                font.clone(),
                c,
            );
            painter.text(top + vec2(12.0, -6.0), Align2::LEFT_BOTTOM, r.name().to_uppercase(), font, c);
            painter.line_segment([top, t.to_screen(0.0, 0.0)], Stroke::new(1.0, theme::WALL));
        }
        draw_insert(&painter, &t, g, self.drag != Drag::None);
        for l in &model.scene.levels {
            let r = g.wall_radius_at(l.z_m);
            let p = t.to_screen(r, l.z_m);
            painter.line_segment([p, p + vec2(8.0, 0.0)], Stroke::new(1.5, theme::LEVEL));
            painter.text(
                p + vec2(10.0, 0.0),
                Align2::LEFT_CENTER,
                &l.name,
                FontId::proportional(12.0),
                theme::LEVEL,
            );
        }
        if v_max > 0.0 {
            colour_bar(&painter, rect, v_max);
        }
        let hover = response.hover_pos().map(|p| t.to_world(p));
        if let Some((r, z)) = hover {
            painter.text(
                rect.left_top() + vec2(8.0, 8.0),
                Align2::LEFT_TOP,
                format!("r = {:.3} m, z = {:.3} m", r.abs(), z),
                FontId::monospace(12.0),
                ui.visuals().text_color(),
            );
        }
    }

    fn drag_insert(&mut self, response: &egui::Response, t: &Transform, model: &mut Model) {
        let Some(ins) = model.scene.geometry.insert.clone() else {
            self.drag = Drag::None;
            return;
        };
        if response.drag_started_by(egui::PointerButton::Primary)
            && let Some(p) = response.interact_pointer_pos()
        {
            let (r, z) = t.to_world(p);
            let rim = t.to_screen(0.5 * ins.diameter_m * r.signum(), ins.height_m);
            let outline = ins.outline();
            let (z_lo, z_hi) = outline
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), q| (a.min(q[1]), b.max(q[1])));
            self.drag = if rim.distance(p) < 10.0 {
                Drag::InsertDiameter
            } else if r.abs() <= 0.5 * ins.diameter_m + 6.0 / t.scale as f64
                && z >= z_lo - 6.0 / t.scale as f64
                && z <= z_hi
            {
                Drag::InsertHeight { grab_dz: z - ins.height_m }
            } else {
                Drag::None
            };
        }
        if response.dragged_by(egui::PointerButton::Primary)
            && let Some(p) = response.interact_pointer_pos()
        {
            let (r, z) = t.to_world(p);
            match self.drag {
                Drag::InsertHeight { grab_dz } => {
                    model.apply(Intent::SetInsertHeight(z - grab_dz));
                }
                Drag::InsertDiameter => {
                    model.apply(Intent::SetInsertDiameter(2.0 * r.abs()));
                }
                Drag::None => {}
            }
        }
        if response.drag_stopped() {
            self.drag = Drag::None;
        }
    }
}

/// Shades the stagnant solid on one side of the axis (`side` −1 left, +1 right): between the
/// flow channel's boundary and the wall, up to the surface.
fn stagnant_zone(painter: &egui::Painter, t: &Transform, g: &Geometry, channel: &[[f64; 2]], side: f64) {
    let mut mesh = Mesh::default();
    let top = g.surface_z();
    for w in channel.windows(2) {
        let (a, b) = (w[0], w[1]);
        if a[1] >= top || b[1] > top {
            break;
        }
        let (wa, wb) = (g.wall_radius_at(a[1]), g.wall_radius_at(b[1]));
        if a[0] >= wa - 1e-9 && b[0] >= wb - 1e-9 {
            continue;
        }
        let base = mesh.vertices.len() as u32;
        for (r, z) in [(a[0], a[1]), (wa, a[1]), (wb, b[1]), (b[0], b[1])] {
            mesh.colored_vertex(t.to_screen(side * r, z), theme::STAGNANT);
        }
        mesh.add_triangle(base, base + 1, base + 2);
        mesh.add_triangle(base, base + 2, base + 3);
    }
    painter.add(Shape::mesh(mesh));
}

fn draw_walls(painter: &egui::Painter, t: &Transform, g: &Geometry) {
    let r = g.radius_m;
    let r_o = 0.5 * g.outlet_diameter();
    let zt = g.transition_z();
    let stroke = Stroke::new(3.0, theme::WALL);
    for side in [-1.0, 1.0] {
        let pts =
            vec![t.to_screen(side * r_o, 0.0), t.to_screen(side * r, zt), t.to_screen(side * r, g.top_z())];
        painter.add(Shape::line(pts, stroke));
    }
    painter.line_segment([t.to_screen(-r_o, 0.0), t.to_screen(r_o, 0.0)], Stroke::new(3.0, theme::OUTLET));
    let s = g.surface_z();
    painter.line_segment([t.to_screen(-r, s), t.to_screen(r, s)], Stroke::new(1.0, theme::WALL));
}

fn draw_insert(painter: &egui::Painter, t: &Transform, g: &Geometry, active: bool) {
    let Some(ins) = &g.insert else { return };
    let half = ins.outline();
    // the whole section: down the right side, back up the left
    let mut pts: Vec<Pos2> = half.iter().map(|p| t.to_screen(p[0], p[1])).collect();
    pts.extend(half.iter().rev().map(|p| t.to_screen(-p[0], p[1])));
    let fill = if active { theme::INSERT } else { theme::INSERT.gamma_multiply(0.8) };
    painter.add(Shape::convex_polygon(pts, fill, Stroke::new(1.5, Color32::WHITE)));
    let rim = t.to_screen(0.5 * ins.diameter_m, ins.height_m);
    painter.circle(rim, 5.0, Color32::WHITE, Stroke::new(1.5, theme::INSERT));
}

fn colour_bar(painter: &egui::Painter, rect: Rect, v_max: f64) {
    let w = 12.0;
    let h = (rect.height() * 0.4).max(60.0);
    let x = rect.right() - w - 46.0;
    let y0 = rect.top() + 30.0;
    let steps = 24;
    for k in 0..steps {
        let f = 1.0 - k as f64 / (steps - 1) as f64;
        let r =
            Rect::from_min_size(pos2(x, y0 + k as f32 * h / steps as f32), vec2(w, h / steps as f32 + 0.5));
        painter.rect_filled(r, 0.0, theme::speed(f * v_max, v_max));
    }
    let font = FontId::proportional(11.0);
    let c = theme::WALL;
    painter.text(pos2(x + w + 4.0, y0), Align2::LEFT_TOP, format!("{v_max:.2}"), font.clone(), c);
    painter.text(pos2(x + w + 4.0, y0 + h), Align2::LEFT_BOTTOM, "0 m/s", font.clone(), c);
    painter.text(pos2(x, y0 - 4.0), Align2::LEFT_BOTTOM, "speed", font, c);
}
