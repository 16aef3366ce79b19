//! SISO transfer functions with an exact dead time.

use std::fmt;
use std::ops::Mul;

use num_complex::Complex64;
use serde::{Deserialize, Serialize};

use super::poly::{check_finite, fmt_poly};
use super::{LtiError, Polynomial};
use crate::report::fmt_short;

/// A SISO transfer function `num(s)/den(s) * e^{-delay_s s}` with an exact
/// dead time. Polynomials are in ascending powers of `s` (see [`Polynomial`]).
///
/// # Formula
/// ```text
/// G(s) = N(s) / D(s) * exp(-tau s),   tau = delay_s >= 0
/// ```
///
/// # Examples
/// ```
/// use imcpitch::lti::TransferFunction;
/// // Ref: [Paper, eq. (1)]: Q_d(s) = (-106.2 s + 677) e^{-0.0632 s} / (s^2 + 13.69 s + 416.7)
/// let qd = TransferFunction::from_descending(&[-106.2, 677.0], &[1.0, 13.69, 416.7], 0.0632).unwrap();
/// approx::assert_relative_eq!(qd.dc_gain(), 677.0 / 416.7, max_relative = 1e-15);
/// ```
///
/// Serialised (serde) as `{"num_ascending": [..], "den_ascending": [..],
/// "delay_s": ..}`; deserialisation validates like [`TransferFunction::new`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(into = "TfRepr", try_from = "TfRepr")]
pub struct TransferFunction {
    num: Polynomial,
    den: Polynomial,
    delay_s: f64,
}

/// Serialised form of [`TransferFunction`].
#[derive(Debug, Clone, Serialize, Deserialize)]
struct TfRepr {
    num_ascending: Vec<f64>,
    den_ascending: Vec<f64>,
    delay_s: f64,
}

impl From<TransferFunction> for TfRepr {
    fn from(g: TransferFunction) -> Self {
        Self {
            num_ascending: g.num.into(),
            den_ascending: g.den.into(),
            delay_s: g.delay_s,
        }
    }
}

impl TryFrom<TfRepr> for TransferFunction {
    type Error = LtiError;
    fn try_from(r: TfRepr) -> Result<Self, LtiError> {
        TransferFunction::from_ascending(&r.num_ascending, &r.den_ascending, r.delay_s)
    }
}

/// One factor of the time-constant form.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Factor {
    /// `(1 + T s)`, `T` in seconds (negative `T` gives a right-half-plane root).
    First {
        /// Time constant `T`, s.
        t_s: f64,
    },
    /// `(1 + a s + b s^2)`, `a` in s, `b` in s^2.
    Second {
        /// Coefficient of `s`, s.
        a_s: f64,
        /// Coefficient of `s^2`, s^2.
        b_s2: f64,
    },
}

impl Factor {
    /// The factor as a polynomial in `s` (ascending).
    pub fn polynomial(&self) -> Polynomial {
        match *self {
            Factor::First { t_s } => Polynomial::from_vec_unchecked(vec![1.0, t_s]),
            Factor::Second { a_s, b_s2 } => Polynomial::from_vec_unchecked(vec![1.0, a_s, b_s2]),
        }
    }

    fn check(&self) -> Result<(), LtiError> {
        let (a, b) = match *self {
            Factor::First { t_s } => (t_s, 0.0),
            Factor::Second { a_s, b_s2 } => (a_s, b_s2),
        };
        check_finite("time-constant factor", &[a, b])
    }
}

/// The time-constant (process-control) form of a transfer function:
///
/// ```text
/// G(s) = gain * s^{-integrators} * prod(zeros) / prod(poles) * exp(-delay_s s)
/// ```
///
/// with every factor `(1 + T s)` or `(1 + a s + b s^2)`. A negative
/// `integrators` count means pure differentiators `s^{|k|}` in the numerator.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TimeConstantForm {
    /// Gain (the DC gain when `integrators == 0`).
    pub gain: f64,
    /// Number of poles at the origin (negative: zeros at the origin).
    pub integrators: i32,
    /// Numerator factors.
    pub zeros: Vec<Factor>,
    /// Denominator factors.
    pub poles: Vec<Factor>,
    /// Dead time, s.
    pub delay_s: f64,
}

