//! Integration tests of the LTI toolbox (`imcpitch::lti`): analytic cases,
//! the paper's printed delay approximations, and properties.

use approx::assert_relative_eq;
use imcpitch::lti::*;
use num_complex::Complex64;

/// Ref: [Paper, eq. (1)].
fn qd() -> TransferFunction {
    TransferFunction::from_descending(&[-106.2, 677.0], &[1.0, 13.69, 416.7], 0.0632).unwrap()
}

const TAU_QD_S: f64 = 0.0632;

// ---------------------------------------------------------------- delay ---

#[test]
fn pade_is_all_pass_and_phase_accurate() {
    // |P(jw)| = 1 exactly (numerator = conjugate of denominator on jw), to round-off.
    // The phase error of the [n/n] Pade of e^{-x} at x = w tau is
    // (n!)^2/((2n)!(2n+1)!) x^{2n+1} to leading order (Baker 1975), so at
    // x = 0.2 it is below 2x that bound.
    let tau = 0.5;
    for n in 1..=10 {
        let p = pade(tau, n).unwrap();
        let fact = |m: u32| (1..=m).map(f64::from).product::<f64>();
        let nn = n as u32;
        for &w in &[0.01, 0.1, 0.4] {
            let v = p.eval(Complex64::new(0.0, w));
            assert_relative_eq!(v.norm(), 1.0, epsilon = 1e-13);
            let x: f64 = w * tau;
            let bound =
                fact(nn).powi(2) / (fact(2 * nn) * fact(2 * nn + 1)) * x.powi(2 * nn as i32 + 1);
            let err = (v.arg() + x).abs();
            assert!(
                err <= 2.0 * bound + 1e-15,
                "n={n} w={w}: err {err} > 2*{bound}"
            );
        }
    }
}

#[test]
fn pade_matches_paper_eqs_2_to_4() {
    // Eq. (2): 1st-order Pade of 0.0632 s: (1 - 0.0316s)/(1 + 0.0316s).
    let p1 = pade(TAU_QD_S, 1).unwrap();
    assert_relative_eq!(p1.den().coeff(1), 0.0316, max_relative = 1e-12);
    assert_relative_eq!(p1.num().coeff(1), -0.0316, max_relative = 1e-12);
    // Eq. (3): (1 - 0.0316s + 0.00033s^2): the paper rounds tau^2/12 = 3.3285e-4.
    let p2 = pade(TAU_QD_S, 2).unwrap();
    assert_relative_eq!(p2.num().coeff(1), -0.0316, max_relative = 1e-12);
    assert!(
        (p2.num().coeff(2) - 0.00033).abs() < 0.5e-5,
        "printed to 2 s.f."
    );
    // Eq. (4): den (1 + 0.01361s)(1 + 0.018s + 0.00016s^2) (the paper's
    // denominator prints (1 - 0.01361s), a sign typo: the Pade denominator
    // is Hurwitz). Check the time-constant factors to printed precision.
    let p3 = pade(TAU_QD_S, 3).unwrap();
    let f = p3.time_constant_factors().unwrap();
    let mut first = None;
    let mut second = None;
    for p in &f.poles {
        match *p {
            Factor::First { t_s } => first = Some(t_s),
            Factor::Second { a_s, b_s2 } => second = Some((a_s, b_s2)),
        }
    }
    let t = first.unwrap();
    let (a, b) = second.unwrap();
    assert!((t - 0.01361).abs() < 0.5e-5, "T = {t}");
    assert!((a - 0.018).abs() < 0.5e-3, "a = {a}");
    // The exact factor is b = tau^3/(120 T) = 1.546e-4; the paper prints
    // 0.00016, which is 1.546e-4 rounded twice (1.55e-4 -> 1.6e-4). So check
    // the exact identities and the print to within that double rounding.
    assert_relative_eq!(t * b, TAU_QD_S.powi(3) / 120.0, max_relative = 1e-10);
    assert_relative_eq!(t + a, TAU_QD_S / 2.0, max_relative = 1e-10);
    assert!((b - 0.00016).abs() < 0.6e-5, "b = {b}");
    // Numerator zeros mirror the poles (all-pass).
    for z in p3.zeros().unwrap() {
        assert!(z.re > 0.0);
    }
}

#[test]
fn taylor_and_slow_pole() {
    let t = taylor_delay(0.22).unwrap();
    assert_eq!(t.num().coeffs(), &[1.0, -0.22]);
    let s = slow_pole_delay(0.22).unwrap();
    assert_eq!(s.den().coeffs(), &[1.0, 0.22]);
    assert!(taylor_delay(f64::NAN).is_err());
}

// ------------------------------------------------------------------- tf ---

