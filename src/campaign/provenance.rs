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
    /// The program's version (`imcpitch` package version).
    pub program_version: String,
    /// The JSBSim version linked in, where the evaluator flies JSBSim.
    pub jsbsim_version: Option<String>,
    /// SHA-256 (hex) of the aircraft files flown
    /// ([`crate::aircraft::files_sha256`]), where the evaluator flies them.
    pub aircraft_sha256: Option<String>,
}

impl Provenance {
    /// This program, no JSBSim and no aircraft files (an evaluator that
    /// flies neither, such as an analytic test loop).
    pub fn program_only() -> Self {
        Self {
            program_version: env!("CARGO_PKG_VERSION").to_string(),
            jsbsim_version: None,
            aircraft_sha256: None,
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
        format!(
            "program {}\njsbsim {:?}\naircraft {:?}\n",
            self.program_version, self.jsbsim_version, self.aircraft_sha256
        )
        .into_bytes()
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
        let old = Provenance::default();
        let d = a.difference(&old).unwrap();
        assert!(d.contains("an older imcpitch"), "{d}");
    }
}
