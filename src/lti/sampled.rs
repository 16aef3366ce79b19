//! The sampled-data loop as it is flown: a continuous plant behind a
//! zero-order hold at the plant step `dt`, its command delay line, a loop
//! break (gain and extra delay) and a discrete controller at the autopilot
//! period `T = R dt`; its exact one-period transition (monodromy) matrix,
//! the eigenvalue stability boundary in gain and delay, and the loop's
//! frequency response.
//!
//! # Signal flow (one controller period, `R` plant steps)
//! ```text
//! y[k] = (theta, q)(kT) ─► controller ─► u_c[k] (held over [kT, (k+1)T))
//!   per plant step j:  e[j] = (1 - f_x) u_c(j - N_x) + f_x u_c(j - N_x - 1)    extra delay (step average)
//!                      u_p[j] = k e[j]                                          loop-break gain
//!                      x[j+1] = Phi x[j] + G0 u_p[j - N_d] + G1 u_p[j - N_d - 1]  command delay + plant
//! ```
//! `N + f` is a delay in plant steps. The command delay's fractional step
//! is either the step average of [`FractionalDelay::StepAverage`] (the
//! JSBSim plant's delay line: `G0 = (1 - f) Gamma(dt)`, `G1 = f Gamma(dt)`)
//! or the exact modified-z form of [`FractionalDelay::ExactZoh`] (the linear
//! plant's [`super::DiscreteBlock`]: `G0 = Gamma(dt - f dt)`,
//! `G1 = Phi(dt - f dt) Gamma(f dt)`); the extra delay of the loop break is
//! always a step-average line.
//!
//! # Lifting
//! Every delayed input at step `j = kR + i` is a held controller output
//! `u_c[k - m]`, `m = ceil((S + s - i) / R)` (`S = N_x + N_d`, `s = 0, 1, 2`),
//! so over one period
//! ```text
//! x[k+1] = Phi^R x[k] + k sum_{m=0}^{M} W_m u_c[k-m],   W_m = sum_{i,s: m(i,s)=m} Phi^{R-1-i} c_s
//! c_0 = (1 - f_x) G0,  c_1 = f_x G0 + (1 - f_x) G1,  c_2 = f_x G1
//! ```
//! and with the controller `x_c[k+1] = A_c x_c + B_c y`, `u_c = C_c x_c + D_c y`,
//! `y = C_p x`, the closed loop is the LTI recursion `z[k+1] = Psi z[k]` on
//! `z = (x_c, x, u_c[k-1], ..., u_c[k-M])`. `Psi` is the monodromy matrix of
//! the periodic (period `T`) sampled-data loop: the loop is asymptotically
//! stable iff every eigenvalue of `Psi` lies inside the unit circle.
//!
//! # Margins
//! A margin is the smallest perturbation that **adds** an unstable
//! eigenvalue (`|mu| > 1 + 1e-9`) to the nominal loop: the nominal loop may
//! carry a slow real unstable mode (a speed divergence at trim throttle),
//! which is reported as a drift ([`LoopStability::drift_per_s`]) and does
//! not hide the pitch loop's boundary. Gain margins are searched on a
//! log grid of the loop-break gain, the delay margin on a grid of the extra
//! delay (half a controller period), each first crossing then refined to
//! a bracket of 1e-7 of the grid step (regula falsi on the crossing
//! eigenvalue's modulus, safeguarded by bisection: about 5 eigenvalue
//! solves; the eigenvalues' own rounding moves the crossing by about
//! 1e-11 s and 5e-9 dB on the paper's loop, so a tighter bracket only
//! chases it). Stability is not assumed monotonic beyond the first
//! crossing.
//!
//! # Loops that differ only in their command delay share their solves
//! The loop at command delay `d` and extra delay `x` is the loop at total
//! delay `d + x`: the lifted plant's input weights depend on the whole plant
//! steps `n_d + n_x` and the extra delay's fraction alone. A campaign flies
//! the same linearisation at several command delays (the default grid:
//! seven per speed), whose delay-margin scans visit the same totals (the
//! scan is in steps of half a controller period from each delay, and the
//! delays are whole multiples of it). [`SampledLoop::stability_and_radius`]
//! therefore keeps each result in a process-wide memo under the loop's
//! content without its delay (a SHA-256 of every matrix and step), the
//! total steps, and the bit patterns of the fraction and the gain: an
//! entry is a deterministic function of its key, so a result is the same
//! floats whether it was computed now, by another run or another thread
//! (the delay-margin scans of the six later delays cost no eigenvalue
//! solve). At most [`MEMO_MAX_ENTRIES`] entries (about a hundred bytes
//! each, two generations of [`crate::memo::TwoGenerationMap`]: about 3 MB
//! in all); the older generation is dropped beyond that, which costs a
//! solve, never a result. The default campaign fills about 7,000 entries
//! (about 900 per trim speed, whose seven delays share them); a campaign
//! of random delays shares little across runs and fills it within about
//! 90 runs.
//!
//! # Frequency response
//! Broken at the controller output (`u_c` injected, the controller's output
//! read back), `L(e^{j w T}) = -C(z) P(z)` with
//! `P(z) = C_p (zI - Phi^R)^{-1} sum_m W_m z^{-m}` and
//! `C(z) = C_c (zI - A_c)^{-1} B_c + D_c`: exactly the loop whose gain
//! margin the eigenvalues give (a pure gain at the break), and what a sine
//! injection held over each controller period measures, `-U_c/U_p`.
//! Valid below the Nyquist frequency `pi / T`.
//!
//! ## References
//! - T. Chen and B. Francis, *Optimal Sampled-Data Control Systems*,
//!   Springer, 1995, ch. 8 (lifting of sampled-data systems).
//! - K. J. Astrom and B. Wittenmark, *Computer-Controlled Systems*, 3rd ed.,
//!   1997, secs. 2.3 (ZOH sampling) and 3.2 (stability of the sampled loop).
//! - G. F. Franklin, J. D. Powell, M. Workman, *Digital Control of Dynamic
//!   Systems*, 3rd ed., 1998 (modified z-transform of a fractional delay).

use crate::memo::TwoGenerationMap;
use std::sync::{LazyLock, Mutex};

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;
use serde::Serialize;
use sha2::{Digest, Sha256};

use super::{FreqResponse, LtiError, StateSpace, TransferFunction};

/// A discrete-time, multi-input multi-output state space
/// `x[k+1] = A x[k] + B u[k]`, `y[k] = C x[k] + D u[k]` at sample time `ts_s`.
#[derive(Debug, Clone, PartialEq)]
pub struct DiscreteStateSpace {
    a: DMatrix<f64>,
    b: DMatrix<f64>,
    c: DMatrix<f64>,
    d: DMatrix<f64>,
    ts_s: f64,
}

