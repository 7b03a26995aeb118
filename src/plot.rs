//! The command line's plots (plotters): the sweep's four panels and the bench's speed-against-error
//! chart, each as SVG and PNG. Text uses the Ubuntu Light face shipped inside the binary, so a PNG
//! draws the same on a machine without system fonts.

use std::path::Path;
use std::sync::Once;

use plotters::coord::Shift;
use plotters::prelude::*;
use siloscope_solvers::sweep::{
    CaseRow, CaseStatus, DISCHARGE_RATE, FLOW_CHANNEL_HEIGHT, Figure, PEAK_RATIO, SweepReport,
    TRANSITION_PRESSURE,
};

/// Registers the embedded font as plotters' "sans-serif" (once per process).
pub fn register_fonts() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        for style in [FontStyle::Normal, FontStyle::Bold] {
            let _ = plotters::style::register_font("sans-serif", style, epaint_default_fonts::UBUNTU_LIGHT);
        }
    });
}

/// Size of the sweep's figure, pixels.
const SWEEP_SIZE: (u32, u32) = (1100, 800);

/// The sweep figure's panels, each a figure of the cases against the first varied parameter.
const PANELS: [Figure; 4] = [TRANSITION_PRESSURE, PEAK_RATIO, FLOW_CHANNEL_HEIGHT, DISCHARGE_RATE];

/// Writes `sweep.svg` and `sweep.png` into `dir`.
pub fn sweep_plots(report: &SweepReport, dir: &Path) -> Result<(), String> {
    register_fonts();
    let svg = dir.join("sweep.svg");
    let png = dir.join("sweep.png");
    {
        let root = SVGBackend::new(&svg, SWEEP_SIZE).into_drawing_area();
        draw_sweep(report, &root)?;
        root.present().map_err(|e| e.to_string())?;
    }
    let root = BitMapBackend::new(&png, SWEEP_SIZE).into_drawing_area();
    draw_sweep(report, &root)?;
    root.present().map_err(|e| e.to_string())
}

/// A panel's value axis for the values `ys`: their range (0–1 for none), a spread under 4 % of
/// the value drawn as ±2 % so that noise does not look like a trend, and the padding above and
/// below (a tenth of the range).
fn value_range(ys: impl Iterator<Item = f64>) -> (f64, f64, f64) {
    let (mut y0, mut y1) = ys.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), y| (a.min(y), b.max(y)));
    if !y0.is_finite() {
        (y0, y1) = (0.0, 1.0);
    }
    let mid = 0.5 * (y0 + y1);
    if y1 - y0 < 0.04 * mid.abs() {
        (y0, y1) = (mid - 0.02 * mid.abs(), mid + 0.02 * mid.abs());
    }
    let ypad = if y1 > y0 { 0.1 * (y1 - y0) } else { 0.1 * y1.abs().max(1e-3) };
    (y0, y1, ypad)
}

/// The report's rows with an insert, for the plots.
fn insert_rows(report: &SweepReport) -> impl Iterator<Item = &CaseRow> {
    report.rows.iter().filter(|r| r.case.insert)
}

