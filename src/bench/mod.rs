//! `siloscope bench`: speed against error for every rung on the scenes that have a reference —
//! a table on stdout, `bench.csv` and a log–log plot `bench.svg` / `bench.png` (wall time against
//! error), with the machine they ran on. The cases are a registry ([`cases`]): each names its
//! scene, how it runs and what it is set against, in its family's file.

mod analytic;
mod case;
mod dem;
mod fem;
mod fem_dem;
mod reference;
mod row;

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

use siloscope_solvers::scene::{Resolution, resolve_preset};

use case::{Case, Run};
use dem::{DemCase, DemReference};
use fem::{FemCase, FemReference, Ladder, WANG_LU_OOI_2015};
use reference::Reference;
use row::Row;

use crate::error::CliError;
use crate::interrupt::Interrupt;
use crate::plot::{BenchPoint, bench_plots};

/// The bench's simulated cases, in the table's order: the quick ones, then (without `quick`) the
/// rest; the FEM-against-DEM rows come after every other case (see [`plan`]).
fn cases(quick: bool) -> Vec<Box<dyn Case>> {
    use Resolution::*;
    let mut v: Vec<Box<dyn Case>> = vec![
        Box::new(FemCase::theory("edinburgh-flat", Coarse, 0.0)),
        Box::new(DemCase::theory(Run::dem("classroom", Coarse, 0.6))),
        Box::new(FemCase::theory("classroom", Coarse, 0.3)),
    ];
    if quick {
        return v;
    }
    v.push(Box::new(FemCase::theory("edinburgh-flat", Medium, 0.0)));
    let discharge = Run::fem("edinburgh-flat", Coarse, 0.1);
    let against = vec![FemReference::Theory, FemReference::FlowChannel(WANG_LU_OOI_2015)];
    v.push(Box::new(FemCase { run: discharge, against }));
    // the quick case already has this run against Beverloo: only the comparison
    let classroom = Run::fem("classroom", Coarse, 0.3);
    v.push(Box::new(FemCase { run: classroom, against: vec![FemReference::MediumMesh] }));
    // poured at once, as the LIGGGHTS run they are set against (docs/validation.md D2, D4)
    v.push(Box::new(DemCase::theory(Run { poured: true, ..Run::dem("spheres-200-30", Fine, 0.8) })));
    // the ladder of cheaper particle models of the same scene, against the same references
    for wedge_cg in [(90.0, 1.0), (90.0, 1.2), (90.0, 1.4)] {
        let run = Run { wedge_cg: Some(wedge_cg), poured: true, ..Run::dem("spheres-200-30", Coarse, 0.8) };
        v.push(Box::new(DemCase::theory(run)));
    }
    // the live views' level of the classroom against its coarse level (docs/validation.md D6)
    let live = Run::dem("classroom", Live, 0.6);
    v.push(Box::new(DemCase { run: live, against: vec![DemReference::Theory, DemReference::Level(Coarse)] }));
    // a clump silo's coarse level through its widened outlet (docs/validation.md D1b)
    v.push(Box::new(DemCase::theory(Run::dem("wheat-200-60", Coarse, 0.8))));
    // the reduced-stiffness ladder of the continuum, each against the same scene at s = 1
    v.push(Box::new(Ladder { run: Run::fem("classroom", Coarse, 0.3), factors: &[0.25, 0.1] }));
    let corn = Run { discharge_s: Some(10.0), ..Run::fem("corn-hopper-insert", Coarse, 1.0) };
    v.push(Box::new(Ladder { run: corn, factors: &[0.25, 0.1] }));
    v.push(Box::new(Ladder { run: Run::fem("edinburgh-flat", Coarse, 0.1), factors: &[0.25] }));
    v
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
    cases: Vec<Box<dyn Case>>,
}

