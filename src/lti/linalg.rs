//! Dense factorisations the fits rely on, written here because nalgebra
//! 0.33's SVD can lose accuracy on matrices with clustered singular values
//! (measured on the matrix pencil's least-squares matrix: a reconstruction
//! error of 1e-3 and a singular value above 1 for a row subset of a matrix
//! with orthonormal columns; nalgebra issue 1172): the one-sided Jacobi SVD
//! ([`jacobi_svd`]) and least squares by Householder QR ([`least_squares`]).
//!
//! ## References
//! - M. R. Hestenes, "Inversion of matrices by biorthogonalization and
//!   related results", J. SIAM 6(1), 51-90, 1958.
//! - J. Demmel and K. Veselic, "Jacobi's method is more accurate than QR",
//!   SIAM J. Matrix Anal. Appl. 13(4), 1204-1245, 1992.

use nalgebra::{ComplexField, DMatrix};

/// The result of [`jacobi_svd`]: `a v = av`, the columns of `av` orthogonal
/// and of lengths `singular_values` (so the left singular vectors are
/// `av / s`).
#[derive(Debug, Clone)]
pub(crate) struct JacobiSvd {
    /// Singular values, in the columns' order (not sorted).
    pub singular_values: Vec<f64>,
    /// Right singular vectors (columns), orthogonal.
    pub v: DMatrix<f64>,
    /// `a v`.
    pub av: DMatrix<f64>,
}

/// The singular values of `a` (square or tall) and its right singular
/// vectors, in the columns' order: the one-sided Jacobi SVD (Hestenes 1958;
/// Demmel and Veselic 1992), which rotates pairs of columns of `a` until all
/// are orthogonal (`a Z = U S`), accumulating the rotations in `Z`. Chosen
/// over nalgebra 0.33's SVD, which can lose accuracy on matrices with
/// clustered singular values (a reconstruction error of 1e-3 was measured on
/// this fit's pencil matrices; nalgebra issue 1172); Jacobi is accurate to
/// round-off relative to the largest singular value (and, for matrices whose
/// columns are well conditioned after scaling, relative to each value's own
/// size: Demmel and Veselic). `None` when the sweeps do not converge.
pub(crate) fn jacobi_svd(mut a: DMatrix<f64>) -> Option<JacobiSvd> {
    const MAX_SWEEPS: usize = 60;
    let (rows, n) = a.shape();
    let mut z = DMatrix::<f64>::identity(n, n);
    let mut norm2 = vec![0.0f64; n];
    let mut converged = false;
    let (ad, zd) = (a.as_mut_slice(), z.as_mut_slice());
    for _ in 0..MAX_SWEEPS {
        for (i, v) in norm2.iter_mut().enumerate() {
            *v = ad[i * rows..(i + 1) * rows].iter().map(|x| x * x).sum();
        }
        let mut rotated = false;
        for i in 0..n {
            for j in i + 1..n {
                let (ai, aj) = column_pair(ad, rows, i, j);
                let gamma: f64 = ai.iter().zip(aj.iter()).map(|(x, y)| x * y).sum();
                let (alpha, beta) = (norm2[i], norm2[j]);
                if gamma == 0.0 || gamma.abs() <= f64::EPSILON * (alpha * beta).sqrt() {
                    continue;
                }
                rotated = true;
                let zeta = (beta - alpha) / (2.0 * gamma);
                let t = zeta.signum() / (zeta.abs() + zeta.hypot(1.0));
                let c = 1.0 / t.hypot(1.0);
                let s = c * t;
                rotate(ai, aj, c, s);
                let (zi, zj) = column_pair(zd, n, i, j);
                rotate(zi, zj, c, s);
                norm2[i] = alpha - t * gamma;
                norm2[j] = beta + t * gamma;
            }
        }
        if !rotated {
            converged = true;
            break;
        }
    }
    if !converged || ad.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let singular_values = (0..n)
        .map(|i| {
            ad[i * rows..(i + 1) * rows]
                .iter()
                .map(|x| x * x)
                .sum::<f64>()
                .sqrt()
        })
        .collect();
    Some(JacobiSvd {
        singular_values,
        v: z,
        av: a,
    })
}

/// Columns `i < j` of a column-major matrix with `rows` rows, both mutable.
fn column_pair(data: &mut [f64], rows: usize, i: usize, j: usize) -> (&mut [f64], &mut [f64]) {
    let (head, tail) = data.split_at_mut(j * rows);
    (&mut head[i * rows..(i + 1) * rows], &mut tail[..rows])
}

