//! Searches for a stability boundary along one perturbation (a gain in
//! `ln k`, an extra delay in s, a disk size), by probe flights read with
//! the growth-rate detector ([`super::detector`]).
//!
//! Two methods over the same probe function `x -> ProbeReading`:
//! - [`bisect`] (`method = "bisection"`): bracket from the linear guess (a
//!   step `bracket` on either side, widened by doubling up to the bound),
//!   then `iterations` halvings of the bracket; the answer is the middle
//!   of the final bracket, so its resolution is half the final width. The
//!   reference the faster method is checked against.
//! - [`confirm`] (`method = "confirm"`, the default): one probe
//!   just inside and one just outside a predicted boundary (`x0 -+ delta`);
//!   when their growth rates straddle zero the boundary is their linear
//!   interpolation; when they do not, the pair walks towards the sign
//!   change and the wider bracket so found is refined by regula falsi
//!   (Illinois, with a bisection after any probe whose rate is far from
//!   the interpolation's zero, and [`REFINE_PROBES`] probes of its own) while the step is
//!   larger than the tolerance. It uses that the detector's rate is a
//!   smooth function of the perturbation (an eigenvalue's modulus), which
//!   bisection throws away, and stays a bracketing search where it is not.
//!
//! Both assume the loop stable at `stable_at` and stability monotonic in
//! the perturbation inside the searched range. `None`: still stable at the
//! bound (no margin inside the searched range).

use super::detector::ProbeReading;

/// Probes the confirmation may fly to refine a bracket it had to walk to,
/// beyond `max_probes` (enough halvings to take a bracket of a few tens of
/// ms to the delay tolerance).
pub const REFINE_PROBES: u32 = 12;

/// The outcome of a search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Boundary {
    /// The boundary.
    pub x: f64,
    /// Frequency of the dominant mode at the last unstable probe read, rad/s.
    pub omega_rad_s: f64,
}

/// The detector's rate at a probe, with a failed flight (no rate) as
/// `+inf`: the larger of the followed mode's rate and that of the mode
/// dominating the window's end, so that its sign is
/// [`ProbeReading::unstable`]'s. (On JSBSim near the gain margin the fit
/// can split the critical oscillation; the followed part then read
/// stable while the dominant one grew, and the confirmation, which took
/// the followed rate alone, put the gain margin up to 0.27 dB outside the
/// bisection's.)
fn rate(r: &ProbeReading) -> f64 {
    if r.failure.is_some() {
        f64::INFINITY
    } else {
        r.rate_per_s.max(r.dominant_rate_per_s)
    }
}

/// Bisection (see the module docs). `log`: bisect `x` geometrically (for
/// gains given as factors), else arithmetically.
///
/// # Errors
/// What `probe` returns.
#[allow(clippy::too_many_arguments)]
pub fn bisect<E>(
    stable_at: f64,
    hard: f64,
    guess: f64,
    bracket: f64,
    iterations: u32,
    log: bool,
    probe: &mut dyn FnMut(f64) -> Result<ProbeReading, E>,
) -> Result<Option<Boundary>, E> {
    let up = hard > stable_at;
    let inside = |x: f64| {
        x.is_finite()
            && if up {
                x > stable_at && x < hard
            } else {
                x < stable_at && x > hard
            }
    };
    let clamp = |x: f64| if up { x.min(hard) } else { x.max(hard) };
    // Multiplicative steps away from / towards `stable_at` (gains are
    // factors, delays start from 0).
    let fwd = |x: f64, f: f64| clamp(if up { x * f } else { x / f });
    let back = |x: f64, f: f64| if up { x / f } else { x * f };
    let g = if inside(guess) { guess } else { hard };
    let mut s = stable_at;
    let mut u = f64::NAN;
    let mut omega = f64::NAN;
    let inner = back(g, bracket);
    if inside(inner) {
        let r = probe(inner)?;
        if r.unstable() {
            u = inner;
            omega = r.omega_rad_s;
        } else {
            s = inner;
        }
    }
    if u.is_nan() {
        let mut cand = fwd(g, bracket);
        loop {
            let r = probe(cand)?;
            if r.unstable() {
                u = cand;
                omega = r.omega_rad_s;
                break;
            }
            if cand == hard {
                return Ok(None);
            }
            s = cand;
            cand = fwd(cand, 2.0);
        }
    }
    let mid = |a: f64, b: f64| if log { (a * b).sqrt() } else { 0.5 * (a + b) };
    for _ in 0..iterations {
        let m = mid(s, u);
        let r = probe(m)?;
        if r.unstable() {
            u = m;
            omega = r.omega_rad_s;
        } else {
            s = m;
        }
    }
    Ok(Some(Boundary {
        x: mid(s, u),
        omega_rad_s: omega,
    }))
}

