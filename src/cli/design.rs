//! `imcpitch design`: every scheme's blocks in time-constant form, and
//! `results/design.json` for the autopilot.

use std::path::PathBuf;
use std::process::ExitCode;

use imcpitch::design::models::identified_qd;
use imcpitch::design::schemes::{design_all, DesignParameters};
use imcpitch::report::write_json_atomic;

/// Arguments of `imcpitch design`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Output directory.
    #[arg(long, default_value = "results")]
    out: PathBuf,
}

/// Runs `imcpitch design`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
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
    struct Out<'a> {
        plant: imcpitch::design::schemes::BlockSpec,
        parameters: DesignParameters,
        schemes: Vec<imcpitch::design::schemes::SchemeDesignJson>,
        #[serde(skip)]
        _p: std::marker::PhantomData<&'a ()>,
    }
    std::fs::create_dir_all(&args.out)?;
    write_json_atomic(
        args.out.join("design.json"),
        &Out {
            plant: imcpitch::design::schemes::BlockSpec::new("Q_d", &qd),
            parameters: DesignParameters::default(),
            schemes: designs.iter().map(|d| d.to_json()).collect(),
            _p: std::marker::PhantomData,
        },
    )?;
    println!("wrote {}/design.json", args.out.display());
    Ok(ExitCode::SUCCESS)
}
