//! `siloscope validate`: a run (as `siloscope run`, with its output folder) followed by a report
//! of what it is checked against — at each named level and on a height grid the filling pressure
//! against Janssen and EN 1991-4, the discharge pressure (whole-discharge mean, steady mean and
//! peak 2 s mean) against EN 1991-4's, the rate against Beverloo, the flow channel, the mass
//! balance and the cost. The FEM's numerical options can be changed with `--fem KEY=VALUE`.

use std::fmt::Write as _;

use clap::Args;
use siloscope_solvers::analytic::AnalyticModel;
use siloscope_solvers::engine::{RunFigures, make_solver};
use siloscope_solvers::fem::{FemOptions, FemSolver};
use siloscope_solvers::probes::{steady_start_s, steady_wall_intersection};
use siloscope_solvers::scene::Scene;
use siloscope_solvers::snapshot::{Rung, Snapshot};
use siloscope_solvers::solver::Solver;

use crate::error::CliError;
use crate::interrupt::Interrupt;
use crate::run::{RunArgs, drive};

#[derive(Debug, Clone, Args)]
pub struct ValidateArgs {
    #[command(flatten)]
    pub run: RunArgs,
    /// FEM: a numerical option, KEY=VALUE (repeatable; e.g. discharge_hopper_first_row=0.5,
    /// outlet_elements=2, subcycle_levels=0, fan_out=8,30, tie_columns_above=none).
    #[arg(long = "fem", value_name = "KEY=VALUE")]
    pub fem: Vec<String>,
    /// Points of the height grid printed besides the named levels.
    #[arg(long, default_value_t = 8, value_parser = clap::value_parser!(u16).range(0..=200))]
    pub grid: u16,
}

/// `siloscope validate`: the run, then its report on stdout (an interrupted run's too, before
/// the interrupt's exit status).
pub fn validate(args: &ValidateArgs, stop: &Interrupt) -> Result<(), CliError> {
    let rung = args.run.rung;
    if rung != Rung::Fem && !args.fem.is_empty() {
        return Err(CliError::BadInput(format!(
            "--fem: FEM options do not apply to the {} rung",
            rung.name()
        )));
    }
    let mut fem = FemOptions::default();
    for kv in &args.fem {
        let Some((k, v)) = kv.split_once('=') else {
            return Err(CliError::BadInput(format!("--fem {kv:?}: must be KEY=VALUE")));
        };
        fem.set(k.trim(), v).map_err(|e| CliError::BadInput(format!("--fem {e}")))?;
    }
    let (scene, snap, end) = drive(&args.run, stop, |scene, opts| {
        if rung == Rung::Fem {
            FemSolver::with_options(scene, opts, fem).map(|s| Box::new(s) as Box<dyn Solver>)
        } else {
            make_solver(rung, scene, opts)
        }
    })?;
    print!("{}", report(&scene, rung, &snap, args.grid));
    end.outcome()
}

/// The percentage difference of `a` from the reference `b`, or a dash.
fn pct(a: Option<f64>, b: Option<f64>) -> String {
    match (a, b) {
        (Some(a), Some(b)) if a.is_finite() && b.is_finite() && b != 0.0 => {
            format!("{:+.1}", 100.0 * (a / b - 1.0))
        }
        _ => "—".into(),
    }
}

/// A pressure in kPa with two decimals, or a dash.
fn kpa(p: Option<f64>) -> String {
    p.filter(|p| p.is_finite()).map_or_else(|| "—".into(), |p| format!("{p:.2}"))
}

