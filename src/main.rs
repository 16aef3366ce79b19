//! The `imcpitch` command line: parse, dispatch, print the error chain once.
//!
//! Exit status: what the command returns (0, or 1 for a failed verdict or
//! flight), 2 for an error (bad input, unwritable output). Writing to a
//! closed pipe (`imcpitch design | head -1`) ends the command quietly with
//! status 0.

use std::any::Any;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    // `println!` panics when stdout is a closed pipe; that panic is the
    // reader's choice to stop reading, not a bug: keep it silent and exit 0.
    let default_hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        if !is_closed_pipe(info.payload()) {
            default_hook(info);
        }
    }));
    let cli = imcpitch_cli::Cli::parse();
    let result = match catch_unwind(AssertUnwindSafe(|| imcpitch_cli::run(cli))) {
        Ok(result) => result,
        Err(payload) if is_closed_pipe(&*payload) => return ExitCode::SUCCESS,
        Err(payload) => std::panic::resume_unwind(payload),
    };
    match result {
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

/// Whether a panic is the standard library's "failed printing to stdout
/// (or stderr): Broken pipe" of `print!`/`eprint!` on a closed pipe.
fn is_closed_pipe(payload: &(dyn Any + Send)) -> bool {
    let msg = payload
        .downcast_ref::<String>()
        .map(String::as_str)
        .or_else(|| payload.downcast_ref::<&str>().copied());
    msg.is_some_and(|m| {
        m.starts_with("failed printing to std") && m.to_ascii_lowercase().contains("broken pipe")
    })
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
