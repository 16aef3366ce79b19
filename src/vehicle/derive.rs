//! The design model of a vehicle with `[aircraft]`: the existing JSBSim
//! aircraft trimmed and linearised at the vehicle's speed and altitude
//! ([`crate::aircraft::existing`]), reduced to the `[model]` form (num/den
//! descending plus `delay_s`) over a band around its short period, with the
//! fit error, the command sign and the two sample rates.
//!
//! # Rule
//! ```text
//! H(s)   = q / pitch_command of the full longitudinal linearisation (phugoid, propeller states)
//! sign   = sign of the short period's DC gain;  the design model fits  sign * H  (a positive gain)
//! band   = [max(0.1 w_sp, 3 w_ph), 2 w_sp]        the paper's 2-40 rad/s about its 20.4 rad/s
//!                                                 short period, kept a factor 3 above the phugoid
//!                                                 (an overdamped short period: w_sp = sqrt(p1 p2)
//!                                                 of its two real poles, PitchModel)
//! G(s)   one structure per candidate (Structure::ALL):
//!          second order with zero  (b1 s + b0) e^{-tau s} / (s^2 + a1 s + a0)   the paper's eq. (1),
//!                                  from the short period's modal part
//!          first order             b0 e^{-tau s} / (s + a0)                     from a pole at the
//!                                  short period's frequency with the modal part's DC gain
//! fit    = Levenberg-Marquardt on the dB and degree errors at 40 log-spaced frequencies of the
//!          band, 1 dB weighed as 5 deg (the matched wing's tolerance)
//!          (crate::lti::fit_frequency_response_within), the fitted delay in 0..0.2 s and every
//!          pole damped >= 0.05 (FIT_BOUNDS)
//! error  = worst |dB| and |deg| of G / (sign H) at 100 log-spaced frequencies of the band;
//!          normalised  e = max(worst dB / 1 dB, worst deg / 5 deg)
//! rates  = crate::aircraft::rates::sample_rates(poles of G, poles of H)
//! delay_s = tau + T/2,   T = 1 / autopilot rate
//!          a candidate with a fitted pole beyond POLE_BAND_FACTOR (10) times the band's top is
//!          refused (the structure does not hold the response)
//! choice = among the candidates the design can serve (crate::vehicle::model's checks), the
//!          smallest e; a candidate with fewer parameters wins when its e is within
//!          TIE_FACTOR (1.1) of the smallest. No candidate served: refused, each one's reason.
//! ```
//! Every candidate's fit is kept ([`DerivedModel::candidates`]) and printed by `derive-model`.
//! The derived model's delay is the fitted `tau` (the aircraft's own lags
//! the second-order structure cannot hold) plus the autopilot's hold: a
//! zero-order hold's response is `e^{-s T/2} sinc(w T/2)`, half a sample
//! of delay (K. J. Astrom and B. Wittenmark, *Computer-Controlled
//! Systems*, 3rd ed., 1997, sec. 7.2), which the loop flown at that rate
//! has and the continuous linearisation has not. A JSBSim linearisation
//! has no dead time, and the paper's tuning rules need the overall delay
//! (`theta + sum 1/z`) above zero. Both are in the flown loop (the aircraft
//! and the hold), so a flight of the derived vehicle adds no delay to the
//! command path. `FGLinearization` runs the FCS in trim mode (actuators pass
//! their input), so the command's path to the surface is measured apart
//! with the FCS running ([`crate::aircraft::existing::SurfaceResponse`]: a
//! step after the linearisation, at the trim point it restores) and its first-order lag put in series
//! with `H` before the fit (the c172x's elevator actuator: 60.02 rad/s
//! measured, 60 in its file; its 0.05 rad hysteresis shows as 3 ms of dead
//! time and, a nonlinearity, is not modelled); the lag is recorded as
//! `[aircraft] surface_lag_rad_s`, which the aircraft's linearisation in
//! flight ([`crate::flight::JsbsimPlant::linearisation`]) uses too. The sign is recorded in `[aircraft] command_sign`
//! (see [`super::existing`]): the flown command is `sign * u`.

use num_complex::Complex64;
use serde::Serialize;