/// Confirmation around a prediction (see the module docs): `x0` the
/// predicted boundary, `delta` the half-width of the first pair, `tol` the
/// step below which the interpolation is accepted, `max_probes` the budget.
/// When the first pair straddles the boundary it is accepted at once:
/// the rate is smooth, and the interpolation's error is second order in the
/// bracket. `x` must move from `stable_at` towards `hard` (either
/// direction). The boundary's frequency is the followed mode's,
/// interpolated across the final bracket like `x`.
///
/// # Errors
/// What `probe` returns.
#[allow(clippy::too_many_arguments)]
pub fn confirm<E>(
    stable_at: f64,
    hard: f64,
    x0: f64,
    delta: f64,
    tol: f64,
    max_probes: u32,
    probe: &mut dyn FnMut(f64) -> Result<ProbeReading, E>,
) -> Result<Option<Boundary>, E> {
    let dir = if hard > stable_at { 1.0 } else { -1.0 };
    // Work in y = dir (x - stable_at) > 0, bound h.
    let h = (hard - stable_at).abs();
    let to_x = |y: f64| stable_at + dir * y;
    let y0 = dir * (x0 - stable_at);
    let y0 = if y0.is_finite() && y0 > 0.0 {
        y0.min(h)
    } else {
        h
    };
    let d = delta.abs().max(tol);
    let mut n = 0u32;
    let mut eval = |y: f64, n: &mut u32| -> Result<(f64, f64), E> {
        *n += 1;
        let r = probe(to_x(y))?;
        Ok((rate(&r), r.omega_rad_s))
    };
    // First pair, inside and outside.
    let mut ya = (y0 - d).max(0.5 * y0);
    let mut yb = (y0 + d).min(h);
    if yb <= ya {
        ya = 0.5 * yb;
    }
    let (mut ra, mut wa) = eval(ya, &mut n)?;
    let (mut rb, mut wb) = eval(yb, &mut n)?;
    // Walk until the rates straddle zero: (ya stable, yb unstable).
    let mut walked = false;
    while !(ra <= 0.0 && rb > 0.0) {
        walked = true;
        if n >= max_probes {
            return Ok(None);
        }
        if rb <= 0.0 {
            // Both stable: step outward by the secant, at least 2 d, at most
            // 4 times the pair's span.
            if yb >= h {
                return Ok(None);
            }
            let span = yb - ya;
            let sec = if rb > ra && rb.is_finite() && ra.is_finite() {
                -rb * span / (rb - ra)
            } else {
                f64::INFINITY
            };
            let step = sec.clamp(2.0 * d, 4.0 * span.max(d));
            let yn = (yb + step).min(h);
            (ya, ra, wa) = (yb, rb, wb);
            yb = yn;
            (rb, wb) = eval(yb, &mut n)?;
        } else {
            // Both unstable: step inward (never to the known-stable origin).
            let span = yb - ya;
            let sec = if ra < rb && ra.is_finite() && rb.is_finite() {
                ra * span / (rb - ra)
            } else {
                f64::INFINITY
            };
            let step = sec.clamp(2.0 * d, 4.0 * span.max(d));
            let yn = (ya - step).max(0.25 * ya);
            (yb, rb, wb) = (ya, ra, wa);
            ya = yn;
            (ra, wa) = eval(ya, &mut n)?;
        }
    }
    // Regula falsi (Illinois) on [ya, yb].
    let interp = |ya: f64, ra: f64, yb: f64, rb: f64| {
        if rb.is_finite() && ra.is_finite() && rb > ra {
            ya + (yb - ya) * (-ra) / (rb - ra)
        } else {
            0.5 * (ya + yb)
        }
    };
    let (mut fa, mut fb) = (ra, rb);
    let mut y = interp(ya, fa, yb, fb);
    let mut side = 0i8;
    // A probe whose rate is far from the interpolation's zero (more than
    // half the smaller end's: the rate is not linear across the bracket;
    // on JSBSim it can jump at the boundary) makes the next one a
    // bisection, and the refinement has its own budget: a walked bracket
    // is refined to the tolerance, not returned as an interpolation across
    // it when the walk's probes are spent.
    let budget = max_probes + REFINE_PROBES;
    let mut bisect_next = false;
    // The first pair is accepted as it is when both rates are known; a
    // bracket found by walking, or one whose rate is unknown (a probe that
    // grew to the command limit too soon to read: the interpolation would
    // return the midpoint, i.e. the prediction), is refined.
    let accept = if walked || !(ra.is_finite() && rb.is_finite()) {
        tol
    } else {
        2.0 * d * (1.0 + 1e-9)
    };
    while n < budget && (yb - ya) > tol.max(accept) {
        if bisect_next {
            y = 0.5 * (ya + yb);
        }
        let (r, w) = eval(y, &mut n)?;
        // (An unknown rate, inf or NaN, is far too.)
        let near_zero = r.abs() <= 0.5 * fa.abs().min(fb.abs());
        bisect_next = !near_zero;
        let prev = y;
        if r > 0.0 {
            yb = y;
            fb = r;
            wb = w;
            if side == 1 {
                fa *= 0.5;
            }
            side = 1;
        } else {
            ya = y;
            fa = r;
            wa = w;
            if side == -1 {
                fb *= 0.5;
            }
            side = -1;
        }
        y = interp(ya, fa, yb, fb);
        if !bisect_next && (y - prev).abs() <= tol {
            break;
        }
    }
    let f = if yb > ya { (y - ya) / (yb - ya) } else { 0.5 };
    let omega_rad_s = if wa.is_finite() && wb.is_finite() {
        wa + f * (wb - wa)
    } else if wb.is_finite() {
        wb
    } else {
        wa
    };
    Ok(Some(Boundary {
        x: to_x(y),
        omega_rad_s,
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn reading(rate: f64) -> ProbeReading {
        ProbeReading {
            failure: None,
            rate_per_s: rate,
            omega_rad_s: 2.0,
            max_rate_per_s: rate,
            dominant_rate_per_s: rate,
            drift_per_s: f64::NEG_INFINITY,
            airspeed_change_m_s: f64::NAN,
            residual_rel: 0.0,
            command_pp_norm: 0.1,
            saturated_from_s: f64::NAN,
        }
    }

    /// A smooth rate with its zero at `x*`: rate = 0.8 (x - x*) + 0.3 (x - x*)^2.
    fn smooth(xs: f64) -> impl FnMut(f64) -> Result<ProbeReading, ()> {
        move |x: f64| Ok(reading(0.8 * (x - xs) + 0.3 * (x - xs).powi(2)))
    }

    #[test]
    fn confirm_finds_the_zero_in_a_few_probes() {
        // (x0, x*): within the first pair (accepted at once: interpolation
        // error second order, (b/a) (2 delta)^2 for rate a e + b e^2), or
        // far off (the pair walks, the bracket is refined to the tolerance).
        let delta = 0.02;
        let first_pair = 0.3 / 0.8 * (2.0 * delta) * (2.0 * delta);
        for (x0, xs, tol, max_n) in [
            (0.7, 0.712, first_pair, 2),
            (0.2, 0.21, first_pair, 2),
            (0.7, 0.5, 1e-5, 10),
            (0.7, 1.1, 1e-5, 10),
        ] {
            let mut n = 0;
            let mut f = smooth(xs);
            let mut p = |x: f64| {
                n += 1;
                f(x)
            };
            let b = confirm(0.0, 2.0, x0, delta, 1e-6, 12, &mut p)
                .unwrap()
                .unwrap();
            assert!((b.x - xs).abs() < tol, "x0 {x0} xs {xs}: {}", b.x);
            assert!(n <= max_n, "x0 {x0} xs {xs}: {n} probes");
        }
        // Downward (a gain reduction in ln k), refined after a walk.
        let mut f = smooth(0.4);
        let mut g = |x: f64| f(-x);
        let b = confirm(0.0, -1.5, -0.3, 0.02, 1e-6, 12, &mut g)
            .unwrap()
            .unwrap();
        assert!((b.x + 0.4).abs() < 1e-5, "{}", b.x);
    }

    /// A probe outside the boundary whose rate cannot be read (`+inf`:
    /// it grew to the command limit too soon) does not end the search at
    /// the pair's midpoint, the prediction: the bracket is refined.
    #[test]
    fn an_unknown_rate_outside_is_refined_not_accepted() {
        let xs = 0.705;
        let mut p = |x: f64| {
            Ok::<_, ()>(reading(if x > xs + 0.01 {
                f64::INFINITY
            } else {
                0.8 * (x - xs)
            }))
        };
        let b = confirm(0.0, 2.0, 0.7, 0.02, 1e-5, 16, &mut p)
            .unwrap()
            .unwrap();
        assert!((b.x - xs).abs() < 1e-4, "{}", b.x);
    }

    /// A rate that jumps at the boundary (the nonlinear DHC-6's delay
    /// margin: -0.37 1/s at 0.175 s, +0.50 at 0.180), met after a walk from
    /// a prediction 22 ms off: the bracket is refined to the tolerance
    /// (with the walk's six probes alone the confirmation had returned the
    /// interpolation across a 47 ms bracket, 0.146 s).
    #[test]
    fn a_rate_that_jumps_is_bracketed_to_the_tolerance() {
        let xs = 0.178;
        let mut p = |x: f64| {
            Ok::<_, ()>(reading(if x < xs {
                -0.37 - 10.0 * (xs - x)
            } else {
                0.5 + 10.0 * (x - xs)
            }))
        };
        let b = confirm(0.0, 0.5, 0.2, 0.002, 2e-5, 6, &mut p)
            .unwrap()
            .unwrap();
        assert!((b.x - xs).abs() < 5e-5, "{}", b.x);
    }

    #[test]
    fn confirm_reports_no_boundary_inside_the_bound() {
        let mut p = |_x: f64| Ok::<_, ()>(reading(-1.0));
        assert!(confirm(0.0, 1.0, 0.5, 0.05, 1e-4, 10, &mut p)
            .unwrap()
            .is_none());
    }

    #[test]
    fn bisection_resolution_is_half_the_final_bracket() {
        let xs = 1.37f64;
        let mut p = |x: f64| Ok::<_, ()>(reading(x - xs));
        let b = bisect(1.0, 8.0, 1.3, 1.5, 10, true, &mut p)
            .unwrap()
            .unwrap();
        // Bracket [1.3/1.5, 1.3*1.5] in ln: width ln 2.25 / 2^10.
        assert!((b.x.ln() - xs.ln()).abs() <= 0.5 * 2.25f64.ln() / 1024.0 + 1e-12);
    }
}
