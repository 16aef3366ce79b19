//! The metrics of a flight: Table 2's, computed by the design module's own
//! [`table2_metrics`] (the same function as the linear Table 2), plus what
//! only a flight has (saturation time, airspeed, alpha, failure).

use crate::design::tables::{table2_metrics, Table2Metrics, Table2Window, TABLE2_BAND};

use super::{Scenario, Trace};

/// The Table 2 window of a scenario: the step amplitude as the reference,
/// tracking up to the first onset of a non-zero disturbance (or the whole
/// flight, its last sample included, when there is none), the disturbance
/// onsets, the 2 % band. `None` for a scenario without a reference step
/// (doublet, turbulence).
pub fn table2_window(scenario: &Scenario) -> Option<Table2Window> {
    let reference_rad = scenario.reference.step_amplitude_rad()?;
    let mut onsets: Vec<f64> = [scenario.eta, scenario.rho]
        .iter()
        .flatten()
        .filter(|d| d.amplitude != 0.0)
        .map(|d| d.t_s)
        .collect();
    onsets.sort_by(f64::total_cmp);
    Some(Table2Window {
        reference_rad,
        tracking_end_s: onsets.first().copied().unwrap_or(f64::INFINITY),
        disturbance_onsets_s: onsets,
        band: TABLE2_BAND,
    })
}

/// Metrics of one flight.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct FlightMetrics {
    /// Table 2's metrics of the pitch-angle output `theta_out` (`None` for a
    /// scenario without a reference step, or a flight too short to measure).
    /// On a failed flight they are those of the partial trace and
    /// `rejects_disturbances` is false.
    pub table2: Option<Table2Metrics>,
    /// How the scenario's eta and rho acted (sensor or input reading).
    pub disturbance: super::DisturbanceReading,
    /// Time the limiter was active (the surface at its limit), s.
    pub saturation_time_s: f64,
    /// Largest surface overrun the aircraft clipped unseen
    /// ([`Trace::surface_overrun_norm`]; 0: none).
    pub surface_overrun_norm: f64,
    /// Largest |elevon command| about trim, normalised.
    pub max_abs_command_norm: f64,
    /// Smallest airspeed, m/s (`NaN` on the linear plant).
    pub min_airspeed_m_s: f64,
    /// Largest angle of attack, rad (`NaN` on the linear plant).
    pub max_alpha_rad: f64,
    /// Whether the flight ran to its end.
    pub completed: bool,
    /// Failure reason, if any.
    pub failure: Option<String>,
    /// Failure time, s (`NaN` if none).
    pub failure_t_s: f64,
}

/// The metrics of `trace` flown in `scenario`: the one definition of a
/// flight's metrics (`fly`, `compare` and every campaign run).
///
/// Table 2's metrics are those of the design module's [`table2_metrics`]
/// on `theta_out` over [`table2_window`]; `None` for a scenario without a
/// reference step, or a flight too short to measure (fewer than two
/// samples before the window's end: a failure at the start).
pub fn flight_metrics(trace: &Trace, scenario: &Scenario) -> FlightMetrics {
    let table2 = table2_window(scenario).and_then(|w| {
        let mut m = table2_metrics(&trace.t_s, &trace.theta_out_rad, &w).ok()?;
        // A flight that failed did not reject anything.
        if trace.failure.is_some() {
            m.rejects_disturbances = false;
        }
        Some(m)
    });
    FlightMetrics {
        table2,
        disturbance: trace.disturbance,
        saturation_time_s: trace.saturation_time_s(),
        surface_overrun_norm: trace.surface_overrun_norm,
        max_abs_command_norm: trace.max_abs_command_norm(),
        min_airspeed_m_s: trace.min_airspeed_m_s(),
        max_alpha_rad: trace.max_alpha_rad(),
        completed: trace.completed(),
        failure: trace.failure.as_ref().map(|f| f.reason.to_string()),
        failure_t_s: trace.failure.as_ref().map_or(f64::NAN, |f| f.t_s),
    }
}