#[test]
fn qd_time_constant_form_matches_eq_1() {
    // Ref: [Paper, eq. (1)], printed to 4-5 significant digits.
    let f = qd().time_constant_factors().unwrap();
    assert!((f.gain - 1.6247).abs() < 0.5e-4);
    assert_eq!(f.integrators, 0);
    match f.zeros[..] {
        [Factor::First { t_s }] => assert!((t_s + 0.1569).abs() < 0.5e-4),
        _ => panic!("one real zero expected"),
    }
    match f.poles[..] {
        [Factor::Second { a_s, b_s2 }] => {
            assert!((a_s - 0.0329).abs() < 0.5e-4);
            assert!((b_s2 - 0.0024).abs() < 0.5e-4);
        }
        _ => panic!("one complex pair expected"),
    }
    let back = f.to_tf().unwrap();
    let w = Complex64::new(0.0, 7.0);
    assert_relative_eq!((back.eval(w) - qd().eval(w)).norm(), 0.0, epsilon = 1e-12);
}

#[test]
fn bad_input_errors() {
    assert!(matches!(
        TransferFunction::from_descending(&[1.0], &[0.0], 0.0),
        Err(LtiError::ZeroDenominator { .. })
    ));
    assert!(matches!(
        TransferFunction::from_descending(&[f64::NAN], &[1.0], 0.0),
        Err(LtiError::NonFiniteCoefficient {
            what: "numerator",
            ..
        })
    ));
    assert!(matches!(
        TransferFunction::from_descending(&[1.0], &[1.0, 1.0], -1.0),
        Err(LtiError::InvalidDelay { .. })
    ));
    assert!(qd().inverse().is_err());
    assert!(matches!(
        qd().unity_feedback(),
        Err(LtiError::DelayInLoop { .. })
    ));
}

#[test]
fn series_parallel_feedback() {
    let g = TransferFunction::from_descending(&[1.0], &[1.0, 1.0], 0.0).unwrap();
    let k = TransferFunction::gain(3.0).unwrap();
    let l = g.series(&k);
    let cl = l.unity_feedback().unwrap();
    // 3/(s + 4)
    assert_relative_eq!(cl.dc_gain(), 0.75, max_relative = 1e-15);
    let p = g.parallel(&k).unwrap(); // (3s + 4)/(s + 1)
    assert_relative_eq!(p.dc_gain(), 4.0, max_relative = 1e-15);
    let s = qd().rational_part().series(&qd()); // delay 0.0632
    assert_eq!(s.delay_s(), TAU_QD_S);
    assert!(qd().parallel(&g).is_err());
}

#[test]
fn poles_zeros_of_qd() {
    let z = qd().zeros().unwrap();
    assert_eq!(z.len(), 1);
    assert_relative_eq!(z[0].re, 677.0 / 106.2, max_relative = 1e-14);
    let p = qd().poles().unwrap();
    assert_eq!(p.len(), 2);
    assert_relative_eq!(p[0].norm_sqr(), 416.7, max_relative = 1e-12);
}

// -------------------------------------------------------------- margins ---

#[test]
fn margins_k_over_s_s_plus_1() {
    // L = k/(s(s+1)): w_gc^2 = (sqrt(1+4k^2) - 1)/2, PM = 90 - atan(w_gc) deg,
    // no phase crossover (the phase tends to -180 only asymptotically).
    let k = 4.0;
    let l = TransferFunction::from_descending(&[k], &[1.0, 1.0, 0.0], 0.0).unwrap();
    let m = all_margins(&l, 1e-3, 1e3).unwrap();
    let wgc = (((1.0 + 4.0 * k * k) as f64).sqrt() - 1.0).sqrt() / 2f64.sqrt();
    assert_eq!(m.gain_crossovers.len(), 1);
    // Bisection stops at a relative bracket of 1e-13; 1e-10 leaves margin for
    // the conditioning of |L| = 1 (slope ~ -2 on log-log axes).
    assert_relative_eq!(m.w_gc_rad_s, wgc, max_relative = 1e-10);
    assert_relative_eq!(
        m.phase_margin_deg,
        90.0 - wgc.atan().to_degrees(),
        max_relative = 1e-9
    );
    assert!(m.gain_margin.is_infinite() && m.w_pc_rad_s.is_nan());
}

