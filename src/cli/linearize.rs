//! `imcpitch linearize`: trims, linearises with JSBSim's FGLinearization
//! (full longitudinal model, phugoid included) and prints the
//! elevon-command-to-q transfer function in the paper's time-constant form
//! beside `Q_d`. For a vehicle with `[aircraft]` (an existing JSBSim
//! aircraft) it linearises that aircraft at the vehicle's altitude (its
//! FCS's measured surface lag in series) and prints the vehicle's model
//! beside it with the mismatch over the fit band of
//! [`imcpitch::vehicle::derive`].

use std::process::ExitCode;

use imcpitch::aircraft::refine::{band_errors, BAND_POINTS};
use imcpitch::aircraft::{linearize_pitch, load_from, trim, PlantHypothesis};
use imcpitch::vehicle::derive::{fit_band_rad_s, BandMismatch};

use super::vehicle::AirframeArgs;

/// Arguments of `imcpitch linearize`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// True airspeed, m/s (default: the vehicle's identification speed, 18
    /// for the paper's; envelope 12-25 for the paper's).
    #[arg(long)]
    pub speed: Option<f64>,
    /// Plant: a JSBSim one (default: `aircraft` for a vehicle with an
    /// `[aircraft]` table, else `identified`).
    #[arg(long, value_enum)]
    pub plant: Option<imcpitch::flight::PlantKind>,
    /// JSBSim integration rate, Hz.
    #[arg(long, default_value_t = imcpitch::aircraft::DEFAULT_RATE_HZ)]
    pub rate_hz: f64,
    #[command(flatten)]
    pub airframe: AirframeArgs,
    /// Also write the linearisation as JSON: A, B, C, D with the names and
    /// SI units of the states, inputs and outputs, the trim point, the
    /// pitch transfer function in the vehicle file's form (schema
    /// `docs/schemas/linearization.schema.json`).
    #[arg(long, value_name = "FILE.json")]
    pub out: Option<std::path::PathBuf>,
}

/// Writes `linearize --out`.
fn write_export(
    path: &std::path::Path,
    file: &super::export::LinearizationFile,
) -> anyhow::Result<()> {
    imcpitch::report::write_json_atomic(path, file)?;
    outln!("wrote {}", path.display());
    Ok(())
}

