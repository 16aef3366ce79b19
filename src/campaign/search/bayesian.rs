//! Bayesian optimisation over the unit cube: a Gaussian-process model of
//! the cost (the `friedrich` crate) and the expected improvement, asked in
//! batches.
//!
//! # Method
//! - **Initial design.** A Latin hypercube of `2 d + 2` points
//!   ([`initial_points`]), one batch: each axis cut into as many strata as
//!   points, one point per stratum, at a uniform position inside it, the
//!   strata of the axes paired by independent permutations.
//! - **The model.** The costs told so far, standardised (mean 0, standard
//!   deviation 1), are the outputs of a Gaussian process with a constant
//!   zero prior and the Matérn 5/2 kernel of amplitude 1 (the standardised
//!   variance) and one length scale for every axis (the axes are already
//!   the box's sides scaled to 1), with a noise of standard deviation
//!   [`NOISE`] (the flights are deterministic: the noise only keeps the
//!   covariance well conditioned, also for a point flown twice). The
//!   length scale maximises the model's marginal likelihood over the
//!   grid [`LENGTH_SCALES`] (type-II maximum likelihood on a grid,
//!   [`log_evidence`]: the crate's own gradient fit also fits the noise,
//!   which may fall until the covariance's Cholesky factorisation fails
//!   inside the crate, and its likelihood leaves out the determinant's
//!   dependence on the length scale). A
//!   missing value (`-inf`: the worst) is given the standardised value of
//!   the least finite cost minus one.
//! - **Acquisition.** The expected improvement over the least cost so far
//!   `f*`, for a prediction of mean `mu` and standard deviation `s`:
//!
//!   ```text
//!   EI = (f* - mu) Phi(z) + s phi(z),   z = (f* - mu) / s
//!   ```
//!
//!   (Jones, Schonlau, Welch 1998), maximised over a candidate set: the
//!   cube's corners (`d <= 10`; worst cases of clearance sit on corners and
//!   faces), `256 d` uniform draws (at least 512), and Gaussian
//!   perturbations of the five least-cost points (scales 0.05 and 0.01,
//!   projected onto the cube, so the faces are reached). Where no
//!   candidate improves in expectation (`EI <= 1e-12`) the candidate of
//!   greatest predicted variance is taken (exploration).
//! - **Batches (kriging believer, Ginsbourger et al. 2010).** After the
//!   initial design each batch holds [`BATCH`] points: the first maximises
//!   the expected improvement; it is then added to the model with its
//!   predicted mean as its value (same length scale) and the next point
//!   maximises the expected improvement of that model, and so on. The
//!   batch size is fixed, not the thread count, so a search is the same
//!   on any number of threads.
//! - **Determinism.** Every draw comes from a ChaCha8 stream of the
//!   search's seed mixed with the number of points told and the point's
//!   place in its batch; the model is a deterministic function of the
//!   points and values told. A resumed search asks the same points again.
//! - **Cost.** The model holds every run: a fit is `O(n^3)` and a batch
//!   `O(n^2)` per candidate, milliseconds at the budgets a Gaussian-process
//!   search is for (tens to a few hundred runs): the budget is capped at
//!   [`MAX_BUDGET_RUNS`].
//!
//! ## References
//! - D. R. Jones, M. Schonlau, W. J. Welch, "Efficient global optimization
//!   of expensive black-box functions", *J. Global Optimization* 13, 1998.
//! - D. Ginsbourger, R. Le Riche, L. Carraro, "Kriging is well-suited to
//!   parallelize optimization", in *Computational Intelligence in
//!   Expensive Optimization Problems*, Springer 2010.
//! - C. E. Rasmussen, C. K. I. Williams, *Gaussian Processes for Machine
//!   Learning*, MIT Press 2006 (the Matérn kernel, eq. 4.17; the marginal
//!   likelihood, eq. 5.8).

use friedrich::gaussian_process::GaussianProcess;
use friedrich::kernel::Matern2;
use friedrich::prior::ConstantPrior;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

use super::cmaes::{clip, VerticesThenCmaEs};
use super::Proposer;
use crate::campaign::run::splitmix64;