use super::existing::{AircraftModelRef, AircraftSpec};
use super::{model, PitchRateModel, VehicleError, VehicleSpec};
use crate::aircraft::existing::{ExistingAircraft, OperatingPoint};
use crate::aircraft::matched::MATCH_TOLERANCE;
use crate::aircraft::rates::{sample_rates, SampleRates};
use crate::aircraft::refine::{band_errors_in, BandPointError};
use crate::aircraft::AircraftError;
use crate::lti::{
    fit_frequency_response_within, logspace, FitBounds, FitWeights, TransferFunction,
};

/// Frequencies the fit uses.
pub const FIT_POINTS: usize = 40;
/// Frequencies the fit error is evaluated at.
pub const ERROR_POINTS: usize = 100;
/// The band's edges relative to the short period's frequency.
pub const BAND_OF_SHORT_PERIOD: (f64, f64) = (0.1, 2.0);
/// The band's lower edge stays this factor above the phugoid.
pub const PHUGOID_CLEARANCE: f64 = 3.0;

/// What the fit may return (module docs): a fitted delay up to 0.2 s (the
/// model class's: an aircraft's FCS lags and surface dead time, plus the
/// autopilot's, beyond which the pitch loop is not one this design serves)
/// and poles damped at least 0.05 (no aircraft's short period is nearer
/// the imaginary axis; without the bound the fit can reach an undamped
/// pair with seconds of delay, which wraps the phase onto the target).
pub const FIT_BOUNDS: FitBounds = FitBounds {
    max_delay_s: 0.2,
    min_damping: 0.05,
};

/// The worst errors of a model against the aircraft over a band.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BandMismatch {
    /// The band, rad/s.
    pub band_rad_s: (f64, f64),
    /// Largest |magnitude error|, dB.
    pub worst_db: f64,
    /// Frequency of the largest magnitude error, rad/s.
    pub worst_db_at_rad_s: f64,
    /// Largest |phase error|, deg.
    pub worst_deg: f64,
    /// Frequency of the largest phase error, rad/s.
    pub worst_deg_at_rad_s: f64,
    /// The errors at each frequency (model / aircraft).
    pub points: Vec<BandPointError>,
}

impl BandMismatch {
    /// The worst errors of `model` (with its delay) against `aircraft` at
    /// [`ERROR_POINTS`] log-spaced frequencies of `band_rad_s`.
    ///
    /// # Errors
    /// A bad band.
    pub fn of(
        model: &TransferFunction,
        aircraft: &TransferFunction,
        band_rad_s: (f64, f64),
    ) -> Result<Self, AircraftError> {
        let points = band_errors_in(model, None, aircraft, band_rad_s, ERROR_POINTS)?;
        let worst = |f: fn(&BandPointError) -> f64| {
            points
                .iter()
                .map(|b| (f(b).abs(), b.omega_rad_s))
                .fold((0.0_f64, f64::NAN), |m, x| if x.0 > m.0 { x } else { m })
        };
        let (worst_db, worst_db_at_rad_s) = worst(|b| b.mag_err_db);
        let (worst_deg, worst_deg_at_rad_s) = worst(|b| b.phase_err_deg);
        Ok(Self {
            band_rad_s,
            worst_db,
            worst_db_at_rad_s,
            worst_deg,
            worst_deg_at_rad_s,
            points,
        })
    }
}

/// A model beside the aircraft's linearisation: the mismatch table (the
/// matched wing's: worst dB/deg over the band, poles, zero).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModelMismatch {
    /// The errors over the band.
    pub band: BandMismatch,
    /// The model's poles, `[re, im]` rad/s.
    pub model_poles: Vec<[f64; 2]>,
    /// The model's zeros, `[re, im]` rad/s.
    pub model_zeros: Vec<[f64; 2]>,
    /// The aircraft's short-period pole (upper half-plane), `[re, im]`.
    pub aircraft_short_period_pole: [f64; 2],
    /// The aircraft's effective short-period zero, rad/s (sign-normalised:
    /// positive is right half-plane).
    pub aircraft_zero_rad_s: f64,
}

/// A structure of the design model the derivation fits (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Structure {
    /// `(b1 s + b0) e^{-tau s} / (s^2 + a1 s + a0)`: the paper's eq. (1).
    SecondOrderWithZero,
    /// `b0 e^{-tau s} / (s + a0)`.
    FirstOrder,
}

