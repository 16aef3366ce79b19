//! One member of the seeded model family ([`crate::aircraft::family`])
//! through the whole path a new user's model takes: matched to a flying
//! wing (the sizing's airframe and command-path element, the refinement on
//! JSBSim's linearisation, the acceptance), then one nominal IMC-i margins
//! run on the matched aircraft (identified hypothesis) through the
//! campaign evaluator: the model's own linear margins (`lq_*`), the
//! sampled-data prediction on the aircraft's linearisation with its command
//! path (`ls_*`), and the margins measured in the nonlinear loop (`nl_*`).

use serde::Serialize;

use crate::aircraft::family::FamilyModel;
use crate::aircraft::matched::{match_aircraft, write_aircraft};
use crate::aircraft::PlantHypothesis;
use crate::campaign::{expand, CampaignSpec, FlightEvaluator, RunEvaluator};
use crate::flight::PlantKind;
use crate::vehicle::{AircraftDir, Vehicle};

/// What one member gave.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FamilyRow {
    /// The member.
    pub model: FamilyModel,
    /// `None`: matched; else why not (the step that failed and its error).
    pub failure: Option<String>,
    /// The hypotheses matched.
    pub hypotheses: Vec<String>,
    /// Whether the vehicle's default airframe was replaced by the search.
    pub searched: bool,
    /// The identified airframe's command-path element (time-constant form).
    pub element: Option<String>,
    /// Worst band errors of the identified airframe with its command path
    /// against the model, dB and deg.
    pub match_error: (f64, f64),
    /// Wall time of the match, s.
    pub match_s: f64,
    /// The model's own delay margin (continuous, exact delay), s.
    pub lq_dm_s: f64,
    /// The sampled-data prediction on the aircraft's linearisation, s.
    pub ls_dm_s: f64,
    /// Measured in the nonlinear loop, s.
    pub nl_dm_s: f64,
    /// The same three for the upper gain margin, dB.
    pub gm_up_db: [f64; 3],
    /// The run's margins status.
    pub margins_status: String,
    /// Wall time of the margins run, s.
    pub margins_s: f64,
}

/// Runs one member (see the module docs), its aircraft written under
/// `work` (a folder of the caller's).
pub fn run_member(m: &FamilyModel, work: &std::path::Path) -> FamilyRow {
    let mut row = FamilyRow {
        model: *m,
        failure: None,
        hypotheses: Vec::new(),
        searched: false,
        element: None,
        match_error: (f64::NAN, f64::NAN),
        match_s: f64::NAN,
        lq_dm_s: f64::NAN,
        ls_dm_s: f64::NAN,
        nl_dm_s: f64::NAN,
        gm_up_db: [f64::NAN; 3],
        margins_status: String::new(),
        margins_s: f64::NAN,
    };
    if let Err(e) = run_into(m, work, &mut row) {
        row.failure = Some(e);
    }
    row
}

fn run_into(m: &FamilyModel, work: &std::path::Path, row: &mut FamilyRow) -> Result<(), String> {
    let text = m.vehicle_toml();
    let v = Vehicle::from_toml(&text, &format!("family member {}", m.index))
        .map_err(|e| format!("vehicle: {e}"))?;
    let spec = v
        .match_spec(crate::aircraft::matched::DEFAULT_ITERATIONS)
        .map_err(|e| format!("match spec: {e}"))?;
    let t0 = std::time::Instant::now();
    let report = match_aircraft(&spec).map_err(|e| format!("match: {e}"))?;
    row.match_s = t0.elapsed().as_secs_f64();
    row.hypotheses = report
        .hypotheses()
        .iter()
        .map(|h| h.id().to_owned())
        .collect();
    let id = report
        .airframes
        .iter()
        .find(|a| a.hypothesis == PlantHypothesis::Identified)
        .ok_or("match: no identified airframe")?;
    row.searched = id.sizing.searched;
    row.element = id.sizing.element_text.clone();
    row.match_error = (
        id.refinement.evaluation.max_mag_err_db(),
        id.refinement.evaluation.max_phase_err_deg(),
    );
    let root = work.join(format!("family-{}", m.index));
    write_aircraft(&report, &root.join("aircraft")).map_err(|e| format!("write: {e}"))?;
    let dir = AircraftDir::given(&v, &root).map_err(|e| format!("aircraft folder: {e}"))?;
    let t1 = std::time::Instant::now();
    let cspec = margins_spec(m, PlantKind::Identified)?;
    let eval = FlightEvaluator::with_vehicle(&cspec, v, Some(dir)).map_err(|e| format!("{e}"))?;
    let p = expand(&cspec)
        .into_iter()
        .next()
        .ok_or("margins run: empty plan")?;
    let o = eval.evaluate(&p).map_err(|e| format!("margins run: {e}"))?;
    row.margins_s = t1.elapsed().as_secs_f64();
    if let Some(f) = &o.failure {
        return Err(format!("margins run: the flight failed: {f}"));
    }
    row.lq_dm_s = o.lq.dm_s;
    row.ls_dm_s = o.ls.dm_s;
    row.nl_dm_s = o.nl.dm_s;
    row.gm_up_db = [o.lq.gm_up_db, o.ls.gm_up_db, o.nl.gm_up_db];
    row.margins_status = o.margins_status.as_str().to_owned();
    Ok(())
}

