//! `imcpitch match-aircraft`: derives the airframes of a vehicle's model
//! (the paper's by default), refines them on JSBSim's full linearisation,
//! writes the aircraft files, the match report (`aircraft-match.{csv,md}`,
//! Bode overlay) and the envelope tables (`aircraft-envelope.{csv,md}`,
//! plots). The work is the library's ([`imcpitch::aircraft::matched`]);
//! this file parses and prints. Nothing is written when the match fails.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::Context;
use serde::Serialize;

use imcpitch::aircraft::matched::{
    envelope_sweep, match_aircraft, write_aircraft, EnvelopePoint, MatchReport, MatchedAirframe,
};
use imcpitch::aircraft::matching::Airframe;
use imcpitch::aircraft::refine::{Evaluation, BAND_POINTS};
use imcpitch::aircraft::{aircraft_root, PlantHypothesis};
use imcpitch::lti::{logspace, TransferFunction};
use imcpitch::report::{
    bode_plot, fmt_short, fmt_sig, line_plot, write_atomic, write_csv_atomic, BodeCurve, BodePlot,
    LinePlot, LineStyle, MarkdownTable, Progress, RefLine, Series,
};
use imcpitch::vehicle::Vehicle;

use super::campaign::ProgressArgs;

/// Arguments of `imcpitch match-aircraft`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Vehicle file (default: the embedded paper vehicle, zolotas2023).
    #[arg(long)]
    vehicle: Option<PathBuf>,
    /// Root whose `aircraft/` receives the generated files (default: for
    /// the paper's vehicle the repository, or IMCPITCH_AIRCRAFT_ROOT; for
    /// another vehicle the --out directory).
    #[arg(long)]
    root: Option<PathBuf>,
    /// Results directory (default `results` for the paper's vehicle; required
    /// with --vehicle).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Gauss-Newton iterations of the refinement (0: the derivation only).
    #[arg(long, default_value_t = imcpitch::aircraft::matched::DEFAULT_ITERATIONS)]
    iterations: usize,
    /// Skip the envelope sweep.
    #[arg(long)]
    no_envelope: bool,
    #[command(flatten)]
    progress: ProgressArgs,
}

#[derive(Serialize)]
struct MatchRow {
    hypothesis: &'static str,
    stage: &'static str,
    omega_rad_s: f64,
    qd_mag_db: f64,
    qd_phase_deg: f64,
    model_mag_db: f64,
    model_phase_deg: f64,
    mag_err_db: f64,
    phase_err_deg: f64,
}

#[derive(Serialize)]
struct EnvelopeRow {
    hypothesis: &'static str,
    speed_m_s: f64,
    trim_method: String,
    alpha_deg: f64,
    elevon_norm: f64,
    throttle_norm: f64,
    max_residual: f64,
    omega_sp_rad_s: f64,
    zeta_sp: f64,
    sp_re_rad_s: f64,
    sp_im_rad_s: f64,
    zero_rad_s: f64,
    gain: f64,
    omega_ph_rad_s: f64,
    zeta_ph: f64,
}

/// A staging JSBSim root for the envelope sweep, removed on drop.
struct Staging(PathBuf);

