//! The silo view: walls, hopper, outlet and insert to scale on a braille canvas; the material
//! (FEM mesh or DEM particles coloured by speed, or the analytic zones; during a FEM discharge the
//! left half shows the tracers' layers instead, the flow pattern); the flow channel boundary;
//! the stagnant zone shaded; the measurement levels marked and named. A full cross-section: the
//! axisymmetric (r, z) fields are mirrored about the axis. Side by side (`--compare`), the lower
//! rung's run fills the left half and the higher's the right (the FEM left, the DEM right), each
//! with its own flow channel, on one speed scale.

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::style::{Color, Style, Stylize};
use ratatui::symbols::Marker;
use ratatui::text::Line as TextLine;
use ratatui::widgets::Block;
use ratatui::widgets::canvas::{Canvas, Context, Line, Points};
use siloscope_solvers::engine::Update;
use siloscope_solvers::scene::Geometry;
use siloscope_solvers::snapshot::{Material, ParticleDot, Rung};

use crate::model::Model;

use super::theme::{CHANNEL, FLOWING, INSERT, LEVEL, OUTLET, SPEED, STAGNANT, TRACER_BANDS, WALL};

/// Canvas bounds that draw the silo to scale in `inner` (a braille dot is about square), with room
/// on the right for the level names. Returns (x bounds, y bounds, metres per dot).
pub fn view_bounds(g: &Geometry, inner: Rect) -> ([f64; 2], [f64; 2], f64) {
    let dots_x = (2 * inner.width.max(1)) as f64;
    let dots_y = (4 * inner.height.max(1)) as f64;
    let label_dots = 8.0;
    let half = 1.04 * g.radius_m;
    let height = 1.06 * g.top_z();
    let s = (2.0 * half / (dots_x - label_dots).max(4.0)).max(height / dots_y);
    let extra = dots_x * s - 2.0 * half - label_dots * s;
    let x0 = -half - 0.5 * extra.max(0.0);
    let y0 = -0.03 * g.top_z();
    ([x0, x0 + dots_x * s], [y0, y0 + dots_y * s], s)
}

/// Radius of a polyline (r, z), ordered by z, at height z; None above its top or below its bottom.
pub fn polyline_r_at(line: &[[f64; 2]], z: f64) -> Option<f64> {
    line.windows(2).find(|w| z >= w[0][1] && z <= w[1][1]).map(|w| {
        let dz = w[1][1] - w[0][1];
        if dz.abs() < 1e-12 { w[1][0] } else { w[0][0] + (w[1][0] - w[0][0]) * (z - w[0][1]) / dz }
    })
}

/// Half-width of the insert at height z, m (0 outside it).
fn insert_r_at(g: &Geometry, z: f64) -> f64 {
    g.insert.as_ref().map_or(0.0, |i| i.radius_at(z))
}

fn mirrored_line(ctx: &mut Context, a: [f64; 2], b: [f64; 2], color: Color) {
    ctx.draw(&Line::new(a[0], a[1], b[0], b[1], color));
    ctx.draw(&Line::new(-a[0], a[1], -b[0], b[1], color));
}

fn speed_bin(v: f64, v_max: f64) -> usize {
    if v_max.is_nan() || v_max <= 0.0 || !v.is_finite() {
        return 0;
    }
    ((v / v_max * SPEED.len() as f64) as usize).min(SPEED.len() - 1)
}

/// Draws the DEM's particles on the given sides of the axis (−1 left, +1 right), coloured by
/// speed against `v_max`.
fn draw_particles(ctx: &mut Context, dots: &[ParticleDot], v_max: f64, sides: &[f64]) {
    let mut bins: Vec<Vec<(f64, f64)>> = vec![Vec::new(); SPEED.len()];
    for d in dots {
        let b = &mut bins[speed_bin(d.speed_m_s, v_max)];
        for side in sides {
            b.push((side * d.r_m, d.z_m));
        }
    }
    for (pts, c) in bins.iter().zip(SPEED) {
        ctx.draw(&Points::new(pts, c));
    }
}

