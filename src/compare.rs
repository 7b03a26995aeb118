//! `siloscope compare A B`: two run folders of one scene side by side, band by band
//! (`engine::RunComparison`): a table on stdout and, with `--out`, `compare.csv` and a plot of both
//! runs' filling and steady-discharge profiles with their costs (`compare.svg`, `compare.png`).

use std::path::{Path, PathBuf};

use clap::Args;
use plotters::coord::Shift;
use plotters::prelude::*;
use siloscope_solvers::engine::{CYLINDER_BANDS, RunComparison, RunCurves};
use siloscope_solvers::scene::{Scene, resolve_preset};

use crate::error::CliError;

#[derive(Debug, Clone, Args)]
pub struct CompareArgs {
    /// The run compared (e.g. the FEM's folder).
    pub a: PathBuf,
    /// The reference run (e.g. the DEM's or an imported LIGGGHTS folder).
    pub b: PathBuf,
    /// The scene whose silo defines the bands (default: the preset A's summary names).
    #[arg(long, short)]
    pub preset: Option<String>,
    /// Bands the cylinder's fill is split into (the hopper's wall gets two).
    #[arg(long, default_value_t = CYLINDER_BANDS as u16, value_parser = clap::value_parser!(u16).range(1..=100))]
    pub bands: u16,
    /// A folder for compare.csv, compare.svg and compare.png.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// `siloscope compare A B`: the table on stdout and, with `--out`, its files; bad input for a
/// folder or a preset that cannot be read, a failure for an output that cannot be written.
pub fn compare_command(args: &CompareArgs) -> Result<(), CliError> {
    let read = |p: &PathBuf, name: &str| RunCurves::read(p).map_err(|e| format!("{name} {e}"));
    let (a, b) = match (read(&args.a, "A:"), read(&args.b, "B:")) {
        (Ok(a), Ok(b)) => (a, b),
        (Err(e), _) | (_, Err(e)) => return Err(CliError::BadInput(e)),
    };
    let name = args.preset.clone().unwrap_or_else(|| a.preset.clone());
    let scene = resolve_preset(&name).map_err(|e| CliError::BadInput(format!("--preset: {e}")))?;
    let c = RunComparison::of(&scene.geometry, &a, &b, usize::from(args.bands));
    println!(
        "{} ({}) against {} ({}) on {}:\n",
        args.a.display(),
        c.labels[0],
        args.b.display(),
        c.labels[1],
        scene.name
    );
    print!("{}", c.table());
    if let Some(dir) = &args.out {
        std::fs::create_dir_all(dir)
            .map_err(|e| CliError::BadInput(format!("--out {}: {e}", dir.display())))?;
        std::fs::write(dir.join("compare.csv"), c.csv())
            .map_err(|e| e.to_string())
            .and_then(|()| compare_plots(&scene, &a, &b, &c, dir))
            .map_err(|e| CliError::Failed(format!("--out {}: {e}", dir.display())))?;
        println!("\nwrote {}", dir.join("compare.csv").display());
    }
    Ok(())
}

/// Writes `compare.svg` and `compare.png` into `dir`: both runs' filling and steady-discharge
/// profiles against height, their band means as markers, their costs in the legend.
pub fn compare_plots(
    scene: &Scene,
    a: &RunCurves,
    b: &RunCurves,
    c: &RunComparison,
    dir: &Path,
) -> Result<(), String> {
    crate::plot::register_fonts();
    let (svg, png) = (dir.join("compare.svg"), dir.join("compare.png"));
    {
        let root = SVGBackend::new(&svg, SIZE).into_drawing_area();
        draw(scene, a, b, c, &root)?;
        root.present().map_err(|e| e.to_string())?;
    }
    let root = BitMapBackend::new(&png, SIZE).into_drawing_area();
    draw(scene, a, b, c, &root)?;
    root.present().map_err(|e| e.to_string())
}

/// Size of the figure, pixels.
const SIZE: (u32, u32) = (1100, 620);

fn draw<DB: DrawingBackend>(
    scene: &Scene,
    a: &RunCurves,
    b: &RunCurves,
    c: &RunComparison,
    root: &DrawingArea<DB, Shift>,
) -> Result<(), String> {
    let e = |x: DrawingAreaErrorKind<DB::ErrorType>| x.to_string();
    root.fill(&WHITE).map_err(e)?;
    let cost = |t: Option<f64>| t.map_or("cost unknown".to_string(), |t| format!("{t:.1} s"));
    let title = format!(
        "{}: {} ({}) against {} ({})",
        scene.name,
        c.labels[0],
        cost(c.wall_time_s[0]),
        c.labels[1],
        cost(c.wall_time_s[1])
    );
    let (top, body) = root.split_vertically(40);
    top.titled(&title, ("sans-serif", 20)).map_err(e)?;
    let steady =
        |r: &RunCurves| if r.steady.samples.is_empty() { r.discharge.clone() } else { r.steady.clone() };
    let panels = [
        ("filling", a.filling.clone(), b.filling.clone(), true),
        ("steady discharge", steady(a), steady(b), false),
    ];
    let top_z = scene.geometry.surface_z() * 1.05;
    let p_max = panels
        .iter()
        .flat_map(|(_, pa, pb, _)| pa.samples.iter().chain(&pb.samples))
        .filter(|s| s.z_m <= top_z)
        .map(|s| s.p_normal_pa * 1e-3)
        .filter(|p| p.is_finite())
        .fold(0.1, f64::max)
        * 1.1;
    let colours = [RGBColor(31, 119, 180), RGBColor(230, 120, 20)];
    // Janssen's filling pressure with the scene's K and μ (docs/theory.md §1.1), for the left panel
    let model = siloscope_solvers::analytic::AnalyticModel::new(scene);
    let janssen: Vec<(f64, f64)> = (0..=100)
        .map(|i| scene.geometry.transition_z() + scene.geometry.fill_height() * f64::from(i) / 100.0)
        .filter_map(|z| model.at(z).janssen.map(|j| (j.p_hf * 1e-3, z)))
        .collect();
    for (area, (name, pa, pb, fill)) in body.split_evenly((1, 2)).iter().zip(panels) {
        let mut chart = ChartBuilder::on(area)
            .caption(format!("{name} wall pressure"), ("sans-serif", 16))
            .margin(12)
            .x_label_area_size(36)
            .y_label_area_size(48)
            .build_cartesian_2d(0.0..p_max, 0.0..top_z)
            .map_err(e)?;
        chart
            .configure_mesh()
            .x_desc("normal pressure [kPa]")
            .y_desc("height above the outlet [m]")
            .label_style(("sans-serif", 13))
            .draw()
            .map_err(e)?;
        if fill && !janssen.is_empty() {
            let grey = RGBColor(120, 120, 120);
            chart
                .draw_series(DashedLineSeries::new(janssen.iter().copied(), 6, 4, grey.stroke_width(1)))
                .map_err(e)?
                .label(format!(
                    "Janssen (K {:.2}, μ {:.2})",
                    scene.bulk.k_filling(),
                    scene.bulk.wall_friction_filling
                ))
                .legend(move |(x, y)| PathElement::new([(x, y), (x + 16, y)], grey));
        }
        for (k, (profile, label, cost_s)) in
            [(&pa, &c.labels[0], c.wall_time_s[0]), (&pb, &c.labels[1], c.wall_time_s[1])]
                .into_iter()
                .enumerate()
        {
            let pts: Vec<(f64, f64)> = profile
                .samples
                .iter()
                .filter(|s| s.z_m <= top_z && s.p_normal_pa.is_finite())
                .map(|s| (s.p_normal_pa * 1e-3, s.z_m))
                .collect();
            let colour = colours[k];
            chart
                .draw_series(LineSeries::new(pts, colour.stroke_width(if k == 0 { 2 } else { 1 })))
                .map_err(e)?
                .label(format!("{label} ({})", cost(cost_s)))
                .legend(move |(x, y)| PathElement::new([(x, y), (x + 16, y)], colour.stroke_width(2)));
            let means: Vec<(f64, f64)> = c
                .rows
                .iter()
                .filter_map(|r| {
                    let f = if k == 0 { r.a } else { r.b };
                    let p = if fill { f.fill_pa } else { f.steady_pa }?;
                    Some((p * 1e-3, 0.5 * (r.band.z_lo + r.band.z_hi)))
                })
                .collect();
            chart
                .draw_series(means.iter().map(|&(p, z)| {
                    if k == 0 {
                        EmptyElement::at((p, z)) + Rectangle::new([(-5, -5), (5, 5)], colour.filled())
                    } else {
                        EmptyElement::at((p, z)) + Rectangle::new([(-5, -5), (5, 5)], colour.stroke_width(2))
                    }
                }))
                .map_err(e)?;
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 13))
            .draw()
            .map_err(e)?;
    }
    Ok(())
}
