//! Renders the live TUI to a PNG: runs the real app (engine thread and all) on ratatui's
//! `TestBackend`, presses the given keys, waits for the engine, and draws the buffer cell by cell
//! with its colours — text with DejaVu Sans Mono, box-drawing and braille cells as geometry.
//!
//! ```sh
//! cargo run --release --example screenshot -- --preset classroom --size 120x40 \
//!     --keys i,Up,Up --out screenshots/tui-classroom.png
//! ```
//! (`--reference DIR` gives the app another run's folder; after a `w` it waits for the what-if
//! sweep's cases.)
//! (`scripts/screenshot.sh` makes the README's pictures.)

use std::time::Duration;

use ab_glyph::{Font, FontRef, PxScale, ScaleFont, point};
use image::{Rgb, RgbImage};
use siloscope_solvers::scene::resolve_preset;
use siloscope_solvers::snapshot::Rung;
use siloscope_ui::ratatui::buffer::{Buffer, Cell};
use siloscope_ui::ratatui::crossterm::event::{Event, KeyCode, KeyEvent, KeyModifiers};
use siloscope_ui::ratatui::style::{Color, Modifier};
use siloscope_ui::tui::{App, handle, render_app};

const CELL_W: u32 = 10;
const CELL_H: u32 = 20;
const FONT_PX: f32 = 16.5;
const BG: [u8; 3] = [16, 20, 26];
const FG: [u8; 3] = [208, 208, 208];

fn rgb(c: Color, default: [u8; 3]) -> [u8; 3] {
    match c {
        Color::Reset => default,
        Color::Black => [0, 0, 0],
        Color::Red => [205, 49, 49],
        Color::Green => [13, 188, 121],
        Color::Yellow => [229, 229, 16],
        Color::Blue => [36, 114, 200],
        Color::Magenta => [188, 63, 188],
        Color::Cyan => [17, 168, 205],
        Color::Gray => [170, 170, 170],
        Color::DarkGray => [102, 102, 102],
        Color::LightRed => [241, 76, 76],
        Color::LightGreen => [35, 209, 139],
        Color::LightYellow => [245, 245, 67],
        Color::LightBlue => [59, 142, 234],
        Color::LightMagenta => [214, 112, 214],
        Color::LightCyan => [41, 184, 219],
        Color::White => [229, 229, 229],
        Color::Rgb(r, g, b) => [r, g, b],
        Color::Indexed(i) => [i, i, i],
    }
}

fn blend(img: &mut RgbImage, x: i32, y: i32, c: [u8; 3], a: f32) {
    if x < 0 || y < 0 || x as u32 >= img.width() || y as u32 >= img.height() || a <= 0.0 {
        return;
    }
    let p = img.get_pixel_mut(x as u32, y as u32);
    let a = a.min(1.0);
    for (ch, new) in p.0.iter_mut().zip(c) {
        *ch = (*ch as f32 * (1.0 - a) + new as f32 * a).round() as u8;
    }
}

fn fill(img: &mut RgbImage, x0: i32, y0: i32, w: i32, h: i32, c: [u8; 3], a: f32) {
    for y in y0..y0 + h {
        for x in x0..x0 + w {
            blend(img, x, y, c, a);
        }
    }
}

/// Arms of a box-drawing character: (left, right, up, down), 0 none, 1 light, 2 heavy.
fn box_arms(ch: char) -> Option<[u8; 4]> {
    Some(match ch {
        '─' => [1, 1, 0, 0],
        '━' => [2, 2, 0, 0],
        '│' => [0, 0, 1, 1],
        '┃' => [0, 0, 2, 2],
        '┌' => [0, 1, 0, 1],
        '┐' => [1, 0, 0, 1],
        '└' => [0, 1, 1, 0],
        '┘' => [1, 0, 1, 0],
        '├' => [0, 1, 1, 1],
        '┤' => [1, 0, 1, 1],
        '┬' => [1, 1, 0, 1],
        '┴' => [1, 1, 1, 0],
        '┼' => [1, 1, 1, 1],
        _ => return None,
    })
}

