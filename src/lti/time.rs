//! Time responses with the exact dead time: a sample-by-sample runtime block
//! ([`DiscreteBlock`]) and the `step_response` / `lsim` drivers built on it.
//!
//! # The delay as an integer-plus-fraction sample shift
//! The input is held constant between samples (ZOH). A dead time
//! `tau = N dt + f`, `0 <= f < dt`, shifts the held input so that during
//! `[k dt, k dt + f)` the plant sees `u[k-N-1]` and during `[k dt + f, (k+1) dt)`
//! it sees `u[k-N]`. Integrating exactly over both parts:
//!
//! ```text
//! x[k+1] = Phi(dt) x[k] + Phi(dt - f) Gamma(f) u[k-N-1] + Gamma(dt - f) u[k-N]
//! y[k]   = C x[k] + D u(k dt - tau)  (= D u[k-N-1] if f > 0, else D u[k-N])
//! ```
//!
//! with `Phi(h) = e^{A h}` and `Gamma(h) = int_0^h e^{A s} ds B` from
//! [`StateSpace::zoh`]. This is exact for piecewise-constant inputs, so a
//! fractional delay costs no approximation (Franklin, Powell & Workman,
//! the "modified z-transform" result).
//!
//! No allocation happens per step: matrices are flattened into preallocated
//! vectors and the delay line is a preallocated ring buffer.

use serde::Serialize;

use super::ring::DelayLine;
use super::ss::check_dt;
use super::{LtiError, StateSpace, TransferFunction};

/// Longest delay line [`DiscreteBlock`] accepts, in samples.
pub const MAX_DELAY_SAMPLES: usize = 10_000_000;

/// A continuous transfer function (rational part + exact delay) discretised
/// exactly for a ZOH input at `dt_s`, run sample by sample.
///
/// Use [`DiscreteBlock::output`] to read `y[k]` for a candidate input (it
/// does not change the state) and [`DiscreteBlock::advance`] to commit
/// `u[k]` and move to `k + 1`; [`DiscreteBlock::step`] does both. This split
/// lets loops with algebraic paths (D != 0) and delays inside them be
/// simulated in the right order.
///
/// # Examples
/// ```
/// use imcpitch::lti::{DiscreteBlock, TransferFunction};
/// // First-order lag 1/(0.5 s + 1): y(t) = 1 - e^{-t/0.5}, exact at the samples.
/// let g = TransferFunction::from_descending(&[1.0], &[0.5, 1.0], 0.0).unwrap();
/// let mut b = DiscreteBlock::new(&g, 0.01).unwrap();
/// let mut y = 0.0;
/// for _ in 0..=100 { y = b.step(1.0); } // y at t = 1 s
/// approx::assert_relative_eq!(y, 1.0 - (-2.0f64).exp(), max_relative = 1e-12);
/// ```
#[derive(Debug, Clone)]
pub struct DiscreteBlock {
    n: usize,
    /// Phi(dt), row-major n x n.
    ad: Vec<f64>,
    /// Coefficient of u[k-N-1] (fractional part), n.
    b1: Vec<f64>,
    /// Coefficient of u[k-N], n.
    b2: Vec<f64>,
    c: Vec<f64>,
    d: f64,
    x: Vec<f64>,
    xn: Vec<f64>,
    n_delay: usize,
    frac: bool,
    hist: DelayLine,
    dt_s: f64,
}

