//! Reads what an exported deck made LIGGGHTS write — `mass.txt` (mass out against time),
//! `post/walls_*.vtk` (normal and shear stress per wall triangle), `settled.dump` (the bed before
//! the gate opened), `log.liggghts` (its cost) — into a `Snapshot`, so that siloscope's own writers
//! give `summary.json`, `wall_pressure.csv` and `discharge.csv` as for one of its runs.

use std::path::Path;

use siloscope_solvers::dem::wall_band_count;
use siloscope_solvers::probes::{WallAverage, WallBands};
use siloscope_solvers::scene::Scene;
use siloscope_solvers::snapshot::{
    EndReason, ParticleModel, Rung, RungMetrics, Snapshot, Stage, WallHistory, WallProfile, WarningKind,
    Warnings,
};

use super::deck::{ExportMeta, META};

/// The window before the gate opens whose wall profiles make the filling profile, s.
pub const FILLING_WINDOW_S: f64 = 0.1;

/// One wall dump: the triangles' centroid heights, areas and stresses.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct WallDump {
    /// (centroid z m, area m², normal stress Pa, shear stress Pa) per triangle.
    pub faces: Vec<(f64, f64, f64, f64)>,
}

fn bad(path: &Path, what: impl std::fmt::Display) -> String {
    format!("{}: {what}", path.display())
}

/// Parses one LIGGGHTS `dump mesh/vtk … stress` file (legacy VTK, ASCII polydata, three points
/// per triangle in order, cell fields `normal_stress_average` and `shear_stress_average`).
pub fn parse_wall_vtk(path: &Path, text: &str) -> Result<WallDump, String> {
    let mut tokens = text.split_whitespace().peekable();
    let mut points: Vec<[f64; 3]> = Vec::new();
    let (mut normal, mut shear) = (Vec::new(), Vec::new());
    let num = |t: Option<&str>| -> Result<f64, String> {
        t.ok_or_else(|| bad(path, "ends early"))?.parse::<f64>().map_err(|e| bad(path, e))
    };
    while let Some(t) = tokens.next() {
        match t {
            "POINTS" => {
                let n = num(tokens.next())? as usize;
                tokens.next(); // the number type
                points.reserve(n);
                for _ in 0..n {
                    points.push([num(tokens.next())?, num(tokens.next())?, num(tokens.next())?]);
                }
            }
            "normal_stress_average" | "shear_stress_average" => {
                let _components = num(tokens.next())?;
                let n = num(tokens.next())? as usize;
                tokens.next();
                let mut v = Vec::with_capacity(n);
                for _ in 0..n {
                    v.push(num(tokens.next())?);
                }
                if t.starts_with("normal") { normal = v } else { shear = v }
            }
            _ => {}
        }
    }
    if normal.is_empty() || points.len() != 3 * normal.len() {
        return Err(bad(
            path,
            format!(
                "{} points for {} stressed triangles: not a wall stress dump",
                points.len(),
                normal.len()
            ),
        ));
    }
    shear.resize(normal.len(), 0.0);
    let faces = points
        .chunks(3)
        .zip(normal.iter().zip(&shear))
        .map(|(p, (&sn, &ss))| {
            let (u, w) = (sub(p[1], p[0]), sub(p[2], p[0]));
            let c = [u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]];
            let area = 0.5 * (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt();
            ((p[0][2] + p[1][2] + p[2][2]) / 3.0, area, sn, ss)
        })
        .collect();
    Ok(WallDump { faces })
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// A dump's profile in siloscope's wall bands: the force of each triangle (stress × area) summed
/// per band and divided by the band's area, as the DEM's own contacts are.
pub fn wall_profile(dump: &WallDump, bands: &mut WallBands) -> WallProfile {
    bands.clear();
    for &(z, area, sn, ss) in &dump.faces {
        bands.add(z, sn * area, ss.abs() * area, f64::NAN);
    }
    bands.profile()
}

/// `mass.txt`: (LIGGGHTS time s, mass out kg) per line after its title.
pub fn parse_mass(path: &Path, text: &str) -> Result<Vec<(f64, f64)>, String> {
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') || line.starts_with("t_s") {
            continue;
        }
        let mut it = line.split_whitespace().map(str::parse::<f64>);
        match (it.next(), it.next()) {
            (Some(Ok(t)), Some(Ok(m))) if t.is_finite() && m.is_finite() => out.push((t, m)),
            _ => return Err(bad(path, format!("line {}: expected `t_s mass_out_kg`, got {line:?}", i + 1))),
        }
    }
    Ok(out)
}

