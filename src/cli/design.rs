//! `imcpitch design`: every scheme's blocks in time-constant form, and
//! `results/design.json` for the autopilot, for the vehicle of `--vehicle`
//! (default: the paper's).

use std::path::PathBuf;
use std::process::ExitCode;

use imcpitch::design::schemes::{BlockSpec, DesignParameters, SchemeDesignJson};
use imcpitch::report::{create_output_dir, write_json_atomic};

use super::vehicle::VehicleArgs;

/// Arguments of `imcpitch design`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Output directory.
    #[arg(long, default_value = "results")]
    out: PathBuf,
    #[command(flatten)]
    vehicle: VehicleArgs,
}

/// Runs `imcpitch design`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    // A bad vehicle and an unusable --out fail here, before any work or file.
    let vehicle = args.vehicle.load()?;
    let designs = vehicle.designs()?;
    create_output_dir(&args.out)?;
    let qd = vehicle.model().transfer_function();
    for d in &designs {
        outln!("== {}", d.scheme.name());
        for b in d.blocks.specs() {
            outln!("  {:<11} = {}", b.name, b.time_constant_form);
        }
        for (n, t) in &d.extra {
            outln!("  ({n}) = {}", t.time_constant_form());
        }
        for (n, v) in &d.parameters {
            outln!("  {n} = {v:.6}");
        }
    }
    #[derive(serde::Serialize)]
    struct Out {
        plant: BlockSpec,
        parameters: DesignParameters,
        schemes: Vec<SchemeDesignJson>,
    }
    write_json_atomic(
        args.out.join("design.json"),
        &Out {
            plant: BlockSpec::new("Q_d", qd),
            parameters: vehicle.design_parameters(),
            schemes: designs.iter().map(|d| d.to_json()).collect(),
        },
    )?;
    outln!("wrote {}/design.json", args.out.display());
    Ok(ExitCode::SUCCESS)
}
