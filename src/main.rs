//! The `imcpitch` command line: parse, dispatch, print the error chain once.

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    let cli = imcpitch_cli::Cli::parse();
    match imcpitch_cli::run(cli) {
        Ok(code) => code,
        Err(err) => {
            if err.chain().any(|e| {
                matches!(e.downcast_ref::<std::io::Error>(),
                         Some(io) if io.kind() == std::io::ErrorKind::BrokenPipe)
            }) {
                return ExitCode::SUCCESS;
            }
            eprintln!("error: {}", error_chain(&err));
            ExitCode::from(2)
        }
    }
}

/// The error and its causes joined by `: `, each cause printed once: the
/// library's error messages often carry their source's text already (so that
/// they read well on their own), and a cause whose text is already in the
/// message is not repeated.
fn error_chain(err: &anyhow::Error) -> String {
    let mut msg = err.to_string();
    for cause in err.chain().skip(1) {
        let c = cause.to_string();
        if !msg.contains(&c) {
            msg.push_str(": ");
            msg.push_str(&c);
        }
    }
    msg
}

#[path = "cli/mod.rs"]
mod imcpitch_cli;
