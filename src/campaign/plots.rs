//! Plots of a campaign (drawn by `crate::report`).
