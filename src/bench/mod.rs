//! `siloscope bench`: speed against error for every rung on the scenes that have a reference —
//! a table on stdout, `bench.csv` and a log–log plot `bench.svg` / `bench.png` (wall time against
//! error), with the machine they ran on.

mod fem_dem;
mod reference;

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use plotters::prelude::*;
use siloscope_solvers::analytic::AnalyticModel;
use siloscope_solvers::engine::{RunFigures, make_solver};
use siloscope_solvers::probes::steady_rate;
use siloscope_solvers::scene::{Resolution, Scene, resolve_preset};
use siloscope_solvers::snapshot::{Rung, Snapshot};

use reference::Reference;
use siloscope_solvers::solver::RunOptions;

use crate::error::CliError;
use crate::interrupt::Interrupt;
use crate::run::advance_until_done;

/// One benchmark case: a rung on a scene at a resolution, run to a discharged fraction.
#[derive(Clone)]
struct Case {
    preset: String,
    rung: Rung,
    resolution: Resolution,
    until: f64,
    /// The DEM's cheaper models of the same scene: a periodic wedge of this angle, degrees, and a
    /// coarse-graining factor (`None`: the scene's own).
    wedge_cg: Option<(f64, f64)>,
    /// Also runs the scene on the medium mesh and reports the difference (a FEM discharge).
    medium_reference: bool,
    /// Also runs the scene at this level and reports the difference of the rate and the levels'
    /// pressures, and the case's pace (the DEM's live level against its coarse level).
    level_reference: Option<Resolution>,
    /// The FEM at these stiffness factors s (`numerics.fem_stiffness_scale`), each reported against
    /// the same scene at s = 1, run once for all of them (the reduced-stiffness ladder).
    stiffness: &'static [f64],
    /// Ends the discharge after this much simulated time, s (`None`: at `until` only).
    discharge_s: Option<f64>,
    /// Fills the DEM all at once (`numerics.dem_fill_layers = 1`), as the LIGGGHTS runs it is set
    /// against were filled.
    poured: bool,
}

impl Case {
    fn new(preset: &str, rung: Rung, resolution: Resolution, until: f64) -> Case {
        Case {
            preset: preset.to_string(),
            rung,
            resolution,
            until,
            wedge_cg: None,
            medium_reference: false,
            level_reference: None,
            stiffness: &[],
            discharge_s: None,
            poured: false,
        }
    }
}

/// What a case cost and how far it was from its reference.
#[derive(Clone)]
struct Row {
    label: String,
    wall_s: f64,
    steps: u64,
    work_per_s: Option<f64>,
    error: Option<f64>,
    reference: String,
    note: String,
}

fn cases(quick: bool) -> Vec<Case> {
    use Resolution::*;
    let mut v = vec![
        Case::new("edinburgh-flat", Rung::Fem, Coarse, 0.0),
        Case::new("classroom", Rung::Dem, Coarse, 0.6),
        Case::new("classroom", Rung::Fem, Coarse, 0.3),
    ];
    if !quick {
        v.push(Case::new("edinburgh-flat", Rung::Fem, Medium, 0.0));
        v.push(Case::new("edinburgh-flat", Rung::Fem, Coarse, 0.1));
        v.push(Case { medium_reference: true, ..Case::new("classroom", Rung::Fem, Coarse, 0.3) });
        // poured at once, as the LIGGGHTS run they are set against (docs/validation.md D2, D4)
        v.push(Case { poured: true, ..Case::new("spheres-200-30", Rung::Dem, Fine, 0.8) });
        // the ladder of cheaper particle models of the same scene, against the same references
        for wedge_cg in [(90.0, 1.0), (90.0, 1.2), (90.0, 1.4)] {
            let case = Case::new("spheres-200-30", Rung::Dem, Coarse, 0.8);
            v.push(Case { wedge_cg: Some(wedge_cg), poured: true, ..case });
        }
        // the live views' level of the classroom against its coarse level (docs/validation.md D6)
        let live = Case::new("classroom", Rung::Dem, Live, 0.6);
        v.push(Case { level_reference: Some(Coarse), ..live });
        // a clump silo's coarse level through its widened outlet (docs/validation.md D1b)
        v.push(Case::new("wheat-200-60", Rung::Dem, Coarse, 0.8));
        // the reduced-stiffness ladder of the continuum, each against the same scene at s = 1
        v.push(Case { stiffness: &[0.25, 0.1], ..Case::new("classroom", Rung::Fem, Coarse, 0.3) });
        let corn = Case::new("corn-hopper-insert", Rung::Fem, Coarse, 1.0);
        v.push(Case { stiffness: &[0.25, 0.1], discharge_s: Some(10.0), ..corn });
        v.push(Case { stiffness: &[0.25], ..Case::new("edinburgh-flat", Rung::Fem, Coarse, 0.1) });
    }
    v
}

