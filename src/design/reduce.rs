//! Balanced model reduction of stable controllers (used for `K'_Theta,red`).
//!
//! The controller is realised in controllable canonical form, balanced by
//! the square-root method (Laub et al. 1987) and reduced either by
//! truncation or by singular perturbation (residualisation), which keeps
//! the DC gain (MATLAB `balred` default, "MatchDC").
//!
//! Ref: Moore (1981); Skogestad & Postlethwaite (2005), sec. 11.4; Laub,
//! Heath, Paige & Ward, IEEE TAC 32(2), 1987; Faddeev-LeVerrier for the
//! return to a transfer function.

use nalgebra::{DMatrix, DVector};
use serde::Serialize;

use super::error::LtiContext;
use super::DesignError;
use crate::lti::{Polynomial, TransferFunction};

/// How the weak states are removed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum ReductionMethod {
    /// Balanced truncation: drop the states (matches the high-frequency gain).
    Truncate,
    /// Balanced residualisation: set their derivatives to zero (matches the DC gain).
    MatchDc,
}

/// A reduced model with the Hankel singular values of the full one.
#[derive(Debug, Clone, PartialEq)]
pub struct Reduction {
    /// The reduced transfer function (time-constant normalised).
    pub tf: TransferFunction,
    /// Hankel singular values of the full model, descending.
    pub hankel_sv: Vec<f64>,
}

/// A state-space realisation `(A, B, C, D)`.
struct Ss {
    a: DMatrix<f64>,
    b: DVector<f64>,
    c: DVector<f64>,
    d: f64,
}

/// Controllable canonical realisation of a proper delay-free `g`.
fn realise(g: &TransferFunction) -> Result<Ss, DesignError> {
    if !g.is_proper() {
        return Err(DesignError::NotProper {
            what: "model to reduce".into(),
            num_degree: g.num().degree(),
            den_degree: g.den().degree(),
        });
    }
    let g = g.normalized();
    let n = g.den().degree();
    let den = g.den().coeffs();
    let mut num = vec![0.0; n + 1];
    for (k, c) in g.num().coeffs().iter().enumerate() {
        num[k] = *c;
    }
    let d = num[n];
    let mut a = DMatrix::zeros(n, n);
    for i in 0..n.saturating_sub(1) {
        a[(i, i + 1)] = 1.0;
    }
    for j in 0..n {
        a[(n - 1, j)] = -den[j];
    }
    let mut b = DVector::zeros(n);
    b[n - 1] = 1.0;
    let c = DVector::from_iterator(n, (0..n).map(|j| num[j] - d * den[j]));
    Ok(Ss { a, b, c, d })
}

/// Solves `A X + X A^T + Q = 0` by the Kronecker form (small `n` only).
fn lyapunov(a: &DMatrix<f64>, q: &DMatrix<f64>) -> Result<DMatrix<f64>, DesignError> {
    let n = a.nrows();
    let eye = DMatrix::<f64>::identity(n, n);
    let m = eye.kronecker(a) + a.kronecker(&eye);
    let rhs = DVector::from_iterator(n * n, q.iter().map(|v| -v));
    let x = m.lu().solve(&rhs).ok_or_else(|| DesignError::BadModel {
        what: "balanced reduction",
        reason: "the Lyapunov equation is singular (poles symmetric about the imaginary axis)"
            .into(),
    })?;
    let x = DMatrix::from_column_slice(n, n, x.as_slice());
    Ok((&x + x.transpose()) * 0.5)
}

/// Transfer function of `(A, B, C, D)` by Faddeev-LeVerrier.
fn to_tf(ss: &Ss) -> Result<TransferFunction, DesignError> {
    let n = ss.a.nrows();
    // det(sI - A) = s^n + c_{n-1} s^{n-1} + ... ; adj(sI - A) = sum_k M_k s^{n-1-k}.
    let mut m = DMatrix::<f64>::identity(n, n);
    let mut cden = vec![0.0; n + 1];
    cden[n] = 1.0;
    let mut num_desc = Vec::with_capacity(n);
    for k in 1..=n {
        num_desc.push(ss.c.dot(&(&m * &ss.b)));
        let am = &ss.a * &m;
        let ck = -am.trace() / k as f64;
        cden[n - k] = ck;
        m = am + DMatrix::<f64>::identity(n, n) * ck;
    }
    // numerator: C adj B (degree n-1, descending num_desc) + D det.
    let mut num = vec![0.0; n + 1];
    for (i, v) in num_desc.iter().enumerate() {
        num[n - 1 - i] += v;
    }
    for k in 0..=n {
        num[k] += ss.d * cden[k];
    }
    TransferFunction::new(
        Polynomial::new(&num).ctx("reduced numerator")?,
        Polynomial::new(&cden).ctx("reduced denominator")?,
        0.0,
    )
    .ctx("reduced model")
}