impl DiscreteStateSpace {
    /// Builds from matrices.
    ///
    /// # Errors
    /// [`LtiError::BadData`] for inconsistent dimensions,
    /// [`LtiError::NonFiniteCoefficient`] for NaN/inf entries,
    /// [`LtiError::InvalidArgument`] for a bad sample time.
    pub fn new(
        a: DMatrix<f64>,
        b: DMatrix<f64>,
        c: DMatrix<f64>,
        d: DMatrix<f64>,
        ts_s: f64,
    ) -> Result<Self, LtiError> {
        super::ss::check_dt("DiscreteStateSpace ts_s", ts_s)?;
        let n = a.nrows();
        if a.ncols() != n
            || b.nrows() != n
            || c.ncols() != n
            || d.nrows() != c.nrows()
            || d.ncols() != b.ncols()
        {
            return Err(LtiError::BadData {
                what: "DiscreteStateSpace::new",
                reason: "A must be n x n, B n x m, C p x n and D p x m",
            });
        }
        for (what, m) in [
            ("discrete state space A", &a),
            ("discrete state space B", &b),
            ("discrete state space C", &c),
            ("discrete state space D", &d),
        ] {
            if !m.is_empty() {
                super::poly::check_finite(what, m.as_slice())?;
            }
        }
        Ok(Self { a, b, c, d, ts_s })
    }

    /// State matrix.
    pub fn a(&self) -> &DMatrix<f64> {
        &self.a
    }
    /// Input matrix.
    pub fn b(&self) -> &DMatrix<f64> {
        &self.b
    }
    /// Output matrix.
    pub fn c(&self) -> &DMatrix<f64> {
        &self.c
    }
    /// Feedthrough.
    pub fn d(&self) -> &DMatrix<f64> {
        &self.d
    }
    /// Sample time, s.
    pub fn ts_s(&self) -> f64 {
        self.ts_s
    }
    /// State dimension.
    pub fn order(&self) -> usize {
        self.a.nrows()
    }

    /// The system restricted to the inputs `cols` (in that order).
    ///
    /// # Errors
    /// [`LtiError::BadData`] for an input index out of range.
    pub fn select_inputs(&self, cols: &[usize]) -> Result<Self, LtiError> {
        if cols.iter().any(|&c| c >= self.b.ncols()) {
            return Err(LtiError::BadData {
                what: "DiscreteStateSpace::select_inputs",
                reason: "input index out of range",
            });
        }
        let b = DMatrix::from_fn(self.order(), cols.len(), |i, j| self.b[(i, cols[j])]);
        let d = DMatrix::from_fn(self.d.nrows(), cols.len(), |i, j| self.d[(i, cols[j])]);
        Self::new(self.a.clone(), b, self.c.clone(), d, self.ts_s)
    }

    /// The system with a delay of `samples` samples (`z^{-samples}`, e.g. a
    /// sensor delay) in front of each input listed in `inputs`, as
    /// shift-register states.
    ///
    /// # Errors
    /// [`LtiError::BadData`] for an input index out of range; as
    /// [`DiscreteStateSpace::new`].
    pub fn with_input_delay(&self, samples: usize, inputs: &[usize]) -> Result<Self, LtiError> {
        if inputs.iter().any(|&i| i >= self.b.ncols()) {
            return Err(LtiError::BadData {
                what: "DiscreteStateSpace::with_input_delay",
                reason: "input index out of range",
            });
        }
        if samples == 0 || inputs.is_empty() {
            return Ok(self.clone());
        }
        let (n, m, p) = (self.order(), self.b.ncols(), self.c.nrows());
        let nd_in = inputs.len();
        // State (x, w_1, ..., w_d), w_s = the delayed inputs u[k - s]
        // (nd_in wide each).
        let nd = n + samples * nd_in;
        let mut a = DMatrix::zeros(nd, nd);
        let mut b = DMatrix::zeros(nd, m);
        let mut c = DMatrix::zeros(p, nd);
        let mut d = self.d.clone();
        a.view_mut((0, 0), (n, n)).copy_from(&self.a);
        c.view_mut((0, 0), (p, n)).copy_from(&self.c);
        let last = n + (samples - 1) * nd_in;
        for (k, &i) in inputs.iter().enumerate() {
            // The delayed input drives the original B and D columns.
            for r in 0..n {
                a[(r, last + k)] = self.b[(r, i)];
            }
            for r in 0..p {
                c[(r, last + k)] = self.d[(r, i)];
                d[(r, i)] = 0.0;
            }
            b[(n + k, i)] = 1.0;
            for s in 1..samples {
                a[(n + s * nd_in + k, n + (s - 1) * nd_in + k)] = 1.0;
            }
        }
        for i in (0..m).filter(|i| !inputs.contains(i)) {
            for r in 0..n {
                b[(r, i)] = self.b[(r, i)];
            }
        }
        Self::new(a, b, c, d, self.ts_s)
    }

    /// The frequency response `C (zI - A)^{-1} B + D` at `z = e^{j w T}`
    /// (`p x m`).
    pub fn freq_response(&self, omega_rad_s: f64) -> DMatrix<Complex64> {
        let z = Complex64::from_polar(1.0, omega_rad_s * self.ts_s);
        let n = self.order();
        let d = self.d.map(Complex64::from);
        if n == 0 {
            return d;
        }
        let m = DMatrix::from_fn(n, n, |i, j| {
            (if i == j { z } else { Complex64::new(0.0, 0.0) }) - self.a[(i, j)]
        });
        let b = self.b.map(Complex64::from);
        let x = m
            .lu()
            .solve(&b)
            .unwrap_or_else(|| DMatrix::from_element(n, b.ncols(), Complex64::new(f64::NAN, 0.0)));
        self.c.map(Complex64::from) * x + d
    }
}

/// How a delay line treats the fractional part of its delay.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum FractionalDelay {
    /// The step average of the delayed staircase (the harness's
    /// `flight::DelayLine`, in front of the JSBSim plant).
    StepAverage,
    /// The exact response of the plant to the shifted staircase
    /// ([`super::DiscreteBlock`], the linear plant).
    ExactZoh,
}

/// A delay split into whole plant steps and a fraction, snapped to a whole
/// step within 1e-9 of one (as the runtimes do).
fn split_steps(delay_s: f64, dt_s: f64) -> (usize, f64) {
    let q = delay_s / dt_s;
    let r = q.round();
    if (q - r).abs() < 1e-9 {
        return (r as usize, 0.0);
    }
    let w = q.floor();
    (w as usize, q - w)
}

/// Stability of one closed loop: its eigenvalues classified.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LoopStability {
    /// Unstable eigenvalues (`|mu| > 1 + 1e-9`), counted with multiplicity.
    pub unstable: usize,
    /// Largest `|mu|` among the oscillatory eigenvalues (complex, or real
    /// negative).
    pub oscillatory_radius: f64,
    /// Frequency of that eigenvalue, `|arg mu| / T`, rad/s.
    pub oscillatory_omega_rad_s: f64,
    /// Its growth rate `ln |mu| / T`, 1/s (negative: decaying).
    pub oscillatory_rate_per_s: f64,
    /// Growth rate of the largest real positive eigenvalue, `ln mu / T`,
    /// 1/s (a non-oscillatory mode: the speed drift, an integrator);
    /// `-inf` if there is none.
    pub drift_per_s: f64,
}

