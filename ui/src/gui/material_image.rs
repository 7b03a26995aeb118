//! `MaterialImage`: the material of the silo view — the DEM's particles as discs, the FEM's
//! cells as quads, coloured by speed; one run mirrored about the axis, or two side by side — rasterised once per snapshot (and per change of the view)
//! into one texture, which each frame draws as a single quad.
//!
//! A software renderer (Mesa's llvmpipe, the usual renderer of a classroom laptop without a GPU,
//! a virtual machine or a remote desktop) pays per triangle per frame: thousands of particle
//! quads cost it about 50 ms a frame, the texture well under one (docs/validation.md, the window).

use egui::{Color32, ColorImage, Rect, TextureHandle, TextureOptions, pos2, vec2};
use siloscope_solvers::snapshot::{Material, Snapshot};

use super::theme;
use super::transform::Transform;

/// A snapshot as an image's key knows it: its steps, its time's bits and its material's size.
type RunKey = Option<(u64, u64, usize)>;

/// What a rasterised image was made from: a new snapshot on either half or another view makes
/// a new one.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Key {
    /// Per half shown (one when mirrored): the snapshot's steps, time bits and material size.
    runs: [RunKey; 2],
    split: bool,
    origin: [f32; 2],
    scale: f32,
    clip: [f32; 4],
    pixels_per_point: f32,
}

/// What the silo view's two halves show.
#[derive(Debug, Clone, Copy)]
pub enum Halves<'a> {
    /// One run, mirrored about the axis (a mesh's left half dimmed under its tracers).
    One(Option<&'a Snapshot>),
    /// Two runs side by side, the left half's and the right half's, on one speed scale.
    Two(Option<&'a Snapshot>, Option<&'a Snapshot>),
}

impl Halves<'_> {
    fn key_of(s: Option<&Snapshot>) -> RunKey {
        s.map(|s| {
            let len = match &s.material {
                Material::Particles(d) => d.len(),
                Material::Mesh { quads, .. } => quads.len(),
                _ => 0,
            };
            (s.steps, s.time_s.to_bits(), len)
        })
    }

    fn runs(&self) -> ([RunKey; 2], bool) {
        match self {
            Halves::One(s) => ([Halves::key_of(*s), None], false),
            Halves::Two(l, r) => ([Halves::key_of(*l), Halves::key_of(*r)], true),
        }
    }
}

/// The texture of the last material drawn, and the key it was made for.
#[derive(Default, Clone)]
pub struct MaterialImage {
    key: Option<Key>,
    texture: Option<TextureHandle>,
    /// Where the texture goes on screen, points (`None`: nothing to draw).
    rect: Option<Rect>,
    /// The top of the speed scale the colours were made with, m/s.
    v_max: f64,
    /// Images rasterised so far (tools and tests).
    pub rasterised: u64,
}

impl std::fmt::Debug for MaterialImage {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("MaterialImage")
            .field("rect", &self.rect)
            .field("rasterised", &self.rasterised)
            .finish()
    }
}

impl MaterialImage {
    /// Draws the halves' material with `painter` at `t`, rasterising it again only when a
    /// snapshot or the view changed; returns the top of its speed scale, m/s (0 without material).
    pub fn paint(&mut self, painter: &egui::Painter, t: &Transform, halves: Halves) -> f64 {
        if matches!(halves, Halves::One(None) | Halves::Two(None, None)) {
            return 0.0;
        }
        let clip = painter.clip_rect();
        let ppp = painter.ctx().pixels_per_point();
        let (runs, split) = halves.runs();
        let key = Key {
            runs,
            split,
            origin: [t.origin.x, t.origin.y],
            scale: t.scale,
            clip: [clip.min.x, clip.min.y, clip.max.x, clip.max.y],
            pixels_per_point: ppp,
        };
        if self.key != Some(key) {
            self.key = Some(key);
            self.rasterised += 1;
            match rasterise(halves, t, clip, ppp) {
                Some((image, rect, v_max)) => {
                    match &mut self.texture {
                        Some(tex) => tex.set(image, TextureOptions::NEAREST),
                        None => {
                            self.texture = Some(painter.ctx().load_texture(
                                "silo material",
                                image,
                                TextureOptions::NEAREST,
                            ))
                        }
                    }
                    self.rect = Some(rect);
                    self.v_max = v_max;
                }
                None => {
                    self.rect = None;
                    self.v_max = 0.0;
                }
            }
        }
        if let (Some(tex), Some(rect)) = (&self.texture, self.rect) {
            let uv = Rect::from_min_max(pos2(0.0, 0.0), pos2(1.0, 1.0));
            painter.image(tex.id(), rect, uv, Color32::WHITE);
        }
        self.v_max
    }
}