impl Structure {
    /// Every structure, in the order they are fitted and printed.
    pub const ALL: [Structure; 2] = [Structure::SecondOrderWithZero, Structure::FirstOrder];

    /// Its name in tables.
    pub fn name(self) -> &'static str {
        match self {
            Structure::SecondOrderWithZero => "second order with zero",
            Structure::FirstOrder => "first order",
        }
    }

    /// Its free parameters (coefficients of a monic denominator, the
    /// numerator's, the delay).
    pub fn parameters(self) -> usize {
        match self {
            Structure::SecondOrderWithZero => 5,
            Structure::FirstOrder => 3,
        }
    }

    /// The fit's starting point for the aircraft's sign-normalised short
    /// period modal part `sp` at `w_sp_rad_s` (module docs).
    fn start(
        self,
        sp: &TransferFunction,
        w_sp_rad_s: f64,
    ) -> Result<TransferFunction, AircraftError> {
        Ok(match self {
            Structure::SecondOrderWithZero => sp.with_delay(0.0)?,
            Structure::FirstOrder => TransferFunction::from_descending(
                &[sp.dc_gain() * w_sp_rad_s],
                &[1.0, w_sp_rad_s],
                0.0,
            )?,
        })
    }
}

/// A fitted pole beyond this factor times the band's top refuses the
/// candidate (module docs).
pub const POLE_BAND_FACTOR: f64 = 10.0;

/// Two candidates whose normalised errors are within this factor count as
/// equal, and the one with fewer parameters is chosen (module docs).
pub const TIE_FACTOR: f64 = 1.1;

/// One structure's fit against the aircraft (module docs).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StructureFit {
    /// The structure.
    pub structure: Structure,
    /// Its fitted numerator, descending, monic denominator (empty when the
    /// fit itself failed).
    pub num_descending: Vec<f64>,
    /// Its fitted denominator, descending, monic.
    pub den_descending: Vec<f64>,
    /// The model's delay: fitted plus the autopilot hold's `T/2`, s.
    pub delay_s: f64,
    /// Worst |magnitude error| over the band, dB (`NaN`: no fit).
    pub worst_db: f64,
    /// Worst |phase error| over the band, deg.
    pub worst_deg: f64,
    /// `max(worst_db / 1 dB, worst_deg / 5 deg)`.
    pub normalised_error: f64,
    /// Why the design cannot serve it (`None`: it can).
    pub refused: Option<String>,
}

/// The derived design model.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DerivedModel {
    /// The structure chosen (module docs: the rule).
    pub structure: Structure,
    /// Every structure's fit, in [`Structure::ALL`]'s order.
    pub candidates: Vec<StructureFit>,
    /// The model in the vehicle file's form (validated by [`model`]'s
    /// checks), its band the fit band.
    pub model: PitchRateModel,
    /// The fitted delay, s (the aircraft's own lags).
    pub fit_delay_s: f64,
    /// The autopilot hold's half sample `T/2`, s, added to the fitted
    /// delay in [`Self::model`] (module docs).
    pub hold_delay_s: f64,
    /// +1, or -1 when the aircraft's gain was negated (module docs).
    pub command_sign: f64,
    /// The fit error (the fitted model, its fitted delay, against the
    /// aircraft) and the model's poles and zeros.
    pub fit: ModelMismatch,
    /// The cost of the fit at its start and end (weighted squares).
    pub fit_cost: (f64, f64),
    /// The two rates.
    pub rates: SampleRates,
}

/// The aircraft at the vehicle's condition and the model derived from it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Derivation {
    /// The trim and linearisation.
    pub operating_point: OperatingPoint,
    /// The derived model.
    pub derived: DerivedModel,
    /// `[model]` beside `[aircraft]`, when the vehicle gives one.
    pub given_model: Option<ModelMismatch>,
}

fn pairs(z: &[Complex64]) -> Vec<[f64; 2]> {
    z.iter().map(|p| [p.re, p.im]).collect()
}

