//! Real polynomials in one variable.
//!
//! **Coefficient order: ASCENDING powers everywhere in this module**:
//! `coeffs[k]` multiplies `x^k`, so `[677.0, -106.2]` is `677 - 106.2 x`.
//! Use [`Polynomial::from_descending`] for the MATLAB / python-control order.

use std::fmt;
use std::ops::{Add, Mul, Neg, Sub};

use nalgebra::DMatrix;
use num_complex::Complex64;
use serde::{Deserialize, Serialize};

use super::LtiError;

/// A real polynomial with ascending coefficients and no zero leading
/// (highest-order) coefficient, except the zero polynomial which is `[0.0]`.
///
/// # Formula
/// ```text
/// p(x) = c[0] + c[1] x + ... + c[n] x^n,   c[n] != 0 (n = degree)
/// ```
///
/// # Examples
/// ```
/// use imcpitch::lti::Polynomial;
/// let p = Polynomial::new(&[677.0, -106.2]).unwrap();
/// approx::assert_relative_eq!(p.eval(1.0), 570.8, epsilon = 1e-12);
/// ```
///
/// Serialised (serde) as the plain list of ASCENDING coefficients;
/// deserialisation validates like [`Polynomial::new`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(into = "Vec<f64>", try_from = "Vec<f64>")]
pub struct Polynomial {
    coeffs: Vec<f64>,
}

impl From<Polynomial> for Vec<f64> {
    fn from(p: Polynomial) -> Self {
        p.coeffs
    }
}

impl TryFrom<Vec<f64>> for Polynomial {
    type Error = LtiError;
    fn try_from(v: Vec<f64>) -> Result<Self, LtiError> {
        Polynomial::new(&v)
    }
}

pub(crate) fn check_finite(what: &'static str, c: &[f64]) -> Result<(), LtiError> {
    if c.is_empty() {
        return Err(LtiError::EmptyCoefficients { what });
    }
    for (index, &value) in c.iter().enumerate() {
        if !value.is_finite() {
            return Err(LtiError::NonFiniteCoefficient { what, index, value });
        }
    }
    Ok(())
}

impl Polynomial {
    /// Builds a polynomial from ASCENDING coefficients; leading zeros are trimmed.
    ///
    /// # Errors
    /// [`LtiError::EmptyCoefficients`] for an empty slice,
    /// [`LtiError::NonFiniteCoefficient`] for NaN or infinite entries.
    pub fn new(coeffs_ascending: &[f64]) -> Result<Self, LtiError> {
        Self::new_named("polynomial", coeffs_ascending)
    }

    /// As [`Polynomial::new`], naming the input in error messages (e.g. "numerator").
    ///
    /// # Errors
    /// As [`Polynomial::new`].
    pub fn new_named(what: &'static str, coeffs_ascending: &[f64]) -> Result<Self, LtiError> {
        check_finite(what, coeffs_ascending)?;
        Ok(Self::from_vec_unchecked(coeffs_ascending.to_vec()))
    }

    /// Builds a polynomial from DESCENDING coefficients (MATLAB order):
    /// `[1.0, 13.69, 416.7]` is `x^2 + 13.69 x + 416.7`.
    ///
    /// # Errors
    /// As [`Polynomial::new`].
    pub fn from_descending(coeffs_descending: &[f64]) -> Result<Self, LtiError> {
        Self::from_descending_named("polynomial", coeffs_descending)
    }

    /// As [`Polynomial::from_descending`], naming the input in error messages.
    ///
    /// # Errors
    /// As [`Polynomial::new`].
    pub fn from_descending_named(
        what: &'static str,
        coeffs_descending: &[f64],
    ) -> Result<Self, LtiError> {
        check_finite(what, coeffs_descending)?;
        let mut v = coeffs_descending.to_vec();
        v.reverse();
        Ok(Self::from_vec_unchecked(v))
    }

    /// Internal constructor: trims, assumes finite entries.
    pub(crate) fn from_vec_unchecked(mut v: Vec<f64>) -> Self {
        while v.len() > 1 && v[v.len() - 1] == 0.0 {
            v.pop();
        }
        if v.is_empty() {
            v.push(0.0);
        }
        Self { coeffs: v }
    }