/// Draws the FEM's mesh on the given sides of the axis, coloured by speed against `v_max`:
/// its edges where a quad spans a few dots, its centre dot where the mesh is finer than that.
fn draw_mesh(
    ctx: &mut Context,
    (nodes, quads, speed_m_s): (&[[f64; 2]], &[[u32; 4]], &[f64]),
    v_max: f64,
    sides: &[f64],
    g: &Geometry,
    s: f64,
) {
    let node = |i: u32| nodes.get(i as usize).copied().unwrap_or([0.0, 0.0]);
    let area_dots = 2.0 * g.radius_m * g.surface_z() / (s * s);
    if (quads.len() as f64) * 12.0 <= area_dots {
        for (q, v) in quads.iter().zip(speed_m_s) {
            let c = SPEED[speed_bin(*v, v_max)];
            for k in 0..4 {
                let (a, b) = (node(q[k]), node(q[(k + 1) % 4]));
                for side in sides {
                    ctx.draw(&Line::new(side * a[0], a[1], side * b[0], b[1], c));
                }
            }
        }
    } else {
        let mut bins: Vec<Vec<(f64, f64)>> = vec![Vec::new(); SPEED.len()];
        for (q, v) in quads.iter().zip(speed_m_s) {
            let c = q.iter().map(|&i| node(i)).fold([0.0, 0.0], |a, p| [a[0] + p[0], a[1] + p[1]]);
            let b = &mut bins[speed_bin(*v, v_max)];
            for side in sides {
                b.push((side * 0.25 * c[0], 0.25 * c[1]));
            }
        }
        for (pts, c) in bins.iter().zip(SPEED) {
            ctx.draw(&Points::new(pts, c));
        }
    }
}

/// Side by side: the lower rung's material left of the axis, the higher's right, on one speed
/// scale so that their colours compare.
fn draw_sides(ctx: &mut Context, sides: &[(Rung, Option<&Update>); 2], g: &Geometry, s: f64) {
    let materials: Vec<Option<&Material>> =
        sides.iter().map(|(_, u)| u.map(|u| &u.snapshot.material)).collect();
    let v_max = materials.iter().flatten().map(|m| m.speed_max()).fold(0.0, f64::max);
    for (m, side) in materials.iter().zip([-1.0, 1.0]) {
        match m {
            Some(Material::Particles(dots)) => draw_particles(ctx, dots, v_max, &[side]),
            Some(Material::Mesh { nodes, quads, speed_m_s }) => {
                draw_mesh(ctx, (nodes, quads, speed_m_s), v_max, &[side], g, s)
            }
            _ => {}
        }
    }
}

fn draw_material(ctx: &mut Context, model: &Model, flow_channel: &[[f64; 2]], s: f64) {
    let g = &model.scene.geometry;
    if let Some(sides) = model.sides() {
        return draw_sides(ctx, &sides, g, s);
    }
    let material = model.current_update().map(|u| &u.snapshot.material);
    match material {
        Some(m @ Material::Particles(dots)) => draw_particles(ctx, dots, m.speed_max(), &[-1.0, 1.0]),
        Some(m @ Material::Mesh { nodes, quads, speed_m_s }) => {
            // during a discharge the left half shows the tracers' layers (the flow pattern),
            // the right half the speed
            let tracers = model.current_update().map(|u| u.snapshot.tracers.as_slice()).unwrap_or(&[]);
            if !tracers.is_empty() {
                let mut bands: [Vec<(f64, f64)>; 2] = [Vec::new(), Vec::new()];
                for t in tracers {
                    bands[usize::from(t.band % 2)].push((-t.r_m, t.z_m));
                }
                for (pts, c) in bands.iter().zip(TRACER_BANDS) {
                    ctx.draw(&Points::new(pts, c));
                }
            }
            let sides: &[f64] = if tracers.is_empty() { &[-1.0, 1.0] } else { &[1.0] };
            draw_mesh(ctx, (nodes, quads, speed_m_s), m.speed_max(), sides, g, s);
        }
        _ => {
            // The analytic zones: stagnant solid shaded densely, flowing solid sparsely.
            let mut stagnant = Vec::new();
            let mut flowing = Vec::new();
            let surface = g.surface_z();
            let nz = (surface / s).ceil() as i64;
            let nr = (g.radius_m / s).ceil() as i64;
            for iz in 0..=nz {
                let z = (iz as f64 + 0.5) * s;
                if z > surface {
                    break;
                }
                let wall = g.wall_radius_at(z);
                let fcb = polyline_r_at(flow_channel, z);
                let ins = insert_r_at(g, z);
                for ir in 0..nr {
                    let r = (ir as f64 + 0.5) * s;
                    if r >= wall - 0.5 * s || r <= ins {
                        continue;
                    }
                    let is_stagnant = fcb.is_some_and(|f| r > f);
                    if is_stagnant && (ir + iz) % 2 == 0 {
                        stagnant.push((r, z));
                        stagnant.push((-r, z));
                    } else if !is_stagnant && ir % 3 == 0 && iz % 3 == 0 {
                        flowing.push((r, z));
                        flowing.push((-r, z));
                    }
                }
            }
            ctx.draw(&Points::new(&stagnant, STAGNANT));
            ctx.draw(&Points::new(&flowing, FLOWING));
        }
    }
}

