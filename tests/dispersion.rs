//! Mass, pitch-inertia and CG dispersions of the JSBSim aircraft (issue 6):
//! the short-period, static-margin and trim changes they must cause, checked
//! against the analytic short-period relations, and the zero dispersion
//! being the nominal aircraft bit for bit.
//!
//! Notation (JSBSim's linearisation, SI, states Vt, Alpha, Theta, Q, input
//! DeCmd): `Z_a = d(alpha_dot)/d(alpha)`, `M_a = d(q_dot)/d(alpha)`,
//! `Z_d`, `M_d` the same per unit elevon command.

use imcpitch::aircraft::dispersion::{nominal_mass_properties, write_dispersed};
use imcpitch::aircraft::{
    aircraft_root, linearize_pitch, load_dispersed, load_from, load_with_paths, trim,
    MassDispersion, PlantHypothesis, DEFAULT_RATE_HZ, NOMINAL_SPEED_M_S,
};
use imcpitch::campaign::spec::{Axis, CampaignSpec};
use imcpitch::campaign::DEFAULT_SPEC;
use imcpitch::fdm::{Fdm, FdmPaths};
use imcpitch::flight::{Atmosphere, JsbsimConfig, JsbsimPlant, Plant};

const G_M_S2: f64 = 9.80665;

fn fdm_with(h: PlantHypothesis, d: MassDispersion) -> Fdm {
    load_dispersed(&aircraft_root(), h, DEFAULT_RATE_HZ, &d).unwrap()
}

/// Short-period derivatives at the nominal trim speed.
struct Derivs {
    z_a: f64,
    m_a: f64,
    z_d: f64,
    m_d: f64,
    alpha_rad: f64,
    omega_sp_rad_s: f64,
}

fn derivs(h: PlantHypothesis, d: MassDispersion) -> Derivs {
    let mut fdm = fdm_with(h, d);
    let t = trim(&mut fdm, NOMINAL_SPEED_M_S, 0.0).unwrap();
    let lin = fdm.linearize().unwrap();
    let s = |n: &str| lin.state_index(n).unwrap();
    let de = lin.input_index("DeCmd").unwrap();
    let (al, q) = (s("Alpha"), s("Q"));
    let out = Derivs {
        z_a: lin.a[(al, al)],
        m_a: lin.a[(q, al)],
        z_d: lin.b[(al, de)],
        m_d: lin.b[(q, de)],
        alpha_rad: t.alpha_rad,
        omega_sp_rad_s: 0.0,
    };
    let mut fdm = fdm_with(h, d);
    trim(&mut fdm, NOMINAL_SPEED_M_S, 0.0).unwrap();
    let m = linearize_pitch(&mut fdm).unwrap();
    Derivs {
        omega_sp_rad_s: m.omega_sp_rad_s,
        ..out
    }
}

#[test]
fn iyy_plus_10_pct_lowers_the_short_period_frequency_by_the_sqrt_ratio() {
    // Short-period approximation: omega_sp^2 = Z_a M_q - M_a (M_adot = 0
    // here), and both M_q and M_a are moments divided by Iyy, so
    // omega_sp^2 ~ 1/Iyy exactly within the approximation:
    // omega(+10 %) / omega = 1/sqrt(1.1) = 0.953463. The full model adds the
    // phugoid coupling, of relative order (w_ph/w_sp)^2 = (0.74/20.4)^2 =
    // 0.13 % of the frequency, and a 10 % Iyy change moves that coupling by
    // about a tenth of it, 1.3e-4: the tolerance on the ratio is 2e-4 (a
    // 0.5 % Iyy error would be 2.4e-3, twelve times over). Measured: 1.1e-5
    // for both hypotheses.
    let expected = 1.0 / 1.1f64.sqrt();
    for h in PlantHypothesis::ALL {
        let nom = derivs(h, MassDispersion::default());
        let d = derivs(
            h,
            MassDispersion {
                iyy_pct: 10.0,
                ..Default::default()
            },
        );
        let ratio = d.omega_sp_rad_s / nom.omega_sp_rad_s;
        assert!(
            (ratio - expected).abs() <= 2e-4,
            "{h}: omega_sp {:.4} -> {:.4} rad/s, ratio {ratio:.5}, expected {expected:.5}",
            nom.omega_sp_rad_s,
            d.omega_sp_rad_s
        );
        // M_a itself scales exactly as 1/Iyy (same trim: Iyy does not enter
        // the force or moment balance).
        assert!(
            (d.m_a / nom.m_a - 1.0 / 1.1).abs() <= 1e-6,
            "{h}: M_a {} -> {}",
            nom.m_a,
            d.m_a
        );
        assert!(
            (d.alpha_rad - nom.alpha_rad).abs() <= 1e-9,
            "{h}: trim alpha moved"
        );
    }
}