/// Reduces a stable, proper, delay-free `g` to `order` states by balancing.
///
/// # Errors
/// [`DesignError::BadModel`] for a delayed or unstable model or one whose
/// Gramians are not positive definite (non-minimal realisation);
/// [`DesignError::InvalidParameter`] for `order` not below the model order.
pub fn balanced_reduction(
    g: &TransferFunction,
    order: usize,
    method: ReductionMethod,
) -> Result<Reduction, DesignError> {
    if g.delay_s() != 0.0 {
        return Err(DesignError::BadModel {
            what: "balanced reduction",
            reason: "the model has a dead time".into(),
        });
    }
    let ss = realise(g)?;
    let n = ss.a.nrows();
    if order == 0 || order >= n {
        return Err(DesignError::InvalidParameter {
            what: "reduced order",
            value: order as f64,
            expected: "between 1 and the model order - 1",
        });
    }
    if g.poles()
        .ctx("poles of the model to reduce")?
        .iter()
        .any(|p| p.re >= 0.0)
    {
        return Err(DesignError::BadModel {
            what: "balanced reduction",
            reason: "the model is not stable".into(),
        });
    }
    let bb = &ss.b * ss.b.transpose();
    let cc = &ss.c * ss.c.transpose();
    let wc = lyapunov(&ss.a, &bb)?;
    let wo = lyapunov(&ss.a.transpose(), &cc)?;
    let not_pd = || DesignError::BadModel {
        what: "balanced reduction",
        reason: "a Gramian is not positive definite (non-minimal model)".into(),
    };
    let lc = wc.cholesky().ok_or_else(not_pd)?.l();
    let lo = wo.cholesky().ok_or_else(not_pd)?.l();
    // The Hankel singular values: the one-sided Jacobi SVD (nalgebra 0.33's
    // SVD can lose accuracy when two of them are close).
    let svd = crate::lti::linalg::jacobi_svd(lo.transpose() * &lc).ok_or_else(not_pd)?;
    let mut idx: Vec<usize> = (0..n).collect();
    idx.sort_by(|&i, &j| svd.singular_values[j].total_cmp(&svd.singular_values[i]));
    let sv: Vec<f64> = idx.iter().map(|&i| svd.singular_values[i]).collect();
    if sv.iter().any(|&s| s <= 0.0) {
        return Err(not_pd());
    }
    let u = DMatrix::from_fn(n, n, |r, c| svd.av[(r, idx[c])] / sv[c]);
    let v = DMatrix::from_fn(n, n, |r, c| svd.v[(r, idx[c])]);
    let s_inv_half =
        DMatrix::from_diagonal(&DVector::from_iterator(n, sv.iter().map(|s| s.powf(-0.5))));
    let t = &lc * &v * &s_inv_half;
    let ti = &s_inv_half * u.transpose() * lo.transpose();
    let a = &ti * &ss.a * &t;
    let b = &ti * &ss.b;
    let c = t.transpose() * &ss.c;
    let r = order;
    let a11 = a.view((0, 0), (r, r)).into_owned();
    let b1 = b.rows(0, r).into_owned();
    let c1 = c.rows(0, r).into_owned();
    let reduced = match method {
        ReductionMethod::Truncate => Ss {
            a: a11,
            b: b1,
            c: c1,
            d: ss.d,
        },
        ReductionMethod::MatchDc => {
            let a12 = a.view((0, r), (r, n - r)).into_owned();
            let a21 = a.view((r, 0), (n - r, r)).into_owned();
            let a22 = a.view((r, r), (n - r, n - r)).into_owned();
            let b2 = b.rows(r, n - r).into_owned();
            let c2 = c.rows(r, n - r).into_owned();
            let a22i = a22.try_inverse().ok_or_else(not_pd)?;
            Ss {
                a: &a11 - &a12 * &a22i * &a21,
                b: &b1 - &a12 * &a22i * &b2,
                c: &c1 - (c2.transpose() * &a22i * &a21).transpose(),
                d: ss.d - (c2.transpose() * &a22i * &b2)[(0, 0)],
            }
        }
    };
    Ok(Reduction {
        tf: to_tf(&reduced)?.normalized_time_constant(),
        hankel_sv: sv,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn realisation_round_trip() {
        // A biproper 2nd-order example: the realisation and Faddeev-LeVerrier
        // must return the same coefficients to rounding error.
        let g =
            TransferFunction::from_ascending(&[1.0, 0.44, 0.0484], &[0.88, 0.1452, 0.010648], 0.0)
                .unwrap();
        let back = to_tf(&realise(&g).unwrap())
            .unwrap()
            .normalized_time_constant();
        let g = g.normalized_time_constant();
        for k in 0..3 {
            approx::assert_relative_eq!(
                back.num().coeff(k),
                g.num().coeff(k),
                max_relative = 1e-12
            );
            approx::assert_relative_eq!(
                back.den().coeff(k),
                g.den().coeff(k),
                max_relative = 1e-12
            );
        }
    }

    #[test]
    fn match_dc_keeps_dc_gain() {
        let g =
            TransferFunction::from_ascending(&[1.0, 0.44, 0.0484], &[0.88, 0.1452, 0.010648], 0.0)
                .unwrap();
        let r = balanced_reduction(&g, 1, ReductionMethod::MatchDc).unwrap();
        approx::assert_relative_eq!(r.tf.dc_gain(), g.dc_gain(), max_relative = 1e-10);
        assert!(r.hankel_sv[0] >= r.hankel_sv[1]);
        // Truncation keeps the high-frequency gain D instead.
        let t = balanced_reduction(&g, 1, ReductionMethod::Truncate).unwrap();
        let hf = |x: &TransferFunction| x.num().coeff(1) / x.den().coeff(1);
        approx::assert_relative_eq!(hf(&t.tf), 0.0484 / 0.010648, max_relative = 1e-10);
    }
}
