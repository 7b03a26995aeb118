//! Long DEM runs for validation: rate, bulk density, overlap and timings of a preset.
//!
//! `cargo run --release -p siloscope-solvers --example dem_validate -- PRESET [--sector DEG]
//!  [--resolution coarse|medium|fine] [--cg F] [--until F] [--threads N] [--series FILE] [--max-time S]`

use std::time::{Duration, Instant};

use siloscope_solvers::analytic::discharge_rate::{STAGNANT_ANGLE_DEG, beverloo, rose_tanaka};
use siloscope_solvers::dem::DemSolver;
use siloscope_solvers::engine::{RunOptions, Solver};
use siloscope_solvers::scene::{Resolution, resolve_preset};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let get = |flag: &str| args.iter().position(|a| a == flag).map(|i| args[i + 1].clone());
    let preset = args.first().cloned().unwrap_or_else(|| "classroom".into());
    let mut scene = match resolve_preset(&preset) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(2);
        }
    };
    if let Some(s) = get("--sector") {
        scene.numerics.sector_angle_deg = Some(s.parse().unwrap());
    }
    if let Some(f) = get("--cg") {
        scene.numerics.coarse_grain_factor = Some(f.parse().unwrap());
    }
    if let Some(d) = get("--outlet") {
        let d: f64 = d.parse().unwrap();
        match &mut scene.geometry.bottom {
            siloscope_solvers::scene::Bottom::Hopper { outlet_diameter_m, .. }
            | siloscope_solvers::scene::Bottom::Flat { outlet_diameter_m } => *outlet_diameter_m = d,
        }
    }
    let resolution = get("--resolution").map(|r| match r.as_str() {
        "fine" => Resolution::Fine,
        "medium" => Resolution::Medium,
        _ => Resolution::Coarse,
    });
    let until: f64 = get("--until").map(|u| u.parse().unwrap()).unwrap_or(0.85);
    let max_time: f64 = get("--max-time").map(|u| u.parse().unwrap()).unwrap_or(60.0);
    if let Some(t) = get("--threads") {
        rayon::ThreadPoolBuilder::new().num_threads(t.parse().unwrap()).build_global().unwrap();
    }
    let opts = RunOptions { resolution, until_fraction: until, discharge_time_s: None };
    let t0 = Instant::now();
    let mut dem = match DemSolver::new(&scene, &opts) {
        Ok(d) => d,
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(2);
        }
    };
    let setup = dem.setup().clone();
    println!(
        "preset {} | bodies {} (sector {:.0}°, full silo {:.0}) | cg {:.2} | d_eq {:.2} mm | dt {:.3e} s = {:.1} % Rayleigh | threads {}",
        scene.name,
        setup.count,
        360.0 * setup.sector_fraction,
        setup.count as f64 / setup.sector_fraction,
        setup.coarse_grain,
        1e3 * setup.particle_diameter_m,
        setup.params.dt,
        100.0 * setup.params.dt / setup.rayleigh_time_s,
        rayon::current_num_threads()
    );
    println!("setup (filling volume) {:.2} s", t0.elapsed().as_secs_f64());
    // --bench T: time the first T s of simulated discharge (after filling and storage).
    if let Some(window) = get("--bench").map(|b| b.parse::<f64>().unwrap()) {
        while !dem.finished() && dem.stage() != siloscope_solvers::engine::Stage::Discharge {
            dem.step();
        }
        let t_start = dem.system().time;
        let (s0, wall0) = (dem.system().steps, Instant::now());
        let mut psteps = 0.0;
        while !dem.finished() && dem.system().time < t_start + window {
            psteps += dem.system().len() as f64;
            dem.step();
        }
        let w = wall0.elapsed().as_secs_f64();
        println!(
            "bench: {} steps, {:.3e} particle-steps in {:.2} s wall = {:.3e} particle-steps/s ({:.1} steps/s, {} threads, {:.1} % out)",
            dem.system().steps - s0,
            psteps,
            w,
            psteps / w,
            (dem.system().steps - s0) as f64 / w,
            rayon::current_num_threads(),
            100.0 * dem.discharged_fraction()
        );
        // State digest: identical digests mean identical trajectories (refactoring check).
        let sys = dem.system();
        let digest = sys
            .pos
            .iter()
            .zip(&sys.active)
            .filter(|(_, a)| **a)
            .fold(0.0, |s, (p, _)| s + p.x + 2.0 * p.y + 3.0 * p.z);
        println!("digest {:.17e} ke {:.17e} rebuilds {}", digest, sys.kinetic_energy(), sys.rebuilds);
        return;
    }
    let mut last_print = Instant::now();
    let mut stage_times = Vec::new();
    let mut last_stage = dem.stage();
    let mut stage_wall = Instant::now();
    let mut stage_steps = dem.system().steps;
    let mut stage_psteps = 0.0;
    while !dem.finished() && dem.system().time < max_time {
        let n0 = dem.system().len() as f64;
        let s0 = dem.system().steps;
        dem.advance(Duration::from_millis(200));
        stage_psteps += n0 * (dem.system().steps - s0) as f64;
        if dem.stage() != last_stage {
            let w = stage_wall.elapsed().as_secs_f64();
            stage_times.push((last_stage.name(), w, dem.system().steps - stage_steps, stage_psteps / w));
            last_stage = dem.stage();
            stage_wall = Instant::now();
            stage_steps = dem.system().steps;
            stage_psteps = 0.0;
        }
        if last_print.elapsed().as_secs_f64() > 10.0 {
            last_print = Instant::now();
            let s = dem.snapshot();
            println!(
                "  t {:.3} s | {} | out {:.1} % | KE {:.3e} J | {:.0} steps/s | {:.2e} particle-steps/s | rebuilds {}",
                s.time_s,
                s.stage.name(),
                100.0 * s.discharged_fraction,
                s.metrics["kinetic_energy_j"],
                s.steps_per_s,
                s.metrics["particle_steps_per_s"],
                s.metrics["neighbour_rebuilds"]
            );
        }
    }
    let w = stage_wall.elapsed().as_secs_f64();
    stage_times.push((last_stage.name(), w, dem.system().steps - stage_steps, stage_psteps / w.max(1e-9)));
    let s = dem.snapshot();
    let total = t0.elapsed().as_secs_f64();
    for (name, w, steps, ps) in &stage_times {
        println!("stage {name:10} wall {w:8.1} s  steps {steps:8}  particle-steps/s {ps:.3e}");
    }
    let m = &s.metrics;
    let rho_b = dem.bulk_density().unwrap_or(f64::NAN);
    println!(
        "simulated {:.3} s in {:.1} s wall | steps {} | bulk density {:.1} kg/m³ | overlap mean {:.3} % max {:.2} %",
        s.time_s,
        total,
        s.steps,
        rho_b,
        100.0 * m["mean_overlap_ratio"],
        100.0 * m["max_overlap_ratio"]
    );
    println!(
        "discharged {:.1} % | jammed {} | mass total {:.3} kg",
        100.0 * s.discharged_fraction,
        s.jammed,
        s.mass_total_kg
    );
    if let Some(fit) = dem.steady_rate() {
        let d = setup.particle_diameter_m;
        let g = &scene.geometry;
        let f_rt = g.hopper_half_angle().map(|b| rose_tanaka(b, STAGNANT_ANGLE_DEG)).unwrap_or(1.0);
        let unit = beverloo(1.0, rho_b, g.outlet_diameter(), 1.5, d) * f_rt;
        println!(
            "steady rate {:.4} kg/s (R² {:.5}, {} samples) | implied Beverloo C {:.3} (k 1.5, ρ_b {:.0}, d {:.2} mm, Rose–Tanaka F {:.3})",
            fit.rate_kg_s,
            fit.r_squared,
            fit.samples,
            fit.rate_kg_s / unit,
            rho_b,
            1e3 * d,
            f_rt
        );
    }
    for w in &s.warnings {
        println!("warning: {w}");
    }
    if let Some(path) = get("--series") {
        let mut out = String::from("t_s,mass_out_kg\n");
        for (t, m) in dem.discharge_series() {
            out.push_str(&format!("{t},{m}\n"));
        }
        std::fs::write(path, out).unwrap();
    }
}