#[test]
fn cg_forward_raises_the_static_margin_by_the_shift() {
    // The moment tables are about the nominal CG (AERORP stays there); a CG
    // shift dx (aft +) adds the normal force's moment N dx, so
    // d(M_a) = q S C_N_alpha dx / Iyy. With the alpha equation's
    // Z_a = -(q S CL_alpha + T)/(m V) and T = D at level trim,
    // q S C_N_alpha = q S CL_alpha + D - L sin(alpha) ~ -Z_a m V, so
    // d(M_a) = -dx m V Z_a / Iyy, up to L alpha / (q S CL_alpha) =
    // alpha CL / CL_alpha ~ 0.04 * 0.2 / 4 = 0.2 %. The static margin read
    // from the linearisation, SM = -Cm_a/CL_a = M_a Iyy / (c m V Z_a), then
    // rises by the forward shift (5 % MAC). The physical airframe's elevon
    // lift (trim deflection in the normal force) adds a few tenths of a
    // percent: 1 % on both. Measured: dM_a within 0.01 % (identified) and
    // 0.17 % (physical); SM 0.1407 -> 0.1908 and 0.1412 -> 0.1910.
    for h in PlantHypothesis::ALL {
        let p = nominal_mass_properties(&aircraft_root(), h).unwrap();
        let d = MassDispersion {
            cg_pct_mac: -5.0,
            ..Default::default()
        };
        let dx = -0.05 * p.mac_m;
        let nom = derivs(h, MassDispersion::default());
        let fwd = derivs(h, d);
        assert!(fwd.m_a < nom.m_a, "{h}: M_a {} -> {}", nom.m_a, fwd.m_a);
        let predicted = -dx * p.mass_kg * NOMINAL_SPEED_M_S * nom.z_a / p.iyy_kg_m2;
        let got = fwd.m_a - nom.m_a;
        assert!(
            (got / predicted - 1.0).abs() <= 0.01,
            "{h}: dM_a {got:.4} vs predicted {predicted:.4} 1/s^2"
        );
        let sm =
            |x: &Derivs| x.m_a * p.iyy_kg_m2 / (p.mac_m * p.mass_kg * NOMINAL_SPEED_M_S * x.z_a);
        let (s0, s1) = (sm(&nom), sm(&fwd));
        eprintln!(
            "{h}: dM_a {got} predicted {predicted}; sm {s0} -> {s1}; omega {} -> {}",
            nom.omega_sp_rad_s, fwd.omega_sp_rad_s
        );
        assert!(
            ((s1 - s0) - 0.05).abs() <= 0.05 * 0.01,
            "{h}: static margin {s0:.4} -> {s1:.4} (expected +0.05)"
        );
        // A forward CG stiffens the short period.
        assert!(fwd.omega_sp_rad_s > nom.omega_sp_rad_s);
    }
}