/// `Ok` for a finite `delay_s >= 0`; else [`LtiError::InvalidDelay`] naming `what`.
pub(crate) fn check_delay(what: &'static str, delay_s: f64) -> Result<(), LtiError> {
    if !delay_s.is_finite() || delay_s < 0.0 {
        return Err(LtiError::InvalidDelay { what, delay_s });
    }
    Ok(())
}

fn fmt_factor(f: &Factor, sig: usize) -> String {
    let term = |c: f64, v: &str| {
        if c < 0.0 {
            format!(" - {}{v}", fmt_short(-c, sig))
        } else {
            format!(" + {}{v}", fmt_short(c, sig))
        }
    };
    match *f {
        Factor::First { t_s } => format!("(1{})", term(t_s, "s")),
        Factor::Second { a_s, b_s2 } => {
            let a = if a_s == 0.0 {
                String::new()
            } else {
                term(a_s, "s")
            };
            format!("(1{a}{})", term(b_s2, "s^2"))
        }
    }
}

impl TimeConstantForm {
    /// Builds the transfer function.
    ///
    /// # Errors
    /// Non-finite gain or factors, invalid delay.
    pub fn to_tf(&self) -> Result<TransferFunction, LtiError> {
        TransferFunction::from_time_constants(
            self.gain,
            &self.zeros,
            &self.poles,
            self.integrators,
            self.delay_s,
        )
    }

    /// Formats with `sig` significant digits, e.g.
    /// `1.6247 (1 - 0.1569s) / (1 + 0.0329s + 0.0024s^2) e^{-0.0632s}`.
    pub fn format(&self, sig: usize) -> String {
        // Equal consecutive factors (as printed) are grouped as (..)^k.
        let group = |fs: &[Factor]| -> String {
            let txt: Vec<String> = fs.iter().map(|f| fmt_factor(f, sig)).collect();
            let mut out = String::new();
            let mut i = 0;
            while i < txt.len() {
                let mut k = 1;
                while i + k < txt.len() && txt[i + k] == txt[i] {
                    k += 1;
                }
                out.push(' ');
                out.push_str(&txt[i]);
                if k > 1 {
                    out.push_str(&format!("^{k}"));
                }
                i += k;
            }
            out
        };
        let mut s = fmt_short(self.gain, sig);
        s.push_str(&group(&self.zeros));
        if self.integrators < 0 {
            let k = -self.integrators;
            if k == 1 {
                s.push_str(" s");
            } else {
                s.push_str(&format!(" s^{k}"));
            }
        }
        if !self.poles.is_empty() || self.integrators > 0 {
            s.push_str(" /");
            if self.integrators > 0 {
                if self.integrators == 1 {
                    s.push_str(" s");
                } else {
                    s.push_str(&format!(" s^{}", self.integrators));
                }
            }
            s.push_str(&group(&self.poles));
        }
        if self.delay_s > 0.0 {
            s.push_str(&format!(" e^{{-{}s}}", fmt_short(self.delay_s, sig)));
        }
        s
    }
}

/// Splits the non-zero roots of a polynomial into time-constant factors.
fn factors_of(roots: &[Complex64]) -> Vec<Factor> {
    let mut out = Vec::new();
    let mut used = vec![false; roots.len()];
    for i in 0..roots.len() {
        if used[i] {
            continue;
        }
        used[i] = true;
        let r = roots[i];
        if r.im == 0.0 {
            out.push(Factor::First { t_s: -1.0 / r.re });
        } else if r.im.abs() <= 1e-6 * r.norm() {
            // A double real root splits into a complex pair of relative size
            // ~sqrt(eps) in the eigenvalue solver: report it as (1 + T s)^2.
            if let Some(j) = (i + 1..roots.len()).find(|&j| !used[j] && roots[j] == r.conj()) {
                used[j] = true;
            }
            out.push(Factor::First { t_s: -1.0 / r.re });
            out.push(Factor::First { t_s: -1.0 / r.re });
        } else {
            // partner
            if let Some(j) = (i + 1..roots.len()).find(|&j| !used[j] && roots[j] == r.conj()) {
                used[j] = true;
            }
            let m2 = r.norm_sqr();
            out.push(Factor::Second {
                a_s: -2.0 * r.re / m2,
                b_s2: 1.0 / m2,
            });
        }
    }
    out
}