/// Points per batch after the initial design.
pub const BATCH: usize = 4;
/// Standard deviation of the model's noise, in standardised cost.
pub const NOISE: f64 = 1e-3;
/// The length scales tried (in units of the box's side): 0.02 to 3,
/// log-spaced.
pub const LENGTH_SCALES: [f64; 12] = [
    0.02, 0.031, 0.049, 0.077, 0.12, 0.19, 0.3, 0.47, 0.74, 1.2, 1.9, 3.0,
];
/// Largest `budget_runs` of a Bayesian search (the model holds every run).
pub const MAX_BUDGET_RUNS: usize = 500;
/// Largest dimension whose corners are candidates.
const MAX_CORNER_DIM: usize = 10;
/// Least-cost points perturbed into candidates.
const LOCAL_CENTRES: usize = 5;
/// Perturbations per centre and scale.
const LOCAL_DRAWS: usize = 40;
/// Scales of the perturbations.
const LOCAL_SCALES: [f64; 2] = [0.05, 0.01];

/// Size of the initial design in dimension `dim`.
pub fn initial_points(dim: usize) -> usize {
    2 * dim + 2
}

/// A Latin hypercube of `n` points in `[0, 1]^dim` (module docs).
pub fn latin_hypercube(n: usize, dim: usize, rng: &mut ChaCha8Rng) -> Vec<Vec<f64>> {
    let mut pts = vec![vec![0.0; dim]; n];
    for j in 0..dim {
        let mut strata: Vec<usize> = (0..n).collect();
        // Fisher-Yates shuffle.
        for i in (1..n).rev() {
            let k = rng.gen_range(0..=i);
            strata.swap(i, k);
        }
        for (p, &s) in pts.iter_mut().zip(&strata) {
            p[j] = (s as f64 + rng.gen::<f64>()) / n as f64;
        }
    }
    pts
}

/// The standard normal density and distribution at `z`.
fn phi_cdf(z: f64) -> (f64, f64) {
    let pdf = (-0.5 * z * z).exp() / (2.0 * std::f64::consts::PI).sqrt();
    let cdf = 0.5 * statrs::function::erf::erfc(-z / std::f64::consts::SQRT_2);
    (pdf, cdf)
}

/// The expected improvement below `best` of a prediction of mean `mu` and
/// variance `var` (module docs; 0 for a zero variance at or above `best`).
pub fn expected_improvement(best: f64, mu: f64, var: f64) -> f64 {
    let s = var.max(0.0).sqrt();
    let d = best - mu;
    if s <= 0.0 {
        return d.max(0.0);
    }
    let z = d / s;
    let (pdf, cdf) = phi_cdf(z);
    (d * cdf + s * pdf).max(0.0)
}

/// The costs standardised for the model (module docs: a missing value
/// becomes the least finite one minus one).
fn standardised(costs: &[f64]) -> Vec<f64> {
    let finite: Vec<f64> = costs.iter().copied().filter(|c| c.is_finite()).collect();
    if finite.is_empty() {
        return vec![0.0; costs.len()];
    }
    let n = finite.len() as f64;
    let mean = finite.iter().sum::<f64>() / n;
    let var = finite.iter().map(|c| (c - mean).powi(2)).sum::<f64>() / n;
    let sd = if var.sqrt() > 1e-12 * (1.0 + mean.abs()) {
        var.sqrt()
    } else {
        1.0
    };
    let z: Vec<f64> = costs.iter().map(|c| (c - mean) / sd).collect();
    let lo = z
        .iter()
        .copied()
        .filter(|v| v.is_finite())
        .fold(f64::INFINITY, f64::min);
    let hi = z
        .iter()
        .copied()
        .filter(|v| v.is_finite())
        .fold(f64::NEG_INFINITY, f64::max);
    z.into_iter()
        .map(|v| {
            if v.is_finite() {
                v
            } else if v > 0.0 {
                hi + 1.0
            } else {
                lo - 1.0
            }
        })
        .collect()
}

type Gp = GaussianProcess<Matern2, ConstantPrior>;

/// The model of `y` at `x` with length scale `ls`.
fn model(x: &[Vec<f64>], y: &[f64], ls: f64) -> Gp {
    GaussianProcess::builder(x.to_vec(), y.to_vec())
        .set_kernel(Matern2::new(ls, 1.0))
        .set_prior(ConstantPrior::new(0.0))
        .set_noise(NOISE)
        .train()
}

/// The Matérn 5/2 kernel of amplitude 1 and length scale `ls` between
/// points at distance `r` (Rasmussen & Williams eq. 4.17; the crate's
/// `Matern2`).
fn matern52(r: f64, ls: f64) -> f64 {
    let a = 5f64.sqrt() * r / ls;
    (1.0 + a + a * a / 3.0) * (-a).exp()
}

