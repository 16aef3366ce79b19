//! `imcpitch linearize`: trims, linearises with JSBSim's FGLinearization
//! (full longitudinal model, phugoid included) and prints the
//! elevon-command-to-q transfer function in the paper's time-constant form
//! beside `Q_d`.

use std::process::ExitCode;

use imcpitch::aircraft::refine::{band_errors, BAND_POINTS};
use imcpitch::aircraft::{linearize_pitch, load_from, trim, PlantHypothesis};

use super::vehicle::AirframeArgs;

/// Arguments of `imcpitch linearize`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// True airspeed, m/s (default: the vehicle's identification speed, 18
    /// for the paper's; envelope 12-25 for the paper's).
    #[arg(long)]
    pub speed: Option<f64>,
    /// Plant hypothesis: identified or physical.
    #[arg(long, default_value = "identified")]
    pub plant: String,
    /// JSBSim integration rate, Hz.
    #[arg(long, default_value_t = imcpitch::aircraft::DEFAULT_RATE_HZ)]
    pub rate_hz: f64,
    #[command(flatten)]
    pub airframe: AirframeArgs,
}

/// Runs `imcpitch linearize`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let h: PlantHypothesis = args.plant.parse()?;
    let (vehicle, source) = args.airframe.load(h)?;
    let speed_m_s = args.speed.unwrap_or(vehicle.flight().speed_m_s);
    let mut fdm = load_from(&source.root(), h, args.rate_hz)?;
    let t = trim(&mut fdm, speed_m_s, 0.0)?;
    let m = linearize_pitch(&mut fdm)?;
    let qd = vehicle.model().transfer_function().clone();
    let lag = source.lag(h)?;
    println!(
        "plant {h} at {:.2} m/s (trim: {:?}, alpha {:.3} deg, elevon {:+.4}, throttle {:.4})",
        t.speed_m_s,
        t.method,
        t.alpha_rad.to_degrees(),
        t.elevon_norm,
        t.throttle_norm
    );
    println!();
    println!("JSBSim full longitudinal q/elevator-cmd-norm:");
    println!("  {}", m.full.time_constant_form());
    println!("short-period part:");
    println!("  {}", m.short_period.time_constant_form());
    if let Some(l) = &lag {
        println!("command-path lag of this hypothesis:");
        println!("  {}", l.time_constant_form());
        println!("short-period part x lag:");
        println!("  {}", m.short_period.series(l).time_constant_form());
    }
    if vehicle.is_paper() {
        println!("Q_d (eq. (1)):");
    } else {
        println!("vehicle {}'s model:", vehicle.name());
    }
    println!("  {}", qd.time_constant_form());
    println!();
    println!(
        "short period  w = {:.4} rad/s, zeta = {:.4}   (Q_d: {:.4}, {:.4})",
        m.omega_sp_rad_s,
        m.zeta_sp,
        qd.den().coeff(0).sqrt(),
        qd.den().coeff(1) / (2.0 * qd.den().coeff(0).sqrt())
    );
    println!(
        "zero          {:+.4} rad/s   gain {:.4}",
        m.zero_rad_s, m.gain
    );
    println!(
        "phugoid       w = {:.4} rad/s, zeta = {:.4}",
        m.omega_ph_rad_s, m.zeta_ph
    );
    let b = band_errors(&m.full, lag.as_ref(), &qd, BAND_POINTS)?;
    let mag = b.iter().fold(0.0f64, |a, e| a.max(e.mag_err_db.abs()));
    let ph = b.iter().fold(0.0f64, |a, e| a.max(e.phase_err_deg.abs()));
    println!("vs delay-free Q_d over 2-40 rad/s ({BAND_POINTS} points): max |dB| {mag:.3}, max |deg| {ph:.3}");
    Ok(ExitCode::SUCCESS)
}
