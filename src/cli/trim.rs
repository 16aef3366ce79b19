//! `imcpitch trim` (not built yet).

use std::process::ExitCode;

/// Arguments of `imcpitch trim`.
#[derive(clap::Args, Debug)]
pub struct Args {}

/// Runs `imcpitch trim`.
pub fn run(_args: Args) -> anyhow::Result<ExitCode> {
    anyhow::bail!("`imcpitch trim` is not built yet")
}