/// The band of the rule (module docs) for a pitch model.
///
/// # Errors
/// [`AircraftError::Invalid`] when the phugoid leaves less than an octave.
pub fn fit_band_rad_s(w_sp_rad_s: f64, w_ph_rad_s: f64) -> Result<(f64, f64), AircraftError> {
    let hi = BAND_OF_SHORT_PERIOD.1 * w_sp_rad_s;
    let mut lo = BAND_OF_SHORT_PERIOD.0 * w_sp_rad_s;
    if w_ph_rad_s.is_finite() {
        lo = lo.max(PHUGOID_CLEARANCE * w_ph_rad_s);
    }
    if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && hi >= 2.0 * lo) {
        return Err(AircraftError::Invalid(format!(
            "no band for the fit: short period {w_sp_rad_s:.3} rad/s, phugoid {w_ph_rad_s:.3} \
             rad/s leave {lo:.3}..{hi:.3} rad/s (less than an octave)"
        )));
    }
    Ok((lo, hi))
}

fn mismatch(
    model: &TransferFunction,
    op: &OperatingPoint,
    sign: f64,
    band_rad_s: (f64, f64),
) -> Result<ModelMismatch, AircraftError> {
    let aircraft = op.pitch.full.scale(sign);
    let p = op.pitch.short_period_poles[0];
    Ok(ModelMismatch {
        band: BandMismatch::of(model, &aircraft, band_rad_s)?,
        model_poles: pairs(&model.poles()?),
        model_zeros: pairs(&model.zeros()?),
        aircraft_short_period_pole: [p.re, p.im],
        aircraft_zero_rad_s: op.pitch.zero_rad_s,
    })
}

/// Reduces an operating point's pitch model to the design model (module
/// docs): every structure fitted, the choice by the rule.
///
/// # Errors
/// [`AircraftError::Invalid`] when no band fits or no candidate passes the
/// vehicle's checks (with each one's reason); toolbox errors.
pub fn reduce(op: &OperatingPoint) -> Result<DerivedModel, AircraftError> {
    let pm = &op.pitch;
    let command_sign = if pm.gain < 0.0 { -1.0 } else { 1.0 };
    let band = fit_band_rad_s(pm.omega_sp_rad_s, pm.omega_ph_rad_s)?;
    let target_tf = pm.full.scale(command_sign);
    let w = logspace(band.0, band.1, FIT_POINTS)?;
    let target: Vec<Complex64> = w
        .iter()
        .map(|&w| target_tf.eval(Complex64::new(0.0, w)))
        .collect();
    let sp = pm.short_period.scale(command_sign);
    let mut candidates = Vec::with_capacity(Structure::ALL.len());
    let mut derived: Vec<Option<DerivedModel>> = Vec::with_capacity(Structure::ALL.len());
    for structure in Structure::ALL {
        let fitted = structure.start(&sp, pm.omega_sp_rad_s).and_then(|start| {
            fit_structure(structure, op, command_sign, band, &w, &target, &start)
        });
        match fitted {
            Ok((row, d)) => {
                candidates.push(row);
                derived.push(d);
            }
            Err(e) => {
                derived.push(None);
                candidates.push(StructureFit {
                    structure,
                    num_descending: Vec::new(),
                    den_descending: Vec::new(),
                    delay_s: f64::NAN,
                    worst_db: f64::NAN,
                    worst_deg: f64::NAN,
                    normalised_error: f64::NAN,
                    refused: Some(format!("the fit failed: {e}")),
                });
            }
        }
    }
    match choose(&candidates).and_then(|i| derived[i].take()) {
        Some(mut d) => {
            d.candidates = candidates;
            Ok(d)
        }
        None => Err(AircraftError::Invalid(format!(
            "no structure of the design model is one the design can serve: {}",
            candidates
                .iter()
                .map(|c| format!(
                    "{}: {}",
                    c.structure.name(),
                    c.refused.as_deref().unwrap_or("served")
                ))
                .collect::<Vec<_>>()
                .join("; ")
        ))),
    }
}