impl Drop for Staging {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Runs `imcpitch match-aircraft`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let vehicle = match &args.vehicle {
        Some(f) => Vehicle::from_file(f)?,
        None => Vehicle::paper()?,
    };
    let paper = vehicle.is_paper();
    let out = match (&args.out, &args.vehicle) {
        (Some(o), _) => o.clone(),
        (None, None) => PathBuf::from("results"),
        (None, Some(_)) => anyhow::bail!(
            "match-aircraft --vehicle needs --out DIR (the aircraft and the match report go there)"
        ),
    };
    let root = match (&args.root, &args.vehicle) {
        (Some(r), _) => r.clone(),
        (None, None) => aircraft_root(),
        (None, Some(_)) => out.clone(),
    };
    let spec = vehicle.match_spec(args.iterations)?;
    // Two stages, each one long library call: the ticker keeps printing
    // while they run.
    let progress = Progress::start(
        "match-aircraft",
        "stages",
        if args.no_envelope { 1 } else { 2 },
        0,
        args.progress.mode()?,
    );
    progress.message("deriving and refining the airframes");
    let report = match_aircraft(&spec)
        .with_context(|| format!("matching an aircraft to vehicle {}", vehicle.name()))?;
    progress.inc(false);
    // The sweep runs on a staging copy: a trim failure writes nothing.
    let staging = Staging(
        std::env::temp_dir().join(format!("imcpitch-match-staging-{}", std::process::id())),
    );
    let _ = std::fs::remove_dir_all(&staging.0);
    write_aircraft(&report, &staging.0.join("aircraft"))?;
    let envelope = if args.no_envelope {
        None
    } else {
        progress.message("trimming over the envelope");
        let e = envelope_sweep(&staging.0, &report.hypotheses(), spec.envelope_m_s)
            .context("trimming the matched aircraft over the envelope")?;
        progress.inc(false);
        Some(e)
    };
    progress.finish();
    write_aircraft(&report, &root.join("aircraft"))?;
    for m in &report.airframes {
        let r = &m.refinement;
        outln!(
            "{}: max |dB| {:.3} -> {:.3}, max |deg| {:.3} -> {:.3}, pole {:.2} % zero {:.2} %",
            m.hypothesis,
            r.initial.max_mag_err_db(),
            r.evaluation.max_mag_err_db(),
            r.initial.max_phase_err_deg(),
            r.evaluation.max_phase_err_deg(),
            100.0 * r.evaluation.pole_err_rel,
            100.0 * r.evaluation.zero_err_rel
        );
        outln!("{}", aero_and_command_path(m));
    }
    for (h, why) in &report.skipped {
        outln!("{h}: no airframe ({why})");
    }
    write_match_report(&out, &report, paper)?;
    if let Some(points) = &envelope {
        write_envelope(&out, points, paper, spec.choices.altitude_m)?;
    }
    if !paper {
        outln!(
            "vehicle {}: aircraft in {}/aircraft/ ({}), report in {} ({:.1} s)",
            vehicle.name(),
            root.display(),
            report
                .hypotheses()
                .iter()
                .map(|h| h.model_name())
                .collect::<Vec<_>>()
                .join(", "),
            out.display(),
            report.elapsed_s
        );
    }
    Ok(ExitCode::SUCCESS)
}

fn rows_of(h: PlantHypothesis, stage: &'static str, e: &Evaluation) -> Vec<MatchRow> {
    e.band
        .iter()
        .map(|b| MatchRow {
            hypothesis: h.id(),
            stage,
            omega_rad_s: b.omega_rad_s,
            qd_mag_db: b.qd_mag_db,
            qd_phase_deg: b.qd_phase_deg,
            model_mag_db: b.model_mag_db,
            model_phase_deg: b.model_phase_deg,
            mag_err_db: b.mag_err_db,
            phase_err_deg: b.phase_err_deg,
        })
        .collect()
}

fn bode_curve(
    name: &str,
    g: &TransferFunction,
    lag: Option<&TransferFunction>,
    w: &[f64],
    style: LineStyle,
) -> BodeCurve {
    let mut mag = Vec::new();
    let mut ph = Vec::new();
    let mut prev: Option<f64> = None;
    for &wi in w {
        let s = num_complex::Complex64::new(0.0, wi);
        let mut v = g.eval(s);
        if let Some(l) = lag {
            v *= l.eval(s);
        }
        mag.push(20.0 * v.norm().log10());
        let mut p = v.arg().to_degrees();
        if let Some(q) = prev {
            while p - q > 180.0 {
                p -= 360.0;
            }
            while p - q < -180.0 {
                p += 360.0;
            }
        }
        prev = Some(p);
        ph.push(p);
    }
    BodeCurve {
        name: name.into(),
        omega_rad_s: w.to_vec(),
        mag_db: mag,
        phase_deg: ph,
        style,
        color: None,
    }
}