/// The largest relative difference of the named levels' filling and steady discharge pressures
/// between two runs of one scene (`a` against the reference `b`).
fn level_difference(a: &RunFigures, b: &RunFigures) -> Option<f64> {
    a.levels
        .iter()
        .zip(&b.levels)
        .flat_map(|(x, y)| [(x.p_fill_kpa, y.p_fill_kpa), (x.p_discharge_mean_kpa, y.p_discharge_mean_kpa)])
        .filter_map(|(x, y)| Some((x? / y? - 1.0).abs()))
        .reduce(f64::max)
}

/// Largest relative deviation of the simulated filling pressure from Janssen between 25 % and 75 %
/// of the cylinder's fill height (edinburgh-flat: 1.0–3.0 m, where the filling validation reads it).
fn filling_error(scene: &Scene, snap: &Snapshot) -> Option<f64> {
    let model = AnalyticModel::new(scene);
    let g = &scene.geometry;
    let (lo, hi) = (g.transition_z() + 0.25 * g.fill_height(), g.transition_z() + 0.75 * g.fill_height());
    snap.wall_filling
        .as_ref()?
        .samples
        .iter()
        .filter(|s| s.z_m >= lo && s.z_m <= hi)
        .filter_map(|s| model.at(s.z_m).janssen.map(|j| (s.p_normal_pa / j.p_hf - 1.0).abs()))
        .reduce(f64::max)
}