/// The plane rotation `(x, y) <- (c x - s y, s x + c y)` of two columns.
fn rotate(x: &mut [f64], y: &mut [f64], c: f64, s: f64) {
    for (xi, yi) in x.iter_mut().zip(y.iter_mut()) {
        let (a, b) = (*xi, *yi);
        *xi = c * a - s * b;
        *yi = s * a + c * b;
    }
}

/// Least squares `x = argmin |a x - b|` for a tall `a` of full column rank
/// (real or complex), by Householder QR and back substitution; `None` when a
/// diagonal of `R` is below `rel_tol` times the largest (the columns are
/// dependent to that tolerance).
pub(crate) fn least_squares<T: ComplexField<RealField = f64>>(
    a: &DMatrix<T>,
    b: &DMatrix<T>,
    rel_tol: f64,
) -> Option<DMatrix<T>> {
    if a.nrows() < a.ncols() {
        return None;
    }
    let qr = a.clone().qr();
    let r = qr.r();
    let size: Vec<f64> = r.diagonal().iter().map(|v| v.clone().modulus()).collect();
    let dmax = size.iter().fold(0.0f64, |m, v| m.max(*v));
    if dmax.is_nan() || dmax <= 0.0 || size.iter().any(|v| *v <= rel_tol * dmax) {
        return None;
    }
    r.solve_upper_triangular(&qr.q().ad_mul(b))
}

/// A fixed xorshift64 stream of uniform numbers in [-0.5, 0.5) from `seed`
/// (non-zero): test matrices that are the same on every call and machine.
pub(crate) fn uniform_stream(mut state: u64) -> impl FnMut() -> f64 {
    move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    }
}

/// Scales every column of `m` to unit norm and returns the norms; `None`
/// (with `m` partly scaled) when a norm is zero or not finite.
pub(crate) fn unit_columns<T: ComplexField<RealField = f64>>(
    m: &mut DMatrix<T>,
) -> Option<Vec<f64>> {
    let norms: Vec<f64> = m.column_iter().map(|c| c.norm()).collect();
    if norms.iter().any(|v| !(v.is_finite() && *v > 0.0)) {
        return None;
    }
    for (i, nm) in norms.iter().enumerate() {
        m.column_mut(i).unscale_mut(*nm);
    }
    Some(norms)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jacobi_svd_recovers_a_known_factorisation_with_clustered_values() {
        // A = U S V^T with U, V orthogonal (QR of seeded matrices) and
        // singular values in clusters at 1 (the pencil's case), a gap, and a
        // graded tail down to 1e-9.
        let n = 24;
        let mut rnd = uniform_stream(7);
        let u = DMatrix::from_fn(n, n, |_, _| rnd()).qr().q();
        let v = DMatrix::from_fn(n, n, |_, _| rnd()).qr().q();
        let s: Vec<f64> = (0..n)
            .map(|i| match i {
                0..=9 => 1.0 + 1e-12 * i as f64,
                10..=15 => 0.97,
                _ => 10f64.powi(-(i as i32 - 15)),
            })
            .collect();
        let a =
            &u * DMatrix::from_diagonal(&nalgebra::DVector::from_vec(s.clone())) * v.transpose();
        let svd = jacobi_svd(a.clone()).expect("converges");
        let (sv, z) = (&svd.singular_values, &svd.v);
        let mut got = sv.clone();
        got.sort_by(|x, y| y.total_cmp(x));
        let mut want = s.clone();
        want.sort_by(|x, y| y.total_cmp(x));
        // Weyl: forming A in floating point perturbs each singular value by up
        // to about n eps |A|; a backward-stable SVD adds the same order.
        for (g, w) in got.iter().zip(&want) {
            assert!((g - w).abs() <= n as f64 * f64::EPSILON, "{g} vs {w}");
        }
        // a Z has orthogonal columns of the singular values' lengths, and Z
        // is orthogonal.
        let az = &a * z;
        assert!((&az - &svd.av).amax() < 1e-14);
        let ztz = z.transpose() * z;
        assert!((ztz - DMatrix::<f64>::identity(n, n)).amax() < 1e-14);
        for (i, si) in sv.iter().enumerate() {
            for j in 0..n {
                let d = az.column(i).dot(&az.column(j));
                let want = if i == j { si * si } else { 0.0 };
                assert!((d - want).abs() < 1e-14, "({i}, {j}): {d} vs {want}");
            }
        }
    }
}