fn coeff_table(results: &[MatchedAirframe]) -> String {
    let mut header = vec!["quantity".to_string()];
    for m in results {
        header.push(format!("{} (derived)", m.hypothesis.id()));
        header.push(format!("{} (refined)", m.hypothesis.id()));
    }
    let mut t = MarkdownTable::new(header).numeric();
    type Get = fn(&Airframe) -> f64;
    let q: [(&str, Get); 12] = [
        ("CL_alpha (1/rad)", |a| a.aero.cl_alpha),
        ("Cm_alpha (1/rad)", |a| a.aero.cm_alpha),
        ("static margin (MAC)", |a| a.static_margin()),
        ("Cm_q (per qc/2V)", |a| a.aero.cm_q),
        ("CL_de (1/rad, TE down)", |a| a.aero.cl_de),
        ("Cm_de (1/rad, TE down)", |a| a.aero.cm_de),
        ("CL_de / CL_alpha", |a| a.aero.cl_de / a.aero.cl_alpha),
        ("elevon lift arm behind CG (MAC)", |a| a.elevon_arm_chords()),
        ("command sign (+1: TE down)", |a| a.pitch_sign),
        ("Cm0", |a| a.aero.cm0),
        ("Iyy (kg m^2)", |a| a.iyy_kg_m2),
        ("pitch radius of gyration (m)", |a| {
            a.pitch_radius_of_gyration_m()
        }),
    ];
    for (name, f) in q {
        let mut row = vec![name.to_string()];
        for m in results {
            row.push(fmt_sig(f(&m.derived), 4));
            row.push(fmt_sig(f(&m.refinement.airframe), 4));
        }
        t.push_row(row);
    }
    t.render()
}