/// The exact margins of the sampled-data loop (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SampledMargins {
    /// The nominal loop's stability.
    pub nominal: LoopStability,
    /// Upper gain margin (dB; `inf` if none up to the searched gain, NaN if
    /// the nominal loop is oscillatory-unstable).
    pub gm_up_db: f64,
    /// Frequency of the eigenvalue crossing the unit circle there, rad/s.
    pub gm_up_omega_rad_s: f64,
    /// Lower gain-reduction margin (dB, negative; `-inf` if none).
    pub gm_low_db: f64,
    /// Frequency of the crossing eigenvalue there, rad/s.
    pub gm_low_omega_rad_s: f64,
    /// Delay margin: extra delay at the loop break (s; `inf` if none up to
    /// the searched delay).
    pub dm_s: f64,
    /// Frequency of the crossing eigenvalue there, rad/s.
    pub dm_omega_rad_s: f64,
    /// Phase margin of `L(e^{jwT})` (deg; smallest in magnitude).
    pub pm_deg: f64,
    /// Its gain crossover, rad/s.
    pub wc_rad_s: f64,
}

/// Search bounds of [`SampledLoop::margins`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SampledSearch {
    /// Largest gain searched (> 1).
    pub gain_max: f64,
    /// Smallest gain searched (in (0, 1)).
    pub gain_min: f64,
    /// Largest extra delay searched, s.
    pub max_extra_delay_s: f64,
}

impl Default for SampledSearch {
    fn default() -> Self {
        Self {
            gain_max: 8.0,
            gain_min: 0.25,
            max_extra_delay_s: 1.5,
        }
    }
}

/// Tolerance on `|mu| - 1` that counts as unstable (a mode on the circle,
/// such as an uncontrollable integrator, is not).
const UNIT_CIRCLE_TOL: f64 = 1e-9;

/// The sampled-data loop (see the module docs).
#[derive(Debug, Clone)]
pub struct SampledLoop {
    ctrl: DiscreteStateSpace,
    /// The controller's reference input column `(B_r, D_r)`, if given.
    reference: Option<(DVector<f64>, f64)>,
    /// `e^{A dt}` of the plant.
    phi: DMatrix<f64>,
    /// `e^{A T}`.
    phi_r: DMatrix<f64>,
    /// Powers `Phi^0 .. Phi^{R-1}`.
    phi_pows: Vec<DMatrix<f64>>,
    g0: DVector<f64>,
    g1: DVector<f64>,
    cp: DMatrix<f64>,
    n_d: usize,
    ratio: usize,
    dt_s: f64,
    /// SHA-256 of everything above but the command delay `n_d` (module
    /// docs: the memo's key).
    fingerprint: [u8; 32],
}

/// The most entries of the stability memo (module docs).
pub const MEMO_MAX_ENTRIES: usize = 16_384;

/// Entries of one generation of the memo.
const MEMO_GENERATION_ENTRIES: usize = MEMO_MAX_ENTRIES / 2;

/// A memo entry's key: the loop's fingerprint, the total plant steps of
/// delay, and the bit patterns of the extra delay's fraction and of the
/// gain, and the rank `k` of the modulus returned.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
struct MemoKey {
    fingerprint: [u8; 32],
    steps: usize,
    fraction_bits: u64,
    gain_bits: u64,
    k: usize,
}

/// The stability memo (module docs).
type Memo = TwoGenerationMap<MemoKey, (LoopStability, f64)>;

static MEMO: LazyLock<Mutex<Memo>> =
    LazyLock::new(|| Mutex::new(Memo::new(MEMO_GENERATION_ENTRIES)));

/// Locks the memo (a panic while it was held leaves no half-written entry:
/// an insertion is one call).
fn memo() -> std::sync::MutexGuard<'static, Memo> {
    MEMO.lock().unwrap_or_else(|e| e.into_inner())
}

/// The SHA-256 of a loop's parts but its command delay.
fn fingerprint(parts: &[&DMatrix<f64>], vectors: &[&DVector<f64>], scalars: &[f64]) -> [u8; 32] {
    let mut h = Sha256::new();
    for m in parts {
        h.update((m.nrows() as u64).to_le_bytes());
        h.update((m.ncols() as u64).to_le_bytes());
        for v in m.iter() {
            h.update(v.to_bits().to_le_bytes());
        }
    }
    for v in vectors {
        h.update((v.len() as u64).to_le_bytes());
        for x in v.iter() {
            h.update(x.to_bits().to_le_bytes());
        }
    }
    for x in scalars {
        h.update(x.to_bits().to_le_bytes());
    }
    h.finalize().into()
}

impl SampledLoop {
    /// The loop of `controller` (inputs `[theta, q]`, output the elevon
    /// command, sample time `T`) around the plant `q_tf` (elevon to pitch
    /// rate, rational and strictly proper; `theta` is its integral) behind a
    /// command delay `delay_s` at the plant step `dt_s` (`T` an integer
    /// multiple of it).
    ///
    /// The plant `[theta; q] = [N / (s D); N / D]` is realised once, in
    /// controllable form on the common denominator (`D` when `N(0) = 0`,
    /// `s D` otherwise), so a zero of `q` at the origin does not leave an
    /// uncontrollable integrator behind.
    ///
    /// # Errors
    /// [`LtiError::InvalidArgument`] for bad steps, a non-integer rate ratio
    /// or a bad delay; [`LtiError::NotProper`] for a plant with feedthrough;
    /// [`LtiError::BadData`] for a controller that is not 2-input 1-output.
    pub fn new(
        controller: &DiscreteStateSpace,
        q_tf: &TransferFunction,
        delay_s: f64,
        delay_kind: FractionalDelay,
        dt_s: f64,
    ) -> Result<Self, LtiError> {
        Self::with_command_block(controller, q_tf, None, delay_s, delay_kind, dt_s)
    }