#[test]
fn mass_plus_10_pct_raises_trim_alpha_as_the_trimmed_lift_slope_says() {
    // Level trim: L + T sin(alpha) = W with linear CL(alpha, de) between the
    // stall angles, and the moment balance ties de to alpha:
    // de = -(Cm0 + Cm_a alpha)/Cm_d, so the trimmed lift slope is
    // CL_a,trim = CL_a (1 - (CL_d/CL_a)(Cm_a/Cm_d))
    //           = CL_a (1 - (Z_d/Z_a)(M_a/M_d)),
    // and dW = 0.1 m g gives d(alpha) = dW / (q S CL_a,trim)
    // = 0.1 g / (-Z_a V (1 - Z_d M_a /(Z_a M_d))). The thrust terms (T/(mV)
    // in Z_a, T sin(alpha) in the balance) and the induced-drag change of the
    // thrust are below 1 % of the lift slope (T/(q S CL_a) ~ CD/CL_a): 2 %.
    // The identified airframe's strong elevon lift (its right-half-plane
    // zero) makes the trimmed slope NEGATIVE, -6.28 against +6.27 1/s for
    // the physical one: heavier, it trims at a LOWER alpha with more
    // trailing-edge-down elevon (the reversed trim gradient of the aircraft
    // module's envelope notes); the prediction carries that sign.
    // Measured: -0.4963 deg vs -0.4972 (identified), +0.4952 vs +0.4976 deg.
    for h in PlantHypothesis::ALL {
        let nom = derivs(h, MassDispersion::default());
        let at = |pct: f64| {
            derivs(
                h,
                MassDispersion {
                    mass_pct: pct,
                    ..Default::default()
                },
            )
            .alpha_rad
        };
        let (lo, hi) = (at(-10.0), at(10.0));
        let da = hi - nom.alpha_rad;
        let slope = -nom.z_a * (1.0 - nom.z_d * nom.m_a / (nom.z_a * nom.m_d));
        let predicted = 0.1 * G_M_S2 / (slope * NOMINAL_SPEED_M_S);
        eprintln!("{h}: alpha {lo} {} {hi}; da {da} predicted {predicted}; slope {slope} z_a {} z_d {} m_a {} m_d {}", nom.alpha_rad, nom.z_a, nom.z_d, nom.m_a, nom.m_d);
        let expect_sign = match h {
            PlantHypothesis::Identified => -1.0,
            PlantHypothesis::Physical => 1.0,
        };
        assert_eq!(da.signum(), expect_sign, "{h}: d(alpha) {da}");
        assert!(
            (da / predicted - 1.0).abs() <= 0.02,
            "{h}: d(alpha) {:.4} deg vs predicted {:.4} deg",
            da.to_degrees(),
            predicted.to_degrees()
        );
        // Linear in the weight (CL is linear between the stall angles):
        // the two 10 % steps agree to the same thrust-term order.
        let symmetric = (hi - nom.alpha_rad) / (nom.alpha_rad - lo);
        assert!(
            (symmetric - 1.0).abs() <= 0.02,
            "{h}: alpha(-10 %) {lo}, alpha(0) {}, alpha(+10 %) {hi}",
            nom.alpha_rad
        );
    }
}

/// Trims and flies 2 s of an elevon doublet, returning (q, theta) per step.
fn doublet(fdm: &mut Fdm) -> Vec<(f64, f64)> {
    trim(fdm, NOMINAL_SPEED_M_S, 0.0).unwrap();
    let cmd = fdm.handle("fcs/elevator-cmd-norm").unwrap();
    let q = fdm.handle("velocities/q-rad_sec").unwrap();
    let th = fdm.handle("attitude/theta-rad").unwrap();
    (0..2000)
        .map(|k| {
            let u = match k {
                100..=299 => 0.05,
                300..=499 => -0.05,
                _ => 0.0,
            };
            fdm.set(&cmd, u).unwrap();
            fdm.step().unwrap();
            (fdm.get(&q).unwrap(), fdm.get(&th).unwrap())
        })
        .collect()
}

