//! Where a campaign's time goes: per-phase clocks of the calling thread.
//!
//! ```text
//! profile::timed(Phase::Trim, || solve())     charges the call's wall time to Trim
//! profile::take()                             this thread's totals since the last take, reset
//! ```
//! The clocks are exclusive: a phase entered inside another (a trim inside
//! a linearisation's solve) stops the outer one's clock until it returns,
//! so the phases of a thread never count a second twice and their sum is
//! at most the thread's busy time. Each thread has its own clocks (no
//! locking, nothing shared); a campaign takes them after every run and
//! adds them up ([`PhaseTimes::add`]). The clocks are the thread's CPU
//! time (`CLOCK_THREAD_CPUTIME_ID`, POSIX), so that other processes on a
//! shared machine do not inflate them; they are read at each phase
//! boundary only (a few per probe flight), never per step.

use std::cell::RefCell;

use serde::Serialize;

/// A phase of a campaign run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// Loading an aircraft into a JSBSim executive (XML parse, set-up).
    Load,
    /// Solving a trim point.
    Trim,
    /// JSBSim's `FGLinearization` at a trim point.
    Linearise,
    /// The linear margins and the sampled-data prediction of a run.
    Predict,
    /// The run's own flight.
    Flight,
    /// The margin probes' flights.
    Probes,
    /// The growth-rate detector reading the probes.
    Detector,
    /// Summary, plots and verdict files.
    Reports,
}

impl Phase {
    /// Every phase, in report order.
    pub const ALL: [Phase; 8] = [
        Phase::Load,
        Phase::Trim,
        Phase::Linearise,
        Phase::Predict,
        Phase::Flight,
        Phase::Probes,
        Phase::Detector,
        Phase::Reports,
    ];

    /// Its name in reports.
    pub fn name(self) -> &'static str {
        match self {
            Phase::Load => "load",
            Phase::Trim => "trim",
            Phase::Linearise => "linearise",
            Phase::Predict => "predict",
            Phase::Flight => "flight",
            Phase::Probes => "probes",
            Phase::Detector => "detector",
            Phase::Reports => "reports",
        }
    }

    fn index(self) -> usize {
        self as usize
    }
}

/// This thread's CPU time, s (POSIX `clock_gettime(CLOCK_THREAD_CPUTIME_ID)`).
pub fn thread_cpu_s() -> f64 {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `ts` is a valid, writable timespec; the call writes only it.
    let rc = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    if rc != 0 {
        return 0.0;
    }
    ts.tv_sec as f64 + 1e-9 * ts.tv_nsec as f64
}

/// The process's CPU time (user + system, every thread), s (POSIX
/// `getrusage(RUSAGE_SELF)`).
pub fn process_cpu_s() -> f64 {
    // SAFETY: an all-zero rusage is a valid value; the call writes only it.
    let mut u: libc::rusage = unsafe { std::mem::zeroed() };
    // SAFETY: `u` is a valid, writable rusage.
    if unsafe { libc::getrusage(libc::RUSAGE_SELF, &mut u) } != 0 {
        return 0.0;
    }
    let tv = |t: libc::timeval| t.tv_sec as f64 + 1e-6 * t.tv_usec as f64;
    tv(u.ru_utime) + tv(u.ru_stime)
}

/// Seconds per phase (summed over threads: CPU-seconds).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct PhaseTimes {
    /// [`Phase::Load`], s.
    pub load_s: f64,
    /// [`Phase::Trim`], s.
    pub trim_s: f64,
    /// [`Phase::Linearise`], s.
    pub linearise_s: f64,
    /// [`Phase::Predict`], s.
    pub predict_s: f64,
    /// [`Phase::Flight`], s.
    pub flight_s: f64,
    /// [`Phase::Probes`], s.
    pub probes_s: f64,
    /// [`Phase::Detector`], s.
    pub detector_s: f64,
    /// [`Phase::Reports`], s.
    pub reports_s: f64,
}

