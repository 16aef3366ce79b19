//! The real JSBSim 1.3.3 engine behind a safe, SI-unit wrapper.
//!
//! [`Fdm`] owns one JSBSim executive (`FGFDMExec`) created through the
//! `jsbsim-sys` shim. Every fallible call returns `Result<_, FdmError>` whose
//! message names the file or property at fault; JSBSim's C++ exceptions and
//! `false` returns are turned into errors in the shim and never cross into Rust.
//!
//! # Units
//! The Rust side sees SI units and radians only. A property's JSBSim unit is
//! read from the suffix of its name (`-fps`, `-ft`, `-slugs_ft2`, `-lbs`,
//! `-psf`, `-deg`, `-kts`, ...; see [`unit_of`]) and converted both ways in
//! [`Fdm::get`] / [`Fdm::set`] and the by-name variants: `velocities/u-fps` is
//! read in m/s, `attitude/theta-deg` in rad. `-rad`, `-rad_sec`, `-norm` and
//! unsuffixed properties pass unchanged. [`props`] lists the names used here.
//!
//! # Typical use
//! ```no_run
//! use imcpitch::fdm::{props, Fdm, TrimMode};
//! # fn main() -> Result<(), imcpitch::fdm::FdmError> {
//! let mut fdm = Fdm::new(std::path::Path::new("."))?; // holds aircraft/
//! fdm.load_model("mywing")?;
//! fdm.set_dt(1.0 / 120.0)?;
//! fdm.set_by_name(props::IC_VT_FPS, 20.0)?; // 20 m/s
//! fdm.set_by_name(props::IC_H_SL_FT, 300.0)?; // 300 m
//! fdm.run_ic()?;
//! let trim = fdm.trim(TrimMode::Longitudinal)?;
//! let theta = fdm.handle(props::THETA_RAD)?; // looked up once
//! let de = fdm.handle(props::ELEVATOR_CMD_NORM)?;
//! for _ in 0..1200 {
//!     let th = fdm.get(&theta)?; // rad, no lookup by name
//!     fdm.set(&de, -0.5 * th)?;
//!     fdm.step()?;
//! }
//! # let _ = trim; Ok(()) }
//! ```
//!
//! # Threads
//! An [`Fdm`] is `Send` but not `Sync`: move it into a worker thread, never
//! share it. Several `Fdm`s may run at once on different threads (rayon). The
//! process-wide state of JSBSim (the static debug level, the lazily filled
//! unit table of `FGXMLElement`) is initialised once by the shim when the first
//! executive is opened: it creates and destroys a first executive on the calling
//! thread while concurrent callers wait (JSBSim issue #666 asks users to
//! finish creating the first instance before going multithreaded). Call
//! [`initialize`] on the main thread before starting workers to make that
//! explicit. JSBSim's log is routed per thread into the `Fdm` in use (see
//! [`Fdm::drain_log`]), so nothing is printed on the console; set
//! `JSBSIM_DEBUG` to get JSBSim's own console output back. Models with a
//! `<magnetometer>` component use process-wide scratch arrays in JSBSim's
//! `coremag.cxx` and must not run on several threads at once.
//!
//! # Divergence
//! JSBSim does not always fail loudly: a diverging model can go on with NaN
//! states. [`Fdm::step`] checks the vehicle state after every step, and every
//! value handed out ([`Fdm::get`], [`Fdm::get_by_name`], accelerations,
//! linearisations) is checked; a non-finite value is
//! [`FdmError::Diverged`] with the simulation time.

mod error;
pub mod files;
pub mod governor;
mod linearization;
pub mod mixture;
pub mod props;
mod units;

pub use error::FdmError;
pub use linearization::Linearization;
pub use units::{unit_of, Unit, KG_PER_SLUG, M_PER_FT, M_S_PER_KT, N_PER_LBF};

use std::ffi::{c_char, c_int, c_long, CStr, CString};
use std::path::{Path, PathBuf};
use std::ptr::NonNull;
use std::sync::atomic::{AtomicU64, Ordering};

use jsbsim_sys as sys;

/// Result of the `fdm` module.
pub type Result<T, E = FdmError> = std::result::Result<T, E>;

/// The JSBSim version the crate is built with (`"1.3.3"`).
pub fn jsbsim_version() -> &'static str {
    // SAFETY: the shim returns a pointer to a static NUL-terminated string.
    unsafe { CStr::from_ptr(sys::jsb_version()) }
        .to_str()
        .unwrap_or("unknown")
}

/// Runs JSBSim's process-wide initialisation now, on the calling thread
/// (creates and destroys a first executive; idempotent and thread-safe).
///
/// Opening the first [`Fdm`] does the same implicitly; calling this on the
/// main thread before spawning workers makes the order explicit.
///
/// # Errors
/// [`FdmError::Open`] when JSBSim cannot create an executive at all.
pub fn initialize() -> Result<()> {
    Fdm::new(Path::new(".")).map(drop)
}

/// The directories an executive searches (JSBSim's root, aircraft, engine and
/// systems paths). Relative paths are taken from `root`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FdmPaths {
    /// JSBSim's root directory.
    pub root: PathBuf,
    /// Aircraft directory (`<aircraft>/<model>/<model>.xml`).
    pub aircraft: PathBuf,
    /// Engine directory (searched after `<aircraft>/<model>/Engines`).
    pub engine: PathBuf,
    /// Systems directory (searched after `<aircraft>/<model>/Systems`).
    pub systems: PathBuf,
}

impl FdmPaths {
    /// `root` with JSBSim's default layout: `aircraft/`, `engine/`, `systems/`.
    pub fn new(root: &Path) -> Self {
        Self {
            root: root.to_path_buf(),
            aircraft: PathBuf::from("aircraft"),
            engine: PathBuf::from("engine"),
            systems: PathBuf::from("systems"),
        }
    }
}

/// JSBSim's trim modes (`JSBSim::TrimMode`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum TrimMode {
    /// Longitudinal: udot, wdot, qdot with throttle, alpha, pitch trim.
    Longitudinal,
    /// Full: all six axes.
    Full,
    /// On the ground.
    Ground,
    /// Pull-up at the IC's target load factor.
    Pullup,
    /// Coordinated turn.
    Turn,
}