/// The log marginal likelihood (the evidence) of standardised values `y`
/// at `x` under the model of length scale `ls` (Rasmussen & Williams
/// eq. 5.8):
///
/// ```text
/// log p(y) = -1/2 y' K^-1 y - 1/2 log det K - n/2 log(2 pi),
/// K = k(x_i, x_j) + NOISE^2 I
/// ```
///
/// computed here from the Cholesky factor `K = L L'` (`log det K =
/// 2 sum log L_ii`): the crate's `likelihood()` takes `sum log K_ii`,
/// the log of the diagonal's product, for the determinant, which does not
/// depend on the length scale, so it cannot choose one. `None` when the
/// factorisation fails (it does not for `NOISE > 0`).
pub fn log_evidence(x: &[Vec<f64>], y: &[f64], ls: f64) -> Option<f64> {
    let n = x.len();
    let k = nalgebra::DMatrix::from_fn(n, n, |i, j| {
        let r = x[i]
            .iter()
            .zip(&x[j])
            .map(|(a, b)| (a - b).powi(2))
            .sum::<f64>()
            .sqrt();
        matern52(r, ls) + if i == j { NOISE * NOISE } else { 0.0 }
    });
    let chol = k.cholesky()?;
    let alpha = chol
        .l()
        .solve_lower_triangular(&nalgebra::DVector::from_column_slice(y))?;
    let log_det = 2.0 * chol.l().diagonal().iter().map(|v| v.ln()).sum::<f64>();
    Some(-0.5 * (alpha.norm_squared() + log_det + n as f64 * (2.0 * std::f64::consts::PI).ln()))
}

/// The length scale of [`LENGTH_SCALES`] of greatest evidence
/// ([`log_evidence`]; the first of a tie).
pub fn length_scale(x: &[Vec<f64>], y: &[f64]) -> f64 {
    let mut best = (f64::NEG_INFINITY, LENGTH_SCALES[0]);
    for ls in LENGTH_SCALES {
        if let Some(l) = log_evidence(x, y, ls) {
            if l > best.0 {
                best = (l, ls);
            }
        }
    }
    best.1
}

/// Gaussian-process search (see the module docs).
pub struct Bayesian {
    dim: usize,
    seed: u64,
    x: Vec<Vec<f64>>,
    costs: Vec<f64>,
    pending: Vec<Vec<f64>>,
}

impl Bayesian {
    /// A search of dimension `dim` (at least 1) seeded with `seed`.
    pub fn new(dim: usize, seed: u64) -> Self {
        Self {
            dim,
            seed,
            x: Vec::new(),
            costs: Vec::new(),
            pending: Vec::new(),
        }
    }

    fn rng(&self, slot: usize) -> ChaCha8Rng {
        ChaCha8Rng::seed_from_u64(splitmix64(
            self.seed ^ splitmix64(((self.x.len() as u64) << 8) | slot as u64),
        ))
    }

    /// The candidates of the acquisition around the model's points `x`
    /// with standardised values `y`.
    fn candidates(&self, x: &[Vec<f64>], y: &[f64], rng: &mut ChaCha8Rng) -> Vec<Vec<f64>> {
        let d = self.dim;
        let mut c = if d <= MAX_CORNER_DIM {
            VerticesThenCmaEs::corners(d)
        } else {
            Vec::new()
        };
        for _ in 0..(256 * d).max(512) {
            c.push((0..d).map(|_| rng.gen::<f64>()).collect());
        }
        let mut order: Vec<usize> = (0..y.len()).collect();
        order.sort_by(|&a, &b| y[a].total_cmp(&y[b]).then(a.cmp(&b)));
        for &i in order.iter().take(LOCAL_CENTRES) {
            for s in LOCAL_SCALES {
                for _ in 0..LOCAL_DRAWS {
                    c.push(
                        x[i].iter()
                            .map(|&v| clip(v + s * rng.sample::<f64, _>(StandardNormal)))
                            .collect(),
                    );
                }
            }
        }
        c
    }

