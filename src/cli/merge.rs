//! `imcpitch merge` (not built yet).

use std::process::ExitCode;

/// Arguments of `imcpitch merge`.
#[derive(clap::Args, Debug)]
pub struct Args {}

/// Runs `imcpitch merge`.
pub fn run(_args: Args) -> anyhow::Result<ExitCode> {
    anyhow::bail!("`imcpitch merge` is not built yet")
}
