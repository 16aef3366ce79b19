//! Subset simulation: the probability that a run fails (its cost falls
//! below a threshold) when the dispersions are drawn uniformly from the
//! box, down to probabilities a plain Monte Carlo campaign cannot afford
//! (1e-5 in a few thousand runs).
//!
//! # Method (Au & Beck 2001)
//! The box's uniform distribution is written in standard-normal
//! coordinates `z` (`u = Phi(z)` per axis). The failure event
//! `F = {cost < t}` is reached through nested events `F_i = {cost <= b_i}`
//! with `b_1 > b_2 > ... > t`, each conditional probability near
//! `p0 = 0.1`:
//!
//! ```text
//! P(F) = P(F_1) prod_i P(F_{i+1} | F_i)
//! ```
//!
//! - Level 0: `N` independent samples (one batch). `b_1` is the `p0`
//!   quantile of their costs; the `N p0` samples below it seed the chains.
//! - Level i: each of the `N p0` chains takes `1/p0 - 1` steps of the
//!   component-wise (modified) Metropolis algorithm, whose stationary law
//!   is the normal distribution conditioned on `F_i`: per coordinate a
//!   candidate `z_j + N(0, 1)` accepted with probability
//!   `min(1, phi(cand)/phi(z_j))`; the candidate point is flown and kept
//!   if its cost is `<= b_i`, else the chain repeats its state. Each step
//!   is one batch of `N p0` runs. The `N` states give `b_{i+1}` and the
//!   next seeds.
//! - It stops at the first level where at least `N p0` samples fail:
//!   `P(F) = p0^m N_F / N`.
//!
//! # Confidence
//! The coefficient of variation follows Au & Beck (2001, eqs. 27-29):
//!
//! ```text
//! delta^2 = sum_i (1 - P_i) / (N P_i) (1 + gamma_i)
//! gamma_i = 2 sum_{k=1}^{Ns-1} (1 - k Nc / N) rho_i(k)
//! ```
//!
//! with `rho_i(k)` the correlation, `k` steps apart along the chains of
//! level `i`, of the indicator of the next event (`gamma_0 = 0`: level 0
//! is independent; levels taken independent, as the authors' own estimate
//! does): `cov` in the report. The estimate is a product of positive
//! level estimates, skewed at small `P`, and the levels are correlated
//! (each seeds the next): its 95 % interval is log-normal,
//! `P exp(+-1.96 s)`, `s^2 = ln(1 + delta_u^2)`, with Au & Beck's bound for
//! fully correlated levels `delta_u = sum_i delta_i` (over 20 seeds of a
//! 1e-5 slab the independent-level interval covered the exact value 13
//! times, this one at least 17: `interval_covers_a_1e_5_slab`).
//!
//! A budget that ends before the failure level is reached gives no
//! estimate: the result says so and gives `P(F) <= prod P_i` so far
//! (`converged = false`).

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;
use serde::Serialize;

use super::Proposer;
use crate::campaign::files::Num;

/// The conditional probability of each level.
pub const P0: f64 = 0.1;
/// Steps of each chain per level (`1 / P0`, its seed included).
const CHAIN_LENGTH: usize = 10;
/// Most levels (`P0^20`: far below any probability a flight campaign asks).
pub const MAX_LEVELS: usize = 20;

/// Subset simulation's estimate, in `search.json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SubsetResult {
    /// The estimated probability of failure (NaN when not converged).
    pub probability: Num,
    /// Its approximate 95 % interval.
    pub interval_95: [Num; 2],
    /// Its coefficient of variation (Au & Beck 2001, eqs. 27-29).
    pub cov: Num,
    /// Whether the failure level was reached within the budget.
    pub converged: bool,
    /// Without convergence: the probability of the last level reached (an
    /// upper bound of the estimate). With it: equal to `probability`.
    pub upper_estimate: Num,
    /// The failure threshold on the objective.
    pub threshold: Num,
    /// The intermediate thresholds on the objective, level by level.
    pub level_thresholds: Vec<Num>,
    /// Samples per level.
    pub samples_per_level: usize,
    /// Runs flown.
    pub runs: usize,
}

enum Phase {
    Level0,
    Chains,
    Done,
}

