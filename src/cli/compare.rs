//! `imcpitch compare` (not built yet).

use std::process::ExitCode;

/// Arguments of `imcpitch compare`.
#[derive(clap::Args, Debug)]
pub struct Args {}

/// Runs `imcpitch compare`.
pub fn run(_args: Args) -> anyhow::Result<ExitCode> {
    anyhow::bail!("`imcpitch compare` is not built yet")
}
