//! One closed-loop flight of the autopilot on a plant: the linear `Q_d`
//! model or the JSBSim aircraft, behind one [`Plant`] interface and one
//! [`fly`] loop.
//!
//! # Signal flow (one autopilot tick of period `T`, `T/dt` plant steps)
//!
//! ```text
//!  r(t) ──► Autopilot ──u_c──► loop break ──u_p──► command path ──► airframe ──► q, theta
//!            ▲   (law, limits)  k u_c(t-tau_x)+d(t)  (delay, lag)                    │
//!            └── sensors ◄── + eta (q), + int eta + rho (theta) ◄───────────────────┘
//! ```
//!
//! - **Disturbances** ([Paper, sec. 6]), read as the scenario's
//!   [`DisturbanceReading`] says. `sensor` (the default): output
//!   disturbances, read exactly as the design module's linear simulation
//!   reads them (`design::tables`): `q_out = q + eta` and
//!   `theta_out = theta + int eta dt + rho` (eta is a pitch-rate disturbance
//!   the attitude integrates, rho a pitch-angle one); the same on both
//!   plants; on JSBSim a sensor fault the airframe does not feel. `input`:
//!   their input equivalents at the plant input ([`InputDisturbance`], a
//!   step of `eta / Q_d(0)` and a pulse of area `rho / Q_d(0)`), moments the
//!   airframe feels; `q_out = q`, `theta_out = theta`. The loop regulates,
//!   and Table 2 measures, `theta_out`.
//! - **Command path**: the identified transport delay (default 0.0632 s,
//!   configurable) and, under the physical plant hypothesis, the aircraft's
//!   all-pass-type lag; on the linear plant the delay is part of `Q_d` and
//!   discretised exactly (integer plus fractional sample shift); on the
//!   JSBSim plant it is a [`DelayLine`] at the JSBSim step.
//! - **Loop break** ([`LoopBreak`]): gain, extra delay and additive injection
//!   at the plant input, for margin measurements; both sides are recorded.
//! - **Envelope** ([`EnvelopeLimits`]): a departure ends the flight as failed
//!   (reason and time in [`Trace::failure`]); it is never a panic or a hang.
//!
//! Measurements are relative to trim (pitch angle) and the command is the
//! perturbation about the trim elevon, so the same autopilot flies both
//! plants; the autopilot's saturation is applied to the absolute command.
//!
//! # One flight, one assembly ([`FlightSetup`] -> [`run_flight`] -> [`FlightResult`])
//! `fly`, `compare` and every campaign run put a flight together the same
//! way: the vehicle's design, plant, autopilot and scenario, flown by
//! [`fly_with`] and measured by [`flight_metrics`] (see [`setup`]).
//!
//! # Plants ([`PlantKind`], [`build_plant`])
//! - `linear`: [`LinearPlant::new`] on the vehicle's model (the paper's:
//!   `Q_d`, eq. (1));
//! - `identified`, `physical`: [`JsbsimPlant`], the vehicle's matched
//!   aircraft ([`AircraftSource`]) under a plant hypothesis (throttle at
//!   trim or [`ThrottleMode::AirspeedHold`]);
//! - `linearised-identified`, `linearised-physical`:
//!   [`LinearPlant::from_jsbsim`], JSBSim's own linearisation at the same
//!   trim (short period and phugoid). Nonlinear minus linearised is the
//!   nonlinearity; linearised minus `Q_d` is what the identified model leaves
//!   out (mostly the phugoid: the JSBSim `q/elevon` has a zero near the
//!   origin, `Q_d` a DC gain of 1.62).
//!
//! # Timing
//! At tick `k` the plant is measured at `t_k = k T` and the command computed
//! from that measurement is held over `[t_k, t_k + T)` (no computation
//! latency; model one with [`crate::autopilot::SensorConfig::delay_samples`]).
//! The trace is sampled at the autopilot rate.
//!
//! ## References
//! - \[Paper\] A. Zolotas, *Machines* 11(4), 498, 2023, secs. 3 and 6.
//! - Simulink Control Design, `frestimate` (sinestream injection at a loop
//!   break) for the loop-break convention.

mod delay;
mod error;
mod fly;
mod jsbsim;
mod linear;
mod loop_break;
mod metrics;
mod plant;
mod plot;
mod reference;
mod sampled;
mod scenario;
pub mod setup;
mod trace;
pub mod trim_cache;

pub use delay::{DelayLine, MAX_DELAY_STEPS};
pub use error::FlightError;
pub use fly::{fly, fly_with, FlightOptions};
pub use jsbsim::{
    AircraftSource, JsbsimConfig, JsbsimPlant, ThrottleLaw, ThrottleMode, JSBSIM_RATE_RANGE_HZ,
};
pub use linear::LinearPlant;
pub use loop_break::{Injection, LoopBreak, LoopBreakRuntime, Sine};
pub use metrics::{flight_metrics, table2_window, FlightMetrics};
pub use plant::{EnvelopeLimits, FailureReason, FlightFailure, Measurement, Plant, PlantTrim};
pub use plot::{overlay_plot, trace_plot};
pub use reference::{fly_reference, reference_autopilot, ReferenceOptions, REFERENCE_DT_S};
pub use sampled::sampled_loop;
pub use scenario::{
    Atmosphere, DisturbanceReading, Gust, InputDisturbance, Reference, Scenario, ScenarioKind,
    StepDisturbance, Turbulence, TurbulenceModel, MAX_SCENARIO_DURATION_S, RHO_PULSE_S,
};
pub use setup::{
    aircraft_source, build_plant, existing_source, run_flight, BuiltPlant, FlightResult,
    FlightSetup, PlantKind, SetupOptions,
};
pub use trace::Trace;