/// The one-run campaign that measures member `m`'s nominal IMC-i margins
/// on `plant` (its matched aircraft, or its own linear model) at its speed
/// and delay: the `small` scenario at trim throttle, 200 Hz and 1 kHz,
/// margins without the disk.
fn margins_spec(m: &FamilyModel, plant: PlantKind) -> Result<CampaignSpec, String> {
    let text = format!(
        "name = \"family-{}-{}\"\nseed = 1\nsampling = \"grid\"\nschemes = [\"imc-i\"]\n\
         plants = [\"{}\"]\n[flight]\nscenario = \"small\"\nduration_s = 10.0\n\
         autopilot_rate_hz = 200.0\njsbsim_rate_hz = 1000.0\nthrottle = \"hold-trim\"\n\
         [dispersions]\nspeed_m_s = {:?}\ndelay_s = {:?}\n[margins]\nenabled = true\ndisk = false\n",
        m.index,
        plant.id(),
        plant.id(),
        m.speed_m_s,
        m.delay_s
    );
    CampaignSpec::from_toml(&text, "<family>").map_err(|e| format!("{e}"))
}

/// What [`check_member`] holds a member to, and what it measured.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MemberCheck {
    /// The member's match and margins run ([`run_member`]).
    pub row: FamilyRow,
    /// On the member's own linear model (its `Q_d` with the exact delay):
    /// the measured delay margin minus the exact sampled-data one, s.
    pub linear_dm_err_s: f64,
    /// The same for the upper gain margin, dB.
    pub linear_gm_err_db: f64,
    /// What failed (empty: the member passed).
    pub failures: Vec<String>,
}

/// The band error a match may have (the matcher's acceptance), dB and deg.
pub const BAND_ERROR_MAX: (f64, f64) = (1.0, 5.0);

/// The resolution the measured margins are held to against the exact
/// sampled-data boundary on a linear plant (the paper's grid in
/// tests/margins.rs): delay margin, s, and upper gain margin, dB.
pub const REFEREE_RESOLUTION: (f64, f64) = (1e-3, 0.02);

/// Runs member `m` ([`run_member`]) and holds it to the family's checks:
/// served; the identified aircraft with its command path within
/// [`BAND_ERROR_MAX`] of the model over its band in JSBSim's
/// linearisation; its nominal IMC-i margins measured in the nonlinear loop;
/// and, on the member's own linear model, the measured margins within
/// [`REFEREE_RESOLUTION`] of the exact sampled-data boundary.
pub fn check_member(m: &FamilyModel, work: &std::path::Path) -> MemberCheck {
    let row = run_member(m, work);
    let mut c = MemberCheck {
        row,
        linear_dm_err_s: f64::NAN,
        linear_gm_err_db: f64::NAN,
        failures: Vec::new(),
    };
    match linear_referee(m) {
        Ok((dm, gm)) => (c.linear_dm_err_s, c.linear_gm_err_db) = (dm, gm),
        Err(e) => c.failures.push(format!("linear-model margins run: {e}")),
    }
    let r = &c.row;
    if let Some(f) = &r.failure {
        c.failures.push(f.clone());
    } else {
        if !(r.match_error.0 <= BAND_ERROR_MAX.0 && r.match_error.1 <= BAND_ERROR_MAX.1) {
            c.failures.push(format!(
                "band error {:.2} dB / {:.2} deg",
                r.match_error.0, r.match_error.1
            ));
        }
        if r.margins_status != "measured" || !r.nl_dm_s.is_finite() {
            c.failures.push(format!(
                "margins {} (delay margin {})",
                r.margins_status, r.nl_dm_s
            ));
        }
    }
    if !(c.linear_dm_err_s.abs() <= REFEREE_RESOLUTION.0
        && c.linear_gm_err_db.abs() <= REFEREE_RESOLUTION.1)
    {
        c.failures.push(format!(
            "on the linear model the measured margins miss the exact boundary by {:+.2e} s, {:+.2e} dB",
            c.linear_dm_err_s, c.linear_gm_err_db
        ));
    }
    c
}

/// The measured minus the exact sampled-data delay and upper gain margins
/// of IMC-i on the member's own linear model, at its speed and delay.
fn linear_referee(m: &FamilyModel) -> Result<(f64, f64), String> {
    let v = Vehicle::from_toml(&m.vehicle_toml(), &format!("family member {}", m.index))
        .map_err(|e| format!("vehicle: {e}"))?;
    let spec = margins_spec(m, PlantKind::Linear)?;
    let eval = FlightEvaluator::with_vehicle(&spec, v, None).map_err(|e| format!("{e}"))?;
    let p = expand(&spec).into_iter().next().ok_or("empty plan")?;
    let o = eval.evaluate(&p).map_err(|e| format!("{e}"))?;
    if let Some(f) = &o.failure {
        return Err(format!("the flight failed: {f}"));
    }
    Ok((o.nl.dm_s - o.ls.dm_s, o.nl.gm_up_db - o.ls.gm_up_db))
}