/// The bench's references from other codes — the LIGGGHTS run kept in the repository, then each
/// `--reference` folder — and the cases to run: `cases(quick)`, then for a reference of a preset
/// that none of them runs a DEM case of its preset with its particle model (wedge, coarse
/// graining), run to 80 % discharged, then (without `quick`) the FEM-against-DEM rows. A folder
/// that cannot be read is a one-line error naming `--reference`.
pub fn plan(quick: bool, folders: &[PathBuf]) -> Result<Plan, String> {
    let mut refs = vec![Reference::built_in()?];
    for dir in folders {
        refs.push(Reference::read(dir)?);
    }
    let mut cases = cases(quick);
    for r in &refs[1..] {
        if cases.iter().any(|c| c.preset() == Some(r.run.preset.as_str())) {
            continue;
        }
        let scene = resolve_preset(&r.run.preset)
            .map_err(|e| format!("--reference {}: its preset: {e}", r.source))?;
        let run = Run::dem(&r.run.preset, scene.numerics.resolution, 0.8);
        cases.push(Box::new(DemCase::theory(Run { wedge_cg: r.model, ..run })));
    }
    if !quick {
        cases.extend(fem_dem::CASES.map(|c| Box::new(c) as Box<dyn Case>));
    }
    Ok(Plan { references: refs, cases })
}

/// `siloscope bench`: runs the plan and writes `bench.csv`, `bench.svg` and `bench.png` into
/// `out`; an error when a case failed (its row is left out, the others are written), an
/// interrupt's when `stop` ended it.
pub fn bench(plan: Plan, only: Option<&str>, out: &Path, stop: &Interrupt) -> Result<(), CliError> {
    stop.catch();
    run_bench(plan, only, out, stop.flag())
        .map_err(|e| if stop.is_set() { CliError::Interrupted(Some(e)) } else { CliError::Failed(e) })
}

/// The bench itself: the analytic rows, then each case whose name contains `only`, the table on
/// stdout and the files in `out`; the failed cases' lines as one error.
fn run_bench(plan: Plan, only: Option<&str>, out: &Path, stop: &AtomicBool) -> Result<(), String> {
    let Plan { references, cases } = plan;
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let machine = machine();
    println!("machine: {machine}");
    let mut rows = analytic::rows();
    let mut failed = Vec::new();
    for c in cases {
        if only.is_some_and(|o| !c.name().contains(o)) {
            continue;
        }
        if stop.load(Ordering::SeqCst) {
            failed.push(format!("{}: not run (interrupted)", c.failure_name()));
            continue;
        }
        match c.rows(&references, stop) {
            Ok(r) => rows.extend(r),
            Err(e) => {
                eprintln!("failed: {}: {e}", c.failure_name());
                failed.push(format!("{}: {e}", c.failure_name()));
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
    let points: Vec<BenchPoint> = rows
        .iter()
        .filter_map(|r| r.error.map(|error| BenchPoint { wall_s: r.wall_s, error, label: &r.label }))
        .collect();
    bench_plots(&points, out)?;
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

    /// The registry's names are the table's labels in the table's order: the quick cases first
    /// (and alone with `--quick`), the FEM against the DEM last.
    #[test]
    fn the_registry_names_its_cases_in_the_tables_order() {
        let names: Vec<String> = plan(false, &[]).unwrap().cases.iter().map(|c| c.name()).collect();
        let expected = [
            "fem edinburgh-flat Coarse",
            "dem classroom Coarse to 60 %",
            "fem classroom Coarse to 30 %",
            "fem edinburgh-flat Medium",
            "fem edinburgh-flat Coarse to 10 %",
            "fem classroom Coarse to 30 %",
            "dem spheres-200-30 Fine to 80 % poured",
            "dem spheres-200-30 Coarse to 80 % wedge 90° cg 1 poured",
            "dem spheres-200-30 Coarse to 80 % wedge 90° cg 1.2 poured",
            "dem spheres-200-30 Coarse to 80 % wedge 90° cg 1.4 poured",
            "dem classroom Live to 60 %",
            "dem wheat-200-60 Coarse to 80 %",
            "fem classroom Coarse to 30 % E×0.25 E×0.1",
            "fem corn-hopper-insert Coarse 10 s E×0.25 E×0.1",
            "fem edinburgh-flat Coarse to 10 % E×0.25",
            "fem against dem on flat-model to 30 %",
            "fem against dem on classroom to 30 %",
        ];
        assert_eq!(names, expected);
        let quick: Vec<String> = plan(true, &[]).unwrap().cases.iter().map(|c| c.name()).collect();
        assert_eq!(quick, expected[..3]);
    }
}