fn run_case(c: &Case, references: &[Reference], stop: &AtomicBool) -> Result<Vec<Row>, String> {
    let mut scene = resolve_preset(&c.preset).map_err(|e| e.to_string())?;
    scene.numerics.resolution = c.resolution;
    if let Some((wedge, cg)) = c.wedge_cg {
        scene.numerics.sector_angle_deg = Some(wedge);
        scene.numerics.coarse_grain_factor = Some(cg);
    }
    if c.poured {
        scene.numerics.dem_fill_layers = 1;
    }
    if !c.stiffness.is_empty() {
        return stiffness_rows(c, scene, stop);
    }
    let (snap, wall_s) = simulate(&scene, c.rung, c.resolution, c.until, c.discharge_s, stop)?;
    // a scene whose own FEM stiffness is reduced says so in the label, as a ladder rung does
    let own = scene.numerics.fem_stiffness();
    let label = match c.rung {
        Rung::Fem if own < 1.0 => format!("{} E×{own}", label_of(c)),
        _ => label_of(c),
    };
    let first = own_row(c, &scene, &snap, wall_s, label.clone());
    let work_per_s = first.work_per_s;
    let mut rows = vec![first];
    // the same scene on the medium mesh: the steady discharge pressure at the named levels and the
    // flow channel's height (the FEM's rate is imposed at its outlet, so it is no test of the model)
    if c.medium_reference {
        // the quick case already has this run against Beverloo: keep only the comparison
        rows.clear();
        let (fine, fine_wall) = simulate(&scene, c.rung, Resolution::Medium, c.until, None, stop)?;
        let (a, b) = (RunFigures::of(&scene, &snap), RunFigures::of(&scene, &fine));
        let error = a
            .levels
            .iter()
            .zip(&b.levels)
            .filter_map(|(x, y)| Some((x.p_discharge_mean_kpa? / y.p_discharge_mean_kpa? - 1.0).abs()))
            .reduce(f64::max);
        let fcb =
            |f: &RunFigures| f.flow_channel.map_or("none".to_string(), |c| format!("{:.3} m", c.median_m));
        rows.push(Row {
            label: format!("{label} vs Medium"),
            wall_s,
            steps: snap.steps,
            work_per_s,
            error,
            reference: "the same scene on the medium mesh (steady discharge pressure at the levels)".into(),
            note: format!(
                "medium run {fine_wall:.1} s wall; flow channel at the wall {} vs {}",
                fcb(&a),
                fcb(&b)
            ),
        });
    }
    if let Some(level) = c.level_reference {
        let (reference, ref_wall) = simulate(&scene, c.rung, level, c.until, c.discharge_s, stop)?;
        let (a, b) = (RunFigures::of(&scene, &snap), RunFigures::of(&scene, &reference));
        let rate_error = a.discharge_rate_kg_s.zip(b.discharge_rate_kg_s).map(|(x, y)| (x / y - 1.0).abs());
        let rate = |f: &RunFigures| f.discharge_rate_kg_s.map_or("—".to_string(), |r| format!("{r:.3}"));
        rows.push(Row {
            label: format!("{label} vs {level:?}"),
            wall_s,
            steps: snap.steps,
            work_per_s,
            error: level_difference(&a, &b).into_iter().chain(rate_error).reduce(f64::max),
            reference: format!("the same scene at the {level:?} level (rate, filling and steady discharge pressure at the levels)"),
            note: format!(
                "pace {:.2}× real time on {} threads (reference {:.2}×, {ref_wall:.0} s wall); rate {} vs {} kg/s ({:.1} %)",
                snap.time_s / wall_s,
                rayon::current_num_threads(),
                reference.time_s / ref_wall,
                rate(&a),
                rate(&b),
                100.0 * rate_error.unwrap_or(f64::NAN)
            ),
        });
    }
    // Wang, Lu & Ooi (2015, Powder Technol. 282, 43–54): the flow channel meets the wall at about 0.7 m
    if c.rung == Rung::Fem && c.preset == "edinburgh-flat" && c.until > 0.0 {
        let fcb = RunFigures::of(&scene, &snap).flow_channel;
        rows.push(Row {
            label: format!("{label} flow channel"),
            wall_s,
            steps: snap.steps,
            work_per_s,
            error: fcb.map(|f| (f.median_m / 0.7 - 1.0).abs()),
            reference: "Wang, Lu & Ooi 2015: flow channel meets the wall at 0.7 m".into(),
            note: fcb.map_or("no steady window met the wall".into(), |f| {
                format!("steady median {:.2} m ({:.2}–{:.2})", f.median_m, f.min_m, f.max_m)
            }),
        });
    }
    // the same scene run by another code (a LIGGGHTS run kept in the repository, `--reference`)
    if c.rung != Rung::Analytic {
        let own = Row {
            label,
            wall_s,
            steps: snap.steps,
            work_per_s,
            error: None,
            reference: String::new(),
            note: String::new(),
        };
        for r in references.iter().filter(|r| r.run.preset == c.preset) {
            rows.extend(r.rows(&own, &scene, &snap));
        }
    }
    Ok(rows)
}

