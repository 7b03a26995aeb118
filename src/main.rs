//! siloscope: watch and question granular flow in silos.
//!
//! The command line is the headless surface that scripts and tests rely on (see `--help`).

use std::process::ExitCode;

use clap::{Parser, Subcommand};
use siloscope_solvers::analytic::AnalyticModel;
use siloscope_solvers::scene::{preset_names, resolve_preset};

/// siloscope — silo filling and discharge, from the textbook formula to a particle simulation.
///
/// Heights are measured up from the outlet plane (the flat floor, or the outlet at the hopper's
/// tip), in metres; pressures are shown in kPa.
#[derive(Debug, Parser)]
#[command(name = "siloscope", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// List the built-in scenes (presets), one line each.
    Presets,
    /// Print the theory for a scene: Janssen and EN 1991-4 wall and hopper pressures at the
    /// scene's measurement levels and on a height grid, flow pattern and discharge rate.
    Analytic {
        /// A preset name (see `siloscope presets`) or the path of a scene TOML file.
        #[arg(long, short, default_value = "classroom")]
        preset: String,
        /// Print one JSON object instead of the table.
        #[arg(long)]
        json: bool,
        /// Number of points of the height grid.
        #[arg(long, default_value_t = 21, value_parser = clap::value_parser!(u16).range(2..=2000))]
        grid: u16,
    },
}

fn fail(message: impl std::fmt::Display) -> ExitCode {
    eprintln!("error: {message}");
    ExitCode::from(2)
}

fn analytic(preset: &str, json: bool, grid: usize) -> ExitCode {
    let scene = match resolve_preset(preset) {
        Ok(s) => s,
        Err(e) => return fail(e),
    };
    let model = AnalyticModel::new(&scene);
    if json {
        match serde_json::to_string_pretty(&model.to_json(grid)) {
            Ok(text) => println!("{text}"),
            Err(e) => return fail(format!("cannot write JSON: {e}")),
        }
    } else {
        print!("{}", model.to_table(grid));
    }
    ExitCode::SUCCESS
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        None => analytic("classroom", false, 21),
        Some(Command::Presets) => {
            for name in preset_names() {
                match resolve_preset(name) {
                    Ok(s) => println!("{name:<20} {}", s.description),
                    Err(e) => return fail(e),
                }
            }
            ExitCode::SUCCESS
        }
        Some(Command::Analytic { preset, json, grid }) => analytic(&preset, json, grid as usize),
    }
}
