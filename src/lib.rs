//! # imcpitch
//!
//! Internal Model Control (IMC) of the pitch axis of a small flying-wing UAV
//! whose identified pitch-rate model has a right-half-plane zero and a 63 ms
//! delay, and its validation on a nonlinear JSBSim aircraft.
//!
//! The pipeline, end to end:
//!
//! 1. [`lti`]: the linear toolbox (polynomials, transfer functions with exact
//!    dead time, Pade, frequency responses, margins, time responses, c2d).
//! 2. [`design`]: the paper's modelling-for-control variants and the IMC-s,
//!    IMC-i, LS-i and PFCD schemes, computed from the identified model.
//! 3. [`autopilot`]: the same schemes as discrete-time runtimes.
//! 4. [`fdm`] and [`aircraft`]: the real JSBSim engine behind a safe wrapper,
//!    and the flying wing matched to the identified pitch dynamics.
//! 5. [`flight`]: one closed-loop flight on the linear or the JSBSim plant.
//! 6. [`campaign`]: Monte Carlo robustness campaigns on rayon.
//! 7. [`report`]: CSV, JSON, Markdown and SVG writers (they never compute).
//!
//! 8. [`identify`]: the pitch-rate model identified from a flight log
//!    (continuous-time output error with a fractional delay), written as a
//!    vehicle file.
//!
//! The input of it all is a [`vehicle`]: an identified pitch-rate model and
//! where it was identified (the paper's is `vehicles/zolotas2023.toml`,
//! embedded); the tuning and the matched aircraft follow from it by rules.
//!
//! The user's choices (a scheme, a plant, a scenario, a throttle law) are
//! enums of the layer that owns them, each spelt one way, its kebab-case id
//! ([`names`]).
//!
//! Units: SI and radians everywhere in the public API. JSBSim's feet and slugs
//! are converted inside [`fdm`] and nowhere else.
//!
//! ## References
//!
//! - \[Paper\] A. Zolotas, "Simple Internal Model-Based Robust Control Design
//!   for a Non-Minimum Phase Unmanned Aerial Vehicle", *Machines* 11(4), 498,
//!   2023. doi:10.3390/machines11040498.
//! - M. Morari and E. Zafiriou, *Robust Process Control*, Prentice Hall, 1989.
//! - S. Skogestad, "Simple analytic rules for model reduction and PID
//!   controller tuning", *J. Process Control* 13, 291-309, 2003 (SIMC).
//! - S. Skogestad and I. Postlethwaite, *Multivariable Feedback Control*,
//!   2nd ed., Wiley, 2005.
//! - G. H. Golub and C. F. Van Loan, *Matrix Computations*, 4th ed., 2013.
//! - J. S. Berndt et al., JSBSim, an open-source flight dynamics model.

pub mod aircraft;
pub mod autopilot;
pub mod campaign;
pub mod design;
pub mod error;
pub mod experiment;
pub mod fdm;
pub mod flight;
pub mod identify;
pub mod lti;
pub mod memo;
pub mod names;
pub mod profile;
pub mod report;
pub mod vehicle;

pub use error::Error;

/// The commit this program was built from (`git rev-parse --short=12
/// HEAD`, `-modified` when tracked files differed from it), or `unknown`
/// (built outside a git checkout); see `build.rs`.
pub const GIT_REVISION: &str = env!("IMCPITCH_GIT_REV");

/// SHA-256 (hex) of the sources this program was built from (its crates'
/// sources, manifests and lock file, and the aircraft, vehicle and campaign
/// files it embeds; see `build.rs`): equal for equal sources, git or not.
pub const SOURCE_SHA256: &str = env!("IMCPITCH_SOURCE_SHA256");

/// The program's version as `--version` prints it and a campaign's
/// provenance records it: the package version, the git revision and the
/// first 16 hex digits of [`SOURCE_SHA256`] (`0.1.0 (git 1a2b3c4d5e6f,
/// source 0123456789abcdef)`), so that a rebuilt binary never resumes into
/// a folder of another build unnoticed.
pub fn program_version() -> &'static str {
    static V: std::sync::OnceLock<String> = std::sync::OnceLock::new();
    V.get_or_init(|| {
        format!(
            "{} (git {GIT_REVISION}, source {})",
            env!("CARGO_PKG_VERSION"),
            &SOURCE_SHA256[..16]
        )
    })
}