/// The case's own row: its speed (element- or particle-steps per second), and its error against
/// its reference — Beverloo's rate for a discharge, Janssen's filling pressure for a filling — with
/// a note on the mesh or the particles.
fn own_row(c: &Case, scene: &Scene, snap: &Snapshot, wall_s: f64, label: String) -> Row {
    let (fem, dem) = (snap.metrics.fem(), snap.metrics.dem());
    // a discharge case measures its outflow: the steady rate against Beverloo's
    let beverloo_fit = |lo: f64, hi: f64| {
        let beverloo = AnalyticModel::new(scene).beverloo_kg_s;
        let fit = steady_rate(&snap.discharge_series, snap.mass_total_kg, lo, hi).map(|f| f.rate_kg_s);
        (fit.map(|r| (r / beverloo - 1.0).abs()), fit.unwrap_or(f64::NAN), beverloo)
    };
    const BEVERLOO: &str = "Beverloo (C 0.58, k 1.5, Rose–Tanaka)";
    let mesh_note = || {
        let stepping =
            if fem.is_some_and(|m| m.subcycle_levels > 0) { "subcycled" } else { "single steps at the end" };
        format!(
            "{} elements ({:.0} % of element-steps updated, {stepping})",
            fem.map_or(f64::NAN, |m| m.elements as f64),
            100.0 * fem.map_or(f64::NAN, |m| m.element_update_fraction)
        )
    };
    let (work_per_s, error, reference, note) = match c.rung {
        Rung::Fem if c.until > 0.0 => {
            // (the filling's error against Janssen goes in the note)
            let (err, rate, beverloo) = beverloo_fit(0.2 * c.until, c.until);
            (
                fem.map(|m| m.element_steps_per_s),
                err,
                BEVERLOO.into(),
                format!(
                    "{}, {rate:.3} kg/s vs {beverloo:.3}; filling {:.1} % off Janssen",
                    mesh_note(),
                    100.0 * filling_error(scene, snap).unwrap_or(f64::NAN)
                ),
            )
        }
        Rung::Fem => (
            fem.map(|m| m.element_steps_per_s),
            filling_error(scene, snap),
            "Janssen (filling, 25–75 % of the fill height)".into(),
            mesh_note(),
        ),
        Rung::Dem => {
            let (err, rate, beverloo) = beverloo_fit(0.2, 0.8);
            (
                dem.map(|m| m.particle_steps_per_s),
                err,
                BEVERLOO.into(),
                format!(
                    "{} bodies modelled ({:.0}° sector), {rate:.3} kg/s vs {beverloo:.3}",
                    dem.map_or(f64::NAN, |m| m.bodies_inserted as f64),
                    dem.map_or(f64::NAN, |m| m.model.sector_angle_deg)
                ),
            )
        }
        Rung::Analytic => (None, None, "—".into(), String::new()),
    };
    Row { label, wall_s, steps: snap.steps, work_per_s, error, reference, note }
}

/// The case's name in the table: rung, scene, resolution, its bound and its cheaper model.
fn label_of(c: &Case) -> String {
    format!(
        "{} {} {:?}{}{}{}{}",
        c.rung.name(),
        c.preset,
        c.resolution,
        match c.discharge_s {
            Some(t) => format!(" {t:.0} s"),
            None if c.until > 0.0 => format!(" to {:.0} %", 100.0 * c.until),
            None => String::new(),
        },
        c.wedge_cg.map_or(String::new(), |(w, cg)| format!(" wedge {w:.0}° cg {cg}")),
        if c.poured { " poured" } else { "" },
        c.stiffness.iter().map(|s| format!(" E×{s}")).collect::<String>()
    )
}

