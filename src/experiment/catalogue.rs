//! One catalogue aircraft ([`crate::aircraft::cruise`]) through the path an
//! existing aircraft takes: trimmed and linearised at a speed (its cruise or
//! an edge of its envelope) and altitude, its design model derived
//! ([`crate::vehicle::derive::derive`]), then one nominal IMC-i margins run
//! on the nonlinear aircraft (plant `aircraft`) at the rates the derivation
//! states (given in the spec: a spec without them flies the campaign
//! defaults, 200 Hz and 1 kHz, since only [`CampaignSpec::load_vehicle`]
//! takes a vehicle's recorded rates) and the model's own delay (the aircraft's and the autopilot
//! hold's, no delay inserted), the delay probes searched to 1 s of extra
//! delay (an airliner's delay margin lies beyond the default bound): the margins measured in the nonlinear loop (`nl_*`) beside the
//! exact sampled-data prediction on the aircraft's linearisation (`ls_*`).

use serde::Serialize;

use crate::aircraft::cruise::CruisePoint;
use crate::campaign::{expand, CampaignSpec, FlightEvaluator, RunEvaluator};
use crate::vehicle::derive::{derive, derived_vehicle_toml};
use crate::vehicle::{Vehicle, VehicleSpec};

/// What one aircraft at one speed gave.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CoverageRow {
    /// The catalogue model.
    pub model: String,
    /// Its class id.
    pub class: String,
    /// True airspeed flown, m/s.
    pub speed_m_s: f64,
    /// Altitude, m.
    pub altitude_m: f64,
    /// `None`: served (derived and margins measured); else the stage that
    /// failed and its error.
    pub failure: Option<String>,
    /// The trim: method, Newton iterations, largest residual.
    pub trim: String,
    /// The flight-path angle trimmed, rad (a glider's glide, or the flight
    /// path at full throttle where no throttle holds the speed level; 0
    /// when level).
    pub gamma_rad: f64,
    /// The derived model (descending coefficients and delay).
    pub model_text: String,
    /// Its worst band errors against the linearisation, dB and deg.
    pub fit_error: (f64, f64),
    /// The rates the derivation states: JSBSim and autopilot, Hz.
    pub rates_hz: (f64, f64),
    /// Wall time of the derivation, s.
    pub derive_s: f64,
    /// Delay margin: sampled-data prediction, measured in the nonlinear
    /// loop, s.
    pub dm_s: (f64, f64),
    /// Upper gain margin: the same, dB.
    pub gm_up_db: (f64, f64),
    /// The run's margins status.
    pub margins_status: String,
    /// Wall time of the margins run, s.
    pub margins_s: f64,
}

/// Runs `p` at `speed_m_s` (see the module docs).
pub fn run_point(p: &CruisePoint, speed_m_s: f64) -> CoverageRow {
    let mut row = CoverageRow {
        model: p.model.to_owned(),
        class: p.class.id().to_owned(),
        speed_m_s,
        altitude_m: p.altitude_m,
        failure: None,
        trim: String::new(),
        gamma_rad: f64::NAN,
        model_text: String::new(),
        fit_error: (f64::NAN, f64::NAN),
        rates_hz: (f64::NAN, f64::NAN),
        derive_s: f64::NAN,
        dm_s: (f64::NAN, f64::NAN),
        gm_up_db: (f64::NAN, f64::NAN),
        margins_status: String::new(),
        margins_s: f64::NAN,
    };
    if let Err(e) = run_into(p, speed_m_s, &mut row) {
        row.failure = Some(e);
    }
    row
}

fn run_into(p: &CruisePoint, speed_m_s: f64, row: &mut CoverageRow) -> Result<(), String> {
    let origin = format!("catalogue {} at {speed_m_s} m/s", p.model);
    let spec = VehicleSpec::from_toml(&p.vehicle_toml(speed_m_s), &origin, None)
        .map_err(|e| format!("vehicle: {e}"))?;
    let t0 = std::time::Instant::now();
    let d = derive(&spec).map_err(|e| format!("derive: {e}"))?;
    row.derive_s = t0.elapsed().as_secs_f64();
    let t = &d.operating_point.trim;
    row.trim = format!(
        "{}, {} it., {:.1e}{}",
        t.method,
        t.iterations,
        t.max_residual,
        t.flight_path()
            .map(|p| format!("; {p}"))
            .unwrap_or_default()
    );
    row.gamma_rad = t.gamma_rad;
    let m = &d.derived.model;
    row.model_text = format!(
        "{}: num {}, den {}, delay {:.4} s",
        d.derived.structure.name(),
        crate::report::fmt_coeffs(m.num_descending()),
        crate::report::fmt_coeffs(m.den_descending()),
        m.delay_s()
    );
    row.fit_error = (d.derived.fit.band.worst_db, d.derived.fit.band.worst_deg);
    row.rates_hz = (d.derived.rates.integration_hz, d.derived.rates.autopilot_hz);
    let v = Vehicle::from_toml(&derived_vehicle_toml(&spec, &d), &origin)
        .map_err(|e| format!("derived vehicle: {e}"))?;
    let text = format!(
        "name = \"coverage-{}\"\nseed = 1\nsampling = \"grid\"\nschemes = [\"imc-i\"]\n\
         plants = [\"aircraft\"]\n[flight]\nscenario = \"small\"\nduration_s = 10.0\n\
         autopilot_rate_hz = {:?}\njsbsim_rate_hz = {:?}\n\
         throttle = \"hold-trim\"\n[dispersions]\nspeed_m_s = {speed_m_s:?}\n\
         delay_s = {:?}\n[margins]\nenabled = true\ndisk = false\nmax_extra_delay_s = 1.0\n",
        p.model.to_lowercase(),
        row.rates_hz.1,
        row.rates_hz.0,
        v.model().delay_s()
    );
    let cspec = CampaignSpec::from_toml(&text, "<coverage>").map_err(|e| format!("{e}"))?;
    let t1 = std::time::Instant::now();
    let eval = FlightEvaluator::with_vehicle(&cspec, v, None).map_err(|e| format!("{e}"))?;
    let run = expand(&cspec)
        .into_iter()
        .next()
        .ok_or("margins run: empty plan")?;
    let o = eval
        .evaluate(&run)
        .map_err(|e| format!("margins run: {e}"))?;
    row.margins_s = t1.elapsed().as_secs_f64();
    row.margins_status = o.margins_status.as_str().to_owned();
    if let Some(f) = &o.failure {
        return Err(format!("margins run: the flight failed: {f}"));
    }
    row.dm_s = (o.ls.dm_s, o.nl.dm_s);
    row.gm_up_db = (o.ls.gm_up_db, o.nl.gm_up_db);
    Ok(())
}
