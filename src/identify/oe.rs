//! The continuous-time output-error fit on sampled data: the model's
//! response to the logged command, simulated exactly under the command's
//! zero-order hold with a fractional delay, fitted to the logged rate.
//!
//! # Formula
//! ```text
//! G(s) e^{-tau s} = (b1 s + b0) e^{-tau s} / (s^2 + a1 s + a0)       (b1 = 0: the zero-free structure)
//! x' = A x + B u(t - tau),  A = [0 1; -a0 -a1],  B = [0; 1],  y = [b0 b1] x     (controllable form)
//! tau = d Ts + e, 0 <= e < Ts:
//!   x[k+1] = Phi x[k] + Gb u[k-d] + Ga u[k-d-1]
//!   Phi = e^{A Ts},  Gb = int_0^{Ts-e} e^{A s} ds B,  Ga = e^{A (Ts-e)} int_0^e e^{A s} ds B    (exact under ZOH)
//! y^[k] = b0 x1[k] + b1 x2[k] + c1 g1[k] + c2 g2[k] + c3 + c4 k,   g_j[k] = e1' Phi^k e_j
//!         (the free response of the initial state, an offset and a drift)
//! r[k]  = L(q) (y[k] - y^[k]),   L = 2nd-order Butterworth high-pass at w_lo / 2 (Tustin, pre-warped)
//! V(p)  = sum over the estimation samples of r[k]^2
//! ```
//! The response is linear in `theta = (b0, b1, c1..c4)` for fixed
//! `p = (a1, a0, tau)`, so `theta` is solved by least squares inside each
//! evaluation and `V` minimised over `p` alone (variable projection, Golub
//! and Pereyra 1973): Levenberg-Marquardt with Marquardt's scaling, the
//! Jacobian of the projected residual by forward differences, `a1, a0 > 0`
//! (a stable pair) and `0 <= tau <= tau_max` enforced. The delay is then
//! searched on the 1 ms grid around the continuous optimum: the profile
//! `min over (a1, a0) of V` at each millisecond, walking while a neighbour
//! is lower. The high-pass `L` weights the fit to the excited band and
//! removes the trim, the slow drift and the phugoid that the structure does
//! not hold (prefiltering is frequency weighting, Ljung 1999, sec. 14.4).
//!
//! # Standard errors
//! ```text
//! J = dr/d(a1, a0, tau, b0, b1, c)    at the optimum (forward differences; exact for the linear part)
//! Cov = s^2 (J'J)^-1,   s^2 = V / (N_est - n_params)
//! ```
//! the Gauss-Newton (Cramer-Rao) covariance of the output-error estimate
//! for white residuals (Ljung 1999, sec. 9.3; Klein and Morelli 2006, sec.
//! 6.2). Coloured residuals (turbulence) make it optimistic; beside it
//! stand the residuals' lag-one correlation and the covariance corrected
//! for the residuals' own autocorrelation ([`coloured_covariance`],
//! Morelli and Klein 1997).
//!
//! Ref: L. Ljung, *System Identification: Theory for the User*, 2nd ed.,
//! Prentice Hall, 1999, secs 4.2 (output-error models), 7.3, 9.3, 14.4;
//! G. H. Golub and V. Pereyra, "The differentiation of pseudo-inverses and
//! nonlinear least squares problems whose variables separate", *SIAM J.
//! Numer. Anal.* 10(2), 1973; K. J. Astrom and B. Wittenmark,
//! *Computer-Controlled Systems*, 3rd ed., 1997, sec. 2.3 (sampling a
//! system with a time delay); D. W. Marquardt, *J. SIAM* 11(2), 1963;
//! E. A. Morelli and V. Klein, "Accuracy of aerodynamic model parameters
//! estimated from flight test data", *J. Guidance, Control, and Dynamics*
//! 20(1), 74-80, 1997; V. Klein and E. A. Morelli, *Aircraft System
//! Identification*, AIAA, 2006.

use nalgebra::{DMatrix, DVector, RowDVector};

use super::IdentifyError;
use crate::lti::{c2d, C2dMethod, DifferenceEquation, StateSpace, TransferFunction};