/// The reduced-stiffness ladder of a scene: the scene at s = 1 once, then a row per s with the
/// levels' filling and steady discharge pressures against it, the speed-up, the rates and the flow
/// channels in the note.
fn stiffness_rows(c: &Case, mut scene: Scene, stop: &AtomicBool) -> Result<Vec<Row>, String> {
    scene.numerics.fem_stiffness_scale = Some(1.0);
    let (stiff, stiff_wall) = simulate(&scene, c.rung, c.resolution, c.until, c.discharge_s, stop)?;
    let b = RunFigures::of(&scene, &stiff);
    let rate = |f: &RunFigures| f.discharge_rate_kg_s.map_or("—".to_string(), |r| format!("{r:.3}"));
    let fcb = |f: &RunFigures| f.flow_channel.map_or("none".to_string(), |c| format!("{:.2} m", c.median_m));
    let base = label_of(&Case { stiffness: &[], ..c.clone() });
    let mut rows = Vec::new();
    for &s in c.stiffness {
        scene.numerics.fem_stiffness_scale = Some(s);
        let (soft, wall_s) = simulate(&scene, c.rung, c.resolution, c.until, c.discharge_s, stop)?;
        let a = RunFigures::of(&scene, &soft);
        rows.push(Row {
            label: format!("{base} E×{s}"),
            wall_s,
            steps: soft.steps,
            work_per_s: soft.metrics.fem().map(|m| m.element_steps_per_s),
            error: level_difference(&a, &b),
            reference: "the same scene at E × 1 (filling and steady discharge pressure at the levels)".into(),
            note: format!(
                "{:.2}× faster ({stiff_wall:.1} s at E × 1); rate {} vs {} kg/s; flow channel at the wall {} vs {}",
                stiff_wall / wall_s.max(1e-9),
                rate(&a),
                rate(&b),
                fcb(&a),
                fcb(&b)
            ),
        });
    }
    Ok(rows)
}

/// Runs `rung` on `scene` at `resolution` to the discharged fraction `until` (or `discharge_s`
/// of discharge); the final snapshot and the wall time, s. `stop` ends it with an error.
fn simulate(
    scene: &Scene,
    rung: Rung,
    resolution: Resolution,
    until: f64,
    discharge_s: Option<f64>,
    stop: &AtomicBool,
) -> Result<(Snapshot, f64), String> {
    let opts =
        RunOptions { resolution: Some(resolution), until_fraction: until, discharge_time_s: discharge_s };
    let mut solver = make_solver(rung, scene, &opts).map_err(|e| e.to_string())?;
    let start = Instant::now();
    if !advance_until_done(solver.as_mut(), CASE_SLICE, stop, |_| Ok(()), |_| {})? {
        return Err("interrupted".into());
    }
    Ok((solver.snapshot(), start.elapsed().as_secs_f64()))
}

/// The analytic rung: two worked examples computed by hand (to three significant figures: a
/// rounding error up to 0.25 % is the reference's own), and evaluations of the whole wall profile
/// per second on each preset.
fn analytic_rows() -> Vec<Row> {
    use siloscope_solvers::analytic::{discharge_rate, janssen};
    let mut rows = Vec::new();
    let timed = |f: &dyn Fn() -> f64| {
        let start = Instant::now();
        let v = std::hint::black_box(f());
        (v, start.elapsed().as_secs_f64())
    };
    // J1: d_c 4 m, γ 9 kN/m³, K 0.54, μ 0.4, z 10 m → p_hf 19.9 kPa
    let (p_hf, t) = timed(&|| janssen::janssen(1.0, 9.0, 0.54, 0.4, 10.0).p_hf);
    rows.push(Row {
        label: "analytic worked example J1 (Janssen)".into(),
        wall_s: t,
        steps: 1,
        work_per_s: None,
        error: Some((p_hf / 19.9 - 1.0).abs()),
        reference: "hand calculation, 3 significant figures".into(),
        note: format!("p_hf {p_hf:.3} kPa vs 19.9"),
    });
    // B1: Beverloo, ρ_b 1600 kg/m³, D_0 0.10 m, d 2 mm, C 0.58, k 1.5 → 8.52 kg/s
    let (w, t) = timed(&|| discharge_rate::beverloo(0.58, 1600.0, 0.10, 1.5, 0.002));
    rows.push(Row {
        label: "analytic worked example B1 (Beverloo)".into(),
        wall_s: t,
        steps: 1,
        work_per_s: None,
        error: Some((w / 8.52 - 1.0).abs()),
        reference: "hand calculation, 3 significant figures".into(),
        note: format!("{w:.3} kg/s vs 8.52"),
    });
    for name in ["edinburgh-flat", "leon-wheat"] {
        let Ok(scene) = resolve_preset(name) else { continue };
        let model = AnalyticModel::new(&scene);
        let heights = model.grid_heights(101);
        let n = 2000;
        let start = Instant::now();
        let mut sink = 0.0;
        for _ in 0..n {
            for &z in &heights {
                sink += model.at(z).en_fill;
            }
        }
        let wall = start.elapsed().as_secs_f64();
        std::hint::black_box(sink);
        rows.push(Row {
            label: format!("analytic {name} 101-point profile"),
            wall_s: wall / n as f64,
            steps: 1,
            work_per_s: Some(n as f64 * heights.len() as f64 / wall),
            error: None,
            reference: "is the reference".into(),
            note: "points per second in the work column".into(),
        });
    }
    rows
}