impl TransferFunction {
    /// Builds `num/den e^{-delay_s s}` from polynomials.
    ///
    /// # Errors
    /// [`LtiError::ZeroDenominator`] when `den` is zero,
    /// [`LtiError::InvalidDelay`] for a negative or non-finite delay.
    pub fn new(num: Polynomial, den: Polynomial, delay_s: f64) -> Result<Self, LtiError> {
        if den.is_zero() {
            return Err(LtiError::ZeroDenominator {
                what: "transfer function",
            });
        }
        check_delay("transfer function", delay_s)?;
        Ok(Self { num, den, delay_s })
    }

    /// Builds from DESCENDING coefficient slices (MATLAB order).
    ///
    /// # Errors
    /// As [`TransferFunction::new`], plus NaN/inf/empty coefficients (named
    /// "numerator" or "denominator").
    pub fn from_descending(num: &[f64], den: &[f64], delay_s: f64) -> Result<Self, LtiError> {
        let n = Polynomial::from_descending_named("numerator", num)?;
        let d = Polynomial::from_descending_named("denominator", den)?;
        Self::new(n, d, delay_s)
    }

    /// Builds from ASCENDING coefficient slices.
    ///
    /// # Errors
    /// As [`TransferFunction::from_descending`].
    pub fn from_ascending(num: &[f64], den: &[f64], delay_s: f64) -> Result<Self, LtiError> {
        let n = Polynomial::new_named("numerator", num)?;
        let d = Polynomial::new_named("denominator", den)?;
        Self::new(n, d, delay_s)
    }

    /// The constant (static gain) transfer function `k`.
    ///
    /// # Errors
    /// Non-finite `k`.
    pub fn gain(k: f64) -> Result<Self, LtiError> {
        Self::new(Polynomial::new_named("gain", &[k])?, Polynomial::one(), 0.0)
    }

    /// The pure delay `e^{-delay_s s}`.
    ///
    /// # Errors
    /// Invalid delay.
    pub fn pure_delay(delay_s: f64) -> Result<Self, LtiError> {
        Self::new(Polynomial::one(), Polynomial::one(), delay_s)
    }

    /// The integrator `1/s`.
    pub fn integrator() -> Self {
        Self {
            num: Polynomial::one(),
            den: Polynomial::x(),
            delay_s: 0.0,
        }
    }

    /// The paper's time-constant form (Ref: [Paper, eq. (1)] and following).
    ///
    /// # Formula
    /// ```text
    /// G(s) = gain * prod_i z_i(s) / (s^k prod_j p_j(s)) * exp(-delay_s s)
    /// z, p = (1 + T s) or (1 + a s + b s^2);  k = integrators (k < 0: s^|k| on top)
    /// ```
    ///
    /// # Errors
    /// Non-finite gain/factors, invalid delay, or a zero denominator factor.
    ///
    /// # Examples
    /// ```
    /// use imcpitch::lti::{Factor, TransferFunction};
    /// // Ref: [Paper, eq. (1)]
    /// let g = TransferFunction::from_time_constants(
    ///     1.6247,
    ///     &[Factor::First { t_s: -0.1569 }],
    ///     &[Factor::Second { a_s: 0.0329, b_s2: 0.0024 }],
    ///     0,
    ///     0.0632,
    /// ).unwrap();
    /// approx::assert_relative_eq!(g.dc_gain(), 1.6247, max_relative = 1e-15);
    /// ```
    pub fn from_time_constants(
        gain: f64,
        zeros: &[Factor],
        poles: &[Factor],
        integrators: i32,
        delay_s: f64,
    ) -> Result<Self, LtiError> {
        check_finite("time-constant gain", &[gain])?;
        if integrators.unsigned_abs() > 16 {
            return Err(LtiError::InvalidArgument {
                what: "time-constant integrators",
                value: f64::from(integrators),
                expected: "a count between -16 and 16",
            });
        }
        let mut num = Polynomial::from_vec_unchecked(vec![gain]);
        for z in zeros {
            z.check()?;
            num = &num * &z.polynomial();
        }
        let mut den = Polynomial::one();
        for p in poles {
            p.check()?;
            den = &den * &p.polynomial();
        }
        let sk = Polynomial::x().powi(integrators.unsigned_abs());
        if integrators > 0 {
            den = &den * &sk;
        } else if integrators < 0 {
            num = &num * &sk;
        }
        Self::new(num, den, delay_s)
    }

