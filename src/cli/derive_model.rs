//! `imcpitch derive-model`: trims and linearises a vehicle's existing JSBSim
//! aircraft (`[aircraft]`) at its speed and altitude, derives the design
//! model ([`imcpitch::vehicle::derive`]), prints the trim, the model, the
//! fit error and the rates, and writes the vehicle file with the derived
//! `[model]` (`--out`). Any error exits 2 and writes nothing.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;

use imcpitch::campaign::convergence;
use imcpitch::report::write_atomic;
use imcpitch::vehicle::derive::{
    derive, derived_vehicle_toml, derived_vehicle_toml_at, ModelMismatch,
};
use imcpitch::vehicle::{Vehicle, VehicleSpec};

/// Arguments of `imcpitch derive-model`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Vehicle file with an `[aircraft]` table.
    #[arg(long)]
    vehicle: PathBuf,
    /// Where to write the vehicle file with the derived `[model]`.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Keep the rule's JSBSim rate: skip the margins' convergence over the
    /// rate (which flies IMC-i's margins at each doubling of it).
    #[arg(long)]
    no_rate_convergence: bool,
}

fn print_mismatch(title: &str, m: &ModelMismatch) {
    let b = &m.band;
    outln!(
        "{title:<16} worst {:.3} dB (at {:.3} rad/s), {:.3} deg (at {:.3} rad/s) over {:.3}..{:.3} rad/s",
        b.worst_db,
        b.worst_db_at_rad_s,
        b.worst_deg,
        b.worst_deg_at_rad_s,
        b.band_rad_s.0,
        b.band_rad_s.1
    );
    let fmt = |v: &[[f64; 2]]| {
        v.iter()
            .map(|[re, im]| {
                if *im == 0.0 {
                    format!("{re:.4}")
                } else {
                    format!("{re:.4}{im:+.4}j")
                }
            })
            .collect::<Vec<_>>()
            .join(", ")
    };
    outln!("{:<16} poles {}", "", fmt(&m.model_poles));
    outln!("{:<16} zeros {}", "", fmt(&m.model_zeros));
    let p = m.aircraft_short_period_pole;
    outln!(
        "{:<16} aircraft short period {:.4}{:+.4}j, zero {:.4} rad/s",
        "",
        p[0],
        p[1],
        m.aircraft_zero_rad_s
    );
}

