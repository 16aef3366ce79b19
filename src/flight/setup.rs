//! Building a plant by name: the linear model or the JSBSim aircraft under
//! a plant hypothesis, with one configuration.

use crate::aircraft::PlantHypothesis;

use super::{FlightError, JsbsimConfig, JsbsimPlant, LinearPlant, Plant};

/// Which plant a flight uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PlantKind {
    /// `Q_d` of eq. (1) with its exact delay ([`LinearPlant`]).
    Linear,
    /// JSBSim, identified hypothesis (the airframe has the RHP zero).
    Identified,
    /// JSBSim, physical hypothesis (realistic airframe plus all-pass lag).
    Physical,
    /// JSBSim's linearisation of the identified aircraft at trim
    /// ([`LinearPlant::from_jsbsim`]).
    LinearisedIdentified,
    /// JSBSim's linearisation of the physical aircraft, lag included.
    LinearisedPhysical,
}

impl PlantKind {
    /// All plants, linear first.
    pub const ALL: [PlantKind; 5] = [
        PlantKind::Linear,
        PlantKind::Identified,
        PlantKind::Physical,
        PlantKind::LinearisedIdentified,
        PlantKind::LinearisedPhysical,
    ];

    /// The command-line name.
    pub fn name(self) -> &'static str {
        match self {
            PlantKind::Linear => "linear",
            PlantKind::Identified => "identified",
            PlantKind::Physical => "physical",
            PlantKind::LinearisedIdentified => "linearised-identified",
            PlantKind::LinearisedPhysical => "linearised-physical",
        }
    }

    /// The JSBSim hypothesis, `None` for the linear plant.
    pub fn hypothesis(self) -> Option<PlantHypothesis> {
        match self {
            PlantKind::Linear => None,
            PlantKind::Identified => Some(PlantHypothesis::Identified),
            PlantKind::Physical | PlantKind::LinearisedPhysical => Some(PlantHypothesis::Physical),
            PlantKind::LinearisedIdentified => Some(PlantHypothesis::Identified),
        }
    }

    /// Whether the plant is the nonlinear JSBSim aircraft.
    pub fn is_jsbsim(self) -> bool {
        matches!(self, PlantKind::Identified | PlantKind::Physical)
    }
}

impl std::fmt::Display for PlantKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for PlantKind {
    type Err = FlightError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        PlantKind::ALL
            .into_iter()
            .find(|k| k.name().eq_ignore_ascii_case(s.trim()))
            .ok_or_else(|| {
                FlightError::Invalid(format!(
                    "unknown plant {s:?} (expected linear, identified, physical, linearised-identified or linearised-physical)"
                ))
            })
    }
}

/// Builds the plant `kind`: the linear plant uses `cfg.delay_s` and
/// `cfg.rate_hz` (same step as a JSBSim flight) and ignores the rest; a
/// JSBSim plant, and a linearised one, use all of `cfg` with the hypothesis
/// replaced by `kind`'s (the linearised plants ignore the throttle law: the
/// linearisation holds the throttle).
///
/// # Errors
/// As [`LinearPlant::new`] and [`JsbsimPlant::new`].
pub fn build_plant(
    kind: PlantKind,
    cfg: &JsbsimConfig,
) -> Result<Box<dyn Plant + Send>, FlightError> {
    if let (false, Some(hypothesis)) = (kind.is_jsbsim(), kind.hypothesis()) {
        return Ok(Box::new(LinearPlant::from_jsbsim(&JsbsimConfig {
            hypothesis,
            ..cfg.clone()
        })?));
    }
    match kind.hypothesis() {
        None => {
            if !(cfg.rate_hz.is_finite() && cfg.rate_hz > 0.0) {
                return Err(FlightError::Invalid(format!(
                    "plant rate_hz must be positive, got {}",
                    cfg.rate_hz
                )));
            }
            let qd = crate::design::models::identified_qd()?;
            Ok(Box::new(LinearPlant::new(
                &qd,
                cfg.delay_s,
                1.0 / cfg.rate_hz,
            )?))
        }
        Some(hypothesis) => Ok(Box::new(JsbsimPlant::new(&JsbsimConfig {
            hypothesis,
            ..cfg.clone()
        })?)),
    }
}