/// The report of a finished (or interrupted) run: text, one table row per height.
pub fn report(scene: &Scene, rung: Rung, snap: &Snapshot, grid: u16) -> String {
    let model = AnalyticModel::new(scene);
    let figures = RunFigures::of(scene, snap);
    let mut out = String::new();
    let _ = writeln!(
        out,
        "# {} · {} · {} · {} ({:.1} s of discharge, {:.2} % out)",
        scene.name,
        rung.name(),
        format!("{:?}", scene.numerics.resolution).to_lowercase(),
        snap.end.map_or("running", |e| e.name()),
        figures.discharge_time_s,
        100.0 * snap.discharged_fraction
    );
    let _ = writeln!(
        out,
        "cost: {:.1} s wall, {:.3} s simulated, {} steps, dt {:.3e} s",
        snap.wall_time_s, snap.time_s, snap.steps, snap.time_step_s
    );
    let fem = snap.metrics.fem();
    let shown = solver_figures(snap);
    if !shown.is_empty() {
        let _ = writeln!(out, "{}", shown.join(" · "));
    }
    let rate = figures.discharge_rate_kg_s;
    let _ = writeln!(
        out,
        "rate: {} kg/s ({}) · Beverloo {:.4} kg/s ({} %){}",
        rate.map_or_else(|| "—".into(), |r| format!("{r:.4}")),
        rung.rate_basis(scene).name(),
        model.beverloo_kg_s,
        pct(rate, Some(model.beverloo_kg_s)),
        fem.map(|m| m.free_fall_arch_rate_kg_s).map_or(String::new(), |a| format!(
            " · the arch at the bulk density {a:.4} kg/s ({} %)",
            pct(rate, Some(a))
        ))
    );
    let from = steady_start_s(&snap.fcb_windows);
    if let Some(w) = steady_wall_intersection(&snap.fcb_windows, from) {
        let _ = writeln!(
            out,
            "flow channel meets the wall: median {:.2} m ({:.2}–{:.2} m, {} of {} windows after {:.0} s) · stagnant volume {}",
            w.median_m,
            w.min_m,
            w.max_m,
            w.met,
            w.windows,
            from,
            fem.map_or("—".into(), |m| format!("{:.4} m³", m.stagnant_volume_m3))
        );
    }
    let _ = writeln!(
        out,
        "\n level     z m |  fill  Janssen   err %  EN fill | disch mean  steady  peak 2 s  EN disch  disch/fill"
    );
    let mut heights: Vec<(String, f64)> = scene.levels.iter().map(|l| (l.name.clone(), l.z_m)).collect();
    let top = scene.geometry.surface_z();
    let n = usize::from(grid);
    heights.extend((1..=n).map(|k| (String::new(), top * k as f64 / (n + 1) as f64)));
    heights.sort_by(|a, b| a.1.total_cmp(&b.1));
    for (name, z) in heights {
        let a = model.at(z);
        let janssen = a.janssen.map(|j| 1e-3 * j.p_hf);
        let fill = snap.wall_filling.as_ref().and_then(|p| p.normal_pressure_at(z)).map(|p| 1e-3 * p);
        let disch = snap.wall_discharge_avg.as_ref().and_then(|p| p.normal_pressure_at(z)).map(|p| 1e-3 * p);
        let level = figures.level(&name);
        let ratio = match (disch, fill) {
            (Some(d), Some(f)) if f > 0.0 => format!("{:.2}", d / f),
            _ => "—".into(),
        };
        let _ = writeln!(
            out,
            " {name:>5} {z:7.3} | {:>5} {:>8} {:>7} {:>8.2} | {:>10} {:>7} {:>9} {:>9.2} {:>11}",
            kpa(fill),
            kpa(janssen),
            pct(fill, janssen),
            1e-3 * a.en_fill,
            kpa(disch),
            kpa(level.and_then(|l| l.p_discharge_mean_kpa)),
            kpa(level.and_then(|l| l.p_discharge_peak_kpa)),
            1e-3 * a.en_discharge,
            ratio
        );
    }
    if !snap.warnings.is_empty() {
        let _ = writeln!(out, "\nwarnings:");
        for w in &snap.warnings {
            let _ = writeln!(out, "  {w}");
        }
    }
    out
}

/// The rung's own figures the report shows beside the cost, "name value" each: the FEM's mesh,
/// stepping and conservation figures, or the DEM's particles, coarse-graining and overlaps.
fn solver_figures(snap: &Snapshot) -> Vec<String> {
    let fem = snap.metrics.fem();
    let shown: Vec<(&str, Option<f64>)> = match (fem, snap.metrics.particle_model()) {
        (Some(m), _) => vec![
            ("elements", Some(m.elements as f64)),
            ("element_steps", Some(m.element_steps as f64)),
            ("own_step_element_updates", Some(m.own_step_element_updates)),
            ("subcycle_overshoots", Some(m.subcycle_overshoots as f64)),
            ("stiffness_scale", Some(m.stiffness_scale)),
            ("mass_balance_error", m.mass_balance_error),
            ("hourglass_energy_ratio", Some(m.hourglass_energy_ratio)),
            ("remap_courant_max", Some(m.remap_courant_max)),
        ],
        (None, Some(p)) => {
            let d = snap.metrics.dem();
            vec![
                ("particles", Some(p.particles as f64)),
                ("particles_full_silo", d.map(|d| d.particles_full_silo)),
                ("particle_steps_per_s", d.map(|d| d.particle_steps_per_s)),
                ("coarse_grain_factor", Some(p.coarse_grain_factor)),
                ("sector_angle_deg", Some(p.sector_angle_deg)),
                ("bulk_density_kg_m3", p.bulk_density_kg_m3),
                ("mean_overlap_ratio", d.map(|d| d.mean_overlap_ratio)),
                ("max_overlap_ratio", d.map(|d| d.max_overlap_ratio)),
            ]
        }
        _ => Vec::new(),
    };
    let shown: Vec<String> =
        shown.into_iter().filter_map(|(k, v)| v.map(|v| format!("{k} {}", short(v)))).collect();
    shown
}

/// A number in a few significant digits.
fn short(v: f64) -> String {
    if v != 0.0 && (v.abs() >= 1e5 || v.abs() < 1e-3) {
        format!("{v:.3e}")
    } else if v.fract() == 0.0 {
        format!("{v:.0}")
    } else {
        format!("{v:.4}")
    }
}