    /// The monic polynomial with the given roots, times `leading`.
    ///
    /// Complex roots must come in conjugate pairs (matched to a relative
    /// tolerance of 1e-9); the result is real.
    ///
    /// # Formula
    /// ```text
    /// p(x) = leading * prod_i (x - r_i)
    /// ```
    ///
    /// # Errors
    /// [`LtiError::NonFiniteCoefficient`] for non-finite roots or gain,
    /// [`LtiError::UnpairedComplexRoot`] when a complex root has no conjugate.
    ///
    /// # Examples
    /// ```
    /// use imcpitch::lti::Polynomial;
    /// use num_complex::Complex64;
    /// let p = Polynomial::from_roots(&[Complex64::new(-1.0, 2.0), Complex64::new(-1.0, -2.0)], 1.0).unwrap();
    /// assert_eq!(p.coeffs(), &[5.0, 2.0, 1.0]);
    /// ```
    pub fn from_roots(roots: &[Complex64], leading: f64) -> Result<Self, LtiError> {
        if !leading.is_finite() {
            return Err(LtiError::NonFiniteCoefficient {
                what: "from_roots leading coefficient",
                index: 0,
                value: leading,
            });
        }
        for (index, r) in roots.iter().enumerate() {
            if !r.re.is_finite() || !r.im.is_finite() {
                return Err(LtiError::NonFiniteCoefficient {
                    what: "from_roots root",
                    index,
                    value: if r.re.is_finite() { r.im } else { r.re },
                });
            }
        }
        // Pair complex roots with their conjugates, then multiply real
        // quadratics (x^2 - 2 Re r x + |r|^2) so that the product is real.
        let mut used = vec![false; roots.len()];
        let mut p = Self::from_vec_unchecked(vec![leading]);
        for i in 0..roots.len() {
            if used[i] {
                continue;
            }
            used[i] = true;
            let r = roots[i];
            let scale = r.norm().max(1.0);
            if r.im.abs() <= 1e-12 * scale {
                p = &p * &Self::from_vec_unchecked(vec![-r.re, 1.0]);
                continue;
            }
            let mut best: Option<(usize, f64)> = None;
            for (j, rj) in roots.iter().enumerate() {
                if used[j] {
                    continue;
                }
                let d = (rj - r.conj()).norm();
                if d <= 1e-9 * scale && best.is_none_or(|(_, bd)| d < bd) {
                    best = Some((j, d));
                }
            }
            match best {
                Some((j, _)) => {
                    used[j] = true;
                    let re = 0.5 * (r.re + roots[j].re);
                    let im = 0.5 * (r.im.abs() + roots[j].im.abs());
                    p = &p * &Self::from_vec_unchecked(vec![re * re + im * im, -2.0 * re, 1.0]);
                }
                None => {
                    return Err(LtiError::UnpairedComplexRoot {
                        index: i,
                        re: r.re,
                        im: r.im,
                    })
                }
            }
        }
        Ok(p)
    }

    /// The polynomial with the given real roots, times `leading`.
    ///
    /// # Errors
    /// [`LtiError::NonFiniteCoefficient`] for non-finite input.
    pub fn from_real_roots(roots: &[f64], leading: f64) -> Result<Self, LtiError> {
        let c: Vec<Complex64> = roots.iter().map(|&r| Complex64::new(r, 0.0)).collect();
        Self::from_roots(&c, leading)
    }

    /// The constant polynomial `c` (NaN/inf give an error).
    ///
    /// # Errors
    /// [`LtiError::NonFiniteCoefficient`] if `c` is not finite.
    pub fn constant(c: f64) -> Result<Self, LtiError> {
        Self::new(&[c])
    }

    /// The zero polynomial.
    pub fn zero() -> Self {
        Self { coeffs: vec![0.0] }
    }

    /// The polynomial `1`.
    pub fn one() -> Self {
        Self { coeffs: vec![1.0] }
    }

