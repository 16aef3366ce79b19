//! The design's nouns, below the procedures that make them
//! ([`super::schemes`]) and the loop algebra that reads them
//! ([`super::structure`]): the four schemes of Table 2, the continuous
//! blocks of a scheme's control law (Figures 6 and 8), and a finished
//! design with its JSON view.

use serde::{Deserialize, Serialize};

use crate::lti::TransferFunction;

/// The schemes compared in Table 2. Its id ([`Scheme::id`], `imc-s`) is
/// its spelling in specs, on the command line and in CSV/JSON outputs; its
/// name ([`Scheme::name`], `IMC-s`) is the paper's label, for tables and
/// plots.
#[derive(
    Debug,
    Clone,
    Copy,
    PartialEq,
    Eq,
    Hash,
    PartialOrd,
    Ord,
    Serialize,
    Deserialize,
    clap::ValueEnum,
)]
#[serde(rename_all = "kebab-case")]
pub enum Scheme {
    /// IMC, single pitch-angle loop (sec. 5.2).
    ImcS,
    /// IMC inner rate loop + 2-DoF IMC outer loop (sec. 5.3).
    ImcI,
    /// IMC inner rate loop + 1-DoF loop-shaping outer loop (sec. 5.3.2).
    LsI,
    /// Parallel feedback control design of ref. \[22\] (sec. 4.3).
    Pfcd,
}

// `ALL` is the column order of Table 2.
crate::names::named_enum! {
    Scheme: "scheme" {
        ImcS => "imc-s",
        ImcI => "imc-i",
        LsI => "ls-i",
        Pfcd => "pfcd",
    }
}

impl Scheme {
    /// The paper's label, used in Table 2, design reports and plot titles
    /// (`IMC-s`); the id ([`Scheme::id`]) is its spelling everywhere else.
    pub fn name(self) -> &'static str {
        match self {
            Scheme::ImcS => "IMC-s",
            Scheme::ImcI => "IMC-i",
            Scheme::LsI => "LS-i",
            Scheme::Pfcd => "PFCD",
        }
    }

    /// Whether the scheme closes an inner pitch-rate loop.
    pub fn has_inner_loop(self) -> bool {
        !matches!(self, Scheme::ImcS)
    }
}

/// A named continuous block, serialisable (ascending coefficients).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BlockSpec {
    /// Block name as in the paper (e.g. `"K_f"`).
    pub name: &'static str,
    /// Numerator, descending powers of `s` (the vehicle file's order).
    pub num_descending: Vec<f64>,
    /// Denominator, descending powers of `s`.
    pub den_descending: Vec<f64>,
    /// Dead time, s (0 for every controller block).
    pub delay_s: f64,
    /// The time-constant form, 4 significant digits.
    pub time_constant_form: String,
}

impl BlockSpec {
    /// From a transfer function.
    pub fn new(name: &'static str, tf: &TransferFunction) -> Self {
        let t = tf.normalized_time_constant();
        BlockSpec {
            name,
            num_descending: t.num().coeffs().iter().rev().copied().collect(),
            den_descending: t.den().coeffs().iter().rev().copied().collect(),
            delay_s: t.delay_s(),
            time_constant_form: t.time_constant_form(),
        }
    }
}

/// The continuous blocks of the Figure 6 / Figure 8 structure (see
/// [`super::structure`] for the signal flow). A missing pre-filter is 1, a
/// missing feedforward or compensator is 0.
#[derive(Debug, Clone, PartialEq)]
pub struct SchemeBlocks {
    /// `K^Theta_pf,r`: outer reference pre-filter.
    pub outer_prefilter: Option<TransferFunction>,
    /// `K_Theta` (IMC-i, LS-i), `C_PI1` (IMC-s) or `K_fc` (PFCD): outer feedback.
    pub outer_feedback: TransferFunction,
    /// `K^Theta_ff,r`: outer reference feedforward (IMC-s: `K_ff,r` of eq. (19)).
    pub outer_feedforward: Option<TransferFunction>,
    /// `K_pf,r`: inner (rate) reference pre-filter.
    pub inner_prefilter: Option<TransferFunction>,
    /// `K_f` (IMC) or `K_fcq` (PFCD): inner feedback on the rate error.
    pub inner_feedback: Option<TransferFunction>,
    /// `K_ff,r` (IMC) or `K_ffq` (PFCD): inner reference feedforward.
    pub inner_feedforward: Option<TransferFunction>,
    /// PFCD parallel compensator `C_qpf`, added to the measured rate.
    pub parallel_compensator: Option<TransferFunction>,
    /// IMC form of the inner loop: `Q = G-^{-1} F` (eq. (12)).
    pub inner_q: Option<TransferFunction>,
    /// IMC form of the inner loop: the internal model `G~` (Q_ds2).
    pub inner_model: Option<TransferFunction>,
}

impl SchemeBlocks {
    /// The blocks as named [`BlockSpec`]s (absent blocks skipped).
    pub fn specs(&self) -> Vec<BlockSpec> {
        let mut v = Vec::new();
        let mut push = |n: &'static str, b: &Option<TransferFunction>| {
            if let Some(t) = b {
                v.push(BlockSpec::new(n, t));
            }
        };
        push("K_pf_theta", &self.outer_prefilter);
        push("K_theta", &Some(self.outer_feedback.clone()));
        push("K_ff_theta", &self.outer_feedforward);
        push("K_pf_r", &self.inner_prefilter);
        push("K_f", &self.inner_feedback);
        push("K_ff_r", &self.inner_feedforward);
        push("C_qpf", &self.parallel_compensator);
        push("Q", &self.inner_q);
        push("G_model", &self.inner_model);
        v
    }
}

/// One scheme's design: its blocks, design parameters and notes.
#[derive(Debug, Clone, PartialEq)]
pub struct SchemeDesign {
    /// Which scheme.
    pub scheme: Scheme,
    /// Its continuous blocks.
    pub blocks: SchemeBlocks,
    /// Named design parameters (SI units in the names).
    pub parameters: Vec<(&'static str, f64)>,
    /// Extra blocks computed on the way (e.g. the full `K'_Theta` before
    /// reduction), for the report only.
    pub extra: Vec<(&'static str, TransferFunction)>,
    /// What was assumed or chosen, in words.
    pub notes: Vec<&'static str>,
}

/// JSON view of a [`SchemeDesign`].
#[derive(Debug, Clone, Serialize)]
pub struct SchemeDesignJson {
    /// Scheme name.
    pub scheme: &'static str,
    /// Whether there is an inner rate loop.
    pub inner_loop: bool,
    /// The blocks of the control law.
    pub blocks: Vec<BlockSpec>,
    /// Blocks computed on the way (not in the law).
    pub extra: Vec<BlockSpec>,
    /// Design parameters.
    pub parameters: std::collections::BTreeMap<&'static str, f64>,
    /// Notes.
    pub notes: Vec<&'static str>,
}

impl SchemeDesign {
    /// The JSON view (for `results/design.json` and the autopilot).
    pub fn to_json(&self) -> SchemeDesignJson {
        SchemeDesignJson {
            scheme: self.scheme.name(),
            inner_loop: self.scheme.has_inner_loop(),
            blocks: self.blocks.specs(),
            extra: self
                .extra
                .iter()
                .map(|(n, t)| BlockSpec::new(n, t))
                .collect(),
            parameters: self.parameters.iter().copied().collect(),
            notes: self.notes.clone(),
        }
    }

    /// A design parameter by name (reporting only, never in a hot path).
    pub fn parameter(&self, name: &str) -> Option<f64> {
        self.parameters
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, v)| *v)
    }
}
