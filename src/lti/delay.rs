//! Rational approximations of the dead time `e^{-tau s}`.
//!
//! Ref: [Paper, eqs (2)-(4)] (Pade 1st-3rd order of `Q_d`), eqs (6), (7) and
//! (13) (first-order Taylor: `Q_ds2`, `Q_ds3`, the IMC controller), eqs (8)
//! and (24) (slow-pole form); G. A. Baker,
//! *Essentials of Pade Approximants*, 1975, for the `[n/n]` coefficients.

use super::tf::check_delay;
use super::{LtiError, Polynomial, TransferFunction};

/// Largest transport delay a discrete delay line of this crate holds, in
/// steps (10 s at 1 kHz): the flight's command delay lines
/// ([`crate::flight::DelayLine`]) refuse longer ones, and a vehicle's
/// model may not ask for more at the default integration rate. The dead
/// time itself is a property of the linear loop, so the bound lives here,
/// below both.
pub const MAX_DELAY_STEPS: usize = 10_000;

/// Largest Pade order accepted by [`pade`].
pub const PADE_MAX_ORDER: usize = 10;

/// Exact integer coefficients of the `[n/n]` Pade denominator of `e^{-x}`,
/// ascending in `x`, before normalisation:
///
/// # Formula
/// ```text
/// a_k = (2n - k)! / (k! (n - k)!),   k = 0..n
/// D_n(x) = sum_k a_k x^k,  N_n(x) = D_n(-x),  e^{-x} ~ N_n(x) / D_n(x)
/// ```
/// (n = 2 gives `[12, 6, 1]`, as the ControlSystems.jl table.)
///
/// # Errors
/// [`LtiError::BadOrder`] unless `1 <= order <= 10`.
pub fn pade_coefficients(order: usize) -> Result<Vec<u64>, LtiError> {
    if !(1..=PADE_MAX_ORDER).contains(&order) {
        return Err(LtiError::BadOrder {
            what: "pade",
            order,
            min: 1,
            max: PADE_MAX_ORDER,
        });
    }
    let fact = |m: usize| -> u128 { (1..=m as u128).product::<u128>().max(1) };
    let n = order;
    Ok((0..=n)
        .map(|k| (fact(2 * n - k) / (fact(k) * fact(n - k))) as u64)
        .collect())
}

/// Pade approximation `[n/n]` of `e^{-delay_s s}` (all-pass, unit DC gain),
/// normalised so that the constant terms are 1.
///
/// # Formula
/// ```text
/// e^{-tau s} ~ sum_k a_k (-tau s)^k / sum_k a_k (tau s)^k,  a_k = (2n-k)!/(k!(n-k)!) / a_0
/// n = 1:  (1 - tau s/2) / (1 + tau s/2)
/// n = 2:  (1 - tau s/2 + tau^2 s^2/12) / (1 + tau s/2 + tau^2 s^2/12)
/// ```
/// Ref: [Paper, eqs (2)-(4)] (`tau = 0.0632` s gives `(1 - 0.0316s + 0.00033s^2)`).
///
/// # Errors
/// [`LtiError::BadOrder`] unless `1 <= order <= 10`, [`LtiError::InvalidDelay`]
/// for a negative/non-finite delay.
///
/// # Examples
/// ```
/// use imcpitch::lti::pade;
/// let p = pade(0.0632, 2).unwrap();
/// approx::assert_relative_eq!(p.den().coeff(1), 0.0316, max_relative = 1e-12);
/// approx::assert_relative_eq!(p.den().coeff(2), 0.0632_f64.powi(2) / 12.0, max_relative = 1e-12);
/// ```
pub fn pade(delay_s: f64, order: usize) -> Result<TransferFunction, LtiError> {
    let a = pade_coefficients(order)?;
    check_delay("pade", delay_s)?;
    let a0 = a[0] as f64;
    let mut num = Vec::with_capacity(order + 1);
    let mut den = Vec::with_capacity(order + 1);
    let mut t = 1.0;
    for (k, &ak) in a.iter().enumerate() {
        let c = ak as f64 / a0 * t;
        den.push(c);
        num.push(if k % 2 == 0 { c } else { -c });
        t *= delay_s;
    }
    TransferFunction::new(
        Polynomial::from_vec_unchecked(num),
        Polynomial::from_vec_unchecked(den),
        0.0,
    )
}

/// First-order Taylor expansion `e^{-tau s} ~ 1 - tau s` (improper on its own;
/// used in series with a proper filter). Ref: [Paper, eqs (6), (7), (13)].
///
/// # Errors
/// [`LtiError::InvalidDelay`].
pub fn taylor_delay(delay_s: f64) -> Result<TransferFunction, LtiError> {
    check_delay("taylor_delay", delay_s)?;
    TransferFunction::new(
        Polynomial::from_vec_unchecked(vec![1.0, -delay_s]),
        Polynomial::one(),
        0.0,
    )
}

/// Slow-pole approximation `e^{-tau s} ~ 1/(1 + tau s)`. Ref: [Paper, eqs (8), (24)].
///
/// # Errors
/// [`LtiError::InvalidDelay`].
pub fn slow_pole_delay(delay_s: f64) -> Result<TransferFunction, LtiError> {
    check_delay("slow_pole_delay", delay_s)?;
    TransferFunction::new(
        Polynomial::one(),
        Polynomial::from_vec_unchecked(vec![1.0, delay_s]),
        0.0,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table() {
        // ControlSystems.jl / Baker tables.
        assert_eq!(pade_coefficients(1).unwrap(), vec![2, 1]);
        assert_eq!(pade_coefficients(2).unwrap(), vec![12, 6, 1]);
        assert_eq!(pade_coefficients(3).unwrap(), vec![120, 60, 12, 1]);
        assert_eq!(pade_coefficients(4).unwrap(), vec![1680, 840, 180, 20, 1]);
        let e = pade(0.1, 11).unwrap_err();
        assert!(e.to_string().contains("order 11"), "{e}");
        assert!(pade(0.1, 0).is_err());
        assert!(pade(-0.1, 2).is_err());
    }
}
