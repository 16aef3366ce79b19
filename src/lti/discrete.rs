//! Discretisation of continuous transfer functions (`c2d`) and the
//! difference-equation runtime for controllers.
//!
//! A [`DiscreteTransferFunction`] is written in powers of `q = z^{-1}`:
//!
//! ```text
//! H(z) = z^{-N} (b_0 + b_1 z^{-1} + ... + b_m z^{-m}) / (1 + a_1 z^{-1} + ... + a_m z^{-m})
//! ```
//!
//! with `den[0] = 1` and `N` the whole-sample dead time.
//!
//! Ref: Franklin, Powell & Workman, *Digital Control of Dynamic Systems*,
//! 3rd ed., 1998 (ZOH equivalents; Tustin with pre-warping);
//! Oppenheim & Schafer, *Discrete-Time Signal Processing*, 3rd ed., ch. 6
//! (direct form II transposed).

use nalgebra::{DMatrix, DVector, RowDVector};
use num_complex::Complex64;
use serde::{Deserialize, Serialize};

use super::compensated::DdPoly;
use super::ring::DelayLine;
use super::ss::check_dt;
use super::{FreqResponse, LtiError, Polynomial, StateSpace, TransferFunction};

/// Discretisation method of [`c2d`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum C2dMethod {
    /// Zero-order hold: exact for piecewise-constant inputs, including a
    /// fractional delay (modified z-transform via an augmented state).
    Zoh,
    /// Bilinear (Tustin) `s = c (z - 1)/(z + 1)` with `c = 2/Ts`, or
    /// `c = w_p / tan(w_p Ts / 2)` with pre-warping at `prewarp_rad_s`, so that
    /// `H(e^{j w_p Ts}) = G(j w_p)` exactly. A delay must be whole samples.
    Tustin {
        /// Pre-warp frequency, rad/s (must be below the Nyquist frequency `pi/Ts`).
        prewarp_rad_s: Option<f64>,
    },
}

/// A discrete-time SISO transfer function in powers of `z^{-1}`, `den[0] = 1`.
///
/// Serialised (serde) as `{"num_z_inv": [..], "den_z_inv": [..], "ts_s": ..,
/// "delay_samples": ..}`; deserialisation validates like
/// [`DiscreteTransferFunction::new`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(into = "DtfRepr", try_from = "DtfRepr")]
pub struct DiscreteTransferFunction {
    num: Vec<f64>,
    den: Vec<f64>,
    ts_s: f64,
    delay_samples: usize,
    /// `num` and `den` as polynomials in `w = 1 - q` (double-double), for
    /// the frequency response near `z = 1`.
    num_w: DdPoly,
    den_w: DdPoly,
}

/// Serialised form of [`DiscreteTransferFunction`].
#[derive(Debug, Clone, Serialize, Deserialize)]
struct DtfRepr {
    num_z_inv: Vec<f64>,
    den_z_inv: Vec<f64>,
    ts_s: f64,
    delay_samples: usize,
}

impl From<DiscreteTransferFunction> for DtfRepr {
    fn from(d: DiscreteTransferFunction) -> Self {
        Self {
            num_z_inv: d.num,
            den_z_inv: d.den,
            ts_s: d.ts_s,
            delay_samples: d.delay_samples,
        }
    }
}

impl TryFrom<DtfRepr> for DiscreteTransferFunction {
    type Error = LtiError;
    fn try_from(r: DtfRepr) -> Result<Self, LtiError> {
        DiscreteTransferFunction::new(&r.num_z_inv, &r.den_z_inv, r.ts_s, r.delay_samples)
    }
}