    /// The same loop with a discrete block in the command path between the
    /// delay line and the plant, as the JSBSim plant flies a command-path
    /// element (the physical hypothesis's all-pass, [`super::DiscreteBlock`]):
    /// `block` (proper, rational) discretised exactly for a ZOH input at
    /// the plant step, its output held over the step into the plant,
    /// ```text
    /// x_b[j+1] = A_b x_b[j] + B_b u_p[j],  v[j] = C_b x_b[j] + D_b u_p[j],  x[j+1] = Phi x[j] + Gamma v[j]
    /// ```
    /// so the plant state is `(x_b, x)` with one-step transition
    /// `[[A_b, 0], [Gamma C_b, Phi]]` and input `[B_b; Gamma D_b]`. Not the
    /// continuous block behind the hold (`ZOH[block q_tf]`): the two differ
    /// by the block's own sampling.
    ///
    /// # Errors
    /// As [`SampledLoop::new`]; [`LtiError::InvalidArgument`] for a block
    /// with a fractional [`FractionalDelay::ExactZoh`] command delay (the
    /// exact form is the linear plant's, which flies no block).
    pub fn with_command_block(
        controller: &DiscreteStateSpace,
        q_tf: &TransferFunction,
        block: Option<&TransferFunction>,
        delay_s: f64,
        delay_kind: FractionalDelay,
        dt_s: f64,
    ) -> Result<Self, LtiError> {
        super::ss::check_dt("SampledLoop dt_s", dt_s)?;
        if !(controller.b.ncols() == 2 || controller.b.ncols() == 3) || controller.c.nrows() != 1 {
            return Err(LtiError::BadData {
                what: "SampledLoop controller",
                reason: "must have inputs [theta, q] or [r, theta, q] and one output",
            });
        }
        // Keep the reference column apart: the loop is the [theta, q] part.
        let (controller, reference) = if controller.b.ncols() == 3 {
            (
                controller.select_inputs(&[1, 2])?,
                Some((controller.b.column(0).into_owned(), controller.d[(0, 0)])),
            )
        } else {
            (controller.clone(), None)
        };
        let controller = &controller;
        let ratio_f = controller.ts_s / dt_s;
        let ratio = ratio_f.round();
        if !(ratio >= 1.0 && (ratio_f - ratio).abs() < 1e-6 * ratio) {
            return Err(LtiError::InvalidArgument {
                what: "SampledLoop controller period / plant step",
                value: ratio_f,
                expected: "a positive integer",
            });
        }
        if !(delay_s.is_finite() && delay_s >= 0.0) {
            return Err(LtiError::InvalidDelay {
                what: "SampledLoop command delay",
                delay_s,
            });
        }
        if !q_tf.is_strictly_proper() {
            return Err(LtiError::NotProper {
                what: "SampledLoop plant (needs a strictly proper q / elevon)",
                num_degree: q_tf.num().degree(),
                den_degree: q_tf.den().degree(),
            });
        }
        let (a, b, cp) = realise_theta_q(q_tf)?;
        let n = a.nrows();
        let ss = StateSpace::new(a, b, nalgebra::RowDVector::zeros(n), 0.0)?;
        let (phi, gamma) = ss.zoh(dt_s)?;
        let (n_d, f_d) = split_steps(delay_s, dt_s);
        let (phi, gamma, cp) = match block {
            None => (phi, gamma, cp),
            Some(_) if f_d != 0.0 && delay_kind == FractionalDelay::ExactZoh => {
                return Err(LtiError::InvalidArgument {
                    what: "SampledLoop command block with an exact fractional delay",
                    value: f_d,
                    expected: "a whole number of plant steps, or the step-average delay",
                });
            }
            Some(tf) => {
                let bs = StateSpace::from_tf(&tf.rational_part())?;
                let (ab, bb) = bs.zoh(dt_s)?;
                let nb = ab.nrows();
                let mut phi_aug = DMatrix::zeros(nb + n, nb + n);
                phi_aug.view_mut((0, 0), (nb, nb)).copy_from(&ab);
                phi_aug
                    .view_mut((nb, 0), (n, nb))
                    .copy_from(&(&gamma * bs.c()));
                phi_aug.view_mut((nb, nb), (n, n)).copy_from(&phi);
                let mut gamma_aug = DVector::zeros(nb + n);
                gamma_aug.rows_mut(0, nb).copy_from(&bb);
                gamma_aug.rows_mut(nb, n).copy_from(&(&gamma * bs.d()));
                let mut cp_aug = DMatrix::zeros(cp.nrows(), nb + n);
                cp_aug.view_mut((0, nb), (cp.nrows(), n)).copy_from(&cp);
                (phi_aug, gamma_aug, cp_aug)
            }
        };
        let n = phi.nrows();
        let (g0, g1) = match delay_kind {
            _ if f_d == 0.0 => (gamma.clone(), DVector::zeros(n)),
            FractionalDelay::StepAverage => (&gamma * (1.0 - f_d), &gamma * f_d),
            FractionalDelay::ExactZoh => {
                let (phi_rest, gamma_rest) = ss.zoh(dt_s - f_d * dt_s)?;
                let (_, gamma_f) = ss.zoh(f_d * dt_s)?;
                (gamma_rest, &phi_rest * gamma_f)
            }
        };
        let ratio = ratio as usize;
        let mut phi_pows = Vec::with_capacity(ratio);
        let mut p = DMatrix::identity(n, n);
        for _ in 0..ratio {
            phi_pows.push(p.clone());
            p = &phi * &p;
        }
        let mut mats: Vec<&DMatrix<f64>> = vec![
            &controller.a,
            &controller.b,
            &controller.c,
            &controller.d,
            &phi,
            &p,
            &cp,
        ];
        mats.extend(phi_pows.iter());
        let fingerprint = fingerprint(&mats, &[&g0, &g1], &[controller.ts_s, ratio as f64, dt_s]);
        Ok(Self {
            ctrl: controller.clone(),
            reference,
            phi,
            phi_r: p,
            phi_pows,
            g0,
            g1,
            cp,
            n_d,
            ratio,
            dt_s,
            fingerprint,
        })
    }

    /// The controller period `T`, s.
    pub fn ts_s(&self) -> f64 {
        self.ctrl.ts_s
    }

    /// The plant's one-step transition `e^{A dt}` (for tests).
    pub fn plant_phi(&self) -> &DMatrix<f64> {
        &self.phi
    }

    /// The input weights `W_0 .. W_M` of the lifted plant for an extra delay
    /// `extra_delay_s` (see the module docs), without the loop-break gain.
    fn weights(&self, extra_delay_s: f64) -> Result<Vec<DVector<f64>>, LtiError> {
        if !(extra_delay_s.is_finite() && extra_delay_s >= 0.0) {
            return Err(LtiError::InvalidDelay {
                what: "SampledLoop extra delay",
                delay_s: extra_delay_s,
            });
        }
        let (n_x, f_x) = split_steps(extra_delay_s, self.dt_s);
        let c = [
            &self.g0 * (1.0 - f_x),
            &self.g0 * f_x + &self.g1 * (1.0 - f_x),
            &self.g1 * f_x,
        ];
        let s_tot = (n_x + self.n_d) as i64;
        let r = self.ratio as i64;
        let n = self.phi.nrows();
        let mut w: Vec<DVector<f64>> = Vec::new();
        for i in 0..self.ratio {
            let pw = &self.phi_pows[self.ratio - 1 - i];
            for (s, cs) in c.iter().enumerate() {
                if cs.iter().all(|v| *v == 0.0) {
                    continue;
                }
                let a = s_tot + s as i64 - i as i64;
                // m = ceil(a / R) (a may be negative: then m = 0).
                let m = if a <= 0 {
                    0
                } else {
                    ((a + r - 1) / r) as usize
                };
                if w.len() <= m {
                    w.resize(m + 1, DVector::zeros(n));
                }
                w[m] += pw * cs;
            }
        }
        if w.is_empty() {
            w.push(DVector::zeros(n));
        }
        Ok(w)
    }