/// Writes the match report; `paper`: the paper's vehicle, whose report
/// keeps its discussion of the two hypotheses.
fn write_match_report(out: &Path, report: &MatchReport, paper: bool) -> anyhow::Result<()> {
    let target = &report.target;
    let qd = &report.spec.model;
    let results = &report.airframes;
    let mut rows = Vec::new();
    for m in results {
        rows.extend(rows_of(m.hypothesis, "derived", &m.refinement.initial));
        rows.extend(rows_of(m.hypothesis, "refined", &m.refinement.evaluation));
    }
    write_csv_atomic(out.join("aircraft-match.csv"), &rows)?;

    // Bode overlay: the paper's 0.5-100 rad/s, else four octaves around the band.
    let (b0, b1) = report.spec.band_rad_s;
    let range = if paper {
        (0.5, 100.0)
    } else {
        (b0 / 4.0, b1 * 2.5)
    };
    let w = logspace(range.0, range.1, 300)?;
    let qd0 = qd.rational_part();
    let model_name = if paper { "Q_d" } else { "model" };
    let mut curves = vec![bode_curve(
        &format!("{model_name} (delay-free)"),
        &qd0,
        None,
        &w,
        LineStyle::Solid,
    )];
    for m in results {
        let (a, r) = (&m.derived, &m.refinement);
        let lag = m.lag.clone();
        let name = match a.hypothesis {
            PlantHypothesis::Identified => "identified airframe (JSBSim)".to_string(),
            PlantHypothesis::Physical => "physical airframe x all-pass lag (JSBSim)".to_string(),
        };
        curves.push(bode_curve(
            &name,
            &r.evaluation.model.full,
            lag.as_ref(),
            &w,
            LineStyle::Dashed,
        ));
        if a.hypothesis == PlantHypothesis::Physical {
            curves.push(bode_curve(
                "physical airframe alone",
                &r.evaluation.model.full,
                None,
                &w,
                LineStyle::Dotted,
            ));
        }
    }
    let band = |w: f64| format!("band {} rad/s", fmt_short(w, 4));
    bode_plot(
        out.join("figures").join("aircraft-match-bode.svg"),
        &BodePlot {
            title: format!(
                "Elevon command to pitch rate: JSBSim linearisations vs {model_name} (delay-free)"
            ),
            curves,
            omega_range: Some(range),
            vlines: vec![RefLine::new(b0, band(b0)), RefLine::new(b1, band(b1))],
            ..Default::default()
        },
    )?;

    let mut md = String::new();
    if paper {
        let _ = writeln!(
            md,
            "# Aircraft match: JSBSim flying wing vs identified Q_d\n"
        );
        let _ = writeln!(md, "Generated by `imcpitch match-aircraft` (src/aircraft/matching.rs, refine.rs). Target: eq. (1) without its 63 ms delay, `Q_d(s) = ({} s + {}) / (s^2 + {} s + {})`: short period {:.3} rad/s, damping {:.4}, zero {:+.3} rad/s, DC gain {:.4}. The delay, and the physical hypothesis' lag, belong to the harness's command path.\n",
            fmt_sig(target.b1, 5), fmt_sig(target.b0, 5), fmt_sig(target.a1, 5), fmt_sig(target.a0, 5),
            target.omega_rad_s(), target.zeta(), target.zero_rad_s(), target.dc_gain());
    } else {
        let _ = writeln!(
            md,
            "# Aircraft match: JSBSim flying wing vs the vehicle's identified model\n"
        );
        let _ = writeln!(md, "Generated by `imcpitch match-aircraft --vehicle` (src/aircraft/matched.rs) for the {}. Target: the model without its {} s delay, `G(s) = ({} s + {}) / (s^2 + {} s + {})`: short period {:.3} rad/s, damping {:.4}, zero {:+.3} rad/s ({} half-plane), DC gain {:.4}. Hypotheses: {}. The delay{} belongs to the harness's command path. Match time {:.1} s.\n",
            report.spec.label, fmt_short(qd.delay_s(), 4),
            fmt_sig(target.b1, 5), fmt_sig(target.b0, 5), fmt_sig(target.a1, 5), fmt_sig(target.a0, 5),
            target.omega_rad_s(), target.zeta(), target.zero_rad_s(),
            if target.zero_rad_s() > 0.0 { "right" } else { "left" }, target.dc_gain(),
            report.hypotheses().iter().map(|h| h.id()).collect::<Vec<_>>().join(", "),
            if results.len() > 1 { ", and the physical hypothesis' lag," } else { "" },
            report.elapsed_s);
    }
    let _ = writeln!(md, "## What is aerodynamics and what is command path\n");
    for m in results {
        let _ = writeln!(md, "- {}\n", aero_and_command_path(m));
    }
    for (h, why) in &report.skipped {
        let _ = writeln!(md, "- {h}: no airframe ({why})\n");
    }
    let _ = writeln!(md, "## Derivation\n");
    let _ = writeln!(md, "Short-period model at the trim speed (body axes, aero reference point at the CG, thrust through the CG, command `d` in -1..1):\n");
    let _ = writeln!(md, "```text\nalpha' = Za alpha + q + Zd d              q' = Ma alpha + Mq q + Md d\nZa = -(qbar S CL_a + T)/(m V)   Zd = -qbar S CL_d/(m V)   Ma = qbar S c Cm_a/Iyy\nMq = qbar S c (c/2V) Cm_q/Iyy    Md = qbar S c Cm_d/Iyy\nq/d = (Md s + Ma Zd - Za Md) / (s^2 - (Za + Mq) s + Za Mq - Ma)\n```\n");
    let _ = writeln!(md, "`Za` follows from the planform (DATCOM lift slope), mass and speed; the rest in order: `Mq = -a1 - Za`, `Ma = Za Mq - a0`, `Md = b1`, `Zd = (b0 + Za Md)/Ma`. The zero is `Za (1 - SM/l_d)` with static margin `SM = -Cm_a/CL_a` and elevon lift arm `l_d = -Cm_d/CL_d`: a right-half-plane zero needs the elevon's lift to act closer behind the CG than the neutral point. With a chosen static margin, `Iyy = Cm_a qbar S c / Ma`.\n");
    let a0 = &results[0].derived;
    let p = &a0.planform;
    let sweep = fmt_short(p.sweep_le_rad.to_degrees(), 4);
    let length = fmt_short(p.length_m(), 4);
    let _ = writeln!(md, "Inputs: span {} m, LE sweep {sweep} deg, root chord {} m, tip chord {:.3} m (length {length} m), S = {:.4} m^2, MAC = {:.4} m, A = {:.3}, CL_alpha = {:.3} /rad; mass {} kg; trim {} m/s at {} m (rho = {:.4} kg/m^3); static margin {}; elevon travel +-{:.0} deg per unit command.\n",
        p.span_m, p.root_chord_m, p.tip_chord_m, p.area_m2(), p.mac_m(), p.aspect_ratio(), p.lift_slope_per_rad(),
        fmt_short(a0.choices.mass_kg, 4), a0.choices.trim_speed_m_s, a0.choices.altitude_m,
        imcpitch::aircraft::geometry::isa_density_kg_m3(a0.choices.altitude_m), a0.choices.static_margin, a0.choices.elevon_max_rad.to_degrees());
    let d = &a0.derivatives;
    let mut per_h = String::new();
    for m in results {
        let _ = write!(
            per_h,
            " {}{}: Md = {:.2}, Zd = {:.3}.",
            m.hypothesis.id()[..1].to_ascii_uppercase(),
            &m.hypothesis.id()[1..],
            m.derived.derivatives.m_delta,
            m.derived.derivatives.z_delta
        );
    }
    let _ = writeln!(
        md,
        "{} dimensional derivatives: Za = {:.3} 1/s, Mq = {:.3} 1/s, Ma = {:.2} 1/s^2.{per_h}\n",
        if results.len() > 1 { "Shared" } else { "Its" },
        d.z_alpha,
        d.m_q,
        d.m_alpha
    );
    let _ = writeln!(md, "## Coefficients\n\n{}\n", coeff_table(results));
    if paper {
        write_paper_hypotheses(&mut md, results);
    } else {
        let _ = writeln!(md, "Plausibility (src/aircraft/matching.rs `check_plausible`): elevon lift slope at most {} CL_alpha, pitch radius of gyration {}-{} of the wing's length, the elevon's lift behind the CG, trim at least 2 deg below the stall.\n",
            imcpitch::aircraft::matching::MAX_ELEVON_LIFT_PER_CL_ALPHA,
            imcpitch::aircraft::matching::RADIUS_OF_GYRATION_PER_LENGTH.0,
            imcpitch::aircraft::matching::RADIUS_OF_GYRATION_PER_LENGTH.1);
    }
    let _ = writeln!(md, "## Refinement on the full linearisation\n\nThe phugoid's tail lifts |q/d| at {} rad/s; Gauss-Newton on (Cm_alpha, Cm_q, CL_de, Cm_de) minimises the band errors scaled by 1 dB and 5 deg plus the pole (3 %) and zero (5 %) deviations, each residual one JSBSim trim + FGLinearization.\n", fmt_short(b0, 4));
    write_refinement_table(&mut md, results);
    if paper {
        let _ = writeln!(md, "The refinement trades the short-period gain (DC gain of the modal part about 7 % below Q_d's 1.6247) and a little pole and zero accuracy for the band fit: the phugoid's zero-pole pair near 0.5-0.8 rad/s adds magnitude at the bottom of the band that the short period must give back.\n");
        let _ = writeln!(md, "Acceptance (issue 4): |dB| <= 1 and |deg| <= 5 at {BAND_POINTS} log-spaced frequencies in 2-40 rad/s, short-period pole within 3 %, zero within 5 %. Physical errors include the all-pass lag.\n");
    } else {
        let _ = writeln!(md, "Acceptance (the match fails otherwise and writes nothing): |dB| <= 1 and |deg| <= 5 at {BAND_POINTS} log-spaced frequencies in {}-{} rad/s, short-period pole within 3 %, zero within 5 %. Physical errors include the all-pass lag.\n", fmt_short(b0, 4), fmt_short(b1, 4));
    }
    for m in results {
        let r = &m.refinement;
        let _ = writeln!(md, "### {} (refined)\n", m.hypothesis.id());
        let _ = writeln!(
            md,
            "Full model: `{}`; short-period part: `{}`.\n",
            r.evaluation.model.full.time_constant_form(),
            r.evaluation.model.short_period.time_constant_form()
        );
        let mut t = MarkdownTable::new([
            "w (rad/s)",
            &format!("|{model_name}| dB"),
            "model dB",
            "err dB",
            &format!("{model_name} deg"),
            "model deg",
            "err deg",
        ])
        .numeric();
        for b in &r.evaluation.band {
            t.push_row([
                fmt_sig(b.omega_rad_s, 4),
                fmt_sig(b.qd_mag_db, 4),
                fmt_sig(b.model_mag_db, 4),
                fmt_sig(b.mag_err_db, 3),
                fmt_sig(b.qd_phase_deg, 4),
                fmt_sig(b.model_phase_deg, 4),
                fmt_sig(b.phase_err_deg, 3),
            ]);
        }
        let _ = writeln!(md, "{}\n", t.render());
    }
    let _ = writeln!(md, "![Bode overlay](figures/aircraft-match-bode.svg)\n");
    write_atomic(out.join("aircraft-match.md"), md.as_bytes())?;
    Ok(())
}