/// Resolution of the delay search, s.
pub const DELAY_RESOLUTION_S: f64 = 1e-3;
/// Iteration limit of the Levenberg-Marquardt search.
const MAX_ITERATIONS: usize = 60;
/// Number of nuisance columns (initial state, offset, drift).
const NUISANCE: usize = 4;

/// The model structures the fit offers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Structure {
    /// `(b1 s + b0) e^{-tau s} / (s^2 + a1 s + a0)`: the paper's eq. (1).
    Zero,
    /// `b0 e^{-tau s} / (s^2 + a1 s + a0)`: no zero.
    NoZero,
}

impl Structure {
    /// The name used in files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Structure::Zero => "zero",
            Structure::NoZero => "no-zero",
        }
    }

    /// The structure as a formula.
    pub fn formula(self) -> &'static str {
        match self {
            Structure::Zero => "(b1 s + b0) e^{-tau s} / (s^2 + a1 s + a0)",
            Structure::NoZero => "b0 e^{-tau s} / (s^2 + a1 s + a0)",
        }
    }

    fn with_zero(self) -> bool {
        self == Structure::Zero
    }
}

/// The data of a fit.
#[derive(Debug, Clone, Copy)]
pub struct OeData<'a> {
    /// Command over the segment (trim removed).
    pub u: &'a [f64],
    /// Command before the segment, oldest first (its last value is the
    /// sample just before the segment); shorter histories are extended
    /// with their first value (or the segment's first).
    pub u_history: &'a [f64],
    /// Rate over the segment (trim removed).
    pub y: &'a [f64],
    /// Sample period, s.
    pub ts_s: f64,
    /// Which samples count in the cost (the others are held out).
    pub estimation: &'a [bool],
    /// The high-pass corner of the weighting, rad/s.
    pub highpass_rad_s: f64,
    /// Largest delay searched, s.
    pub max_delay_s: f64,
}

/// The parameters of a fitted model.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct OeParameters {
    /// Numerator `s` coefficient (0 for [`Structure::NoZero`]).
    pub b1: f64,
    /// Numerator constant.
    pub b0: f64,
    /// Denominator `s` coefficient.
    pub a1: f64,
    /// Denominator constant.
    pub a0: f64,
    /// Delay, s.
    pub delay_s: f64,
}

impl OeParameters {
    /// The model as a transfer function with its delay.
    ///
    /// # Errors
    /// Toolbox errors (non-finite values).
    pub fn transfer_function(&self) -> Result<TransferFunction, IdentifyError> {
        let num: Vec<f64> = if self.b1 == 0.0 {
            vec![self.b0]
        } else {
            vec![self.b1, self.b0]
        };
        Ok(TransferFunction::from_descending(
            &num,
            &[1.0, self.a1, self.a0],
            self.delay_s,
        )?)
    }
}

/// The result of [`fit_output_error`].
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct OeFit {
    /// The structure fitted.
    pub structure: Structure,
    /// The parameters (delay on the 1 ms grid).
    pub parameters: OeParameters,
    /// The continuous optimum of the delay before the grid search, s.
    pub delay_continuous_s: f64,
    /// Standard errors of `b1, b0, a1, a0, delay_s` (`b1`'s 0 when not
    /// fitted).
    pub std_errors: OeParameters,
    /// The same for coloured residuals ([`coloured_covariance`]: the
    /// residuals' own autocorrelation instead of white noise; close to
    /// `std_errors` when the residuals are white, larger in turbulence).
    pub std_errors_coloured: OeParameters,
    /// Lags of the residual autocorrelation that `std_errors_coloured`
    /// sums (`L` of [`coloured_covariance`]).
    pub coloured_lags: usize,
    /// Covariance of `(b1, b0)` (`[var b1, cov, var b0]`), white residuals.
    pub numerator_covariance: [f64; 3],
    /// The same for coloured residuals (from [`coloured_covariance`]): what
    /// the structure rule and the zero's confidence use.
    pub numerator_covariance_coloured: [f64; 3],
    /// The cost `V` at the end.
    pub cost: f64,
    /// The cost at the start.
    pub initial_cost: f64,
    /// Residual variance `s^2`.
    pub residual_variance: f64,
    /// Lag-one autocorrelation of the estimation residuals (0 for white).
    pub residual_lag1: f64,
    /// Model evaluations spent.
    pub evaluations: usize,
    /// The weighted (high-passed) rate and the model's prediction of it,
    /// every sample of the segment.
    #[serde(skip)]
    pub weighted_output: Vec<f64>,
    /// The model's weighted prediction.
    #[serde(skip)]
    pub weighted_prediction: Vec<f64>,
}

