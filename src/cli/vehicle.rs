//! `--vehicle FILE` and `--aircraft DIR`, shared by every command that
//! designs or flies: the vehicle read (the embedded paper vehicle without
//! the flag) and, for the JSBSim plants, its aircraft folder (the given
//! one, or the vehicle's matched aircraft, built into the cache on first
//! use with a line on stderr).

use std::path::PathBuf;

use anyhow::Context;
use imcpitch::aircraft::store;
use imcpitch::vehicle::{aircraft_is_ready_in, matched_aircraft_in, AircraftDir, Vehicle};

/// `--vehicle FILE`.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct VehicleArgs {
    /// Vehicle file (TOML: the identified pitch-rate model, where it was
    /// identified, optional airframe and tuning). Default: the embedded
    /// paper vehicle (vehicles/zolotas2023.toml).
    #[arg(long, value_name = "FILE")]
    pub vehicle: Option<PathBuf>,
}

impl VehicleArgs {
    /// The vehicle.
    pub fn load(&self) -> anyhow::Result<Vehicle> {
        Ok(match &self.vehicle {
            Some(f) => Vehicle::from_file(f)?,
            None => Vehicle::paper()?,
        })
    }
}

/// `--aircraft DIR`.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct AircraftArgs {
    /// The vehicle's JSBSim aircraft: a folder holding `aircraft/<model>/`
    /// (as `match-aircraft --vehicle FILE --out DIR` writes). Default: the
    /// paper's aircraft for the paper's vehicle, else the vehicle's matched
    /// aircraft in the cache (IMCPITCH_CACHE_DIR), built there on first use.
    #[arg(long, value_name = "DIR")]
    pub aircraft: Option<PathBuf>,
}

impl AircraftArgs {
    /// The vehicle's aircraft folder (see [`aircraft_dir`]).
    pub fn resolve(&self, vehicle: &Vehicle) -> anyhow::Result<AircraftDir> {
        aircraft_dir(vehicle, self.aircraft.as_deref())
    }
}

/// The aircraft folder of `vehicle`: `given`, else its matched aircraft
/// (the paper's, or the cache's, built on first use: that takes a minute or
/// two, and is said on stderr first).
pub fn aircraft_dir(
    vehicle: &Vehicle,
    given: Option<&std::path::Path>,
) -> anyhow::Result<AircraftDir> {
    if let Some(root) = given {
        return Ok(AircraftDir::given(vehicle, root)?);
    }
    // The paper's vehicle needs no cache; another's needs a per-user one.
    let cache = store::cache_dir();
    let cache_path = cache.as_deref().unwrap_or(std::path::Path::new(""));
    if !aircraft_is_ready_in(vehicle, cache_path)? {
        let cache = cache.as_ref().map_err(|e| anyhow::anyhow!("{e}"))?;
        errln!(
            "vehicle {}: no matched aircraft in the cache yet; building it in {} (a minute or two; \
             `imcpitch match-aircraft --vehicle FILE --out DIR` builds it with its report, \
             --aircraft DIR / aircraft = \"DIR\" uses it)",
            vehicle.name(),
            cache.display()
        );
    }
    matched_aircraft_in(vehicle, cache_path)
        .with_context(|| format!("the matched aircraft of vehicle {}", vehicle.name()))
}

/// `--vehicle FILE` and `--aircraft DIR` of the commands that load the
/// JSBSim aircraft itself (`trim`, `linearize`).
#[derive(clap::Args, Debug, Clone, Default)]
pub struct AirframeArgs {
    #[command(flatten)]
    pub vehicle: VehicleArgs,
    #[command(flatten)]
    pub aircraft: AircraftArgs,
}

impl AirframeArgs {
    /// The vehicle and its aircraft under `hypothesis` (the folder found or
    /// built as [`aircraft_dir`] says).
    pub fn load(
        &self,
        hypothesis: imcpitch::aircraft::PlantHypothesis,
    ) -> anyhow::Result<(Vehicle, imcpitch::flight::AircraftSource)> {
        let vehicle = self.vehicle.load()?;
        let dir = self.aircraft.resolve(&vehicle)?;
        let source = imcpitch::flight::aircraft_source(&vehicle, Some(&dir), hypothesis)?;
        Ok((vehicle, source))
    }
}