/// Runs `imcpitch linearize`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let vehicle = args.airframe.vehicle.load()?;
    let plant = super::trim::jsbsim_plant(&vehicle, args.plant, &args.airframe)?;
    let h = plant.hypothesis().unwrap_or(PlantHypothesis::Identified);
    if let (imcpitch::flight::PlantKind::Aircraft, Some(a)) = (plant, vehicle.aircraft()) {
        let existing = a.existing()?;
        let f = vehicle.flight();
        let speed_m_s = args.speed.unwrap_or(f.speed_m_s);
        let op = existing.operating_point(speed_m_s, f.altitude_m, f.envelope_m_s)?;
        let t = &op.trim;
        outln!(
            "aircraft {} at {:.2} m/s, {:.1} m (trim: {}, alpha {:.3} deg, {} {:+.4}, throttle {:.4}; the autopilot drives {})",
            op.model,
            t.speed_m_s,
            op.altitude_m,
            t.method,
            t.alpha_rad.to_degrees(),
            imcpitch::fdm::props::PITCH_TRIM_CMD_NORM,
            t.elevon_norm,
            t.throttle_norm,
            op.pitch_command
        );
        let m = &op.pitch;
        // The vehicle's model is of the flown command, `sign * u`.
        let sign = a.command_sign;
        let flown = m.full.scale(sign);
        outln!();
        outln!(
            "JSBSim full longitudinal q/{} (times the command sign {sign:+}):",
            op.pitch_command
        );
        outln!("  {}", flown.time_constant_form());
        outln!("vehicle {}'s model:", vehicle.name());
        let qd = vehicle.model().transfer_function();
        outln!("  {}", qd.time_constant_form());
        outln!(
            "short period  w = {:.4} rad/s, zeta = {:.4}; phugoid w = {:.4} rad/s, zeta = {:.4}",
            m.omega_sp_rad_s,
            m.zeta_sp,
            m.omega_ph_rad_s,
            m.zeta_ph
        );
        // The loop sees the aircraft behind the autopilot's hold: half its
        // period of delay, which the model's delay holds too.
        let hold_s = 0.5
            / imcpitch::flight::SetupOptions::for_vehicle(&vehicle)
                .autopilot
                .rate_hz;
        let band = fit_band_rad_s(m.omega_sp_rad_s, m.omega_ph_rad_s)?;
        // (The errors are of the first argument's delay against the
        // second's rational part: the hold is taken off the model's delay.)
        let beyond_hold = qd.with_delay((qd.delay_s() - hold_s).max(0.0))?;
        let b = BandMismatch::of(&beyond_hold, &flown, band)?;
        outln!(
            "model vs JSBSim behind the autopilot hold (T/2 = {hold_s:.4} s) over {:.3}..{:.3} rad/s: \
             worst {:.3} dB (at {:.3} rad/s), {:.3} deg (at {:.3} rad/s)",
            band.0, band.1, b.worst_db, b.worst_db_at_rad_s, b.worst_deg, b.worst_deg_at_rad_s
        );
        if let Some(path) = &args.out {
            // The state space at the same trim (a fresh executive: the
            // operating point's was flown off trim by its surface probe).
            let mut fdm = existing.load(imcpitch::aircraft::DEFAULT_RATE_HZ)?;
            let t2 = existing.trim(&mut fdm, speed_m_s, f.altitude_m, f.envelope_m_s)?;
            let lin = fdm.linearize()?;
            write_export(
                path,
                &super::export::LinearizationFile {
                    header: super::export::Header {
                        kind: "imcpitch-linearization",
                        program: imcpitch::program_version(),
                        vehicle: vehicle.name().to_string(),
                        plant: plant.id().to_string(),
                        model: op.model.clone(),
                        altitude_m: op.altitude_m,
                    },
                    trim: super::export::TrimJson::of(&t2, &op.pitch_command),
                    state_space: super::export::LinearisationExport::of(&lin),
                    pitch_transfer_function: super::export::TfJson::of(
                        format!(
                            "q / {} (times the command sign {sign:+}), rad/s per unit command",
                            op.pitch_command
                        ),
                        &flown,
                    ),
                    short_period: super::export::TfJson::of(
                        format!("short-period part of q / {}", op.pitch_command),
                        &m.short_period.scale(sign),
                    ),
                    modes: super::export::Modes::of(m),
                },
            )?;
        }
        return Ok(ExitCode::SUCCESS);
    }
    let (vehicle, source) = args.airframe.load(h)?;
    let speed_m_s = args.speed.unwrap_or(vehicle.flight().speed_m_s);
    let mut fdm = load_from(&source.root(), h, args.rate_hz)?;
    let t = trim(&mut fdm, speed_m_s, 0.0)?;
    let m = linearize_pitch(&mut fdm)?;
    let qd = vehicle.model().transfer_function().clone();
    let lag = source.lag(h)?;
    outln!(
        "plant {h} at {:.2} m/s (trim: {}, alpha {:.3} deg, elevon {:+.4}, throttle {:.4})",
        t.speed_m_s,
        t.method,
        t.alpha_rad.to_degrees(),
        t.elevon_norm,
        t.throttle_norm
    );
    outln!();
    outln!("JSBSim full longitudinal q/elevator-cmd-norm:");
    outln!("  {}", m.full.time_constant_form());
    outln!("short-period part:");
    outln!("  {}", m.short_period.time_constant_form());
    if let Some(l) = &lag {
        outln!("command-path lag of this hypothesis:");
        outln!("  {}", l.time_constant_form());
        outln!("short-period part x lag:");
        outln!("  {}", m.short_period.series(l).time_constant_form());
    }
    if vehicle.is_paper() {
        outln!("Q_d (eq. (1)):");
    } else {
        outln!("vehicle {}'s model:", vehicle.name());
    }
    outln!("  {}", qd.time_constant_form());
    outln!();
    outln!(
        "short period  w = {:.4} rad/s, zeta = {:.4}   (Q_d: {:.4}, {:.4})",
        m.omega_sp_rad_s,
        m.zeta_sp,
        qd.den().coeff(0).sqrt(),
        qd.den().coeff(1) / (2.0 * qd.den().coeff(0).sqrt())
    );
    outln!(
        "zero          {:+.4} rad/s   gain {:.4}",
        m.zero_rad_s,
        m.gain
    );
    outln!(
        "phugoid       w = {:.4} rad/s, zeta = {:.4}",
        m.omega_ph_rad_s,
        m.zeta_ph
    );
    if let Some(path) = &args.out {
        let mut fdm = load_from(&source.root(), h, args.rate_hz)?;
        let t2 = trim(&mut fdm, speed_m_s, 0.0)?;
        let lin = fdm.linearize()?;
        let command = imcpitch::fdm::props::ELEVATOR_CMD_NORM;
        let flown = match &lag {
            Some(l) => m.full.series(l),
            None => m.full.clone(),
        };
        write_export(
            path,
            &super::export::LinearizationFile {
                header: super::export::Header {
                    kind: "imcpitch-linearization",
                    program: imcpitch::program_version(),
                    vehicle: vehicle.name().to_string(),
                    plant: plant.id().to_string(),
                    model: h.model_name().to_string(),
                    altitude_m: vehicle.flight().altitude_m,
                },
                trim: super::export::TrimJson::of(&t2, command),
                state_space: super::export::LinearisationExport::of(&lin),
                pitch_transfer_function: super::export::TfJson::of(
                    format!(
                        "q / {command}, rad/s per unit command{}",
                        if lag.is_some() {
                            ", with the hypothesis's command-path lag"
                        } else {
                            ""
                        }
                    ),
                    &flown,
                ),
                short_period: super::export::TfJson::of(
                    format!("short-period part of q / {command}"),
                    &m.short_period,
                ),
                modes: super::export::Modes::of(&m),
            },
        )?;
    }
    let b = band_errors(&m.full, lag.as_ref(), &qd, BAND_POINTS)?;
    let mag = b.iter().fold(0.0f64, |a, e| a.max(e.mag_err_db.abs()));
    let ph = b.iter().fold(0.0f64, |a, e| a.max(e.phase_err_deg.abs()));
    outln!("vs delay-free Q_d over 2-40 rad/s ({BAND_POINTS} points): max |dB| {mag:.3}, max |deg| {ph:.3}");
    Ok(ExitCode::SUCCESS)
}