/// The problem with its preallocated buffers.
struct Problem<'a> {
    d: OeData<'a>,
    structure: Structure,
    yf: Vec<f64>,
    /// Filtered offset and drift columns (fixed).
    fixed: [Vec<f64>; 2],
    /// Filtered model columns: x1, x2, g1, g2.
    cols: [Vec<f64>; 4],
    highpass: DifferenceEquation,
    n_est: usize,
    evaluations: usize,
}

/// One evaluation: the cost, the linear parameters and the residuals.
#[derive(Debug, Clone)]
struct Eval {
    cost: f64,
    theta: Vec<f64>,
    r: Vec<f64>,
}

/// The weighting high-pass `L` at `w_c` (module docs).
pub(crate) fn highpass(w_c: f64, ts_s: f64) -> Result<DifferenceEquation, IdentifyError> {
    let hp = TransferFunction::from_descending(
        &[1.0, 0.0, 0.0],
        &[1.0, std::f64::consts::SQRT_2 * w_c, w_c * w_c],
        0.0,
    )?;
    let d = c2d(
        &hp,
        ts_s,
        C2dMethod::Tustin {
            prewarp_rad_s: Some(w_c),
        },
    )?;
    Ok(DifferenceEquation::new(&d))
}

fn filter_into(f: &mut DifferenceEquation, x: impl Iterator<Item = f64>, out: &mut [f64]) {
    f.reset();
    for (o, v) in out.iter_mut().zip(x) {
        *o = f.step(v);
    }
}

impl<'a> Problem<'a> {
    fn new(d: OeData<'a>, structure: Structure) -> Result<Self, IdentifyError> {
        let n = d.u.len();
        if d.y.len() != n || d.estimation.len() != n || n < 16 {
            return Err(IdentifyError::invalid(
                "output-error data",
                format!(
                    "{} command, {} rate and {} mask samples (equal, at least 16)",
                    n,
                    d.y.len(),
                    d.estimation.len()
                ),
            ));
        }
        let nyquist = std::f64::consts::PI / d.ts_s;
        if !(d.highpass_rad_s.is_finite()
            && d.highpass_rad_s > 0.0
            && d.highpass_rad_s < 0.5 * nyquist)
        {
            return Err(IdentifyError::invalid(
                "output-error high-pass corner",
                format!(
                    "{} rad/s must be in (0, {})",
                    d.highpass_rad_s,
                    0.5 * nyquist
                ),
            ));
        }
        let mut hp = highpass(d.highpass_rad_s, d.ts_s)?;
        let mut yf = vec![0.0; n];
        filter_into(&mut hp, d.y.iter().copied(), &mut yf);
        let mut c_off = vec![0.0; n];
        filter_into(&mut hp, std::iter::repeat_n(1.0, n), &mut c_off);
        let mut c_drift = vec![0.0; n];
        filter_into(&mut hp, (0..n).map(|k| k as f64 / n as f64), &mut c_drift);
        let n_est = d.estimation.iter().filter(|e| **e).count();
        Ok(Self {
            d,
            structure,
            yf,
            fixed: [c_off, c_drift],
            cols: std::array::from_fn(|_| vec![0.0; n]),
            highpass: hp,
            n_est,
            evaluations: 0,
        })
    }

    fn n_lin(&self) -> usize {
        if self.structure.with_zero() {
            2 + NUISANCE
        } else {
            1 + NUISANCE
        }
    }