/// A shape of the material in screen points, with its colour (premultiplied).
enum Piece {
    Disc { centre: [f32; 2], radius: f32, colour: Color32 },
    Quad { corners: [[f32; 2]; 4], colour: Color32 },
}

/// The pieces of `material` on the given sides of the axis (−1 left, +1 right), each with the
/// factor its colours are multiplied by (1: as they are), coloured by speed against `v_max`.
fn pieces_of(material: &Material, v_max: f64, sides: &[(f64, f32)], t: &Transform, pieces: &mut Vec<Piece>) {
    match material {
        Material::Particles(dots) => {
            for d in dots {
                let colour = theme::speed(d.speed_m_s, v_max);
                let radius = (d.radius_m as f32 * t.scale).max(0.8);
                for &(side, dim) in sides {
                    let p = t.to_screen(side * d.r_m, d.z_m);
                    pieces.push(Piece::Disc {
                        centre: [p.x, p.y],
                        radius,
                        colour: colour.gamma_multiply(dim),
                    });
                }
            }
        }
        Material::Mesh { nodes, quads, speed_m_s } => {
            for (q, v) in quads.iter().zip(speed_m_s) {
                let c = theme::speed(*v, v_max);
                for &(side, dim) in sides {
                    let corners = q.map(|n| {
                        let p = t.to_screen(side * nodes[n as usize][0], nodes[n as usize][1]);
                        [p.x, p.y]
                    });
                    pieces.push(Piece::Quad { corners, colour: c.gamma_multiply(dim) });
                }
            }
        }
        _ => {}
    }
}

/// The material as an image over the part of `clip` it covers: the image, its place on screen in
/// points, and the top of the speed scale, m/s; `None` when there is nothing to draw.
fn rasterise(halves: Halves, t: &Transform, clip: Rect, ppp: f32) -> Option<(ColorImage, Rect, f64)> {
    let mut pieces = Vec::new();
    let v_max = match halves {
        Halves::One(Some(s)) => {
            let v_max = s.material.speed_max();
            // a mesh's left half, dimmed, carries the tracers
            let left = if matches!(s.material, Material::Mesh { .. }) { 0.45 } else { 1.0 };
            pieces_of(&s.material, v_max, &[(1.0, 1.0), (-1.0, left)], t, &mut pieces);
            v_max
        }
        Halves::Two(l, r) => {
            let v_max = [l, r].iter().flatten().map(|s| s.material.speed_max()).fold(0.0, f64::max);
            for (s, side) in [(l, -1.0), (r, 1.0)] {
                if let Some(s) = s {
                    pieces_of(&s.material, v_max, &[(side, 1.0)], t, &mut pieces);
                }
            }
            v_max
        }
        Halves::One(None) => return None,
    };
    let bounds = pieces.iter().fold(Rect::NOTHING, |r, p| match p {
        Piece::Disc { centre, radius, .. } => {
            r.union(Rect::from_center_size(pos2(centre[0], centre[1]), vec2(2.0 * radius, 2.0 * radius)))
        }
        Piece::Quad { corners, .. } => {
            corners.iter().fold(r, |r, c| r.union(Rect::from_pos(pos2(c[0], c[1]))))
        }
    });
    let area = bounds.intersect(clip);
    if !area.is_positive() {
        return None;
    }
    // whole pixels, so that the texture maps one to one onto the screen's
    let px = |x: f32| (x * ppp).floor();
    let (x0, y0) = (px(area.min.x), px(area.min.y));
    let (w, h) = (((area.max.x * ppp).ceil() - x0) as usize, ((area.max.y * ppp).ceil() - y0) as usize);
    if w == 0 || h == 0 || w > 8192 || h > 8192 {
        return None;
    }
    let mut image = ColorImage::filled([w, h], Color32::TRANSPARENT);
    let to_px = |p: [f32; 2]| [p[0] * ppp - x0, p[1] * ppp - y0];
    for piece in &pieces {
        match piece {
            Piece::Disc { centre, radius, colour } => disc(&mut image, to_px(*centre), radius * ppp, *colour),
            Piece::Quad { corners, colour } => {
                let c = corners.map(to_px);
                triangle(&mut image, [c[0], c[1], c[2]], *colour);
                triangle(&mut image, [c[0], c[2], c[3]], *colour);
            }
        }
    }
    let rect = Rect::from_min_size(pos2(x0 / ppp, y0 / ppp), vec2(w as f32 / ppp, h as f32 / ppp));
    Some((image, rect, v_max))
}

