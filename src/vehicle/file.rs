//! The vehicle file's tables as they are read (TOML, `deny_unknown_fields`
//! everywhere, so a misspelt field is an error that names it).
//!
//! ```toml
//! name = "zolotas2023"
//! [model]                      # normalised elevon command -> q (rad/s)
//! num = [-106.2, 677.0]        # descending powers of s
//! den = [1.0, 13.69, 416.7]
//! delay_s = 0.0632
//! band_rad_s = [2.0, 40.0]     # optional: the band the model is valid in
//! [flight]
//! speed_m_s = 18.0             # where the model was identified
//! envelope_m_s = [12.0, 25.0]
//! altitude_m = 150.0           # optional
//! [airframe]                   # optional, every field optional
//! [design]                     # optional, every field optional
//! [aircraft]                   # optional: an existing JSBSim model
//! jsbsim = "c172x"             # a model of JSBSim's catalogue, or:
//! # root = "DIR"               #   a folder holding aircraft/NAME/NAME.xml
//! # model = "NAME"             #   (relative to the vehicle file's folder)
//! pitch_command = "fcs/elevator-cmd-norm"   # optional (this default)
//! command_sign = -1            # optional: flown command = sign * autopilot output
//! integration_hz = 500.0       # optional: JSBSim's rate (derive-model's rule)
//! autopilot_hz = 50.0          # optional: the autopilot's rate
//! surface_lag_rad_s = 60.0     # optional: the FCS's command-to-surface lag (derive-model measures it)
//! surface_hysteresis_norm = 0.12 # optional: the surface's hysteresis band, in command units (derive-model measures it)
//! surface_range_norm = [-1.0, 1.0] # optional: the summed command (trim + command) in which the surface moves (derive-model measures it)
//! ```
//! `[model]` may be left out when `[aircraft]` is given: `imcpitch
//! derive-model` derives it ([`mod@super::derive`]). `[airframe]` (a matched
//! flying wing) and `[aircraft]` exclude each other.

use serde::{Deserialize, Serialize};

/// The whole file.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct VehicleFile {
    pub name: String,
    pub model: Option<ModelTable>,
    pub flight: FlightTable,
    pub aircraft: Option<AircraftTable>,
    #[serde(default)]
    pub airframe: AirframeSpec,
    #[serde(default)]
    pub design: DesignOverrides,
}

/// `[model]`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ModelTable {
    pub num: Vec<f64>,
    pub den: Vec<f64>,
    pub delay_s: f64,
    pub band_rad_s: Option<[f64; 2]>,
}

/// `[aircraft]`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct AircraftTable {
    pub jsbsim: Option<String>,
    pub root: Option<std::path::PathBuf>,
    pub model: Option<String>,
    pub pitch_command: Option<String>,
    pub command_sign: Option<f64>,
    pub integration_hz: Option<f64>,
    pub autopilot_hz: Option<f64>,
    pub surface_lag_rad_s: Option<f64>,
    pub surface_hysteresis_norm: Option<f64>,
    pub surface_range_norm: Option<[f64; 2]>,
}

/// `[flight]`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct FlightTable {
    pub speed_m_s: f64,
    pub envelope_m_s: [f64; 2],
    pub altitude_m: Option<f64>,
}

/// `[airframe]`: the matched flying wing's choices; each absent value takes
/// its default (the paper's wing, see [`super::Vehicle::match_spec`]). At
/// most one of `static_margin`, `iyy_kg_m2` and `x_cg_m` (each fixes the
/// other two with the model's short period).
#[derive(Debug, Clone, Copy, PartialEq, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct AirframeSpec {
    /// Span, m (default 1.2).
    pub span_m: Option<f64>,
    /// Leading-edge sweep, deg (default 30).
    pub sweep_deg: Option<f64>,
    /// Root chord, m (default 0.26).
    pub root_chord_m: Option<f64>,
    /// Root leading edge to tip trailing edge, m (default 0.45).
    pub length_m: Option<f64>,
    /// Mass, kg (default: the paper's 0.85 kg scaled to keep its cruise
    /// lift coefficient at this vehicle's speed, `0.85 (V/18)^2`).
    pub mass_kg: Option<f64>,
    /// Static margin, fraction of the MAC (default 0.14).
    pub static_margin: Option<f64>,
    /// Pitch inertia, kg m^2 (fixes the static margin instead).
    pub iyy_kg_m2: Option<f64>,
    /// CG behind the root leading edge, m (fixes the static margin instead).
    pub x_cg_m: Option<f64>,
    /// Elevon travel per unit command, deg (default 20).
    pub elevon_max_deg: Option<f64>,
    /// Zero-alpha lift coefficient (default 0.05).
    pub cl0: Option<f64>,
    /// Zero-lift drag coefficient (default 0.025).
    pub cd0: Option<f64>,
}