/// One line on a matched airframe: what its aerodynamics realise (the
/// airframe chosen) and what its command path carries.
fn aero_and_command_path(m: &imcpitch::aircraft::matched::MatchedAirframe) -> String {
    let s = &m.sizing;
    let a = &m.airframe;
    let t = &s.airframe_target;
    let airframe = format!(
        "{} airframe{}: span {:.3} m, mass {:.4} kg (CL {:.3} at trim), static margin {:.3} MAC, elevon travel +-{:.1} deg, motors 2 x {:.0} W; its aerodynamics realise (b1 s + b0)/(s^2 + a1 s + a0) with b1 {}, b0 {}, a1 {}, a0 {} (short period {:.3} rad/s, damping {:.3}, zero {:+.3} rad/s)",
        m.hypothesis,
        if s.searched { " (searched: the default airframe is not plausible)" } else { "" },
        a.planform.span_m,
        a.choices.mass_kg,
        a.choices.mass_kg * imcpitch::aircraft::geometry::G0_M_S2
            / (0.5
                * imcpitch::aircraft::geometry::isa_density_kg_m3(a.choices.altitude_m)
                * a.choices.trim_speed_m_s.powi(2)
                * a.planform.area_m2()),
        a.choices.static_margin,
        a.choices.elevon_max_rad.to_degrees(),
        a.choices.motor_power_w,
        fmt_sig(t.b1, 5),
        fmt_sig(t.b0, 5),
        fmt_sig(t.a1, 5),
        fmt_sig(t.a0, 5),
        t.omega_rad_s(),
        t.zeta(),
        t.zero_rad_s()
    );
    let path = match (&s.element_text, &m.lag) {
        (Some(e), _) => format!(
            "; command path: the element E(s) = {e} (what the airframe cannot realise: airframe times E is the model; flown by the harness at the JSBSim step and in every linear prediction)"
        ),
        (None, Some(l)) => format!("; command path: the hypothesis' lag {}", l.time_constant_form()),
        (None, None) => "; command path: the delay only".to_string(),
    };
    let why = if s.why.is_empty() {
        String::new()
    } else {
        format!(" [{}]", s.why.join("; "))
    };
    format!("{airframe}{path}{why}")
}

