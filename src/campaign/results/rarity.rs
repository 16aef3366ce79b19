//! How rare a failure is: exact binomial bounds on a failure probability
//! from a campaign's counts.
//!
//! A campaign of `n` independent runs with `k` failures of a requirement
//! estimates the failure probability `p` by `k / n`. The exact one-sided
//! upper confidence bound of Clopper and Pearson is the `p` at which `k` or
//! fewer failures have probability `alpha`:
//!
//! ```text
//! P(X <= k | n, p_U) = alpha,   X ~ Binomial(n, p)
//! p_U = B^-1(1 - alpha; k + 1, n - k)       (k < n; p_U = 1 for k = n)
//! ```
//!
//! with `B^-1` the inverse regularised incomplete beta function (the
//! quantile of a Beta(k + 1, n - k) variable, through `statrs`). With no
//! failure, `p_U = 1 - alpha^(1/n)`, so a zero-failure campaign bounds `p`
//! below `p*` at confidence `1 - alpha` once
//!
//! ```text
//! n >= ln(alpha) / ln(1 - p*)       (2995 runs for p* = 1e-3, alpha = 0.05)
//! ```
//!
//! The bounds hold for independent runs with one common failure
//! probability: runs drawn at random from the dispersions (random or Latin
//! hypercube sampling; the LHS bound is conservative). On a grid they bound
//! the fraction of the grid that fails, not a probability.
//!
//! ## References
//! - C. J. Clopper, E. S. Pearson, "The use of confidence or fiducial limits
//!   illustrated in the case of the binomial", *Biometrika* 26(4), 1934.
//! - L. D. Brown, T. T. Cai, A. DasGupta, "Interval estimation for a
//!   binomial proportion", *Statistical Science* 16(2), 2001 (the
//!   beta-quantile form).

use serde::Serialize;
use statrs::distribution::{Beta, ContinuousCDF};

use crate::campaign::files::Num;

/// Confidence of the reported bounds (one-sided).
pub const CONFIDENCE: f64 = 0.95;

/// The failure probability a zero-failure campaign is sized for in the
/// reports (`runs_for_target`), the issue's example.
pub const TARGET_P: f64 = 1e-3;

/// The exact one-sided upper confidence bound (Clopper-Pearson) on a
/// failure probability from `failures` of `runs`, at `confidence`.
///
/// # Formula
/// ```text
/// p_U = B^-1(confidence; k + 1, n - k)   (k < n),   1 (k = n),   NaN (n = 0)
/// ```
///
/// # Examples
/// ```
/// use imcpitch::campaign::results::rarity::clopper_pearson_upper;
/// // No failure in 2995 runs: below 1e-3 at 95 %.
/// let p = clopper_pearson_upper(0, 2995, 0.95);
/// approx::assert_relative_eq!(p, 1.0 - 0.05f64.powf(1.0 / 2995.0), max_relative = 1e-9);
/// assert!(p < 1e-3);
/// ```
pub fn clopper_pearson_upper(failures: u64, runs: u64, confidence: f64) -> f64 {
    if runs == 0 || !(confidence > 0.0 && confidence < 1.0) {
        return f64::NAN;
    }
    if failures >= runs {
        return 1.0;
    }
    let alpha = 1.0 - confidence;
    if failures == 0 {
        // Closed form (also what the beta quantile gives).
        return -(alpha.ln() / runs as f64).exp_m1();
    }
    let (a, b) = ((failures + 1) as f64, (runs - failures) as f64);
    match Beta::new(a, b) {
        Ok(beta) => polish_upper(failures, runs, alpha, beta.inverse_cdf(confidence)),
        Err(_) => f64::NAN,
    }
}