/// The candidate the rule chooses (module docs): among those served (no
/// refusal, a finite error), the smallest normalised error, and of those
/// within [`TIE_FACTOR`] of it the fewest parameters (the first of equals).
/// `None` when none is served.
pub fn choose(candidates: &[StructureFit]) -> Option<usize> {
    let served = |c: &&StructureFit| c.refused.is_none() && c.normalised_error.is_finite();
    let best = candidates
        .iter()
        .filter(served)
        .map(|c| c.normalised_error)
        .fold(f64::INFINITY, f64::min);
    candidates
        .iter()
        .enumerate()
        .filter(|(_, c)| served(c) && c.normalised_error <= TIE_FACTOR * best)
        .min_by_key(|(_, c)| c.structure.parameters())
        .map(|(i, _)| i)
}

/// The normalised band error `max(dB / 1 dB, deg / 5 deg)` (module docs).
fn normalised(b: &BandMismatch) -> f64 {
    (b.worst_db / MATCH_TOLERANCE.mag_db).max(b.worst_deg / MATCH_TOLERANCE.phase_deg)
}

/// One structure fitted from `start`: its row of the candidates' table,
/// and the derived model when the design can serve it.
#[allow(clippy::too_many_arguments)]
fn fit_structure(
    structure: Structure,
    op: &OperatingPoint,
    command_sign: f64,
    band: (f64, f64),
    w: &[f64],
    target: &[Complex64],
    start: &TransferFunction,
) -> Result<(StructureFit, Option<DerivedModel>), AircraftError> {
    let weights = FitWeights {
        mag_db: MATCH_TOLERANCE.mag_db,
        phase_deg: MATCH_TOLERANCE.phase_deg,
    };
    let fit = fit_frequency_response_within(w, target, start, true, weights, FIT_BOUNDS)?;
    // The vehicle file's form: monic denominator, descending.
    let g = fit.model;
    let lead = g.den().leading_coeff();
    let num: Vec<f64> = g
        .num()
        .coeffs_descending()
        .iter()
        .map(|c| c / lead)
        .collect();
    let den: Vec<f64> = g
        .den()
        .coeffs_descending()
        .iter()
        .map(|c| c / lead)
        .collect();
    let fitted = TransferFunction::from_descending(&num, &den, g.delay_s())?;
    let mismatch = mismatch(&fitted, op, command_sign, band)?;
    let mut row = StructureFit {
        structure,
        num_descending: num.clone(),
        den_descending: den.clone(),
        delay_s: f64::NAN,
        worst_db: mismatch.band.worst_db,
        worst_deg: mismatch.band.worst_deg,
        normalised_error: normalised(&mismatch.band),
        refused: None,
    };
    // A pole the fit pushed far past the band is no mode of the aircraft's
    // response: the structure does not hold it (a first-order lag whose
    // pole runs off is a gain with a delay).
    let poles = fitted.poles()?;
    let fastest = poles.iter().fold(0.0_f64, |m, p| m.max(p.norm()));
    if fastest.is_nan() || fastest > POLE_BAND_FACTOR * band.1 {
        row.refused = Some(format!(
            "the fit moved a pole to {fastest:.1} rad/s, past {POLE_BAND_FACTOR} times the band's \
             top ({:.2} rad/s): the structure does not hold the response",
            band.1
        ));
        return Ok((row, None));
    }
    let rates = sample_rates(&poles, &op.pitch.full.poles()?)?;
    let hold_delay_s = 0.5 / rates.autopilot_hz;
    let delay_s = g.delay_s() + hold_delay_s;
    let built = model::build(&num, &den, delay_s, Some([band.0, band.1])).map_err(|f| {
        format!(
            "the derived model {num:?}/{den:?} e^-{delay_s:.4}s is one the design cannot serve{}: {}",
            f.field.map(|f| format!(" ({f})")).unwrap_or_default(),
            f.reason
        )
    });
    row.delay_s = delay_s;
    row.refused = built.as_ref().err().cloned();
    let derived = built.ok().map(|model| DerivedModel {
        structure,
        candidates: Vec::new(),
        fit: mismatch,
        model,
        fit_delay_s: fitted.delay_s(),
        hold_delay_s,
        command_sign,
        fit_cost: (fit.initial_cost, fit.cost),
        rates,
    });
    Ok((row, derived))
}

impl AircraftSpec {
    /// The existing aircraft of this table, wrapped for the vehicle.
    fn located(&self, origin: &str) -> Result<ExistingAircraft, VehicleError> {
        self.existing().map_err(|e| self.wrap(origin, e))
    }