    /// The polynomial `x` (the Laplace variable `s` in transfer functions).
    pub fn x() -> Self {
        Self {
            coeffs: vec![0.0, 1.0],
        }
    }

    /// Ascending coefficients (`coeffs()[k]` multiplies `x^k`), trimmed.
    pub fn coeffs(&self) -> &[f64] {
        &self.coeffs
    }

    /// Descending coefficients (MATLAB order).
    pub fn coeffs_descending(&self) -> Vec<f64> {
        self.coeffs.iter().rev().copied().collect()
    }

    /// Coefficient of `x^k` (0 beyond the degree).
    pub fn coeff(&self, k: usize) -> f64 {
        self.coeffs.get(k).copied().unwrap_or(0.0)
    }

    /// Degree (the zero polynomial has degree 0; check [`Polynomial::is_zero`]).
    pub fn degree(&self) -> usize {
        self.coeffs.len() - 1
    }

    /// True for the zero polynomial.
    pub fn is_zero(&self) -> bool {
        self.coeffs.len() == 1 && self.coeffs[0] == 0.0
    }

    /// Highest-order coefficient.
    pub fn leading_coeff(&self) -> f64 {
        self.coeffs[self.coeffs.len() - 1]
    }

    /// Number of roots at exactly `x = 0` (leading zero ascending coefficients).
    pub fn zero_root_multiplicity(&self) -> usize {
        if self.is_zero() {
            return 0;
        }
        self.coeffs.iter().take_while(|&&c| c == 0.0).count()
    }

    /// Lowest non-zero coefficient (0 for the zero polynomial): the gain of the
    /// time-constant form.
    pub fn lowest_nonzero_coeff(&self) -> f64 {
        self.coeffs
            .iter()
            .copied()
            .find(|&c| c != 0.0)
            .unwrap_or(0.0)
    }

    /// Removes coefficients of the highest powers whose magnitude is at most
    /// `rel_tol * max|c_k|` (cleans round-off after cancellation).
    pub fn trimmed(&self, rel_tol: f64) -> Self {
        let m = self.coeffs.iter().fold(0.0_f64, |a, c| a.max(c.abs()));
        let mut v = self.coeffs.clone();
        while v.len() > 1 && v[v.len() - 1].abs() <= rel_tol * m {
            v.pop();
        }
        Self::from_vec_unchecked(v)
    }

    /// Horner evaluation at a real point.
    pub fn eval(&self, x: f64) -> f64 {
        self.coeffs.iter().rev().fold(0.0, |acc, &c| acc * x + c)
    }

    /// Horner evaluation at a complex point.
    pub fn eval_complex(&self, x: Complex64) -> Complex64 {
        self.coeffs
            .iter()
            .rev()
            .fold(Complex64::new(0.0, 0.0), |acc, &c| acc * x + c)
    }

    /// `k * p`.
    pub fn scale(&self, k: f64) -> Self {
        Self::from_vec_unchecked(self.coeffs.iter().map(|c| c * k).collect())
    }

    /// Derivative `dp/dx`.
    pub fn derivative(&self) -> Self {
        if self.coeffs.len() == 1 {
            return Self::zero();
        }
        Self::from_vec_unchecked(
            self.coeffs
                .iter()
                .enumerate()
                .skip(1)
                .map(|(k, &c)| c * k as f64)
                .collect(),
        )
    }

    /// `p(k x)`: rescales the variable (used for time-constant forms).
    pub fn compose_scale(&self, k: f64) -> Self {
        let mut f = 1.0;
        let v = self
            .coeffs
            .iter()
            .map(|&c| {
                let r = c * f;
                f *= k;
                r
            })
            .collect();
        Self::from_vec_unchecked(v)
    }

    /// `p^n`.
    pub fn powi(&self, n: u32) -> Self {
        let mut r = Self::one();
        for _ in 0..n {
            r = &r * self;
        }
        r
    }

