//! The record of one flight, sampled at the autopilot rate.

use std::path::Path;

use super::{DisturbanceReading, FlightError, FlightFailure, PlantTrim};

/// One flight, as a struct of columns preallocated for the whole flight (no
/// allocation while flying). Angles relative to trim except `alpha_rad`.
#[derive(Debug, Clone, Default, serde::Serialize)]
pub struct Trace {
    /// Plant name.
    pub plant: String,
    /// Scenario name.
    pub scenario: String,
    /// Autopilot period, s.
    pub ts_s: f64,
    /// Plant integration step, s.
    pub dt_s: f64,
    /// Trim point.
    pub trim: Option<PlantTrim>,
    /// The failure that ended the flight, if any.
    pub failure: Option<FlightFailure>,
    /// How the scenario's eta and rho acted (sensor or input reading).
    pub disturbance: DisturbanceReading,
    /// Time, s.
    pub t_s: Vec<f64>,
    /// Pitch-angle reference, rad.
    pub reference_rad: Vec<f64>,
    /// True pitch angle, rad.
    pub theta_rad: Vec<f64>,
    /// True pitch rate, rad/s.
    pub q_rad_s: Vec<f64>,
    /// Pitch-angle output with the paper's output disturbances,
    /// `theta + int eta dt + rho`, rad: what the loop regulates and what the
    /// Table 2 metrics measure (as in the design module's linear simulation).
    pub theta_out_rad: Vec<f64>,
    /// Pitch-rate output with the paper's output disturbance, `q + eta`, rad/s.
    pub q_out_rad_s: Vec<f64>,
    /// Pitch angle as the autopilot saw it (output plus sensor model), rad.
    pub theta_meas_rad: Vec<f64>,
    /// Pitch rate as the autopilot saw it (output plus sensor model), rad/s.
    pub q_meas_rad_s: Vec<f64>,
    /// Applied elevon command `u_c` (after saturation), normalised, about trim.
    pub elevon_cmd_norm: Vec<f64>,
    /// Plant input `u_p` after the loop break at the sample time, normalised.
    pub elevon_plant_norm: Vec<f64>,
    /// Elevon deflection after the command path, normalised, about trim.
    pub elevon_deflection_norm: Vec<f64>,
    /// True airspeed, m/s (`NaN` on the linear plant).
    pub airspeed_m_s: Vec<f64>,
    /// Angle of attack, rad (`NaN` on the linear plant).
    pub alpha_rad: Vec<f64>,
    /// Altitude above ground, m (`NaN` on the linear plant).
    pub altitude_agl_m: Vec<f64>,
    /// Whether the autopilot's limiter changed the command at this sample.
    /// The limiter acts where the surface saturates (behind the plant's
    /// command-path lag, [`super::Plant::command_path_lag`]), so this is the
    /// surface's saturation, one command-path delay early.
    pub saturated: Vec<bool>,
    /// Largest excess of the plant's surface command over the surface
    /// limit, `max(|trim + u_surface|) - 1`, that the aircraft clipped
    /// without the autopilot knowing ([`super::Plant::surface_overrun_norm`];
    /// 0: never). Non-zero only where the limiter's model of the path
    /// differs from the plant (elevon-effectiveness dispersion, a loop-break
    /// gain, an input disturbance, the sub-step timing of the delay).
    pub surface_overrun_norm: f64,
    /// Whether the plant clipped the surface command during the tick that
    /// ends at this sample ([`super::Plant::take_surface_clip`]): the
    /// saturation behind the loop break (a loop-break gain, an
    /// effectiveness dispersion) that [`Trace::saturated`] cannot show.
    pub surface_clipped: Vec<bool>,
}

/// One row of the trace CSV.
#[derive(serde::Serialize)]
struct Row {
    t_s: f64,
    reference_rad: f64,
    theta_rad: f64,
    q_rad_s: f64,
    theta_out_rad: f64,
    q_out_rad_s: f64,
    theta_meas_rad: f64,
    q_meas_rad_s: f64,
    elevon_cmd_norm: f64,
    elevon_plant_norm: f64,
    elevon_deflection_norm: f64,
    airspeed_m_s: f64,
    alpha_rad: f64,
    altitude_agl_m: f64,
    saturated: u8,
    surface_clipped: u8,
}

