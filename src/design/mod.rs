//! The paper's control design, computed from the identified model.
//!
//! - [`models`]: eq. (1) and the modelling-for-control versions (2)-(9),
//!   the pitch-angle models (14), (15), (24).
//! - [`imc`]: factorisation, IMC filter, eq. (13), SIMC PI (16)-(17), 2-DoF.
//! - [`reduce`]: balanced reduction (for `K'_Theta,red`).
//! - [`rules`]: the paper's tuning rules, every [`DesignParameters`] value
//!   computed from the model (the paper's model gets the paper's values).
//! - [`blocks`]: the schemes, their control laws' blocks and a finished
//!   design (the nouns below the procedures and the loop algebra).
//! - [`schemes`]: IMC-s, IMC-i, LS-i, PFCD designed as named continuous blocks.
//! - [`structure`]: Figure 6 / 8 as one sample-by-sample law ([`structure::SchemeLaw`])
//!   and the loop transfers for margins and peaks.
//! - [`tables`]: the metrics of Tables 1 and 2 (the traces are flown by
//!   [`crate::flight::fly_reference`]).
//!
//! ## References
//! - \[Paper\] A. Zolotas, *Machines* 11(4), 498, 2023.
//! - M. Morari and E. Zafiriou, *Robust Process Control*, 1989.
//! - S. Skogestad, *J. Process Control* 13, 291-309, 2003 (SIMC, half rule).
//! - S. Skogestad and I. Postlethwaite, *Multivariable Feedback Control*, 2005.
//! - K. J. Astrom and T. Hagglund, *Advanced PID Control*, ISA, 2006.
//! - A. Pukacz and J. Kabzinski, MMAR 2022 (PFCD, ref. \[22\] of the paper).

pub mod blocks;
mod error;
pub mod imc;
pub mod models;
pub mod reduce;
pub mod rules;
pub mod schemes;
pub mod structure;
pub mod tables;

pub use error::DesignError;
pub use schemes::{design_all, design_scheme, DesignParameters, Scheme, SchemeDesign};
pub use structure::{Block, LawOptions, SchemeLaw};
