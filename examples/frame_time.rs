//! Frame time of the TUI while a simulated rung runs: a stand-in solver that keeps its thread busy
//! (it spins for its whole `advance` budget, as a real FEM/DEM step loop would) and shows a large
//! FEM-like mesh or DEM-like particle cloud whose speeds change every step. Draws `--frames` frames
//! on a `TestBackend` the way the terminal loop does (take the newest update, draw) and prints the
//! draw time. Until the FEM and DEM rungs land this is how the frame-time figure is measured:
//!
//! ```sh
//! cargo run --release --example frame_time -- --material mesh --size 120x40
//! cargo run --release --example frame_time -- --material particles --size 200x60
//! ```

use std::time::{Duration, Instant};

use siloscope_solvers::scene::{Scene, resolve_preset};
use siloscope_solvers::snapshot::{Material, ParticleDot, Rung, Snapshot, Stage, WallProfile, WallSample};
use siloscope_solvers::solver::{RunOptions, SetupError, Solver};
use siloscope_ui::ratatui::Terminal;
use siloscope_ui::ratatui::backend::TestBackend;
use siloscope_ui::tui::{App, draw};

struct Busy {
    scene: Scene,
    particles: bool,
    t: f64,
    steps: u64,
    base: Snapshot,
}

const NR: usize = 40;
const NZ: usize = 150;
const PARTICLES: usize = 20_000;

impl Busy {
    fn new(scene: &Scene, particles: bool) -> Busy {
        let mut base = Snapshot::empty(Rung::Fem, &scene.name);
        base.stage = Stage::Discharge;
        base.time_step_s = 1e-5;
        let g = &scene.geometry;
        base.wall_now = WallProfile {
            samples: (0..60)
                .map(|i| {
                    let z = g.surface_z() * i as f64 / 59.0;
                    WallSample {
                        z_m: z,
                        p_normal_pa: 1000.0 * (g.surface_z() - z),
                        p_shear_pa: 0.0,
                        slip_m_s: 0.0,
                    }
                })
                .collect(),
        };
        base.wall_filling = Some(base.wall_now.clone());
        base.wall_discharge_avg = Some(base.wall_now.clone());
        Busy { scene: scene.clone(), particles, t: 0.0, steps: 0, base }
    }
}

impl Solver for Busy {
    fn advance(&mut self, budget: Duration) {
        let t0 = Instant::now();
        let mut x = 0u64;
        while t0.elapsed() < budget {
            for i in 0..1000u64 {
                x = x.wrapping_mul(6364136223846793005).wrapping_add(i);
            }
            self.steps += 1;
        }
        std::hint::black_box(x);
        self.t += 1e-3;
    }
    fn snapshot(&self) -> Snapshot {
        let g = &self.scene.geometry;
        let mut s = self.base.clone();
        s.time_s = self.t;
        s.steps = self.steps;
        s.steps_per_s = 1e5;
        s.discharged_fraction = (self.t / 10.0).min(1.0);
        s.discharge_series = (0..200).map(|i| (i as f64 * self.t / 200.0, i as f64 * 0.01)).collect();
        let speed = |r: f64, z: f64| (1.0 - r / g.radius_m).max(0.0) * (1.0 + (z * 20.0 + self.t).sin());
        if self.particles {
            let mut dots = Vec::with_capacity(PARTICLES);
            let mut seed = 12345u64 + self.steps;
            let mut rnd = || {
                seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                (seed >> 11) as f64 / (1u64 << 53) as f64
            };
            while dots.len() < PARTICLES {
                let z = rnd() * g.surface_z();
                let r = rnd() * g.wall_radius_at(z);
                dots.push(ParticleDot { r_m: r, z_m: z, radius_m: 0.004, speed_m_s: speed(r, z) });
            }
            s.material = Material::Particles(dots);
        } else {
            let mut nodes = Vec::new();
            for iz in 0..=NZ {
                let z = g.surface_z() * iz as f64 / NZ as f64;
                for ir in 0..=NR {
                    nodes.push([g.wall_radius_at(z) * ir as f64 / NR as f64, z]);
                }
            }
            let mut quads = Vec::new();
            let mut speeds = Vec::new();
            for iz in 0..NZ {
                for ir in 0..NR {
                    let a = (iz * (NR + 1) + ir) as u32;
                    let b = a + (NR + 1) as u32;
                    quads.push([a, a + 1, b + 1, b]);
                    let n = nodes[a as usize];
                    speeds.push(speed(n[0], n[1]));
                }
            }
            s.material = Material::Mesh { nodes, quads, speed_m_s: speeds };
        }
        s
    }
    fn finished(&self) -> bool {
        false
    }
}

fn mesh_factory(_: Rung, scene: &Scene, _: &RunOptions) -> Result<Box<dyn Solver>, SetupError> {
    Ok(Box::new(Busy::new(scene, false)))
}

fn particle_factory(_: Rung, scene: &Scene, _: &RunOptions) -> Result<Box<dyn Solver>, SetupError> {
    Ok(Box::new(Busy::new(scene, true)))
}

fn main() -> Result<(), String> {
    let mut particles = false;
    let mut size = (120u16, 40u16);
    let mut frames = 60;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let v = args.next().ok_or(format!("{a} needs a value"))?;
        match a.as_str() {
            "--material" => particles = v == "particles",
            "--size" => {
                let (w, h) = v.split_once('x').ok_or("--size WxH")?;
                size = (w.parse().map_err(|_| "bad width")?, h.parse().map_err(|_| "bad height")?);
            }
            "--frames" => frames = v.parse().map_err(|_| "bad frame count")?,
            _ => return Err(format!("unknown argument {a}")),
        }
    }
    let scene = resolve_preset("classroom").map_err(|e| e.to_string())?;
    let factory = if particles { particle_factory } else { mesh_factory };
    let mut app = App::with_factory(scene, Rung::Fem, factory);
    app.size = size;
    app.model.wait_for_engine(Duration::from_secs(5));
    let mut terminal = Terminal::new(TestBackend::new(size.0, size.1)).map_err(|e| e.to_string())?;
    let mut times = Vec::new();
    for _ in 0..frames {
        std::thread::sleep(Duration::from_millis(33));
        let t0 = Instant::now();
        app.poll_engine();
        terminal.draw(|f| draw(f, &app)).map_err(|e| e.to_string())?;
        times.push(t0.elapsed().as_secs_f64() * 1e3);
    }
    times.sort_by(f64::total_cmp);
    let mean = times.iter().sum::<f64>() / times.len() as f64;
    println!(
        "{} ({}), {}x{}: frame time mean {mean:.2} ms, median {:.2} ms, p90 {:.2} ms, max {:.2} ms over {frames} frames",
        if particles { "particles" } else { "mesh" },
        if particles { format!("{PARTICLES} dots") } else { format!("{} quads", NR * NZ) },
        size.0,
        size.1,
        times[times.len() / 2],
        times[times.len() * 9 / 10],
        times[times.len() - 1],
    );
    app.shutdown();
    Ok(())
}