/// Subset simulation as a [`Proposer`] (see the module docs).
pub struct SubsetSimulation {
    dim: usize,
    rng: ChaCha8Rng,
    n: usize,
    threshold: f64,
    phase: Phase,
    /// The samples of level 0 as asked (normal coordinates).
    level0: Vec<Vec<f64>>,
    /// Each chain's states of this level: (z, cost).
    chains: Vec<Vec<(Vec<f64>, f64)>>,
    /// The candidates of the last ask, per chain (`None`: no coordinate
    /// moved, the chain repeats its state without a flight).
    candidates: Vec<Option<Vec<f64>>>,
    /// The current level's threshold `b_i`.
    b: f64,
    /// `(P_i, gamma_i)` of the levels closed so far.
    levels: Vec<(f64, f64)>,
    thresholds: Vec<f64>,
    runs: usize,
    result: Option<SubsetResult>,
    /// `1` for a `min` goal, `-1` for `max` (costs back to objective units).
    sign: f64,
}

/// The standard normal distribution function.
fn phi_cdf(z: f64) -> f64 {
    0.5 * statrs::function::erf::erfc(-z / std::f64::consts::SQRT_2)
}

impl SubsetSimulation {
    /// A simulation of dimension `dim`, `n` samples per level (a multiple
    /// of 10), failure where the cost is below `threshold`; `sign` turns a
    /// cost back into the objective's value in the report.
    pub fn new(dim: usize, seed: u64, n: usize, threshold: f64) -> Self {
        Self {
            dim,
            rng: ChaCha8Rng::seed_from_u64(seed),
            n,
            threshold,
            phase: Phase::Level0,
            level0: Vec::new(),
            chains: Vec::new(),
            candidates: Vec::new(),
            b: f64::INFINITY,
            levels: Vec::new(),
            thresholds: Vec::new(),
            runs: 0,
            result: None,
            sign: 1.0,
        }
    }

    /// Reports thresholds in the units of an objective whose cost is
    /// `sign * value`.
    pub fn with_sign(mut self, sign: f64) -> Self {
        self.sign = sign;
        self
    }

    fn to_cube(z: &[f64]) -> Vec<f64> {
        z.iter().map(|&x| phi_cdf(x)).collect()
    }

    /// Closes a level whose `n` samples (normal coordinates, costs) are
    /// `samples`, the chains `chains` (empty for level 0).
    fn close_level(&mut self, samples: Vec<(Vec<f64>, f64)>, chains: &[Vec<(Vec<f64>, f64)>]) {
        let nc = self.n / CHAIN_LENGTH;
        let n_fail = samples.iter().filter(|(_, c)| *c < self.threshold).count();
        if n_fail >= nc || self.levels.len() + 1 >= MAX_LEVELS {
            let p = n_fail as f64 / self.n as f64;
            let gamma = gamma(chains, |c| c < self.threshold, self.n);
            self.levels.push((p, gamma));
            self.finish(true);
            return;
        }
        let mut sorted = samples;
        sorted.sort_by(|a, b| a.1.total_cmp(&b.1));
        let b = 0.5 * (sorted[nc - 1].1 + sorted[nc].1);
        let b = if b.is_nan() { sorted[nc - 1].1 } else { b };
        let gamma = gamma(chains, |c| c <= b, self.n);
        self.levels.push((P0, gamma));
        self.thresholds.push(b);
        self.b = b;
        self.chains = sorted.into_iter().take(nc).map(|s| vec![s]).collect();
        self.phase = Phase::Chains;
    }