    /// The monodromy matrix `Psi` of the closed loop with loop-break gain
    /// `gain` and extra delay `extra_delay_s` (see the module docs), on
    /// `z = (x_c, x, u_c[k-1], ..., u_c[k-M])`.
    ///
    /// # Errors
    /// [`LtiError::InvalidDelay`] for a bad extra delay,
    /// [`LtiError::InvalidArgument`] for a non-finite gain.
    pub fn monodromy(&self, gain: f64, extra_delay_s: f64) -> Result<DMatrix<f64>, LtiError> {
        if !gain.is_finite() {
            return Err(LtiError::InvalidArgument {
                what: "SampledLoop gain",
                value: gain,
                expected: "a finite gain",
            });
        }
        let w = self.weights(extra_delay_s)?;
        let (nc, n) = (self.ctrl.order(), self.phi.nrows());
        let mb = w.len() - 1;
        let dim = nc + n + mb;
        // u_c[k] = kc z (row).
        let kx = &self.ctrl.d * &self.cp; // 1 x n
        let mut kc = DMatrix::zeros(1, dim);
        kc.view_mut((0, 0), (1, nc)).copy_from(&self.ctrl.c);
        kc.view_mut((0, nc), (1, n)).copy_from(&kx);
        let mut psi = DMatrix::zeros(dim, dim);
        psi.view_mut((0, 0), (nc, nc)).copy_from(&self.ctrl.a);
        psi.view_mut((0, nc), (nc, n))
            .copy_from(&(&self.ctrl.b * &self.cp));
        psi.view_mut((nc, nc), (n, n)).copy_from(&self.phi_r);
        // x' += gain W_0 u_c[k] + gain sum_m W_m b_m.
        let w0 = &w[0] * gain;
        let add = &w0 * &kc; // n x dim
        let mut xs = psi.view_mut((nc, 0), (n, dim));
        xs += add;
        for (m, wm) in w.iter().enumerate().skip(1) {
            let col = nc + n + m - 1;
            for i in 0..n {
                psi[(nc + i, col)] += gain * wm[i];
            }
        }
        if mb >= 1 {
            // b_1' = u_c[k], b_m' = b_{m-1}.
            psi.view_mut((nc + n, 0), (1, dim)).copy_from(&kc);
            for m in 2..=mb {
                psi[(nc + n + m - 1, nc + n + m - 2)] = 1.0;
            }
        }
        Ok(psi)
    }

    /// The eigenvalues of [`SampledLoop::monodromy`], classified.
    ///
    /// # Errors
    /// As [`SampledLoop::monodromy`].
    pub fn stability(&self, gain: f64, extra_delay_s: f64) -> Result<LoopStability, LtiError> {
        Ok(self.stability_and_radius(gain, extra_delay_s, 0)?.0)
    }

    /// [`SampledLoop::stability`] and the `(k + 1)`-th largest eigenvalue
    /// modulus (`inf` for a non-finite eigenvalue; 0 when there are at
    /// most `k` eigenvalues): it exceeds `1 + 1e-9` exactly when more than
    /// `k` eigenvalues are unstable, and it is continuous in the gain and
    /// the delay, so it carries a boundary search between two grid points
    /// ([`SampledLoop::margins`]).
    ///
    /// # Errors
    /// As [`SampledLoop::monodromy`].
    pub fn stability_and_radius(
        &self,
        gain: f64,
        extra_delay_s: f64,
        k: usize,
    ) -> Result<(LoopStability, f64), LtiError> {
        // The memo (module docs); a bad argument is refused by the solve.
        let key =
            (gain.is_finite() && extra_delay_s.is_finite() && extra_delay_s >= 0.0).then(|| {
                let (n_x, f_x) = split_steps(extra_delay_s, self.dt_s);
                MemoKey {
                    fingerprint: self.fingerprint,
                    steps: n_x + self.n_d,
                    fraction_bits: f_x.to_bits(),
                    gain_bits: gain.to_bits(),
                    k,
                }
            });
        if let Some(hit) = key.and_then(|key| memo().get(&key).copied()) {
            return Ok(hit);
        }
        let out = self.solve_stability_and_radius(gain, extra_delay_s, k)?;
        if let Some(key) = key {
            memo().insert(key, out);
        }
        Ok(out)
    }

    /// [`SampledLoop::stability_and_radius`] without the memo.
    fn solve_stability_and_radius(
        &self,
        gain: f64,
        extra_delay_s: f64,
        k: usize,
    ) -> Result<(LoopStability, f64), LtiError> {
        let psi = self.monodromy(gain, extra_delay_s)?;
        let eig = psi.complex_eigenvalues();
        let mut radii: Vec<f64> = eig
            .iter()
            .map(|mu| {
                let r = mu.norm();
                if r.is_finite() {
                    r
                } else {
                    f64::INFINITY
                }
            })
            .collect();
        let kth = if k < radii.len() {
            radii.select_nth_unstable_by(k, |a, b| b.total_cmp(a));
            radii[k]
        } else {
            0.0
        };
        let t = self.ts_s();
        let mut out = LoopStability {
            unstable: 0,
            oscillatory_radius: 0.0,
            oscillatory_omega_rad_s: f64::NAN,
            oscillatory_rate_per_s: f64::NEG_INFINITY,
            drift_per_s: f64::NEG_INFINITY,
        };
        for mu in eig.iter() {
            let r = mu.norm();
            if !r.is_finite() {
                out.unstable += 1;
                out.oscillatory_radius = f64::INFINITY;
                continue;
            }
            if r > 1.0 + UNIT_CIRCLE_TOL {
                out.unstable += 1;
            }
            let real_positive = mu.im.abs() <= 1e-9 * r.max(1e-300) && mu.re > 0.0;
            if real_positive {
                out.drift_per_s = out.drift_per_s.max(mu.re.ln() / t);
            } else if r > out.oscillatory_radius {
                out.oscillatory_radius = r;
                out.oscillatory_omega_rad_s = mu.arg().abs() / t;
                out.oscillatory_rate_per_s = r.ln() / t;
            }
        }
        Ok((out, kth))
    }

    /// The loop's frequency response broken at the controller output,
    /// `L(e^{jwT}) = -C(z) P(z)` (see the module docs), nominal loop.
    pub fn loop_response(&self, omega_rad_s: f64) -> Complex64 {
        let t = self.ts_s();
        let z = Complex64::from_polar(1.0, omega_rad_s * t);
        let w = match self.weights(0.0) {
            Ok(w) => w,
            Err(_) => return Complex64::new(f64::NAN, f64::NAN),
        };
        let n = self.phi.nrows();
        let zinv = z.inv();
        let mut rhs = DVector::<Complex64>::zeros(n);
        let mut zp = Complex64::new(1.0, 0.0);
        for wm in &w {
            for i in 0..n {
                rhs[i] += wm[i] * zp;
            }
            zp *= zinv;
        }
        let m = DMatrix::from_fn(n, n, |i, j| {
            (if i == j { z } else { Complex64::new(0.0, 0.0) }) - self.phi_r[(i, j)]
        });
        let Some(x) = m.lu().solve(&rhs) else {
            return Complex64::new(f64::NAN, f64::NAN);
        };
        let y = self.cp.map(Complex64::from) * x; // 2 x 1
        let c = self.ctrl.freq_response(omega_rad_s); // 1 x 2
        -(c[(0, 0)] * y[0] + c[(0, 1)] * y[1])
    }

