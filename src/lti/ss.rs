//! SISO state-space realisation and exact zero-order-hold discretisation.
//!
//! Ref: Franklin, Powell & Workman, *Digital Control of Dynamic Systems*,
//! 3rd ed., 1998 (ZOH equivalent via the matrix exponential of the
//! augmented matrix; fractional delay with a held input);
//! Van Loan, "Computing integrals involving the matrix exponential", IEEE
//! TAC 23(3), 1978.

use nalgebra::{DMatrix, DVector, RowDVector};

use super::{LtiError, TransferFunction};

/// `x' = A x + B u`, `y = C x + D u` (SISO, continuous time).
#[derive(Debug, Clone, PartialEq)]
pub struct StateSpace {
    a: DMatrix<f64>,
    b: DVector<f64>,
    c: RowDVector<f64>,
    d: f64,
}

pub(crate) fn check_dt(what: &'static str, dt_s: f64) -> Result<(), LtiError> {
    if !(dt_s.is_finite() && dt_s > 0.0) {
        return Err(LtiError::InvalidArgument {
            what,
            value: dt_s,
            expected: "a finite sample time > 0 s",
        });
    }
    Ok(())
}

impl StateSpace {
    /// Builds from matrices.
    ///
    /// # Errors
    /// [`LtiError::BadData`] on inconsistent dimensions,
    /// [`LtiError::NonFiniteCoefficient`] on NaN/inf entries.
    pub fn new(
        a: DMatrix<f64>,
        b: DVector<f64>,
        c: RowDVector<f64>,
        d: f64,
    ) -> Result<Self, LtiError> {
        let n = a.nrows();
        if a.ncols() != n || b.len() != n || c.len() != n {
            return Err(LtiError::BadData {
                what: "StateSpace::new",
                reason: "A must be n x n, B n x 1 and C 1 x n",
            });
        }
        if n > 0 {
            super::poly::check_finite("state-space A", a.as_slice())?;
            super::poly::check_finite("state-space B", b.as_slice())?;
            super::poly::check_finite("state-space C", c.as_slice())?;
        }
        super::poly::check_finite("state-space D", &[d])?;
        Ok(Self { a, b, c, d })
    }

    /// Controllable canonical realisation of the RATIONAL part of `tf` (the
    /// delay is not part of the state; [`DiscreteBlock`](super::DiscreteBlock)
    /// handles it exactly).
    ///
    /// # Formula
    /// ```text
    /// D(s) = s^n + a_{n-1} s^{n-1} + ... + a_0 (monic),  N(s) = d D(s) + c_{n-1} s^{n-1} + ... + c_0
    /// A = [0 1 0 ..; ..; -a_0 -a_1 .. -a_{n-1}],  B = e_n,  C = [c_0 .. c_{n-1}],  D = d
    /// ```
    ///
    /// # Errors
    /// [`LtiError::NotProper`] for an improper transfer function.
    pub fn from_tf(tf: &TransferFunction) -> Result<Self, LtiError> {
        tf.require_proper("state-space realisation")?;
        let lead = tf.den().leading_coeff();
        let n = tf.den().degree();
        let den: Vec<f64> = (0..=n).map(|k| tf.den().coeff(k) / lead).collect();
        let num: Vec<f64> = (0..=n).map(|k| tf.num().coeff(k) / lead).collect();
        let d = num[n];
        let mut a = DMatrix::zeros(n, n);
        let mut b = DVector::zeros(n);
        let mut c = RowDVector::zeros(n);
        if n > 0 {
            for i in 0..n - 1 {
                a[(i, i + 1)] = 1.0;
            }
            for j in 0..n {
                a[(n - 1, j)] = -den[j];
                c[j] = num[j] - d * den[j];
            }
            b[n - 1] = 1.0;
        }
        Ok(Self { a, b, c, d })
    }

    /// State matrix `A`.
    pub fn a(&self) -> &DMatrix<f64> {
        &self.a
    }
    /// Input matrix `B`.
    pub fn b(&self) -> &DVector<f64> {
        &self.b
    }
    /// Output matrix `C`.
    pub fn c(&self) -> &RowDVector<f64> {
        &self.c
    }
    /// Feedthrough `D`.
    pub fn d(&self) -> f64 {
        self.d
    }
    /// State dimension.
    pub fn order(&self) -> usize {
        self.a.nrows()
    }