    /// Numerator polynomial (ascending in `s`).
    pub fn num(&self) -> &Polynomial {
        &self.num
    }

    /// Denominator polynomial (ascending in `s`).
    pub fn den(&self) -> &Polynomial {
        &self.den
    }

    /// Dead time, s.
    pub fn delay_s(&self) -> f64 {
        self.delay_s
    }

    /// The same rational part with another delay.
    ///
    /// # Errors
    /// Invalid delay.
    pub fn with_delay(&self, delay_s: f64) -> Result<Self, LtiError> {
        check_delay("with_delay", delay_s)?;
        Ok(Self {
            num: self.num.clone(),
            den: self.den.clone(),
            delay_s,
        })
    }

    /// The rational part `num/den` (delay dropped).
    pub fn rational_part(&self) -> Self {
        Self {
            num: self.num.clone(),
            den: self.den.clone(),
            delay_s: 0.0,
        }
    }

    /// Evaluates `G(s)` at a complex point, delay included exactly.
    pub fn eval(&self, s: Complex64) -> Complex64 {
        let r = self.num.eval_complex(s) / self.den.eval_complex(s);
        if self.delay_s == 0.0 {
            r
        } else {
            r * (-s * self.delay_s).exp()
        }
    }

    /// Poles (roots of the denominator; no cancellation is done, see [`TransferFunction::minreal`]).
    ///
    /// # Errors
    /// Root-finder failure.
    pub fn poles(&self) -> Result<Vec<Complex64>, LtiError> {
        self.den.roots()
    }

    /// Zeros (roots of the numerator).
    ///
    /// # Errors
    /// Root-finder failure.
    pub fn zeros(&self) -> Result<Vec<Complex64>, LtiError> {
        self.num.roots()
    }

    /// DC gain `G(0)`. Common roots at `s = 0` are cancelled first; an excess
    /// of integrators gives `+-inf` (sign of the ratio of the lowest non-zero
    /// coefficients), an excess of differentiators gives `0`. A zero
    /// numerator gives `0`.
    pub fn dc_gain(&self) -> f64 {
        if self.num.is_zero() {
            return 0.0;
        }
        let kn = self.num.zero_root_multiplicity();
        let kd = self.den.zero_root_multiplicity();
        let r = self.num.lowest_nonzero_coeff() / self.den.lowest_nonzero_coeff();
        match kn.cmp(&kd) {
            std::cmp::Ordering::Equal => r,
            std::cmp::Ordering::Greater => 0.0,
            std::cmp::Ordering::Less => r.signum() * f64::INFINITY,
        }
    }

    /// Relative degree `deg den - deg num` (negative: improper).
    pub fn relative_degree(&self) -> i64 {
        if self.num.is_zero() {
            return i64::MAX;
        }
        self.den.degree() as i64 - self.num.degree() as i64
    }

    /// `deg num <= deg den`.
    pub fn is_proper(&self) -> bool {
        self.relative_degree() >= 0
    }

    /// `deg num < deg den`.
    pub fn is_strictly_proper(&self) -> bool {
        self.relative_degree() > 0
    }

    /// Returns `Err(NotProper)` naming `what` unless proper.
    ///
    /// # Errors
    /// [`LtiError::NotProper`].
    pub fn require_proper(&self, what: &'static str) -> Result<(), LtiError> {
        if self.is_proper() {
            Ok(())
        } else {
            Err(LtiError::NotProper {
                what,
                num_degree: self.num.degree(),
                den_degree: self.den.degree(),
            })
        }
    }