    /// Simulates the closed loop from rest for a reference step of
    /// `amplitude` at `k = 0` (the controller must have been given a
    /// reference input), with loop-break gain `gain` and extra delay
    /// `extra_delay_s`: `(theta, q, u_c)` at each of `periods` controller
    /// samples, the plant output read before the command (as the flight
    /// loop does). An independent implementation of the lifted recursion,
    /// for checking it against the flown loop.
    ///
    /// # Errors
    /// [`LtiError::BadData`] without a reference input; as
    /// [`SampledLoop::monodromy`].
    pub fn simulate_step(
        &self,
        amplitude: f64,
        gain: f64,
        extra_delay_s: f64,
        periods: usize,
    ) -> Result<Vec<[f64; 3]>, LtiError> {
        let (br, dr) = self.reference.as_ref().ok_or(LtiError::BadData {
            what: "SampledLoop::simulate_step",
            reason: "the controller was given without a reference input",
        })?;
        let w = self.weights(extra_delay_s)?;
        let (nc, n) = (self.ctrl.order(), self.phi.nrows());
        let mut xc = DVector::zeros(nc);
        let mut x = DVector::zeros(n);
        let mut past = vec![0.0; w.len()]; // past[m] = u_c[k - m], m >= 1
        let mut out = Vec::with_capacity(periods);
        for _ in 0..periods {
            let y = &self.cp * &x;
            let u = (&self.ctrl.c * &xc)[0] + (&self.ctrl.d * &y)[0] + dr * amplitude;
            out.push([y[0], y[1], u]);
            xc = &self.ctrl.a * &xc + &self.ctrl.b * &y + br * amplitude;
            let mut xn = &self.phi_r * &x + &w[0] * (gain * u);
            for (m, wm) in w.iter().enumerate().skip(1) {
                xn += wm * (gain * past[m]);
            }
            x = xn;
            for m in (2..past.len()).rev() {
                past[m] = past[m - 1];
            }
            if past.len() > 1 {
                past[1] = u;
            }
        }
        Ok(out)
    }

    /// The exact margins (see the module docs).
    ///
    /// # Errors
    /// As [`SampledLoop::monodromy`]; [`LtiError::InvalidArgument`] for bad
    /// search bounds.
    pub fn margins(&self, search: &SampledSearch) -> Result<SampledMargins, LtiError> {
        if !(search.gain_max > 1.0 && search.gain_min > 0.0 && search.gain_min < 1.0) {
            return Err(LtiError::InvalidArgument {
                what: "SampledSearch gain bounds",
                value: search.gain_max,
                expected: "gain_max > 1 and 0 < gain_min < 1",
            });
        }
        let nominal = self.stability(1.0, 0.0)?;
        let fr = super::all_margins(self, 1e-2, 0.999 * std::f64::consts::PI / self.ts_s())?;
        let mut out = SampledMargins {
            nominal,
            gm_up_db: f64::NAN,
            gm_up_omega_rad_s: f64::NAN,
            gm_low_db: f64::NAN,
            gm_low_omega_rad_s: f64::NAN,
            dm_s: f64::NAN,
            dm_omega_rad_s: f64::NAN,
            pm_deg: fr.phase_margin_deg,
            wc_rad_s: fr.w_gc_rad_s,
        };
        if nominal.oscillatory_radius > 1.0 + UNIT_CIRCLE_TOL {
            return Ok(out);
        }
        let base = nominal.unstable;
        let db = |k: f64| 20.0 * k.log10();
        // Upper gain margin: log grid 1 -> gain_max, ratio 1.02.
        let up = self.first_crossing(
            |s, x, k| s.stability_and_radius(x.exp(), 0.0, k),
            0.0,
            search.gain_max.ln(),
            0.02f64.ln_1p(),
            base,
        )?;
        (out.gm_up_db, out.gm_up_omega_rad_s) = match up {
            Some((x, st)) => (db(x.exp()), st.oscillatory_omega_rad_s),
            None => (f64::INFINITY, f64::NAN),
        };
        let low = self.first_crossing(
            |s, x, k| s.stability_and_radius(x.exp(), 0.0, k),
            0.0,
            search.gain_min.ln(),
            0.02f64.ln_1p(),
            base,
        )?;
        (out.gm_low_db, out.gm_low_omega_rad_s) = match low {
            Some((x, st)) => (db(x.exp()), st.oscillatory_omega_rad_s),
            None => (f64::NEG_INFINITY, f64::NAN),
        };
        let dm = self.first_crossing(
            |s, x, k| s.stability_and_radius(1.0, x, k),
            0.0,
            search.max_extra_delay_s,
            0.5 * self.ts_s(),
            base,
        )?;
        (out.dm_s, out.dm_omega_rad_s) = match dm {
            Some((x, st)) => (x, st.oscillatory_omega_rad_s),
            None => (f64::INFINITY, f64::NAN),
        };
        Ok(out)
    }

