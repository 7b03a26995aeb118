//! Checks a parsed `Scene` for values no rung can work with: NaN, non-positive sizes, angles out of
//! range, an outlet or insert that does not fit in the silo.

use super::{
    Bottom, Geometry, Insert, InsertKind, Numerics, ParticleMaterial, ParticleShape, Scene, SceneError,
};

type Check = Result<(), SceneError>;

fn finite(field: &str, v: f64) -> Check {
    if v.is_finite() {
        Ok(())
    } else {
        Err(SceneError::new(field, format!("must be a finite number, got {v}")))
    }
}

fn positive(field: &str, v: f64) -> Check {
    finite(field, v)?;
    if v > 0.0 { Ok(()) } else { Err(SceneError::new(field, format!("must be positive, got {v}"))) }
}

fn non_negative(field: &str, v: f64) -> Check {
    finite(field, v)?;
    if v >= 0.0 { Ok(()) } else { Err(SceneError::new(field, format!("must not be negative, got {v}"))) }
}

fn angle(field: &str, v: f64) -> Check {
    finite(field, v)?;
    if v > 0.0 && v < 90.0 {
        Ok(())
    } else {
        Err(SceneError::new(field, format!("angle must lie strictly between 0 and 90 degrees, got {v}")))
    }
}

fn within(field: &str, v: f64, lo: f64, hi: f64, what: &str) -> Check {
    finite(field, v)?;
    if v >= lo && v <= hi { Ok(()) } else { Err(SceneError::new(field, format!("{what}, got {v}"))) }
}

/// A Poisson's ratio: in [0, 0.499] (0.5, incompressible, has no finite P-wave speed).
fn poisson_ratio(field: &str, v: f64) -> Check {
    within(field, v, 0.0, 0.499, "Poisson's ratio must lie in [0, 0.499]")
}

/// Validates a whole scene; the first problem found is returned, the checks running section by
/// section in the file's order (geometry, insert, bulk solid, particles, wall, levels, numerics).
pub(crate) fn validate(s: &Scene) -> Check {
    if s.name.trim().is_empty() {
        return Err(SceneError::new("name", "must not be empty"));
    }
    validate_geometry(&s.geometry)?;
    if let Some(ins) = &s.geometry.insert {
        validate_insert(&s.geometry, ins)?;
    }
    validate_bulk(s)?;
    if let Some(p) = &s.particles {
        validate_particles(p)?;
    }
    validate_wall_and_levels(s)?;
    validate_numerics(&s.numerics)
}

/// The silo's `[geometry]` without its insert: sizes, fill height, bottom and outlet.
fn validate_geometry(g: &Geometry) -> Check {
    positive("geometry.radius_m", g.radius_m)?;
    positive("geometry.cylinder_height_m", g.cylinder_height_m)?;
    if let Some(h) = g.fill_height_m {
        positive("geometry.fill_height_m", h)?;
        if h > g.cylinder_height_m {
            return Err(SceneError::new(
                "geometry.fill_height_m",
                format!("fill height {h} m is above the cylinder top ({} m)", g.cylinder_height_m),
            ));
        }
    }
    let (outlet_field, outlet) = match g.bottom {
        Bottom::Flat { outlet_diameter_m } => ("geometry.bottom.outlet_diameter_m", outlet_diameter_m),
        Bottom::Hopper { half_angle_deg, outlet_diameter_m } => {
            angle("geometry.bottom.half_angle_deg", half_angle_deg)?;
            ("geometry.bottom.outlet_diameter_m", outlet_diameter_m)
        }
    };
    positive(outlet_field, outlet)?;
    if outlet >= g.diameter() {
        return Err(SceneError::new(
            outlet_field,
            format!("outlet ({outlet} m) must be smaller than the silo diameter ({} m)", g.diameter()),
        ));
    }
    Ok(())
}