    /// `k * G`.
    pub fn scale(&self, k: f64) -> Self {
        Self {
            num: self.num.scale(k),
            den: self.den.clone(),
            delay_s: self.delay_s,
        }
    }

    /// Series connection `self * other` (delays add).
    pub fn series(&self, other: &TransferFunction) -> Self {
        Self {
            num: &self.num * &other.num,
            den: &self.den * &other.den,
            delay_s: self.delay_s + other.delay_s,
        }
    }

    /// Parallel connection `self + other`.
    ///
    /// # Errors
    /// [`LtiError::DelayMismatch`] when the delays differ (the sum is then not
    /// a rational function times one delay; evaluate it as a closure instead).
    pub fn parallel(&self, other: &TransferFunction) -> Result<Self, LtiError> {
        if self.delay_s != other.delay_s {
            return Err(LtiError::DelayMismatch {
                what: "parallel",
                delay_a_s: self.delay_s,
                delay_b_s: other.delay_s,
            });
        }
        if self.den == other.den {
            return Ok(Self {
                num: &self.num + &other.num,
                den: self.den.clone(),
                delay_s: self.delay_s,
            });
        }
        Ok(Self {
            num: &(&self.num * &other.den) + &(&other.num * &self.den),
            den: &self.den * &other.den,
            delay_s: self.delay_s,
        })
    }

    /// `self - other`.
    ///
    /// # Errors
    /// As [`TransferFunction::parallel`].
    pub fn sub(&self, other: &TransferFunction) -> Result<Self, LtiError> {
        self.parallel(&other.scale(-1.0))
    }

    /// Negative feedback `G / (1 + G H)`.
    ///
    /// # Errors
    /// [`LtiError::DelayInLoop`] when `G` or `H` has a dead time (the closed
    /// loop is not rational); [`LtiError::ZeroDenominator`] when `1 + G H == 0`.
    pub fn feedback(&self, h: &TransferFunction) -> Result<Self, LtiError> {
        self.feedback_signed(h, -1.0)
    }

    /// Positive feedback `G / (1 - G H)`.
    ///
    /// # Errors
    /// As [`TransferFunction::feedback`].
    pub fn positive_feedback(&self, h: &TransferFunction) -> Result<Self, LtiError> {
        self.feedback_signed(h, 1.0)
    }

    /// Unity negative feedback `G / (1 + G)`.
    ///
    /// # Errors
    /// As [`TransferFunction::feedback`].
    pub fn unity_feedback(&self) -> Result<Self, LtiError> {
        self.feedback(&Self {
            num: Polynomial::one(),
            den: Polynomial::one(),
            delay_s: 0.0,
        })
    }

    fn feedback_signed(&self, h: &TransferFunction, sign: f64) -> Result<Self, LtiError> {
        let loop_delay = self.delay_s + h.delay_s;
        if loop_delay > 0.0 {
            return Err(LtiError::DelayInLoop {
                what: "feedback",
                delay_s: loop_delay,
            });
        }
        // G/(1 - sign G H) = Ng Dh / (Dg Dh - sign Ng Nh)
        let num = &self.num * &h.den;
        let den = &(&self.den * &h.den) - &(&self.num * &h.num).scale(sign);
        if den.is_zero() {
            return Err(LtiError::ZeroDenominator {
                what: "feedback (1 + G H is identically zero)",
            });
        }
        Ok(Self {
            num,
            den,
            delay_s: 0.0,
        })
    }

    /// `1/G` (for IMC's `G_-^{-1}`); may be improper.
    ///
    /// # Errors
    /// [`LtiError::NotInvertible`] for a zero numerator or a dead time (its
    /// inverse is a non-causal prediction).
    pub fn inverse(&self) -> Result<Self, LtiError> {
        if self.num.is_zero() {
            return Err(LtiError::NotInvertible {
                what: "inverse",
                reason: "the numerator is zero",
            });
        }
        if self.delay_s > 0.0 {
            return Err(LtiError::NotInvertible {
                what: "inverse",
                reason: "a dead time has no causal inverse; invert rational_part() instead",
            });
        }
        Ok(Self {
            num: self.den.clone(),
            den: self.num.clone(),
            delay_s: 0.0,
        })
    }