    /// The next batch of `n` points after the initial design.
    fn batch(&self, n: usize) -> Vec<Vec<f64>> {
        let mut x = self.x.clone();
        let mut y = standardised(&self.costs);
        let ls = length_scale(&x, &y);
        let mut out = Vec::with_capacity(n);
        for slot in 0..n {
            let gp = model(&x, &y, ls);
            let best = y.iter().copied().fold(f64::INFINITY, f64::min);
            let cand = self.candidates(&x, &y, &mut self.rng(slot));
            let (mu, var) = gp.predict_mean_variance(&cand);
            let mut pick = (f64::NEG_INFINITY, 0usize);
            let mut widest = (f64::NEG_INFINITY, 0usize);
            for (i, (&m, &v)) in mu.iter().zip(&var).enumerate() {
                let ei = expected_improvement(best, m, v);
                if ei > pick.0 {
                    pick = (ei, i);
                }
                if v > widest.0 {
                    widest = (v, i);
                }
            }
            let i = if pick.0 > 1e-12 { pick.1 } else { widest.1 };
            x.push(cand[i].clone());
            y.push(mu[i]);
            out.push(cand[i].clone());
        }
        out
    }
}

impl Proposer for Bayesian {
    fn ask(&mut self, remaining: usize) -> Vec<Vec<f64>> {
        self.pending = if remaining == 0 {
            Vec::new()
        } else if self.x.is_empty() {
            let n = initial_points(self.dim).min(remaining);
            latin_hypercube(n, self.dim, &mut self.rng(0))
        } else {
            self.batch(BATCH.min(remaining))
        };
        self.pending.clone()
    }

    fn tell(&mut self, costs: &[f64]) {
        debug_assert_eq!(costs.len(), self.pending.len());
        self.x.append(&mut self.pending);
        self.costs.extend_from_slice(costs);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn latin_hypercube_has_one_point_per_stratum_of_every_axis() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let n = 10;
        let pts = latin_hypercube(n, 4, &mut rng);
        assert_eq!(pts.len(), n);
        for j in 0..4 {
            let mut strata: Vec<usize> = pts.iter().map(|p| (p[j] * n as f64) as usize).collect();
            strata.sort_unstable();
            assert_eq!(strata, (0..n).collect::<Vec<_>>(), "axis {j}");
        }
    }

    #[test]
    fn expected_improvement_against_its_closed_form() {
        // At mu = best, EI = s phi(0) = s / sqrt(2 pi).
        let s = 0.3;
        let ei = expected_improvement(1.0, 1.0, s * s);
        assert!((ei - s / (2.0 * std::f64::consts::PI).sqrt()).abs() < 1e-15);
        // One standard deviation below: (s)(Phi(1)) + s phi(1).
        let ei = expected_improvement(1.0, 1.0 - s, s * s);
        // Phi(1) = 0.841344746068542949, phi(1) = 0.241970724519143365;
        // statrs's erfc gives Phi(1) 1.4e-11 low.
        let want = s * 0.841_344_746_068_542_9 + s * 0.241_970_724_519_143_37;
        assert!((ei - want).abs() < 1e-11, "{ei} vs {want}");
        // No variance: the plain improvement.
        assert_eq!(expected_improvement(1.0, 0.4, 0.0), 0.6);
        assert_eq!(expected_improvement(1.0, 1.4, 0.0), 0.0);
        // Far above the best: vanishing, never negative.
        let far = expected_improvement(0.0, 10.0, 1.0);
        assert!((0.0..1e-20).contains(&far), "{far}");
    }

    #[test]
    fn missing_values_are_the_least_standardised_minus_one() {
        let z = standardised(&[1.0, 3.0, f64::NEG_INFINITY]);
        assert_eq!(z, vec![-1.0, 1.0, -2.0]);
        assert_eq!(standardised(&[f64::NEG_INFINITY; 2]), vec![0.0, 0.0]);
        assert_eq!(standardised(&[2.0, 2.0]), vec![0.0, 0.0]);
    }