impl TrimMode {
    fn code(self) -> c_int {
        match self {
            TrimMode::Longitudinal => 0,
            TrimMode::Full => 1,
            TrimMode::Ground => 2,
            TrimMode::Pullup => 3,
            TrimMode::Turn => 5,
        }
    }

    /// Which body accelerations (u̇, v̇, ẇ, ṗ, q̇, ṙ) this mode drives to zero
    /// (JSBSim's `FGTrim::SetMode` axes; pull-up and turn targets such as the
    /// load factor are not accelerations and are left out).
    pub fn trimmed_axes(self) -> [bool; 6] {
        match self {
            TrimMode::Longitudinal => [true, false, true, false, true, false],
            TrimMode::Ground => [false, false, true, true, true, false],
            TrimMode::Pullup => [true, true, false, true, true, true],
            TrimMode::Full | TrimMode::Turn => [true; 6],
        }
    }

    /// The mode's name.
    pub fn name(self) -> &'static str {
        match self {
            TrimMode::Longitudinal => "longitudinal",
            TrimMode::Full => "full",
            TrimMode::Ground => "ground",
            TrimMode::Pullup => "pullup",
            TrimMode::Turn => "turn",
        }
    }
}

/// Body-axis accelerations at one state, in SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyAccelerations {
    /// u̇ (m/s²).
    pub udot_m_s2: f64,
    /// v̇ (m/s²).
    pub vdot_m_s2: f64,
    /// ẇ (m/s²).
    pub wdot_m_s2: f64,
    /// ṗ (rad/s²).
    pub pdot_rad_s2: f64,
    /// q̇ (rad/s²).
    pub qdot_rad_s2: f64,
    /// ṙ (rad/s²).
    pub rdot_rad_s2: f64,
}

impl BodyAccelerations {
    fn from_jsbsim(a: &[f64; 6]) -> Self {
        Self {
            udot_m_s2: a[0] * M_PER_FT,
            vdot_m_s2: a[1] * M_PER_FT,
            wdot_m_s2: a[2] * M_PER_FT,
            pdot_rad_s2: a[3],
            qdot_rad_s2: a[4],
            rdot_rad_s2: a[5],
        }
    }

    /// Trim cost: the sum of squares of the six accelerations, in SI.
    ///
    /// # Formula
    /// ```text
    /// J = u̇² + v̇² + ẇ² + ṗ² + q̇² + ṙ²   ((m/s²)² and (rad/s²)²)
    /// ```
    pub fn cost(&self) -> f64 {
        self.as_array().iter().map(|v| v * v).sum()
    }

    /// The six accelerations in the order u̇, v̇, ẇ, ṗ, q̇, ṙ.
    pub fn as_array(&self) -> [f64; 6] {
        [
            self.udot_m_s2,
            self.vdot_m_s2,
            self.wdot_m_s2,
            self.pdot_rad_s2,
            self.qdot_rad_s2,
            self.rdot_rad_s2,
        ]
    }

    /// Sum of squares over the axes a trim mode drives to zero
    /// ([`TrimMode::trimmed_axes`]), in SI.
    pub fn cost_for(&self, mode: TrimMode) -> f64 {
        self.as_array()
            .iter()
            .zip(mode.trimmed_axes())
            .filter(|(_, on)| *on)
            .map(|(v, _)| v * v)
            .sum()
    }

    fn all_finite(&self) -> bool {
        self.cost().is_finite()
    }
}

/// Outcome of a successful JSBSim trim.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrimReport {
    /// The mode used.
    pub mode: TrimMode,
    /// The accelerations left at the trim point.
    pub residual: BodyAccelerations,
    /// [`BodyAccelerations::cost_for`] of `residual` for `mode`: the
    /// squared accelerations left on the trimmed axes ((m/s²)², (rad/s²)²).
    pub cost: f64,
}

/// Severity of a JSBSim log record.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum LogLevel {
    /// Frequent messages.
    Bulk,
    /// Debug messages.
    Debug,
    /// Information.
    Info,
    /// Possible problem.
    Warn,
    /// Recoverable problem.
    Error,
    /// Fatal problem (an exception follows).
    Fatal,
    /// Unconditional output.
    Stdout,
}

/// One record of JSBSim's log, captured by the shim.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LogRecord {
    /// Severity.
    pub level: LogLevel,
    /// The text (with the XML file and line when JSBSim gives them).
    pub text: String,
}

/// A property looked up once ([`Fdm::handle`]): the fast path for per-step
/// reads and writes. It carries the SI conversion factor of its unit suffix.
///
/// A handle is tied to the executive and model it came from; using it with
/// another [`Fdm`], or after [`Fdm::load_model`], is
/// [`FdmError::StaleHandle`].
#[derive(Debug, Clone)]
pub struct Handle {
    node: NonNull<sys::jsb_node>,
    token: u64,
    factor: f64,
    unit: Unit,
    name: String,
}

// SAFETY: a Handle is an inert token: its node pointer is only dereferenced by
// the shim through the Fdm it belongs to (checked by `token`), under that
// Fdm's own borrow rules. Sending or sharing the token itself is harmless.
unsafe impl Send for Handle {}
// SAFETY: see above; a shared Handle gives no access to the node by itself.
unsafe impl Sync for Handle {}

impl Handle {
    /// The JSBSim property name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The unit suffix and its SI conversion.
    pub fn unit(&self) -> Unit {
        self.unit
    }
}

/// Source of unique tokens for (executive, model) pairs.
static NEXT_TOKEN: AtomicU64 = AtomicU64::new(1);

fn fresh_token() -> u64 {
    NEXT_TOKEN.fetch_add(1, Ordering::Relaxed)
}

fn path_str(p: &Path) -> Result<CString> {
    let s = p
        .to_str()
        .ok_or_else(|| FdmError::NonUtf8Path(p.to_path_buf()))?;
    Ok(CString::new(s)?)
}