impl DiscreteTransferFunction {
    /// Builds from coefficients in powers of `z^{-1}` (normalised so that
    /// `den[0] = 1`).
    ///
    /// # Errors
    /// Empty / non-finite coefficients, `den[0] == 0`, non-positive `ts_s`.
    pub fn new(
        num: &[f64],
        den: &[f64],
        ts_s: f64,
        delay_samples: usize,
    ) -> Result<Self, LtiError> {
        super::poly::check_finite("discrete numerator", num)?;
        super::poly::check_finite("discrete denominator", den)?;
        check_dt("discrete ts_s", ts_s)?;
        if den[0] == 0.0 {
            return Err(LtiError::ZeroDenominator {
                what: "discrete transfer function (den[0] = 0, not causal)",
            });
        }
        let d0 = den[0];
        let num: Vec<f64> = num.iter().map(|v| v / d0).collect();
        let den: Vec<f64> = den.iter().map(|v| v / d0).collect();
        Ok(Self {
            num_w: DdPoly::shifted_to_one_minus(&num),
            den_w: DdPoly::shifted_to_one_minus(&den),
            num,
            den,
            ts_s,
            delay_samples,
        })
    }

    /// Numerator in powers of `z^{-1}` (without the `z^{-N}` delay).
    pub fn num(&self) -> &[f64] {
        &self.num
    }
    /// Denominator in powers of `z^{-1}`, `den()[0] == 1`.
    pub fn den(&self) -> &[f64] {
        &self.den
    }
    /// Sample time, s.
    pub fn ts_s(&self) -> f64 {
        self.ts_s
    }
    /// Whole-sample delay `N` (`z^{-N}`).
    pub fn delay_samples(&self) -> usize {
        self.delay_samples
    }

    /// `H(z)` at a complex `z`. Numerator and denominator are evaluated in
    /// compensated (double-double) Horner: near `z = 1` a fast-sampled
    /// denominator is a small difference of O(1) coefficients.
    pub fn eval_z(&self, z: Complex64) -> Complex64 {
        let q = 1.0 / z;
        super::compensated::eval_complex(&self.num, q)
            / super::compensated::eval_complex(&self.den, q)
            * q.powu(self.delay_samples as u32)
    }

    /// `H(1)` (compensated sums of the coefficients); `+-inf` for a pole at
    /// `z = 1` (sign of the numerator).
    pub fn dc_gain(&self) -> f64 {
        super::compensated::sum(&self.num) / super::compensated::sum(&self.den)
    }
}

impl FreqResponse for DiscreteTransferFunction {
    /// `H(e^{j w Ts})`, evaluated in `w = 1 - e^{-j w Ts}` (full relative
    /// precision): at fast sampling the poles crowd `z = 1`, where the
    /// rounding of `q = e^{-j w Ts}` alone (1e-16) would move a value by
    /// 1e-16 times the sum of the inverse pole distances (1e-13 for a pole
    /// pair 2.5e-3 away), enough to shift a flat sensitivity peak.
    fn freq_response(&self, omega_rad_s: f64) -> Complex64 {
        let theta = omega_rad_s * self.ts_s;
        let w = super::compensated::one_minus_unit(theta);
        let delay = Complex64::from_polar(1.0, -theta * self.delay_samples as f64);
        self.num_w.eval(w) / self.den_w.eval(w) * delay
    }
}

/// Characteristic polynomial `det(x I - M)`, ASCENDING coefficients (monic,
/// degree `n`), without eigenvalues: balancing (an exact diagonal similarity
/// by powers of 2), Householder reduction to upper Hessenberg form `H`, then
/// La Budde's recurrence on the leading principal submatrices of `H`.
///
/// # Formula
/// ```text
/// p_0 = 1,  p_i(x) = (x - h_ii) p_{i-1}(x)
///                    - sum_{k=1}^{i-1} h_{i-k,i} (h_{i,i-1} ... h_{i-k+1,i-k}) p_{i-k-1}(x)
/// ```
///
/// Ref: Wilkinson, *The Algebraic Eigenvalue Problem*, 1965, sec. 7.11;
/// Rehman & Ipsen, "La Budde's method for computing characteristic
/// polynomials", 2011.
fn characteristic_polynomial(m: &DMatrix<f64>) -> Vec<f64> {
    let n = m.nrows();
    if n == 0 {
        return vec![1.0];
    }
    if m.iter().any(|v| !v.is_finite()) {
        // (balancing would never converge; an overflowed Phi has no
        // meaningful polynomial)
        return vec![f64::NAN; n + 1];
    }
    let mut b = m.clone();
    let _ = nalgebra::linalg::balancing::balance_parlett_reinsch(&mut b);
    let h = nalgebra::linalg::Hessenberg::new(b).h();
    // p[i] = ascending coefficients of p_i (degree i).
    let mut p: Vec<Vec<f64>> = Vec::with_capacity(n + 1);
    p.push(vec![1.0]);
    for i in 0..n {
        // (x - h_ii) p_{i-1}
        let prev = &p[i];
        let mut next = vec![0.0; i + 2];
        for (k, &a) in prev.iter().enumerate() {
            next[k + 1] += a;
            next[k] -= h[(i, i)] * a;
        }
        let mut sub = 1.0;
        for k in 1..=i {
            sub *= h[(i - k + 1, i - k)];
            let f = h[(i - k, i)] * sub;
            for (j, &a) in p[i - k].iter().enumerate() {
                next[j] -= f * a;
            }
        }
        p.push(next);
    }
    p.pop().unwrap_or_else(|| vec![1.0])
}