/// Fills the pixels whose centres lie within `radius` of `c` (pixel units).
fn disc(image: &mut ColorImage, c: [f32; 2], radius: f32, colour: Color32) {
    let [w, h] = image.size;
    let r2 = radius * radius;
    let y_lo = (c[1] - radius - 0.5).ceil().max(0.0) as usize;
    let y_hi = ((c[1] + radius - 0.5).floor() as isize).min(h as isize - 1);
    for y in y_lo as isize..=y_hi {
        let dy = y as f32 + 0.5 - c[1];
        let half = (r2 - dy * dy).max(0.0).sqrt();
        let x_lo = (c[0] - half - 0.5).ceil().max(0.0) as usize;
        let x_hi = ((c[0] + half - 0.5).floor() as isize).min(w as isize - 1);
        if x_hi < x_lo as isize {
            continue;
        }
        let row = y as usize * w;
        image.pixels[row + x_lo..=row + x_hi as usize].fill(colour);
    }
}

/// Fills the pixels whose centres lie inside the triangle `p` (pixel units, either winding).
fn triangle(image: &mut ColorImage, p: [[f32; 2]; 3], colour: Color32) {
    let [w, h] = image.size;
    let edge =
        |a: [f32; 2], b: [f32; 2], x: f32, y: f32| (b[0] - a[0]) * (y - a[1]) - (b[1] - a[1]) * (x - a[0]);
    let area = edge(p[0], p[1], p[2][0], p[2][1]);
    if area == 0.0 {
        return;
    }
    let (lo_x, hi_x) = (p[0][0].min(p[1][0]).min(p[2][0]), p[0][0].max(p[1][0]).max(p[2][0]));
    let (lo_y, hi_y) = (p[0][1].min(p[1][1]).min(p[2][1]), p[0][1].max(p[1][1]).max(p[2][1]));
    let x_lo = (lo_x - 0.5).ceil().max(0.0) as usize;
    let y_lo = (lo_y - 0.5).ceil().max(0.0) as usize;
    let x_hi = ((hi_x - 0.5).floor() as isize).min(w as isize - 1);
    let y_hi = ((hi_y - 0.5).floor() as isize).min(h as isize - 1);
    for y in y_lo as isize..=y_hi {
        let py = y as f32 + 0.5;
        for x in x_lo as isize..=x_hi {
            let px = x as f32 + 0.5;
            let e = [edge(p[1], p[2], px, py), edge(p[2], p[0], px, py), edge(p[0], p[1], px, py)];
            let inside = if area > 0.0 { e.iter().all(|&v| v >= 0.0) } else { e.iter().all(|&v| v <= 0.0) };
            if inside {
                image.pixels[y as usize * w + x as usize] = colour;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A disc of radius r covers about π r² pixels, and a unit square split in two triangles
    /// covers its area once, whichever way it winds (no gaps or double pixels on the diagonal).
    #[test]
    fn a_disc_and_a_square_cover_their_areas() {
        let mut img = ColorImage::filled([64, 64], Color32::TRANSPARENT);
        disc(&mut img, [32.0, 32.0], 10.0, Color32::RED);
        let n = img.pixels.iter().filter(|&&c| c == Color32::RED).count() as f64;
        assert!((n / (std::f64::consts::PI * 100.0) - 1.0).abs() < 0.03, "{n}");
        for corners in [
            [[4.0, 4.0], [24.0, 4.0], [24.0, 24.0], [4.0, 24.0]],
            [[4.0, 4.0], [4.0, 24.0], [24.0, 24.0], [24.0, 4.0]],
        ] {
            let mut img = ColorImage::filled([32, 32], Color32::TRANSPARENT);
            triangle(&mut img, [corners[0], corners[1], corners[2]], Color32::BLUE);
            triangle(&mut img, [corners[0], corners[2], corners[3]], Color32::BLUE);
            assert_eq!(img.pixels.iter().filter(|&&c| c == Color32::BLUE).count(), 400);
        }
    }
}
