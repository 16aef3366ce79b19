//! `imcpitch models` (not built yet).

use std::process::ExitCode;

/// Arguments of `imcpitch models`.
#[derive(clap::Args, Debug)]
pub struct Args {}

/// Runs `imcpitch models`.
pub fn run(_args: Args) -> anyhow::Result<ExitCode> {
    anyhow::bail!("`imcpitch models` is not built yet")
}
