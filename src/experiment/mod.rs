//! The experiments of the paper as library pipelines that return what
//! they computed (the command line only prints and writes it):
//!
//! - [`compare`]: the schemes on the linear model, on JSBSim's
//!   linearisation and on the JSBSim aircraft;
//! - [`table1`]: Table 1 and Figs 3-4 of a vehicle's model versions;
//! - [`table2`]: Table 2 and its figures' curves for a vehicle's schemes;
//! - [`catalogue`]: a catalogue aircraft at its cruise, derived and flown
//!   for its margins (the coverage table);
//! - [`family`]: a member of the seeded model family matched and flown;
//! - [`identification`]: the identification round trip (fly an
//!   excitation, identify the log, judge against the linearisation);
//! - [`paper`]: the values the paper prints (Tables 1 and 2), in one
//!   place; they are set beside the computed ones for the paper's vehicle
//!   only, and never used as inputs.
//!
//! ## References
//! - \[Paper\] A. Zolotas, *Machines* 11(4), 498, 2023, Tables 1 and 2.

pub mod catalogue;
pub mod compare;
pub mod family;
pub mod identification;
pub mod paper;
pub mod table1;
pub mod table2;