    /// Roots via the eigenvalues of the (balanced) companion matrix, refined
    /// cluster by cluster: an isolated (simple) root is polished by up to two
    /// Newton steps on `p`; the eigenvalues of a cluster that rounding alone
    /// explains (an `m`-fold root spread over a ring of radius
    /// `O(eps^(1/m))`) are returned as one `m`-fold root, their mean refined
    /// by Newton on `p^(m-1)`; any other cluster keeps the eigenvalues
    /// unpolished (their sum stays the companion matrix's trace). Exact zero
    /// roots (zero low-order coefficients) are returned exactly as `0`. The
    /// zero and constant polynomials have no roots.
    ///
    /// Ref: Golub & Van Loan, ch. 7 (companion matrix, real Schur form); Parlett &
    /// Reinsch (1969) balancing; Wilkinson (1963) and Zeng (2005) for
    /// multiple roots.
    ///
    /// # Errors
    /// [`LtiError::EigenvalueFailure`] if the Schur iteration does not converge;
    /// [`LtiError::BadData`] if a coefficient ratio `c_k / c_n` is beyond
    /// `1e150` (the balancing's squared norms would overflow and it would
    /// never converge)
    /// (not finite).
    ///
    /// # Examples
    /// ```
    /// use imcpitch::lti::Polynomial;
    /// let p = Polynomial::from_descending(&[1.0, -3.0, 2.0]).unwrap();
    /// let mut r: Vec<f64> = p.roots().unwrap().iter().map(|z| z.re).collect();
    /// r.sort_by(f64::total_cmp);
    /// approx::assert_relative_eq!(r[0], 1.0, epsilon = 1e-12);
    /// approx::assert_relative_eq!(r[1], 2.0, epsilon = 1e-12);
    /// ```
    pub fn roots(&self) -> Result<Vec<Complex64>, LtiError> {
        if self.coeffs.len() <= 1 {
            return Ok(Vec::new());
        }
        let nz = self.zero_root_multiplicity();
        let mut out = vec![Complex64::new(0.0, 0.0); nz];
        let c = &self.coeffs[nz..];
        let n = c.len() - 1;
        if n == 0 {
            return Ok(out);
        }
        let lead = c[n];
        if n == 1 {
            out.push(Complex64::new(-c[0] / lead, 0.0));
            return Ok(out);
        }
        // Companion matrix (upper Hessenberg): first row -c[n-1..0]/c[n], ones on the subdiagonal.
        let mut m = DMatrix::<f64>::zeros(n, n);
        for j in 0..n {
            m[(0, j)] = -c[n - 1 - j] / lead;
        }
        for i in 1..n {
            m[(i, i - 1)] = 1.0;
        }
        // Coefficient ratios beyond the f64 range (e.g. 1e-300 x^2 + 1e300)
        // overflow to inf/NaN, and nalgebra's balancing never converges on a
        // non-finite matrix (it loops forever): refuse them here.
        // Ratios beyond 1e150 overflow the balancing's squared norms (and
        // then it never converges either).
        if m.iter().any(|v| v.is_nan() || v.abs() > 1e150) {
            return Err(LtiError::BadData {
                what: "polynomial roots",
                reason: "coefficient ratios beyond 1e150 (the companion matrix's balancing would overflow f64); \
                         rescale the polynomial",
            });
        }
        let _ = nalgebra::linalg::balancing::balance_parlett_reinsch(&mut m);
        let schur = nalgebra::linalg::Schur::try_new(m, f64::EPSILON, 10_000).ok_or(
            LtiError::EigenvalueFailure {
                what: "polynomial roots",
            },
        )?;
        let ev: Vec<Complex64> = schur.complex_eigenvalues().iter().copied().collect();
        let sub = Self::from_vec_unchecked(c.to_vec());
        out.extend(refine_roots(&sub, &ev));
        // Make conjugate pairs exact and real roots exactly real.
        for z in out.iter_mut() {
            let scale = z.norm().max(1e-300);
            if z.im.abs() <= 1e-10 * scale {
                z.im = 0.0;
            }
        }
        symmetrize_conjugates(&mut out);
        Ok(out)
    }

