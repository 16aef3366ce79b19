//! The design's reference flight: a scheme on its own linear model, the
//! continuous-time design to within the input hold, flown by the one flight
//! loop ([`fly_with`]) that every other flight uses.
//!
//! This is what Table 2 and the time responses of Figs 7, 11, 15 and 16 are
//! computed from ([`crate::experiment::table2`]), and the reference the
//! autopilot's sampled, Tustin-discretised flights are compared with.
//!
//! # The loop
//! - the plant: `Q_d` with its exact delay ([`LinearPlant::new`]),
//!   discretised exactly for a zero-order-hold input (fractional delay
//!   exact), `theta` the exact integral of `Q_d` (block `Q_d / s`), with no
//!   bound on the command ([`LinearPlant::unbounded`]);
//! - the controller: every block by its zero-order-hold equivalent at the
//!   plant step ([`Discretisation::Zoh`]: each block is then exact for its
//!   held input), the classical inner loop `K_f` of eq. (13) by default, the
//!   PFCD compensator's algebraic loop eliminated analytically
//!   ([`crate::design::structure::eliminate_parallel_compensator`]);
//!   optionally an elevon limit with the law's conditional integration;
//! - the disturbances as the scenario reads them (the paper's: `eta` on the
//!   measured rate and, integrated, on the attitude; `rho` on the measured
//!   attitude), no envelope checks and no saturation detector: the reference
//!   runs to the scenario's end whatever it does.
//!
//! The trace's `theta_out_rad` / `q_out_rad_s` are the measured (disturbed)
//! signals, `elevon_cmd_norm` the applied command.
//!
//! Ref: [Paper, sec. 6, Figures 7, 15, 16, Tables 1 and 2].

use crate::autopilot::{ActuatorConfig, Autopilot, AutopilotConfig, Discretisation, InnerLoopForm};
use crate::design::SchemeDesign;
use crate::lti::TransferFunction;

use super::{fly_with, EnvelopeLimits, FlightError, FlightOptions, LinearPlant, Scenario, Trace};

/// The reference flight's step, s (1 kHz, the step of Tables 1 and 2).
pub const REFERENCE_DT_S: f64 = 1e-3;

/// How the reference flight is flown.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReferenceOptions {
    /// Step of plant and controller, s (default [`REFERENCE_DT_S`]); the
    /// controller runs at `1 / dt_s`, which the autopilot bounds to
    /// 10 Hz - 10 kHz.
    pub dt_s: f64,
    /// Inner-loop form (default the classical `K_f`, the form the design
    /// states; [`InnerLoopForm::Auto`] flies the IMC form of Figure 9).
    pub inner_loop: InnerLoopForm,
    /// Symmetric limit of the elevon command, normalised (`None`, the
    /// default: the linear design, unbounded).
    pub limit_norm: Option<f64>,
}

impl Default for ReferenceOptions {
    fn default() -> Self {
        Self {
            dt_s: REFERENCE_DT_S,
            inner_loop: InnerLoopForm::Classic,
            limit_norm: None,
        }
    }
}

/// The autopilot configuration of the reference flight: the controller at
/// `1 / dt_s` with zero-order-hold blocks, ideal sensors, the elevon limit
/// of `options` (none: a limit no finite command reaches).
pub fn reference_autopilot(options: &ReferenceOptions) -> AutopilotConfig {
    AutopilotConfig {
        rate_hz: 1.0 / options.dt_s,
        discretisation: Discretisation::Zoh,
        inner_loop: options.inner_loop,
        actuator: ActuatorConfig {
            limit_norm: options.limit_norm.unwrap_or(f64::MAX),
            rate_limit_norm_per_s: None,
        },
        ..AutopilotConfig::default()
    }
}

/// Flies `design` on its model `qd` (its delay included) through
/// `scenario`: the design's reference flight (see the module docs).
///
/// # Errors
/// [`FlightError::Invalid`] for a step that is not positive and finite (or
/// outside the autopilot's rates), a bad limit or scenario;
/// [`FlightError::Lti`] for a model that cannot be discretised (not strictly
/// proper); the design's errors from the law's discretisation.
///
/// # Examples
/// ```
/// use imcpitch::design::{design_scheme, models::identified_qd, DesignParameters, Scheme};
/// use imcpitch::flight::{fly_reference, flight_metrics, ReferenceOptions, ScenarioKind};
/// let qd = identified_qd().unwrap();
/// let design = design_scheme(Scheme::ImcI, &qd, &DesignParameters::default()).unwrap();
/// let sc = ScenarioKind::Paper.scenario();
/// let trace = fly_reference(&design, &qd, &sc, &ReferenceOptions::default()).unwrap();
/// let m = flight_metrics(&trace, &sc).table2.unwrap();
/// // Table 2 (IMC-i) prints an overshoot peak of 0.534 rad; the reference
/// // flight gives 0.5324 (results/table2.md), and rejects both disturbances.
/// approx::assert_abs_diff_eq!(m.peak_rad, 0.5324, epsilon = 5e-5);
/// assert!(m.rejects_disturbances);
/// ```
pub fn fly_reference(
    design: &SchemeDesign,
    qd: &TransferFunction,
    scenario: &Scenario,
    options: &ReferenceOptions,
) -> Result<Trace, FlightError> {
    let dt_s = options.dt_s;
    if !(dt_s.is_finite() && dt_s > 0.0) {
        return Err(FlightError::Invalid(format!(
            "reference flight: dt_s must be positive and finite, got {dt_s}"
        )));
    }
    let mut autopilot = Autopilot::new(design, &reference_autopilot(options))?;
    let mut plant = LinearPlant::new(qd, qd.delay_s(), dt_s)?.unbounded();
    let unchecked = FlightOptions {
        envelope: Some(EnvelopeLimits::unlimited()),
        ..FlightOptions::default()
    };
    fly_with(&mut plant, &mut autopilot, scenario, &unchecked)
}
