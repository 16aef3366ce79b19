//! Progress of a long command on stderr: a bar on a terminal; without one
//! (a CI log, a Slurm output file, `2> log`) or with `CI` set, a plain line
//! at a steady interval (done/total, failed, rate, ETA), plus one at the
//! start and one at the end; nothing when quiet.
//!
//! Lines are written by a ticker thread, so they keep coming while a slow
//! item runs. Writing errors (a closed stderr) are ignored: progress never
//! ends a command.

use std::io::{IsTerminal, Write as _};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Condvar, Mutex};
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// Default interval between two progress lines.
pub const DEFAULT_PROGRESS_INTERVAL: Duration = Duration::from_secs(10);

/// How progress is shown.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ProgressMode {
    /// Nothing (`--quiet`, and the library's default).
    #[default]
    Quiet,
    /// A bar when stderr is a terminal and `CI` is unset, else a line every
    /// `interval`.
    Auto {
        /// Time between two lines (non-terminal output).
        interval: Duration,
    },
}

impl ProgressMode {
    /// `Auto` with [`DEFAULT_PROGRESS_INTERVAL`], or `Quiet`.
    pub fn auto_unless(quiet: bool) -> Self {
        if quiet {
            ProgressMode::Quiet
        } else {
            ProgressMode::Auto {
                interval: DEFAULT_PROGRESS_INTERVAL,
            }
        }
    }
}

struct State {
    label: String,
    unit: &'static str,
    total: u64,
    resumed: u64,
    done: AtomicU64,
    failed: AtomicU64,
    start: Instant,
    message: Mutex<String>,
    stop: Mutex<bool>,
    wake: Condvar,
}

impl State {
    /// One progress line.
    fn line(&self, finished: bool) -> String {
        let done = self.done.load(Ordering::Acquire);
        let failed = self.failed.load(Ordering::Acquire);
        let elapsed = self.start.elapsed().as_secs_f64();
        let new = done.saturating_sub(self.resumed);
        let rate = if elapsed > 0.0 {
            new as f64 / elapsed
        } else {
            0.0
        };
        let mut s = format!("[{}] {done}/{} {}", self.label, self.total, self.unit);
        if self.resumed > 0 {
            s.push_str(&format!(" ({} resumed)", self.resumed));
        }
        s.push_str(&format!(
            ", {failed} failed, {rate:.2} {}/s, elapsed {}",
            self.unit,
            duration_text(elapsed)
        ));
        if finished {
            s.push_str(", done");
        } else if rate > 0.0 {
            let eta = self.total.saturating_sub(done) as f64 / rate;
            s.push_str(&format!(", ETA {}", duration_text(eta)));
        } else {
            s.push_str(", ETA -");
        }
        if let Ok(m) = self.message.lock() {
            if !m.is_empty() && !finished {
                s.push_str(&format!(": {m}"));
            }
        }
        s
    }

    fn print(&self, finished: bool) {
        let _ = writeln!(std::io::stderr().lock(), "{}", self.line(finished));
    }
}

/// `42 s`, `3 min 05 s`, `2 h 07 min`.
fn duration_text(s: f64) -> String {
    if !s.is_finite() {
        return "-".into();
    }
    let t = s.round() as u64;
    match t {
        0..=59 => format!("{t} s"),
        60..=3599 => format!("{} min {:02} s", t / 60, t % 60),
        _ => format!("{} h {:02} min", t / 3600, (t % 3600) / 60),
    }
}

/// A progress reporter (see the module docs). Cheap to update from many
/// threads; stops its ticker when finished or dropped.
pub struct Progress {
    state: Option<Arc<State>>,
    bar: Option<ProgressBar>,
    ticker: Option<std::thread::JoinHandle<()>>,
}