    /// Cancels roots common to `num` and `den` (a `minreal` for SISO
    /// rational functions). Two roots are common when
    /// `|z - p| <= tol * max(1, |p|)`. The leading-coefficient ratio (and
    /// hence the rational function away from the cancelled roots) is kept.
    /// Returns the inputs unchanged when nothing cancels.
    ///
    /// # Errors
    /// [`LtiError::EigenvalueFailure`] from the root finder.
    pub fn cancel_common_roots(
        num: &Polynomial,
        den: &Polynomial,
        tol: f64,
    ) -> Result<(Polynomial, Polynomial), LtiError> {
        if num.is_zero() {
            return Ok((Polynomial::zero(), Polynomial::one()));
        }
        let zs = num.roots()?;
        let ps = den.roots()?;
        let mut zu = vec![false; zs.len()];
        let mut pu = vec![false; ps.len()];
        let mut any = false;
        for (i, z) in zs.iter().enumerate() {
            let mut best: Option<(usize, f64)> = None;
            for (j, p) in ps.iter().enumerate() {
                if pu[j] {
                    continue;
                }
                let d = (z - p).norm();
                if d <= tol * p.norm().max(1.0) && best.is_none_or(|(_, bd)| d < bd) {
                    best = Some((j, d));
                }
            }
            if let Some((j, _)) = best {
                zu[i] = true;
                pu[j] = true;
                any = true;
            }
        }
        if !any {
            return Ok((num.clone(), den.clone()));
        }
        let zr: Vec<Complex64> = zs
            .iter()
            .zip(&zu)
            .filter(|(_, &u)| !u)
            .map(|(z, _)| *z)
            .collect();
        let pr: Vec<Complex64> = ps
            .iter()
            .zip(&pu)
            .filter(|(_, &u)| !u)
            .map(|(p, _)| *p)
            .collect();
        let n = Polynomial::from_roots(&zr, num.leading_coeff())?;
        let d = Polynomial::from_roots(&pr, den.leading_coeff())?;
        Ok((n, d))
    }
}

/// A root is polished by Newton's method only when its first Newton step is
/// below this fraction of the distance to the nearest other eigenvalue (an
/// isolated, simple root). Members of a cluster of a multiple root have
/// steps of the order of the cluster radius and are left to [`refine_roots`]'s
/// cluster treatment (Newton on one member would pull it across the cluster
/// and break the cluster's sum).
const NEWTON_ISOLATION: f64 = 1e-3;

/// Two non-isolated eigenvalues belong to one cluster when they are closer
/// than this many Newton steps (an `m`-fold root splits into a ring of
/// radius `r` whose neighbours are `2 r sin(pi/m) >= r` apart for `m <= 6`,
/// with steps of `r/m`).
const CLUSTER_LINK_STEPS: f64 = 16.0;

/// A cluster of `m` eigenvalues is one `m`-fold root when its radius is at
/// most this factor times the radius that rounding alone spreads an `m`-fold
/// root over.
const MULTIPLE_ROOT_SLACK: f64 = 10.0;

