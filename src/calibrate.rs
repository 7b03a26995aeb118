//! `siloscope calibrate`: a scene's continuum material derived from its particles
//! (`siloscope_solvers::calibrate`), written as a scene file with a comment on each derived value.

use clap::Args;
use siloscope_solvers::calibrate::{CalibrateError, calibrate, calibrated_toml};
use siloscope_solvers::scene::Resolution;

use crate::args::set_threads;
use crate::error::CliError;
use crate::interrupt::Interrupt;
use crate::run::{Overrides, scene_from};

#[derive(Debug, Clone, Args)]
pub struct CalibrateArgs {
    /// A preset name (see `siloscope presets`) or the path of a scene TOML file with [particles].
    #[arg(long, short, default_value = "classroom")]
    pub preset: String,
    /// The DEM level the tests run at (default: the scene's own).
    #[arg(long, value_enum)]
    pub resolution: Option<Resolution>,
    /// A scene field set as a scene file would, PATH=VALUE (repeatable), before the calibration.
    #[arg(long = "set", value_name = "PATH=VALUE")]
    pub set: Vec<String>,
    /// Threads of the solvers' parallel loops (default: all cores).
    #[arg(long, value_parser = clap::value_parser!(u16).range(1..=1024))]
    pub threads: Option<u16>,
    /// The calibrated scene's file (its folder must exist).
    #[arg(long)]
    pub out: std::path::PathBuf,
}

/// Runs the calibration and writes the scene; prints what each test measured. An interrupt
/// writes nothing.
pub fn calibrate_command(args: &CalibrateArgs, stop: &Interrupt) -> Result<(), CliError> {
    let scene = scene_from(&args.preset, &args.set, Overrides::default()).map_err(CliError::BadInput)?;
    if scene.particles.is_none() {
        return Err(CliError::BadInput(format!(
            "--preset {}: the scene has no [particles] section to calibrate from",
            args.preset
        )));
    }
    if let Some(dir) = args.out.parent().filter(|d| !d.as_os_str().is_empty())
        && !dir.is_dir()
    {
        return Err(CliError::BadInput(format!("--out: the folder {} does not exist", dir.display())));
    }
    set_threads(args.threads)?;
    stop.catch();
    let result = calibrate(&scene, args.resolution, stop.flag(), |stage| eprintln!("calibrate: {stage}"));
    let c = match result {
        Ok(c) => c,
        Err(e @ (CalibrateError::Scene(_) | CalibrateError::NoParticles { .. })) => {
            return Err(CliError::BadInput(e.to_string()));
        }
        Err(CalibrateError::Interrupted) if stop.is_set() => {
            eprintln!("calibrate: interrupted; nothing written");
            return Err(CliError::Interrupted(None));
        }
        Err(e) => return Err(CliError::Failed(e.to_string())),
    };
    let text = calibrated_toml(&c).map_err(|e| CliError::Failed(e.to_string()))?;
    let part = args.out.with_extension("toml.part");
    std::fs::write(&part, &text)
        .and_then(|()| std::fs::rename(&part, &args.out))
        .map_err(|e| CliError::Failed(format!("--out {}: {e}", args.out.display())))?;
    let cal = c.scene.calibration.as_ref().expect("calibrated");
    let b = &c.scene.bulk;
    println!(
        "{}: calibrated from {} at the {:?} level in {:.1} s",
        c.scene.name, cal.from_scene, cal.level, cal.wall_time_s
    );
    println!(
        "  settled column ({} bodies): K {:.3}, wall friction {:.3}, bulk density {:.1} kg/m³",
        cal.column_bodies, cal.column_lateral_ratio, cal.column_wall_friction, cal.column_bulk_density_kg_m3
    );
    println!(
        "  compaction at {:.1} g: Δσ̄_v {:.0} Pa over strain {:.2e}: M {:.3e} Pa",
        cal.compaction_gravity_factor,
        cal.compaction_stress_change_pa,
        cal.compaction_strain,
        cal.constrained_modulus_pa
    );
    println!(
        "  the wall in flow: wall friction {:.3} over {} sliding bands (slip {:.1} mm/s); internal friction {:.1}° (median of {} flowing rings)",
        cal.flow_wall_friction,
        cal.flow_sliding_bands,
        1e3 * cal.flow_slip_m_s,
        cal.flow_internal_friction_deg,
        cal.flow_rings
    );
    println!("  heap: angle of repose {:.1}° ({} bodies)", cal.heap_repose_angle_deg, cal.heap_bodies);
    println!(
        "  continuum: ν {:.3} (the FEM's K {:.3}), E {:.3e} Pa, φ {:.1}°, μ_w {:.3} filling / {:.3} discharge",
        b.poisson_ratio,
        cal.continuum_lateral_ratio,
        b.youngs_modulus_pa,
        b.friction_angle_deg,
        b.wall_friction_filling,
        b.wall_friction_discharge
    );
    println!("wrote {}", args.out.display());
    Ok(())
}
