//! Argument parsing and dispatch. Each subcommand lives in its own file,
//! converts its arguments into library configuration and calls the library.
//! `anyhow` is used here and in `main.rs` only.

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// `println!` that records a write error instead of panicking ([`out`]).
macro_rules! outln {
    () => {
        $crate::imcpitch_cli::out::write_stdout(format_args!("\n"))
    };
    ($($t:tt)*) => {
        $crate::imcpitch_cli::out::write_stdout(format_args!("{}\n", format_args!($($t)*)))
    };
}

/// `print!` that records a write error instead of panicking ([`out`]).
macro_rules! out {
    ($($t:tt)*) => {
        $crate::imcpitch_cli::out::write_stdout(format_args!($($t)*))
    };
}

/// `eprintln!` that ignores a write error ([`out`]).
macro_rules! errln {
    ($($t:tt)*) => {
        $crate::imcpitch_cli::out::write_stderr(format_args!("{}\n", format_args!($($t)*)))
    };
}

pub mod out;

mod campaign;
mod compare;
mod derive_model;
mod design;
mod export;
mod fly;
mod identify;
mod linear;
mod linearize;
mod match_aircraft;
mod merge;
mod models;
mod trim;
mod vehicle;
mod vehicle_family;

/// Internal Model Control of a non-minimum-phase flying-wing pitch axis,
/// validated on a nonlinear JSBSim aircraft.
#[derive(Parser, Debug)]
#[command(name = "imcpitch", version = imcpitch::program_version(), about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Table 1: the nine modelling-for-control versions of Q_d.
    Models(models::Args),
    /// Table 2: the four schemes on the original plant with its exact delay.
    Linear(linear::Args),
    /// Print each scheme's blocks in time-constant form and write them as JSON.
    Design(design::Args),
    /// Trim the JSBSim aircraft at a speed.
    Trim(trim::Args),
    /// Trim and linearise the JSBSim aircraft; compare with Q_d.
    Linearize(linearize::Args),
    /// Derive the aircraft's coefficients from Q_d and write the match report.
    MatchAircraft(match_aircraft::Args),
    /// Derive a vehicle's design model from its existing JSBSim aircraft.
    DeriveModel(derive_model::Args),
    /// Fly one scheme on the linear or the JSBSim plant.
    Fly(fly::Args),
    /// Identify the pitch-rate model from a flight log; write a vehicle file.
    Identify(identify::Args),
    /// Every scheme on the linear model and on JSBSim, side by side.
    Compare(compare::Args),
    /// Run a Monte Carlo robustness campaign (the main job).
    Campaign(campaign::Args),
    /// Merge the shards of a campaign into one result.
    Merge(merge::Args),
    /// Match and fly a seeded family of models drawn over the supported class.
    VehicleFamily(vehicle_family::Args),
    /// Print a shell completion script (for bash: `imcpitch completions
    /// bash > ~/.local/share/bash-completion/completions/imcpitch`).
    Completions {
        /// The shell.
        #[arg(value_enum)]
        shell: clap_complete::Shell,
    },
}

/// Runs the parsed command line.
pub fn run(cli: Cli) -> anyhow::Result<ExitCode> {
    match cli.command {
        Command::Models(a) => models::run(a),
        Command::Linear(a) => linear::run(a),
        Command::Design(a) => design::run(a),
        Command::Trim(a) => trim::run(a),
        Command::Linearize(a) => linearize::run(a),
        Command::MatchAircraft(a) => match_aircraft::run(a),
        Command::DeriveModel(a) => derive_model::run(a),
        Command::Fly(a) => fly::run(a),
        Command::Identify(a) => identify::run(a),
        Command::Compare(a) => compare::run(a),
        Command::Campaign(a) => campaign::run(a),
        Command::Merge(a) => merge::run(a),
        Command::VehicleFamily(a) => vehicle_family::run(a),
        Command::Completions { shell } => {
            let mut script = Vec::new();
            clap_complete::generate(
                shell,
                &mut <Cli as clap::CommandFactory>::command(),
                "imcpitch",
                &mut script,
            );
            out!("{}", String::from_utf8_lossy(&script));
            Ok(ExitCode::SUCCESS)
        }
    }
}