fn draw_sweep<DB: DrawingBackend>(report: &SweepReport, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
    let e = |x: DrawingAreaErrorKind<DB::ErrorType>| x.to_string();
    root.fill(&WHITE).map_err(e)?;
    let Some(first) = report.vary.first() else { return Ok(()) };
    let title = format!(
        "siloscope sweep: {} ({}), {}",
        report.preset,
        report.rung.name(),
        match report.discharge_time_s {
            Some(t) => format!("{t} s of discharge per case"),
            None => format!("to {:.0} % discharged per case", 100.0 * report.until_fraction),
        }
    );
    let (top, body) = root.split_vertically(40);
    top.titled(&title, ("sans-serif", 22)).map_err(e)?;
    let reference = report.rows.iter().find(|r| !r.case.insert && r.status == CaseStatus::Ok);
    let x_of = |r: &CaseRow| r.case.values.iter().find(|(p, _)| *p == first.parameter).map(|p| p.1);
    // the range of the cases, widened to a reference run's insert outside it
    let (lo, hi) = report
        .references
        .iter()
        .filter(|r| r.row.case.insert)
        .filter_map(|r| x_of(&r.row))
        .fold((first.from.min(first.to), first.from.max(first.to)), |(a, b), x| (a.min(x), b.max(x)));
    let pad = if hi > lo { 0.05 * (hi - lo) } else { 0.05 * hi.abs().max(0.1) };
    let (x0, x1) = (lo - pad, hi + pad);
    for (area, panel) in body.split_evenly((2, 2)).iter().zip(PANELS) {
        let pts: Vec<(f64, f64)> = insert_rows(report)
            .filter(|r| r.status == CaseStatus::Ok)
            .filter_map(|r| Some((x_of(r)?, (panel.value)(r)?)))
            .collect();
        let failed: Vec<f64> =
            insert_rows(report).filter(|r| r.status != CaseStatus::Ok).filter_map(x_of).collect();
        let ref_y = reference.and_then(|r| (panel.value)(r));
        // the reference runs (`--reference`): a marker at their insert's value, a dashed line for
        // one without insert
        let others: Vec<(&str, Option<f64>, f64)> = report
            .references
            .iter()
            .filter_map(|r| {
                Some((
                    r.label.as_str(),
                    r.row.case.insert.then(|| x_of(&r.row)).flatten(),
                    (panel.value)(&r.row)?,
                ))
            })
            .collect();
        let (y0, y1, ypad) =
            value_range(pts.iter().map(|p| p.1).chain(ref_y).chain(others.iter().map(|o| o.2)));
        let mut chart = ChartBuilder::on(area)
            .caption(format!("{} [{}]", panel.title, panel.unit), ("sans-serif", 16))
            .margin(12)
            .x_label_area_size(36)
            .y_label_area_size(56)
            .build_cartesian_2d(x0..x1, (y0 - ypad)..(y1 + ypad))
            .map_err(e)?;
        chart
            .configure_mesh()
            .x_desc(first.parameter.label())
            .label_style(("sans-serif", 13))
            .draw()
            .map_err(e)?;
        if let Some(y) = ref_y {
            chart
                .draw_series(LineSeries::new([(x0, y), (x1, y)], RGBColor(120, 120, 120).stroke_width(2)))
                .map_err(e)?
                .label("without the insert")
                .legend(|(x, y)| PathElement::new([(x, y), (x + 16, y)], RGBColor(120, 120, 120)));
        }
        chart.draw_series(LineSeries::new(pts.iter().copied(), BLUE.stroke_width(2))).map_err(e)?;
        chart
            .draw_series(pts.iter().map(|&(x, y)| Circle::new((x, y), 4, BLUE.filled())))
            .map_err(e)?
            .label("with the insert")
            .legend(|(x, y)| Circle::new((x + 8, y), 4, BLUE.filled()));
        chart
            .draw_series(failed.iter().map(|&x| Cross::new((x, y0 - 0.5 * ypad), 5, RED.stroke_width(2))))
            .map_err(e)?;
        for (label, x, y) in &others {
            let colour = RGBColor(230, 110, 40);
            match x {
                Some(x) => chart
                    .draw_series([TriangleMarker::new((*x, *y), 7, colour.filled())])
                    .map_err(e)?
                    .label(*label)
                    .legend(move |(px, py)| TriangleMarker::new((px + 8, py), 6, colour.filled())),
                None => chart
                    .draw_series(DashedLineSeries::new([(x0, *y), (x1, *y)], 8, 5, colour.stroke_width(2)))
                    .map_err(e)?
                    .label(format!("{label} without the insert"))
                    .legend(move |(px, py)| PathElement::new([(px, py), (px + 16, py)], colour)),
            };
        }
        chart
            .configure_series_labels()
            .label_font(("sans-serif", 12))
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(e)?;
    }
    Ok(())
}

/// A labelled point of the bench's chart: a row with an error.
pub struct BenchPoint<'a> {
    /// The row's wall time, s (drawn at no less than 1 µs).
    pub wall_s: f64,
    /// Its relative error against its reference, a fraction (drawn at no less than 1e-4).
    pub error: f64,
    /// The row's label, written beside the point.
    pub label: &'a str,
}

/// Size of the bench's chart, pixels.
const BENCH_SIZE: (u32, u32) = (800, 500);

/// Writes the bench's speed-against-error chart of `points` as `bench.svg` and `bench.png` into
/// `dir`: a log–log plot of wall time against error.
pub fn bench_plots(points: &[BenchPoint], dir: &Path) -> Result<(), String> {
    register_fonts();
    let (svg, png) = (dir.join("bench.svg"), dir.join("bench.png"));
    {
        let root = SVGBackend::new(&svg, BENCH_SIZE).into_drawing_area();
        draw_bench(points, &root)?;
        root.present().map_err(|e| e.to_string())?;
    }
    let root = BitMapBackend::new(&png, BENCH_SIZE).into_drawing_area();
    draw_bench(points, &root)?;
    root.present().map_err(|e| e.to_string())
}

fn draw_bench<DB: DrawingBackend>(
    points: &[BenchPoint],
    root: &DrawingArea<DB, Shift>,
) -> Result<(), String> {
    let pts: Vec<(f64, f64, &str)> =
        points.iter().map(|p| (p.wall_s.max(1e-6), p.error.max(1e-4), p.label)).collect();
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
