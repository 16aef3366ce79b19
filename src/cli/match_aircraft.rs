//! `imcpitch match-aircraft` (not built yet).

use std::process::ExitCode;

/// Arguments of `imcpitch match-aircraft`.
#[derive(clap::Args, Debug)]
pub struct Args {}

/// Runs `imcpitch match-aircraft`.
pub fn run(_args: Args) -> anyhow::Result<ExitCode> {
    anyhow::bail!("`imcpitch match-aircraft` is not built yet")
}