    fn wrap(&self, origin: &str, e: AircraftError) -> VehicleError {
        VehicleError::Existing {
            origin: origin.to_owned(),
            model: self.model_name().to_owned(),
            source: Box::new(e),
        }
    }
}

/// Trims and linearises the vehicle's `[aircraft]` at its `[flight]` speed
/// and altitude, derives the design model, and, when the vehicle also gives
/// `[model]`, its mismatch with the aircraft over the model's band (the
/// model's sign taken as `[aircraft] command_sign`).
///
/// # Errors
/// [`VehicleError::Field`] for a vehicle without `[aircraft]`;
/// [`VehicleError::Existing`] for the catalogue, an unknown model (with
/// the close names), a missing pitch command property, a failed trim
/// (naming the speed), no pitch response, or a derived model the design
/// cannot serve.
pub fn derive(spec: &VehicleSpec) -> Result<Derivation, VehicleError> {
    let origin = spec.origin.as_str();
    let Some(a) = &spec.aircraft else {
        return Err(VehicleError::Field {
            origin: origin.to_owned(),
            field: "aircraft".into(),
            reason: "a model is derived from [aircraft] (an existing JSBSim model); this vehicle \
                     has none"
                .into(),
        });
    };
    let existing = a.located(origin)?;
    let f = &spec.flight;
    let op = existing
        .operating_point(f.speed_m_s, f.altitude_m, f.envelope_m_s)
        .map_err(|e| a.wrap(origin, e))?;
    let derived = reduce(&op).map_err(|e| a.wrap(origin, e))?;
    let given_model = match &spec.model {
        None => None,
        Some(m) => Some(
            mismatch(m.transfer_function(), &op, a.command_sign, m.band_rad_s())
                .map_err(|e| a.wrap(origin, e))?,
        ),
    };
    Ok(Derivation {
        operating_point: op,
        derived,
        given_model,
    })
}

/// A TOML float that reads back to the same value.
pub(crate) fn toml_float(v: f64) -> String {
    num(v)
}

/// A TOML array of floats that reads back to the same values.
pub(crate) fn toml_list(v: &[f64]) -> String {
    list(v)
}

/// A TOML basic string.
pub(crate) fn toml_string(s: &str) -> String {
    quoted(s)
}

/// A TOML float that reads back to the same value.
fn num(v: f64) -> String {
    let s = format!("{v:?}");
    if s.contains(['.', 'e', 'E']) || s.contains("inf") || s.contains("NaN") {
        s
    } else {
        format!("{s}.0")
    }
}

fn list(v: &[f64]) -> String {
    format!(
        "[{}]",
        v.iter().map(|x| num(*x)).collect::<Vec<_>>().join(", ")
    )
}

fn quoted(s: &str) -> String {
    toml::Value::String(s.to_owned()).to_string()
}

/// The vehicle file of `spec` with the derived `[model]`, the sign and the
/// rates in `[aircraft]`, and the trim and fit error as comments: a file
/// the user can keep and edit ([`super::Vehicle::from_toml`] reads it).
pub fn derived_vehicle_toml(spec: &VehicleSpec, d: &Derivation) -> String {
    derived_vehicle_toml_at(spec, d, None)
}

