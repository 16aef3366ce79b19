//! `imcpitch linear` (not built yet).

use std::process::ExitCode;

/// Arguments of `imcpitch linear`.
#[derive(clap::Args, Debug)]
pub struct Args {}

/// Runs `imcpitch linear`.
pub fn run(_args: Args) -> anyhow::Result<ExitCode> {
    anyhow::bail!("`imcpitch linear` is not built yet")
}
