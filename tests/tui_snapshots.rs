//! Snapshot tests of the terminal UI on the analytic rung (deterministic: no wall-clock figures are
//! drawn there): the layout at 80×24 and 120×40, the help overlay, the too-small message, and the
//! preset picker. Accept new snapshots with `INSTA_UPDATE=always cargo test --test tui_snapshots`.

use std::time::Duration;

use siloscope_solvers::scene::resolve_preset;
use siloscope_solvers::snapshot::Rung;
use siloscope_ui::ratatui::crossterm::event::{Event, KeyCode, KeyEvent, KeyModifiers};
use siloscope_ui::tui::{App, Overlay, buffer_text, handle, render_app};

fn classroom_app() -> App {
    let mut app = App::new(resolve_preset("classroom").unwrap(), Rung::Analytic);
    assert!(app.model.wait_for_engine(Duration::from_secs(5)), "the analytic engine answers");
    app
}

fn key(code: KeyCode) -> Event {
    Event::Key(KeyEvent::new(code, KeyModifiers::NONE))
}

#[test]
fn layout_80x24_analytic() {
    let app = classroom_app();
    insta::assert_snapshot!("layout_80x24", buffer_text(&render_app(&app, 80, 24)));
}

#[test]
fn layout_120x40_analytic() {
    let app = classroom_app();
    insta::assert_snapshot!("layout_120x40", buffer_text(&render_app(&app, 120, 40)));
}

#[test]
fn layout_120x40_with_insert() {
    let mut app = classroom_app();
    handle(&mut app, key(KeyCode::Char('i')));
    assert!(app.model.scene.geometry.insert.is_some());
    assert!(app.model.wait_for_engine(Duration::from_secs(5)));
    insta::assert_snapshot!("layout_120x40_insert", buffer_text(&render_app(&app, 120, 40)));
}

#[test]
fn help_overlay() {
    let mut app = classroom_app();
    handle(&mut app, key(KeyCode::Char('?')));
    assert_eq!(app.overlay, Overlay::Help);
    insta::assert_snapshot!("help_80x24", buffer_text(&render_app(&app, 80, 24)));
    handle(&mut app, key(KeyCode::Char('x')));
    assert_eq!(app.overlay, Overlay::None, "any key closes the help");
}

#[test]
fn too_small_says_enlarge() {
    let app = classroom_app();
    let text = buffer_text(&render_app(&app, 60, 20));
    assert!(text.contains("enlarge the terminal"));
    insta::assert_snapshot!("too_small_60x20", text);
    // Tiny and degenerate sizes draw without panicking.
    for (w, h) in [(1, 1), (79, 24), (80, 23), (10, 3), (0, 0)] {
        let _ = render_app(&app, w, h);
    }
}

#[test]
fn follows_resizes() {
    let mut app = classroom_app();
    handle(&mut app, Event::Resize(100, 30));
    assert_eq!(app.size, (100, 30));
    for (w, h) in [(80, 24), (100, 30), (160, 50), (250, 80)] {
        let text = buffer_text(&render_app(&app, w, h));
        assert_eq!(text.lines().count(), h as usize);
        assert!(text.contains("wall pressure") || text.contains("wall normal pressure"), "{w}x{h}");
        assert!(text.contains("classroom"), "{w}x{h}");
    }
}

/// During a FEM discharge the silo view's left half shows the tracers' layers and the right half
/// the mesh coloured by speed; before, both halves mirrored the mesh. A snapshot with a mesh of
/// one quad and tracers of both colours: the tracers' colours appear only left of the axis, the
/// speed colour only right of it.
#[test]
fn the_tracer_layers_fill_the_left_half_of_the_silo() {
    use siloscope_solvers::snapshot::{Material, TracerDot};
    use siloscope_ui::ratatui::style::Color;
    let mut app = classroom_app();
    let u = app.model.update.as_mut().expect("an update");
    u.snapshot.material = Material::Mesh {
        nodes: vec![[0.02, 0.2], [0.08, 0.2], [0.08, 0.3], [0.02, 0.3]],
        quads: vec![[0, 1, 2, 3]],
        speed_m_s: vec![0.1],
    };
    // one band's colour only, so that the walls are the only white there
    u.snapshot.tracers =
        (0..40).map(|k| TracerDot { r_m: 0.01 + 0.002 * k as f64, z_m: 0.25, band: 1, id: k }).collect();
    let buf = render_app(&app, 120, 40);
    // the silo panel's walls: the two columns (left of the charts) white in the most rows
    let white = |x: u16| (0..buf.area.height).filter(|&y| buf[(x, y)].fg == Color::White).count();
    let mut cols: Vec<u16> = (0..60).collect();
    cols.sort_by_key(|&x| std::cmp::Reverse(white(x)));
    let (left, right) = (cols[0].min(cols[1]), cols[0].max(cols[1]));
    let axis = (left + right) / 2;
    let walls = [left, right];
    let mut seen = (0, 0, 0);
    for y in 0..buf.area.height {
        for x in walls[0] + 1..walls[1] {
            match buf[(x, y)].fg {
                Color::LightRed if x < axis => seen.0 += 1,
                Color::LightRed => panic!("a tracer right of the axis at ({x}, {y})"),
                Color::Red if y < 30 && x > axis => seen.1 += 1,
                Color::Red if y < 30 => seen.2 += 1,
                _ => {}
            }
        }
    }
    assert!(seen.0 > 0, "no tracers drawn");
    assert!(seen.1 > 0 && seen.2 == 0, "the mesh's speed colour left {} / right {}", seen.2, seen.1);
}

