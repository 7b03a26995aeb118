//! The live plots (egui_plot): wall normal pressure against height — theory and simulation — wall
//! shear, and mass out against time with the Beverloo line. Legends toggle curves; the hover
//! read-out is in kPa (or kg) and m (or s).

use egui_plot::{HoverPosition, Legend, Line, Plot, PlotPoints};
use siloscope_solvers::engine::Update;
use siloscope_solvers::snapshot::{Rung, Stage, WallProfile};

use super::theme;
use crate::model::Model;

/// A profile as plot points (p kPa, z m), normal or shear.
fn profile_points(p: &WallProfile, shear: bool) -> Vec<[f64; 2]> {
    p.samples
        .iter()
        .map(|s| [1e-3 * if shear { s.p_shear_pa } else { s.p_normal_pa }, s.z_m])
        .filter(|p| p[0].is_finite())
        .collect()
}

fn curve(c: &[(f64, f64)]) -> Vec<[f64; 2]> {
    c.iter().filter(|p| p.0.is_finite()).map(|&(p, z)| [p, z]).collect()
}

/// The pressure curves drawn, by legend name, as (p kPa, z m): the analytic ones always, the
/// simulation's when the engine has them. Tests read the same list the plot draws.
pub fn pressure_curves(model: &Model) -> Vec<(&'static str, egui::Color32, Vec<[f64; 2]>)> {
    let c = &model.curves;
    let mut v = vec![
        ("Janssen", theme::JANSSEN, curve(&c.janssen)),
        ("EN 1991-4 filling", theme::EN_FILL, curve(&c.en_fill)),
        ("EN 1991-4 discharge", theme::EN_DISCHARGE, curve(&c.en_discharge)),
        ("kinematic (insert-aware)", theme::KINEMATIC, curve(&c.kinematic)),
    ];
    if !c.en_envelope.is_empty() {
        v.push(("EN 1991-4 characteristic envelope", theme::EN_ENVELOPE, curve(&c.en_envelope)));
    }
    match model.sides() {
        // side by side: each run's filling and discharge average once it discharges, its profile
        // now before, named by its rung
        Some(sides) => {
            for (rung, u) in sides {
                let Some(s) = u.map(|u| &u.snapshot) else { continue };
                let (names, colour, fill_colour) = match rung {
                    Rung::Dem => {
                        (["DEM now", "DEM filling", "DEM discharge (average)"], theme::DEM, theme::DEM_FILL)
                    }
                    _ => (["FEM now", "FEM filling", "FEM discharge (average)"], theme::FEM, theme::FEM_FILL),
                };
                let discharging = matches!(s.stage, Stage::Discharge | Stage::Done);
                match (&s.wall_filling, &s.wall_discharge_avg) {
                    (Some(f), avg) if discharging => {
                        v.push((names[1], fill_colour, profile_points(f, false)));
                        match avg {
                            Some(a) => v.push((names[2], colour, profile_points(a, false))),
                            None => v.push((names[0], colour, profile_points(&s.wall_now, false))),
                        }
                    }
                    _ => v.push((names[0], colour, profile_points(&s.wall_now, false))),
                }
            }
        }
        None => {
            if let Some(u) = model.current_update().filter(|u| u.rung != Rung::Analytic) {
                let s = &u.snapshot;
                if let Some(f) = &s.wall_filling {
                    v.push(("simulated filling", theme::SIM_FILL, profile_points(f, false)));
                }
                if let Some(a) = &s.wall_discharge_avg {
                    v.push(("simulated discharge (average)", theme::SIM_AVG, profile_points(a, false)));
                }
                v.push(("simulated now", theme::SIM_NOW, profile_points(&s.wall_now, false)));
            }
        }
    }
    if let Some(r) = &model.reference {
        let liggghts = r.solver == "liggghts";
        let (fill, avg) = if liggghts {
            ("LIGGGHTS filling", "LIGGGHTS discharge (average)")
        } else {
            ("reference filling", "reference discharge (average)")
        };
        v.push((fill, theme::REFERENCE.gamma_multiply(0.6), profile_points(&r.filling, false)));
        v.push((avg, theme::REFERENCE, profile_points(&r.discharge, false)));
    }
    v
}