    #[test]
    fn log_evidence_against_closed_forms_and_the_crate_kernel() {
        // One point: N(y; 0, 1 + NOISE^2).
        let v: f64 = 1.0 + NOISE * NOISE;
        let want = -0.5 * (0.7f64.powi(2) / v + v.ln() + (2.0 * std::f64::consts::PI).ln());
        let got = log_evidence(&[vec![0.2, 0.4]], &[0.7], 0.3).unwrap();
        assert!((got - want).abs() < 1e-14, "{got} vs {want}");
        // Two points at distance r: K = [[v, k], [k, v]].
        let (r, ls, y) = (0.25f64, 0.4, [0.5, -1.0]);
        let k = matern52(r, ls);
        let det = v * v - k * k;
        let quad = (v * y[0] * y[0] - 2.0 * k * y[0] * y[1] + v * y[1] * y[1]) / det;
        let want = -0.5 * (quad + det.ln() + 2.0 * (2.0 * std::f64::consts::PI).ln());
        let got = log_evidence(&[vec![0.0], vec![r]], &y, ls).unwrap();
        assert!((got - want).abs() < 1e-13, "{got} vs {want}");
        // The crate's model has the same kernel and noise: its likelihood
        // differs from the evidence by its determinant term alone,
        // -1/2 (sum log K_ii - log det K), K_ii = 1 + NOISE^2.
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        let x = latin_hypercube(12, 2, &mut rng);
        let y: Vec<f64> = x.iter().map(|p| (3.0 * p[0]).sin() + p[1]).collect();
        for ls in [0.1, 0.5, 2.0] {
            let ours = log_evidence(&x, &y, ls).unwrap();
            let n = x.len();
            let kk = nalgebra::DMatrix::from_fn(n, n, |i, j| {
                let r = ((x[i][0] - x[j][0]).powi(2) + (x[i][1] - x[j][1]).powi(2)).sqrt();
                matern52(r, ls) + if i == j { NOISE * NOISE } else { 0.0 }
            });
            let log_det = kk.determinant().ln();
            let theirs = model(&x, &y, ls).likelihood();
            let want = ours + 0.5 * log_det - 0.5 * n as f64 * v.ln();
            assert!(
                (theirs - want).abs() < 1e-6 * want.abs(),
                "ls {ls}: {theirs} vs {want}"
            );
        }
    }

    #[test]
    fn the_length_scale_follows_the_data() {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let x = latin_hypercube(30, 1, &mut rng);
        let smooth: Vec<f64> = x.iter().map(|p| p[0]).collect();
        let wiggly: Vec<f64> = x.iter().map(|p| (40.0 * p[0]).sin()).collect();
        let (a, b) = (
            length_scale(&x, &standardised(&smooth)),
            length_scale(&x, &standardised(&wiggly)),
        );
        assert!(a >= 1.0 && b <= 0.12, "smooth {a}, wiggly {b}");
    }

    /// Drives a search on `f` for `budget` points; the least value found.
    fn minimise(f: impl Fn(&[f64]) -> f64, dim: usize, budget: usize, seed: u64) -> (f64, usize) {
        let mut s = Bayesian::new(dim, seed);
        let mut used = 0;
        let mut best = f64::INFINITY;
        while used < budget {
            let b = s.ask(budget - used);
            assert!(!b.is_empty() && b.len() <= budget - used);
            assert!(b.iter().flatten().all(|v| (0.0..=1.0).contains(v)));
            let c: Vec<f64> = b.iter().map(|p| f(p)).collect();
            best = c.iter().copied().fold(best, f64::min);
            used += b.len();
            s.tell(&c);
        }
        (best, used)
    }

    #[test]
    fn finds_an_interior_minimum_and_a_corner_in_a_few_batches() {
        // A smooth bowl in 3 dimensions, minimum 0 at (0.3, 0.7, 0.45):
        // 40 runs (8 initial, 8 batches) land within 1e-3 of it.
        let bowl = |p: &[f64]| (p[0] - 0.3).powi(2) + (p[1] - 0.7).powi(2) + (p[2] - 0.45).powi(2);
        for seed in 0..3 {
            let (best, used) = minimise(bowl, 3, 40, seed);
            assert_eq!(used, 40);
            assert!(best < 1e-3, "seed {seed}: {best}");
        }
        // A plane falling towards the corner (1, 1, 0): the corner itself.
        let plane = |p: &[f64]| -p[0] - 2.0 * p[1] + p[2];
        let (best, _) = minimise(plane, 3, 12, 0);
        assert_eq!(best, -3.0);
    }

    #[test]
    fn a_search_is_a_function_of_its_seed_and_what_it_was_told() {
        let f = |p: &[f64]| (p[0] - 0.2).abs() + p[1];
        let run = |seed| {
            let mut s = Bayesian::new(2, seed);
            let mut all = Vec::new();
            for _ in 0..5 {
                let b = s.ask(100);
                s.tell(&b.iter().map(|p| f(p)).collect::<Vec<_>>());
                all.extend(b);
            }
            all
        };
        assert_eq!(run(4), run(4));
        assert_ne!(run(4), run(5));
        // Missing values (the worst) do not stop it.
        let mut s = Bayesian::new(2, 1);
        let b = s.ask(100);
        s.tell(&vec![f64::NEG_INFINITY; b.len()]);
        assert_eq!(s.ask(100).len(), BATCH);
    }
}