/// A solver that holds one fixed discharge state per rung (a mesh for the FEM, particles for the
/// DEM, wall profiles a fixed multiple of Janssen's), so that a side-by-side frame is the same on
/// every machine; it never advances.
struct Frozen {
    snapshot: siloscope_solvers::snapshot::Snapshot,
}

impl siloscope_solvers::solver::Solver for Frozen {
    fn advance(&mut self, budget: Duration) {
        std::thread::sleep(budget);
    }
    fn snapshot(&self) -> siloscope_solvers::snapshot::Snapshot {
        self.snapshot.clone()
    }
    fn finished(&self) -> bool {
        false
    }
}

fn frozen(
    rung: Rung,
    scene: &siloscope_solvers::scene::Scene,
    _: &siloscope_solvers::solver::RunOptions,
) -> Result<Box<dyn siloscope_solvers::solver::Solver>, siloscope_solvers::solver::SetupError> {
    use siloscope_solvers::snapshot::{Material, ParticleDot, Snapshot, Stage, WallProfile, WallSample};
    let g = &scene.geometry;
    let curves = siloscope_ui::tui::Curves::of(scene);
    let (fill, avg) = if rung == Rung::Dem { (1.1, 1.4) } else { (0.95, 1.2) };
    let profile = |f: f64| WallProfile {
        samples: curves
            .janssen
            .iter()
            .step_by(8)
            .map(|&(p, z)| WallSample { z_m: z, p_normal_pa: 1e3 * f * p, p_shear_pa: 0.0, slip_m_s: 0.0 })
            .collect(),
    };
    let mut s = Snapshot::empty(rung, &scene.name);
    s.stage = Stage::Discharge;
    s.time_s = if rung == Rung::Dem { 1.25 } else { 2.5 };
    s.steps = 1000;
    s.discharged_fraction = 0.3;
    s.wall_now = profile(avg);
    s.wall_filling = Some(profile(fill));
    s.wall_discharge_avg = Some(profile(avg));
    s.discharge_series = (0..=10).map(|i| (0.1 * i as f64 * s.time_s, 0.4 * i as f64)).collect();
    s.flow_channel = vec![[0.3 * g.radius_m, 0.0], [0.8 * g.radius_m, g.surface_z()]];
    let speed = |r: f64| 0.2 * (1.0 - r / g.radius_m);
    s.material = if rung == Rung::Dem {
        let mut dots = Vec::new();
        for iz in 0..30 {
            let z = g.surface_z() * (iz as f64 + 0.5) / 30.0;
            for ir in 0..10 {
                let r = g.wall_radius_at(z) * (ir as f64 + 0.5) / 10.0;
                dots.push(ParticleDot { r_m: r, z_m: z, radius_m: 0.004, speed_m_s: speed(r) });
            }
        }
        Material::Particles(dots)
    } else {
        let (nr, nz) = (6, 12);
        let mut nodes = Vec::new();
        for iz in 0..=nz {
            let z = g.surface_z() * iz as f64 / nz as f64;
            nodes.extend((0..=nr).map(|ir| [g.wall_radius_at(z) * ir as f64 / nr as f64, z]));
        }
        let (mut quads, mut speeds) = (Vec::new(), Vec::new());
        for iz in 0..nz {
            for ir in 0..nr {
                let a = (iz * (nr + 1) + ir) as u32;
                let b = a + nr as u32 + 1;
                quads.push([a, a + 1, b + 1, b]);
                speeds.push(speed(nodes[a as usize][0]));
            }
        }
        Material::Mesh { nodes, quads, speed_m_s: speeds }
    };
    Ok(Box::new(Frozen { snapshot: s }))
}

/// `--rung fem --compare dem` (the key `c`): the silo view shows the FEM left of the axis and the
/// DEM right, the pressure chart both runs' filling and discharge profiles with the theory, the
/// mass-out chart both curves, the status line both runs; frozen solvers keep it the same on
/// every machine.
#[test]
fn layout_140x40_fem_and_dem_side_by_side() {
    let mut app = App::with_factory(resolve_preset("classroom").unwrap(), Rung::Fem, frozen);
    handle(&mut app, key(KeyCode::Char('c')));
    assert_eq!(app.model.companion.as_ref().map(|c| c.rung), Some(Rung::Dem));
    assert!(app.model.wait_for_engine(Duration::from_secs(5)), "both engines answer");
    app.model.note = None;
    let text = buffer_text(&render_app(&app, 140, 40));
    for label in ["fem ◂", "▸ dem", "fem fill", "fem avg", "dem fill", "dem avg", "━fem", "━dem"] {
        assert!(text.contains(label), "{label} missing:\n{text}");
    }
    insta::assert_snapshot!("layout_140x40_compare", text);
}
