//! Compensated (double-double) evaluation of real polynomials, for the
//! discrete transfer functions whose values near `z = 1` are small
//! differences of O(1) coefficients.
//!
//! At fast sampling a `z^{-1}` denominator `D(q)` is a sum of O(1..10)
//! coefficients that cancel to `~(w Ts)^n` near `q = 1` (1e-8 for a 4th-order
//! loop at 1 ms): plain Horner keeps only `eps * sum|a_j| / |D(q)|` of it
//! (a relative 5e-8, which moved a flat sensitivity peak by 2e-5 rad/s).
//! Horner in double-double arithmetic (error-free transformations) is as
//! accurate as evaluation in twice the working precision.
//!
//! Ref: Dekker, "A floating-point technique for extending the available
//! precision", Numer. Math. 18, 1971 (TwoSum, TwoProduct); Graillat, Langlois
//! & Louvet, "Compensated Horner scheme", 2005.

use num_complex::Complex64;

/// `a + b = s + e` exactly (Knuth's TwoSum).
#[inline]
fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

/// `a * b = p + e` exactly (fused multiply-add).
#[inline]
fn two_prod(a: f64, b: f64) -> (f64, f64) {
    let p = a * b;
    (p, a.mul_add(b, -p))
}

/// A double-double number `hi + lo`, `|lo| <= ulp(hi) / 2`.
#[derive(Debug, Clone, Copy, Default)]
struct Dd {
    hi: f64,
    lo: f64,
}

impl Dd {
    #[inline]
    fn add(self, o: Dd) -> Dd {
        let (s, e) = two_sum(self.hi, o.hi);
        let e = e + self.lo + o.lo;
        let (hi, lo) = two_sum(s, e);
        Dd { hi, lo }
    }

    #[inline]
    fn mul_f64(self, x: f64) -> Dd {
        let (p, e) = two_prod(self.hi, x);
        let e = e + self.lo * x;
        let (hi, lo) = two_sum(p, e);
        Dd { hi, lo }
    }

    #[inline]
    fn neg(self) -> Dd {
        Dd {
            hi: -self.hi,
            lo: -self.lo,
        }
    }

    #[inline]
    fn value(self) -> f64 {
        self.hi + self.lo
    }
}

/// `sum_k c[k] x^k` for ASCENDING real `c` at a complex `x`, in double-double
/// Horner (relative error `~eps` unless the value is below `eps^2` times
/// `sum|c_k||x|^k`).
pub(crate) fn eval_complex(c: &[f64], x: Complex64) -> Complex64 {
    let (mut re, mut im) = (Dd::default(), Dd::default());
    for &ck in c.iter().rev() {
        // (re + i im)(x.re + i x.im) + ck
        let new_re = re.mul_f64(x.re).add(im.mul_f64(x.im).neg());
        let new_im = re.mul_f64(x.im).add(im.mul_f64(x.re));
        re = new_re.add(Dd { hi: ck, lo: 0.0 });
        im = new_im;
    }
    Complex64::new(re.value(), im.value())
}

/// A polynomial's coefficients in double-double, ASCENDING.
#[derive(Debug, Clone, PartialEq, Default)]
pub(crate) struct DdPoly(Vec<[f64; 2]>);

impl DdPoly {
    /// The coefficients of `p(1 - w)` in powers of `w`, from the ASCENDING
    /// coefficients of `p(q)` (Taylor shift in double-double: the low-order
    /// ones, `p(1)`, `-p'(1)`, .., are small differences of the large ones).
    pub(crate) fn shifted_to_one_minus(c: &[f64]) -> Self {
        let n = c.len();
        // p(q) at q = 1 - w: Taylor shift of p by +1 (q = 1 + v), then v = -w.
        let mut a: Vec<Dd> = c.iter().map(|&v| Dd { hi: v, lo: 0.0 }).collect();
        for i in 0..n {
            for j in (i..n.saturating_sub(1)).rev() {
                a[j] = a[j].add(a[j + 1]);
            }
        }
        Self(
            a.iter()
                .enumerate()
                .map(|(k, d)| {
                    let d = if k % 2 == 1 { d.neg() } else { *d };
                    [d.hi, d.lo]
                })
                .collect(),
        )
    }

    /// `sum_k c_k w^k` at a complex `w`, double-double Horner.
    pub(crate) fn eval(&self, w: Complex64) -> Complex64 {
        let (mut re, mut im) = (Dd::default(), Dd::default());
        for &[hi, lo] in self.0.iter().rev() {
            let new_re = re.mul_f64(w.re).add(im.mul_f64(w.im).neg());
            let new_im = re.mul_f64(w.im).add(im.mul_f64(w.re));
            re = new_re.add(Dd { hi, lo });
            im = new_im;
        }
        Complex64::new(re.value(), im.value())
    }
}

/// `1 - e^{-j theta}` to full relative precision (`2 sin^2(theta/2) + j sin theta`).
pub(crate) fn one_minus_unit(theta: f64) -> Complex64 {
    let s = (0.5 * theta).sin();
    Complex64::new(2.0 * s * s, theta.sin())
}

/// `sum_k c[k]` in double-double (the exactly rounded sum unless it cancels
/// below `eps^2 sum|c_k|`).
pub(crate) fn sum(c: &[f64]) -> f64 {
    c.iter()
        .fold(Dd::default(), |acc, &v| acc.add(Dd { hi: v, lo: 0.0 }))
        .value()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recovers_what_plain_horner_cancels() {
        // (1 - q)^6 at q = 1 - 1e-3: 1e-18, from coefficients up to 20.
        let c = [1.0, -6.0, 15.0, -20.0, 15.0, -6.0, 1.0];
        let q = 1.0 - 1e-3;
        let v = eval_complex(&c, Complex64::new(q, 0.0));
        let exact = (1.0f64 - q).powi(6); // 1 - q is exact here
        assert!((v.re - exact).abs() <= 1e-12 * exact, "{} vs {exact}", v.re);
        let plain = c.iter().rev().fold(0.0, |a, &k| a * q + k);
        assert!(
            (plain - exact).abs() > 1e-3 * exact,
            "plain Horner was expected to lose it"
        );
        // 1e16 + 1 - 1e16 = 1.
        assert_eq!(sum(&[1e16, 1.0, -1e16]), 1.0);
        // (1 - q)^6 = w^6 in w = 1 - q: the shift is exact here.
        let w = DdPoly::shifted_to_one_minus(&c);
        assert_eq!(
            w.0.iter().map(|d| d[0]).collect::<Vec<_>>(),
            [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0]
        );
        // 1 - cos(t) = t^2/2 - t^4/24 + t^6/720 - ..., to full relative
        // precision (1 - cos(t) computed directly keeps only 2e-10 of it).
        let t: f64 = 1e-3;
        let x = one_minus_unit(t);
        let series = t * t / 2.0 - t.powi(4) / 24.0 + t.powi(6) / 720.0;
        assert!(
            (x.re - series).abs() <= 2.0 * f64::EPSILON * series,
            "{} vs {series}",
            x.re
        );
        assert_eq!(x.im, t.sin());
    }
}