impl DiscreteBlock {
    /// Discretises `tf` (proper; its delay exact) for a ZOH input at `dt_s`.
    /// The initial state is at rest (zero state, zero past inputs).
    ///
    /// # Errors
    /// [`LtiError::NotProper`] for an improper `tf`, [`LtiError::InvalidArgument`]
    /// for a non-positive `dt_s` or a delay longer than [`MAX_DELAY_SAMPLES`].
    pub fn new(tf: &TransferFunction, dt_s: f64) -> Result<Self, LtiError> {
        check_dt("DiscreteBlock dt_s", dt_s)?;
        let ss = StateSpace::from_tf(tf)?;
        let n = ss.order();
        let tau = tf.delay_s();
        // Integer part N and fraction f of tau/dt; a fraction within 1e-9 dt
        // of 0 or 1 is round-off of an integer multiple.
        let q = tau / dt_s;
        let mut n_delay = q.floor() as usize;
        let mut f_s = tau - n_delay as f64 * dt_s;
        if f_s <= 1e-9 * dt_s {
            f_s = 0.0;
        } else if f_s >= dt_s * (1.0 - 1e-9) {
            n_delay += 1;
            f_s = 0.0;
        }
        let frac = f_s > 0.0;
        if n_delay > MAX_DELAY_SAMPLES {
            return Err(LtiError::InvalidArgument {
                what: "DiscreteBlock delay_s / dt_s (delay line length)",
                value: q,
                expected: "at most 10 000 000 samples",
            });
        }
        let (phi, _) = ss.zoh(dt_s)?;
        let (phi_r, gamma_r) = ss.zoh(dt_s - f_s)?;
        let (_, gamma_f) = ss.zoh(f_s)?;
        let b1 = &phi_r * &gamma_f;
        let mut ad = Vec::with_capacity(n * n);
        for i in 0..n {
            for j in 0..n {
                ad.push(phi[(i, j)]);
            }
        }
        let hist_len = n_delay + usize::from(frac);
        Ok(Self {
            n,
            ad,
            b1: b1.iter().copied().collect(),
            b2: gamma_r.iter().copied().collect(),
            c: ss.c().iter().copied().collect(),
            d: ss.d(),
            x: vec![0.0; n],
            xn: vec![0.0; n],
            n_delay,
            frac,
            hist: DelayLine::new(hist_len),
            dt_s,
        })
    }

    /// Sample time, s.
    pub fn dt_s(&self) -> f64 {
        self.dt_s
    }

    /// The dead time as (whole samples N, fractional part present).
    pub fn delay_samples(&self) -> (usize, bool) {
        (self.n_delay, self.frac)
    }

    /// `dy[k]/du[k]`: the direct feedthrough seen by the current input
    /// (`D` without delay, 0 with any delay).
    pub fn feedthrough(&self) -> f64 {
        if self.hist.is_empty() {
            self.d
        } else {
            0.0
        }
    }

    /// `y[k]` if the current input is `u` (the state is not changed).
    #[inline]
    pub fn output(&self, u: f64) -> f64 {
        let mut y = self.d * self.hist.lag(u, self.n_delay + usize::from(self.frac));
        for (ci, xi) in self.c.iter().zip(&self.x) {
            y += ci * xi;
        }
        y
    }

    /// Commits `u[k] = u` and advances the state to `k + 1`.
    #[inline]
    pub fn advance(&mut self, u: f64) {
        let u2 = self.hist.lag(u, self.n_delay);
        let u1 = if self.frac {
            self.hist.lag(u, self.n_delay + 1)
        } else {
            0.0
        };
        let n = self.n;
        for i in 0..n {
            let row = &self.ad[i * n..(i + 1) * n];
            let mut acc = self.b2[i] * u2 + self.b1[i] * u1;
            for (a, x) in row.iter().zip(&self.x) {
                acc += a * x;
            }
            self.xn[i] = acc;
        }
        std::mem::swap(&mut self.x, &mut self.xn);
        self.hist.push(u);
    }

    /// `y[k] = output(u)` then `advance(u)`.
    #[inline]
    pub fn step(&mut self, u: f64) -> f64 {
        let y = self.output(u);
        self.advance(u);
        y
    }

    /// Back to rest: zero state and zero past inputs.
    pub fn reset(&mut self) {
        self.x.iter_mut().for_each(|v| *v = 0.0);
        self.hist.fill(0.0);
    }

    /// Length of the state vector of [`Self::read_state`]: the `n` plant
    /// states plus the delay line.
    pub fn state_len(&self) -> usize {
        self.n + self.n_delay + usize::from(self.frac)
    }

    /// Writes the state (the realisation's `x`, then the delayed inputs
    /// `u[k-1], u[k-2], ...`, most recent first) into `out`, of length
    /// [`Self::state_len`] (for linear analysis of a loop of blocks).
    pub fn read_state(&self, out: &mut [f64]) {
        out[..self.n].copy_from_slice(&self.x);
        self.hist.read_ordered(&mut out[self.n..]);
    }

    /// Sets the state written by [`Self::read_state`].
    pub fn write_state(&mut self, x: &[f64]) {
        self.x.copy_from_slice(&x[..self.n]);
        self.hist.write_ordered(&x[self.n..]);
    }