/// Refines the companion-matrix eigenvalues `ev` of `p` (no zero roots).
///
/// Isolated roots get up to two Newton steps on `p` (each kept only if it
/// reduces `|p|`). The other eigenvalues are grouped into clusters; a
/// cluster of `m` members whose radius is within [`MULTIPLE_ROOT_SLACK`] of
/// the rounding radius of an `m`-fold root,
///
/// ```text
/// r_m = (eps * sum_j |c_j| |c|^j / |p^(m)(c)/m!|)^(1/m)      (c = cluster mean)
/// ```
///
/// is returned as the `m`-fold root `c`, refined by Newton's method on
/// `p^(m-1)` (where an `m`-fold root is simple). Any other cluster is kept
/// as the eigenvalues themselves (backward stable: their sum is the exact
/// trace of the companion matrix to round-off).
///
/// Ref: Wilkinson, *Rounding Errors in Algebraic Processes*, 1963, ch. 2
/// (perturbation of multiple roots, `O(eps^(1/m))`); Zeng, "Computing
/// multiple roots of inexact polynomials", Math. Comp. 74, 2005 (cluster
/// mean as the multiple root).
fn refine_roots(p: &Polynomial, ev: &[Complex64]) -> Vec<Complex64> {
    let n = ev.len();
    let d = p.derivative();
    let mut out = ev.to_vec();
    let mut step = vec![0.0_f64; n];
    let mut isolated = vec![false; n];
    for i in 0..n {
        let z = ev[i];
        let (pz, dz) = (p.eval_complex(z), d.eval_complex(z));
        // The Newton step with |p(z)| at least its rounding error: inside a
        // cluster p(z) evaluates to round-off (even to exactly 0), and the
        // step it would give says nothing about the root.
        let p_err = f64::EPSILON * horner_scale(p, z.norm());
        step[i] = if dz.norm() == 0.0 {
            f64::INFINITY
        } else {
            (pz.norm() + p_err) / dz.norm()
        };
        let sep = (0..n)
            .filter(|&j| j != i)
            .map(|j| (ev[j] - z).norm())
            .fold(f64::INFINITY, f64::min);
        isolated[i] = step[i] <= NEWTON_ISOLATION * sep;
        if isolated[i] {
            out[i] = newton_polish(p, &d, z);
        }
    }
    // Single-linkage clusters of the non-isolated eigenvalues; a link radius
    // never exceeds a tenth of the root's magnitude (an infinite Newton step,
    // p' = 0, links nothing far away).
    let reach: Vec<f64> = (0..n)
        .map(|i| (CLUSTER_LINK_STEPS * step[i]).min(0.1 * ev[i].norm()))
        .collect();
    let mut cluster = vec![usize::MAX; n];
    for i in 0..n {
        if isolated[i] || cluster[i] != usize::MAX {
            continue;
        }
        cluster[i] = i;
        let mut stack = vec![i];
        while let Some(k) = stack.pop() {
            for j in 0..n {
                if !isolated[j]
                    && cluster[j] == usize::MAX
                    && (ev[j] - ev[k]).norm() <= reach[j].max(reach[k])
                {
                    cluster[j] = i;
                    stack.push(j);
                }
            }
        }
    }
    for head in 0..n {
        let members: Vec<usize> = (0..n).filter(|&j| cluster[j] == head).collect();
        let m = members.len();
        if m < 2 {
            continue;
        }
        let c = members.iter().map(|&j| ev[j]).sum::<Complex64>() / m as f64;
        let radius = members
            .iter()
            .map(|&j| (ev[j] - c).norm())
            .fold(0.0, f64::max);
        let lead_local = taylor_coefficient(p, c, m).norm();
        let scale = horner_scale(p, c.norm());
        if lead_local == 0.0 {
            continue;
        }
        let r_round = (f64::EPSILON * scale / lead_local).powf(1.0 / m as f64);
        if radius > MULTIPLE_ROOT_SLACK * r_round {
            continue;
        }
        let mut dm1 = p.clone();
        for _ in 0..m - 1 {
            dm1 = dm1.derivative();
        }
        let root = newton_polish(&dm1, &dm1.derivative(), c);
        for &j in &members {
            out[j] = root;
        }
    }
    out
}

/// `sum_j |c_j| r^j`: the scale of Horner's rounding error of `p` at `|z| = r`
/// (the error is at most a few `eps` times it).
fn horner_scale(p: &Polynomial, r: f64) -> f64 {
    p.coeffs.iter().rev().fold(0.0, |acc, a| acc * r + a.abs())
}

/// Up to two Newton steps on `p` from `z`, each kept only if it reduces `|p|`.
fn newton_polish(p: &Polynomial, d: &Polynomial, mut z: Complex64) -> Complex64 {
    for _ in 0..2 {
        let pz = p.eval_complex(z);
        let dz = d.eval_complex(z);
        if dz.norm() == 0.0 {
            break;
        }
        let zn = z - pz / dz;
        if p.eval_complex(zn).norm() < pz.norm() {
            z = zn;
        } else {
            break;
        }
    }
    z
}