    fn finish(&mut self, converged: bool) {
        let prob: f64 = self.levels.iter().map(|(p, _)| p).product();
        let delta2: f64 = self
            .levels
            .iter()
            .map(|&(p, g)| {
                if p > 0.0 {
                    (1.0 - p) / (self.n as f64 * p) * (1.0 + g)
                } else {
                    f64::INFINITY
                }
            })
            .sum();
        let delta = delta2.sqrt();
        // The interval: log-normal, with the coefficient of variation of
        // fully correlated levels (the sum of the levels' own, Au & Beck's
        // upper bound), since the independent-level figure understates the
        // spread at small P.
        let delta_upper: f64 = self
            .levels
            .iter()
            .map(|&(p, g)| {
                if p > 0.0 {
                    ((1.0 - p) / (self.n as f64 * p) * (1.0 + g)).sqrt()
                } else {
                    f64::INFINITY
                }
            })
            .sum();
        let sigma_ln = delta_upper.mul_add(delta_upper, 1.0).ln().sqrt();
        let (p, lo, hi) = if converged {
            (
                prob,
                prob / (1.96 * sigma_ln).exp(),
                prob * (1.96 * sigma_ln).exp(),
            )
        } else {
            (f64::NAN, f64::NAN, f64::NAN)
        };
        self.result = Some(SubsetResult {
            probability: Num(p),
            interval_95: [Num(lo), Num(hi)],
            cov: Num(if converged { delta } else { f64::NAN }),
            converged,
            upper_estimate: Num(prob),
            threshold: Num(self.sign * self.threshold),
            level_thresholds: self.thresholds.iter().map(|b| Num(self.sign * b)).collect(),
            samples_per_level: self.n,
            runs: self.runs,
        });
        self.phase = Phase::Done;
    }

    /// A modified-Metropolis candidate from `z` (`None`: no coordinate moved).
    fn candidate(&mut self, z: &[f64]) -> Option<Vec<f64>> {
        let mut moved = false;
        let cand: Vec<f64> = z
            .iter()
            .map(|&x| {
                let step: f64 = self.rng.sample(StandardNormal);
                let xi = x + step;
                let ratio = (-0.5 * (xi * xi - x * x)).exp();
                if self.rng.gen::<f64>() < ratio.min(1.0) {
                    moved = true;
                    xi
                } else {
                    x
                }
            })
            .collect();
        moved.then_some(cand)
    }
}

/// Au & Beck's (2001) correlation factor `gamma` of a level's chains for
/// the indicator `inside` (0 for level 0, which has no chains).
fn gamma(chains: &[Vec<(Vec<f64>, f64)>], inside: impl Fn(f64) -> bool, n: usize) -> f64 {
    if chains.is_empty() {
        return 0.0;
    }
    let ind: Vec<Vec<f64>> = chains
        .iter()
        .map(|c| {
            c.iter()
                .map(|(_, v)| f64::from(u8::from(inside(*v))))
                .collect()
        })
        .collect();
    let nc = chains.len();
    let ns = chains.iter().map(Vec::len).min().unwrap_or(0);
    let p = ind.iter().flatten().sum::<f64>() / (nc * ns) as f64;
    let r0 = p * (1.0 - p);
    if r0 <= 0.0 {
        return 0.0;
    }
    let mut g = 0.0;
    for k in 1..ns {
        let mut s = 0.0;
        for c in &ind {
            for l in 0..ns - k {
                s += c[l] * c[l + k];
            }
        }
        let r = s / (n - k * nc) as f64 - p * p;
        g += (1.0 - (k * nc) as f64 / n as f64) * r / r0;
    }
    2.0 * g
}

impl Proposer for SubsetSimulation {
    fn ask(&mut self, remaining: usize) -> Vec<Vec<f64>> {
        match self.phase {
            Phase::Done => Vec::new(),
            Phase::Level0 => {
                if remaining < self.n {
                    self.finish(false);
                    return Vec::new();
                }
                self.level0 = (0..self.n)
                    .map(|_| {
                        (0..self.dim)
                            .map(|_| self.rng.sample(StandardNormal))
                            .collect()
                    })
                    .collect();
                self.level0.iter().map(|z| Self::to_cube(z)).collect()
            }
            Phase::Chains => {
                let states: Vec<Vec<f64>> = self
                    .chains
                    .iter()
                    .map(|c| c.last().map(|s| s.0.clone()).unwrap_or_default())
                    .collect();
                self.candidates = states.iter().map(|z| self.candidate(z)).collect();
                let batch: Vec<Vec<f64>> = self
                    .candidates
                    .iter()
                    .flatten()
                    .map(|z| Self::to_cube(z))
                    .collect();
                if batch.len() > remaining {
                    self.finish(false);
                    return Vec::new();
                }
                if batch.is_empty() {
                    // Every chain stayed: record the repeat and ask again.
                    self.tell(&[]);
                    return self.ask(remaining);
                }
                batch
            }
        }
    }