impl PhaseTimes {
    /// The time of `phase`, s.
    pub fn get(&self, phase: Phase) -> f64 {
        *self.slot(phase)
    }

    /// Adds `s` seconds to `phase`.
    pub fn charge(&mut self, phase: Phase, s: f64) {
        *self.slot_mut(phase) += s;
    }

    /// Adds another set of times.
    pub fn add(&mut self, other: &PhaseTimes) {
        for p in Phase::ALL {
            self.charge(p, other.get(p));
        }
    }

    /// The sum over the phases, s.
    pub fn total_s(&self) -> f64 {
        Phase::ALL.iter().map(|&p| self.get(p)).sum()
    }

    fn slot(&self, phase: Phase) -> &f64 {
        match phase {
            Phase::Load => &self.load_s,
            Phase::Trim => &self.trim_s,
            Phase::Linearise => &self.linearise_s,
            Phase::Predict => &self.predict_s,
            Phase::Flight => &self.flight_s,
            Phase::Probes => &self.probes_s,
            Phase::Detector => &self.detector_s,
            Phase::Reports => &self.reports_s,
        }
    }

    fn slot_mut(&mut self, phase: Phase) -> &mut f64 {
        match phase {
            Phase::Load => &mut self.load_s,
            Phase::Trim => &mut self.trim_s,
            Phase::Linearise => &mut self.linearise_s,
            Phase::Predict => &mut self.predict_s,
            Phase::Flight => &mut self.flight_s,
            Phase::Probes => &mut self.probes_s,
            Phase::Detector => &mut self.detector_s,
            Phase::Reports => &mut self.reports_s,
        }
    }
}

/// Where a campaign session's CPU time went (`summary.json`'s `time`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SessionTime {
    /// Runs computed in the session (a resumed campaign's recorded runs
    /// are not).
    pub runs: usize,
    /// Worker threads.
    pub threads: usize,
    /// Wall time of the runs and the reports, s.
    pub wall_s: f64,
    /// The process's CPU time over the runs and the reports, s.
    pub cpu_s: f64,
    /// CPU time per phase, summed over the threads, s.
    pub phases_cpu_s: PhaseTimes,
    /// CPU time in no phase (each run's set-up, bookkeeping, waiting
    /// threads' spinning), s: `cpu_s` less the phases.
    pub other_cpu_s: f64,
}

impl SessionTime {
    /// The runs' part: `phases` and `cpu_s` over `wall_s`; `other_cpu_s`
    /// follows.
    pub fn new(runs: usize, threads: usize, wall_s: f64, cpu_s: f64, phases: PhaseTimes) -> Self {
        Self {
            runs,
            threads,
            wall_s,
            cpu_s,
            phases_cpu_s: phases,
            other_cpu_s: (cpu_s - phases.total_s()).max(0.0),
        }
    }

    /// Adds the reports' phase times (theirs, and any other phase they
    /// entered), CPU time and wall time.
    pub fn with_reports(mut self, phases: &PhaseTimes, cpu_s: f64, wall_s: f64) -> Self {
        self.phases_cpu_s.add(phases);
        self.cpu_s += cpu_s;
        self.wall_s += wall_s;
        self.other_cpu_s = (self.cpu_s - self.phases_cpu_s.total_s()).max(0.0);
        self
    }

    /// One line: `CPU time of this session (56 runs, 2 threads, 5.1 s
    /// wall, 9.8 s CPU): trim 0.41 s (4 %), ...`.
    pub fn line(&self) -> String {
        let pct = |s: f64| 100.0 * s / self.cpu_s.max(1e-12);
        let mut parts: Vec<String> = Phase::ALL
            .iter()
            .map(|&p| {
                let s = self.phases_cpu_s.get(p);
                format!("{} {s:.2} s ({:.0} %)", p.name(), pct(s))
            })
            .collect();
        parts.push(format!(
            "other {:.2} s ({:.0} %)",
            self.other_cpu_s,
            pct(self.other_cpu_s)
        ));
        format!(
            "CPU time of this session ({}, {}, {:.1} s wall, {:.1} s CPU): {}.",
            crate::report::count(self.runs, "run"),
            crate::report::count(self.threads, "thread"),
            self.wall_s,
            self.cpu_s,
            parts.join(", ")
        )
    }
}