/// Bulk density of the settled bed from `settled.dump` (a LAMMPS-style `ITEM: ATOMS id type x y z
/// radius` dump), in siloscope's measuring cylinder (r < R − 3d, z_t + 0.2 h … z_t + 0.7 h): the
/// atoms inside over the spheres per body, times the body's mass, over the cylinder's volume.
pub fn bulk_density(text: &str, scene: &Scene, meta: &ExportMeta) -> Option<f64> {
    let g = &scene.geometry;
    let r_m = g.radius_m - 3.0 * meta.body_diameter_m;
    let (z0, z1) = (g.transition_z() + 0.2 * g.fill_height(), g.transition_z() + 0.7 * g.fill_height());
    let mut lines = text.lines();
    let header = lines.find(|l| l.starts_with("ITEM: ATOMS"))?;
    let cols: Vec<&str> = header.split_whitespace().skip(2).collect();
    let col = |n: &str| cols.iter().position(|c| *c == n);
    let (ix, iy, iz) = (col("x")?, col("y")?, col("z")?);
    let mut atoms = 0usize;
    // the first snapshot only (the deck's one-step dump run writes two)
    for l in lines.take_while(|l| !l.starts_with("ITEM:")) {
        let v: Vec<f64> = l.split_whitespace().filter_map(|s| s.parse().ok()).collect();
        if v.len() <= ix.max(iy).max(iz) {
            continue;
        }
        if v[iz] >= z0 && v[iz] <= z1 && v[ix] * v[ix] + v[iy] * v[iy] <= r_m * r_m {
            atoms += 1;
        }
    }
    let vol = std::f64::consts::PI * r_m * r_m * (z1 - z0);
    (r_m > 0.0 && atoms > 0)
        .then(|| atoms as f64 / meta.spheres_per_body.max(1) as f64 * meta.body_mass_kg / vol)
}

/// LIGGGHTS' own cost: the sum of its `Loop time of T` lines, s.
pub fn loop_time(log: &str) -> f64 {
    log.lines()
        .filter_map(|l| l.strip_prefix("Loop time of "))
        .filter_map(|l| l.split_whitespace().next()?.parse::<f64>().ok())
        .sum()
}

/// The export's record beside the deck.
pub fn read_meta(dir: &Path) -> Result<ExportMeta, String> {
    let path = dir.join(META);
    let text = std::fs::read_to_string(&path)
        .map_err(|e| bad(&path, format!("{e} (is this a folder that `siloscope export liggghts` wrote?)")))?;
    serde_json::from_str(&text).map_err(|e| bad(&path, e))
}