    fn tell(&mut self, costs: &[f64]) {
        self.runs += costs.len();
        match self.phase {
            Phase::Done => {}
            Phase::Level0 => {
                let samples: Vec<(Vec<f64>, f64)> = std::mem::take(&mut self.level0)
                    .into_iter()
                    .zip(costs.iter().copied())
                    .collect();
                self.close_level(samples, &[]);
            }
            Phase::Chains => {
                let mut costs = costs.iter();
                let b = self.b;
                for (chain, cand) in self.chains.iter_mut().zip(&self.candidates) {
                    let last = chain.last().cloned().unwrap_or_default();
                    let next = match cand {
                        Some(z) => {
                            let c = costs.next().copied().unwrap_or(f64::INFINITY);
                            if c <= b {
                                (z.clone(), c)
                            } else {
                                last
                            }
                        }
                        None => last,
                    };
                    chain.push(next);
                }
                if self.chains.first().is_some_and(|c| c.len() >= CHAIN_LENGTH) {
                    let chains = std::mem::take(&mut self.chains);
                    let samples: Vec<(Vec<f64>, f64)> = chains.iter().flatten().cloned().collect();
                    self.close_level(samples, &chains);
                }
            }
        }
    }

    fn result(&self) -> Option<SubsetResult> {
        self.result.clone()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `P(u_0 + u_1 > 2 - s)` on the unit square (a corner triangle of
    /// area `s^2 / 2`), estimated by the simulation against the exact value.
    fn estimate(s: f64, seed: u64) -> SubsetResult {
        let mut sim = SubsetSimulation::new(3, seed, 500, 0.0);
        loop {
            let batch = sim.ask(usize::MAX);
            if batch.is_empty() {
                break;
            }
            let costs: Vec<f64> = batch.iter().map(|u| (2.0 - s) - (u[0] + u[1])).collect();
            sim.tell(&costs);
        }
        sim.result().unwrap()
    }

    #[test]
    fn matches_an_exact_small_probability() {
        for (s, seed) in [(0.1f64, 1u64), (0.01, 2)] {
            let exact = 0.5 * s * s; // 5e-3, 5e-5
            let r = estimate(s, seed);
            assert!(r.converged);
            let p = r.probability.0;
            // Within 3 coefficients of variation (the estimator's own spread).
            assert!(
                (p - exact).abs() <= 3.0 * r.cov.0 * exact,
                "s = {s}: {p} vs {exact} (cov {})",
                r.cov.0
            );
            assert!(r.cov.0 < 0.5, "{}", r.cov.0);
        }
    }

    /// A thin slab `P(u_1 > 1 - 1e-5)`: over seeds, the interval covers
    /// the exact value about 95 % of the time and the estimates centre on it.
    #[test]
    fn interval_covers_a_1e_5_slab() {
        let exact = 1e-5;
        let (mut covered, mut log_sum) = (0, 0.0);
        let seeds = 20;
        for seed in 0..seeds {
            let mut sim = SubsetSimulation::new(2, seed, 500, -exact);
            loop {
                let batch = sim.ask(usize::MAX);
                if batch.is_empty() {
                    break;
                }
                let costs: Vec<f64> = batch.iter().map(|u| (1.0 - u[1]) - 2.0 * exact).collect();
                sim.tell(&costs);
            }
            let r = sim.result().unwrap();
            let (lo, hi) = (r.interval_95[0].0, r.interval_95[1].0);
            covered += usize::from(lo <= exact && exact <= hi);
            log_sum += (r.probability.0 / exact).ln();
        }
        assert!(covered >= 17, "{covered} of {seeds}");
        let mean_log = log_sum / seeds as f64;
        assert!(mean_log.abs() < 0.5, "mean log ratio {mean_log}");
    }

    #[test]
    fn unconverged_budget_says_so() {
        let mut sim = SubsetSimulation::new(2, 3, 100, -1.0);
        let b = sim.ask(1000);
        sim.tell(&vec![1.0; b.len()]);
        // The next level needs 10 chains x 9 steps; a budget of 5 cannot.
        assert!(sim.ask(5).is_empty());
        assert!(!sim.result().unwrap().converged);
    }
}
