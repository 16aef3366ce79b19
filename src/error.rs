//! The crate's top-level error: one variant per module error.

use crate::{aircraft, autopilot, campaign, design, fdm, flight, identify, lti, report, vehicle};

/// Any error of the library, carrying the module error it came from.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// From the linear toolbox.
    #[error(transparent)]
    Lti(#[from] lti::LtiError),
    /// From the control design.
    #[error(transparent)]
    Design(#[from] design::DesignError),
    /// From the autopilot runtime.
    #[error(transparent)]
    Autopilot(#[from] autopilot::AutopilotError),
    /// From the JSBSim wrapper.
    #[error(transparent)]
    Fdm(#[from] fdm::FdmError),
    /// From the aircraft model and its match.
    #[error(transparent)]
    Aircraft(#[from] aircraft::AircraftError),
    /// From a flight.
    #[error(transparent)]
    Flight(#[from] flight::FlightError),
    /// From a campaign.
    #[error(transparent)]
    Campaign(#[from] campaign::CampaignError),
    /// From a report writer.
    #[error(transparent)]
    Report(#[from] report::ReportError),
    /// From a vehicle file or what follows from it.
    #[error(transparent)]
    Vehicle(#[from] vehicle::VehicleError),
    /// From an identification from logged data.
    #[error(transparent)]
    Identify(#[from] identify::IdentifyError),
}

#[cfg(test)]
mod tests {
    use super::*;

    fn assert_send_sync<T: Send + Sync + 'static>() {}

    #[test]
    fn error_is_send_sync() {
        assert_send_sync::<Error>();
    }
}
