//! `imcpitch design` (not built yet).

use std::process::ExitCode;

/// Arguments of `imcpitch design`.
#[derive(clap::Args, Debug)]
pub struct Args {}

/// Runs `imcpitch design`.
pub fn run(_args: Args) -> anyhow::Result<ExitCode> {
    anyhow::bail!("`imcpitch design` is not built yet")
}