fn draw_walls(ctx: &mut Context, g: &Geometry) {
    let r = g.radius_m;
    let r_o = 0.5 * g.outlet_diameter();
    let zt = g.transition_z();
    let top = g.top_z();
    mirrored_line(ctx, [r, zt], [r, top], WALL);
    if zt > 0.0 {
        mirrored_line(ctx, [r_o, 0.0], [r, zt], WALL);
    } else {
        mirrored_line(ctx, [r_o, 0.0], [r, 0.0], WALL);
    }
    // The outlet, and the solid surface.
    ctx.draw(&Line::new(-r_o, 0.0, r_o, 0.0, OUTLET));
    let surf = g.surface_z();
    ctx.draw(&Line::new(-r, surf, r, surf, FLOWING));
}

fn draw_insert(ctx: &mut Context, g: &Geometry) {
    let Some(i) = &g.insert else { return };
    let r = i.radius();
    mirrored_line(ctx, [r, i.height_m], [0.0, i.tip_z()], INSERT);
    match i.lower_cone() {
        None => ctx.draw(&Line::new(-r, i.height_m, r, i.height_m, INSERT)),
        Some(c) => {
            mirrored_line(ctx, [r, i.height_m], [c.radius_m, c.bottom_z], INSERT);
            ctx.draw(&Line::new(-c.radius_m, c.bottom_z, c.radius_m, c.bottom_z, INSERT));
        }
    }
}

/// Draws the silo view into `area`.
pub fn draw_silo(frame: &mut Frame, area: Rect, model: &Model) {
    let g = &model.scene.geometry;
    let sides = model.sides();
    let title = match &sides {
        Some([(l, _), (r, _)]) => {
            format!(" {} ◂ silo {:.2} × {:.2} m ▸ {} ", l.name(), g.diameter(), g.top_z(), r.name())
        }
        None => format!(" silo {:.2} × {:.2} m ", g.diameter(), g.top_z()),
    };
    let block = Block::bordered().title(title).title_bottom(TextLine::from(vec![
        " ".into(),
        "━".fg(CHANNEL),
        " channel ".into(),
        "▒".fg(STAGNANT),
        " stagnant ".into(),
    ]));
    let inner = block.inner(area);
    let (xb, yb, s) = view_bounds(g, inner);
    // The simulated flow channel when the run has one, else the analytic one; side by side, each
    // half its own run's.
    let channel_of = |u: Option<&Update>| -> Vec<[f64; 2]> {
        u.map(|u| &u.snapshot.flow_channel)
            .filter(|f| f.len() >= 2)
            .cloned()
            .unwrap_or_else(|| model.curves.flow_channel.clone())
    };
    let channels: [Vec<[f64; 2]>; 2] = match &sides {
        Some([(_, l), (_, r)]) => [channel_of(*l), channel_of(*r)],
        None => {
            let c = channel_of(model.current_update());
            [c.clone(), c]
        }
    };
    let channel = &channels[1];
    let canvas =
        Canvas::default().block(block).marker(Marker::Braille).x_bounds(xb).y_bounds(yb).paint(|ctx| {
            draw_material(ctx, model, channel, s);
            ctx.layer();
            for (c, side) in channels.iter().zip([-1.0, 1.0]) {
                // a channel that reaches the wall is drawn along it (a probe's band edge may lie
                // beyond a hopper's sloping wall)
                let r = |p: [f64; 2]| side * p[0].min(g.wall_radius_at(p[1]));
                for w in c.windows(2) {
                    ctx.draw(&Line::new(r(w[0]), w[0][1], r(w[1]), w[1][1], CHANNEL));
                }
            }
            ctx.layer();
            draw_walls(ctx, g);
            draw_insert(ctx, g);
            ctx.layer();
            for l in &model.scene.levels {
                let r = g.wall_radius_at(l.z_m);
                ctx.draw(&Line::new(r, l.z_m, r + 3.0 * s, l.z_m, LEVEL));
                ctx.print(r + 4.0 * s, l.z_m, TextLine::styled(l.name.clone(), Style::new().fg(LEVEL)));
            }
        });
    frame.render_widget(canvas, area);
}