/// One JSBSim executive (RAII: dropped with the `Fdm`).
///
/// See the [module documentation](self) for units, threads and divergence.
#[derive(Debug)]
pub struct Fdm {
    raw: NonNull<sys::jsb_fdm>,
    token: u64,
    paths: FdmPaths,
    model: Option<String>,
    /// Constant-speed propellers held at their governed blade angle
    /// ([`Fdm::govern_propellers`]).
    governed: Vec<Governed>,
    /// Piston engines' mixture commands leaned after every `RunIC`, and the
    /// ambient pressure they are leaned for ([`Fdm::lean_piston_engines`]).
    leaned: Option<(Vec<Handle>, Handle)>,
}

/// Each engine's propeller speed and blade angle ([`Fdm::propeller_states`]),
/// kept in JSBSim's units (rpm, degrees) for [`Fdm::reset_engines`]; NaN
/// for an engine without a propeller.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PropellerStates {
    rpm: Vec<f64>,
    pitch_deg: Vec<f64>,
}

impl PropellerStates {
    /// The number of engines.
    pub fn engines(&self) -> usize {
        self.rpm.len()
    }

    /// Engine `i`'s propeller speed in rad/s (`None` without a propeller).
    pub fn speed_rad_s(&self, i: usize) -> Option<f64> {
        let r = *self.rpm.get(i)?;
        r.is_finite().then_some(r * std::f64::consts::TAU / 60.0)
    }

    /// Whether any engine has a propeller.
    pub fn any(&self) -> bool {
        self.rpm.iter().any(|r| r.is_finite())
    }

    /// The same states with every propeller `d_rad_s` faster.
    pub fn faster_by(&self, d_rad_s: f64) -> Self {
        let d_rpm = d_rad_s * 60.0 / std::f64::consts::TAU;
        Self {
            rpm: self.rpm.iter().map(|r| r + d_rpm).collect(),
            pitch_deg: self.pitch_deg.clone(),
        }
    }
}

/// A constant-speed propeller [`Fdm::propulsion_steady_state`] settles.
#[derive(Debug, Clone)]
struct Governed {
    governor: governor::PropellerGovernor,
    blade_deg: Handle,
    rpm: Handle,
}

// SAFETY: the executive is owned exclusively by this Fdm and is only reached
// through `&self`/`&mut self`, so it is used by one thread at a time. JSBSim
// 1.3 keeps no thread affinity in an executive: its logger is thread-local and
// the shim re-targets it at every call, and the remaining process-wide state
// is initialised once before any concurrency (JSBSim issue #666: "wait for the
// completion of the creation of the first instance of FGFDMExec before going
// multithread"; the shim's std::call_once does that). Not Sync: two threads
// must never use one executive at once.
unsafe impl Send for Fdm {}

impl Drop for Fdm {
    fn drop(&mut self) {
        // SAFETY: raw came from jsb_new, is freed exactly once, here.
        unsafe { sys::jsb_free(self.raw.as_ptr()) }
    }
}

impl Fdm {
    /// Creates an executive with JSBSim's default layout under `root_dir`
    /// (`aircraft/`, `engine/`, `systems/`).
    ///
    /// # Errors
    /// [`FdmError::Open`] when JSBSim cannot create the executive; path errors.
    pub fn new(root_dir: &Path) -> Result<Self> {
        Self::with_paths(&FdmPaths::new(root_dir))
    }

    /// Creates an executive with explicit root, aircraft, engine and systems
    /// paths (relative ones are taken from the root; none may be empty).
    ///
    /// # Errors
    /// [`FdmError::Invalid`] for an empty path, [`FdmError::Open`] when JSBSim
    /// cannot create the executive, [`FdmError::Nul`] /
    /// [`FdmError::NonUtf8Path`] for unusable paths.
    pub fn with_paths(paths: &FdmPaths) -> Result<Self> {
        for (what, p) in [
            ("aircraft", &paths.aircraft),
            ("engine", &paths.engine),
            ("systems", &paths.systems),
        ] {
            if p.as_os_str().is_empty() {
                return Err(FdmError::Invalid(format!(
                    "the {what} path must not be empty (JSBSim refuses to load models without it)"
                )));
            }
        }
        let root = path_str(&paths.root)?;
        let aircraft = path_str(&paths.aircraft)?;
        let engine = path_str(&paths.engine)?;
        let systems = path_str(&paths.systems)?;
        // SAFETY: jsb_new has no preconditions; NULL only when out of memory.
        let raw = NonNull::new(unsafe { sys::jsb_new() })
            .ok_or_else(|| FdmError::Invalid("out of memory creating a JSBSim handle".into()))?;
        let fdm = Fdm {
            raw,
            token: fresh_token(),
            paths: paths.clone(),
            model: None,
            governed: Vec::new(),
            leaned: None,
        };
        // SAFETY: valid handle and NUL-terminated strings that outlive the call.
        let rc = unsafe {
            sys::jsb_open(
                fdm.raw.as_ptr(),
                root.as_ptr(),
                aircraft.as_ptr(),
                engine.as_ptr(),
                systems.as_ptr(),
            )
        };
        if rc != sys::JSB_OK as c_int {
            return Err(FdmError::Open {
                root: paths.root.clone(),
                message: fdm.last_error(),
            });
        }
        Ok(fdm)
    }

    /// The paths this executive searches.
    pub fn paths(&self) -> &FdmPaths {
        &self.paths
    }

    /// The loaded model's name, if any.
    pub fn model(&self) -> Option<&str> {
        self.model.as_deref()
    }

    fn last_error(&self) -> String {
        // SAFETY: valid handle; the string is owned by it and copied at once.
        unsafe { CStr::from_ptr(sys::jsb_last_error(self.raw.as_ptr())) }
            .to_string_lossy()
            .into_owned()
    }

    /// Turns a shim status into a `Result` (the rusqlite `check!` idea).
    fn check(&self, rc: c_int, op: &'static str) -> Result<()> {
        if rc == sys::JSB_OK as c_int {
            return Ok(());
        }
        let message = self.last_error();
        Err(match rc as u32 {
            sys::JSB_E_DIVERGED => FdmError::Diverged {
                t_s: self.sim_time_s(),
                what: message,
            },
            _ => FdmError::Native {
                op,
                code: rc,
                message,
            },
        })
    }

    fn aircraft_dir(&self) -> PathBuf {
        self.paths.root.join(&self.paths.aircraft)
    }