/// [`derived_vehicle_toml`] with the integration rate chosen by another
/// rule than the derivation's (`integration`: the rate, Hz, and the
/// comment lines that say how it was chosen, written above `[aircraft]`;
/// `derive-model`'s margins convergence, [`crate::campaign::convergence`]).
pub fn derived_vehicle_toml_at(
    spec: &VehicleSpec,
    d: &Derivation,
    integration: Option<(f64, &[String])>,
) -> String {
    let m = &d.derived.model;
    let op = &d.operating_point;
    let t = &op.trim;
    let fit = &d.derived.fit.band;
    let r = &d.derived.rates;
    let mut s = String::new();
    s.push_str(&format!(
        "# Derived by `imcpitch derive-model` from {} (JSBSim model {}).\n\
         # Trim at {:.3} m/s, {:.1} m: {}, alpha {:.3} deg, pitch trim {:+.4}, throttle {:.4},\n\
         #   largest residual {:.2e}.\n\
         # [model]: q / ({} * {}) fitted over {:.3}..{:.3} rad/s: worst {:.3} dB, {:.3} deg;\n\
         #   structure {} (of {}).\n\
         # delay_s = fitted {:.5} s + the autopilot hold's T/2 {:.5} s (the flight adds none).\n\
         # Rates: JSBSim {} Hz, autopilot {} Hz (fastest design pole {:.2} rad/s,\n\
         #   fastest aircraft mode {:.2} rad/s).\n",
        spec.origin,
        op.model,
        t.speed_m_s,
        op.altitude_m,
        t.method,
        t.alpha_rad.to_degrees(),
        t.elevon_norm,
        t.throttle_norm,
        t.max_residual,
        num(d.derived.command_sign),
        op.pitch_command,
        fit.band_rad_s.0,
        fit.band_rad_s.1,
        fit.worst_db,
        fit.worst_deg,
        d.derived.structure.name(),
        d.derived
            .candidates
            .iter()
            .map(|c| format!("{}: e {:.3}", c.structure.name(), c.normalised_error))
            .collect::<Vec<_>>()
            .join(", "),
        d.derived.fit_delay_s,
        d.derived.hold_delay_s,
        r.integration_hz,
        r.autopilot_hz,
        r.design_pole_rad_s,
        r.aircraft_pole_rad_s,
    ));
    s.push_str(&format!("name = {}\n\n[model]\n", quoted(&spec.name)));
    s.push_str(&format!("num = {}\n", list(m.num_descending())));
    s.push_str(&format!("den = {}\n", list(m.den_descending())));
    s.push_str(&format!("delay_s = {}\n", num(m.delay_s())));
    let (b0, b1) = m.band_rad_s();
    s.push_str(&format!("band_rad_s = {}\n\n[flight]\n", list(&[b0, b1])));
    let f = &spec.flight;
    s.push_str(&format!("speed_m_s = {}\n", num(f.speed_m_s)));
    s.push_str(&format!(
        "envelope_m_s = {}\n",
        list(&[f.envelope_m_s.0, f.envelope_m_s.1])
    ));
    s.push_str(&format!("altitude_m = {}\n\n", num(f.altitude_m)));
    if let Some((_, lines)) = integration {
        for l in lines {
            s.push_str(&format!("# {l}\n"));
        }
    }
    s.push_str("[aircraft]\n");
    if let Some(a) = &spec.aircraft {
        match &a.source {
            AircraftModelRef::Catalogue { name } => {
                s.push_str(&format!("jsbsim = {}\n", quoted(name)));
            }
            AircraftModelRef::User { root, model } => {
                let root = std::path::absolute(root).unwrap_or_else(|_| root.clone());
                s.push_str(&format!("root = {}\n", quoted(&root.display().to_string())));
                s.push_str(&format!("model = {}\n", quoted(model)));
            }
        }
        s.push_str(&format!("pitch_command = {}\n", quoted(&a.pitch_command)));
    }
    s.push_str(&format!("command_sign = {}\n", num(d.derived.command_sign)));
    let integration_hz = integration.map_or(r.integration_hz, |(hz, _)| hz);
    s.push_str(&format!("integration_hz = {}\n", num(integration_hz)));
    s.push_str(&format!("autopilot_hz = {}\n", num(r.autopilot_hz)));
    if let Some(c) = op.surface.and_then(|x| x.lag_rad_s) {
        s.push_str(&format!("surface_lag_rad_s = {}\n", num(c)));
    }
    if let Some(h) = op.surface.map(|x| x.hysteresis_norm).filter(|h| *h > 0.0) {
        s.push_str(&format!("surface_hysteresis_norm = {}\n", num(h)));
    }
    if let Some((lo, hi)) = op.surface.map(|x| x.range_norm) {
        s.push_str(&format!(
            "surface_range_norm = [{}, {}]\n",
            num(lo),
            num(hi)
        ));
    }
    let given: Vec<String> = spec
        .design
        .fields()
        .iter()
        .filter_map(|(n, v)| v.map(|v| format!("{n} = {}\n", num(v))))
        .collect();
    if !given.is_empty() {
        s.push_str("\n[design]\n");
        s.push_str(&given.concat());
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_band_is_the_papers_proportion_clear_of_the_phugoid() {
        // The paper: 20.4 rad/s short period, 2-40 rad/s band.
        let (lo, hi) = fit_band_rad_s(20.4, f64::NAN).unwrap();
        assert_eq!((lo, hi), (0.1 * 20.4, 2.0 * 20.4));
        // A phugoid at 0.74 rad/s lifts the lower edge to 3 x 0.74.
        let (lo, _) = fit_band_rad_s(20.4, 0.74).unwrap();
        assert!((lo - 2.22).abs() < 1e-12, "{lo}");
        // A phugoid within a factor 6 of the short period leaves no octave.
        assert!(fit_band_rad_s(4.0, 1.5).is_err());
        assert!(fit_band_rad_s(f64::NAN, 0.1).is_err());
    }

    #[test]
    fn toml_numbers_read_back_exactly() {
        for v in [1.0, -1.0, 0.1, 34.07893404781441, 1e-7, 2.5e21, 0.0] {
            let text = format!("x = {}", num(v));
            let t: toml::Table = toml::from_str(&text).unwrap();
            assert_eq!(t["x"].as_float(), Some(v), "{text}");
        }
        assert_eq!(list(&[1.0, 2.5]), "[1.0, 2.5]");
        for v in ["c172x", "a\"b", "C:\\planes\\my dir", "it's"] {
            let t: toml::Table = toml::from_str(&format!("x = {}", quoted(v))).unwrap();
            assert_eq!(t["x"].as_str(), Some(v));
        }
    }

    #[test]
    fn the_mismatch_of_a_model_with_itself_is_zero_and_a_delay_shows_as_phase() {
        let g = TransferFunction::from_descending(&[8.0, 34.0], &[1.0, 8.4, 38.6], 0.0).unwrap();
        let m = BandMismatch::of(&g, &g, (0.5, 12.0)).unwrap();
        assert!(m.worst_db < 1e-12 && m.worst_deg < 1e-12, "{m:?}");
        // 10 ms of delay: 12 rad/s x 0.01 s = 6.875 deg at the top of the band.
        let d = g.with_delay(0.01).unwrap();
        let m = BandMismatch::of(&d, &g, (0.5, 12.0)).unwrap();
        assert!((m.worst_deg - 0.12_f64.to_degrees()).abs() < 1e-9, "{m:?}");
        assert!((m.worst_deg_at_rad_s - 12.0).abs() < 1e-9, "{m:?}");
        assert!(m.worst_db < 1e-12);
    }
}

#[cfg(test)]
mod structure_tests {
    use super::*;

    fn fit(structure: Structure, e: f64, refused: Option<&str>) -> StructureFit {
        StructureFit {
            structure,
            num_descending: vec![1.0],
            den_descending: vec![1.0, 1.0],
            delay_s: 0.01,
            worst_db: e,
            worst_deg: 0.0,
            normalised_error: e,
            refused: refused.map(str::to_owned),
        }
    }

    #[test]
    fn the_rule_takes_the_smallest_error_and_the_fewer_parameters_on_a_tie() {
        use Structure::{FirstOrder as F, SecondOrderWithZero as S};
        // Clearly better: the second order.
        assert_eq!(choose(&[fit(S, 0.2, None), fit(F, 3.0, None)]), Some(0));
        // Within 10 %: the first order (3 parameters against 5).
        assert_eq!(choose(&[fit(S, 0.50, None), fit(F, 0.549, None)]), Some(1));
        assert_eq!(choose(&[fit(S, 0.50, None), fit(F, 0.551, None)]), Some(0));
        // The first order better outright.
        assert_eq!(choose(&[fit(S, 2.0, None), fit(F, 0.4, None)]), Some(1));
        // A refused or failed candidate never wins, whatever its error.
        assert_eq!(
            choose(&[fit(S, 0.1, Some("a complex RHP zero")), fit(F, 4.0, None)]),
            Some(1)
        );
        assert_eq!(
            choose(&[fit(S, f64::NAN, None), fit(F, 4.0, None)]),
            Some(1)
        );
        // None served.
        assert_eq!(
            choose(&[fit(S, 0.1, Some("x")), fit(F, 0.1, Some("y"))]),
            None
        );
        assert_eq!(choose(&[]), None);
    }
}
