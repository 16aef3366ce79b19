//! The dispersion axes, defined once.
//!
//! `dispersion_axes!` holds the one list: each axis's name (the spec's
//! `[dispersions]` field, the [`super::run::RunParams`] field and the
//! `runs.csv` column), its documentation, its physical bounds and unit (the
//! spec's validation) and its default (a constant, or the vehicle's nominal
//! value, [`VehicleNominal`]). Everything else is generated from it by
//! handing the list to a macro:
//!
//! - [`super::spec::Dispersions`] (parsing, defaults, validation bounds,
//!   [`super::spec::Dispersions::axes`]);
//! - [`super::run::RunParams`] (one field per axis, filled by name from a
//!   sample);
//! - [`super::run::record::RunRecord`]'s parameter columns (in this order,
//!   between `plant` and `status`) and [`super::run::record::RunRecord::PARAMS`]
//!   (the summary's swept parameters).
//!
//! Adding an axis is one entry here, plus its use in the evaluator.

/// The nominal values an axis default can take from the vehicle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VehicleNominal {
    /// The vehicle's identification (trim) speed, m/s.
    pub speed_m_s: f64,
    /// The vehicle's identified delay, s.
    pub delay_s: f64,
}

impl VehicleNominal {
    /// The paper's vehicle: 18 m/s, 0.0632 s (eq. (1)).
    pub const PAPER: VehicleNominal = VehicleNominal {
        speed_m_s: crate::aircraft::NOMINAL_SPEED_M_S,
        delay_s: crate::design::models::QD_DELAY_S,
    };

    /// The nominal values of `vehicle`.
    pub fn of(vehicle: &crate::vehicle::Vehicle) -> Self {
        Self {
            speed_m_s: vehicle.flight().speed_m_s,
            delay_s: vehicle.model().delay_s(),
        }
    }
}

/// Number of dispersion axes.
pub const N_AXES: usize = 14;

/// Calls `$callback! { ... }` with the list of axes, each written
/// `doc-attributes name: [min, max] "unit", default;` where `default` is a
/// `fn(&VehicleNominal) -> f64` (see the module docs).
macro_rules! dispersion_axes {
    ($callback:ident) => {
        $callback! {
            /// Trim airspeed (m/s; default: the vehicle's identification
            /// speed, `[flight] speed_m_s` of its file; the JSBSim plants
            /// also hold it inside the vehicle's envelope).
            speed_m_s: [1.0, 1000.0] "m/s", |n| n.speed_m_s;
            /// Command-path transport delay (s; default: the vehicle's
            /// identified delay, `[model] delay_s`).
            delay_s: [0.0, 1.0] "s", |n| n.delay_s;
            /// Pitch-rate disturbance amplitude eta (rad/s, paper scenario).
            eta_rad_s: [-1.0, 1.0] "rad/s", |_| $crate::campaign::spec::PAPER_ETA_RAD_S;
            /// Pitch-angle disturbance amplitude rho (rad, paper scenario).
            rho_rad: [-1.0, 1.0] "rad", |_| $crate::campaign::spec::PAPER_RHO_RAD;
            /// JSBSim Milspec turbulence severity index (integer 0..=7; 0 = off).
            turbulence_severity: [0.0, 7.0] "(index)", |_| 0.0;
            /// Wind speed at 20 ft for the Milspec turbulence (m/s).
            turbulence_w20_m_s: [0.0, 30.0] "m/s", |_| 0.0;
            /// Vertical (1 - cos) gust amplitude (m/s; 0 = no gust;
            /// [`crate::flight::Gust::standard`]).
            gust_m_s: [-15.0, 15.0] "m/s", |_| 0.0;
            /// Mass dispersion (% of nominal, -50..100; JSBSim plants only: a
            /// dispersed copy of the aircraft files, see
            /// [`crate::aircraft::dispersion`]; `Iyy` is dispersed separately).
            mass_pct: [-50.0, 100.0] "%", |_| 0.0;
            /// Pitch inertia Iyy dispersion (% of nominal, -50..100, about the CG).
            iyy_pct: [-50.0, 100.0] "%", |_| 0.0;
            /// CG shift (% of the mean aerodynamic chord, positive aft;
            /// the nominal static margin is about 14 % MAC).
            cg_pct: [-20.0, 20.0] "% MAC", |_| 0.0;
            /// Elevon effectiveness dispersion (% of nominal).
            elevon_effectiveness_pct: [-90.0, 100.0] "%", |_| 0.0;
            /// Pitch-rate sensor noise standard deviation (rad/s).
            noise_q_rad_s: [0.0, 1.0] "rad/s", |_| 0.0;
            /// Pitch-angle sensor noise standard deviation (rad).
            noise_theta_rad: [0.0, 1.0] "rad", |_| 0.0;
            /// Elevon command rate limit (normalised units per second; `inf` = none).
            rate_limit_per_s: [0.01, f64::INFINITY] "1/s", |_| f64::INFINITY;
        }
    };
}
pub(crate) use dispersion_axes;

/// Counts the axes the list gives (checks [`N_AXES`] at compile time).
macro_rules! count_axes {
    ($( $(#[$doc:meta])* $name:ident : [$lo:expr, $hi:expr] $unit:literal, $default:expr; )*) => {
        [$(stringify!($name)),*].len()
    };
}
const _: () = assert!(dispersion_axes!(count_axes) == N_AXES);