    /// The first `x` from `from` towards `to` (steps of `step`) at which
    /// `eval` counts more than `base` unstable eigenvalues, refined to a
    /// bracket of 1e-7 of the step; with the stability just past it. `None`
    /// if none. `eval(s, x, k)` gives the stability at `x` and the
    /// `(k + 1)`-th largest eigenvalue modulus
    /// ([`SampledLoop::stability_and_radius`]), whose excess over
    /// `1 + 1e-9` changes sign exactly where the count passes `base`: the
    /// bracket is refined by regula falsi on it (Illinois: the end that
    /// stays twice in a row has its value halved; each trial kept at least
    /// a quarter of the tolerance inside the bracket, and a bisection
    /// whenever the bracket did not halve in two trials), which converges
    /// in a handful of evaluations where bisection takes 30. The grid decides
    /// which crossing is the first; the refinement only moves inside its
    /// bracket, so the result is the bisection's within the tolerance and
    /// the eigenvalues' rounding.
    fn first_crossing(
        &self,
        eval: impl Fn(&Self, f64, usize) -> Result<(LoopStability, f64), LtiError>,
        from: f64,
        to: f64,
        step: f64,
        base: usize,
    ) -> Result<Option<(f64, LoopStability)>, LtiError> {
        let dir = if to >= from { 1.0 } else { -1.0 };
        let span = (to - from).abs();
        let n = (span / step).ceil().max(1.0) as usize;
        let excess = |r: f64| r - (1.0 + UNIT_CIRCLE_TOL);
        let tol = 1e-7 * step.max(1e-300);
        let mut s = from;
        // The excess at `s` (NaN: not evaluated; `from` is not).
        let mut hs = f64::NAN;
        for i in 1..=n {
            let x = if i == n {
                to
            } else {
                from + dir * step * i as f64
            };
            let (st, r) = eval(self, x, base)?;
            if st.unstable > base {
                let (mut a, mut ha) = (s, hs);
                let (mut b, mut hb, mut sb) = (x, excess(r), st);
                // Which end moved last: -1 `a`, +1 `b`, 0 neither.
                let mut last = 0i8;
                // Bracket widths two and one trials ago: a bracket that did
                // not halve in two trials is bisected (at most about 90
                // trials, however the secant behaves).
                let mut widths = [f64::INFINITY; 2];
                while (b - a).abs() > tol {
                    let w = (b - a).abs();
                    let stalled = w > 0.5 * widths[0];
                    widths = [widths[1], w];
                    let lo = a.min(b) + 0.25 * tol;
                    let hi = a.max(b) - 0.25 * tol;
                    let secant = b - hb * (b - a) / (hb - ha);
                    let m = if !stalled
                        && ha.is_finite()
                        && hb.is_finite()
                        && hb > ha
                        && secant.is_finite()
                    {
                        secant.clamp(lo, hi)
                    } else {
                        0.5 * (a + b)
                    };
                    let (sm, rm) = eval(self, m, base)?;
                    let hm = excess(rm);
                    if sm.unstable > base {
                        (b, hb, sb) = (m, hm, sm);
                        if last == 1 {
                            ha *= 0.5;
                        }
                        last = 1;
                    } else {
                        (a, ha) = (m, hm);
                        if last == -1 {
                            hb *= 0.5;
                        }
                        last = -1;
                    }
                }
                return Ok(Some((0.5 * (a + b), sb)));
            }
            (s, hs) = (x, excess(r));
        }
        Ok(None)
    }
}

impl FreqResponse for SampledLoop {
    fn freq_response(&self, omega_rad_s: f64) -> Complex64 {
        self.loop_response(omega_rad_s)
    }
}

/// A realisation `(A, B, C)`.
type Realisation = (DMatrix<f64>, DVector<f64>, DMatrix<f64>);