#[test]
fn a_zero_dispersion_copy_flies_bit_identically_to_the_nominal_files() {
    // The dispersed-copy path with zero dispersion rewrites the three values
    // with their own doubles: it must not change a single bit of the flight,
    // which shows that the copy carries everything else unchanged.
    let tmp = tempfile::tempdir().unwrap();
    let root = aircraft_root();
    for h in PlantHypothesis::ALL {
        let copy = write_dispersed(&root, h, &MassDispersion::default(), tmp.path()).unwrap();
        assert_eq!(copy.nominal, copy.dispersed);
        let mut a = load_from(&root, h, DEFAULT_RATE_HZ).unwrap();
        let mut b = load_with_paths(
            &FdmPaths {
                root: root.clone(),
                aircraft: copy.aircraft_dir.clone(),
                engine: "engine".into(),
                systems: "systems".into(),
            },
            h,
            DEFAULT_RATE_HZ,
        )
        .unwrap();
        let (ta, tb) = (doublet(&mut a), doublet(&mut b));
        assert!(ta
            .iter()
            .zip(&tb)
            .all(|(x, y)| x.0.to_bits() == y.0.to_bits() && x.1.to_bits() == y.1.to_bits()));
        // Written once: a second call finds the same directory.
        let again = write_dispersed(&root, h, &MassDispersion::default(), tmp.path()).unwrap();
        assert_eq!(again.aircraft_dir, copy.aircraft_dir);
    }
}

#[test]
fn the_plant_with_a_zero_dispersion_is_the_nominal_plant_and_a_dispersed_one_linearises() {
    let run = |cfg: &JsbsimConfig| {
        let mut p = JsbsimPlant::new(cfg).unwrap();
        p.reset(&Atmosphere::default()).unwrap();
        let mut out = Vec::new();
        for k in 0..1000 {
            p.step(if (50..250).contains(&k) { 0.05 } else { 0.0 })
                .unwrap();
            let m = p.measure();
            out.push((m.q_rad_s.to_bits(), m.theta_rad.to_bits()));
        }
        out
    };
    let nominal = JsbsimConfig::default();
    let zero = JsbsimConfig {
        mass: MassDispersion {
            mass_pct: 0.0,
            iyy_pct: -0.0,
            cg_pct_mac: 0.0,
        },
        ..JsbsimConfig::default()
    };
    assert_eq!(run(&nominal), run(&zero));

    // At a dispersed condition the plant re-trims (the identified airframe,
    // heavier, trims at a lower alpha: see the mass test) and its
    // linearisation is that of the dispersed aircraft (same command-to-q DC
    // sign).
    let heavy = JsbsimConfig {
        mass: MassDispersion {
            mass_pct: 20.0,
            iyy_pct: 15.0,
            cg_pct_mac: -3.0,
        },
        ..JsbsimConfig::default()
    };
    let mut pn = JsbsimPlant::new(&nominal).unwrap();
    let mut ph = JsbsimPlant::new(&heavy).unwrap();
    assert!(ph.trim_point().alpha_rad < pn.trim_point().alpha_rad - 1e-3);
    let gn = pn.linearisation().unwrap();
    let gh = ph.linearisation().unwrap();
    let (kn, kh) = (gn.dc_gain(), gh.dc_gain());
    assert!(
        kn.is_finite() && kh.is_finite() && kn.signum() == kh.signum(),
        "{kn} {kh}"
    );
    assert_ne!(gn, gh);
}

#[test]
fn bad_dispersions_are_refused_naming_the_field() {
    for (d, field) in [
        (
            MassDispersion {
                mass_pct: -60.0,
                ..Default::default()
            },
            "jsbsim.mass.mass_pct",
        ),
        (
            MassDispersion {
                iyy_pct: 150.0,
                ..Default::default()
            },
            "jsbsim.mass.iyy_pct",
        ),
        (
            MassDispersion {
                cg_pct_mac: f64::INFINITY,
                ..Default::default()
            },
            "jsbsim.mass.cg_pct_mac",
        ),
    ] {
        let e = JsbsimPlant::new(&JsbsimConfig {
            mass: d,
            ..JsbsimConfig::default()
        })
        .unwrap_err()
        .to_string();
        assert!(e.contains(field), "{e}");
    }
    // The campaign refuses an out-of-range axis up front, naming it.
    let mut spec = CampaignSpec::from_toml(DEFAULT_SPEC, "default.toml").unwrap();
    spec.dispersions.cg_pct = Axis::Range {
        min: -40.0,
        max: 0.0,
        points: None,
    };
    let e = spec
        .check_plant_support("default.toml")
        .unwrap_err()
        .to_string();
    assert!(e.contains("dispersions.cg_pct"), "{e}");
}