/// Everything a LIGGGHTS run of an exported deck wrote, as a finished snapshot of the scene.
pub fn read_run(dir: &Path, scene: &Scene) -> Result<(Snapshot, ExportMeta), String> {
    let meta = read_meta(dir)?;
    if meta.preset != scene.name {
        return Err(format!(
            "{}: the deck was exported from `{}`, not `{}`",
            dir.display(),
            meta.preset,
            scene.name
        ));
    }
    let mass_path = dir.join("mass.txt");
    let mass_text = std::fs::read_to_string(&mass_path).map_err(|e| bad(&mass_path, e))?;
    let mass = parse_mass(&mass_path, &mass_text)?;
    let opened = |t: f64| t >= meta.gate_open_s - 0.5 * meta.dt_s;
    let m0 = mass.iter().rev().find(|(t, _)| !opened(*t)).map_or(0.0, |p| p.1);
    let series: Vec<(f64, f64)> = mass
        .iter()
        .filter(|(t, _)| opened(*t))
        .map(|&(t, m)| (t - meta.gate_open_s, (m - m0).max(0.0)))
        .collect();
    // the bands siloscope's DEM uses for the exported particles, over the full circle
    let n_bands = wall_band_count(&scene.geometry, meta.body_diameter_m);
    let mut bands = WallBands::new(&scene.geometry, n_bands, 1.0);
    let post = dir.join("post");
    let mut dumps: Vec<(f64, std::path::PathBuf)> = std::fs::read_dir(&post)
        .map_err(|e| bad(&post, e))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter_map(|p| {
            let step =
                p.file_name()?.to_str()?.strip_prefix("walls_")?.strip_suffix(".vtk")?.parse::<u64>().ok()?;
            Some((step as f64 * meta.dt_s, p))
        })
        .collect();
    dumps.sort_by(|a, b| a.0.total_cmp(&b.0));
    if dumps.is_empty() {
        return Err(bad(&post, "no walls_*.vtk dumps: did LIGGGHTS run the deck?"));
    }
    let (mut filling, mut discharge, mut history) =
        (WallAverage::default(), WallAverage::default(), WallHistory::default());
    let mut last = WallProfile::default();
    for (t, path) in &dumps {
        let text = std::fs::read_to_string(path).map_err(|e| bad(path, e))?;
        let profile = wall_profile(&parse_wall_vtk(path, &text)?, &mut bands);
        if !opened(*t) && *t >= meta.gate_open_s - FILLING_WINDOW_S {
            filling.add(&profile);
        } else if opened(*t) {
            discharge.add(&profile);
            history.add(t - meta.gate_open_s, &profile);
        }
        last = profile;
    }
    let mass_total = meta.bodies as f64 * meta.body_mass_kg;
    let out = series.last().map_or(0.0, |p| p.1);
    let mut snap = Snapshot::empty(Rung::Dem, &scene.name);
    snap.stage = Stage::Done;
    snap.time_s = mass.last().map_or(0.0, |p| p.0);
    snap.time_step_s = meta.dt_s;
    snap.steps = (snap.time_s / meta.dt_s).round() as u64;
    snap.mass_total_kg = mass_total;
    snap.discharged_fraction = (out / mass_total).clamp(0.0, 1.0);
    snap.wall_filling = filling.mean();
    snap.wall_discharge_avg = discharge.mean();
    snap.wall_history = history;
    snap.wall_now = last;
    snap.discharge_series = series;
    snap.end =
        Some(if snap.discharged_fraction >= 0.999 { EndReason::Fraction } else { EndReason::DischargeTime });
    snap.wall_time_s =
        std::fs::read_to_string(dir.join("log.liggghts")).map(|l| loop_time(&l)).unwrap_or(f64::NAN);
    let bulk_density_kg_m3 =
        std::fs::read_to_string(dir.join("settled.dump")).ok().and_then(|t| bulk_density(&t, scene, &meta));
    snap.metrics = RungMetrics::Imported(ParticleModel {
        particles: meta.bodies,
        particle_diameter_m: meta.body_diameter_m,
        coarse_grain_factor: meta.coarse_grain_factor,
        stiffness_reduction: meta.moduli_divisor,
        sector_angle_deg: 360.0,
        outlet_diameter_m: meta.outlet_diameter_m.unwrap_or(scene.geometry.outlet_diameter()),
        bulk_density_kg_m3,
    });
    snap.warnings = Warnings::notes(
        meta.differences.iter().map(|d| format!("LIGGGHTS deck: {d}")),
        WarningKind::DeckDifference,
    );
    Ok((snap, meta))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A two-triangle dump in LIGGGHTS' layout: a 1 m × 0.1 m strip of wall at z 0.1–0.2 m at
    /// 2 kPa normal and 0.5 kPa shear puts 2 kPa into the band holding its centroids.
    #[test]
    fn a_wall_dump_becomes_the_band_pressure_it_carries() {
        let text = "# vtk DataFile Version 5.1\nGenerated by LIGGGHTS\nASCII\nDATASET POLYDATA\nPOINTS 6 float\n\
                    0 0 0.1 1 0 0.1 1 0 0.2\n0 0 0.1 1 0 0.2 0 0 0.2\nPOLYGONS 3 6\nOFFSETS vtktypeint64\n0 3 6\n\
                    CONNECTIVITY vtktypeint64\n0 1 2 3 4 5\nCELL_DATA 2\nFIELD FieldData 2\n\
                    normal_stress_average 1 2 double\n2000 2000\nshear_stress_average 1 2 double\n500 -500\n";
        let dump = parse_wall_vtk(Path::new("walls_0.vtk"), text).unwrap();
        assert_eq!(dump.faces.len(), 2);
        let total_area: f64 = dump.faces.iter().map(|f| f.1).sum();
        assert!((total_area - 0.1).abs() < 1e-12);
        assert!((dump.faces[0].0 - 0.4 / 3.0).abs() < 1e-12);
        let force: f64 = dump.faces.iter().map(|f| f.1 * f.2).sum();
        assert!((force - 200.0).abs() < 1e-9);
        assert!(parse_wall_vtk(Path::new("x.vtk"), "POINTS 3 float 0 0 0 1 1 1 2 2 2").is_err());
    }

    #[test]
    fn the_mass_file_and_the_log_are_read_line_by_line() {
        let p = Path::new("mass.txt");
        assert_eq!(parse_mass(p, "t_s mass_out_kg\n0 0\n0.01 0.5\n").unwrap(), vec![(0.0, 0.0), (0.01, 0.5)]);
        let e = parse_mass(p, "t_s mass_out_kg\n0 zero\n").unwrap_err();
        assert!(e.contains("line 2"), "{e}");
        assert_eq!(loop_time("x\nLoop time of 1.5 on 1 procs\nLoop time of 2.25 on 1 procs\n"), 3.75);
    }
}
