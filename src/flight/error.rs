//! Errors of the `flight` module.

/// Errors of the `flight` module. A flight that leaves the envelope is *not*
/// an error: it is a completed call whose [`super::Trace`] holds the
/// [`super::FlightFailure`].
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum FlightError {
    /// Invalid input, with what was wrong.
    #[error("{0}")]
    Invalid(String),
    /// The autopilot rate is not an integer multiple of the plant step.
    #[error("autopilot period {ts_s} s is not an integer multiple of the plant step {dt_s} s")]
    Rates {
        /// Autopilot period, s.
        ts_s: f64,
        /// Plant step, s.
        dt_s: f64,
    },
    /// From the linear toolbox (discretising the plant or the command path).
    /// Transparent, as are the other wrapped module errors: their messages
    /// already name the field or property, and a prefix plus `#[source]`
    /// printed the inner message twice in an error chain.
    #[error(transparent)]
    Lti(#[from] crate::lti::LtiError),
    /// From the autopilot.
    #[error(transparent)]
    Autopilot(#[from] crate::autopilot::AutopilotError),
    /// From JSBSim.
    #[error(transparent)]
    Fdm(#[from] crate::fdm::FdmError),
    /// From the aircraft model.
    #[error(transparent)]
    Aircraft(#[from] crate::aircraft::AircraftError),
    /// From the design.
    #[error(transparent)]
    Design(#[from] crate::design::DesignError),
    /// From a report writer.
    #[error(transparent)]
    Report(#[from] crate::report::ReportError),
    /// From the vehicle (a scheme it does not get, its design).
    #[error(transparent)]
    Vehicle(#[from] crate::vehicle::VehicleError),
}