    /// Exact ZOH transition over `h_s` seconds: `(Phi, Gamma)` with
    /// `Phi = e^{A h}`, `Gamma = int_0^h e^{A s} ds B`.
    ///
    /// # Formula
    /// ```text
    /// exp([[A, B], [0, 0]] h) = [[Phi, Gamma], [0, 1]]      (Van Loan 1978)
    /// ```
    /// `h_s = 0` gives `(I, 0)`.
    ///
    /// # Errors
    /// [`LtiError::InvalidArgument`] for a negative or non-finite `h_s`.
    pub fn zoh(&self, h_s: f64) -> Result<(DMatrix<f64>, DVector<f64>), LtiError> {
        if !(h_s.is_finite() && h_s >= 0.0) {
            return Err(LtiError::InvalidArgument {
                what: "ZOH interval h_s",
                value: h_s,
                expected: "a finite value >= 0 s",
            });
        }
        let n = self.order();
        if n == 0 || h_s == 0.0 {
            return Ok((DMatrix::identity(n, n), DVector::zeros(n)));
        }
        let mut m = DMatrix::zeros(n + 1, n + 1);
        m.view_mut((0, 0), (n, n)).copy_from(&(&self.a * h_s));
        m.view_mut((0, n), (n, 1)).copy_from(&(&self.b * h_s));
        // Balance first (a diagonal similarity by powers of 2, exact):
        // `exp` is accurate relative to the norm of its result, and in the
        // controllable canonical form at a short step the states differ by
        // orders of `h` (Gamma ~ [h^n/n!, .., h]): unbalanced, the small
        // components kept only the large ones' absolute accuracy (a ZOH
        // numerator 3e-7 off at 1 ms). exp(D^-1 M D) = D^-1 exp(M) D.
        // Balancing never converges on a non-finite matrix (A h overflowing):
        // such a matrix goes to `exp` unbalanced, as before.
        let e = if m.iter().all(|v| v.is_finite()) {
            let d = nalgebra::linalg::balancing::balance_parlett_reinsch(&mut m);
            let mut e = m.exp();
            nalgebra::linalg::balancing::unbalance(&mut e, &d);
            e
        } else {
            m.exp()
        };
        let phi = e.view((0, 0), (n, n)).into_owned();
        let gamma = e.view((0, n), (n, 1)).column(0).into_owned();
        Ok((phi, gamma))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn realisation_matches_tf() {
        let g = TransferFunction::from_descending(&[2.0, -106.2, 677.0], &[1.0, 13.69, 416.7], 0.0)
            .unwrap();
        let ss = StateSpace::from_tf(&g).unwrap();
        // C (sI - A)^{-1} B + D at s = 3j equals G(3j) to round-off.
        let s = num_complex::Complex64::new(0.0, 3.0);
        let n = ss.order();
        let mut m = DMatrix::<num_complex::Complex64>::zeros(n, n);
        for i in 0..n {
            for j in 0..n {
                m[(i, j)] = -ss.a()[(i, j)] + if i == j { s } else { 0.0.into() };
            }
        }
        let inv = m.try_inverse().unwrap();
        let mut v = num_complex::Complex64::new(ss.d(), 0.0);
        for i in 0..n {
            for j in 0..n {
                v += ss.c()[i] * inv[(i, j)] * ss.b()[j];
            }
        }
        assert!((v - g.eval(s)).norm() < 1e-12 * g.eval(s).norm());
        assert!(StateSpace::from_tf(&crate::lti::taylor_delay(0.1).unwrap()).is_err());
    }

    #[test]
    fn zoh_first_order() {
        // 1/(s + 2): Phi = e^{-2h}, Gamma = (1 - e^{-2h})/2.
        let g = TransferFunction::from_descending(&[1.0], &[1.0, 2.0], 0.0).unwrap();
        let (p, gm) = StateSpace::from_tf(&g).unwrap().zoh(0.1).unwrap();
        approx::assert_relative_eq!(p[(0, 0)], (-0.2f64).exp(), max_relative = 1e-14);
        approx::assert_relative_eq!(gm[0], (1.0 - (-0.2f64).exp()) / 2.0, max_relative = 1e-13);
    }
}