    /// Fills `cols` (filtered x1, x2, g1, g2) for `p = (a1, a0, tau)`.
    fn simulate(&mut self, p: [f64; 3]) -> Result<(), IdentifyError> {
        let [a1, a0, tau] = p;
        let ts = self.d.ts_s;
        let ss = StateSpace::new(
            DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -a0, -a1]),
            DVector::from_vec(vec![0.0, 1.0]),
            RowDVector::from_vec(vec![1.0, 0.0]),
            0.0,
        )?;
        let mut d = (tau / ts).floor();
        let mut e = tau - d * ts;
        if e >= ts * (1.0 - 1e-12) {
            d += 1.0;
            e = 0.0;
        }
        let d = d as isize;
        let (phi, _) = ss.zoh(ts)?;
        let (phi_r, gb) = ss.zoh(ts - e)?;
        let (_, gf) = ss.zoh(e)?;
        let ga = &phi_r * &gf;
        let (p11, p12, p21, p22) = (phi[(0, 0)], phi[(0, 1)], phi[(1, 0)], phi[(1, 1)]);
        let (ga1, ga2, gb1, gb2) = (ga[0], ga[1], gb[0], gb[1]);
        let n = self.d.u.len();
        // Raw columns into the buffers, then filtered in place.
        let (mut x1, mut x2) = (0.0, 0.0);
        let mut f = [[1.0, 0.0], [0.0, 1.0]]; // Phi^k, row 0 used
        let mut g = [0.0_f64; 2];
        let data = self.d;
        {
            let [c0, c1, c2, c3] = &mut self.cols;
            for k in 0..n {
                c0[k] = x1;
                c1[k] = x2;
                c2[k] = f[0][0];
                c3[k] = f[0][1];
                let kk = k as isize;
                let ub = input_at(data, kk - d);
                let ua = input_at(data, kk - d - 1);
                let n1 = p11 * x1 + p12 * x2 + ga1 * ua + gb1 * ub;
                let n2 = p21 * x1 + p22 * x2 + ga2 * ua + gb2 * ub;
                x1 = n1;
                x2 = n2;
                // Row 0 of Phi^{k+1} = row 0 of Phi^k times Phi.
                g[0] = f[0][0] * p11 + f[0][1] * p21;
                g[1] = f[0][0] * p12 + f[0][1] * p22;
                f[0] = [g[0], g[1]];
            }
        }
        if !(x1.is_finite() && x2.is_finite()) {
            return Err(IdentifyError::Fit(format!(
                "the simulation diverged at a1 = {a1}, a0 = {a0}, tau = {tau}"
            )));
        }
        for c in &mut self.cols {
            let hp = &mut self.highpass;
            hp.reset();
            for v in c.iter_mut() {
                *v = hp.step(*v);
            }
        }
        Ok(())
    }

    /// The columns of the linear part in order (b0, b1?, c1..c4).
    fn columns(&self) -> Vec<&[f64]> {
        let mut v: Vec<&[f64]> = vec![&self.cols[0]];
        if self.structure.with_zero() {
            v.push(&self.cols[1]);
        }
        v.push(&self.cols[2]);
        v.push(&self.cols[3]);
        v.push(&self.fixed[0]);
        v.push(&self.fixed[1]);
        v
    }

    /// Cost and linear parameters at `p` (the linear ones solved), with the
    /// residuals when `want_r`.
    fn evaluate(&mut self, p: [f64; 3], want_r: bool) -> Result<Eval, IdentifyError> {
        self.evaluations += 1;
        self.simulate(p)?;
        let cols = self.columns();
        let m = cols.len();
        let n = self.yf.len();
        let mut ata = DMatrix::<f64>::zeros(m, m);
        let mut atb = DVector::<f64>::zeros(m);
        let mask = self.d.estimation;
        let mut row = [0.0_f64; 8];
        for k in 0..n {
            if !mask[k] {
                continue;
            }
            for (i, c) in cols.iter().enumerate() {
                row[i] = c[k];
            }
            let yk = self.yf[k];
            for i in 0..m {
                let ri = row[i];
                atb[i] += ri * yk;
                for j in 0..=i {
                    ata[(i, j)] += ri * row[j];
                }
            }
        }
        for i in 0..m {
            for j in 0..i {
                ata[(j, i)] = ata[(i, j)];
            }
        }
        let theta = solve_scaled(&ata, &atb).ok_or_else(|| {
            IdentifyError::Fit(format!("the linear parameters are not determined at {p:?}"))
        })?;
        let mut cost = 0.0;
        let mut r = if want_r { vec![0.0; n] } else { Vec::new() };
        for k in 0..n {
            if !mask[k] {
                continue;
            }
            let mut yhat = 0.0;
            for (i, c) in cols.iter().enumerate() {
                yhat += theta[i] * c[k];
            }
            let e = self.yf[k] - yhat;
            cost += e * e;
            if want_r {
                r[k] = e;
            }
        }
        Ok(Eval {
            cost,
            theta: theta.iter().copied().collect(),
            r,
        })
    }

    /// Residuals at `p` with the linear parameters held at `theta`.
    fn residual_fixed(&mut self, p: [f64; 3], theta: &[f64]) -> Result<Vec<f64>, IdentifyError> {
        self.evaluations += 1;
        self.simulate(p)?;
        let cols = self.columns();
        let n = self.yf.len();
        let mask = self.d.estimation;
        Ok((0..n)
            .map(|k| {
                if !mask[k] {
                    return 0.0;
                }
                let yhat: f64 = cols.iter().zip(theta).map(|(c, t)| t * c[k]).sum();
                self.yf[k] - yhat
            })
            .collect())
    }

    fn feasible(&self, p: [f64; 3]) -> bool {
        p[0] > 0.0
            && p[1] > 0.0
            && p[2] >= 0.0
            && p[2] <= self.d.max_delay_s
            && p.iter().all(|v| v.is_finite())
    }

    /// Levenberg-Marquardt over the free entries of `p` (module docs).
    fn minimise(
        &mut self,
        mut p: [f64; 3],
        free: [bool; 3],
    ) -> Result<(Eval, [f64; 3]), IdentifyError> {
        let mut cur = self.evaluate(p, true)?;
        let mut lambda = 1e-3;
        let idx: Vec<usize> = (0..3).filter(|i| free[*i]).collect();
        let np = idx.len();
        for _ in 0..MAX_ITERATIONS {
            // Forward-difference Jacobian of the residual.
            let mut jac: Vec<Vec<f64>> = Vec::with_capacity(np);
            for &i in &idx {
                let typical = if i == 2 { 1e-3 } else { p[i].abs().max(1e-3) };
                let mut h = if i == 2 { 2e-5 } else { 1e-6 * typical };
                let mut pp = p;
                pp[i] += h;
                if !self.feasible(pp) {
                    h = -h;
                    pp = p;
                    pp[i] += h;
                }
                let e = self.evaluate(pp, true)?;
                jac.push(e.r.iter().zip(&cur.r).map(|(a, b)| (a - b) / h).collect());
            }
            let mut a = DMatrix::<f64>::zeros(np, np);
            let mut g = DVector::<f64>::zeros(np);
            for i in 0..np {
                g[i] = jac[i].iter().zip(&cur.r).map(|(j, r)| j * r).sum();
                for j in 0..=i {
                    let v: f64 = jac[i].iter().zip(&jac[j]).map(|(x, y)| x * y).sum();
                    a[(i, j)] = v;
                    a[(j, i)] = v;
                }
            }
            let mut accepted = false;
            while lambda < 1e10 {
                let mut ad = a.clone();
                for i in 0..np {
                    ad[(i, i)] += lambda * a[(i, i)].max(1e-300);
                }
                let Some(step) = ad.lu().solve(&(-&g)) else {
                    lambda *= 4.0;
                    continue;
                };
                let mut pn = p;
                for (k, &i) in idx.iter().enumerate() {
                    pn[i] += step[k];
                }
                pn[2] = pn[2].clamp(0.0, self.d.max_delay_s);
                if self.feasible(pn) {
                    if let Ok(e) = self.evaluate(pn, true) {
                        if e.cost.is_finite() && e.cost < cur.cost {
                            let gain = cur.cost - e.cost;
                            let moved = idx
                                .iter()
                                .map(|&i| ((pn[i] - p[i]) / p[i].abs().max(1e-3)).abs())
                                .fold(0.0, f64::max);
                            p = pn;
                            cur = e;
                            lambda = (lambda / 3.0).max(1e-12);
                            accepted = gain > 1e-10 * cur.cost && moved > 1e-9;
                            break;
                        }
                    }
                }
                lambda *= 4.0;
            }
            if !accepted {
                break;
            }
        }
        Ok((cur, p))
    }
}