fn draw_box(img: &mut RgbImage, x0: i32, y0: i32, arms: [u8; 4], c: [u8; 3]) {
    let (w, h) = (CELL_W as i32, CELL_H as i32);
    let (cx, cy) = (x0 + w / 2, y0 + h / 2);
    let t = |k: u8| if k == 2 { 3 } else { 1 };
    let [l, r, u, d] = arms;
    if l > 0 {
        fill(img, x0, cy - t(l) / 2, w / 2 + 1, t(l), c, 1.0);
    }
    if r > 0 {
        fill(img, cx, cy - t(r) / 2, w - w / 2, t(r), c, 1.0);
    }
    if u > 0 {
        fill(img, cx - t(u) / 2, y0, t(u), h / 2 + 1, c, 1.0);
    }
    if d > 0 {
        fill(img, cx - t(d) / 2, cy, t(d), h - h / 2, c, 1.0);
    }
}

fn draw_braille(img: &mut RgbImage, x0: i32, y0: i32, bits: u32, c: [u8; 3]) {
    // Dot numbering: 1 2 3 7 down the left column, 4 5 6 8 down the right.
    const DOTS: [(i32, i32); 8] = [(0, 0), (0, 1), (0, 2), (1, 0), (1, 1), (1, 2), (0, 3), (1, 3)];
    for (k, (col, row)) in DOTS.iter().enumerate() {
        if bits & (1 << k) != 0 {
            let px = x0 + 2 + col * 5;
            let py = y0 + 2 + row * 5;
            fill(img, px, py, 3, 3, c, 1.0);
        }
    }
}

struct Fonts<'a> {
    regular: FontRef<'a>,
    bold: FontRef<'a>,
    fallback: FontRef<'a>,
}

fn draw_glyph(img: &mut RgbImage, fonts: &Fonts, x0: i32, y0: i32, ch: char, bold: bool, c: [u8; 3]) {
    let primary = if bold { &fonts.bold } else { &fonts.regular };
    let font = if primary.glyph_id(ch).0 != 0 { primary } else { &fonts.fallback };
    let scale = PxScale::from(FONT_PX);
    let scaled = font.as_scaled(scale);
    let baseline = y0 as f32 + (CELL_H as f32 - (scaled.ascent() - scaled.descent())) / 2.0 + scaled.ascent();
    let glyph = font.glyph_id(ch).with_scale_and_position(scale, point(x0 as f32, baseline));
    if let Some(outlined) = font.outline_glyph(glyph) {
        let b = outlined.px_bounds();
        outlined
            .draw(|gx, gy, cov| blend(img, b.min.x as i32 + gx as i32, b.min.y as i32 + gy as i32, c, cov));
    }
}

fn draw_cell(img: &mut RgbImage, fonts: &Fonts, x: u16, y: u16, cell: &Cell) {
    let (x0, y0) = ((x as u32 * CELL_W) as i32, (y as u32 * CELL_H) as i32);
    let mut fg = rgb(cell.fg, FG);
    let mut bg = rgb(cell.bg, BG);
    if cell.modifier.contains(Modifier::REVERSED) {
        std::mem::swap(&mut fg, &mut bg);
    }
    fill(img, x0, y0, CELL_W as i32, CELL_H as i32, bg, 1.0);
    let Some(ch) = cell.symbol().chars().next() else { return };
    let bold = cell.modifier.contains(Modifier::BOLD);
    match ch {
        ' ' => {}
        '\u{2800}'..='\u{28ff}' => draw_braille(img, x0, y0, ch as u32 - 0x2800, fg),
        '▒' => fill(img, x0, y0, CELL_W as i32, CELL_H as i32, fg, 0.5),
        '█' => fill(img, x0, y0, CELL_W as i32, CELL_H as i32, fg, 1.0),
        _ => match box_arms(ch) {
            Some(arms) => draw_box(img, x0, y0, arms, fg),
            None => draw_glyph(img, fonts, x0, y0, ch, bold, fg),
        },
    }
}

/// Draws a whole buffer as an image.
fn to_png(buf: &Buffer, fonts: &Fonts) -> RgbImage {
    let mut img =
        RgbImage::from_pixel(buf.area.width as u32 * CELL_W, buf.area.height as u32 * CELL_H, Rgb(BG));
    for y in 0..buf.area.height {
        for x in 0..buf.area.width {
            draw_cell(&mut img, fonts, x, y, &buf[(x, y)]);
        }
    }
    img
}