/// Writes the speed-against-error chart as `bench.svg` and `bench.png` into `dir`.
fn plot(rows: &[Row], dir: &Path) -> Result<(), String> {
    crate::plot::register_fonts();
    let (svg, png) = (dir.join("bench.svg"), dir.join("bench.png"));
    {
        let root = SVGBackend::new(&svg, (800, 500)).into_drawing_area();
        draw(rows, &root)?;
        root.present().map_err(|e| e.to_string())?;
    }
    let root = BitMapBackend::new(&png, (800, 500)).into_drawing_area();
    draw(rows, &root)?;
    root.present().map_err(|e| e.to_string())
}

fn draw<DB: DrawingBackend>(
    rows: &[Row],
    root: &DrawingArea<DB, plotters::coord::Shift>,
) -> Result<(), String> {
    let pts: Vec<(f64, f64, &str)> = rows
        .iter()
        .filter_map(|r| r.error.map(|e| (r.wall_s.max(1e-6), e.max(1e-4), r.label.as_str())))
        .collect();
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let x_max = pts.iter().map(|p| p.0).fold(1.0, f64::max) * 3.0;
    let mut chart = ChartBuilder::on(root)
        .caption("siloscope bench: wall time against error", ("sans-serif", 20))
        .margin(15)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d((1e-3..x_max).log_scale(), (1e-4..1.0).log_scale())
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .x_desc("wall time [s]")
        .y_desc("relative error against the reference")
        .draw()
        .map_err(|e| e.to_string())?;
    chart
        .draw_series(pts.iter().map(|(x, y, _)| Circle::new((*x, *y), 5, BLUE.filled())))
        .map_err(|e| e.to_string())?;
    chart
        .draw_series(pts.iter().map(|(x, y, l)| Text::new(l.to_string(), (*x, *y), ("sans-serif", 12))))
        .map_err(|e| e.to_string())?;
    Ok(())
}

/// The machine the bench ran on: CPU model (from /proc/cpuinfo where there is one) and cores.
fn machine() -> String {
    let model = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|t| {
            t.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split_once(':'))
                .map(|(_, m)| m.trim().to_string())
        })
        .unwrap_or_else(|| std::env::consts::ARCH.to_string());
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    format!("{model}, {cores} cores")
}

/// The header of `bench.csv`.
const CSV_HEADER: [&str; 8] =
    ["case", "wall_time_s", "steps", "work_per_s", "error", "reference", "note", "machine"];

/// `bench.csv` as text: one row per case, written by the csv crate (fields with commas quoted).
fn bench_csv(rows: &[Row], machine: &str) -> Result<String, String> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(CSV_HEADER).map_err(|e| e.to_string())?;
    for r in rows {
        w.write_record([
            r.label.clone(),
            r.wall_s.to_string(),
            r.steps.to_string(),
            r.work_per_s.map_or(String::new(), |x| x.to_string()),
            r.error.map_or(String::new(), |x| x.to_string()),
            r.reference.to_string(),
            r.note.clone(),
            machine.to_string(),
        ])
        .map_err(|e| e.to_string())?;
    }
    String::from_utf8(w.into_inner().map_err(|e| e.to_string())?).map_err(|e| e.to_string())
}