/// Refines a bound `p0` by bisection on the exact binomial tail
/// `P(X <= k | n, p) = alpha` (monotone decreasing in `p`), so that the
/// result does not rest on the beta quantile's own accuracy.
fn polish_upper(k: u64, n: u64, alpha: f64, p0: f64) -> f64 {
    let f = |p: f64| binomial_cdf(k, n, p) - alpha;
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    if p0.is_finite() && p0 > 0.0 && p0 < 1.0 {
        // Bracket around the quantile first (a few ulps-wide steps outward).
        let (a, b) = ((p0 * (1.0 - 1e-6)).max(0.0), (p0 * (1.0 + 1e-6)).min(1.0));
        if f(a) >= 0.0 && f(b) <= 0.0 {
            lo = a;
            hi = b;
        }
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if f(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The exact binomial distribution function `P(X <= k)`, `X ~ B(n, p)`, by
/// summing the probabilities in log space (no regularised beta: the
/// referee of the bounds).
pub fn binomial_cdf(k: u64, n: u64, p: f64) -> f64 {
    if k >= n {
        return 1.0;
    }
    if p <= 0.0 {
        return 1.0;
    }
    if p >= 1.0 {
        return 0.0;
    }
    let (lp, lq) = (p.ln(), (-p).ln_1p());
    // log C(n, i) built up term by term.
    let mut log_c = 0.0f64;
    let mut terms = Vec::with_capacity(k as usize + 1);
    for i in 0..=k {
        if i > 0 {
            log_c += ((n - i + 1) as f64).ln() - (i as f64).ln();
        }
        terms.push(log_c + i as f64 * lp + (n - i) as f64 * lq);
    }
    let m = terms.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let s: f64 = terms.iter().map(|t| (t - m).exp()).sum();
    (m + s.ln()).exp().min(1.0)
}

/// Runs a campaign without any failure needs to bound the failure
/// probability below `p` at `confidence` (one-sided Clopper-Pearson): the
/// smallest `n` with `(1 - p)^n <= 1 - confidence`. `None` for `p` outside
/// (0, 1).
///
/// # Examples
/// ```
/// use imcpitch::campaign::results::rarity::zero_failure_runs;
/// assert_eq!(zero_failure_runs(1e-3, 0.95), Some(2995));
/// assert_eq!(zero_failure_runs(0.05, 0.95), Some(59));
/// ```
pub fn zero_failure_runs(p: f64, confidence: f64) -> Option<u64> {
    if !(p > 0.0 && p < 1.0 && confidence > 0.0 && confidence < 1.0) {
        return None;
    }
    let alpha = 1.0 - confidence;
    let n = (alpha.ln() / (-p).ln_1p()).ceil().max(1.0);
    // Guard the rounding of the logarithms: step to the exact smallest n.
    let mut n = n as u64;
    let holds = |n: u64| (n as f64) * (-p).ln_1p() <= alpha.ln();
    while n > 1 && holds(n - 1) {
        n -= 1;
    }
    while !holds(n) {
        n += 1;
    }
    Some(n)
}

/// How rare the failures of one requirement are, from a campaign's counts
/// (`verdict.json`, the summary).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Rarity {
    /// Runs that fail the requirement (missing values included).
    pub failures: u64,
    /// Runs judged.
    pub runs: u64,
    /// `failures / runs` (NaN over no run).
    pub fraction: Num,
    /// One-sided confidence of the bound.
    pub confidence: f64,
    /// Exact (Clopper-Pearson) upper bound on the failure probability.
    pub upper_bound: Num,
    /// The failure probability the next figure is for ([`TARGET_P`]).
    pub target_p: f64,
    /// Runs a campaign with no failure needs to bound the probability
    /// below `target_p` at `confidence`.
    pub runs_for_target: u64,
}

impl Rarity {
    /// The bounds of `failures` in `runs` at [`CONFIDENCE`], sized for
    /// [`TARGET_P`].
    pub fn of(failures: u64, runs: u64) -> Self {
        Self {
            failures,
            runs,
            fraction: Num(if runs == 0 {
                f64::NAN
            } else {
                failures as f64 / runs as f64
            }),
            confidence: CONFIDENCE,
            upper_bound: Num(clopper_pearson_upper(failures, runs, CONFIDENCE)),
            target_p: TARGET_P,
            runs_for_target: zero_failure_runs(TARGET_P, CONFIDENCE).unwrap_or(0),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The bound is where the exact binomial tail equals alpha.
    #[test]
    fn upper_bound_solves_the_exact_binomial_tail() {
        for &(k, n) in &[
            (1u64, 10u64),
            (3, 20),
            (5, 1000),
            (50, 100),
            (99, 100),
            (0, 7),
        ] {
            let p = clopper_pearson_upper(k, n, 0.95);
            let tail = binomial_cdf(k, n, p);
            assert!(
                (tail - 0.05).abs() < 1e-10,
                "k={k} n={n}: p={p} tail={tail}"
            );
        }
        assert_eq!(clopper_pearson_upper(4, 4, 0.95), 1.0);
        assert!(clopper_pearson_upper(0, 0, 0.95).is_nan());
    }

    /// Exact binomial values (k = 1, n = 10: the published 95 % one-sided
    /// bound 0.3942 of the Clopper-Pearson tables).
    #[test]
    fn upper_bound_matches_tabulated_values() {
        let p = clopper_pearson_upper(1, 10, 0.95);
        assert!((p - 0.39416).abs() < 5e-5, "{p}");
        // k = 0, n = 10: 1 - 0.05^(1/10) = 0.25887.
        let p = clopper_pearson_upper(0, 10, 0.95);
        assert!((p - 0.258_866).abs() < 1e-6, "{p}");
    }

    #[test]
    fn binomial_cdf_by_hand() {
        // n = 3, p = 0.5: P(X <= 1) = (1 + 3) / 8.
        assert!((binomial_cdf(1, 3, 0.5) - 0.5).abs() < 1e-15);
        // n = 5, p = 0.2: P(X <= 0) = 0.8^5.
        assert!((binomial_cdf(0, 5, 0.2) - 0.32768).abs() < 1e-14);
    }

    #[test]
    fn zero_failure_runs_is_the_smallest_sufficient_count() {
        for &p in &[0.1, 0.05, 1e-2, 1e-3, 1e-4] {
            let n = zero_failure_runs(p, 0.95).unwrap();
            assert!(clopper_pearson_upper(0, n, 0.95) <= p, "{p}: {n}");
            assert!(clopper_pearson_upper(0, n - 1, 0.95) > p, "{p}: {n}");
        }
        assert_eq!(zero_failure_runs(0.0, 0.95), None);
    }
}
