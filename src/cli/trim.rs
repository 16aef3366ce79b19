//! `imcpitch trim`: trims the vehicle's JSBSim aircraft (the matched
//! flying wing, or the existing aircraft of its `[aircraft]` table at its
//! altitude) at a speed and prints the trim point (JSBSim's trim where it
//! converges, else the Newton trim).

use std::process::ExitCode;

use imcpitch::aircraft::{load_from, trim_with, PlantHypothesis, TrimOptions, TrimPoint};
use imcpitch::flight::PlantKind;

use super::vehicle::AirframeArgs;

/// Arguments of `imcpitch trim`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// True airspeed, m/s (default: the vehicle's identification speed, 18
    /// for the paper's; envelope 12-25 for the paper's).
    #[arg(long)]
    pub speed: Option<f64>,
    /// Plant: a JSBSim one (default: `aircraft` for a vehicle with an
    /// `[aircraft]` table, else `identified`).
    #[arg(long, value_enum)]
    pub plant: Option<PlantKind>,
    /// Flight-path angle, deg (negative: descent).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub gamma_deg: f64,
    /// JSBSim integration rate, Hz.
    #[arg(long, default_value_t = imcpitch::aircraft::DEFAULT_RATE_HZ)]
    pub rate_hz: f64,
    /// Skip JSBSim's own trim and use the Newton trim directly.
    #[arg(long)]
    pub newton_only: bool,
    #[command(flatten)]
    pub airframe: AirframeArgs,
    /// Also write the trim point as JSON (schema
    /// `docs/schemas/trim.schema.json`).
    #[arg(long, value_name = "FILE.json")]
    pub out: Option<std::path::PathBuf>,
}

/// Runs `imcpitch trim`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let opts = TrimOptions {
        try_jsbsim: !args.newton_only,
        ..TrimOptions::default()
    };
    let gamma_rad = args.gamma_deg.to_radians();
    let vehicle = args.airframe.vehicle.load()?;
    let plant = jsbsim_plant(&vehicle, args.plant, &args.airframe)?;
    let (t, command, header) = if let (PlantKind::Aircraft, Some(a)) = (plant, vehicle.aircraft()) {
        let existing = a.existing()?;
        let f = vehicle.flight();
        let speed_m_s = args.speed.unwrap_or(f.speed_m_s);
        let mut fdm = existing.load(args.rate_hz)?;
        // As the flights trim it (`ExistingAircraft::trim`): level flight
        // asked for, the flight path at full throttle where no throttle
        // holds it.
        let opts = TrimOptions {
            envelope_m_s: f.envelope_m_s,
            lateral: true,
            full_throttle_path: gamma_rad == 0.0,
            ..opts
        };
        outln!(
            "aircraft         {} at {:.1} m",
            existing.model(),
            f.altitude_m
        );
        let t = existing.trim_with(&mut fdm, speed_m_s, f.altitude_m, gamma_rad, &opts)?;
        let header = super::export::Header {
            kind: "imcpitch-trim",
            program: imcpitch::program_version(),
            vehicle: vehicle.name().to_string(),
            plant: plant.id().to_string(),
            model: existing.model().to_string(),
            altitude_m: f.altitude_m,
        };
        (t, Some(existing.pitch_command), header)
    } else {
        let h = plant.hypothesis().unwrap_or(PlantHypothesis::Identified);
        let (vehicle, source) = args.airframe.load(h)?;
        let speed_m_s = args.speed.unwrap_or(vehicle.flight().speed_m_s);
        let mut fdm = load_from(&source.root(), h, args.rate_hz)?;
        outln!("plant            {h} ({})", h.model_name());
        let t = trim_with(&mut fdm, speed_m_s, gamma_rad, &opts)?;
        let header = super::export::Header {
            kind: "imcpitch-trim",
            program: imcpitch::program_version(),
            vehicle: vehicle.name().to_string(),
            plant: plant.id().to_string(),
            model: h.model_name().to_string(),
            altitude_m: vehicle.flight().altitude_m,
        };
        (t, None, header)
    };
    let command_name = command
        .clone()
        .unwrap_or_else(|| imcpitch::fdm::props::ELEVATOR_CMD_NORM.to_string());
    print_trim(&t, command);
    if let Some(path) = &args.out {
        imcpitch::report::write_json_atomic(
            path,
            &super::export::TrimFile {
                header,
                trim: super::export::TrimJson::of(&t, &command_name),
            },
        )?;
        outln!("wrote {}", path.display());
    }
    Ok(ExitCode::SUCCESS)
}