    /// Cancels pole-zero pairs closer than `tol` (relative to `max(1, |p|)`),
    /// like MATLAB's `minreal`, then scales so that the denominator is monic.
    ///
    /// # Errors
    /// Root-finder failure.
    pub fn minreal(&self, tol: f64) -> Result<Self, LtiError> {
        let (n, d) = Polynomial::cancel_common_roots(&self.num, &self.den, tol)?;
        Ok(Self {
            num: n,
            den: d,
            delay_s: self.delay_s,
        }
        .normalized())
    }

    /// Scales numerator and denominator so that the denominator is monic
    /// (leading coefficient 1). The function is unchanged.
    pub fn normalized(&self) -> Self {
        let l = self.den.leading_coeff();
        Self {
            num: self.num.scale(1.0 / l),
            den: self.den.scale(1.0 / l),
            delay_s: self.delay_s,
        }
    }

    /// Scales so that the lowest non-zero denominator coefficient is 1 (the
    /// time-constant normalisation, `D(s) = s^k (1 + ...)`).
    pub fn normalized_time_constant(&self) -> Self {
        let l = self.den.lowest_nonzero_coeff();
        Self {
            num: self.num.scale(1.0 / l),
            den: self.den.scale(1.0 / l),
            delay_s: self.delay_s,
        }
    }

    /// Factors into the time-constant form (roots at the origin become
    /// integrators / differentiators, roots with `|r| <= 1e-10 max(1, max|r|)` are
    /// treated as at the origin). The gain is the ratio of the lowest non-zero
    /// coefficients.
    ///
    /// # Errors
    /// Root-finder failure.
    pub fn time_constant_factors(&self) -> Result<TimeConstantForm, LtiError> {
        let split = |p: &Polynomial| -> Result<(usize, Vec<Complex64>), LtiError> {
            let r = p.roots()?;
            let m = r.iter().fold(1.0_f64, |a, z| a.max(z.norm()));
            let (zero, rest): (Vec<Complex64>, Vec<Complex64>) =
                r.into_iter().partition(|z| z.norm() <= 1e-10 * m);
            Ok((zero.len(), rest))
        };
        let (kn, zr) = split(&self.num)?;
        let (kd, pr) = split(&self.den)?;
        // Gain: N(s)/D(s) = c_n prod(s - z) / (c_d prod(s - p)); each (s - r) = -r (1 + s/(-r)).
        let prod = |rs: &[Complex64]| rs.iter().fold(Complex64::new(1.0, 0.0), |a, r| a * (-r));
        let gain =
            self.num.leading_coeff() * prod(&zr).re / (self.den.leading_coeff() * prod(&pr).re);
        Ok(TimeConstantForm {
            gain,
            integrators: kd as i32 - kn as i32,
            zeros: factors_of(&zr),
            poles: factors_of(&pr),
            delay_s: self.delay_s,
        })
    }

    /// The time-constant form as text with 4 significant digits, e.g.
    /// `1.625 (1 - 0.1569s) / (1 + 0.0329s + 0.0024s^2) e^{-0.0632s}`.
    /// Falls back to the polynomial form if the roots cannot be computed.
    pub fn time_constant_form(&self) -> String {
        self.time_constant_form_sig(4)
    }

    /// As [`TransferFunction::time_constant_form`] with `sig` significant digits.
    pub fn time_constant_form_sig(&self, sig: usize) -> String {
        match self.time_constant_factors() {
            Ok(f) => f.format(sig),
            Err(_) => self.to_string(),
        }
    }
}

impl Mul for &TransferFunction {
    type Output = TransferFunction;
    /// Series connection.
    fn mul(self, o: &TransferFunction) -> TransferFunction {
        self.series(o)
    }
}