/// `p(x - shift)` from the ascending coefficients of `p` (Taylor shift by
/// repeated synthetic division).
fn taylor_shift(p: &[f64], shift: f64) -> Vec<f64> {
    let mut a = p.to_vec();
    let n = a.len();
    for i in 0..n {
        for j in (i..n.saturating_sub(1)).rev() {
            a[j] -= shift * a[j + 1];
        }
    }
    a
}

/// ZOH transfer function in powers of `q = z^{-1}` of the discrete state
/// space `x[k+1] = Phi_a x[k] + B_a u[k]`, `y = C_a x + D_a u` (`aa`, `ba`,
/// `ca`, `da`), whose state matrix is either `phi` or, with a fractional
/// delay, `[[phi, b1], [0, 0]]` (the extra state holds `u[k-1]`; its
/// eigenvalue `z = 0` contributes the factor 1 in powers of `q`).
///
/// Neither the poles nor any eigenvalue is computed. The denominator is the
/// characteristic polynomial of `phi` taken through `E = phi - I`,
/// `det(z I - phi) = det((z - 1) I - E)`: at fast sampling the eigenvalues
/// of `phi` cluster at 1 while `E` holds them as `e^{p Ts} - 1`, to full
/// relative precision. The numerator follows from the Markov parameters
/// `h_0 = D_a`, `h_j = C_a Phi_a^{j-1} B_a`:
///
/// ```text
/// D(q) = 1 + a_1 q + ... + a_n q^n = q^n det(q^{-1} I - phi)
/// N(q) = H(q) D(q) truncated to degree dim(Phi_a):   N_k = sum_{i=0}^{k} a_i h_{k-i}
/// ```
///
/// (the product is a polynomial of that degree exactly, so the truncation
/// drops only round-off).
///
/// Ref: Franklin, Powell & Workman (1998), sec. 4.3 (ZOH equivalent) and
/// sec. 4.3.4 (Markov parameters of the pulse response).
fn zoh_to_dtf(
    phi: &DMatrix<f64>,
    aa: &DMatrix<f64>,
    ba: &DVector<f64>,
    ca: &RowDVector<f64>,
    da: f64,
) -> (Vec<f64>, Vec<f64>) {
    let n = phi.nrows();
    let e = phi - DMatrix::<f64>::identity(n, n);
    // det(z I - phi) = p_E(z - 1), ascending in z, monic of degree n.
    let pz = taylor_shift(&characteristic_polynomial(&e), 1.0);
    // D(q) = q^n p(1/q): reversed coefficients.
    let den: Vec<f64> = (0..=n).map(|j| pz[n - j]).collect();
    let m = aa.nrows();
    let mut h = Vec::with_capacity(m + 1);
    h.push(da);
    let mut v = ba.clone();
    for _ in 0..m {
        h.push((ca * &v)[(0, 0)]);
        v = aa * v;
    }
    let num: Vec<f64> = (0..=m)
        .map(|k| (0..=k.min(n)).map(|i| den[i] * h[k - i]).sum::<f64>())
        .collect();
    (num, den)
}

