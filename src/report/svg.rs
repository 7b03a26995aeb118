//! The report's plots as inline SVG (plotters' SVG backend into a string): wall pressure against
//! height with its curves, and one figure of a sweep against the varied parameter.

use plotters::prelude::*;

/// One curve of a plot: its legend name, colour, line or points, and its points (x, y).
#[derive(Clone)]
pub struct Series {
    /// The legend's name.
    pub name: String,
    /// Its colour.
    pub colour: RGBColor,
    /// Drawn as points instead of a line (measurements, sweep cases).
    pub points: bool,
    /// The (x, y) points.
    pub data: Vec<(f64, f64)>,
}

/// Size of a plot, pixels.
const SIZE: (u32, u32) = (640, 420);

/// A plot of `series` with axis labels `x` and `y` and a title, as an `<svg>` element; `None`
/// when no series has a finite point.
pub fn plot(title: &str, x: &str, y: &str, series: &[Series]) -> Option<String> {
    let finite = |p: &&(f64, f64)| p.0.is_finite() && p.1.is_finite();
    let all: Vec<(f64, f64)> = series.iter().flat_map(|s| s.data.iter().filter(finite).copied()).collect();
    if all.is_empty() {
        return None;
    }
    let range = |v: &mut dyn Iterator<Item = f64>| {
        let (lo, hi) = v.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| (a.min(x), b.max(x)));
        let pad = if hi > lo { 0.05 * (hi - lo) } else { 0.05 * hi.abs().max(1e-3) };
        (lo.min(0.0).min(lo - pad), hi + pad)
    };
    let (x0, x1) = range(&mut all.iter().map(|p| p.0));
    let (y0, y1) = range(&mut all.iter().map(|p| p.1));
    crate::plot::register_fonts();
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, SIZE).into_drawing_area();
        root.fill(&WHITE).ok()?;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 18))
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(55)
            .build_cartesian_2d(x0..x1, y0..y1)
            .ok()?;
        chart.configure_mesh().x_desc(x).y_desc(y).light_line_style(WHITE.mix(0.0)).draw().ok()?;
        for s in series {
            let data: Vec<(f64, f64)> = s.data.iter().filter(finite).copied().collect();
            if data.is_empty() {
                continue;
            }
            let colour = s.colour;
            if s.points {
                chart
                    .draw_series(data.iter().map(|&p| Circle::new(p, 4, colour.filled())))
                    .ok()?
                    .label(s.name.as_str())
                    .legend(move |(x, y)| Circle::new((x + 10, y), 4, colour.filled()));
            } else {
                chart
                    .draw_series(LineSeries::new(data, colour.stroke_width(2)))
                    .ok()?
                    .label(s.name.as_str())
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
                    });
            }
        }
        chart.configure_series_labels().background_style(WHITE.mix(0.85)).border_style(BLACK).draw().ok()?;
        root.present().ok()?;
    }
    // the backend writes an XML declaration before the element; inline HTML takes the element
    Some(out.find("<svg").map_or(out.clone(), |i| out[i..].to_string()))
}