/// A thread's clocks: the totals, the phases entered (innermost last) and
/// when the innermost one last started counting.
struct Clocks {
    totals: [f64; Phase::ALL.len()],
    stack: Vec<Phase>,
    since: Option<f64>,
}

thread_local! {
    static CLOCKS: RefCell<Clocks> = const {
        RefCell::new(Clocks {
            totals: [0.0; Phase::ALL.len()],
            stack: Vec::new(),
            since: None,
        })
    };
}

/// Charges the time since the innermost phase's clock started to it and
/// restarts the clock at `now`.
fn settle(c: &mut Clocks, now: f64) {
    if let (Some(&top), Some(since)) = (c.stack.last(), c.since) {
        c.totals[top.index()] += (now - since).max(0.0);
    }
    c.since = Some(now);
}

/// Runs `f`, charging the CPU time it takes (less that of phases entered
/// inside it) to `phase` on this thread's clocks.
pub fn timed<T>(phase: Phase, f: impl FnOnce() -> T) -> T {
    CLOCKS.with(|c| {
        let mut c = c.borrow_mut();
        settle(&mut c, thread_cpu_s());
        c.stack.push(phase);
    });
    // Leaves the phase on return and on unwinding alike.
    struct Leave;
    impl Drop for Leave {
        fn drop(&mut self) {
            CLOCKS.with(|c| {
                let mut c = c.borrow_mut();
                settle(&mut c, thread_cpu_s());
                c.stack.pop();
            });
        }
    }
    let _leave = Leave;
    f()
}

/// This thread's totals since the last `take`, and resets them (a phase
/// still open keeps counting from now).
pub fn take() -> PhaseTimes {
    CLOCKS.with(|c| {
        let mut c = c.borrow_mut();
        settle(&mut c, thread_cpu_s());
        let mut t = PhaseTimes::default();
        for p in Phase::ALL {
            t.charge(p, c.totals[p.index()]);
        }
        c.totals = [0.0; Phase::ALL.len()];
        t
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Burns `s` seconds of this thread's CPU.
    fn spin(s: f64) {
        let t = thread_cpu_s();
        while thread_cpu_s() - t < s {
            std::hint::spin_loop();
        }
    }

    /// Exclusive clocks: the inner phase's time is not the outer one's,
    /// and the two add up to the outer call's CPU time.
    #[test]
    fn nested_phases_are_exclusive() {
        let _ = take();
        let t0 = thread_cpu_s();
        timed(Phase::Linearise, || {
            spin(0.02);
            timed(Phase::Trim, || spin(0.03));
            spin(0.01);
        });
        let wall = thread_cpu_s() - t0;
        let t = take();
        assert!(t.trim_s >= 0.03 && t.trim_s < 0.03 + 0.02, "{t:?}");
        assert!(
            t.linearise_s >= 0.03 && t.linearise_s < wall - 0.03 + 1e-9,
            "{t:?}"
        );
        assert!((t.total_s() - wall).abs() < 1e-3, "{t:?} vs {wall}");
        // Taken: reset.
        assert_eq!(take().total_s(), 0.0);
    }

    #[test]
    fn a_panic_leaves_the_phase() {
        let _ = take();
        let r = std::panic::catch_unwind(|| timed(Phase::Probes, || panic!("boom")));
        assert!(r.is_err());
        timed(Phase::Detector, || spin(0.005));
        let t = take();
        assert!(t.detector_s >= 0.005);
        CLOCKS.with(|c| assert!(c.borrow().stack.is_empty()));
    }
}