impl fmt::Display for TransferFunction {
    /// Polynomial form, highest power first:
    /// `(-106.2 s + 677) / (s^2 + 13.69 s + 416.7) e^{-0.0632 s}`; honours `{:.N}`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let p = f.precision();
        write!(f, "(")?;
        fmt_poly(&self.num, "s", p, f)?;
        write!(f, ") / (")?;
        fmt_poly(&self.den, "s", p, f)?;
        write!(f, ")")?;
        if self.delay_s > 0.0 {
            match p {
                Some(pr) => write!(f, " e^{{-{:.pr$} s}}", self.delay_s)?,
                None => write!(f, " e^{{-{} s}}", self.delay_s)?,
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn qd() -> TransferFunction {
        TransferFunction::from_descending(&[-106.2, 677.0], &[1.0, 13.69, 416.7], 0.0632).unwrap()
    }

    #[test]
    fn errors_name_the_fault() {
        let e = TransferFunction::from_descending(&[1.0], &[0.0, 0.0], 0.0).unwrap_err();
        assert!(
            e.to_string().contains("denominator is the zero polynomial"),
            "{e}"
        );
        let e = TransferFunction::from_descending(&[1.0], &[1.0, f64::NAN], 0.0).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("denominator: coefficient 1 is NaN"),
            "{e}"
        );
        let e = TransferFunction::from_descending(&[1.0], &[1.0, 1.0], -0.1).unwrap_err();
        assert!(e.to_string().contains("delay_s = -0.1"), "{e}");
    }

    #[test]
    fn display_forms() {
        let g = qd();
        assert_eq!(
            g.to_string(),
            "(-106.2 s + 677) / (s^2 + 13.69 s + 416.7) e^{-0.0632 s}"
        );
        // Ref: [Paper, eq. (1)]: 1.6247(1-0.1569s)/(1+0.0329s+0.0024s^2) e^{-0.0632s}
        assert_eq!(
            g.time_constant_form_sig(2),
            "1.6 (1 - 0.16s) / (1 + 0.033s + 0.0024s^2) e^{-0.063s}"
        );
        assert_eq!(
            g.time_constant_form_sig(5),
            "1.6247 (1 - 0.15687s) / (1 + 0.032853s + 0.0023998s^2) e^{-0.0632s}"
        );
    }

    #[test]
    fn time_constant_roundtrip_with_integrator() {
        let g = TransferFunction::from_time_constants(
            2.0,
            &[Factor::First { t_s: 0.22 }],
            &[Factor::First { t_s: 0.5 }, Factor::First { t_s: 0.5 }],
            -1,
            0.0,
        )
        .unwrap();
        let f = g.time_constant_factors().unwrap();
        assert_eq!(f.integrators, -1);
        // Ref: [Paper, eq. (25)] style: s (1 + 0.22 s) / (1 + 0.5 s)^2.
        assert_eq!(g.time_constant_form(), "2 (1 + 0.22s) s / (1 + 0.5s)^2");
        approx::assert_relative_eq!(f.gain, 2.0, max_relative = 1e-12);
        assert_eq!(g.dc_gain(), 0.0);
        let i = TransferFunction::integrator().series(&g.inverse().unwrap());
        assert_eq!(i.dc_gain(), f64::INFINITY);
    }

    #[test]
    fn feedback_rejects_delay() {
        let e = qd().unity_feedback().unwrap_err();
        assert!(matches!(e, LtiError::DelayInLoop { .. }));
        assert!(e.to_string().contains("DiscreteBlock"));
        let cl = qd().rational_part().unity_feedback().unwrap();
        approx::assert_relative_eq!(cl.dc_gain(), 677.0 / (416.7 + 677.0), max_relative = 1e-14);
    }

    #[test]
    fn minreal_cancels() {
        let g = TransferFunction::from_descending(&[1.0, 1.0], &[1.0, 3.0, 2.0], 0.0).unwrap();
        let m = g.minreal(1e-8).unwrap();
        assert_eq!(m.den().degree(), 1);
        approx::assert_relative_eq!(m.dc_gain(), 0.5, max_relative = 1e-12);
    }
}
