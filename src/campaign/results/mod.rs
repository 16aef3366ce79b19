//! What a campaign's runs come to, below the executor's folder and above
//! the runs: [`stats`] (order statistics of a column), [`summary`]
//! (`summary.json`, `summary.md`, the plots, `report.html`), [`verdict`]
//! (pass/fail per run and requirement, `verdict.json`, `junit.xml`),
//! [`rarity`] (exact bounds on a failure probability), [`plots`] (heat
//! maps, histograms, margin scatter) and [`loop_charts`] (the critical
//! run's Nichols chart and Bode diagram).

pub mod loop_charts;
pub mod plots;
pub mod rarity;
pub mod stats;
pub mod summary;
pub mod verdict;
