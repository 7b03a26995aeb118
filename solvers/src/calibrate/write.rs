//! The calibrated scene as a TOML file a user can read: the scene as `load_scene` reads it back,
//! with a header naming the calibration and, on each `[bulk]` line a test set, a comment naming
//! the test and its figure.

use super::Calibrated;
use crate::scene::SceneError;

/// The calibrated scene's TOML text, commented; an error if it cannot be written.
pub fn calibrated_toml(c: &Calibrated) -> Result<String, SceneError> {
    let s = &c.scene;
    let cal = s.calibration.as_ref().expect("a calibrated scene carries its calibration");
    let table =
        toml::Table::try_from(s).map_err(|e| SceneError::new("", format!("cannot write the scene: {e}")))?;
    let body =
        toml::to_string(&table).map_err(|e| SceneError::new("", format!("cannot write the scene: {e}")))?;
    let level = format!("{:?}", cal.level).to_lowercase();
    let mut out = format!(
        "# {name}: the scene {from} with its [bulk] derived from its [particles] by `siloscope calibrate`,\n\
         # DEM tests at the {level} level on a settled column of its radius ({bodies} bodies in the modelled\n\
         # sector; docs/numerics.md §2.12). The values marked below are measured; the rest are the scene's.\n\n",
        name = s.name,
        from = cal.from_scene,
        bodies = cal.column_bodies,
    );
    let comment = |key: &str| -> Option<String> {
        Some(match key {
            "density_kg_m3" => format!(
                "settled column: bulk density of the bed ({:.1} kg/m³)",
                cal.column_bulk_density_kg_m3
            ),
            "lateral_pressure_ratio" => format!(
                "settled column: K = Σp_h / Σσ̄_v over the cylinder's middle half ({:.3}; the FEM's own filling with the ν below gives {:.3})",
                cal.column_lateral_ratio, cal.continuum_lateral_ratio
            ),
            "wall_friction_filling" => format!(
                "settled column: mobilised wall friction Σp_w / Σp_h ({:.3})",
                cal.column_wall_friction
            ),
            "wall_friction_discharge" | "hopper_wall_friction" => format!(
                "the column's outlet opened: Σp_w / Σp_h over the {} bands whose solid slides ({:.3}, slip {:.1} mm/s)",
                cal.flow_sliding_bands,
                cal.flow_wall_friction,
                1e3 * cal.flow_slip_m_s
            ),
            "friction_angle_deg" => format!(
                "the column's outlet opened: the friction the flowing bed mobilises, sin φ = (σ₁ − σ₃)/(σ₁ + σ₃), median of {} rings ({:.1}°)",
                cal.flow_rings, cal.flow_internal_friction_deg
            ),
            "repose_angle_deg" => format!(
                "heap poured onto a floor without wall: angle of repose {:.1}° ({} bodies)",
                cal.heap_repose_angle_deg, cal.heap_bodies
            ),
            "poisson_ratio" => format!(
                "the FEM's filling of the column gives the particles' K with it (K {:.3} against {:.3})",
                cal.continuum_lateral_ratio, cal.column_lateral_ratio
            ),
            "youngs_modulus_pa" => format!(
                "compaction at {:.1} g: M = Δσ̄_v / Δε = {:.0} Pa / {:.2e} = {:.3e} Pa, E = M (1 + ν)(1 − 2ν)/(1 − ν)",
                cal.compaction_gravity_factor,
                cal.compaction_stress_change_pa,
                cal.compaction_strain,
                cal.constrained_modulus_pa
            ),
            "dilation_angle_deg" => "the scene's, capped at φ (no test measures ψ)".to_string(),
            _ => return None,
        })
    };
    let mut section = String::new();
    for line in body.lines() {
        if line.starts_with('[') {
            section = line.trim_matches(|c| c == '[' || c == ']').to_string();
        }
        let key = line.split('=').next().unwrap_or("").trim();
        match (section == "bulk", comment(key)) {
            (true, Some(c)) if line.contains('=') => out.push_str(&format!("{line}  # {c}\n")),
            _ => {
                out.push_str(line);
                out.push('\n');
            }
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::calibrate::{ColumnFigures, CompactionFigures, FlowFigures, HeapFigures};
    use crate::scene::{Calibration, Resolution, parse_scene, resolve_preset};
    use crate::snapshot::FillingState;

    /// The written file reads back as the calibrated scene, field for field, and each value a test
    /// set carries its comment (with the figure) on its own line of `[bulk]`.
    #[test]
    fn the_calibrated_file_reads_back_as_its_scene_with_each_value_commented() {
        let mut scene = resolve_preset("classroom").unwrap();
        scene.name = "classroom-calibrated".into();
        scene.bulk.wall_friction_filling = 0.288;
        scene.bulk.lateral_pressure_ratio = Some(0.535);
        scene.bulk.friction_angle_deg = 22.8;
        scene.bulk.repose_angle_deg = Some(15.3);
        scene.calibration = Some(Calibration {
            from_scene: "classroom".into(),
            level: Resolution::Coarse,
            column_bodies: 4395,
            column_lateral_ratio: 0.535,
            column_wall_friction: 0.288,
            column_bulk_density_kg_m3: 1524.7,
            compaction_stress_change_pa: 915.0,
            compaction_strain: 3.91e-3,
            compaction_gravity_factor: 1.5,
            constrained_modulus_pa: 2.338e5,
            flow_wall_friction: 0.289,
            flow_slip_m_s: 7.6e-3,
            flow_sliding_bands: 3,
            flow_internal_friction_deg: 22.8,
            flow_rings: 19,
            heap_repose_angle_deg: 15.3,
            heap_bodies: 759,
            continuum_poisson_ratio: 0.348,
            continuum_lateral_ratio: 0.539,
            wall_time_s: 252.0,
        });
        let state = FillingState { lateral_ratio: 0.535, wall_friction: 0.288, bands: Vec::new() };
        let c = Calibrated {
            scene: scene.clone(),
            column: ColumnFigures { state, bulk_density_kg_m3: 1524.7, bodies: 4395, body_diameter_m: 0.008 },
            compaction: CompactionFigures {
                stress_change_pa: 915.0,
                strain: 3.91e-3,
                constrained_modulus_pa: 2.338e5,
            },
            flow: FlowFigures {
                wall_friction: 0.289,
                sliding_bands: 3,
                slip_m_s: 7.6e-3,
                bands: Vec::new(),
                internal_friction_deg: 22.8,
                flowing_cells: 19,
            },
            heap: HeapFigures { repose_angle_deg: 15.3, bodies: 759, surface: Vec::new() },
        };
        let text = calibrated_toml(&c).unwrap();
        assert_eq!(parse_scene(&text, "classroom-calibrated").unwrap(), scene);
        let line = |key: &str| text.lines().find(|l| l.starts_with(&format!("{key} ="))).unwrap().to_string();
        assert!(
            line("wall_friction_filling").contains("# settled column")
                && line("wall_friction_filling").contains("0.288")
        );
        assert!(line("friction_angle_deg").contains("22.8°"));
        assert!(line("repose_angle_deg").contains("15.3°"));
        assert!(line("youngs_modulus_pa").contains("2.338e5"));
        assert!(text.starts_with("# classroom-calibrated: the scene classroom"));
    }
}