/// Discretises `tf` at the sample time `ts_s`.
///
/// # Formula
/// ```text
/// Zoh:    exact ZOH equivalent; tau = N Ts + f gives z^{-N} times the modified
///         z-transform (an extra state holds u[k-1] when f > 0)
/// Tustin: s = c (1 - z^{-1}) / (1 + z^{-1}),  c = 2/Ts or w_p / tan(w_p Ts/2)
/// ```
///
/// Numerics: at fast sampling a high-order `z^{-1}` form is intrinsically
/// ill-conditioned (poles cluster at `z = 1`; a relative coefficient error
/// `e` moves the DC gain by about `e * sum|a_j| / |sum a_j|`). Use it for
/// controllers; simulate plants with [`DiscreteBlock`](super::DiscreteBlock)
/// (state space), which has no such loss.
///
/// # Errors
/// [`LtiError::NotProper`] for improper `tf`, [`LtiError::InvalidArgument`]
/// for a bad `ts_s` or pre-warp frequency (`0 < w_p < pi/Ts`),
/// [`LtiError::FractionalDelay`] for Tustin with a delay that is not whole samples.
///
/// # Examples
/// ```
/// use imcpitch::lti::{c2d, C2dMethod, TransferFunction};
/// let g = TransferFunction::from_descending(&[2.0], &[0.5, 1.0], 0.0).unwrap();
/// let d = c2d(&g, 0.01, C2dMethod::Tustin { prewarp_rad_s: None }).unwrap();
/// approx::assert_relative_eq!(d.dc_gain(), 2.0, max_relative = 1e-12);
/// ```
pub fn c2d(
    tf: &TransferFunction,
    ts_s: f64,
    method: C2dMethod,
) -> Result<DiscreteTransferFunction, LtiError> {
    check_dt("c2d ts_s", ts_s)?;
    tf.require_proper("c2d")?;
    let tau = tf.delay_s();
    let q = tau / ts_s;
    let mut n_delay = q.floor() as usize;
    let mut f_s = tau - n_delay as f64 * ts_s;
    if f_s <= 1e-9 * ts_s {
        f_s = 0.0;
    } else if f_s >= ts_s * (1.0 - 1e-9) {
        n_delay += 1;
        f_s = 0.0;
    }
    if n_delay > super::MAX_DELAY_SAMPLES {
        return Err(LtiError::InvalidArgument {
            what: "c2d delay_s / ts_s (delay line length)",
            value: q,
            expected: "at most 10 000 000 samples",
        });
    }
    match method {
        C2dMethod::Zoh => {
            let ss = StateSpace::from_tf(tf)?;
            let n = ss.order();
            let (phi, gamma) = ss.zoh(ts_s)?;
            let (num, den) = if f_s == 0.0 {
                zoh_to_dtf(&phi, &phi, &gamma, ss.c(), ss.d())
            } else {
                // x[k+1] = Phi x + b1 u[k-1] + b2 u[k]; y = C x + D u[k-1].
                let (phi_r, b2) = ss.zoh(ts_s - f_s)?;
                let (_, gf) = ss.zoh(f_s)?;
                let b1 = &phi_r * &gf;
                let mut aa = DMatrix::zeros(n + 1, n + 1);
                aa.view_mut((0, 0), (n, n)).copy_from(&phi);
                aa.view_mut((0, n), (n, 1)).copy_from(&b1);
                let mut ba = DVector::zeros(n + 1);
                ba.rows_mut(0, n).copy_from(&b2);
                ba[n] = 1.0;
                let mut ca = RowDVector::zeros(n + 1);
                ca.columns_mut(0, n).copy_from(ss.c());
                ca[n] = ss.d();
                zoh_to_dtf(&phi, &aa, &ba, &ca, 0.0)
            };
            DiscreteTransferFunction::new(&num, &den, ts_s, n_delay)
        }
        C2dMethod::Tustin { prewarp_rad_s } => {
            if f_s != 0.0 {
                return Err(LtiError::FractionalDelay {
                    what: "c2d (Tustin)",
                    delay_s: tau,
                    ts_s,
                });
            }
            let c = match prewarp_rad_s {
                None => 2.0 / ts_s,
                Some(wp) => {
                    if !(wp.is_finite() && wp > 0.0 && wp * ts_s < std::f64::consts::PI) {
                        return Err(LtiError::InvalidArgument {
                            what: "c2d prewarp_rad_s",
                            value: wp,
                            expected: "0 < w_p < pi/Ts",
                        });
                    }
                    wp / (wp * ts_s / 2.0).tan()
                }
            };
            let n = tf.den().degree();
            let one_minus = Polynomial::from_vec_unchecked(vec![1.0, -1.0]);
            let one_plus = Polynomial::from_vec_unchecked(vec![1.0, 1.0]);
            let map = |p: &Polynomial| -> Vec<f64> {
                // sum_k p_k c^k (1 - q)^k (1 + q)^{n - k}
                let mut acc = Polynomial::zero();
                let mut ck = 1.0;
                for k in 0..=n {
                    let term = (&one_minus.powi(k as u32) * &one_plus.powi((n - k) as u32))
                        .scale(p.coeff(k) * ck);
                    acc = &acc + &term;
                    ck *= c;
                }
                (0..=n).map(|j| acc.coeff(j)).collect()
            };
            let num = map(tf.num());
            let den = map(tf.den());
            DiscreteTransferFunction::new(&num, &den, ts_s, n_delay)
        }
    }
}