/// `[design]`: any tuning value of the four schemes; each absent value
/// comes from the model by the paper's rules ([`crate::design::rules`]).
/// The names are those of [`crate::design::DesignParameters`].
#[derive(Debug, Clone, Copy, PartialEq, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct DesignOverrides {
    /// IMC-s: SIMC closed-loop time constant, s.
    pub imc_s_tau_c_s: Option<f64>,
    /// IMC-s: damping of `F_r`.
    pub imc_s_fr_damping: Option<f64>,
    /// IMC-s: time constant of `F_r`, s.
    pub imc_s_fr_time_constant_s: Option<f64>,
    /// IMC-i/LS-i inner: IMC filter time constant, s.
    pub inner_tau_f_s: Option<f64>,
    /// IMC-i/LS-i inner: `F_r` time constant, s.
    pub inner_fr_tau_s: Option<f64>,
    /// IMC-i outer: IMC filter time constant, s.
    pub outer_tau_f_s: Option<f64>,
    /// IMC-i outer: `F_r` time constant, s.
    pub outer_fr_tau_s: Option<f64>,
    /// LS-i: target outer-loop sensitivity peak.
    pub ls_i_target_ms: Option<f64>,
}

impl DesignOverrides {
    /// Whether every value is given (the rules are then not needed).
    pub fn is_complete(&self) -> bool {
        self.fields().iter().all(|(_, v)| v.is_some())
    }

    /// `(name, value)` of every field, in declaration order.
    pub fn fields(&self) -> [(&'static str, Option<f64>); 8] {
        [
            ("imc_s_tau_c_s", self.imc_s_tau_c_s),
            ("imc_s_fr_damping", self.imc_s_fr_damping),
            ("imc_s_fr_time_constant_s", self.imc_s_fr_time_constant_s),
            ("inner_tau_f_s", self.inner_tau_f_s),
            ("inner_fr_tau_s", self.inner_fr_tau_s),
            ("outer_tau_f_s", self.outer_tau_f_s),
            ("outer_fr_tau_s", self.outer_fr_tau_s),
            ("ls_i_target_ms", self.ls_i_target_ms),
        ]
    }

    /// `base` with every given value put in.
    pub fn apply(&self, base: crate::design::DesignParameters) -> crate::design::DesignParameters {
        crate::design::DesignParameters {
            imc_s_tau_c_s: self.imc_s_tau_c_s.unwrap_or(base.imc_s_tau_c_s),
            imc_s_fr_damping: self.imc_s_fr_damping.unwrap_or(base.imc_s_fr_damping),
            imc_s_fr_time_constant_s: self
                .imc_s_fr_time_constant_s
                .unwrap_or(base.imc_s_fr_time_constant_s),
            inner_tau_f_s: self.inner_tau_f_s.unwrap_or(base.inner_tau_f_s),
            inner_fr_tau_s: self.inner_fr_tau_s.unwrap_or(base.inner_fr_tau_s),
            outer_tau_f_s: self.outer_tau_f_s.unwrap_or(base.outer_tau_f_s),
            outer_fr_tau_s: self.outer_fr_tau_s.unwrap_or(base.outer_fr_tau_s),
            ls_i_target_ms: self.ls_i_target_ms.unwrap_or(base.ls_i_target_ms),
        }
    }
}