    /// Loads `aircraft/<name>/<name>.xml` (with its engines and systems).
    /// Output directives of the model are disabled. Handles taken before are
    /// invalidated.
    ///
    /// # Errors
    /// [`FdmError::ModelLoad`] naming the file, with JSBSim's messages.
    pub fn load_model(&mut self, name: &str) -> Result<()> {
        let c = CString::new(name)?;
        // What JSBSim would abort on (a file nested too deep for its
        // recursion), refused here with the file's name.
        if self
            .paths
            .root
            .join(&self.paths.aircraft)
            .join(name)
            .is_dir()
        {
            files::check_model_files(&self.paths, name)?;
        }
        self.token = fresh_token();
        self.model = None;
        self.governed.clear();
        self.leaned = None;
        // SAFETY: valid handle and string.
        let rc = unsafe { sys::jsb_load_model(self.raw.as_ptr(), c.as_ptr()) };
        if rc != sys::JSB_OK as c_int {
            return Err(FdmError::ModelLoad {
                model: name.to_owned(),
                file: self.aircraft_dir().join(name).join(format!("{name}.xml")),
                message: self.last_error(),
            });
        }
        self.model = Some(name.to_owned());
        self.end_atmosphere_override_search()?;
        Ok(())
    }

    /// JSBSim 1.3.3's `FGAtmosphere::Calculate` looks
    /// [`props::ATMOSPHERE_OVERRIDE`] up by name at every step for as long
    /// as the node does not exist (it keeps the node once found): a scan of
    /// the `atmosphere` node's children by `strncmp`, about 2 % of the
    /// default campaign's CPU (perf). An empty node ends the search: it has
    /// no `temperature`, `pressure` or `density` below it, so nothing is
    /// overridden, and JSBSim's lookups of those in an empty node cost
    /// nothing. A node the model defined itself is left as it is.
    fn end_atmosphere_override_search(&mut self) -> Result<()> {
        if !self.has_property(props::ATMOSPHERE_OVERRIDE) {
            self.create_host_property(props::ATMOSPHERE_OVERRIDE)?;
        }
        Ok(())
    }

    /// Loads an initial-condition (reset) file; a relative path is taken from
    /// the model's directory (`aircraft/<model>/`), as JSBSim does.
    ///
    /// # Errors
    /// [`FdmError::InitialConditions`] naming the file.
    pub fn load_ic(&mut self, file: &Path) -> Result<()> {
        let c = path_str(file)?;
        let rel = file.is_relative();
        // SAFETY: valid handle and string.
        let rc = unsafe { sys::jsb_load_ic(self.raw.as_ptr(), c.as_ptr(), c_int::from(rel)) };
        if rc != sys::JSB_OK as c_int {
            let shown = match (&self.model, rel) {
                (Some(m), true) => self.aircraft_dir().join(m).join(file),
                _ => file.to_path_buf(),
            };
            return Err(FdmError::InitialConditions {
                file: shown,
                message: self.last_error(),
            });
        }
        Ok(())
    }

    /// Initialises the state from the initial conditions (`RunIC`), without
    /// advancing time.
    ///
    /// # Errors
    /// JSBSim's failure, or [`FdmError::Diverged`] for a non-finite state.
    pub fn run_ic(&mut self) -> Result<()> {
        // SAFETY: valid handle.
        let rc = unsafe { sys::jsb_run_ic(self.raw.as_ptr()) };
        self.check(rc, "run_ic")?;
        // RunIC starts the engines at full rich: lean them again.
        if let Some((mixtures, pressure)) = &self.leaned {
            let m = mixture::leaned_mixture(self.get(pressure)?);
            for c in mixtures.clone() {
                self.set(&c, m)?;
            }
        }
        Ok(())
    }

    /// Keeps a copy of the current initial conditions for
    /// [`Fdm::restore_ic`] (a model load discards it).
    ///
    /// # Errors
    /// [`FdmError::Native`] without a loaded model.
    pub fn save_ic(&mut self) -> Result<()> {
        // SAFETY: valid handle.
        let rc = unsafe { sys::jsb_save_ic(self.raw.as_ptr()) };
        self.check(rc, "save_ic")
    }

    /// Puts back every field of the initial conditions [`Fdm::save_ic`]
    /// kept, the clock to 0, and the winds' gust and turbulence state to
    /// zero (turbulence filters included; the steady wind is left for the
    /// caller to set). Setting an initial-condition property
    /// recomputes the others from their current values (speed from the
    /// body velocities, the flight-path angle from the attitude), so the
    /// same settings made from two states differ in their last bits: from
    /// the restored ones they are the same to the bit.
    ///
    /// # Errors
    /// [`FdmError::Native`] when none was saved.
    pub fn restore_ic(&mut self) -> Result<()> {
        // SAFETY: valid handle.
        let rc = unsafe { sys::jsb_restore_ic(self.raw.as_ptr()) };
        self.check(rc, "restore_ic")
    }

    /// Sets the integration step.
    ///
    /// # Errors
    /// [`FdmError::Invalid`] unless `dt_s` is finite and positive.
    pub fn set_dt(&mut self, dt_s: f64) -> Result<()> {
        if !(dt_s.is_finite() && dt_s > 0.0) {
            return Err(FdmError::Invalid(format!(
                "integration step dt_s = {dt_s} must be finite and > 0"
            )));
        }
        // SAFETY: valid handle.
        let rc = unsafe { sys::jsb_set_dt(self.raw.as_ptr(), dt_s) };
        self.check(rc, "set_dt")
    }

    /// The integration step (s).
    pub fn dt_s(&self) -> f64 {
        let mut v = f64::NAN;
        // SAFETY: valid handle and out-pointer.
        unsafe { sys::jsb_get_dt(self.raw.as_ptr(), &mut v) };
        v
    }

    /// Simulation time (s).
    pub fn sim_time_s(&self) -> f64 {
        let mut v = f64::NAN;
        // SAFETY: valid handle and out-pointer.
        unsafe { sys::jsb_sim_time(self.raw.as_ptr(), &mut v) };
        v
    }

    /// Advances one integration step.
    ///
    /// # Errors
    /// [`FdmError::Diverged`] when the vehicle state becomes non-finite;
    /// [`FdmError::Native`] when JSBSim's `Run()` fails.
    pub fn step(&mut self) -> Result<()> {
        // SAFETY: valid handle.
        let rc = unsafe { sys::jsb_run(self.raw.as_ptr()) };
        self.check(rc, "run")
    }

