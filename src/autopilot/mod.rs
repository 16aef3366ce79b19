//! The discrete-time autopilot: the design module's control law with its
//! blocks discretised by the LTI toolbox, plus the elevon command limits and
//! the sensor models.
//!
//! The same [`Autopilot`] flies the linear plant and the JSBSim aircraft
//! ([`crate::flight`]), so every difference between their metrics comes from
//! the plant, not from a re-implementation of the controller.
//!
//! # Rate
//!
//! Default autopilot rate: **200 Hz** (`T = 5 ms`), independent of the plant
//! step (an integer ratio is required; the default plant step is 1 ms).
//! Justification against the paper's band of interest, 2-40 rad/s
//! ([Paper, sec. 3]), and the 63.2 ms delay of eq. (1):
//! - a zero-order hold behaves like a delay of `T/2`: at 40 rad/s it costs
//!   `40 * 0.0025 rad = 5.7 deg` at 200 Hz (11.5 deg at 100 Hz), against the
//!   `40 * 0.0632 rad = 145 deg` of the identified delay, so sampling adds
//!   under 4 % to the loop's delay phase over the whole band; at the loops'
//!   crossovers (a few rad/s) it is below 1 deg;
//! - a one-sample computation latency (model it with
//!   [`SensorConfig::delay_samples`] = 1) would cost another 11.5 deg at
//!   40 rad/s at 200 Hz, 23 deg at 100 Hz;
//! - Tustin's frequency warping, `w_d = (2/T) atan(w T / 2)`, is 0.3 % at
//!   40 rad/s; the fastest controller pole (PFCD's `1/(0.01 s + 1)`, 100 rad/s)
//!   is at `w T = 0.5`, still well inside Tustin's accurate range;
//! - the delay is 12.6 samples, so the internal models' delays are resolved
//!   to a fraction of a sample by the toolbox's discretisation.
//!
//! # Anti-windup
//!
//! The command is saturated at `+-1` (absolute, i.e. about the trim
//! deflection) and optionally rate limited ([`Actuator`]). The law is the
//! design module's [`crate::design::SchemeLaw`], and every block is fed the
//! *applied* (limited) command:
//! - **IMC form** for the inner rate loop of IMC-i and LS-i (the default,
//!   [`InnerLoopForm::Auto`]): `Q` plus the internal model `G~` driven by the
//!   applied command (Figure 9). While saturated the model output follows
//!   what the plant really receives, so `q - G~ u_applied` stays the true
//!   disturbance estimate and nothing winds up: the classical IMC
//!   anti-windup (Morari & Zafiriou 1989; Zheng, Kothare and Morari 1994).
//!   The internal model is discretised as the ZOH equivalent (it models the
//!   plant behind the hold), `Q` and the other blocks by Tustin.
//! - **Conditional integration** for the integrating blocks that are not in
//!   IMC form (IMC-s's PI, the outer controllers, PFCD's `K_fcq`, and `K_f`
//!   with [`InnerLoopForm::Classic`]): a block whose error would push the
//!   command further into the limit is not advanced for that sample
//!   (Astrom & Hagglund 2006, sec. 3.5). The integrating outer plant
//!   (`theta = int q`) rules out the IMC form there.
//! - The pre-filters and feedforwards are open loop and cannot wind up.
//!
//! [`InnerLoopForm::NoAntiWindup`] switches all of it off, to show windup.
//!
//! # Hot path
//!
//! [`Autopilot::step`] allocates nothing, looks nothing up by name and
//! formats nothing; all buffers are sized in [`Autopilot::new`].
//!
//! ## References
//! - \[Paper\] A. Zolotas, *Machines* 11(4), 498, 2023, secs. 4-6.
//! - M. Morari and E. Zafiriou, *Robust Process Control*, 1989.
//! - A. Zheng, M. V. Kothare, M. Morari, "Anti-windup design for internal
//!   model control", *Int. J. Control* 60(5), 1015-1024, 1994.
//! - K. J. Astrom and B. Wittenmark, *Computer-Controlled Systems*, 3rd ed.,
//!   1997 (hold and sampling delay, Tustin's approximation).

mod actuator;
mod error;
mod runtime;
mod sensor;

pub use actuator::{Actuator, ActuatorConfig};
pub use error::AutopilotError;
pub use runtime::{
    Autopilot, AutopilotConfig, AutopilotOutput, Discretisation, InnerLoopForm, DEFAULT_RATE_HZ,
};
pub use sensor::{SensorConfig, Sensors, MAX_SENSOR_DELAY_SAMPLES};