/// The paper's discussion of its two hypotheses (the coefficients the
/// identified zero demands, the physical mirror and its lag).
fn write_paper_hypotheses(md: &mut String, results: &[MatchedAirframe]) {
    let d = &results[0].derived.derivatives;
    let _ = writeln!(md, "**Identified hypothesis: unusual coefficients.** The airframe's own +6.37 rad/s zero needs an elevon whose lift per unit command is about half the wing's CL_alpha (CL_de about {:.1} per rad, more than the whole wing's lift slope) acting only {:.2} MAC behind the CG, with the positive command deflecting the trailing edge down. No trailing-edge elevon does this; it is what taking the identified zero literally as aerodynamics demands.\n",
        results[0].refinement.airframe.aero.cl_de, results[0].refinement.airframe.elevon_arm_chords());
    let _ = writeln!(md, "**Physical hypothesis.** Same wing and inertia; as derived also the same Cm_alpha, Cm_q and Cm_de (the refinement then moves each hypothesis' four coefficients separately, by a few per cent); the elevon's lift is {:.2} per rad acting {:.2} MAC behind the CG (positive command = trailing edge up, the opposite of JSBSim's and standard aerodynamics' trailing-edge-down-positive convention; the aircraft files state the sign), giving the mirror-image zero near -6.37 rad/s. The difference to Q_d is the command-path all-pass `(1 - s/6.37)/(1 + s/6.37)` (unit gain, `2 atan(w/6.37)` of lag) that `imcpitch::aircraft::command_path_lag` returns. At 18 m/s a zero at exactly -6.37 needs SM/l_d = 1 - 6.37/|Za| = {:.2}; with a 14 % static margin the arm is {:.2} MAC, at the short end of real elevons (0.5-1.2 MAC): a Zagi-like 1.2 MAC arm would put the zero near Za = {:.1} rad/s.\n",
        results[1].refinement.airframe.aero.cl_de, results[1].refinement.airframe.elevon_arm_chords(), 1.0 - 6.37 / d.z_alpha.abs(), results[1].refinement.airframe.elevon_arm_chords(), d.z_alpha);
}