    /// Advances `n` steps in one call, with [`Fdm::step`]'s checks after each.
    ///
    /// # Errors
    /// As [`Fdm::step`]; the steps before the failure stay done.
    pub fn step_n(&mut self, n: usize) -> Result<()> {
        let n = c_long::try_from(n)
            .map_err(|_| FdmError::Invalid(format!("step count {n} too large")))?;
        let mut done: c_long = 0;
        // SAFETY: valid handle and out-pointer.
        let rc = unsafe { sys::jsb_run_n(self.raw.as_ptr(), n, &mut done) };
        self.check(rc, "run_n")
    }

    /// Benchmark reference only: `n` bare `FGFDMExec::Run()` calls in C++,
    /// without any check. Use [`Fdm::step_n`] for real work.
    ///
    /// # Errors
    /// When no model is loaded.
    #[doc(hidden)]
    pub fn run_raw_loop(&mut self, n: usize) -> Result<()> {
        let n = c_long::try_from(n)
            .map_err(|_| FdmError::Invalid(format!("step count {n} too large")))?;
        // SAFETY: valid handle.
        let rc = unsafe { sys::jsb_run_raw_loop(self.raw.as_ptr(), n) };
        self.check(rc, "run_raw_loop")
    }

    /// Whether the property exists.
    pub fn has_property(&self, name: &str) -> bool {
        let Ok(c) = CString::new(name) else {
            return false;
        };
        let mut out: c_int = 0;
        // SAFETY: valid handle, string and out-pointer.
        let rc = unsafe { sys::jsb_has_property(self.raw.as_ptr(), c.as_ptr(), &mut out) };
        rc == sys::JSB_OK as c_int && out != 0
    }

    fn unit_checked(name: &str) -> Result<Unit> {
        unit_of(name).map_err(|suffix| FdmError::UnknownUnit {
            name: name.to_owned(),
            suffix,
        })
    }

    fn map_property_error(&self, rc: c_int, op: &'static str, name: &str) -> FdmError {
        match rc as u32 {
            sys::JSB_E_NO_PROPERTY => FdmError::UnknownProperty(name.to_owned()),
            sys::JSB_E_READ_ONLY => FdmError::ReadOnly(name.to_owned()),
            _ => match self.check(rc, op) {
                Err(e) => e,
                Ok(()) => FdmError::Invalid(format!("{op} {name}: unexpected status")),
            },
        }
    }

    /// Looks a property up once and returns a handle for fast access, with
    /// the SI factor of its unit suffix.
    ///
    /// # Errors
    /// [`FdmError::UnknownProperty`] when it does not exist,
    /// [`FdmError::UnknownUnit`] when its suffix cannot be converted.
    pub fn handle(&self, name: &str) -> Result<Handle> {
        let unit = Self::unit_checked(name)?;
        let c = CString::new(name)?;
        let mut node: *mut sys::jsb_node = std::ptr::null_mut();
        // SAFETY: valid handle, string and out-pointer.
        let rc = unsafe { sys::jsb_get_node(self.raw.as_ptr(), c.as_ptr(), &mut node) };
        if rc != sys::JSB_OK as c_int {
            return Err(self.map_property_error(rc, "get_node", name));
        }
        let node = NonNull::new(node).ok_or_else(|| FdmError::UnknownProperty(name.to_owned()))?;
        Ok(Handle {
            node,
            token: self.token,
            factor: unit.factor,
            unit,
            name: name.to_owned(),
        })
    }

    fn diverged(&self, what: String) -> FdmError {
        FdmError::Diverged {
            t_s: self.sim_time_s(),
            what,
        }
    }

    /// Reads a property through its handle, in SI.
    ///
    /// # Errors
    /// [`FdmError::StaleHandle`] for a handle of another executive or model;
    /// [`FdmError::Diverged`] when the value is not finite.
    #[inline]
    pub fn get(&self, h: &Handle) -> Result<f64> {
        if h.token != self.token {
            return Err(FdmError::StaleHandle(h.name.clone()));
        }
        let mut v = 0.0;
        // SAFETY: the token check guarantees the node belongs to this
        // executive's current property tree, which outlives the call.
        let rc = unsafe { sys::jsb_node_get(self.raw.as_ptr(), h.node.as_ptr(), &mut v) };
        if rc != sys::JSB_OK as c_int {
            return Err(self.map_property_error(rc, "node_get", &h.name));
        }
        if !v.is_finite() {
            return Err(self.diverged(format!("{} = {v}", h.name)));
        }
        Ok(v * h.factor)
    }

    /// Writes a property through its handle; `value` is in SI.
    ///
    /// # Errors
    /// [`FdmError::StaleHandle`], [`FdmError::ReadOnly`], or
    /// [`FdmError::Invalid`] for a non-finite value.
    #[inline]
    pub fn set(&mut self, h: &Handle, value: f64) -> Result<()> {
        self.check_write(h, value)?;
        // SAFETY: as in `get`.
        let rc = unsafe { sys::jsb_node_set(self.raw.as_ptr(), h.node.as_ptr(), value / h.factor) };
        if rc != sys::JSB_OK as c_int {
            return Err(self.map_property_error(rc, "node_set", &h.name));
        }
        Ok(())
    }

    /// The checks every write through a handle makes before it reaches the
    /// native side: the handle belongs to this executive's current property
    /// tree, and the value is finite.
    #[inline]
    fn check_write(&self, h: &Handle, value: f64) -> Result<()> {
        if h.token != self.token {
            return Err(FdmError::StaleHandle(h.name.clone()));
        }
        if !value.is_finite() {
            return Err(FdmError::Invalid(format!(
                "{} = {value}: not finite",
                h.name
            )));
        }
        Ok(())
    }

