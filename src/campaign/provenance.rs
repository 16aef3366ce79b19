//! What, besides the spec, determines a campaign's rows: the program, the
//! JSBSim it links and the aircraft files it flies. Recorded in
//! `manifest.json`; `--resume` and `merge` refuse to mix rows of different
//! provenance (shards flown with edited aircraft files, a folder resumed by
//! another build).

use serde::{Deserialize, Serialize};

/// The provenance of a campaign's rows (see the module docs).
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct Provenance {
    /// The program's version: package version, git revision and source
    /// hash ([`crate::program_version`]).
    pub program_version: String,
    /// The JSBSim version linked in, where the evaluator flies JSBSim.
    pub jsbsim_version: Option<String>,
    /// SHA-256 (hex) of the aircraft files flown
    /// ([`crate::aircraft::files_sha256`]), where the evaluator flies them.
    pub aircraft_sha256: Option<String>,
    /// SHA-256 (hex) of the vehicle's content
    /// ([`crate::vehicle::Vehicle::content_sha256`]: model, flight
    /// condition, airframe and tuning); `None` for the paper's vehicle (the
    /// one embedded in the program, so the program version covers it).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub vehicle_sha256: Option<String>,
}

impl Provenance {
    /// This program, no JSBSim and no aircraft files (an evaluator that
    /// flies neither, such as an analytic test loop).
    pub fn program_only() -> Self {
        Self {
            program_version: crate::program_version().to_string(),
            jsbsim_version: None,
            aircraft_sha256: None,
            vehicle_sha256: None,
        }
    }

    /// The first difference from `other`, as `field: ours vs theirs`, or
    /// `None` when equal.
    pub fn difference(&self, other: &Provenance) -> Option<String> {
        let show = |v: &Option<String>| v.clone().unwrap_or_else(|| "none".to_string());
        let show_version = |v: &str| {
            if v.is_empty() {
                "none recorded (an older imcpitch)".to_string()
            } else {
                v.to_string()
            }
        };
        if self.program_version != other.program_version {
            return Some(format!(
                "program version {} vs {}",
                show_version(&self.program_version),
                show_version(&other.program_version)
            ));
        }
        if self.jsbsim_version != other.jsbsim_version {
            return Some(format!(
                "JSBSim version {} vs {}",
                show(&self.jsbsim_version),
                show(&other.jsbsim_version)
            ));
        }
        if self.vehicle_sha256 != other.vehicle_sha256 {
            return Some(format!(
                "vehicle SHA-256 {} vs {}",
                self.vehicle_sha256
                    .as_deref()
                    .unwrap_or("none (the paper's vehicle)"),
                other
                    .vehicle_sha256
                    .as_deref()
                    .unwrap_or("none (the paper's vehicle)")
            ));
        }
        if self.aircraft_sha256 != other.aircraft_sha256 {
            return Some(format!(
                "aircraft files SHA-256 {} vs {}",
                show(&self.aircraft_sha256),
                show(&other.aircraft_sha256)
            ));
        }
        None
    }

    /// The bytes folded into a manifest's fingerprint.
    pub(crate) fn fingerprint_bytes(&self) -> Vec<u8> {
        let mut text = format!(
            "program {}\njsbsim {:?}\naircraft {:?}\n",
            self.program_version, self.jsbsim_version, self.aircraft_sha256
        );
        // The paper's vehicle adds nothing: its folders keep the
        // fingerprints they had before vehicles were inputs.
        if let Some(v) = &self.vehicle_sha256 {
            text.push_str(&format!("vehicle {v}\n"));
        }
        text.into_bytes()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn difference_names_the_field() {
        let a = Provenance {
            aircraft_sha256: Some("aa".into()),
            ..Provenance::program_only()
        };
        let b = Provenance {
            aircraft_sha256: Some("bb".into()),
            ..a.clone()
        };
        assert_eq!(a.difference(&a.clone()), None);
        let d = a.difference(&b).unwrap();
        assert!(d.contains("aircraft files SHA-256 aa vs bb"), "{d}");
        let v = Provenance {
            vehicle_sha256: Some("cc".into()),
            ..a.clone()
        };
        let d = a.difference(&v).unwrap();
        assert!(
            d.contains("vehicle SHA-256 none (the paper's vehicle) vs cc"),
            "{d}"
        );
        assert_ne!(a.fingerprint_bytes(), v.fingerprint_bytes());
        let old = Provenance::default();
        let d = a.difference(&old).unwrap();
        assert!(d.contains("an older imcpitch"), "{d}");
    }
}