/// Difference-equation runtime of a [`DiscreteTransferFunction`]
/// (direct form II transposed, preallocated; no allocation per step).
///
/// For anti-windup and algebraic ordering, read `y[k]` with
/// [`DifferenceEquation::output`] (no state change), then commit the input
/// actually applied with [`DifferenceEquation::advance`].
///
/// # Examples
/// ```
/// use imcpitch::lti::{c2d, DifferenceEquation, C2dMethod, TransferFunction};
/// // PI 2 + 3/s by Tustin at 10 ms: the first output is b0 e = (2 + 3*0.005) e.
/// let pi = TransferFunction::from_descending(&[2.0, 3.0], &[1.0, 0.0], 0.0).unwrap();
/// let d = c2d(&pi, 0.01, C2dMethod::Tustin { prewarp_rad_s: None }).unwrap();
/// let mut k = DifferenceEquation::new(&d);
/// approx::assert_relative_eq!(k.step(1.0), 2.015, max_relative = 1e-12);
/// ```
#[derive(Debug, Clone)]
pub struct DifferenceEquation {
    b: Vec<f64>,
    a: Vec<f64>,
    s: Vec<f64>,
    hist: DelayLine,
    delay_samples: usize,
}

impl DifferenceEquation {
    /// Builds the runtime at rest (zero state).
    pub fn new(h: &DiscreteTransferFunction) -> Self {
        let m = h.num.len().max(h.den.len());
        let mut b = h.num.clone();
        b.resize(m, 0.0);
        let mut a = h.den.clone();
        a.resize(m, 0.0);
        Self {
            b,
            a,
            s: vec![0.0; m - 1],
            hist: DelayLine::new(h.delay_samples),
            delay_samples: h.delay_samples,
        }
    }

    #[inline]
    fn delayed(&self, u: f64) -> f64 {
        self.hist.lag(u, self.delay_samples)
    }

    /// `dy[k]/du[k]` (`b_0`, or 0 with a delay).
    pub fn feedthrough(&self) -> f64 {
        if self.hist.is_empty() {
            self.b[0]
        } else {
            0.0
        }
    }

    /// `y[k]` for the current input `u` (state unchanged).
    #[inline]
    pub fn output(&self, u: f64) -> f64 {
        self.b[0] * self.delayed(u) + self.s.first().copied().unwrap_or(0.0)
    }

    /// Commits `u[k] = u`, advancing to `k + 1`.
    #[inline]
    pub fn advance(&mut self, u: f64) {
        let ud = self.delayed(u);
        let y = self.output(u);
        let m = self.s.len();
        for i in 0..m {
            let next = if i + 1 < m { self.s[i + 1] } else { 0.0 };
            self.s[i] = next + self.b[i + 1] * ud - self.a[i + 1] * y;
        }
        self.hist.push(u);
    }