    /// Reads `N` properties through their handles in one call to the
    /// native side (a flight loop's measurement), each in SI as [`Fdm::get`].
    ///
    /// # Errors
    /// As [`Fdm::get`], for the first handle at fault.
    #[inline]
    pub fn get_many<const N: usize>(&self, hs: [&Handle; N]) -> Result<[f64; N]> {
        let mut nodes = [std::ptr::null::<sys::jsb_node>(); N];
        for (n, h) in nodes.iter_mut().zip(hs) {
            if h.token != self.token {
                return Err(FdmError::StaleHandle(h.name.clone()));
            }
            *n = h.node.as_ptr();
        }
        let mut out = [0.0; N];
        // SAFETY: the token checks guarantee every node belongs to this
        // executive's current property tree; `nodes` and `out` hold N items.
        let rc = unsafe {
            sys::jsb_nodes_get(
                self.raw.as_ptr(),
                nodes.as_ptr(),
                N as c_long,
                out.as_mut_ptr(),
            )
        };
        if rc != sys::JSB_OK as c_int {
            return Err(self.map_property_error(rc, "nodes_get", &hs[0].name));
        }
        for (v, h) in out.iter_mut().zip(hs) {
            if !v.is_finite() {
                return Err(self.diverged(format!("{} = {v}", h.name)));
            }
            *v *= h.factor;
        }
        Ok(out)
    }

    /// Writes a property through its handle and runs one step, in one call
    /// to the native side (a flight loop's step): [`Fdm::set`] then
    /// [`Fdm::step`], with their checks.
    ///
    /// # Errors
    /// As [`Fdm::set`] (nothing is run) and [`Fdm::step`].
    #[inline]
    pub fn set_and_step(&mut self, h: &Handle, value: f64) -> Result<()> {
        self.check_write(h, value)?;
        // SAFETY: as in `get`.
        let rc =
            unsafe { sys::jsb_node_set_run(self.raw.as_ptr(), h.node.as_ptr(), value / h.factor) };
        if rc == sys::JSB_E_READ_ONLY as c_int {
            return Err(self.map_property_error(rc, "node_set_run", &h.name));
        }
        self.check(rc, "node_set_run")
    }

    /// Reads a property by name, in SI (a lookup by name each call: use
    /// [`Fdm::handle`] in loops).
    ///
    /// # Errors
    /// As [`Fdm::handle`] and [`Fdm::get`].
    pub fn get_by_name(&self, name: &str) -> Result<f64> {
        let unit = Self::unit_checked(name)?;
        let c = CString::new(name)?;
        let mut v = 0.0;
        // SAFETY: valid handle, string and out-pointer.
        let rc = unsafe { sys::jsb_get_property(self.raw.as_ptr(), c.as_ptr(), &mut v) };
        if rc != sys::JSB_OK as c_int {
            return Err(self.map_property_error(rc, "get_property", name));
        }
        if !v.is_finite() {
            return Err(self.diverged(format!("{name} = {v}")));
        }
        Ok(v * unit.factor)
    }

    /// Writes a property by name; `value` is in SI.
    ///
    /// # Errors
    /// As [`Fdm::handle`] and [`Fdm::set`].
    pub fn set_by_name(&mut self, name: &str, value: f64) -> Result<()> {
        let unit = Self::unit_checked(name)?;
        if !value.is_finite() {
            return Err(FdmError::Invalid(format!("{name} = {value}: not finite")));
        }
        let c = CString::new(name)?;
        // SAFETY: valid handle and string.
        let rc =
            unsafe { sys::jsb_set_property(self.raw.as_ptr(), c.as_ptr(), value / unit.factor) };
        if rc != sys::JSB_OK as c_int {
            return Err(self.map_property_error(rc, "set_property", name));
        }
        Ok(())
    }

    /// Creates a property the model reads but nothing defines (one its
    /// host simulator, FlightGear, would provide: `/sim/...`,
    /// `/controls/...`), at 0. Zero needs no unit: it is set as JSBSim
    /// stores it.
    ///
    /// # Errors
    /// [`FdmError::UnknownProperty`] or [`FdmError::ReadOnly`] when JSBSim
    /// cannot create or write it; wrapper errors.
    pub fn create_host_property(&mut self, name: &str) -> Result<()> {
        let c = CString::new(name)?;
        // SAFETY: valid handle and string.
        let rc = unsafe { sys::jsb_create_property(self.raw.as_ptr(), c.as_ptr(), 0.0) };
        if rc != sys::JSB_OK as c_int {
            return Err(self.map_property_error(rc, "create_property", name));
        }
        Ok(())
    }

    /// Runs JSBSim's own trim (`FGFDMExec::DoTrim`) from the current initial
    /// conditions; on success the executive sits at the trim point.
    ///
    /// # Errors
    /// [`FdmError::TrimFailed`] with the remaining cost and JSBSim's messages;
    /// JSBSim then restores the controls it started from.
    pub fn trim(&mut self, mode: TrimMode) -> Result<TrimReport> {
        let mut acc = [f64::NAN; 6];
        // SAFETY: valid handle and a 6-element out buffer.
        let rc = unsafe { sys::jsb_trim(self.raw.as_ptr(), mode.code(), acc.as_mut_ptr()) };
        let residual = BodyAccelerations::from_jsbsim(&acc);
        if rc == sys::JSB_E_TRIM as c_int {
            return Err(FdmError::TrimFailed {
                mode: mode.name(),
                cost: residual.cost_for(mode),
                message: self.last_error(),
            });
        }
        self.check(rc, "trim")?;
        Ok(TrimReport {
            mode,
            cost: residual.cost_for(mode),
            residual,
        })
    }

    /// The body-axis accelerations at the current state, without advancing
    /// time: every model is evaluated once with integration suspended, as
    /// JSBSim's trim does (so actuators and filters are re-initialised to
    /// their inputs: meant for trim and linearisation set-up, not mid-flight).
    ///
    /// # Errors
    /// [`FdmError::Diverged`] when an acceleration is not finite.
    pub fn accelerations(&mut self) -> Result<BodyAccelerations> {
        let mut acc = [f64::NAN; 6];
        // SAFETY: valid handle and a 6-element out buffer.
        let rc = unsafe { sys::jsb_evaluate(self.raw.as_ptr(), acc.as_mut_ptr()) };
        self.check(rc, "evaluate")?;
        let a = BodyAccelerations::from_jsbsim(&acc);
        if !a.all_finite() {
            return Err(self.diverged(format!("body accelerations {acc:?}")));
        }
        Ok(a)
    }

