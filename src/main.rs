//! The `imcpitch` command line: parse, dispatch, print the error chain once.
//!
//! Exit status: what the command returns (0, or 1 for a failed verdict or
//! flight), 2 for an error (bad input, unwritable output, an environment
//! fault). The commands print through the CLI's non-panicking writers
//! (`imcpitch_cli::out`), so a closed or full stdout never cuts a command
//! short nor changes a failure into a success: the first write error is
//! reported once on stderr; a closed pipe (`imcpitch campaign smoke.toml |
//! head`) keeps the command's status (1 stays 1, 0 stays 0); any other
//! write error (a full device) turns a success into 2.

use std::any::Any;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    // A print that still panics on a closed stream (one not routed through
    // the CLI's writers) is an environment fault, not a bug: exit 2 quietly.
    let default_hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        if !is_closed_pipe(info.payload()) {
            default_hook(info);
        }
    }));
    let cli = imcpitch_cli::Cli::parse();
    let result = match catch_unwind(AssertUnwindSafe(|| imcpitch_cli::run(cli))) {
        Ok(result) => result,
        Err(payload) if is_closed_pipe(&*payload) => return ExitCode::from(2),
        Err(payload) => std::panic::resume_unwind(payload),
    };
    let code = match result {
        Ok(code) => code,
        Err(err) => {
            let closed_pipe = err.chain().any(|e| {
                matches!(e.downcast_ref::<std::io::Error>(),
                         Some(io) if io.kind() == std::io::ErrorKind::BrokenPipe)
            });
            if !closed_pipe {
                errln(&format!("error: {}", error_chain(&err)));
            }
            ExitCode::from(2)
        }
    };
    #[cfg(feature = "heap-stats")]
    heap_stats::report();
    match imcpitch_cli::out::stdout_error() {
        None => code,
        Some(e) => {
            let closed = e.kind() == std::io::ErrorKind::BrokenPipe;
            errln(&format!(
                "imcpitch: cannot write to standard output ({e}){}",
                if closed {
                    "; the rest of the output was dropped"
                } else {
                    "; the output is incomplete"
                }
            ));
            if closed || code != ExitCode::SUCCESS {
                code
            } else {
                ExitCode::from(2)
            }
        }
    }
}

/// One line on stderr, a failure to write it ignored.
fn errln(line: &str) {
    use std::io::Write;
    let _ = writeln!(std::io::stderr().lock(), "{line}");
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

/// The heap counted (feature `heap-stats`, for `scripts/bench-scale.sh`):
/// the bytes live now and at the peak, of every allocation of the Rust code
/// (JSBSim's C++ allocations are not counted; the process's peak resident
/// set is the script's other column).
#[cfg(feature = "heap-stats")]
mod heap_stats {
    use std::alloc::{GlobalAlloc, Layout, System};
    use std::sync::atomic::{AtomicUsize, Ordering};

    static LIVE: AtomicUsize = AtomicUsize::new(0);
    static PEAK: AtomicUsize = AtomicUsize::new(0);

    struct Counting;

    fn grown(by: usize) {
        let now = LIVE.fetch_add(by, Ordering::Relaxed) + by;
        PEAK.fetch_max(now, Ordering::Relaxed);
    }

    // SAFETY: every call is forwarded to the system allocator unchanged;
    // the counters are only read.
    unsafe impl GlobalAlloc for Counting {
        unsafe fn alloc(&self, l: Layout) -> *mut u8 {
            grown(l.size());
            // SAFETY: the caller's contract, passed on.
            unsafe { System.alloc(l) }
        }
        unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
            LIVE.fetch_sub(l.size(), Ordering::Relaxed);
            // SAFETY: the caller's contract, passed on.
            unsafe { System.dealloc(p, l) }
        }
        unsafe fn realloc(&self, p: *mut u8, l: Layout, new_size: usize) -> *mut u8 {
            if new_size >= l.size() {
                grown(new_size - l.size());
            } else {
                LIVE.fetch_sub(l.size() - new_size, Ordering::Relaxed);
            }
            // SAFETY: the caller's contract, passed on.
            unsafe { System.realloc(p, l, new_size) }
        }
    }

    #[global_allocator]
    static ALLOCATOR: Counting = Counting;

    /// One line on stderr: `heap-stats: peak_bytes=P live_bytes=L`.
    pub fn report() {
        super::errln(&format!(
            "heap-stats: peak_bytes={} live_bytes={}",
            PEAK.load(Ordering::Relaxed),
            LIVE.load(Ordering::Relaxed)
        ));
    }
}