/// The command at sample `j` of the segment (negative: the history).
#[inline]
fn input_at(d: OeData<'_>, j: isize) -> f64 {
    if j >= 0 {
        d.u[j as usize]
    } else {
        let h = d.u_history;
        let back = (-j) as usize;
        if back <= h.len() {
            h[h.len() - back]
        } else if let Some(first) = h.first() {
            *first
        } else {
            d.u[0]
        }
    }
}

/// Solves `A x = b` for a symmetric positive semi-definite `A` after a
/// diagonal scaling (Cholesky, LU when it fails).
fn solve_scaled(a: &DMatrix<f64>, b: &DVector<f64>) -> Option<DVector<f64>> {
    let m = a.nrows();
    let s: Vec<f64> = (0..m)
        .map(|i| {
            if a[(i, i)] > 0.0 {
                1.0 / a[(i, i)].sqrt()
            } else {
                1.0
            }
        })
        .collect();
    let mut as_ = a.clone();
    let mut bs = b.clone();
    for i in 0..m {
        bs[i] *= s[i];
        for j in 0..m {
            as_[(i, j)] *= s[i] * s[j];
        }
        as_[(i, i)] += 1e-12;
    }
    let x = match as_.clone().cholesky() {
        Some(c) => c.solve(&bs),
        None => as_.lu().solve(&bs)?,
    };
    let out = DVector::from_iterator(m, (0..m).map(|i| x[i] * s[i]));
    out.iter().all(|v| v.is_finite()).then_some(out)
}

