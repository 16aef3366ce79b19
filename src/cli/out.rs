//! Standard output and standard error that never panic: the commands print
//! through [`outln!`] / [`out!`] and [`errln!`], which record the first
//! write error instead of unwinding (as `println!` does), so that the
//! command runs to its end and its exit status survives a closed or full
//! stdout: a failing verdict piped into `head` under `pipefail` still
//! exits with status 1. `main` reports the recorded error once on stderr ([`stdout_error`]) and
//! decides the status: a closed pipe keeps the command's status (the
//! reader chose to stop), any other write error (a full device) turns a
//! success into 2 (the output was lost).

use std::io::Write;
use std::sync::Mutex;

/// The first error met writing stdout, and whether later writes were
/// skipped after it.
static STDOUT_ERROR: Mutex<Option<std::io::Error>> = Mutex::new(None);

/// Writes `args` to stdout unless a write already failed; a failure is
/// recorded (see the module docs), never a panic.
pub fn write_stdout(args: std::fmt::Arguments<'_>) {
    let Ok(mut err) = STDOUT_ERROR.lock() else {
        return;
    };
    if err.is_some() {
        return;
    }
    let mut lock = std::io::stdout().lock();
    if let Err(e) = lock.write_fmt(args).and_then(|()| lock.flush()) {
        *err = Some(e);
    }
}

/// Writes `args` to stderr, ignoring failures (there is nowhere left to
/// report them).
pub fn write_stderr(args: std::fmt::Arguments<'_>) {
    let _ = std::io::stderr().lock().write_fmt(args);
}

/// Flushes stdout and returns the first write error met, if any.
pub fn stdout_error() -> Option<std::io::Error> {
    let mut err = STDOUT_ERROR.lock().ok()?;
    if err.is_none() {
        if let Err(e) = std::io::stdout().lock().flush() {
            *err = Some(e);
        }
    }
    err.take()
}
