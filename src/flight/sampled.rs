//! The flown loop on a linear plant as an exact sampled-data system
//! ([`crate::lti::SampledLoop`]): the autopilot exactly as discretised, the
//! plant held over each plant step, the command delay line and the loop
//! break. The ground truth of the margins measured in flight
//! (`crate::campaign` tests the probes against it) and the sampled-data
//! linear prediction of a run's margins (`ls_*`).

use super::FlightError;
use crate::autopilot::Autopilot;
use crate::lti::{FractionalDelay, SampledLoop, TransferFunction};

/// The sampled-data loop of `autopilot` around the pitch-rate plant `q_tf`
/// (its rational part; elevon command to `q`, strictly proper) behind the
/// command delay `delay_s` and the command-path block `block` (the
/// JSBSim plant's discrete lag, [`crate::lti::SampledLoop::with_command_block`];
/// `None`: none) at the plant step `dt_s`. `delay` says how the
/// plant's delay line treats a fractional step:
/// [`FractionalDelay::ExactZoh`] for [`super::LinearPlant`],
/// [`FractionalDelay::StepAverage`] for [`super::JsbsimPlant`].
///
/// # Errors
/// [`FlightError::Autopilot`] if the law has no finite state space;
/// [`FlightError::Lti`] for a plant with feedthrough, a bad delay, or an
/// autopilot period that is not a whole number of plant steps.
pub fn sampled_loop(
    autopilot: &mut Autopilot,
    q_tf: &TransferFunction,
    block: Option<&TransferFunction>,
    delay_s: f64,
    delay: FractionalDelay,
    dt_s: f64,
) -> Result<SampledLoop, FlightError> {
    let law = autopilot.linear_law()?;
    Ok(SampledLoop::with_command_block(
        &law,
        &q_tf.rational_part(),
        block,
        delay_s,
        delay,
        dt_s,
    )?)
}
