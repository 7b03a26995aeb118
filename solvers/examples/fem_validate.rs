//! Long validation runs of the FEM rung against Janssen / EN 1991-4 and the source papers
//! (docs/theory.md §5; recorded figures in docs/validation.md).
//!
//! `cargo run --release -p siloscope-solvers --example fem_validate -- <preset> [coarse|medium|fine] [until]`
//!
//! Prints the filling and discharge wall pressure at the preset's levels and on a height grid
//! next to Janssen and EN 1991-4, the flow channel's wall intersection, mass balance and timings.

use std::time::{Duration, Instant};

use siloscope_solvers::analytic::AnalyticModel;
use siloscope_solvers::engine::{RunOptions, Solver, WallProfile};
use siloscope_solvers::fem::{FemOptions, FemSolver};
use siloscope_solvers::probes;
use siloscope_solvers::scene::{Resolution, resolve_preset};

fn at(p: &WallProfile, z: f64) -> f64 {
    // linear interpolation between band centres, kPa
    let s = &p.samples;
    if s.is_empty() {
        return f64::NAN;
    }
    for w in s.windows(2) {
        if z >= w[0].z_m && z <= w[1].z_m {
            let t = (z - w[0].z_m) / (w[1].z_m - w[0].z_m);
            return 1e-3 * (w[0].p_normal_pa + t * (w[1].p_normal_pa - w[0].p_normal_pa));
        }
    }
    1e-3 * if z < s[0].z_m { s[0].p_normal_pa } else { s[s.len() - 1].p_normal_pa }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let preset = args.get(1).map(String::as_str).unwrap_or("edinburgh-flat");
    let res = match args.get(2).map(String::as_str) {
        Some("medium") => Resolution::Medium,
        Some("fine") => Resolution::Fine,
        _ => Resolution::Coarse,
    };
    let until: f64 = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(0.1);
    let mut scene = resolve_preset(preset).unwrap_or_else(|e| panic!("{e}"));
    // optional overrides: phi_dp=…, mu=…, cohesion=…, E_factor=…, dt_factor=…, insert_h=… (widest section,
    // outlet diameters), insert_cone=… (adds an inverted cone, underside in outlet diameters)
    for a in args.iter().skip(4) {
        if let Some(v) = a.strip_prefix("phi_dp=") {
            // Wang, Lu & Ooi's (2015) parametric φ_DP: invert the plane-strain match for the MC angle
            let dp = siloscope_solvers::analytic::drucker_prager::DruckerPrager {
                beta_deg: v.parse().unwrap(),
                d: 0.0,
            };
            let (phi, _) = siloscope_solvers::analytic::drucker_prager::to_mohr_coulomb_plane_strain(
                dp,
                scene.bulk.dilation_angle_deg,
            );
            scene.bulk.friction_angle_deg = phi;
        } else if let Some(v) = a.strip_prefix("mu=") {
            let mu: f64 = v.parse().unwrap();
            scene.bulk.wall_friction_filling = mu;
            scene.bulk.wall_friction_discharge = mu;
        } else if let Some(v) = a.strip_prefix("cohesion=") {
            scene.bulk.cohesion_pa = v.parse().unwrap();
        } else if let Some(v) = a.strip_prefix("E_factor=") {
            scene.bulk.youngs_modulus_pa *= v.parse::<f64>().unwrap();
        } else if let Some(v) = a.strip_prefix("dt_factor=") {
            // a requested step this many times the stability limit of the initial mesh
            let rho = scene.bulk.density();
            let b = &scene.bulk;
            let m = b.youngs_modulus_pa * (1.0 - b.poisson_ratio)
                / ((1.0 + b.poisson_ratio) * (1.0 - 2.0 * b.poisson_ratio));
            scene.numerics.time_step_s = Some(v.parse::<f64>().unwrap() * 0.01 / (m / rho).sqrt());
        } else if let Some(v) = a.strip_prefix("insert_cone=") {
            // a hard case: an inverted cone (D/4 wide, 45° roof) whose flat underside is
            // this many outlet diameters above the outlet
            let g = &mut scene.geometry;
            g.insert = Some(siloscope_solvers::scene::Insert {
                kind: siloscope_solvers::scene::InsertKind::InvertedCone,
                diameter_m: 0.25 * g.diameter(),
                height_m: v.parse::<f64>().unwrap() * g.outlet_diameter(),
                top_angle_deg: 45.0,
                bottom_angle_deg: None,
                bottom_diameter_m: None,
            });
            siloscope_solvers::scene::validate_scene(&scene).unwrap_or_else(|e| panic!("{e}"));
        } else if let Some(v) = a.strip_prefix("insert_h=") {
            let d0 = scene.geometry.outlet_diameter();
            if let Some(ins) = scene.geometry.insert.as_mut() {
                ins.height_m = v.parse::<f64>().unwrap() * d0;
            }
        }
    }
    let mut fem_opts = FemOptions::default();
    for a in args.iter().skip(4) {
        if let Some(v) = a.strip_prefix("mass_scaling_step=") {
            fem_opts.mass_scaling_step_s = Some(v.parse().unwrap());
        } else if let Some(v) = a.strip_prefix("dilation_cutoff=") {
            fem_opts.dilation_cutoff_strain = v.parse().unwrap();
        } else if let Some(v) = a.strip_prefix("ale_fraction=") {
            fem_opts.ale_fraction = v.parse().unwrap();
        } else if let Some(v) = a.strip_prefix("hourglass=") {
            fem_opts.hourglass = v.parse().unwrap();
        } else if let Some(v) = a.strip_prefix("stiffness_damping=") {
            fem_opts.stiffness_damping = v.parse().unwrap();
        } else if let Some(v) = a.strip_prefix("max_discharge_s=") {
            fem_opts.max_discharge_time_s = v.parse().unwrap();
        } else if let Some(v) = a.strip_prefix("hopper_first_row=") {
            fem_opts.discharge_hopper_first_row = v.parse().unwrap();
        } else if let Some(v) = a.strip_prefix("outlet_elements=") {
            fem_opts.outlet_elements = Some(v.parse().unwrap());
        } else if let Some(v) = a.strip_prefix("disconnect=") {
            fem_opts.disconnect_density_fraction = v.parse().unwrap();
        } else if let Some(v) = a.strip_prefix("subcycle=") {
            fem_opts.subcycle_levels = v.parse().unwrap();
        } else if a == "no_tie" {
            fem_opts.tie_columns_above = None;
        } else if let Some(v) = a.strip_prefix("tie_width=") {
            fem_opts.tie_width = v.parse().unwrap();
        } else if let Some(v) = a.strip_prefix("tie=") {
            fem_opts.tie_columns_above = Some(v.parse().unwrap());
        } else if a == "no_fan" {
            fem_opts.fan_out = None;
        } else if let Some(v) = a.strip_prefix("fan=") {
            let (lo, hi) = v.split_once(',').expect("fan=A,B (outlet radii)");
            fem_opts.fan_out = Some([lo.parse().unwrap(), hi.parse().unwrap()]);
        } else if a == "free_fall_zone" {
            fem_opts.free_fall_zone = true;
        } else if a == "no_free_fall_zone" {
            fem_opts.free_fall_zone = false;
        } else if let Some(v) = a.strip_prefix("ceiling=") {
            fem_opts.ceiling_fraction = v.parse().unwrap();
        } else if let Some(v) = a.strip_prefix("row_aspect=") {
            fem_opts.row_aspect = Some(v.parse().unwrap());
        } else if let Some(v) = a.strip_prefix("safety=") {
            fem_opts.safety = Some(v.parse().unwrap());
        }
    }
    let model = AnalyticModel::new(&scene);
    let opts = RunOptions { resolution: Some(res), until_fraction: until, discharge_time_s: None };
    let t0 = Instant::now();
    let mut fem = FemSolver::with_options(&scene, &opts, fem_opts).unwrap_or_else(|e| panic!("{e}"));
    let mut last_print = Instant::now();
    // instantaneous wall pressure at the scene's levels during the discharge, every 0.05 s of
    // simulated time (the first sample after each mark: `advance` with a zero budget returns
    // every 64 fine steps, so the samples do not depend on the machine's speed): (t, kPa per level)
    let mut series: Vec<(f64, Vec<f64>)> = Vec::new();
    const SAMPLE_S: f64 = 0.05;
    let mut next_sample = 0.0;
    while !fem.finished() {
        fem.advance(Duration::ZERO);
        if fem.stage() == siloscope_solvers::engine::Stage::Discharge && fem.time_s() >= next_sample {
            let s = fem.snapshot();
            series.push((s.time_s, scene.levels.iter().map(|l| at(&s.wall_now, l.z_m)).collect()));
            next_sample = s.time_s + SAMPLE_S;
        }
        if last_print.elapsed() > Duration::from_secs(10) {
            let s = fem.snapshot();
            let d = s.wall_discharge_avg.as_ref();
            let f = s.wall_filling.as_ref();
            let ratio = |z: f64| match (d, f) {
                (Some(d), Some(f)) => at(d, z) / at(f, z),
                _ => f64::NAN,
            };
            eprintln!(
                "  t = {:.2} s stage {} steps {} dt {:.2e} discharged {:.2} % wall {:.0} s fcb {:?} disch/fill at 0.35/1.05/2.1 m: {:.2} {:.2} {:.2}",
                s.time_s,
                s.stage.name(),
                s.steps,
                s.time_step_s,
                100.0 * s.discharged_fraction,
                t0.elapsed().as_secs_f64(),
                s.fcb_wall_z_m.map(|z| (z * 100.0).round() / 100.0),
                ratio(0.35),
                ratio(1.05),
                ratio(2.1)
            );
            let m = &s.metrics;
            eprintln!(
                "    dt set by element ({}, {}) rho {:.0} L {:.2e} m D_kk {:.2e} 1/s, limit {:.2e} s",
                m["dt_element_i"],
                m["dt_element_j"],
                m["dt_element_density"],
                m["dt_element_length_m"],
                m["dt_element_dkk"],
                m["time_step_limit_s"]
            );
            last_print = Instant::now();
        }
    }
    let wall = t0.elapsed().as_secs_f64();
    if args.iter().any(|a| a == "rows") {
        let m = fem.snapshot().metrics;
        eprintln!(
            "disconnected {:?} hg {:?}",
            m.get("disconnected_elements"),
            m.get("hourglass_energy_ratio")
        );
        for j in 0..4 {
            let fmt = |p: &[f64; 2]| format!("({:.4},{:.4})", p[0], p[1]);
            let row: Vec<String> =
                fem.node_row(j).iter().take(5).map(|(x, v)| format!("{} v{}", fmt(x), fmt(v))).collect();
            let rho: Vec<String> = fem.density_row(j).iter().take(4).map(|d| format!("{d:.0}")).collect();
            eprintln!("row {j}: {} | rho {}", row.join(" "), rho.join(" "));
        }
    }
    let s = fem.snapshot();
    println!("# {} ({:?}), until {:.0} %", scene.name, res, 100.0 * until);
    println!(
        "elements {}  steps {}  simulated {:.2} s  wall {:.2} s  element-steps/s {:.3e}  dt {:.3e} s (limit {:.3e}, safety {})",
        s.metrics["elements"],
        s.steps,
        s.time_s,
        wall,
        s.metrics["element_steps_per_s"],
        s.time_step_s,
        s.metrics["time_step_limit_s"],
        s.metrics["time_step_safety"]
    );
    println!(
        "ALE remaps {} ({} with an avalanche), element updates {:.3e} ({:.0} % of elements × steps), {} subcycle overshoots",
        s.metrics["ale_remaps"],
        s.metrics["surface_avalanche_remaps"],
        s.metrics["element_steps"],
        100.0 * s.metrics["element_steps"] / (s.metrics["elements"] * s.steps as f64),
        s.metrics["subcycle_overshoots"]
    );
    println!(
        "every element at its own stable step (the floor of local time stepping on this mesh) would need {:.3e} element updates",
        s.metrics["own_step_element_updates"]
    );
    println!(
        "mass total {:.1} kg, out {:.1} kg ({:.1} %), mass balance error {:.2e}, hourglass/elastic energy {:.3}",
        s.mass_total_kg,
        s.metrics["mass_out_kg"],
        100.0 * s.discharged_fraction,
        s.metrics.get("mass_balance_error").copied().unwrap_or(f64::NAN),
        s.metrics["hourglass_energy_ratio"]
    );
    println!("\n  z (m) | fill FEM | Janssen | err %  | EN fill | disch FEM (avg) | EN disch | disch/fill");
    let fill = s.wall_filling.clone().unwrap_or_default();
    let dis = s.wall_discharge_avg.clone();
    let mut heights: Vec<(String, f64)> = scene.levels.iter().map(|l| (l.name.clone(), l.z_m)).collect();
    let top = scene.geometry.surface_z();
    for k in 1..=8 {
        heights.push((String::new(), top * k as f64 / 9.0));
    }
    heights.sort_by(|a, b| a.1.total_cmp(&b.1));
    for (name, z) in heights {
        let a = model.at(z);
        let j = a.janssen.map_or(f64::NAN, |j| 1e-3 * j.p_hf);
        let pf = at(&fill, z);
        let pd = dis.as_ref().map_or(f64::NAN, |d| at(d, z));
        println!(
            "{name:>3} {z:5.2} | {pf:8.2} | {j:7.2} | {:6.1} | {:7.2} | {pd:15.2} | {:8.2} | {:6.2}",
            100.0 * (pf - j) / j,
            1e-3 * a.en_fill,
            1e-3 * a.en_discharge,
            pd / pf
        );
    }
    // item 4: the lowest normal pressure on the wall within 0.2 m of the transition (a negative one
    // would be a bonded, "no separation" wall), filling and discharge average
    let tz = scene.geometry.transition_z();
    let lowest = |p: &Option<siloscope_solvers::engine::WallProfile>| {
        p.as_ref().map_or(f64::NAN, |p| {
            p.samples
                .iter()
                .filter(|w| (w.z_m - tz).abs() <= 0.2)
                .map(|w| 1e-3 * w.p_normal_pa)
                .fold(f64::INFINITY, f64::min)
        })
    };
    println!(
        "lowest wall normal pressure within 0.2 m of the transition: filling {:.2} kPa, discharge average {:.2} kPa",
        lowest(&s.wall_filling),
        lowest(&s.wall_discharge_avg)
    );
    if series.len() > 2 && !scene.levels.is_empty() {
        // means over 2 s windows of simulated time after the first 2 s (start-up), and their peak
        let t0 = series[0].0;
        let mut windows: Vec<Vec<f64>> = Vec::new();
        let mut k = 1;
        loop {
            let (a, b) = (t0 + 2.0 * k as f64, t0 + 2.0 * (k + 1) as f64);
            let w: Vec<&Vec<f64>> =
                series.iter().filter(|(t, _)| *t >= a && *t < b).map(|(_, p)| p).collect();
            if w.is_empty() {
                break;
            }
            windows.push(
                (0..scene.levels.len())
                    .map(|i| w.iter().map(|p| p[i]).sum::<f64>() / w.len() as f64)
                    .collect(),
            );
            k += 1;
        }
        if !windows.is_empty() {
            println!(
                "\ndischarge wall pressure at the levels, kPa, over {} windows of 2 s after the first 2 s:",
                windows.len()
            );
            println!("  level |  mean | peak of 2 s means");
            for (i, l) in scene.levels.iter().enumerate() {
                let mean = windows.iter().map(|w| w[i]).sum::<f64>() / windows.len() as f64;
                let peak = windows.iter().map(|w| w[i]).fold(f64::NEG_INFINITY, f64::max);
                println!("  {:>5} | {mean:5.2} | {peak:5.2}", l.name);
            }
        }
    }
    println!(
        "\nflow channel meets the wall at {:?} m (RCV {}, reference speed {:.3e} m/s: row maximum = centre-line speed)",
        s.fcb_wall_z_m, scene.numerics.rcv, s.metrics["rcv_reference_speed_m_s"]
    );
    let steady_from = probes::steady_start_s(&s.fcb_windows);
    if let Some(w) = probes::steady_wall_intersection(&s.fcb_windows, steady_from) {
        println!(
            "flow channel meets the wall, windows after {:.0} s of discharge: median {:.2} m, {:.2}–{:.2} m ({} of {} windows meet it)",
            steady_from, w.median_m, w.min_m, w.max_m, w.met, w.windows
        );
    }
    println!("stagnant volume {:.4} m³", s.metrics["stagnant_volume_m3"]);
    if let Some(last) = s.discharge_series.last() {
        println!(
            "discharge: {:.1} kg in {:.1} s ({:.2} kg/s mean)",
            last.1,
            last.0,
            last.1 / last.0.max(1e-9)
        );
    }
    println!(
        "flow channel boundary (r, z): {:?}",
        s.flow_channel
            .iter()
            .step_by(4)
            .map(|p| (format!("{:.3}", p[0]), format!("{:.2}", p[1])))
            .collect::<Vec<_>>()
    );
    if let Some(f) = s.metrics.get("insert_load_filling_n") {
        println!(
            "insert load (downward): filling {:.1} N, discharge mean {:.1} N",
            f, s.metrics["insert_load_discharge_n"]
        );
    }
    for w in &s.warnings {
        println!("warning: {w}");
    }
}
