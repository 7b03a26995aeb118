//! The silo view: walls, hopper, outlet and insert to scale on a braille canvas; the material
//! (FEM mesh or DEM particles coloured by speed, or the analytic zones; during a FEM discharge the
//! left half shows the tracers' layers instead, the flow pattern); the flow channel boundary;
//! the stagnant zone shaded; the measurement levels marked and named. A full cross-section: the
//! axisymmetric (r, z) fields are mirrored about the axis.

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::style::{Color, Style, Stylize};
use ratatui::symbols::Marker;
use ratatui::text::Line as TextLine;
use ratatui::widgets::Block;
use ratatui::widgets::canvas::{Canvas, Context, Line, Points};
use siloscope_solvers::scene::Geometry;
use siloscope_solvers::snapshot::Material;

use super::app::App;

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

fn draw_material(ctx: &mut Context, app: &App, flow_channel: &[[f64; 2]], s: f64) {
    let g = &app.scene.geometry;
    let material = app.current_update().map(|u| &u.snapshot.material);
    match material {
        Some(Material::Particles(dots)) => {
            let v_max = dots.iter().map(|d| d.speed_m_s).fold(0.0, f64::max);
            let mut bins: Vec<Vec<(f64, f64)>> = vec![Vec::new(); SPEED.len()];
            for d in dots {
                let b = &mut bins[speed_bin(d.speed_m_s, v_max)];
                b.push((d.r_m, d.z_m));
                b.push((-d.r_m, d.z_m));
            }
            for (pts, c) in bins.iter().zip(SPEED) {
                ctx.draw(&Points::new(pts, c));
            }
        }
        Some(Material::Mesh { nodes, quads, speed_m_s }) => {
            // during a discharge the left half shows the tracers' layers (the flow pattern),
            // the right half the speed
            let tracers = app.current_update().map(|u| u.snapshot.tracers.as_slice()).unwrap_or(&[]);
            let mirror = tracers.is_empty();
            if !mirror {
                let mut bands: [Vec<(f64, f64)>; 2] = [Vec::new(), Vec::new()];
                for t in tracers {
                    bands[usize::from(t.band % 2)].push((-t.r_m, t.z_m));
                }
                for (pts, c) in bands.iter().zip(TRACER_BANDS) {
                    ctx.draw(&Points::new(pts, c));
                }
            }
            let v_max = speed_m_s.iter().copied().filter(|v| v.is_finite()).fold(0.0, f64::max);
            let node = |i: u32| nodes.get(i as usize).copied().unwrap_or([0.0, 0.0]);
            // Edges where a quad spans a few dots; its centre dot where the mesh is finer than that.
            let area_dots = 2.0 * g.radius_m * g.surface_z() / (s * s);
            if (quads.len() as f64) * 12.0 <= area_dots {
                for (q, v) in quads.iter().zip(speed_m_s) {
                    let c = SPEED[speed_bin(*v, v_max)];
                    for k in 0..4 {
                        let (a, b) = (node(q[k]), node(q[(k + 1) % 4]));
                        if mirror {
                            mirrored_line(ctx, a, b, c);
                        } else {
                            ctx.draw(&Line::new(a[0], a[1], b[0], b[1], c));
                        }
                    }
                }
            } else {
                let mut bins: Vec<Vec<(f64, f64)>> = vec![Vec::new(); SPEED.len()];
                for (q, v) in quads.iter().zip(speed_m_s) {
                    let c = q.iter().map(|&i| node(i)).fold([0.0, 0.0], |a, p| [a[0] + p[0], a[1] + p[1]]);
                    let b = &mut bins[speed_bin(*v, v_max)];
                    b.push((0.25 * c[0], 0.25 * c[1]));
                    if mirror {
                        b.push((-0.25 * c[0], 0.25 * c[1]));
                    }
                }
                for (pts, c) in bins.iter().zip(SPEED) {
                    ctx.draw(&Points::new(pts, c));
                }
            }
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
pub fn draw_silo(frame: &mut Frame, area: Rect, app: &App) {
    let g = &app.scene.geometry;
    let title = format!(" silo {:.2} × {:.2} m ", g.diameter(), g.top_z());
    let block = Block::bordered().title(title).title_bottom(TextLine::from(vec![
        " ".into(),
        "━".fg(CHANNEL),
        " channel ".into(),
        "▒".fg(STAGNANT),
        " stagnant ".into(),
    ]));
    let inner = block.inner(area);
    let (xb, yb, s) = view_bounds(g, inner);
    // The simulated flow channel when the run has one, else the analytic one.
    let sim = app.current_update().map(|u| &u.snapshot.flow_channel).filter(|f| f.len() >= 2);
    let channel: Vec<[f64; 2]> = sim.cloned().unwrap_or_else(|| app.curves.flow_channel.clone());
    let canvas =
        Canvas::default().block(block).marker(Marker::Braille).x_bounds(xb).y_bounds(yb).paint(|ctx| {
            draw_material(ctx, app, &channel, s);
            ctx.layer();
            for w in channel.windows(2) {
                mirrored_line(ctx, w[0], w[1], CHANNEL);
            }
            ctx.layer();
            draw_walls(ctx, g);
            draw_insert(ctx, g);
            ctx.layer();
            for l in &app.scene.levels {
                let r = g.wall_radius_at(l.z_m);
                ctx.draw(&Line::new(r, l.z_m, r + 3.0 * s, l.z_m, LEVEL));
                ctx.print(r + 4.0 * s, l.z_m, TextLine::styled(l.name.clone(), Style::new().fg(LEVEL)));
            }
        });
    frame.render_widget(canvas, area);
}
