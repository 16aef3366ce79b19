//! The judgement of a hysteresis in the aircraft's command path (measured
//! by `derive-model`, `aircraft.surface_hysteresis_norm`): a nonlinearity
//! the linear prediction does not hold. What it costs the nominal probe's
//! command (the phase lag of its describing function,
//! [`crate::lti::hysteresis_describing_function`]) decides whether the
//! probes read margins of the loop or a limit cycle through the band.

use crate::campaign::run::record::HYSTERESIS_MAX_LAG_DEG;
use crate::campaign::run::{Margins, MarginsStatus, RunOutcome};

/// Judges the margins `out` measured through a hysteresis of `band_norm`
/// (of the command) when the nominal probe's command oscillated by
/// `command_pp_norm` peak to peak: above [`HYSTERESIS_MAX_LAG_DEG`] of
/// phase lost through the band the loop limit-cycles, the status is
/// [`MarginsStatus::Hysteresis`] and the nonlinear margins are NaN (what
/// the probes read is kept in the note); below it the margins stand. Either
/// way `notes` says what the band costs.
pub(super) fn judge(
    band_norm: f64,
    command_pp_norm: f64,
    out: &mut RunOutcome,
    notes: &mut Vec<String>,
) {
    let (band, pp) = (band_norm, command_pp_norm);
    let lag_deg = crate::lti::hysteresis_describing_function(band, 0.5 * pp)
        .map_or(90.0, |n| -n.arg().to_degrees());
    let what = format!(
        "the aircraft's surface has a hysteresis of {band:.4} of the command (aircraft.surface_hysteresis_norm); the nominal probe's command oscillates by {pp:.4} peak to peak, and loses {lag_deg:.1} deg of phase through the band (describing function)"
    );
    if lag_deg > HYSTERESIS_MAX_LAG_DEG {
        out.margins_status = MarginsStatus::Hysteresis;
        let nl = out.nl;
        out.nl = Margins::NAN;
        notes.push(format!(
            "{what}: more than {HYSTERESIS_MAX_LAG_DEG} deg, a limit cycle through the band, not a linear loop: no nonlinear margins (the probes read DM {:.4} s, PM {:.2} deg)",
            nl.dm_s, nl.pm_deg
        ));
    } else {
        notes.push(format!("{what}: the margins are measured through it"));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A command oscillating over ten bands peak to peak loses 6.9 deg
    /// through the band (the describing function's value, see
    /// [`crate::lti::hysteresis_describing_function`]): more than the
    /// 5 deg limit, a limit cycle, margins withdrawn; over twenty bands it
    /// loses 3.5 deg and the margins stand.
    #[test]
    fn a_command_of_ten_bands_limit_cycles_and_one_of_twenty_is_measured() {
        let band = 0.01;
        for (bands, status) in [
            (10.0, MarginsStatus::Hysteresis),
            (20.0, MarginsStatus::Measured),
        ] {
            let mut out = RunOutcome {
                margins_status: MarginsStatus::Measured,
                ..RunOutcome::default()
            };
            out.nl.dm_s = 0.1;
            let mut notes = Vec::new();
            judge(band, bands * band, &mut out, &mut notes);
            assert_eq!(out.margins_status, status, "{bands} bands: {notes:?}");
            assert_eq!(out.nl.dm_s.is_nan(), status == MarginsStatus::Hysteresis);
            assert_eq!(notes.len(), 1);
        }
    }
}