    /// Brings every engine to its steady state at the current throttle
    /// command and flight condition, without advancing time: one zero-time
    /// evaluation (the FCS turns commands into positions), then JSBSim's
    /// `FGPropulsion::GetSteadyState` (which its trim and linearisation use).
    /// Call it before [`Fdm::accelerations`] when the throttle changed: the
    /// zero-time evaluation there holds the propulsion model.
    ///
    /// # Errors
    /// [`FdmError::Diverged`] when a thrust is not finite afterwards.
    ///
    /// With governed propellers ([`Fdm::govern_propellers`]) their blade
    /// angles are then solved to the governed rpm ([`governor::settle`]),
    /// one steady state per trial.
    pub fn propulsion_steady_state(&mut self) -> Result<()> {
        self.raw_steady_state()?;
        if self.governed.is_empty() {
            return Ok(());
        }
        let governed = std::mem::take(&mut self.governed);
        let governors: Vec<_> = governed.iter().map(|g| g.governor).collect();
        let settled = governor::settle(&governors, &mut |b| {
            for (g, &blade) in governed.iter().zip(b) {
                self.set(&g.blade_deg, blade)?;
            }
            self.raw_steady_state()?;
            governed
                .iter()
                // Handles read SI (rad/s); the governor speaks rpm.
                .map(|g| Ok(self.get(&g.rpm)? * 60.0 / (2.0 * std::f64::consts::PI)))
                .collect()
        });
        self.governed = governed;
        settled.map(|_| ())
    }

    fn raw_steady_state(&mut self) -> Result<()> {
        // SAFETY: valid handle.
        let rc = unsafe { sys::jsb_propulsion_steady_state(self.raw.as_ptr()) };
        self.check(rc, "propulsion_steady_state")
    }

    /// The engines' propeller states (rpm and blade angle, per engine), as
    /// [`Fdm::reset_engines`] puts them back.
    ///
    /// # Errors
    /// [`FdmError::Native`] without a loaded model.
    pub fn propeller_states(&mut self) -> Result<PropellerStates> {
        let mut n = 0usize;
        // SAFETY: valid handle; no buffers with cap 0.
        let rc = unsafe {
            sys::jsb_propeller_states(
                self.raw.as_ptr(),
                std::ptr::null_mut(),
                std::ptr::null_mut(),
                0,
                &mut n,
            )
        };
        self.check(rc, "propeller_states")?;
        let mut rpm = vec![f64::NAN; n];
        let mut pitch_deg = vec![f64::NAN; n];
        // SAFETY: valid handle; both buffers hold `n` doubles.
        let rc = unsafe {
            sys::jsb_propeller_states(
                self.raw.as_ptr(),
                rpm.as_mut_ptr(),
                pitch_deg.as_mut_ptr(),
                n,
                &mut n,
            )
        };
        self.check(rc, "propeller_states")?;
        Ok(PropellerStates { rpm, pitch_deg })
    }

    /// Puts the propellers at `propellers`' rpm and blade angle, the
    /// engines' own state (spools, manifold) left as it is.
    ///
    /// # Errors
    /// [`FdmError::Native`] when `propellers` was read from a model with
    /// another number of engines.
    pub fn set_propellers(&mut self, propellers: &PropellerStates) -> Result<()> {
        // SAFETY: valid handle; both buffers hold `len` doubles.
        let rc = unsafe {
            sys::jsb_set_propellers(
                self.raw.as_ptr(),
                propellers.rpm.as_ptr(),
                propellers.pitch_deg.as_ptr(),
                propellers.rpm.len(),
            )
        };
        self.check(rc, "set_propellers")
    }

    /// Resets every engine to the state JSBSim starts it in, whatever it
    /// flew before (`FGEngine::ResetToIC` and `InitRunning` after one pass
    /// that shows the engines the current throttles; each engine's running
    /// flag kept), with its propeller at `propellers`' rpm and blade angle.
    /// A turbine's spools, a piston's manifold and temperatures, a
    /// propeller's speed and pitch then no longer carry the flights before
    /// into the next [`Fdm::propulsion_steady_state`], which should follow.
    ///
    /// # Errors
    /// [`FdmError::Native`] when `propellers` was read from a model with
    /// another number of engines.
    pub fn reset_engines(&mut self, propellers: &PropellerStates) -> Result<()> {
        // SAFETY: valid handle; both buffers hold `len` doubles.
        let rc = unsafe {
            sys::jsb_reset_engines(
                self.raw.as_ptr(),
                propellers.rpm.as_ptr(),
                propellers.pitch_deg.as_ptr(),
                propellers.rpm.len(),
            )
        };
        self.check(rc, "reset_engines")
    }

    /// Holds the constant-speed propellers `governors` at their governed
    /// blade angle ([`governor`]'s module docs): each is put in JSBSim's
    /// manual pitch mode, and every [`Fdm::propulsion_steady_state`] from
    /// now on solves its blade angle. Replaces any earlier list; a model
    /// load clears it.
    ///
    /// # Errors
    /// [`FdmError::UnknownProperty`] for an engine without the propeller's
    /// properties.
    pub fn govern_propellers(&mut self, governors: &[governor::PropellerGovernor]) -> Result<()> {
        let mut governed = Vec::with_capacity(governors.len());
        for g in governors {
            let base = format!("propulsion/engine[{}]", g.engine);
            self.set_by_name(&format!("{base}/constant-speed-mode"), 0.0)?;
            governed.push(Governed {
                governor: *g,
                blade_deg: self.handle(&format!("{base}/blade-angle"))?,
                rpm: self.handle(&format!("{base}/propeller-rpm"))?,
            });
        }
        self.governed = governed;
        Ok(())
    }