impl Progress {
    /// Starts reporting `total` items (`unit`: `runs`, `flights`, ...) of
    /// which `already_done` were done before (a resume).
    pub fn start(
        label: impl Into<String>,
        unit: &'static str,
        total: u64,
        already_done: u64,
        mode: ProgressMode,
    ) -> Self {
        let ProgressMode::Auto { interval } = mode else {
            return Progress {
                state: None,
                bar: None,
                ticker: None,
            };
        };
        let state = Arc::new(State {
            label: label.into(),
            unit,
            total,
            resumed: already_done,
            done: AtomicU64::new(already_done),
            failed: AtomicU64::new(0),
            start: Instant::now(),
            message: Mutex::new(String::new()),
            stop: Mutex::new(false),
            wake: Condvar::new(),
        });
        let terminal = std::io::stderr().is_terminal() && std::env::var_os("CI").is_none();
        if terminal {
            let bar = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr());
            let template = format!(
                "{{spinner}} [{{elapsed_precise}}] {{bar:40}} {{pos}}/{{len}} {unit}  {{per_sec}}  ETA {{eta}}  {{msg}}"
            );
            if let Ok(style) = ProgressStyle::with_template(&template) {
                bar.set_style(style);
            }
            bar.set_position(already_done);
            return Progress {
                state: Some(state),
                bar: Some(bar),
                ticker: None,
            };
        }
        state.print(false);
        let s = Arc::clone(&state);
        let ticker = std::thread::Builder::new()
            .name("progress".into())
            .spawn(move || loop {
                let Ok(guard) = s.stop.lock() else { return };
                let Ok((guard, _)) = s.wake.wait_timeout_while(guard, interval, |stop| !*stop)
                else {
                    return;
                };
                if *guard {
                    return;
                }
                drop(guard);
                s.print(false);
            })
            .ok();
        Progress {
            state: Some(state),
            bar: None,
            ticker,
        }
    }

    /// One item done (`failed`: it failed).
    pub fn inc(&self, failed: bool) {
        if let Some(s) = &self.state {
            s.done.fetch_add(1, Ordering::AcqRel);
            if failed {
                s.failed.fetch_add(1, Ordering::AcqRel);
            }
        }
        if let Some(b) = &self.bar {
            b.inc(1);
            if failed {
                let n = self
                    .state
                    .as_ref()
                    .map_or(0, |s| s.failed.load(Ordering::Acquire));
                b.set_message(format!("{n} failed"));
            }
        }
    }

    /// What is being done now (shown on the bar and in the lines).
    pub fn message(&self, m: impl Into<String>) {
        let m = m.into();
        if let Some(b) = &self.bar {
            b.set_message(m.clone());
        }
        if let Some(s) = &self.state {
            if let Ok(mut g) = s.message.lock() {
                *g = m;
            }
        }
    }

    /// Stops the ticker and prints the final line (or clears the bar).
    pub fn finish(mut self) {
        self.stop(true);
    }

    fn stop(&mut self, final_line: bool) {
        if let Some(b) = self.bar.take() {
            b.finish_and_clear();
            return;
        }
        if let Some(s) = &self.state {
            if let Ok(mut g) = s.stop.lock() {
                *g = true;
            }
            s.wake.notify_all();
            if let Some(t) = self.ticker.take() {
                let _ = t.join();
            }
            if final_line {
                s.print(true);
            }
        }
        self.state = None;
    }
}

impl Drop for Progress {
    fn drop(&mut self) {
        self.stop(false);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_shows_counts_rate_and_eta() {
        let s = State {
            label: "campaign t".into(),
            unit: "runs",
            total: 10,
            resumed: 2,
            done: AtomicU64::new(6),
            failed: AtomicU64::new(1),
            start: Instant::now() - Duration::from_secs(8),
            message: Mutex::new(String::new()),
            stop: Mutex::new(false),
            wake: Condvar::new(),
        };
        let l = s.line(false);
        // 4 new runs in 8 s: 0.5 runs/s, 4 left: 8 s.
        assert!(
            l.starts_with("[campaign t] 6/10 runs (2 resumed), 1 failed, 0.50 runs/s"),
            "{l}"
        );
        assert!(l.ends_with("ETA 8 s"), "{l}");
        assert!(s.line(true).ends_with(", done"));
        assert_eq!(duration_text(185.0), "3 min 05 s");
        assert_eq!(duration_text(7620.0), "2 h 07 min");
    }

    #[test]
    fn quiet_does_nothing() {
        let p = Progress::start("x", "runs", 3, 0, ProgressMode::Quiet);
        p.inc(true);
        p.message("m");
        assert!(p.state.is_none());
        p.finish();
    }
}