/// The profile cost's evaluations on the millisecond grid.
type Profile = std::collections::BTreeMap<i64, (Eval, [f64; 3])>;

/// The profile cost at `ms` milliseconds of delay: `(a1, a0)` minimised
/// from `from` with the delay held.
fn profile_at(
    pb: &mut Problem,
    profile: &mut Profile,
    ms: i64,
    from: [f64; 3],
) -> Result<f64, IdentifyError> {
    if let Some((e, _)) = profile.get(&ms) {
        return Ok(e.cost);
    }
    let q = [from[0], from[1], ms as f64 * DELAY_RESOLUTION_S];
    let (e, q) = pb.minimise(q, [true, true, false])?;
    let c = e.cost;
    profile.insert(ms, (e, q));
    Ok(c)
}

/// Fits `structure` to the data from `start` (`a1, a0, tau`; module docs).
///
/// # Errors
/// [`IdentifyError::Invalid`] for mismatched data or a bad corner;
/// [`IdentifyError::Fit`] when the start is not a stable pair or the
/// parameters are not determined by the data.
pub fn fit_output_error(
    data: OeData<'_>,
    structure: Structure,
    start: [f64; 3],
) -> Result<OeFit, IdentifyError> {
    let mut pb = Problem::new(data, structure)?;
    let mut p0 = start;
    p0[2] = p0[2].clamp(0.0, data.max_delay_s);
    if !pb.feasible(p0) {
        return Err(IdentifyError::Fit(format!(
            "the starting point a1 = {}, a0 = {} is not a stable pair",
            p0[0], p0[1]
        )));
    }
    let initial_cost = pb.evaluate(p0, false)?.cost;
    let (_, p) = pb.minimise(p0, [true, true, true])?;
    let delay_continuous_s = p[2];
    // The delay on the 1 ms grid: the profile cost at each millisecond.
    let grid = |t: f64| (t / DELAY_RESOLUTION_S).round() as i64;
    let max_ms = (data.max_delay_s / DELAY_RESOLUTION_S).floor() as i64;
    let mut profile: Profile = Default::default();
    let mut best = grid(p[2]).clamp(0, max_ms);
    let mut best_cost = profile_at(&mut pb, &mut profile, best, p)?;
    for _ in 0..50 {
        let mut moved = false;
        for nb in [best - 1, best + 1] {
            if nb < 0 || nb > max_ms {
                continue;
            }
            let from = profile[&best].1;
            let c = profile_at(&mut pb, &mut profile, nb, from)?;
            if c < best_cost {
                best = nb;
                best_cost = c;
                moved = true;
            }
        }
        if !moved {
            break;
        }
    }
    let (fit, p) = profile
        .remove(&best)
        .expect("the best grid point was evaluated");
    let theta = fit.theta.clone();
    // Standard errors from the full Jacobian at the optimum.
    let n_lin = pb.n_lin();
    let n_par = 3 + n_lin;
    let cols_owned: Vec<Vec<f64>> = {
        pb.simulate(p)?;
        pb.columns().iter().map(|c| c.to_vec()).collect()
    };
    let mask = data.estimation;
    let mut jac: Vec<Vec<f64>> = Vec::with_capacity(n_par);
    for i in 0..3 {
        let h = if i == 2 {
            2e-5
        } else {
            1e-6 * p[i].abs().max(1e-3)
        };
        let mut pp = p;
        pp[i] += h;
        let sign = if pb.feasible(pp) { 1.0 } else { -1.0 };
        let mut pp = p;
        pp[i] += sign * h;
        let rp = pb.residual_fixed(pp, &theta)?;
        jac.push(
            rp.iter()
                .zip(&fit.r)
                .map(|(a, b)| (a - b) / (sign * h))
                .collect(),
        );
    }
    for c in &cols_owned {
        jac.push(
            c.iter()
                .zip(mask)
                .map(|(v, m)| if *m { -v } else { 0.0 })
                .collect(),
        );
    }
    let mut jtj = DMatrix::<f64>::zeros(n_par, n_par);
    for i in 0..n_par {
        for j in 0..=i {
            let v: f64 = jac[i].iter().zip(&jac[j]).map(|(a, b)| a * b).sum();
            jtj[(i, j)] = v;
            jtj[(j, i)] = v;
        }
    }
    let dof = pb.n_est.saturating_sub(n_par).max(1) as f64;
    let s2 = fit.cost / dof;
    let m_inv = invert_scaled(&jtj).ok_or_else(|| {
        IdentifyError::Fit("the parameters are not determined (singular J'J)".into())
    })?;
    let cov = &m_inv * s2;
    let (cov_coloured, coloured_lags) = coloured_covariance(&jac, &fit.r, pb.n_est, &m_inv);
    let se_of = |c: &DMatrix<f64>, i: usize| c[(i, i)].max(0.0).sqrt();
    let se = |i: usize| se_of(&cov, i);
    // Parameter order in J: a1, a0, tau, b0, [b1], c...
    let (b1, se_b1, var_b1, cov_b) = if structure.with_zero() {
        (theta[1], se(4), cov[(4, 4)], cov[(3, 4)])
    } else {
        (0.0, 0.0, 0.0, 0.0)
    };
    let std_errors_coloured = OeParameters {
        b1: if structure.with_zero() {
            se_of(&cov_coloured, 4)
        } else {
            0.0
        },
        b0: se_of(&cov_coloured, 3),
        a1: se_of(&cov_coloured, 0),
        a0: se_of(&cov_coloured, 1),
        delay_s: se_of(&cov_coloured, 2),
    };
    let parameters = OeParameters {
        b1,
        b0: theta[0],
        a1: p[0],
        a0: p[1],
        delay_s: p[2],
    };
    let std_errors = OeParameters {
        b1: se_b1,
        b0: se(3),
        a1: se(0),
        a0: se(1),
        delay_s: se(2),
    };
    // Lag-one correlation of the estimation residuals (zero outside them).
    let r0 = residual_autocorrelation(&fit.r, pb.n_est, 0);
    let residual_lag1 = if r0 > 0.0 {
        residual_autocorrelation(&fit.r, pb.n_est, 1) / r0
    } else {
        0.0
    };
    let weighted_prediction: Vec<f64> = (0..pb.yf.len())
        .map(|k| cols_owned.iter().zip(&theta).map(|(c, t)| t * c[k]).sum())
        .collect();
    Ok(OeFit {
        structure,
        parameters,
        delay_continuous_s,
        std_errors,
        std_errors_coloured,
        coloured_lags,
        numerator_covariance: [var_b1, cov_b, cov[(3, 3)]],
        numerator_covariance_coloured: if structure.with_zero() {
            [
                cov_coloured[(4, 4)],
                cov_coloured[(3, 4)],
                cov_coloured[(3, 3)],
            ]
        } else {
            [0.0, 0.0, cov_coloured[(3, 3)]]
        },
        cost: fit.cost,
        initial_cost,
        residual_variance: s2,
        residual_lag1,
        evaluations: pb.evaluations,
        weighted_output: pb.yf,
        weighted_prediction,
    })
}