/// The plant `[theta; q] = [N / (s D); N / D]` of a strictly proper
/// `q = N / D` as `(A, B, C)` in controllable form on the common
/// denominator (see [`SampledLoop::new`]); `C` has rows `theta`, `q`.
fn realise_theta_q(q_tf: &TransferFunction) -> Result<Realisation, LtiError> {
    let num = q_tf.num();
    let den = q_tf.den();
    let x = super::Polynomial::x();
    // theta = num_t / den_c, q = num_q / den_c.
    let (den_c, num_t, num_q) = if num.coeff(0) == 0.0 {
        let nt = super::Polynomial::new(&num.coeffs()[1.min(num.coeffs().len())..])
            .unwrap_or_else(|_| super::Polynomial::zero());
        (den.clone(), nt, num.clone())
    } else {
        (den * &x, num.clone(), num * &x)
    };
    let lead = den_c.leading_coeff();
    let n = den_c.degree();
    let mut a = DMatrix::zeros(n, n);
    let mut b = DVector::zeros(n);
    let mut c = DMatrix::zeros(2, n);
    for i in 0..n.saturating_sub(1) {
        a[(i, i + 1)] = 1.0;
    }
    for j in 0..n {
        a[(n - 1, j)] = -den_c.coeff(j) / lead;
        c[(0, j)] = num_t.coeff(j) / lead;
        c[(1, j)] = num_q.coeff(j) / lead;
    }
    if n > 0 {
        b[n - 1] = 1.0;
    }
    Ok((a, b, c))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A proportional-derivative-like static controller u = -kp theta - kd q.
    fn static_ctrl(kp: f64, kd: f64, ts: f64) -> DiscreteStateSpace {
        DiscreteStateSpace::new(
            DMatrix::zeros(0, 0),
            DMatrix::zeros(0, 2),
            DMatrix::zeros(1, 0),
            DMatrix::from_row_slice(1, 2, &[-kp, -kd]),
            ts,
        )
        .unwrap()
    }

    /// The memo's premise (module docs): the loop at command delay `d` and
    /// extra delay `x` is, to the bit, the loop at `d' < d` and extra
    /// `x + d - d'` when the totals are whole plant steps; and a result
    /// served from the memo is the solve's own, whichever loop filled it.
    #[test]
    fn loops_differing_in_their_delay_share_their_solves_to_the_bit() {
        let q = TransferFunction::from_descending(&[-2.0, 8.0], &[1.0, 4.0, 25.0], 0.0).unwrap();
        let dt = 0.0025;
        let ctrl = static_ctrl(3.0, 0.5, 4.0 * dt);
        let at = |d: f64| SampledLoop::new(&ctrl, &q, d, FractionalDelay::StepAverage, dt).unwrap();
        let (a, b) = (at(0.03), at(0.05));
        assert_eq!(a.fingerprint, b.fingerprint);
        assert_ne!(
            a.fingerprint,
            at(0.031).fingerprint,
            "a fractional delay is another loop"
        );
        for x in [0.0, 0.005, 0.1, 0.2] {
            for (gain, k) in [(1.0, 0), (1.7, 1)] {
                let (sa, ra) = a.solve_stability_and_radius(gain, x + 0.02, k).unwrap();
                let (sb, rb) = b.solve_stability_and_radius(gain, x, k).unwrap();
                assert_eq!(format!("{sa:?}"), format!("{sb:?}"), "x {x}");
                assert_eq!(ra.to_bits(), rb.to_bits(), "x {x}");
                // Through the memo, after the other loop filled it.
                a.stability_and_radius(gain, x + 0.02, k).unwrap();
                let (mb, mrb) = b.stability_and_radius(gain, x, k).unwrap();
                assert_eq!(format!("{mb:?}"), format!("{sb:?}"));
                assert_eq!(mrb.to_bits(), rb.to_bits());
            }
        }
        // The delay margins of the two loops: the same boundary in total delay.
        let search = SampledSearch {
            gain_max: 100.0,
            gain_min: 0.01,
            // PM 73 deg at 1.04 rad/s: a delay margin of about 1.2 s.
            max_extra_delay_s: 3.0,
        };
        let (ma, mb) = (a.margins(&search).unwrap(), b.margins(&search).unwrap());
        assert!(ma.dm_s.is_finite(), "{ma:?}");
        assert!(
            (ma.dm_s - (mb.dm_s + 0.02)).abs() < 1e-9,
            "{} vs {}",
            ma.dm_s,
            mb.dm_s
        );
    }

    #[test]
    fn integrator_plant_gain_margin_is_analytic() {
        // q = u (plant 1/s for theta, q = s theta: N = 1, D = 1 -> q_tf = 1/1 is
        // not strictly proper; use q = 1/(tau s + 1)... simpler: theta'' = u,
        // q = 1/s, theta = 1/s^2). Controller u = -kp theta - kd q at T = dt.
        // With T = dt and no delay the lifted loop is the ZOH double
        // integrator under static feedback: characteristic polynomial
        // z^2 + (kd T + kp T^2/2 - 2) z + (1 - kd T + kp T^2/2).
        let t = 0.01;
        let q = TransferFunction::from_descending(&[1.0], &[1.0, 0.0], 0.0).unwrap();
        let (kp, kd) = (4.0, 1.0);
        let l = SampledLoop::new(
            &static_ctrl(kp, kd, t),
            &q,
            0.0,
            FractionalDelay::StepAverage,
            t,
        )
        .unwrap();
        let psi = l.monodromy(1.0, 0.0).unwrap();
        let mut eig: Vec<Complex64> = psi.complex_eigenvalues().iter().copied().collect();
        eig.sort_by(|a, b| a.im.total_cmp(&b.im));
        let b1 = kd * t + kp * t * t / 2.0 - 2.0;
        let b0 = 1.0 - kd * t + kp * t * t / 2.0;
        for mu in eig {
            let r = mu * mu + mu * b1 + b0;
            assert!(r.norm() < 1e-12, "{mu} residual {r}");
        }
        // Gain margin k: b0(k) = 1 - k kd T + k kp T^2/2 = 1 (Schur-Cohn
        // boundary |b0| = 1) -> k = inf for kd T > kp T^2 / 2; the other
        // boundary 1 + b1 + b0 > 0 always; 1 - b1 + b0 = 4 - 2 k kd T > 0 ->
        // k < 2/(kd T) = 200.
        let m = l
            .margins(&SampledSearch {
                gain_max: 1000.0,
                gain_min: 0.01,
                max_extra_delay_s: 0.5,
            })
            .unwrap();
        approx::assert_relative_eq!(m.gm_up_db, 20.0 * 200f64.log10(), max_relative = 1e-7);
        // The crossing eigenvalue is at z = -1 (Nyquist frequency).
        approx::assert_relative_eq!(
            m.gm_up_omega_rad_s,
            std::f64::consts::PI / t,
            max_relative = 1e-6
        );
    }

    /// The first crossing by plain bisection of the unstable count (60
    /// halvings of the grid bracket): the reference the refinement of
    /// [`SampledLoop::first_crossing`] is held to.
    fn bisected_crossing(
        eval: impl Fn(f64) -> LoopStability,
        to: f64,
        step: f64,
        base: usize,
    ) -> Option<f64> {
        let n = (to.abs() / step).ceil() as usize;
        let dir = to.signum();
        let mut s = 0.0;
        for i in 1..=n {
            let x = if i == n { to } else { dir * step * i as f64 };
            if eval(x).unstable > base {
                let (mut a, mut b) = (s, x);
                for _ in 0..60 {
                    let m = 0.5 * (a + b);
                    if eval(m).unstable > base {
                        b = m;
                    } else {
                        a = m;
                    }
                }
                return Some(0.5 * (a + b));
            }
            s = x;
        }
        None
    }

    #[test]
    fn refined_crossings_are_the_bisected_ones_over_a_family_of_loops() {
        // The paper's Q_d behind its delay under static feedback, over
        // a grid of gains and delays: the regula-falsi refinement lands
        // where 60 bisections of the same grid bracket land, within the
        // eigenvalues' own rounding. That decides the tolerance: at kp 2,
        // kd 0, 20 ms the crossing modulus minus 1 rises by 0.02 per s of
        // delay but scatters by 2e-10 from one delay to the next (a 55 x 55
        // non-normal monodromy matrix), so the unstable count is ambiguous
        // over about 1e-8 s, and both searches stop somewhere inside it.
        let t = 0.005;
        let q =
            TransferFunction::from_descending(&[-106.2, 677.0], &[1.0, 13.69, 416.7], 0.0).unwrap();
        let search = SampledSearch {
            gain_max: 30.0,
            gain_min: 0.25,
            max_extra_delay_s: 0.3,
        };
        let mut checked = 0;
        for kp in [1.5, 2.0, 2.5, 3.0] {
            for kd in [0.0, 0.03, 0.06] {
                for delay_s in [0.02, 0.063] {
                    let c = static_ctrl(kp, kd, t);
                    let l = SampledLoop::new(&c, &q, delay_s, FractionalDelay::StepAverage, 0.0025)
                        .unwrap();
                    let m = l.margins(&search).unwrap();
                    let base = m.nominal.unstable;
                    if m.nominal.oscillatory_radius > 1.0 {
                        continue;
                    }
                    let gain = |x: f64| l.stability(x.exp(), 0.0).unwrap();
                    let up = bisected_crossing(gain, search.gain_max.ln(), 0.02f64.ln_1p(), base)
                        .map_or(f64::INFINITY, |x| 20.0 * x.exp().log10());
                    let dm = bisected_crossing(
                        |x| l.stability(1.0, x).unwrap(),
                        search.max_extra_delay_s,
                        0.5 * t,
                        base,
                    )
                    .unwrap_or(f64::INFINITY);
                    let what = format!("kp {kp} kd {kd} delay {delay_s}");
                    let close = |a: f64, b: f64, tol: f64| a == b || (a - b).abs() < tol;
                    assert!(
                        close(m.gm_up_db, up, 1e-6),
                        "{what}: GM {} vs {up}",
                        m.gm_up_db
                    );
                    assert!(close(m.dm_s, dm, 1e-7), "{what}: DM {} vs {dm}", m.dm_s);
                    if up.is_finite() && dm.is_finite() {
                        checked += 1;
                    }
                }
            }
        }
        assert!(
            checked >= 12,
            "only {checked} of 24 loops have both boundaries"
        );
    }

    #[test]
    fn step_average_and_exact_delays_agree_on_whole_steps() {
        let t = 0.005;
        let q =
            TransferFunction::from_descending(&[-106.2, 677.0], &[1.0, 13.69, 416.7], 0.0).unwrap();
        let c = static_ctrl(0.5, 0.05, t);
        let a = SampledLoop::new(&c, &q, 0.063, FractionalDelay::StepAverage, 0.001).unwrap();
        let b = SampledLoop::new(&c, &q, 0.063, FractionalDelay::ExactZoh, 0.001).unwrap();
        let pa = a.monodromy(1.3, 0.0101).unwrap();
        let pb = b.monodromy(1.3, 0.0101).unwrap();
        assert_eq!(pa.shape(), pb.shape());
        assert!((pa - pb).abs().max() < 1e-15);
    }

    #[test]
    fn input_delay_shifts_the_response() {
        let c = static_ctrl(2.0, 3.0, 0.01);
        let d = c.with_input_delay(2, &[0, 1]).unwrap();
        let w = 5.0;
        let h0 = c.freq_response(w);
        let h2 = d.freq_response(w);
        let z2 = Complex64::from_polar(1.0, -2.0 * w * 0.01);
        assert!((h2[(0, 0)] - h0[(0, 0)] * z2).norm() < 1e-12);
        assert!((h2[(0, 1)] - h0[(0, 1)] * z2).norm() < 1e-12);
    }
}
