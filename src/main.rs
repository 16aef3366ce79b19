//! The `imcpitch` command line: parse, dispatch, print the error chain once.

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    let cli = imcpitch_cli::Cli::parse();
    match imcpitch_cli::run(cli) {
        Ok(code) => code,
        Err(err) => {
            if err
                .chain()
                .any(|e| matches!(e.downcast_ref::<std::io::Error>(), Some(io) if io.kind() == std::io::ErrorKind::BrokenPipe))
            {
                return ExitCode::SUCCESS;
            }
            eprintln!("error: {err:#}");
            ExitCode::from(2)
        }
    }
}

#[path = "cli/mod.rs"]
mod imcpitch_cli;
