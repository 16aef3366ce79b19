//! `imcpitch linearize` (not built yet).

use std::process::ExitCode;

/// Arguments of `imcpitch linearize`.
#[derive(clap::Args, Debug)]
pub struct Args {}

/// Runs `imcpitch linearize`.
pub fn run(_args: Args) -> anyhow::Result<ExitCode> {
    anyhow::bail!("`imcpitch linearize` is not built yet")
}