/// What a bench runs: its cases and the references from other codes.
pub struct Plan {
    references: Vec<Reference>,
    cases: Vec<Case>,
    /// The scenes of the FEM-against-DEM rows (`fem_dem`), with the fraction each runs to.
    fem_dem: Vec<(&'static str, f64)>,
}

/// The bench's references from other codes — the LIGGGHTS run kept in the repository, then each
/// `--reference` folder — and the cases to run: `cases(quick)` plus, for a reference of a preset
/// that none of them runs, a DEM case of its preset with its particle model (wedge, coarse
/// graining), run to 80 % discharged. A folder that cannot be read is a one-line error naming
/// `--reference`.
pub fn plan(quick: bool, folders: &[PathBuf]) -> Result<Plan, String> {
    let mut refs = vec![Reference::built_in()?];
    for dir in folders {
        refs.push(Reference::read(dir)?);
    }
    let mut cases = cases(quick);
    for r in &refs[1..] {
        if cases.iter().any(|c| c.preset == r.run.preset) {
            continue;
        }
        let scene = resolve_preset(&r.run.preset)
            .map_err(|e| format!("--reference {}: its preset: {e}", r.source))?;
        let case = Case::new(&r.run.preset, Rung::Dem, scene.numerics.resolution, 0.8);
        cases.push(Case { wedge_cg: r.model, ..case });
    }
    let fem_dem = if quick { Vec::new() } else { fem_dem::SCENES.to_vec() };
    Ok(Plan { references: refs, cases, fem_dem })
}

/// Wall-clock time of one solver advance of a case between two checks of the cancel flag.
const CASE_SLICE: Duration = Duration::from_millis(200);

/// `siloscope bench`: runs the plan and writes `bench.csv`, `bench.svg` and `bench.png` into
/// `out`; an error when a case failed (its row is left out, the others are written), an
/// interrupt's when `stop` ended it.
pub fn bench(plan: Plan, only: Option<&str>, out: &Path, stop: &Interrupt) -> Result<(), CliError> {
    stop.catch();
    run_bench(plan, only, out, stop.flag())
        .map_err(|e| if stop.is_set() { CliError::Interrupted(Some(e)) } else { CliError::Failed(e) })
}

fn run_bench(plan: Plan, only: Option<&str>, out: &Path, stop: &AtomicBool) -> Result<(), String> {
    let Plan { references, cases, fem_dem } = plan;
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let machine = machine();
    println!("machine: {machine}");
    let mut rows = analytic_rows();
    let mut failed = Vec::new();
    for c in cases {
        if only.is_some_and(|o| !label_of(&c).contains(o)) {
            continue;
        }
        if stop.load(Ordering::SeqCst) {
            failed.push(format!("{} {}: not run (interrupted)", c.rung.name(), c.preset));
            continue;
        }
        match run_case(&c, &references, stop) {
            Ok(r) => rows.extend(r),
            Err(e) => {
                eprintln!("failed: {} {}: {e}", c.rung.name(), c.preset);
                failed.push(format!("{} {}: {e}", c.rung.name(), c.preset));
            }
        }
    }
    for (preset, until) in fem_dem {
        if only.is_some_and(|o| !fem_dem::label(preset, until).contains(o)) {
            continue;
        }
        if stop.load(Ordering::SeqCst) {
            failed.push(format!("{}: not run (interrupted)", fem_dem::label(preset, until)));
            continue;
        }
        match fem_dem::rows(preset, until, stop) {
            Ok(r) => rows.extend(r),
            Err(e) => {
                eprintln!("failed: {}: {e}", fem_dem::label(preset, until));
                failed.push(format!("{}: {e}", fem_dem::label(preset, until)));
            }
        }
    }
    println!(
        "{:<44} {:>10} {:>9} {:>12} {:>9}  reference / note",
        "case", "wall [s]", "steps", "work/s", "error"
    );
    for r in &rows {
        let err = r.error.map_or("—".to_string(), |e| format!("{:.2} %", 100.0 * e));
        let work = r.work_per_s.map_or("—".to_string(), |w| format!("{w:.3e}"));
        println!(
            "{:<44} {:>10.3e} {:>9} {:>12} {:>9}  {}; {}",
            r.label, r.wall_s, r.steps, work, err, r.reference, r.note
        );
    }
    let csv_path = out.join("bench.csv");
    siloscope_solvers::engine::write_atomically(out, "bench.csv", &bench_csv(&rows, &machine)?)
        .map_err(|e| format!("{}: {e}", csv_path.display()))?;
    plot(&rows, out)?;
    eprintln!("wrote {}, bench.svg and bench.png", csv_path.display());
    if failed.is_empty() {
        Ok(())
    } else {
        Err(format!("{} case(s) failed: {}", failed.len(), failed.join("; ")))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The LIGGGHTS run kept in the repository reads as a run of spheres-200-30 with the figures
    /// its mass-out curve gives: the steady window and slope fitted anew from its discharge.csv
    /// (kg to 6 decimals) by the library's own definitions give the rate its summary.json
    /// reports to 0.01 %; it has the scene's three levels, each with a filling and a steady
    /// discharge pressure, and the particle model of the export (the full circle, grain × 1).
    #[test]
    fn the_liggghts_run_in_the_repository_reads_as_its_own_curve() {
        use siloscope_solvers::probes::{rate_over, steady_window};
        let r = Reference::built_in().unwrap();
        assert_eq!((r.run.preset.as_str(), r.run.label()), ("spheres-200-30", "LIGGGHTS"));
        let total = r.run.mass_out.last().unwrap().1 / r.run.discharged_fraction;
        let window = steady_window(&r.run.mass_out, total).unwrap();
        let refit = rate_over(&r.run.mass_out, window).unwrap().rate_kg_s;
        let reported = r.run.figures.discharge_rate_kg_s.unwrap();
        assert!((refit / reported - 1.0).abs() < 1e-4, "{refit} against {reported}");
        assert_eq!(r.run.figures.levels.len(), 3);
        assert!(
            r.run.figures.levels.iter().all(|l| l.p_fill_kpa.is_some() && l.p_discharge_mean_kpa.is_some())
        );
        assert_eq!(r.model, Some((360.0, 1.0)));
    }

    /// A note or reference with commas and quotes stays one field: every row of `bench.csv` has the
    /// header's width and reads back the text it was given.
    #[test]
    fn bench_csv_rows_have_the_header_width_whatever_the_notes_hold() {
        let rows = vec![Row {
            label: "fem edinburgh-flat Coarse".into(),
            wall_s: 1.5,
            steps: 10,
            work_per_s: None,
            error: Some(0.034),
            reference: "Beverloo (C 0.58, k 1.5, Rose–Tanaka)".into(),
            note: "690 elements, \"subcycled\", 0.71 kg/s vs 0.80".into(),
        }];
        let text = bench_csv(&rows, "some CPU, 2 cores").unwrap();
        let mut r = csv::Reader::from_reader(text.as_bytes());
        assert_eq!(r.headers().unwrap().len(), CSV_HEADER.len());
        let recs: Vec<csv::StringRecord> = r.records().map(Result::unwrap).collect();
        assert_eq!(recs.len(), 1);
        assert_eq!(recs[0].len(), CSV_HEADER.len());
        assert_eq!(&recs[0][5], rows[0].reference);
        assert_eq!(&recs[0][6], rows[0].note);
        assert_eq!(&recs[0][4], "0.034");
    }
}