    /// Leans the piston engines after every [`Fdm::run_ic`] from now on
    /// ([`mixture`]): each engine with JSBSim's piston property
    /// `boost-speed` whose mixture position follows its command (tried:
    /// the command set to a probe value, the models evaluated once at the
    /// present state, the command set back to full rich; a model whose own
    /// system writes the position keeps its mixture control). Then runs
    /// `RunIC` once, so the present state is leaned. Returns how many
    /// engines are leaned.
    ///
    /// # Errors
    /// [`FdmError::Native`] without a loaded model; as
    /// [`Fdm::propulsion_steady_state`] and [`Fdm::run_ic`].
    pub fn lean_piston_engines(&mut self) -> Result<usize> {
        const PROBE: f64 = 0.375;
        let mut pairs = Vec::new();
        for i in 0..64 {
            let (c, p) = (
                format!("fcs/mixture-cmd-norm[{i}]"),
                format!("fcs/mixture-pos-norm[{i}]"),
            );
            if !(self.has_property(&c) && self.has_property(&p)) {
                break;
            }
            if self.has_property(&format!("propulsion/engine[{i}]/boost-speed")) {
                pairs.push((self.handle(&c)?, self.handle(&p)?));
            }
        }
        self.leaned = None;
        if pairs.is_empty() {
            return Ok(0);
        }
        for (c, _) in &pairs {
            self.set(c, PROBE)?;
        }
        self.propulsion_steady_state()?;
        let mut lean = Vec::new();
        for (c, p) in pairs {
            if self.get(&p)? == PROBE {
                lean.push(c.clone());
            }
            self.set(&c, 1.0)?;
        }
        let n = lean.len();
        if n > 0 {
            self.leaned = Some((lean, self.handle("atmosphere/P-psf")?));
        }
        self.run_ic()?;
        Ok(n)
    }

    /// Linearises the model at the current state with JSBSim's
    /// `FGLinearization`, converted to SI (see [`Linearization`]).
    ///
    /// # Errors
    /// [`FdmError::Native`] when JSBSim cannot linearise (e.g. no engine);
    /// [`FdmError::LinearizationUnit`]; [`FdmError::Diverged`] for
    /// non-finite entries.
    pub fn linearize(&mut self) -> Result<Linearization> {
        let (mut nx, mut nu, mut ny) = (0usize, 0usize, 0usize);
        // SAFETY: valid handle and out-pointers.
        let rc = unsafe { sys::jsb_linearize(self.raw.as_ptr(), &mut nx, &mut nu, &mut ny) };
        self.check(rc, "linearize")?;
        let array = |which: u32, len: usize| -> Result<Vec<f64>> {
            let mut v = vec![0.0; len];
            // SAFETY: valid handle; the buffer holds exactly `len` doubles.
            let rc = unsafe {
                sys::jsb_lin_array(self.raw.as_ptr(), which as c_int, v.as_mut_ptr(), len)
            };
            self.check(rc, "lin_array")?;
            Ok(v)
        };
        let labels = |which: u32, n: usize| -> Result<Vec<String>> {
            (0..n)
                .map(|i| {
                    let mut p: *const c_char = std::ptr::null();
                    // SAFETY: valid handle and out-pointer; the label is owned
                    // by the handle and copied before the next call.
                    let rc =
                        unsafe { sys::jsb_lin_label(self.raw.as_ptr(), which as c_int, i, &mut p) };
                    self.check(rc, "lin_label")?;
                    // SAFETY: the shim returned a valid NUL-terminated string.
                    Ok(unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
                })
                .collect()
        };
        let raw = linearization::RawLinearization {
            nx,
            nu,
            ny,
            a: array(sys::JSB_LIN_A, nx * nx)?,
            b: array(sys::JSB_LIN_B, nx * nu)?,
            c: array(sys::JSB_LIN_C, ny * nx)?,
            d: array(sys::JSB_LIN_D, ny * nu)?,
            x0: array(sys::JSB_LIN_X0, nx)?,
            u0: array(sys::JSB_LIN_U0, nu)?,
            y0: array(sys::JSB_LIN_Y0, ny)?,
            x_names: labels(sys::JSB_LIN_STATE_NAME, nx)?,
            x_units: labels(sys::JSB_LIN_STATE_UNIT, nx)?,
            u_names: labels(sys::JSB_LIN_INPUT_NAME, nu)?,
            u_units: labels(sys::JSB_LIN_INPUT_UNIT, nu)?,
            y_names: labels(sys::JSB_LIN_OUTPUT_NAME, ny)?,
            y_units: labels(sys::JSB_LIN_OUTPUT_UNIT, ny)?,
        };
        let lin = raw.into_si()?;
        if !lin.all_finite() {
            return Err(self.diverged("linearisation has non-finite entries".into()));
        }
        Ok(lin)
    }

    /// Takes JSBSim's log records captured since the last call (the newest
    /// 512 are kept per executive).
    pub fn drain_log(&mut self) -> Vec<LogRecord> {
        let h = self.raw.as_ptr();
        // SAFETY: valid handle.
        let n = unsafe { sys::jsb_log_count(h) };
        let mut out = Vec::with_capacity(n);
        for i in 0..n {
            let mut level: c_int = 0;
            let mut text: *const c_char = std::ptr::null();
            // SAFETY: valid handle, index < count, out-pointers.
            if unsafe { sys::jsb_log_record(h, i, &mut level, &mut text) } != sys::JSB_OK as c_int {
                continue;
            }
            let level = match level {
                0 => LogLevel::Bulk,
                1 => LogLevel::Debug,
                2 => LogLevel::Info,
                3 => LogLevel::Warn,
                4 => LogLevel::Error,
                5 => LogLevel::Fatal,
                _ => LogLevel::Stdout,
            };
            // SAFETY: the shim returned a valid NUL-terminated string.
            let text = unsafe { CStr::from_ptr(text) }
                .to_string_lossy()
                .into_owned();
            out.push(LogRecord { level, text });
        }
        // SAFETY: valid handle.
        unsafe { sys::jsb_log_clear(h) };
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn assert_send<T: Send>() {}

    #[test]
    fn fdm_is_send_handle_is_send_sync() {
        assert_send::<Fdm>();
        assert_send::<Handle>();
        fn assert_sync<T: Sync>() {}
        assert_sync::<Handle>();
    }

    #[test]
    fn cost_is_sum_of_squares() {
        let a = BodyAccelerations::from_jsbsim(&[1.0, 0.0, 0.0, 0.0, 2.0, 0.0]);
        // 1 ft/s^2 = 0.3048 m/s^2 exactly.
        approx::assert_relative_eq!(a.cost(), 0.3048 * 0.3048 + 4.0, max_relative = 1e-15);
    }
}
