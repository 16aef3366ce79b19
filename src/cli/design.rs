//! `imcpitch design`: every scheme's blocks in time-constant form, and
//! `results/design.json` for the autopilot.

use std::path::PathBuf;
use std::process::ExitCode;

use imcpitch::design::models::identified_qd;
use imcpitch::design::schemes::{design_all, BlockSpec, DesignParameters, SchemeDesignJson};
use imcpitch::report::{create_output_dir, write_json_atomic};

/// Arguments of `imcpitch design`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Output directory.
    #[arg(long, default_value = "results")]
    out: PathBuf,
}

/// Runs `imcpitch design`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    // An unusable --out fails here, before any work or file.
    create_output_dir(&args.out)?;
    let qd = identified_qd()?;
    let designs = design_all(&qd)?;
    for d in &designs {
        println!("== {}", d.scheme);
        for b in d.blocks.specs() {
            println!("  {:<11} = {}", b.name, b.time_constant_form);
        }
        for (n, t) in &d.extra {
            println!("  ({n}) = {}", t.time_constant_form());
        }
        for (n, v) in &d.parameters {
            println!("  {n} = {v:.6}");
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
            plant: BlockSpec::new("Q_d", &qd),
            parameters: DesignParameters::default(),
            schemes: designs.iter().map(|d| d.to_json()).collect(),
        },
    )?;
    println!("wrote {}/design.json", args.out.display());
    Ok(ExitCode::SUCCESS)
}