/// Runs `imcpitch derive-model`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let spec = VehicleSpec::from_file(&args.vehicle)?;
    let d = derive(&spec)?;
    let op = &d.operating_point;
    let t = &op.trim;
    outln!(
        "vehicle          {} ({})",
        spec.name,
        args.vehicle.display()
    );
    outln!(
        "aircraft         {} ({}), pitch command {}",
        op.model,
        spec.aircraft
            .as_ref()
            .map_or(String::new(), |a| a.source.to_string()),
        op.pitch_command
    );
    outln!(
        "trim             {:.3} m/s at {:.1} m: {} ({}), largest residual {:.2e}",
        t.speed_m_s,
        op.altitude_m,
        t.method,
        imcpitch::report::count(t.iterations, "Newton iteration"),
        t.max_residual
    );
    outln!(
        "                 alpha {:.4} deg, theta {:.4} deg, pitch trim {:+.5}, throttle {:.5}",
        t.alpha_rad.to_degrees(),
        t.theta_rad.to_degrees(),
        t.elevon_norm,
        t.throttle_norm
    );
    let l = &t.lateral;
    outln!(
        "                 lateral: aileron {:+.5}, rudder {:+.5}, bank {:+.4} deg at zero sideslip (v', p', r' trimmed)",
        l.aileron_norm,
        l.rudder_norm,
        l.phi_rad.to_degrees()
    );
    let pm = &op.pitch;
    outln!(
        "linearisation    short period {:.4} rad/s (damping {:.4}), phugoid {:.4} rad/s (damping {:.4}), q'/command {:.4} rad/s^2",
        pm.omega_sp_rad_s, pm.zeta_sp, pm.omega_ph_rad_s, pm.zeta_ph, op.qdot_per_command
    );
    match &op.surface {
        None => outln!(
            "surface          no {} that moves: the command path is the linearisation's",
            imcpitch::aircraft::existing::SURFACE_POSITION
        ),
        Some(s) => outln!(
            "surface          {} with the FCS running: {}, dead time {:.4} s, {:+.4} rad for a {} step; {}",
            imcpitch::aircraft::existing::SURFACE_POSITION,
            s.lag_rad_s.map_or("no lag (follows within a step)".to_string(), |c| format!(
                "first-order lag at {c:.2} rad/s, in series with the linearisation"
            )),
            s.dead_time_s,
            s.change_rad,
            imcpitch::aircraft::existing::SURFACE_STEP,
            if s.hysteresis_norm > 0.0 {
                format!(
                    "hysteresis {:.4} of the command ({:.4} rad; not in the linear model: loops through it limit-cycle on signals of that size; recorded as surface_hysteresis_norm)",
                    s.hysteresis_norm, s.hysteresis_rad
                )
            } else {
                "no hysteresis".to_string()
            }
        ),
    }
    if let Some(s) = &op.surface {
        outln!(
            "surface range    moves for a summed command (pitch trim + command) in [{:+.6}, {:+.6}] (held-down FCS sweep; recorded as surface_range_norm): a probe whose command leaves it is saturated",
            s.range_norm.0, s.range_norm.1
        );
    }
    let m = &d.derived.model;
    outln!(
        "derived model    num {}, den {} (descending powers of s), delay {:.5} s",
        imcpitch::report::fmt_coeffs(m.num_descending()),
        imcpitch::report::fmt_coeffs(m.den_descending()),
        m.delay_s()
    );
    outln!(
        "                 delay = fitted {:.5} s + autopilot hold T/2 {:.5} s",
        d.derived.fit_delay_s,
        d.derived.hold_delay_s
    );
    outln!(
        "structures       fitted over the band; chosen: the smallest normalised error e = max(dB / {} dB, deg / {} deg) of those the design serves, fewer parameters within {}x:",
        imcpitch::aircraft::matched::MATCH_TOLERANCE.mag_db,
        imcpitch::aircraft::matched::MATCH_TOLERANCE.phase_deg,
        imcpitch::vehicle::derive::TIE_FACTOR
    );
    for c in &d.derived.candidates {
        outln!(
            "                 {} {:<24} worst {:.3} dB / {:.3} deg, e {:.3}: {}",
            if c.structure == d.derived.structure {
                "*"
            } else {
                " "
            },
            c.structure.name(),
            c.worst_db,
            c.worst_deg,
            c.normalised_error,
            c.refused.as_deref().unwrap_or("served")
        );
    }
    outln!(
        "command sign     {:+} ({})",
        d.derived.command_sign,
        if d.derived.command_sign < 0.0 {
            "the aircraft's q falls for a positive command: the model is the negated \
             linearisation and the flown command is -u"
        } else {
            "a positive command raises q: the flown command is u"
        }
    );
    print_mismatch("fit error", &d.derived.fit);
    let r = &d.derived.rates;
    outln!(
        "rates            JSBSim {} Hz ({:.3} deg lost per cycle of {:.2} rad/s), autopilot {} Hz (w T/2 = {:.3} deg at {:.2} rad/s)",
        r.integration_hz,
        r.integration_phase_per_cycle_deg,
        r.aircraft_pole_rad_s,
        r.autopilot_hz,
        r.hold_phase_deg,
        r.design_pole_rad_s
    );
    if let Some(g) = &d.given_model {
        print_mismatch("[model] vs JSBSim", g);
    }
    let mut integration = None;
    if !args.no_rate_convergence {
        let first = Vehicle::from_toml(&derived_vehicle_toml(&spec, &d), &spec.origin)?;
        outln!(
            "rate convergence IMC-i's margins in the nonlinear loop at delay {:.4} s and +{} s, the JSBSim rate doubled until DM and GM move less than {} ms and {} dB (at most {} doublings):",
            first.model().delay_s(),
            convergence::EXTRA_DELAY_S,
            1e3 * convergence::DM_TOL_S,
            convergence::GM_TOL_DB,
            convergence::MAX_DOUBLINGS
        );
        let mut lines = vec![format!(
            "JSBSim rate chosen by the margins' convergence (imcpitch derive-model; IMC-i, delays {:.4} s and +{} s):",
            first.model().delay_s(),
            convergence::EXTRA_DELAY_S
        )];
        let mut row_line = |row: &convergence::RateRow| {
            let l = format!(
                "  {:>6} Hz: DM {:.5} / {:.5} s (prediction {:.5} / {:.5}), GM {:.3} / {:.3} dB (prediction {:.3} / {:.3}), {:.1} s",
                row.integration_hz,
                row.dm_s[0],
                row.dm_s[1],
                row.ls_dm_s[0],
                row.ls_dm_s[1],
                row.gm_up_db[0],
                row.gm_up_db[1],
                row.ls_gm_up_db[0],
                row.ls_gm_up_db[1],
                row.elapsed_s
            );
            outln!("               {l}");
            lines.push(l);
        };
        let c = convergence::converge_integration_rate(
            &first,
            r.integration_hz,
            r.autopilot_hz,
            &mut row_line,
        )?;
        let verdict = format!(
            "{} {} Hz: the next doubling moved DM by {:.3} ms and GM by {:.4} dB",
            if c.converged {
                "converged at"
            } else {
                "not converged within the doublings; the last rate"
            },
            c.chosen_hz,
            1e3 * c.residual.0,
            c.residual.1
        );
        outln!("                 {verdict}");
        lines.push(verdict);
        integration = Some((c.chosen_hz, lines));
    }
    if let Some(out) = &args.out {
        let text = derived_vehicle_toml_at(
            &spec,
            &d,
            integration.as_ref().map(|(hz, l)| (*hz, l.as_slice())),
        );
        write_atomic(out, text.as_bytes())
            .with_context(|| format!("cannot write the derived vehicle {}", out.display()))?;
        outln!("wrote            {}", out.display());
    }
    Ok(ExitCode::SUCCESS)
}