/// The Taylor coefficient `p^(k)(c) / k!` (repeated synthetic division).
fn taylor_coefficient(p: &Polynomial, c: Complex64, k: usize) -> Complex64 {
    let mut b: Vec<Complex64> = p.coeffs.iter().map(|&a| Complex64::new(a, 0.0)).collect();
    // After pass i, b[i] is the i-th Taylor coefficient at c.
    let n = b.len();
    for i in 0..=k.min(n - 1) {
        for j in (i..n - 1).rev() {
            let next = b[j + 1];
            b[j] += c * next;
        }
        if i == k {
            return b[i];
        }
    }
    Complex64::new(0.0, 0.0)
}

/// Makes complex roots come in exact conjugate pairs (averaging partners).
fn symmetrize_conjugates(r: &mut [Complex64]) {
    let n = r.len();
    let mut done = vec![false; n];
    for i in 0..n {
        if done[i] || r[i].im == 0.0 {
            continue;
        }
        let mut best: Option<(usize, f64)> = None;
        for j in (i + 1)..n {
            if done[j] || r[j].im == 0.0 {
                continue;
            }
            let d = (r[j] - r[i].conj()).norm();
            if best.is_none_or(|(_, bd)| d < bd) {
                best = Some((j, d));
            }
        }
        if let Some((j, _)) = best {
            let re = 0.5 * (r[i].re + r[j].re);
            let im = 0.5 * (r[i].im.abs() + r[j].im.abs());
            let si = r[i].im.signum();
            r[i] = Complex64::new(re, si * im);
            r[j] = Complex64::new(re, -si * im);
            done[i] = true;
            done[j] = true;
        }
    }
}

impl Add for &Polynomial {
    type Output = Polynomial;
    fn add(self, o: &Polynomial) -> Polynomial {
        let n = self.coeffs.len().max(o.coeffs.len());
        Polynomial::from_vec_unchecked((0..n).map(|k| self.coeff(k) + o.coeff(k)).collect())
    }
}

impl Sub for &Polynomial {
    type Output = Polynomial;
    fn sub(self, o: &Polynomial) -> Polynomial {
        let n = self.coeffs.len().max(o.coeffs.len());
        Polynomial::from_vec_unchecked((0..n).map(|k| self.coeff(k) - o.coeff(k)).collect())
    }
}

impl Mul for &Polynomial {
    type Output = Polynomial;
    fn mul(self, o: &Polynomial) -> Polynomial {
        let mut v = vec![0.0; self.coeffs.len() + o.coeffs.len() - 1];
        for (i, a) in self.coeffs.iter().enumerate() {
            for (j, b) in o.coeffs.iter().enumerate() {
                v[i + j] += a * b;
            }
        }
        Polynomial::from_vec_unchecked(v)
    }
}

impl Neg for &Polynomial {
    type Output = Polynomial;
    fn neg(self) -> Polynomial {
        self.scale(-1.0)
    }
}

/// Formats a polynomial in the variable `var`, highest power first.
pub(crate) fn fmt_poly(
    p: &Polynomial,
    var: &str,
    prec: Option<usize>,
    f: &mut fmt::Formatter<'_>,
) -> fmt::Result {
    if p.is_zero() {
        return write!(f, "0");
    }
    let mut first = true;
    for k in (0..p.coeffs.len()).rev() {
        let c = p.coeffs[k];
        if c == 0.0 {
            continue;
        }
        let (sign, a) = if c < 0.0 { ("-", -c) } else { ("+", c) };
        if first {
            if sign == "-" {
                write!(f, "-")?;
            }
        } else {
            write!(f, " {sign} ")?;
        }
        first = false;
        let show_coef = k == 0 || a != 1.0;
        if show_coef {
            match prec {
                Some(pr) => write!(f, "{a:.pr$}")?,
                None => write!(f, "{a}")?,
            }
        }
        match k {
            0 => {}
            1 => write!(f, "{}{var}", if show_coef { " " } else { "" })?,
            _ => write!(f, "{}{var}^{k}", if show_coef { " " } else { "" })?,
        }
    }
    Ok(())
}

