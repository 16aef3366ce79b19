//! The open-loop pitch-rate response of a JSBSim plant against its own
//! linearisation (issue 21, item 6): a sinusoidal elevon command at each
//! frequency, flown on the aircraft and on the linearisation discretised
//! at the same step with the same input, both read by the same least-
//! squares fit (sine, cosine, and a quadratic for the phugoid's drift)
//! over the last half of the flight. Prints the gain and phase of each and
//! their difference.
//!
//! `cargo run --release --example open_loop_gap -- [VEHICLE] [SPEED] [RATE_HZ] [AMPLITUDE]`

use imcpitch::design::Scheme;
use imcpitch::flight::{
    Atmosphere, BuiltPlant, FlightSetup, PlantKind, ScenarioKind, SetupOptions, ThrottleMode,
};
use imcpitch::lti::DiscreteBlock;
use imcpitch::vehicle::Vehicle;

fn fit(t: &[f64], y: &[f64], w: f64) -> (f64, f64) {
    // Normal equations for [sin, cos, 1, t, t^2].
    let n = 5;
    let mut a = vec![0.0; n * n];
    let mut b = vec![0.0; n];
    for (&ti, &yi) in t.iter().zip(y) {
        let r = [(w * ti).sin(), (w * ti).cos(), 1.0, ti, ti * ti];
        for i in 0..n {
            b[i] += r[i] * yi;
            for j in 0..n {
                a[i * n + j] += r[i] * r[j];
            }
        }
    }
    // Gaussian elimination.
    for k in 0..n {
        let p = a[k * n + k];
        for i in k + 1..n {
            let f = a[i * n + k] / p;
            for j in k..n {
                a[i * n + j] -= f * a[k * n + j];
            }
            b[i] -= f * b[k];
        }
    }
    let mut x = vec![0.0; n];
    for k in (0..n).rev() {
        let mut s = b[k];
        for j in k + 1..n {
            s -= a[k * n + j] * x[j];
        }
        x[k] = s / a[k * n + k];
    }
    // y = x0 sin + x1 cos = |H| sin(w t + phi)
    ((x[0] * x[0] + x[1] * x[1]).sqrt(), x[1].atan2(x[0]))
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let path = args
        .get(1)
        .cloned()
        .unwrap_or_else(|| "vehicles/zolotas2023.toml".into());
    let speed: f64 = args.get(2).map(|s| s.parse().unwrap()).unwrap_or(18.0);
    let rate: f64 = args.get(3).map(|s| s.parse().unwrap()).unwrap_or(400.0);
    let amp: f64 = args.get(4).map(|s| s.parse().unwrap()).unwrap_or(0.005);
    let v = Vehicle::from_file(std::path::Path::new(&path)).unwrap();
    let existing = v.aircraft().is_some();
    let plant = if existing {
        PlantKind::Aircraft
    } else {
        PlantKind::Identified
    };
    let dir = if existing {
        None
    } else {
        Some(imcpitch::vehicle::matched_aircraft(&v).unwrap())
    };
    let delay = if existing { v.model().delay_s() } else { 0.0 };
    let s = FlightSetup {
        vehicle: &v,
        aircraft: dir.as_ref(),
        scheme: Scheme::ImcI,
        plant,
        scenario: ScenarioKind::Small.scenario(),
        options: SetupOptions {
            throttle: ThrottleMode::HoldTrim,
            speed_m_s: speed,
            delay_s: delay,
            plant_rate_hz: rate,
            ..SetupOptions::for_vehicle(&v)
        },
    };
    let mut built = s.build_plant().unwrap();
    let BuiltPlant::Jsbsim(jp) = &mut built else {
        panic!("a JSBSim plant")
    };
    let mut g = jp.linearisation().unwrap();
    let model = args.get(5).map(String::as_str);
    if let Some(which) = model {
        // Another linearisation of the same trim: `diff`, the module's own
        // differences through the initial conditions (like FGLinearization,
        // the propulsion run to its steady state at every perturbed state);
        // `prop`, the propeller's rotor speed and the altitude as states.
        jp.reset(&Atmosphere::default()).unwrap();
        let cmd = v
            .aircraft()
            .map(|a| a.pitch_command.clone())
            .unwrap_or_else(|| "fcs/elevator-cmd-norm".into());
        let sign = v.aircraft().map(|a| a.command_sign).unwrap_or(1.0);
        let m = match which {
            "diff" => imcpitch::aircraft::linearize_pitch_by_differences(jp.fdm_mut(), &cmd),
            "prop" => {
                let at = jp.fdm_mut().propeller_states().unwrap();
                imcpitch::aircraft::linearize_pitch_with_propellers(jp.fdm_mut(), &cmd, &at)
            }
            other => panic!("model {other}: diff or prop"),
        };
        g = m.unwrap().full.scale(sign);
        println!("{which}: {g:?}");
    }
    let dt = 1.0 / rate;
    println!("{path} at {speed} m/s, {rate} Hz, amplitude {amp}: linearisation {g:?}");
    if std::env::var("PULSE").is_ok() {
        // A 1 s pulse, then the free response: the phugoid's period and
        // decay from the zero crossings and peaks of q after 5 s.
        use imcpitch::flight::Plant;
        jp.reset(&Atmosphere::default()).unwrap();
        let mut lin = DiscreteBlock::new(&g, dt).unwrap();
        let n = (80.0 / dt) as usize;
        let (mut qj, mut ql) = (Vec::new(), Vec::new());
        for k in 0..n {
            let u = if (k as f64) * dt < 1.0 { amp } else { 0.0 };
            ql.push(lin.step(u));
            jp.step(u).unwrap();
            qj.push(jp.measure().q_rad_s);
        }
        for (what, q, off) in [("jsbsim", &qj, 1usize), ("linear", &ql, 0usize)] {
            let mut zc = Vec::new();
            for k in (5.0 / dt) as usize..q.len() - 1 {
                if q[k] < 0.0 && q[k + 1] >= 0.0 {
                    zc.push((k + off) as f64 * dt + dt * q[k] / (q[k] - q[k + 1]));
                }
            }
            let periods: Vec<f64> = zc.windows(2).map(|w| w[1] - w[0]).collect();
            let mean = periods.iter().sum::<f64>() / periods.len() as f64;
            println!(
                "{what}: upward zero crossings {zc:.3?}; period {mean:.4} s, w {:.5} rad/s",
                std::f64::consts::TAU / mean
            );
        }
        println!("linear poles {:?}", g.poles().unwrap());
        return;
    }
    println!("  w rad/s | |H| jsbsim | |H| linear | d gain dB | d phase deg");
    use imcpitch::flight::Plant;
    let ws: Vec<f64> = std::env::var("WS")
        .map(|s| s.split(",").map(|x| x.parse().unwrap()).collect())
        .unwrap_or(vec![1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 8.0, 12.0]);
    for w in ws {
        let dur = (120.0f64).max(40.0 * std::f64::consts::TAU / w);
        let n = (dur / dt).round() as usize;
        jp.reset(&Atmosphere::default()).unwrap();
        let q0 = jp.measure().q_rad_s;
        let mut lin = DiscreteBlock::new(&g, dt).unwrap();
        let (mut t, mut yj) = (Vec::new(), Vec::new());
        let (mut tl, mut yl) = (Vec::new(), Vec::new());
        for k in 0..n {
            let tk = k as f64 * dt;
            // A raised-cosine ramp over the first quarter: a sinusoid
            // switched on at once excites the phugoid, whose transient
            // leaks into the fit at 1-3 rad/s.
            let ramp = (tk / (dur / 4.0)).min(1.0);
            let u = amp * 0.5 * (1.0 - (std::f64::consts::PI * ramp).cos()) * (w * tk).sin();
            jp.step(u).unwrap();
            // The block's output before its step is q at t_k (strictly
            // proper); the aircraft's measurement after its step is q at
            // t_(k+1).
            let ql = lin.step(u);
            let tn = (k + 1) as f64 * dt;
            if tk >= dur / 2.0 {
                tl.push(tk);
                yl.push(ql);
            }
            if tn >= dur / 2.0 {
                t.push(tn);
                yj.push(jp.measure().q_rad_s - q0);
            }
        }
        let phi = jp.fdm_mut().get_by_name("attitude/phi-rad").unwrap();
        let beta = jp.fdm_mut().get_by_name("aero/beta-rad").unwrap();
        let r = jp.fdm_mut().get_by_name("velocities/r-rad_sec").unwrap();
        eprintln!("    end: phi {phi:.3e} rad, beta {beta:.3e} rad, r {r:.3e} rad/s");
        let (aj, pj) = fit(&t, &yj, w);
        let (al, pl) = fit(&tl, &yl, w);
        let mut dp = (pj - pl).to_degrees();
        while dp > 180.0 {
            dp -= 360.0;
        }
        while dp < -180.0 {
            dp += 360.0;
        }
        println!(
            "  {w:7.2} | {:10.6} | {:10.6} | {:+9.4} | {:+8.4}",
            aj / amp,
            al / amp,
            20.0 * (aj / al).log10(),
            dp
        );
    }
}