/// The residuals' autocorrelation at lag `k`, `R(k) = (1/N) sum_t r_t
/// r_{t+k}` over the `n_est` estimation samples (`r` is zero outside them):
/// the one estimate that both [`coloured_covariance`] and
/// [`OeFit::residual_lag1`] (`R(1) / R(0)`) read.
pub fn residual_autocorrelation(r: &[f64], n_est: usize, k: usize) -> f64 {
    (0..r.len().saturating_sub(k))
        .map(|t| r[t] * r[t + k])
        .sum::<f64>()
        / n_est.max(1) as f64
}

/// The covariance of the estimate for coloured residuals, and the lags it
/// sums (Morelli and Klein 1997):
/// ```text
/// Cov = M^-1 [ sum_{|k| <= L} w_k R(k) G_k ] M^-1,   M = J'J,   G_k = sum_t J_t' J_{t+k}
/// R(k) = (1/N) sum_t r_t r_{t+k},   w_k = 1 - |k| / (L + 1)  (Bartlett, so the sum stays >= 0)
/// ```
/// over the `n_est` estimation samples (`r` and the Jacobian's columns
/// `jac` are zero outside them). `L` is three times the first lag at which
/// `|R(k)|` falls inside the white-noise band `2 R(0) / sqrt(N)`, at most
/// `N / 10`: white residuals give `L` of a few samples and the white
/// covariance `R(0) M^-1`.
pub fn coloured_covariance(
    jac: &[Vec<f64>],
    r: &[f64],
    n_est: usize,
    m_inv: &DMatrix<f64>,
) -> (DMatrix<f64>, usize) {
    let n = r.len();
    let acf = |k: usize| residual_autocorrelation(r, n_est, k);
    let n_est = n_est.max(1);
    let r0 = acf(0);
    let band = 2.0 * r0 / (n_est as f64).sqrt();
    let cap = (n_est / 10).max(1);
    let first_inside = (1..=cap).find(|&k| acf(k).abs() <= band).unwrap_or(cap);
    let lags = (3 * first_inside).min(cap);
    // The autocorrelation applied to each column, h_j[t] = sum_k w_k R(k)
    // J_j[t + k] (k from -L to L), then middle[i][j] = sum_t J_i[t] h_j[t]:
    // the double sum in O(p N L) instead of O(p^2 N L).
    let weights: Vec<f64> = (0..=lags)
        .map(|k| (1.0 - k as f64 / (lags + 1) as f64) * acf(k))
        .collect();
    let smoothed: Vec<Vec<f64>> = jac
        .iter()
        .map(|col| {
            (0..n)
                .map(|t| {
                    let mut h = weights[0] * col[t];
                    for (k, w) in weights.iter().enumerate().skip(1) {
                        if t + k < n {
                            h += w * col[t + k];
                        }
                        if t >= k {
                            h += w * col[t - k];
                        }
                    }
                    h
                })
                .collect()
        })
        .collect();
    let p = jac.len();
    let middle = DMatrix::from_fn(p, p, |i, j| {
        jac[i]
            .iter()
            .zip(&smoothed[j])
            .map(|(a, b)| a * b)
            .sum::<f64>()
    });
    // Symmetric in exact arithmetic; make it so in floating point.
    let middle = (&middle + middle.transpose()) * 0.5;
    (m_inv * middle * m_inv, lags)
}

/// The inverse of a symmetric positive definite matrix after diagonal
/// scaling.
fn invert_scaled(a: &DMatrix<f64>) -> Option<DMatrix<f64>> {
    let m = a.nrows();
    let s: Vec<f64> = (0..m)
        .map(|i| {
            if a[(i, i)] > 0.0 {
                1.0 / a[(i, i)].sqrt()
            } else {
                1.0
            }
        })
        .collect();
    let mut b = a.clone();
    for i in 0..m {
        for j in 0..m {
            b[(i, j)] *= s[i] * s[j];
        }
    }
    let inv = b.cholesky()?.inverse();
    let mut out = inv;
    for i in 0..m {
        for j in 0..m {
            out[(i, j)] *= s[i] * s[j];
        }
    }
    Some(out)
}