fn key(name: &str) -> Result<KeyCode, String> {
    Ok(match name {
        "Up" => KeyCode::Up,
        "Down" => KeyCode::Down,
        "Left" => KeyCode::Left,
        "Right" => KeyCode::Right,
        "Enter" => KeyCode::Enter,
        "Space" => KeyCode::Char(' '),
        s if s.chars().count() == 1 => KeyCode::Char(s.chars().next().unwrap()),
        s => return Err(format!("unknown key {s:?} (Up Down Left Right Enter Space or one character)")),
    })
}

fn main() -> Result<(), String> {
    let mut preset = "classroom".to_string();
    let mut rung = Rung::Analytic;
    let mut size = (120u16, 40u16);
    let mut keys = String::new();
    let mut out = "screenshots/tui.png".to_string();
    let mut run_s = 3.0_f64;
    let mut reference: Option<String> = None;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let mut val = || args.next().ok_or(format!("{a} needs a value"));
        match a.as_str() {
            "--preset" => preset = val()?,
            "--rung" | "--solver" => {
                rung = match val()?.as_str() {
                    "analytic" => Rung::Analytic,
                    "fem" => Rung::Fem,
                    "dem" => Rung::Dem,
                    s => return Err(format!("unknown solver {s}")),
                }
            }
            "--size" => {
                let v = val()?;
                let (w, h) = v.split_once('x').ok_or("--size WxH")?;
                size = (w.parse().map_err(|_| "bad width")?, h.parse().map_err(|_| "bad height")?);
            }
            "--keys" => keys = val()?,
            "--run-s" => run_s = val()?.parse().map_err(|_| "--run-s takes seconds".to_string())?,
            "--out" => out = val()?,
            "--reference" => reference = Some(val()?),
            _ => return Err(format!("unknown argument {a}")),
        }
    }
    let dir = "/usr/share/fonts/truetype/dejavu/";
    let read = |f: &str| std::fs::read(format!("{dir}{f}")).map_err(|e| format!("{dir}{f}: {e}"));
    let (regular, bold, fallback) =
        (read("DejaVuSansMono.ttf")?, read("DejaVuSansMono-Bold.ttf")?, read("DejaVuSans.ttf")?);
    let fonts = Fonts {
        regular: FontRef::try_from_slice(&regular).map_err(|e| e.to_string())?,
        bold: FontRef::try_from_slice(&bold).map_err(|e| e.to_string())?,
        fallback: FontRef::try_from_slice(&fallback).map_err(|e| e.to_string())?,
    };

    let scene = resolve_preset(&preset).map_err(|e| e.to_string())?;
    let mut app = App::new(scene, rung);
    app.size = size;
    if let Some(dir) = &reference {
        let run = siloscope_solvers::engine::RunCurves::read(std::path::Path::new(dir))
            .map_err(|e| format!("--reference {e}"))?;
        app.model.reference = Some(run);
    }
    app.model.wait_for_engine(Duration::from_secs(5));
    for k in keys.split(',').filter(|k| !k.is_empty()) {
        handle(&mut app, Event::Key(KeyEvent::new(key(k)?, KeyModifiers::NONE)));
    }
    app.model.wait_for_engine(Duration::from_secs(5));
    // A what-if sweep (`w`) fills its table as its cases finish: wait for them (at most five minutes).
    let t0 = std::time::Instant::now();
    while app.whatif.sweep.as_ref().is_some_and(|s| s.running()) && t0.elapsed() < Duration::from_secs(300) {
        std::thread::sleep(Duration::from_millis(20));
        app.poll_engine();
    }
    app.poll_engine();
    // Let a simulated rung run for a moment so the picture shows it live.
    if rung != Rung::Analytic {
        std::thread::sleep(Duration::from_secs_f64(run_s));
        app.poll_engine();
    }
    let buf = render_app(&app, size.0, size.1);
    let img = to_png(&buf, &fonts);
    img.save(&out).map_err(|e| format!("{out}: {e}"))?;
    println!("wrote {out} ({}×{} px)", img.width(), img.height());
    app.shutdown();
    Ok(())
}
