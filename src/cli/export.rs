//! The JSON files `trim --out` and `linearize --out` write: the trim point,
//! and the linearisation at it (the state-space matrices with the names
//! and SI units of their states, inputs and outputs, the pitch-command
//! transfer function in the vehicle file's form, and its modes). Their
//! schemas are `docs/schemas/trim.schema.json` and
//! `docs/schemas/linearization.schema.json`. Coefficients are in
//! descending powers of `s`, as in vehicle files; a number that is not
//! defined is `null`.

use imcpitch::aircraft::{PitchModel, TrimPoint};
use imcpitch::fdm::Linearization;
use imcpitch::lti::TransferFunction;
use serde::Serialize;

/// What a file of this program is (`kind`) and who wrote it.
#[derive(Debug, Serialize)]
pub struct Header {
    /// The file's kind (`imcpitch-trim`, `imcpitch-linearization`).
    pub kind: &'static str,
    /// The program's version, git revision and source hash.
    pub program: &'static str,
    /// The vehicle's name.
    pub vehicle: String,
    /// The plant (`identified`, `physical`, `aircraft`).
    pub plant: String,
    /// The JSBSim model flown.
    pub model: String,
    /// Altitude, m above sea level.
    pub altitude_m: f64,
}

/// A trim point.
#[derive(Debug, Serialize)]
pub struct TrimJson {
    /// True airspeed, m/s.
    pub speed_m_s: f64,
    /// Flight-path angle, rad.
    pub gamma_rad: f64,
    /// Angle of attack, rad.
    pub alpha_rad: f64,
    /// Pitch attitude, rad.
    pub theta_rad: f64,
    /// The pitch trim (`fcs/pitch-trim-cmd-norm`), normalised.
    pub pitch_trim_norm: f64,
    /// The pitch command property the autopilot drives about the trim.
    pub pitch_command: String,
    /// Throttle of every engine, normalised.
    pub throttle_norm: f64,
    /// Aileron command, normalised (0 for a symmetric trim).
    pub aileron_norm: f64,
    /// Rudder command, normalised.
    pub rudder_norm: f64,
    /// Bank angle, rad.
    pub phi_rad: f64,
    /// The residual body accelerations: u', v', w' in m/s^2, p', q', r' in
    /// rad/s^2.
    pub residuals: Residuals,
    /// The largest residual.
    pub max_residual: f64,
    /// `jsbsim-trim`, `jsbsim-then-newton` or `newton`.
    pub method: &'static str,
    /// Newton iterations.
    pub iterations: usize,
    /// `gamma_rad` was solved for: a steady glide (the model has no engine;
    /// `throttle_norm` is 0), or the flight path at full throttle where no
    /// throttle holds the speed level (`throttle_norm` is 1).
    pub glide: bool,
}

/// Residual body accelerations of a trim.
#[derive(Debug, Serialize)]
pub struct Residuals {
    /// m/s^2.
    pub udot_m_s2: f64,
    /// m/s^2.
    pub vdot_m_s2: f64,
    /// m/s^2.
    pub wdot_m_s2: f64,
    /// rad/s^2.
    pub pdot_rad_s2: f64,
    /// rad/s^2.
    pub qdot_rad_s2: f64,
    /// rad/s^2.
    pub rdot_rad_s2: f64,
}

impl TrimJson {
    /// The trim point `t`, its pitch command property `command`.
    pub fn of(t: &TrimPoint, command: &str) -> Self {
        let r = t.residuals;
        TrimJson {
            speed_m_s: t.speed_m_s,
            gamma_rad: t.gamma_rad,
            alpha_rad: t.alpha_rad,
            theta_rad: t.theta_rad,
            pitch_trim_norm: t.elevon_norm,
            pitch_command: command.to_string(),
            throttle_norm: t.throttle_norm,
            aileron_norm: t.lateral.aileron_norm,
            rudder_norm: t.lateral.rudder_norm,
            phi_rad: t.lateral.phi_rad,
            residuals: Residuals {
                udot_m_s2: r.udot_m_s2,
                vdot_m_s2: r.vdot_m_s2,
                wdot_m_s2: r.wdot_m_s2,
                pdot_rad_s2: r.pdot_rad_s2,
                qdot_rad_s2: r.qdot_rad_s2,
                rdot_rad_s2: r.rdot_rad_s2,
            },
            max_residual: t.max_residual,
            method: t.method.id(),
            iterations: t.iterations,
            glide: t.glide,
        }
    }
}

/// `trim --out FILE.json`.
#[derive(Debug, Serialize)]
pub struct TrimFile {
    /// Kind and origin.
    #[serde(flatten)]
    pub header: Header,
    /// The trim point.
    pub trim: TrimJson,
}

/// A signal of the state-space model: name and SI unit.
#[derive(Debug, Serialize)]
pub struct Signal {
    /// JSBSim's name (`Vt`, `Alpha`, `DeCmd`, ...).
    pub name: String,
    /// SI unit (`m/s`, `rad`, `1` for a normalised command).
    pub unit: String,
}

