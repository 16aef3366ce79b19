//! The one closed-loop flight loop, shared by the linear and the JSBSim plant.

use super::{
    DisturbanceReading, EnvelopeLimits, FailureReason, FlightError, FlightFailure,
    InputDisturbance, LoopBreak, LoopBreakRuntime, Plant, Scenario, Trace,
};
use crate::autopilot::Autopilot;

/// Options of a flight beyond the scenario.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FlightOptions {
    /// The loop break at the plant input (default: closed nominal loop).
    pub loop_break: LoopBreak,
    /// Envelope limits (default: the plant's own).
    pub envelope: Option<EnvelopeLimits>,
    /// The model's low-frequency gain `Q_d(0)` that turns the scenario's
    /// eta and rho into their input equivalents under
    /// [`DisturbanceReading::Input`] ([`InputDisturbance`]); default: the
    /// paper's `Q_d(0)` (eq. (1)). [`super::FlightSetup`] sets the
    /// vehicle's.
    pub input_disturbance_gain: Option<f64>,
}

/// Flies `scenario` with the nominal loop (no loop-break perturbation).
///
/// # Errors
/// As [`fly_with`].
///
/// # Examples
/// ```
/// use imcpitch::autopilot::{Autopilot, AutopilotConfig};
/// use imcpitch::design::{design_scheme, models::identified_qd, DesignParameters, Scheme};
/// use imcpitch::flight::{fly, flight_metrics, LinearPlant, ScenarioKind};
/// let qd = identified_qd().unwrap();
/// let design = design_scheme(Scheme::ImcI, &qd, &DesignParameters::default()).unwrap();
/// let mut ap = Autopilot::new(&design, &AutopilotConfig::default()).unwrap();
/// let mut plant = LinearPlant::new(&qd, 0.0632, 0.001).unwrap();
/// let sc = ScenarioKind::Paper.scenario();
/// let trace = fly(&mut plant, &mut ap, &sc).unwrap();
/// let m = flight_metrics(&trace, &sc).table2.unwrap();
/// // Table 2 (IMC-i): overshoot peak 0.534 rad, disturbances rejected.
/// approx::assert_abs_diff_eq!(m.peak_rad, 0.534, epsilon = 0.005);
/// assert!(m.rejects_disturbances);
/// ```
pub fn fly<P: Plant + ?Sized>(
    plant: &mut P,
    autopilot: &mut Autopilot,
    scenario: &Scenario,
) -> Result<Trace, FlightError> {
    fly_with(plant, autopilot, scenario, &FlightOptions::default())
}