/// The JSBSim plant `trim` and `linearize` load: `given`, else the
/// vehicle's default (`aircraft` for a vehicle with an `[aircraft]` table,
/// else `identified`), the same vocabulary and defaults as `fly`.
///
/// # Errors
/// A plant that is not a nonlinear JSBSim aircraft (linear, linearised-*),
/// `aircraft` for a vehicle without `[aircraft]`, `--aircraft DIR` with the
/// plant `aircraft` (it is the matched wing's folder).
pub(super) fn jsbsim_plant(
    vehicle: &imcpitch::vehicle::Vehicle,
    given: Option<PlantKind>,
    airframe: &super::vehicle::AirframeArgs,
) -> anyhow::Result<PlantKind> {
    let plant = given.unwrap_or(if vehicle.aircraft().is_some() {
        PlantKind::Aircraft
    } else {
        PlantKind::Identified
    });
    anyhow::ensure!(
        plant.is_jsbsim(),
        "--plant {plant} cannot apply: trim and linearize load a JSBSim aircraft (identified, physical, or aircraft for a vehicle with [aircraft])"
    );
    if let Some(why) = plant.refuses(vehicle) {
        anyhow::bail!("--plant {plant} cannot apply: {why}");
    }
    if let (PlantKind::Aircraft, Some(a), Some(_)) =
        (plant, vehicle.aircraft(), &airframe.aircraft.aircraft)
    {
        anyhow::bail!(
            "--aircraft DIR cannot apply to the plant aircraft: vehicle {} names its JSBSim aircraft {} in [aircraft]; --aircraft is a matched wing's folder",
            vehicle.name(),
            a.model_name()
        );
    }
    Ok(plant)
}

/// Prints a trim; `command` is the pitch command the autopilot drives
/// about it (an existing aircraft's; the trim itself is always carried by
/// the pitch-trim property).
fn print_trim(t: &TrimPoint, command: Option<String>) {
    outln!(
        "speed            {:.3} m/s, gamma {:.3} deg",
        t.speed_m_s,
        t.gamma_rad.to_degrees()
    );
    outln!(
        "method           {} ({})",
        t.method,
        imcpitch::report::count(t.iterations, "Newton iteration")
    );
    outln!("alpha            {:.4} deg", t.alpha_rad.to_degrees());
    outln!("theta            {:.4} deg", t.theta_rad.to_degrees());
    let about = command
        .map(|c| format!("; the autopilot's {c} adds to it"))
        .unwrap_or_default();
    outln!(
        "pitch trim       {:+.5} ({}{about})",
        t.elevon_norm,
        imcpitch::fdm::props::PITCH_TRIM_CMD_NORM
    );
    outln!(
        "throttle         {:.5}{}",
        t.throttle_norm,
        t.flight_path()
            .map(|p| format!(" ({p})"))
            .unwrap_or_default()
    );
    if !t.lateral.is_zero() {
        let l = &t.lateral;
        outln!(
            "lateral          aileron {:+.5}, rudder {:+.5} (fcs/aileron-cmd-norm, fcs/rudder-cmd-norm), bank {:+.4} deg",
            l.aileron_norm,
            l.rudder_norm,
            l.phi_rad.to_degrees()
        );
    }
    let r = t.residuals;
    outln!(
        "residuals        u' {:.2e} m/s^2, w' {:.2e} m/s^2, q' {:.2e} rad/s^2 (v' {:.1e}, p' {:.1e}, r' {:.1e})",
        r.udot_m_s2, r.wdot_m_s2, r.qdot_rad_s2, r.vdot_m_s2, r.pdot_rad_s2, r.rdot_rad_s2
    );
}