/// The derived vs refined summary table.
fn write_refinement_table(md: &mut String, results: &[MatchedAirframe]) {
    let mut t = MarkdownTable::new([
        "hypothesis",
        "stage",
        "max abs dB err",
        "max abs deg err",
        "SP w (rad/s)",
        "SP zeta",
        "SP pole err %",
        "zero (rad/s)",
        "zero err %",
        "gain",
        "phugoid w (rad/s)",
        "phugoid zeta",
        "trim",
    ])
    .numeric();
    for m in results {
        let r = &m.refinement;
        for (stage, e) in [("derived", &r.initial), ("refined", &r.evaluation)] {
            t.push_row([
                m.hypothesis.id().to_string(),
                stage.to_string(),
                fmt_sig(e.max_mag_err_db(), 3),
                fmt_sig(e.max_phase_err_deg(), 3),
                fmt_sig(e.model.omega_sp_rad_s, 4),
                fmt_sig(e.model.zeta_sp, 4),
                fmt_sig(100.0 * e.pole_err_rel, 3),
                fmt_sig(e.model.zero_rad_s, 4),
                fmt_sig(100.0 * e.zero_err_rel, 3),
                fmt_sig(e.model.gain, 4),
                fmt_sig(e.model.omega_ph_rad_s, 3),
                fmt_sig(e.model.zeta_ph, 3),
                e.trim.method.id().to_string(),
            ]);
        }
    }
    let _ = writeln!(md, "{}\n", t.render());
}

