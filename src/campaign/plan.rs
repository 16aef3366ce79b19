//! Expansion of a spec into the list of runs: sampling (full grid, random,
//! Latin hypercube) and per-run seeds.
//!
//! The whole plan is computed up front on one thread from the campaign seed,
//! so a run's parameters and seed depend only on the spec and its index,
//! never on scheduling, thread count or sharding.

use super::axes::N_AXES;
use super::run::{run_seed, splitmix64, RunParams};
use super::spec::{CampaignSpec, Sampling};
use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Seed of a sampling stream (`stream` separates the sampler's uses).
fn stream_seed(campaign_seed: u64, stream: u64) -> u64 {
    splitmix64(campaign_seed ^ splitmix64(stream ^ 0xD1B5_4A32_D192_ED03))
}

/// The numeric samples of the dispersions (before crossing with schemes and
/// plants), in the axis order of [`super::spec::Dispersions::axes`].
fn numeric_samples(spec: &CampaignSpec) -> Vec<[f64; N_AXES]> {
    let axes = spec.dispersions.axes();
    match spec.sampling {
        Sampling::Grid => {
            let grids: Vec<Vec<f64>> = axes.iter().map(|(_, a)| a.grid_values()).collect();
            let total: usize = grids.iter().map(Vec::len).product();
            (0..total)
                .map(|mut k| {
                    // Last axis fastest: speed is the slowest-varying index.
                    let mut v = [0.0; N_AXES];
                    for j in (0..N_AXES).rev() {
                        let n = grids[j].len();
                        v[j] = grids[j][k % n];
                        k /= n;
                    }
                    v
                })
                .collect()
        }
        Sampling::Random => {
            let n = spec.runs.unwrap_or(0);
            let mut rng = ChaCha8Rng::seed_from_u64(stream_seed(spec.seed, 1));
            (0..n)
                .map(|_| {
                    let mut v = [0.0; N_AXES];
                    for (j, (_, a)) in axes.iter().enumerate() {
                        v[j] = a.at_unit(rng.gen::<f64>());
                    }
                    v
                })
                .collect()
        }
        Sampling::Lhs => {
            // McKay, Beckman, Conover (1979): each axis is cut into n equal
            // strata; a random permutation assigns one stratum to each sample
            // and the point is uniform inside it.
            let n = spec.runs.unwrap_or(0);
            let mut rng = ChaCha8Rng::seed_from_u64(stream_seed(spec.seed, 2));
            let perms: Vec<Vec<usize>> = (0..N_AXES)
                .map(|_| {
                    let mut p: Vec<usize> = (0..n).collect();
                    p.shuffle(&mut rng);
                    p
                })
                .collect();
            (0..n)
                .map(|i| {
                    let mut v = [0.0; N_AXES];
                    for (j, (_, a)) in axes.iter().enumerate() {
                        let u = (perms[j][i] as f64 + rng.gen::<f64>()) / n as f64;
                        v[j] = a.at_unit(u);
                    }
                    v
                })
                .collect()
        }
    }
}

/// Expands a validated spec into its runs, ordered by index: numeric sample
/// slowest, then scheme, then plant (so a scheme x plant comparison sees the
/// same dispersions).
pub fn expand(spec: &CampaignSpec) -> Vec<RunParams> {
    let samples = numeric_samples(spec);
    let mut runs = Vec::with_capacity(spec.total_runs());
    for v in &samples {
        for &scheme in &spec.schemes {
            for &plant in &spec.plants {
                let index = runs.len() as u64;
                runs.push(RunParams::new(
                    index,
                    run_seed(spec.seed, index),
                    scheme,
                    plant,
                    v,
                ));
            }
        }
    }
    runs
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::Scheme;

    fn spec(sampling: &str, runs: &str, speed: &str) -> CampaignSpec {
        let text = format!(
            r#"
name = "p"
seed = 7
sampling = "{sampling}"
{runs}
schemes = ["imc-i", "imc-s"]
plants = ["linear"]
[flight]
scenario = "small"
duration_s = 4.0
[dispersions]
speed_m_s = {speed}
delay_s = {{ values = [0.05, 0.1] }}
"#
        );
        CampaignSpec::from_toml(&text, "p.toml").unwrap()
    }

    #[test]
    fn grid_is_full_factorial() {
        let s = spec("grid", "", "{ min = 12.0, max = 24.0, points = 4 }");
        let runs = expand(&s);
        assert_eq!(runs.len(), 4 * 2 * 2);
        assert_eq!(runs[0].speed_m_s, 12.0);
        assert_eq!(runs[0].delay_s, 0.05);
        assert_eq!(runs[2].delay_s, 0.1);
        assert_eq!(runs[0].scheme, Scheme::ImcI);
        assert_eq!(runs[1].scheme, Scheme::ImcS);
        assert_eq!(runs.last().unwrap().speed_m_s, 24.0);
        assert!(runs.iter().enumerate().all(|(i, r)| r.index == i as u64));
    }

    #[test]
    fn lhs_fills_every_stratum_once() {
        let n = 20;
        let s = spec("lhs", &format!("runs = {n}"), "{ min = 10.0, max = 30.0 }");
        let runs = expand(&s);
        let mut strata: Vec<usize> = runs
            .iter()
            .step_by(2)
            .map(|r| ((r.speed_m_s - 10.0) / 20.0 * n as f64) as usize)
            .collect();
        strata.sort_unstable();
        assert_eq!(strata, (0..n).collect::<Vec<_>>());
    }

    #[test]
    fn seeds_are_distinct_and_stable() {
        let s = spec("random", "runs = 50", "{ min = 12.0, max = 25.0 }");
        let a = expand(&s);
        let b = expand(&s);
        assert_eq!(a, b);
        let mut seeds: Vec<u64> = a.iter().map(|r| r.seed).collect();
        seeds.sort_unstable();
        seeds.dedup();
        assert_eq!(seeds.len(), a.len());
        assert!(a.iter().all(|r| (12.0..=25.0).contains(&r.speed_m_s)));
    }
}