impl fmt::Display for Polynomial {
    /// Highest power first in the variable `x`; honours `{:.N}` precision.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt_poly(self, "x", f.precision(), f)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Issue 21, item 10: coefficient ratios past the balancing's range
    /// (1e-200 s^2 + 13.69 s + 416.7, s^2 + 13.69 s + 1e200) return an
    /// error at once; they hung the balancing before.
    #[test]
    // Regression test from issue 21.
    fn extreme_coefficient_ratios_are_an_error_not_a_hang() {
        for c in [[1e-200, 13.69, 416.7], [1.0, 13.69, 1e200]] {
            let p = Polynomial::from_descending(&c).unwrap();
            assert!(matches!(p.roots(), Err(LtiError::BadData { .. })), "{c:?}");
        }
    }

    #[test]
    fn trims_and_degree() {
        let p = Polynomial::new(&[1.0, 2.0, 0.0, 0.0]).unwrap();
        assert_eq!(p.degree(), 1);
        assert!(Polynomial::new(&[0.0, 0.0]).unwrap().is_zero());
    }

    #[test]
    fn rejects_nan_and_empty() {
        let e = Polynomial::new(&[1.0, f64::NAN]).unwrap_err();
        assert!(e.to_string().contains("coefficient 1 is NaN"), "{e}");
        assert!(Polynomial::new(&[]).is_err());
        assert!(Polynomial::from_descending(&[f64::INFINITY]).is_err());
    }

    #[test]
    fn arithmetic() {
        let a = Polynomial::new(&[1.0, 1.0]).unwrap(); // 1 + x
        let b = Polynomial::new(&[-1.0, 1.0]).unwrap(); // -1 + x
        assert_eq!((&a * &b).coeffs(), &[-1.0, 0.0, 1.0]);
        assert_eq!((&a + &b).coeffs(), &[0.0, 2.0]);
        assert_eq!((&a - &a).coeffs(), &[0.0]);
        let c = Polynomial::new(&[3.0, 2.0, 5.0]).unwrap();
        assert_eq!(c.derivative().coeffs(), &[2.0, 10.0]);
        assert_eq!(c.eval(2.0), 3.0 + 4.0 + 20.0);
        let z = c.eval_complex(Complex64::new(0.0, 1.0));
        assert_eq!(z, Complex64::new(-2.0, 2.0));
    }

    #[test]
    fn roots_with_zero_and_complex() {
        // x (x^2 + 13.69 x + 416.7)
        let p = Polynomial::from_descending(&[1.0, 13.69, 416.7, 0.0]).unwrap();
        let r = p.roots().unwrap();
        assert_eq!(r.len(), 3);
        assert_eq!(r[0], Complex64::new(0.0, 0.0));
        let wn = 416.7_f64.sqrt();
        for z in &r[1..] {
            // |z|^2 = 416.7 and Re z = -13.69/2, to round-off (1e-12 relative).
            approx::assert_relative_eq!(z.norm(), wn, max_relative = 1e-12);
            approx::assert_relative_eq!(z.re, -6.845, max_relative = 1e-12);
        }
        assert_eq!(r[1], r[2].conj());
    }

    #[test]
    fn from_roots_rejects_unpaired() {
        let e = Polynomial::from_roots(&[Complex64::new(1.0, 1.0)], 1.0).unwrap_err();
        assert!(matches!(e, LtiError::UnpairedComplexRoot { .. }));
    }

    #[test]
    fn cancel() {
        // (x+1)(x+2) / ((x+1)(x+3))
        let n = Polynomial::from_real_roots(&[-1.0, -2.0], 2.0).unwrap();
        let d = Polynomial::from_real_roots(&[-1.0 + 1e-10, -3.0], 1.0).unwrap();
        let (n2, d2) = Polynomial::cancel_common_roots(&n, &d, 1e-6).unwrap();
        assert_eq!(n2.degree(), 1);
        assert_eq!(d2.degree(), 1);
        approx::assert_relative_eq!(n2.eval(0.0) / d2.eval(0.0), 4.0 / 3.0, max_relative = 1e-9);
    }

    #[test]
    fn display() {
        let p = Polynomial::from_descending(&[1.0, -13.69, 416.7]).unwrap();
        assert_eq!(format!("{p}"), "x^2 - 13.69 x + 416.7");
    }
}