    /// `output(u)` then `advance(u)`.
    #[inline]
    pub fn step(&mut self, u: f64) -> f64 {
        let y = self.output(u);
        self.advance(u);
        y
    }

    /// Back to rest.
    pub fn reset(&mut self) {
        self.s.iter_mut().for_each(|v| *v = 0.0);
        self.hist.fill(0.0);
    }

    /// Length of the state vector of [`Self::read_state`]: the recursion's
    /// `max(len(num), len(den)) - 1` values plus the delay line.
    pub fn state_len(&self) -> usize {
        self.s.len() + self.delay_samples
    }

    /// Writes the state (recursion values, then the delayed inputs
    /// `u[k-1], ..., u[k-N]`, most recent first) into `out`, of length
    /// [`Self::state_len`]. The runtime is linear in this state and its
    /// input, which is what linear analysis of a loop of such blocks uses
    /// (`crate::design::structure::SchemeLaw::state_space`).
    pub fn read_state(&self, out: &mut [f64]) {
        let m = self.s.len();
        out[..m].copy_from_slice(&self.s);
        self.hist.read_ordered(&mut out[m..]);
    }

    /// Sets the state written by [`Self::read_state`].
    pub fn write_state(&mut self, x: &[f64]) {
        let m = self.s.len();
        self.s.copy_from_slice(&x[..m]);
        self.hist.write_ordered(&x[m..]);
    }

    /// Sets the internal state to the steady state with constant input `u0`
    /// and constant output `y0` (the caller guarantees `y0 = H(1) u0`, or, for
    /// a controller with an integrator, any `y0` with `u0 = 0`: a bumpless
    /// start from a trim output).
    pub fn reset_to_steady_state(&mut self, u0: f64, y0: f64) {
        let m = self.s.len();
        let mut acc = 0.0;
        for i in (0..m).rev() {
            acc += self.b[i + 1] * u0 - self.a[i + 1] * y0;
            self.s[i] = acc;
        }
        self.hist.fill(u0);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zoh_integrator() {
        let d = c2d(&TransferFunction::integrator(), 0.1, C2dMethod::Zoh).unwrap();
        // T z^{-1} / (1 - z^{-1})
        assert!((d.num()[0]).abs() < 1e-15);
        approx::assert_relative_eq!(d.num()[1], 0.1, max_relative = 1e-14);
        approx::assert_relative_eq!(d.den()[1], -1.0, max_relative = 1e-14);
    }

    #[test]
    fn difference_equation_integer_delay() {
        let g = TransferFunction::from_descending(&[1.0], &[1.0], 0.02).unwrap();
        let d = c2d(&g, 0.01, C2dMethod::Zoh).unwrap();
        assert_eq!(d.delay_samples(), 2);
        let mut e = DifferenceEquation::new(&d);
        let y: Vec<f64> = (1..=5).map(|k| e.step(k as f64)).collect();
        assert_eq!(y, vec![0.0, 0.0, 1.0, 2.0, 3.0]);
    }

    #[test]
    fn bumpless_integrator_start() {
        let pi = TransferFunction::from_descending(&[2.0, 3.0], &[1.0, 0.0], 0.0).unwrap();
        let d = c2d(
            &pi,
            0.01,
            C2dMethod::Tustin {
                prewarp_rad_s: None,
            },
        )
        .unwrap();
        let mut k = DifferenceEquation::new(&d);
        k.reset_to_steady_state(0.0, 0.7);
        for _ in 0..5 {
            approx::assert_relative_eq!(k.step(0.0), 0.7, max_relative = 1e-14);
        }
    }

    #[test]
    fn tustin_rejects_fractional_delay() {
        let g = TransferFunction::from_descending(&[1.0], &[1.0, 1.0], 0.0632).unwrap();
        let e = c2d(
            &g,
            0.01,
            C2dMethod::Tustin {
                prewarp_rad_s: None,
            },
        )
        .unwrap_err();
        assert!(matches!(e, LtiError::FractionalDelay { .. }));
        assert!(c2d(&g, 0.01, C2dMethod::Zoh).is_ok());
    }
}
