//! `imcpitch fly` (not built yet).

use std::process::ExitCode;

/// Arguments of `imcpitch fly`.
#[derive(clap::Args, Debug)]
pub struct Args {}

/// Runs `imcpitch fly`.
pub fn run(_args: Args) -> anyhow::Result<ExitCode> {
    anyhow::bail!("`imcpitch fly` is not built yet")
}