/// Flies `scenario`: resets the plant to trim and the autopilot, then at each
/// autopilot tick `t_k = k T`:
///
/// 1. measures the plant and, under the scenario's
///    [`DisturbanceReading::Sensor`], adds the paper's output disturbances as
///    the design module's linear simulation does (`q_out = q + eta`,
///    `theta_out = theta + int eta dt + rho`: eta is a pitch-rate output
///    disturbance that the attitude integrates, rho a pitch-angle output
///    disturbance), then the sensor models;
/// 2. runs the control law, whose output is limited by the autopilot's
///    actuator model (the applied command `u_c`);
/// 3. records the sample;
/// 4. advances the plant `T / dt` steps, each with the loop-break output
///    `u_p = k F(u_c(t - tau_x)) + d(t_k)` held over the step (the injection
///    sampled at the tick), plus, under [`DisturbanceReading::Input`], the
///    input-equivalent disturbance ([`InputDisturbance`]) at the step's
///    start time, plus the scenario's identification excitation
///    ([`crate::identify::Excitation`]) sampled at the tick and held;
/// 5. checks the envelope; a departure, a non-finite value or a plant error
///    ends the flight with a [`FlightFailure`] in the returned trace.
///
/// The trace is preallocated; the loop allocates only on failure.
///
/// # Errors
/// [`FlightError`] when the flight cannot start: invalid scenario or loop
/// break, autopilot period not an integer multiple of the plant step, or a
/// plant that cannot be reset (trim failure).
pub fn fly_with<P: Plant + ?Sized>(
    plant: &mut P,
    autopilot: &mut Autopilot,
    scenario: &Scenario,
    options: &FlightOptions,
) -> Result<Trace, FlightError> {
    scenario.validate()?;
    let dt_s = plant.dt_s();
    let ts_s = autopilot.ts_s();
    let ratio_f = ts_s / dt_s;
    let ratio = ratio_f.round();
    if !(ratio >= 1.0 && (ratio_f - ratio).abs() < 1e-6 * ratio) {
        return Err(FlightError::Rates { ts_s, dt_s });
    }
    let ratio = ratio as usize;
    let mut brk = LoopBreakRuntime::new(&options.loop_break, dt_s, ts_s)?;
    let limits = options.envelope.unwrap_or_else(|| plant.envelope());
    let n_ticks = (scenario.duration_s / ts_s).round() as usize;

    // The input-equivalent disturbance, resolved once (Q_d(0) of the
    // identified model: the disturbance's definition, the same moment for
    // every plant).
    let input_disturbance = match scenario.disturbance {
        DisturbanceReading::Sensor => None,
        DisturbanceReading::Input => {
            let g0 = match options.input_disturbance_gain {
                Some(g) => g,
                None => crate::design::models::identified_qd()?.dc_gain(),
            };
            Some(InputDisturbance::new(scenario, g0)?)
        }
    };
    let d_in = |t_s: f64| input_disturbance.as_ref().map_or(0.0, |d| d.value(t_s));
    // The identification manoeuvre, resolved once, sampled at the tick.
    let excitation = match &scenario.excitation {
        Some(e) => Some(
            e.signal()
                .map_err(|e| FlightError::Invalid(format!("scenario {}: {e}", scenario.name)))?,
        ),
        None => None,
    };
    let exc = |t_s: f64| excitation.as_ref().map_or(0.0, |e| e.value(t_s));
    let output_disturbance = input_disturbance.is_none();

    let mut trace = Trace::with_capacity(plant.name(), &scenario.name, ts_s, dt_s, n_ticks + 1);
    trace.disturbance = scenario.disturbance;
    let trim = plant.reset(&scenario.atmosphere)?;
    trace.trim = Some(trim);
    // The limit acts where the surface saturates: behind the plant's lag.
    autopilot.set_command_path(plant.command_path_lag())?;
    autopilot.reset_within(trim.command_trim_norm, trim.command_range_norm);
    brk.reset();

    // First-order filter of the saturation indicator (see EnvelopeLimits).
    let sat_alpha = (ts_s / limits.saturation_window_s).min(1.0);
    let mut sat_fraction = 0.0;
    let mut step_index: u64 = 0;
    // The envelope skips NaN fields a plant does not model (the linear
    // plant's airspeed, alpha, altitude); a field that was finite at trim and
    // turns NaN later is a divergence (JSBSim's measure reports a failed read
    // as NaN), which must not pass the check unseen.
    let mut modelled = [false; 3];

    for k in 0..=n_ticks {
        let t_s = k as f64 * ts_s;
        let m = plant.measure();
        let fields = [m.airspeed_m_s, m.alpha_rad, m.altitude_agl_m];
        if k == 0 {
            modelled = fields.map(f64::is_finite);
        }
        let r = scenario.reference.value(t_s);
        let (q_out, theta_out) = if output_disturbance {
            let eta = scenario.eta.map_or(0.0, |d| d.value(t_s));
            let eta_int = scenario.eta.map_or(0.0, |d| d.integral(t_s));
            let rho = scenario.rho.map_or(0.0, |d| d.value(t_s));
            (m.q_rad_s + eta, m.theta_rad + eta_int + rho)
        } else {
            (m.q_rad_s, m.theta_rad)
        };
        let out = autopilot.step(r, theta_out, q_out);
        // The plant input at this sample (first sub-step of the tick).
        brk.tick(out.command_norm);
        let exc_k = exc(t_s);
        let u_p0 = brk.apply(t_s) + d_in(t_s) + exc_k;

        trace.t_s.push(t_s);
        trace.reference_rad.push(r);
        trace.theta_rad.push(m.theta_rad);
        trace.q_rad_s.push(m.q_rad_s);
        trace.theta_out_rad.push(theta_out);
        trace.q_out_rad_s.push(q_out);
        trace.theta_meas_rad.push(out.theta_meas_rad);
        trace.q_meas_rad_s.push(out.q_meas_rad_s);
        trace.elevon_cmd_norm.push(out.command_norm);
        trace.elevon_plant_norm.push(u_p0);
        trace.elevon_deflection_norm.push(m.elevon_deflection_norm);
        trace.airspeed_m_s.push(m.airspeed_m_s);
        trace.alpha_rad.push(m.alpha_rad);
        trace.altitude_agl_m.push(m.altitude_agl_m);
        trace.saturated.push(out.saturated);
        trace.surface_overrun_norm = plant.surface_overrun_norm();
        trace.surface_clipped.push(plant.take_surface_clip());

        if let Some(reason) = limits.check(&m) {
            trace.failure = Some(FlightFailure { t_s, reason });
            break;
        }
        if modelled
            .iter()
            .zip(fields)
            .any(|(&on, v)| on && !v.is_finite())
        {
            trace.failure = Some(FlightFailure {
                t_s,
                reason: FailureReason::NonFinite,
            });
            break;
        }
        sat_fraction += sat_alpha * (f64::from(u8::from(out.saturated)) - sat_fraction);
        if sat_fraction > limits.saturation_fraction_max {
            trace.failure = Some(FlightFailure {
                t_s,
                reason: FailureReason::SustainedSaturation {
                    fraction: sat_fraction,
                },
            });
            break;
        }
        if !out.command_norm.is_finite() {
            trace.failure = Some(FlightFailure {
                t_s,
                reason: FailureReason::NonFinite,
            });
            break;
        }
        if k == n_ticks {
            break;
        }

        let mut failed = None;
        for i in 0..ratio {
            // The injection is sampled at the tick and held (loop_break).
            let u_p = if i == 0 {
                u_p0
            } else {
                let t = (step_index as f64) * dt_s;
                brk.apply(t_s) + d_in(t) + exc_k
            };
            step_index += 1;
            if let Err(e) = plant.step(u_p) {
                failed = Some(FlightFailure {
                    t_s: step_index as f64 * dt_s,
                    reason: FailureReason::PlantError {
                        message: e.to_string(),
                    },
                });
                break;
            }
        }
        if let Some(f) = failed {
            trace.failure = Some(f);
            break;
        }
    }
    Ok(trace)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::autopilot::AutopilotConfig;
    use crate::design::{design_scheme, models::identified_qd, DesignParameters, Scheme};
    use crate::flight::{Atmosphere, Measurement, PlantTrim, ScenarioKind};

    /// A plant at rest whose airspeed read fails (NaN) after `nan_after`
    /// steps, as JSBSim's `measure` reports a failed read.
    struct NanAirspeed {
        steps: usize,
        nan_after: usize,
    }

    impl Plant for NanAirspeed {
        fn name(&self) -> &str {
            "nan-airspeed"
        }
        fn dt_s(&self) -> f64 {
            0.005
        }
        fn reset(&mut self, _: &Atmosphere) -> Result<PlantTrim, FlightError> {
            self.steps = 0;
            Ok(PlantTrim {
                command_trim_norm: 0.0,
                command_range_norm: (-1.0, 1.0),
                elevon_norm: 0.0,
                theta_rad: 0.0,
                alpha_rad: 0.03,
                airspeed_m_s: 18.0,
                throttle_norm: 0.2,
            })
        }
        fn step(&mut self, _: f64) -> Result<(), FlightError> {
            self.steps += 1;
            Ok(())
        }
        fn measure(&self) -> Measurement {
            Measurement {
                airspeed_m_s: if self.steps >= self.nan_after {
                    f64::NAN
                } else {
                    18.0
                },
                alpha_rad: 0.03,
                altitude_agl_m: 100.0,
                ..Measurement::default()
            }
        }
    }

    #[test]
    fn modelled_field_turning_nan_fails_the_flight() {
        let qd = identified_qd().unwrap();
        let design = design_scheme(Scheme::ImcI, &qd, &DesignParameters::default()).unwrap();
        let mut ap = Autopilot::new(&design, &AutopilotConfig::default()).unwrap();
        let mut plant = NanAirspeed {
            steps: 0,
            nan_after: 10,
        };
        let sc = ScenarioKind::Small.scenario();
        let tr = fly(&mut plant, &mut ap, &sc).unwrap();
        let f = tr
            .failure
            .expect("a NaN airspeed after trim must end the flight");
        assert_eq!(f.reason, FailureReason::NonFinite);
        // Failed at the first sample after the 10th step (one step per tick).
        assert!((f.t_s - 10.0 * 0.005).abs() < 1e-12, "{f:?}");
    }
}