#[test]
fn margins_integrator_with_delay() {
    // L = e^{-s}/s: w_gc = 1, PM = 90 - 57.2958 deg, DM = PM_rad/w_gc = pi/2 - 1 s
    // (the total delay that destabilises 1/s is pi/2). Phase crossovers at
    // w = pi/2 + 2 pi k with GM = w; the headline is the first (closest to 1).
    use std::f64::consts::{FRAC_PI_2, PI};
    let l = TransferFunction::from_descending(&[1.0], &[1.0, 0.0], 1.0).unwrap();
    let m = all_margins(&l, 1e-2, 30.0).unwrap();
    assert_relative_eq!(m.w_gc_rad_s, 1.0, max_relative = 1e-10);
    assert_relative_eq!(
        m.phase_margin_deg,
        90.0 - 1f64.to_degrees(),
        max_relative = 1e-9
    );
    assert_relative_eq!(m.delay_margin_s, FRAC_PI_2 - 1.0, max_relative = 1e-9);
    assert_relative_eq!(m.gain_margin, FRAC_PI_2, max_relative = 1e-10);
    assert_relative_eq!(m.w_pc_rad_s, FRAC_PI_2, max_relative = 1e-10);
    // All phase crossovers up to 30 rad/s: pi/2 + 2 pi k, k = 0..4.
    assert_eq!(m.phase_crossovers.len(), 5);
    for (k, pc) in m.phase_crossovers.iter().enumerate() {
        let w = FRAC_PI_2 + 2.0 * PI * k as f64;
        assert_relative_eq!(pc.omega_rad_s, w, max_relative = 1e-10);
        assert_relative_eq!(pc.gain_margin, w, max_relative = 1e-9);
    }
}

#[test]
fn margins_third_order_known_gm() {
    // L = 2/(s+1)^3: phase -180 at w = sqrt(3) where |L| = 2/8: GM = 4 (12.04 dB);
    // |L| = 1 at w = sqrt(2^{2/3} - 1), PM = 180 - 3 atan(w).
    let l = TransferFunction::from_descending(&[2.0], &[1.0, 3.0, 3.0, 1.0], 0.0).unwrap();
    let m = all_margins(&l, 1e-3, 1e3).unwrap();
    assert_relative_eq!(m.w_pc_rad_s, 3f64.sqrt(), max_relative = 1e-10);
    assert_relative_eq!(m.gain_margin, 4.0, max_relative = 1e-9);
    assert_relative_eq!(m.gain_margin_db, 20.0 * 4f64.log10(), max_relative = 1e-9);
    let wgc = (2f64.powf(2.0 / 3.0) - 1.0).sqrt();
    assert_relative_eq!(m.w_gc_rad_s, wgc, max_relative = 1e-10);
    assert_relative_eq!(
        m.phase_margin_deg,
        180.0 - 3.0 * wgc.atan().to_degrees(),
        max_relative = 1e-9
    );
}

#[test]
fn margins_gain_reduction() {
    // L = 2 (s+1)^2 / s^3: phase = -270 + 2 atan(w) = -180 at w = 1, |L| = 4:
    // GM = 0.25 (-12.04 dB), a gain-reduction margin.
    let l =
        TransferFunction::from_descending(&[2.0, 4.0, 2.0], &[1.0, 0.0, 0.0, 0.0], 0.0).unwrap();
    let m = all_margins(&l, 1e-3, 1e3).unwrap();
    assert_eq!(m.phase_crossovers.len(), 1);
    assert_relative_eq!(m.w_pc_rad_s, 1.0, max_relative = 1e-10);
    assert_relative_eq!(m.gain_margin, 0.25, max_relative = 1e-9);
    assert!(m.gain_margin_db < 0.0);
}

#[test]
fn peaks_match_brute_force() {
    // Ms of e^{-s}/s by brute force on a 2e5-point grid over [0.1, 10]: the
    // refined peak must be >= every sample and within 1e-6 relative of the max
    // (grid spacing 2.3e-5 relative, quadratic peak => error ~ 1e-9).
    let l = TransferFunction::from_descending(&[1.0], &[1.0, 0.0], 1.0).unwrap();
    let p = sensitivity_peak(&l, 0.1, 10.0).unwrap();
    let w = logspace(0.1, 10.0, 200_000).unwrap();
    let brute = w
        .iter()
        .map(|&w| (1.0 / (1.0 + l.freq_response(w))).norm())
        .fold(0.0, f64::max);
    assert!(p.value >= brute * (1.0 - 1e-12));
    assert_relative_eq!(p.value, brute, max_relative = 1e-6);
    let t = complementary_peak(&l, 0.1, 10.0).unwrap();
    assert!(t.value > 1.0);
    // Feedforward sensitivity with ideal feedforward (K_pf = G K_ff) is zero.
    let g = TransferFunction::from_descending(&[1.0], &[1.0, 1.0], 0.0).unwrap();
    let kff = TransferFunction::from_descending(&[1.0, 1.0], &[0.1, 1.0], 0.0).unwrap();
    let kpf = g.series(&kff);
    let s = feedforward_sensitivity_peak(&g, &kpf, &kff, 1e-2, 1e2).unwrap();
    assert!(s.value < 1e-14);
}

#[test]
fn qd_margins_closure_equals_tf() {
    // The closure path and the TF path give the same margins for Q_d.
    let q = qd();
    let a = all_margins(&q, 1e-2, 1e3).unwrap();
    let f = |w: f64| q.freq_response(w);
    let b = all_margins(&f, 1e-2, 1e3).unwrap();
    assert_eq!(a, b);
    assert!(a.phase_crossovers.len() >= 2);
}
