//! What each plant can apply: the plant-support table.
//!
//! [`PLANT_SUPPORT`] lists, once, every dispersion axis that not every
//! campaign plant applies: the plants that cannot, with why, and the
//! values the JSBSim plants accept where they have a range of their own.
//! [`CampaignSpec::check_plant_support`] reads it before any set-up work
//! (a bad axis would otherwise fail every run); which vehicle a plant can
//! fly is the flight layer's one rule, [`PlantKind::refuses`].

use super::CampaignSpec;
use crate::aircraft::dispersion::{CG_PCT_MAC_RANGE, IYY_PCT_RANGE, MASS_PCT_RANGE};
use crate::campaign::CampaignError;
use crate::flight::PlantKind;

/// A dispersion axis that some plant cannot apply.
#[derive(Debug, Clone, Copy)]
pub struct AxisSupport {
    /// The axis (its `[dispersions]` field).
    pub axis: &'static str,
    /// The values the JSBSim plants accept (`None`: the axis's own bounds).
    pub range: Option<(f64, f64)>,
    /// The plants that cannot apply a non-zero value, and why.
    pub refused_by: &'static [(PlantKind, &'static str)],
}

/// Why the linear plant applies no mass property.
const LINEAR_HAS_NO_MASS: &str =
    "the linear plant (Q_d) has no mass properties (use a JSBSim plant)";
/// Why the existing aircraft applies no mass property.
const EXISTING_KEEPS_ITS_MASS: &str = "the existing aircraft (plant aircraft) is flown from its \
     own files, whose mass is spread over point masses and tanks; mass, Iyy and CG dispersions \
     are written into the matched wing's files only (plants identified, physical)";
/// Why the linear plant applies no wind and no effectiveness scale.
const LINEAR_HAS_NO_WIND: &str = "the linear plant has no wind input and no elevon-effectiveness \
     scale (use a JSBSim plant)";

/// The mass properties: the matched wing's alone.
const MASS_ONLY_ON_THE_MATCHED_WING: &[(PlantKind, &str)] = &[
    (PlantKind::Linear, LINEAR_HAS_NO_MASS),
    (PlantKind::Aircraft, EXISTING_KEEPS_ITS_MASS),
];

/// Wind and surface effectiveness: every JSBSim plant's.
const JSBSIM_ONLY: &[(PlantKind, &str)] = &[(PlantKind::Linear, LINEAR_HAS_NO_WIND)];

/// The plant-support table (see the module docs).
pub const PLANT_SUPPORT: [AxisSupport; 7] = [
    AxisSupport {
        axis: "mass_pct",
        range: Some(MASS_PCT_RANGE),
        refused_by: MASS_ONLY_ON_THE_MATCHED_WING,
    },
    AxisSupport {
        axis: "iyy_pct",
        range: Some(IYY_PCT_RANGE),
        refused_by: MASS_ONLY_ON_THE_MATCHED_WING,
    },
    AxisSupport {
        axis: "cg_pct",
        range: Some(CG_PCT_MAC_RANGE),
        refused_by: MASS_ONLY_ON_THE_MATCHED_WING,
    },
    AxisSupport {
        axis: "elevon_effectiveness_pct",
        range: None,
        refused_by: JSBSIM_ONLY,
    },
    AxisSupport {
        axis: "turbulence_severity",
        range: None,
        refused_by: JSBSIM_ONLY,
    },
    AxisSupport {
        axis: "turbulence_w20_m_s",
        range: None,
        refused_by: JSBSIM_ONLY,
    },
    AxisSupport {
        axis: "gust_m_s",
        range: None,
        refused_by: JSBSIM_ONLY,
    },
];

impl CampaignSpec {
    /// Every axis of [`PLANT_SUPPORT`] within its JSBSim range and, where
    /// it is not zero, applied by every plant the spec flies.
    ///
    /// # Errors
    /// [`CampaignError::Unsupported`] naming the axis's field.
    pub fn check_plant_support(&self, file: &str) -> Result<(), CampaignError> {
        let unsupported = |axis: &str, message: String| CampaignError::Unsupported {
            file: file.to_string(),
            field: format!("dispersions.{axis}"),
            evaluator: "flight",
            message,
        };
        let axes = self.dispersions.axes();
        for row in &PLANT_SUPPORT {
            let Some((_, axis)) = axes.iter().find(|(name, _)| *name == row.axis) else {
                continue;
            };
            let (a, b) = (axis.min_value(), axis.max_value());
            if let Some((lo, hi)) = row.range {
                if !(a.is_finite() && b.is_finite() && a >= lo && b <= hi) {
                    return Err(unsupported(
                        row.axis,
                        format!(
                            "values from {a} to {b} % leave the JSBSim plant's range [{lo}, {hi}] %"
                        ),
                    ));
                }
            }
            let nonzero = (a, b) != (0.0, 0.0) || axis.is_swept();
            if let Some((_, why)) = row
                .refused_by
                .iter()
                .find(|(p, _)| nonzero && self.plants.contains(p))
            {
                return Err(unsupported(row.axis, why.to_string()));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::super::Axis;
    use super::*;

    /// Every axis of the table is a dispersion axis, listed once, and every
    /// refusing plant is a campaign plant.
    #[test]
    fn the_table_names_real_axes_and_campaign_plants() {
        let names: Vec<&str> = crate::campaign::run::RunRecord::PARAMS
            .iter()
            .map(|(n, _)| *n)
            .collect();
        for (i, row) in PLANT_SUPPORT.iter().enumerate() {
            assert!(names.contains(&row.axis), "{}", row.axis);
            assert!(PLANT_SUPPORT[..i].iter().all(|r| r.axis != row.axis));
            for (p, _) in row.refused_by {
                assert!(super::super::CAMPAIGN_PLANTS.contains(p), "{p}");
            }
        }
    }

    /// Each refusal of the table is raised for its plant and its axis, and
    /// only for a non-zero value.
    #[test]
    fn each_refusal_names_its_axis_and_only_a_nonzero_value_is_refused() {
        let base = CampaignSpec::from_toml(crate::campaign::DEFAULT_SPEC, "d.toml").unwrap();
        for row in &PLANT_SUPPORT {
            for (plant, why) in row.refused_by {
                let mut spec = base.clone();
                spec.plants = vec![*plant];
                spec.check_plant_support("d.toml").unwrap();
                let i = spec
                    .dispersions
                    .axes()
                    .iter()
                    .position(|(n, _)| *n == row.axis)
                    .unwrap();
                *spec.dispersions.axes_mut()[i] = Axis::Values(vec![0.0, 1.0]);
                let e = spec.check_plant_support("d.toml").unwrap_err().to_string();
                assert!(
                    e.contains(&format!("dispersions.{}", row.axis)) && e.contains(why),
                    "{e}"
                );
            }
        }
    }
}