/// `[geometry.insert]`: its sizes and angles, inside the solid and clear of the wall in `g`.
fn validate_insert(g: &Geometry, ins: &Insert) -> Check {
    positive("geometry.insert.diameter_m", ins.diameter_m)?;
    if ins.diameter_m >= g.diameter() {
        return Err(SceneError::new(
            "geometry.insert.diameter_m",
            format!("insert ({} m) must be narrower than the silo ({} m)", ins.diameter_m, g.diameter()),
        ));
    }
    positive("geometry.insert.height_m", ins.height_m)?;
    angle("geometry.insert.top_angle_deg", ins.top_angle_deg)?;
    let r = 0.5 * ins.diameter_m;
    let top = ins.height_m + r * ins.top_angle_deg.to_radians().tan();
    if top >= g.surface_z() {
        return Err(SceneError::new(
            "geometry.insert.height_m",
            format!("insert tip at {top:.3} m is not inside the solid (surface at {:.3} m)", g.surface_z()),
        ));
    }
    if r >= g.wall_radius_at(ins.height_m) {
        return Err(SceneError::new(
            "geometry.insert.height_m",
            format!(
                "insert (radius {r} m) touches the hopper wall at height {} m (wall radius {:.3} m)",
                ins.height_m,
                g.wall_radius_at(ins.height_m)
            ),
        ));
    }
    if let InsertKind::ConeTopTruncatedBottom { bottom_angle_deg: b, bottom_diameter_m } = ins.kind {
        angle("geometry.insert.bottom_angle_deg", b)?;
        let rb = 0.5 * bottom_diameter_m;
        non_negative("geometry.insert.bottom_diameter_m", rb)?;
        if rb >= r {
            return Err(SceneError::new(
                "geometry.insert.bottom_diameter_m",
                "must be smaller than the insert diameter",
            ));
        }
        let bottom = ins.bottom_z();
        if bottom <= 0.0 {
            return Err(SceneError::new(
                "geometry.insert.bottom_angle_deg",
                format!("the lower cone reaches below the outlet plane (to {bottom:.3} m)"),
            ));
        }
        // The lower cone must stay clear of the hopper wall all the way down.
        for i in 0..=20 {
            let z = bottom + (ins.height_m - bottom) * i as f64 / 20.0;
            let radius = rb + (z - bottom) / b.to_radians().tan();
            if radius >= g.wall_radius_at(z) {
                return Err(SceneError::new(
                    "geometry.insert.bottom_angle_deg",
                    format!("the lower cone touches the hopper wall at {z:.3} m"),
                ));
            }
        }
    }
    Ok(())
}

/// `[bulk]`: unit weight or density, stiffness, friction and dilation (the dilation admissible
/// against the friction angle), wall frictions (a hopper's below the internal friction).
fn validate_bulk(s: &Scene) -> Check {
    let g = &s.geometry;
    let b = &s.bulk;
    match (b.unit_weight_n_m3, b.density_kg_m3) {
        (None, None) => {
            return Err(SceneError::new("bulk.unit_weight_n_m3", "give unit_weight_n_m3 or density_kg_m3"));
        }
        (Some(_), Some(_)) => {
            return Err(SceneError::new(
                "bulk.density_kg_m3",
                "give unit_weight_n_m3 or density_kg_m3, not both",
            ));
        }
        (Some(g), None) => positive("bulk.unit_weight_n_m3", g)?,
        (None, Some(r)) => positive("bulk.density_kg_m3", r)?,
    }
    positive("bulk.youngs_modulus_pa", b.youngs_modulus_pa)?;
    poisson_ratio("bulk.poisson_ratio", b.poisson_ratio)?;
    angle("bulk.friction_angle_deg", b.friction_angle_deg)?;
    within(
        "bulk.dilation_angle_deg",
        b.dilation_angle_deg,
        0.0,
        89.0,
        "dilation angle must lie in [0, 89] degrees",
    )?;
    // ψ is the Drucker–Prager dilation angle in the p–q plane, φ_i the Mohr–Coulomb friction angle, so
    // they are compared through the plane-strain MC dilation that ψ implies (docs/theory.md §4.2):
    // sin ψ_MC = √3 tan ψ / √(9 − tan²ψ) must exist (tan ψ < 3) and ψ_MC must not exceed φ_i.
    // (The corn of docs/theory.md §5(b): ψ = 30° with φ = 23° is admissible, ψ_MC = 19.9°.)
    let tan_psi = b.dilation_angle_deg.to_radians().tan();
    let psi_mc = super::drucker_prager::mc_dilation_from_dp(b.dilation_angle_deg);
    if tan_psi >= 3.0 || !psi_mc.is_finite() || psi_mc > b.friction_angle_deg {
        return Err(SceneError::new(
            "bulk.dilation_angle_deg",
            format!(
                "the Drucker–Prager dilation angle {}° implies a Mohr–Coulomb dilation above the friction angle {}° (need ψ_MC ≤ φ_i)",
                b.dilation_angle_deg, b.friction_angle_deg
            ),
        ));
    }
    non_negative("bulk.cohesion_pa", b.cohesion_pa)?;
    within(
        "bulk.wall_friction_decay_m_s",
        b.wall_friction_decay_m_s,
        0.0,
        100.0,
        "must lie in [0, 100] m/s",
    )?;
    if let Some(k) = b.lateral_pressure_ratio {
        within("bulk.lateral_pressure_ratio", k, 1e-6, 10.0, "K must lie in (0, 10]")?;
    }
    if let Some(k) = b.lateral_pressure_ratio_discharge {
        within("bulk.lateral_pressure_ratio_discharge", k, 1e-6, 10.0, "K must lie in (0, 10]")?;
    }
    positive("bulk.wall_friction_filling", b.wall_friction_filling)?;
    positive("bulk.wall_friction_discharge", b.wall_friction_discharge)?;
    if let Some(m) = b.hopper_wall_friction {
        positive("bulk.hopper_wall_friction", m)?;
    }
    if let Some(r) = b.repose_angle_deg {
        angle("bulk.repose_angle_deg", r)?;
    }
    positive("bulk.grain_diameter_m", b.grain_diameter_m)?;
    if let Some(c) = b.patch_load_factor {
        non_negative("bulk.patch_load_factor", c)?;
    }
    if g.hopper_half_angle().is_some() {
        // EN 1991-4 (6.x) F_e and the Jenike boundary need φ_wh ≤ φ_i (arcsin(sin φ_wh / sin φ_i)).
        let field = if b.hopper_wall_friction.is_some() {
            "bulk.hopper_wall_friction"
        } else {
            "bulk.wall_friction_filling"
        };
        let phi_wh = b.mu_hopper().atan().to_degrees();
        if phi_wh > b.friction_angle_deg {
            return Err(SceneError::new(
                field,
                format!(
                    "hopper wall friction angle {phi_wh:.1}° exceeds the internal friction angle {}° (EN 1991-4 hopper discharge needs φ_wh ≤ φ_i)",
                    b.friction_angle_deg
                ),
            ));
        }
    }
    Ok(())
}