/// The mass-out curves drawn, by legend name, as (t s, m kg): the run shown, or side by side
/// both runs, each once it has discharged anything. Tests read the same list the plot draws.
pub fn mass_out_curves(model: &Model) -> Vec<(&'static str, egui::Color32, Vec<[f64; 2]>)> {
    let series =
        |u: &Update| -> Vec<[f64; 2]> { u.snapshot.discharge_series.iter().map(|&(t, m)| [t, m]).collect() };
    let runs: Vec<(&'static str, egui::Color32, Option<&Update>)> = match model.sides() {
        Some(sides) => sides
            .into_iter()
            .map(|(r, u)| match r {
                Rung::Dem => ("DEM", theme::DEM, u),
                _ => ("FEM", theme::FEM, u),
            })
            .collect(),
        None => vec![("simulated", theme::SIM_NOW, model.current_update())],
    };
    runs.into_iter()
        .filter_map(|(n, c, u)| u.filter(|u| u.rung != Rung::Analytic).map(|u| (n, c, series(u))))
        .filter(|c| !c.2.is_empty())
        .collect()
}

/// The live tab: pressure, shear and mass-out plots stacked.
pub fn live(ui: &mut egui::Ui, model: &Model) {
    let h = ui.available_height();
    let hover = |x: &'static str, y: &'static str| {
        move |h: &HoverPosition<'_>| {
            Some(match h {
                HoverPosition::NearDataPoint { plot_name, position, .. } => {
                    format!("{plot_name}\n{:.2} {x}, {:.3} {y}", position.x, position.y)
                }
                HoverPosition::Elsewhere { position } => {
                    format!("{:.2} {x}, {:.3} {y}", position.x, position.y)
                }
            })
        }
    };
    ui.label("wall normal pressure");
    Plot::new("pressure")
        .show_background(false)
        .height(0.55 * h)
        .legend(Legend::default())
        .x_axis_label("p [kPa]")
        .y_axis_label("z [m]")
        .label_formatter(hover("kPa", "m"))
        .show(ui, |plot| {
            for (name, colour, pts) in pressure_curves(model) {
                plot.line(Line::new(name, PlotPoints::from(pts)).color(colour).width(2.0));
            }
        });
    let update = model.current_update();
    egui::CollapsingHeader::new("wall shear").default_open(false).show(ui, |ui| {
        Plot::new("shear")
            .show_background(false)
            .height(0.2 * h)
            .x_axis_label("τ [kPa]")
            .y_axis_label("z [m]")
            .show(ui, |plot| {
                if let Some(u) = update {
                    let s = &u.snapshot;
                    plot.line(
                        Line::new("simulated now", PlotPoints::from(profile_points(&s.wall_now, true)))
                            .color(theme::SIM_NOW),
                    );
                    if let Some(f) = &s.wall_filling {
                        plot.line(
                            Line::new("simulated filling", PlotPoints::from(profile_points(f, true)))
                                .color(theme::SIM_FILL),
                        );
                    }
                }
            });
    });
    ui.label("mass out");
    Plot::new("discharge")
        .show_background(false)
        .legend(Legend::default())
        .x_axis_label("t [s]")
        .y_axis_label("m [kg]")
        .label_formatter(hover("s", "kg"))
        .show(ui, |plot| {
            let curves = mass_out_curves(model);
            let t_end = curves
                .iter()
                .filter_map(|c| c.2.last())
                .map(|p| p[0].max(1e-3))
                .reduce(f64::max)
                .unwrap_or(model.curves.t_empty_s.min(60.0));
            let b = model.curves.beverloo_kg_s;
            plot.line(
                Line::new("Beverloo", PlotPoints::from(vec![[0.0, 0.0], [t_end, b * t_end]]))
                    .color(theme::BEVERLOO),
            );
            for (name, colour, series) in curves {
                plot.line(Line::new(name, PlotPoints::from(series)).color(colour).width(2.0));
            }
            if let Some(r) = &model.reference {
                let pts: Vec<[f64; 2]> = r.mass_out.iter().map(|&(t, m)| [t, m]).collect();
                let name = if r.solver == "liggghts" { "LIGGGHTS" } else { "reference" };
                plot.line(Line::new(name, PlotPoints::from(pts)).color(theme::REFERENCE).width(2.0));
            }
        });
}