/// Writes the envelope tables and plots; `paper`: the paper's vehicle,
/// whose report keeps its discussion of the two trim gradients.
fn write_envelope(
    out: &Path,
    points: &[EnvelopePoint],
    paper: bool,
    altitude_m: f64,
) -> anyhow::Result<()> {
    let rows: Vec<EnvelopeRow> = points
        .iter()
        .map(|p| {
            let (tp, m) = (&p.trim, &p.model);
            EnvelopeRow {
                hypothesis: p.hypothesis.id(),
                speed_m_s: tp.speed_m_s,
                trim_method: tp.method.id().to_string(),
                alpha_deg: tp.alpha_rad.to_degrees(),
                elevon_norm: tp.elevon_norm,
                throttle_norm: tp.throttle_norm,
                max_residual: tp.max_residual,
                omega_sp_rad_s: m.omega_sp_rad_s,
                zeta_sp: m.zeta_sp,
                sp_re_rad_s: m.short_period_poles[0].re,
                sp_im_rad_s: m.short_period_poles[0].im,
                zero_rad_s: m.zero_rad_s,
                gain: m.gain,
                omega_ph_rad_s: m.omega_ph_rad_s,
                zeta_ph: m.zeta_ph,
            }
        })
        .collect();
    let mut hypotheses: Vec<PlantHypothesis> = Vec::new();
    for p in points {
        if !hypotheses.contains(&p.hypothesis) {
            hypotheses.push(p.hypothesis);
        }
    }
    write_csv_atomic(out.join("aircraft-envelope.csv"), &rows)?;
    let mut md = String::from("# Aircraft envelope: trim and pitch dynamics vs speed\n\n");
    if paper {
        md.push_str("Generated by `imcpitch match-aircraft`: each row is a trim (JSBSim's where it converges, else the Newton trim) and an FGLinearization of the elevon-command-to-q response, level flight at 150 m. Zero: the effective short-period zero (physical: the airframe's, before the command-path all-pass). Gain: DC gain of the short-period modal part.\n\nThe identified airframe's trim gradient is reversed: its elevon lift outweighs its moment, so below the nominal speed it trims with the trailing edge further down and *less* alpha (-4 deg at 12 m/s, gliding almost power-off), the same sign condition (static margin larger than the elevon's lift arm) that puts its zero in the right half-plane. The physical airframe trims the usual way (more alpha, trailing edge up at low speed). Both zeros scale with speed (about Za, proportional to V), so the non-minimum-phase time constant shrinks from 0.27 s at 12 m/s to 0.11 s at 25 m/s.\n\n");
    } else {
        let _ = write!(md, "Generated by `imcpitch match-aircraft --vehicle`: each row is a trim (JSBSim's where it converges, else the Newton trim) and an FGLinearization of the elevon-command-to-q response of the matched aircraft, level flight at {} m. Zero: the effective short-period zero (physical: the airframe's, before the command-path all-pass). Gain: DC gain of the short-period modal part.\n\n",
            fmt_short(altitude_m, 4));
    }
    let mut t = MarkdownTable::new([
        "plant",
        "V (m/s)",
        "trim",
        "alpha (deg)",
        "elevon",
        "throttle",
        "residual",
        "SP w (rad/s)",
        "SP zeta",
        "zero (rad/s)",
        "gain",
        "phugoid w",
        "phugoid zeta",
    ])
    .numeric();
    for r in &rows {
        t.push_row([
            r.hypothesis.to_string(),
            fmt_sig(r.speed_m_s, 3),
            r.trim_method.clone(),
            fmt_sig(r.alpha_deg, 3),
            fmt_sig(r.elevon_norm, 3),
            fmt_sig(r.throttle_norm, 3),
            fmt_sig(r.max_residual, 2),
            fmt_sig(r.omega_sp_rad_s, 4),
            fmt_sig(r.zeta_sp, 3),
            fmt_sig(r.zero_rad_s, 4),
            fmt_sig(r.gain, 4),
            fmt_sig(r.omega_ph_rad_s, 3),
            fmt_sig(r.zeta_ph, 3),
        ]);
    }
    md.push_str(&t.render());
    md.push_str("\n\n![short period](figures/aircraft-envelope-short-period.svg)\n![zero and gain](figures/aircraft-envelope-zero-gain.svg)\n![phugoid](figures/aircraft-envelope-phugoid.svg)\n");
    write_atomic(out.join("aircraft-envelope.md"), md.as_bytes())?;

    let series = |f: fn(&EnvelopeRow) -> f64, label: &str| -> Vec<Series> {
        hypotheses
            .iter()
            .map(|h| {
                let rs: Vec<&EnvelopeRow> =
                    rows.iter().filter(|r| r.hypothesis == h.id()).collect();
                Series::new(
                    format!("{label} ({})", h.id()),
                    rs.iter().map(|r| r.speed_m_s).collect(),
                    rs.iter().map(|r| f(r)).collect(),
                )
            })
            .collect()
    };
    let fig = out.join("figures");
    let mut s = series(|r| r.omega_sp_rad_s, "SP w rad/s");
    s.extend(series(|r| 10.0 * r.zeta_sp, "10 x SP zeta"));
    line_plot(
        fig.join("aircraft-envelope-short-period.svg"),
        &LinePlot {
            title: "Short period vs speed".into(),
            x_label: "V (m/s)".into(),
            y_label: "w (rad/s), 10 zeta".into(),
            series: s,
            ..Default::default()
        },
    )?;
    let mut s = series(|r| r.zero_rad_s, "zero rad/s");
    s.extend(series(|r| r.gain, "gain"));
    line_plot(
        fig.join("aircraft-envelope-zero-gain.svg"),
        &LinePlot {
            title: "Effective zero and short-period gain vs speed".into(),
            x_label: "V (m/s)".into(),
            y_label: "zero (rad/s), gain (rad/s per unit)".into(),
            series: s,
            ..Default::default()
        },
    )?;
    let mut s = series(|r| r.omega_ph_rad_s, "phugoid w rad/s");
    s.extend(series(|r| r.zeta_ph, "phugoid zeta"));
    line_plot(
        fig.join("aircraft-envelope-phugoid.svg"),
        &LinePlot {
            title: "Phugoid vs speed".into(),
            x_label: "V (m/s)".into(),
            y_label: "w (rad/s), zeta".into(),
            series: s,
            ..Default::default()
        },
    )?;
    Ok(())
}
