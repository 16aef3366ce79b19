//! `imcpitch campaign` (not built yet).

use std::process::ExitCode;

/// Arguments of `imcpitch campaign`.
#[derive(clap::Args, Debug)]
pub struct Args {}

/// Runs `imcpitch campaign`.
pub fn run(_args: Args) -> anyhow::Result<ExitCode> {
    anyhow::bail!("`imcpitch campaign` is not built yet")
}