/// `[particles]`: the template's spheres, moduli, restitution and frictions.
fn validate_particles(p: &ParticleMaterial) -> Check {
    match &p.shape {
        ParticleShape::Sphere { radius_m } => positive("particles.shape.radius_m", *radius_m)?,
        ParticleShape::Clump { spheres } => {
            if spheres.is_empty() {
                return Err(SceneError::new("particles.shape.spheres", "a clump needs at least one sphere"));
            }
            for (i, sp) in spheres.iter().enumerate() {
                for (j, v) in sp.iter().enumerate() {
                    finite(&format!("particles.shape.spheres[{i}][{j}]"), *v)?;
                }
                positive(&format!("particles.shape.spheres[{i}][3]"), sp[3])?;
            }
        }
    }
    positive("particles.density_kg_m3", p.density_kg_m3)?;
    positive("particles.shear_modulus_pa", p.shear_modulus_pa)?;
    poisson_ratio("particles.poisson_ratio", p.poisson_ratio)?;
    positive("particles.wall_shear_modulus_pa", p.wall_shear_modulus_pa)?;
    poisson_ratio("particles.wall_poisson_ratio", p.wall_poisson_ratio)?;
    for (name, pair) in [("particle_particle", &p.particle_particle), ("particle_wall", &p.particle_wall)] {
        within(
            &format!("particles.{name}.restitution"),
            pair.restitution,
            1e-3,
            1.0,
            "restitution must lie in (0, 1]",
        )?;
        non_negative(&format!("particles.{name}.sliding_friction"), pair.sliding_friction)?;
        non_negative(&format!("particles.{name}.rolling_friction"), pair.rolling_friction)?;
    }
    positive("particles.stiffness_reduction", p.stiffness_reduction)?;
    Ok(())
}

/// `[wall]` and `[[levels]]`: the wall's thickness and modulus, each level named and inside the silo.
fn validate_wall_and_levels(s: &Scene) -> Check {
    let g = &s.geometry;
    if let Some(w) = &s.wall {
        positive("wall.thickness_m", w.thickness_m)?;
        if let Some(e) = w.youngs_modulus_pa {
            positive("wall.youngs_modulus_pa", e)?;
        }
    }
    for (i, l) in s.levels.iter().enumerate() {
        if l.name.trim().is_empty() {
            return Err(SceneError::new(format!("levels[{i}].name"), "must not be empty"));
        }
        within(
            &format!("levels[{i}].z_m"),
            l.z_m,
            0.0,
            g.top_z(),
            "level must lie between the outlet plane and the silo top",
        )?;
    }
    Ok(())
}

/// `[numerics]`: coarse-graining, time step, sector, fill layers, the FEM's options.
fn validate_numerics(n: &Numerics) -> Check {
    if let Some(f) = n.coarse_grain_factor {
        within("numerics.coarse_grain_factor", f, 1.0, 100.0, "must lie in [1, 100]")?;
    }
    within("numerics.time_step_fraction", n.time_step_fraction, 1e-6, 1.0, "must lie in (0, 1]")?;
    if let Some(dt) = n.time_step_s {
        positive("numerics.time_step_s", dt)?;
    }
    if let Some(a) = n.sector_angle_deg {
        within("numerics.sector_angle_deg", a, 1.0, 360.0, "must lie in [1, 360] degrees")?;
    }
    if n.fill_layers == 0 {
        return Err(SceneError::new("numerics.fill_layers", "must be at least 1"));
    }
    if n.dem_fill_layers > 200 {
        return Err(SceneError::new(
            "numerics.dem_fill_layers",
            "must lie in 0–200 (0: slabs of four body diameters)",
        ));
    }
    within("numerics.rcv", n.rcv, 1e-9, 0.999, "must lie in (0, 1)")?;
    if let Some(s) = n.fem_stiffness_scale {
        within("numerics.fem_stiffness_scale", s, 1e-3, 1.0, "must lie in [0.001, 1]")?;
    }
    Ok(())
}