impl Trace {
    /// An empty trace with room for `n` samples.
    pub fn with_capacity(plant: &str, scenario: &str, ts_s: f64, dt_s: f64, n: usize) -> Self {
        let v = || Vec::with_capacity(n);
        Self {
            plant: plant.to_string(),
            scenario: scenario.to_string(),
            ts_s,
            dt_s,
            trim: None,
            failure: None,
            disturbance: DisturbanceReading::default(),
            t_s: v(),
            reference_rad: v(),
            theta_rad: v(),
            q_rad_s: v(),
            theta_out_rad: v(),
            q_out_rad_s: v(),
            theta_meas_rad: v(),
            q_meas_rad_s: v(),
            elevon_cmd_norm: v(),
            elevon_plant_norm: v(),
            elevon_deflection_norm: v(),
            airspeed_m_s: v(),
            alpha_rad: v(),
            altitude_agl_m: v(),
            saturated: Vec::with_capacity(n),
            surface_overrun_norm: 0.0,
            surface_clipped: Vec::with_capacity(n),
        }
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.t_s.len()
    }

    /// Whether the trace holds no sample.
    pub fn is_empty(&self) -> bool {
        self.t_s.is_empty()
    }

    /// Whether the flight ran to its end.
    pub fn completed(&self) -> bool {
        self.failure.is_none()
    }

    /// Time the limiter was active, s: the surface's time at its limit
    /// ([`Trace::saturated`]).
    pub fn saturation_time_s(&self) -> f64 {
        self.saturated.iter().filter(|&&s| s).count() as f64 * self.ts_s
    }

    /// Whether anything in the loop saturated at sample `i`: the
    /// autopilot's limiter ([`Trace::saturated`]) or the plant's clip
    /// behind the loop break ([`Trace::surface_clipped`]).
    pub fn saturated_anywhere(&self, i: usize) -> bool {
        self.saturated.get(i).copied().unwrap_or(false)
            || self.surface_clipped.get(i).copied().unwrap_or(false)
    }

    /// Smallest airspeed, m/s (`NaN` when not modelled).
    pub fn min_airspeed_m_s(&self) -> f64 {
        self.airspeed_m_s.iter().copied().fold(f64::NAN, f64::min)
    }

    /// Largest angle of attack, rad (`NaN` when not modelled).
    pub fn max_alpha_rad(&self) -> f64 {
        self.alpha_rad.iter().copied().fold(f64::NAN, f64::max)
    }

    /// Largest |elevon command| about trim, normalised.
    pub fn max_abs_command_norm(&self) -> f64 {
        self.elevon_cmd_norm
            .iter()
            .fold(0.0, |m, &u| m.max(u.abs()))
    }

    /// Writes the columns as CSV (one row per sample, header line) atomically.
    ///
    /// # Errors
    /// [`FlightError::Report`] naming the file.
    pub fn write_csv(&self, path: &Path) -> Result<(), FlightError> {
        let rows: Vec<Row> = (0..self.len())
            .map(|i| Row {
                t_s: self.t_s[i],
                reference_rad: self.reference_rad[i],
                theta_rad: self.theta_rad[i],
                q_rad_s: self.q_rad_s[i],
                theta_out_rad: self.theta_out_rad[i],
                q_out_rad_s: self.q_out_rad_s[i],
                theta_meas_rad: self.theta_meas_rad[i],
                q_meas_rad_s: self.q_meas_rad_s[i],
                elevon_cmd_norm: self.elevon_cmd_norm[i],
                elevon_plant_norm: self.elevon_plant_norm[i],
                elevon_deflection_norm: self.elevon_deflection_norm[i],
                airspeed_m_s: self.airspeed_m_s[i],
                alpha_rad: self.alpha_rad[i],
                altitude_agl_m: self.altitude_agl_m[i],
                saturated: u8::from(self.saturated[i]),
                surface_clipped: u8::from(self.surface_clipped.get(i).copied().unwrap_or(false)),
            })
            .collect();
        crate::report::write_csv_atomic(path, &rows)?;
        Ok(())
    }
}