/// JSBSim's linearisation (`FGLinearization`) at the trim, in SI.
#[derive(Debug, Serialize)]
pub struct LinearisationExport {
    /// `dx/dt = A x + B u, y = C x + D u` about the operating point.
    pub form: &'static str,
    /// States, in the matrices' order.
    pub states: Vec<Signal>,
    /// Inputs.
    pub inputs: Vec<Signal>,
    /// Outputs.
    pub outputs: Vec<Signal>,
    /// A, row by row.
    pub a: Vec<Vec<f64>>,
    /// B, row by row.
    pub b: Vec<Vec<f64>>,
    /// C, row by row.
    pub c: Vec<Vec<f64>>,
    /// D, row by row.
    pub d: Vec<Vec<f64>>,
    /// The operating point's state.
    pub x0: Vec<f64>,
    /// Its input.
    pub u0: Vec<f64>,
    /// Its output.
    pub y0: Vec<f64>,
}

fn rows(m: &nalgebra::DMatrix<f64>) -> Vec<Vec<f64>> {
    (0..m.nrows())
        .map(|i| m.row(i).iter().copied().collect())
        .collect()
}

fn signals(names: &[String], units: &[String]) -> Vec<Signal> {
    names
        .iter()
        .zip(units)
        .map(|(n, u)| Signal {
            name: n.clone(),
            unit: if u.is_empty() { "1".into() } else { u.clone() },
        })
        .collect()
}

impl LinearisationExport {
    /// From JSBSim's linearisation.
    pub fn of(l: &Linearization) -> Self {
        LinearisationExport {
            form: "dx/dt = A x + B u, y = C x + D u (deviations from x0, u0, y0; SI units)",
            states: signals(&l.state_names, &l.state_units),
            inputs: signals(&l.input_names, &l.input_units),
            outputs: signals(&l.output_names, &l.output_units),
            a: rows(&l.a),
            b: rows(&l.b),
            c: rows(&l.c),
            d: rows(&l.d),
            x0: l.x0.iter().copied().collect(),
            u0: l.u0.iter().copied().collect(),
            y0: l.y0.iter().copied().collect(),
        }
    }
}

/// A transfer function in the vehicle file's form.
#[derive(Debug, Serialize)]
pub struct TfJson {
    /// What it maps (`q / fcs/elevator-cmd-norm, rad/s per unit command`).
    pub signal: String,
    /// Numerator, descending powers of `s` (as `[model] num`).
    pub num: Vec<f64>,
    /// Denominator, descending powers of `s`, monic (as `[model] den`).
    pub den: Vec<f64>,
    /// Dead time, s (as `[model] delay_s`).
    pub delay_s: f64,
    /// The time-constant form, 4 significant digits.
    pub time_constant_form: String,
}

impl TfJson {
    /// `g` as the vehicle file writes a model: descending powers, the
    /// denominator monic (leading coefficient 1).
    pub fn of(signal: String, g: &TransferFunction) -> Self {
        let lead = g.den().leading_coeff();
        let desc = |c: &[f64]| c.iter().rev().map(|v| v / lead).collect::<Vec<_>>();
        TfJson {
            signal,
            num: desc(g.num().coeffs()),
            den: desc(g.den().coeffs()),
            delay_s: g.delay_s(),
            time_constant_form: g.time_constant_form(),
        }
    }
}

/// The pitch model's modes.
#[derive(Debug, Serialize)]
pub struct Modes {
    /// Short-period natural frequency, rad/s.
    pub omega_sp_rad_s: f64,
    /// Short-period damping ratio.
    pub zeta_sp: f64,
    /// The short period's effective zero, rad/s (positive: right
    /// half-plane).
    pub zero_rad_s: f64,
    /// DC gain of the short-period part, rad/s per unit command.
    pub gain: f64,
    /// Phugoid natural frequency, rad/s (`null`: not oscillatory).
    pub omega_ph_rad_s: f64,
    /// Phugoid damping ratio (`null`: not oscillatory).
    pub zeta_ph: f64,
}

impl Modes {
    /// Of a pitch model.
    pub fn of(m: &PitchModel) -> Self {
        Modes {
            omega_sp_rad_s: m.omega_sp_rad_s,
            zeta_sp: m.zeta_sp,
            zero_rad_s: m.zero_rad_s,
            gain: m.gain,
            omega_ph_rad_s: m.omega_ph_rad_s,
            zeta_ph: m.zeta_ph,
        }
    }
}

/// `linearize --out FILE.json`.
#[derive(Debug, Serialize)]
pub struct LinearizationFile {
    /// Kind and origin.
    #[serde(flatten)]
    pub header: Header,
    /// The trim point linearised about.
    pub trim: TrimJson,
    /// JSBSim's full linearisation there.
    pub state_space: LinearisationExport,
    /// The pitch command to q of the full longitudinal model (in the
    /// vehicle file's form; the command-path lag of the hypothesis or the
    /// FCS included where there is one).
    pub pitch_transfer_function: TfJson,
    /// Its short-period part.
    pub short_period: TfJson,
    /// Its modes.
    pub modes: Modes,
}
