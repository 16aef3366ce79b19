//! The integration tests: one test crate (one binary linking JSBSim once),
//! a module per area of the program, fixtures shared in `util`.
//!
//! Run one area with `cargo test --test integration MODULE::`, for example
//! `cargo test --test integration margins::`.

mod util;

mod aircraft;
mod assembly;
mod autopilot;
mod campaign;
mod campaign_folder;
mod catalogue;
mod clearance;
mod cli_fly;
mod cli_identify;
mod cli_linear;
mod design;
mod dispersion;
mod existing_flight;
mod experiment;
mod fdm;
mod flight;
mod identify;
mod identify_flight;
mod lti;
mod margins;
mod paper;
mod report;
mod sampled;
mod schemas;
mod vehicle;
mod verdict;