    /// Sets the equilibrium for a constant input `u0` held forever in the past
    /// (`x = (I - Phi)^{-1} (b1 + b2) u0`, delay line full of `u0`). Returns
    /// the output at that equilibrium.
    ///
    /// # Errors
    /// [`LtiError::NotInvertible`] when `I - Phi` is singular (a pole at the
    /// origin: no equilibrium for `u0 != 0`).
    pub fn reset_to_equilibrium(&mut self, u0: f64) -> Result<f64, LtiError> {
        let n = self.n;
        let mut m = nalgebra::DMatrix::<f64>::identity(n, n);
        for i in 0..n {
            for j in 0..n {
                m[(i, j)] -= self.ad[i * n + j];
            }
        }
        let rhs = nalgebra::DVector::from_iterator(
            n,
            self.b1.iter().zip(&self.b2).map(|(a, b)| (a + b) * u0),
        );
        let x = m.lu().solve(&rhs).ok_or(LtiError::NotInvertible {
            what: "reset_to_equilibrium",
            reason: "I - Phi is singular (integrator): no equilibrium",
        })?;
        if x.iter().any(|v| !v.is_finite()) {
            return Err(LtiError::NotInvertible {
                what: "reset_to_equilibrium",
                reason: "I - Phi is singular (integrator): no equilibrium",
            });
        }
        self.x.copy_from_slice(x.as_slice());
        self.hist.fill(u0);
        Ok(self.output(u0))
    }
}

/// A sampled time response.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TimeResponse {
    /// Sample times, s.
    pub t_s: Vec<f64>,
    /// Output at each sample.
    pub y: Vec<f64>,
}

/// Unit step response of `tf` (delay exact) on `t = 0, dt, ..., t_final`.
/// Exact at the samples (a step is piecewise constant).
///
/// # Errors
/// Improper `tf`, non-positive `dt_s`, negative or non-finite `t_final_s`.
pub fn step_response(
    tf: &TransferFunction,
    t_final_s: f64,
    dt_s: f64,
) -> Result<TimeResponse, LtiError> {
    check_dt("step_response dt_s", dt_s)?;
    if !(t_final_s.is_finite() && t_final_s >= 0.0) {
        return Err(LtiError::InvalidArgument {
            what: "step_response t_final_s",
            value: t_final_s,
            expected: "a finite value >= 0 s",
        });
    }
    let n = (t_final_s / dt_s).round() as usize + 1;
    let u = vec![1.0; n];
    lsim(tf, &u, dt_s)
}

/// Response of `tf` (delay exact) to the samples `u[k]` held constant over
/// `[k dt, (k+1) dt)` (ZOH), from rest; `t[k] = k dt`.
///
/// # Errors
/// Improper `tf`, non-positive `dt_s`, empty or non-finite `u`.
pub fn lsim(tf: &TransferFunction, u: &[f64], dt_s: f64) -> Result<TimeResponse, LtiError> {
    super::poly::check_finite("lsim input u", u)?;
    let mut b = DiscreteBlock::new(tf, dt_s)?;
    let y = u.iter().map(|&uk| b.step(uk)).collect();
    let t_s = (0..u.len()).map(|k| k as f64 * dt_s).collect();
    Ok(TimeResponse { t_s, y })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integer_delay_shift() {
        let g = TransferFunction::from_descending(&[1.0], &[1.0], 0.03).unwrap();
        let mut b = DiscreteBlock::new(&g, 0.01).unwrap();
        assert_eq!(b.delay_samples(), (3, false));
        let out: Vec<f64> = (0..6).map(|k| b.step(k as f64)).collect();
        assert_eq!(out, vec![0.0, 0.0, 0.0, 0.0, 1.0, 2.0]);
    }

    #[test]
    fn equilibrium() {
        let g = TransferFunction::from_descending(&[2.0], &[1.0, 3.0], 0.0123).unwrap();
        let mut b = DiscreteBlock::new(&g, 0.01).unwrap();
        let y0 = b.reset_to_equilibrium(1.5).unwrap();
        approx::assert_relative_eq!(y0, 1.0, max_relative = 1e-12);
        for _ in 0..10 {
            approx::assert_relative_eq!(b.step(1.5), 1.0, max_relative = 1e-12);
        }
        let mut i = DiscreteBlock::new(&TransferFunction::integrator(), 0.01).unwrap();
        assert!(i.reset_to_equilibrium(1.0).is_err());
    }
}
