//! CMA-ES over the unit cube, on the `cmaes` crate, with IPOP restarts and
//! batches.
//!
//! # Method
//! The covariance matrix adaptation evolution strategy (Hansen 2016) is
//! the crate's ([`::cmaes::CMAES`], its default parameters: population
//! `4 + floor(3 ln d)`, weighted recombination, cumulative step-size
//! adaptation). Around it:
//!
//! - **The box.** The search runs in `R^d`; a point outside the unit cube
//!   is projected onto it and flown there, and its cost gets a tie-break
//!   proportional to its squared distance from the cube (`penalty`; the
//!   projection-plus-penalty boundary handling of Hansen's tutorial, with
//!   a penalty too small to matter beside the cost itself). Worst cases of
//!   clearance sit on the faces and corners of the box (a margin falls
//!   with the delay up to the largest one): projection flies them exactly,
//!   where a reflection only approaches them. Start: the centre, step size
//!   0.3 (a third of the box).
//! - **Restarts (IPOP, Auger & Hansen 2005).** When the crate reports a
//!   termination (its default criteria: stagnation, tolerance in x or f,
//!   conditioning), a new instance starts from a fresh centre drawn in the
//!   cube with the population doubled, until the budget is spent.
//! - **Batches.** The crate evaluates its objective inside `next()`, one
//!   point after the other. A generation's points are all drawn before the
//!   first is evaluated, and an instance is a deterministic function of its
//!   seed and the values it was given. So [`CmaEs::ask`] replays the whole
//!   run on new instances with the values told so far, in order, and
//!   collects the points of the first generation with no value yet: that
//!   generation is the batch, flown in parallel by the executor. The replay
//!   costs `O(g^2)` generation updates (microseconds each at d <= 10), not
//!   flights.
//! - **Values.** Costs are minimised; `-inf` (a missing value: the worst)
//!   and other non-finite values are clamped to `+-1e30`, since the crate
//!   refuses non-finite values and only their order matters to it.

use std::cell::RefCell;
use std::rc::Rc;

use ::cmaes::{CMAESOptions, DVector};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::Proposer;
use crate::campaign::run::splitmix64;

/// Initial step size (in units of the box's side).
pub const INITIAL_STEP: f64 = 0.3;
/// Most restarts (the population doubles each time).
pub const MAX_RESTARTS: usize = 9;
/// Clamp of non-finite costs.
const BIG: f64 = 1e30;

/// A cost as the crate takes it: NaN as the worst, the rest clamped to
/// `+-BIG` (module docs, "Values").
fn clamped(c: f64) -> f64 {
    if c.is_nan() {
        BIG
    } else {
        c.clamp(-BIG, BIG)
    }
}

/// Projects a real coordinate onto [0, 1] (a NaN onto the centre).
pub fn clip(x: f64) -> f64 {
    if x.is_nan() {
        0.5
    } else {
        x.clamp(0.0, 1.0)
    }
}

/// The tie-break added to the cost of a point outside the cube: its
/// squared distance to the cube, scaled far below any difference of costs
/// that matters, so that among points projected onto the same face the
/// nearer ranks better and the distribution does not drift away from the
/// box (a flat cost outside it would let the mean wander).
///
/// # Formula
/// ```text
/// pen(x) = 1e-9 (1 + |cost|) |x - clip(x)|^2
/// ```
fn penalty(x: &DVector<f64>, cost: f64) -> f64 {
    let d2: f64 = x.iter().map(|&c| (c - clip(c)).powi(2)).sum();
    1e-9 * (1.0 + cost.abs()) * d2
}

/// The values told so far, read in order by a replayed instance, and the
/// points asked beyond them.
#[derive(Default)]
struct Tape {
    values: Vec<f64>,
    cursor: usize,
    pending: Vec<Vec<f64>>,
}

/// CMA-ES with IPOP restarts, asked in generations (see the module docs).
pub struct CmaEs {
    dim: usize,
    seed: u64,
    centre: Vec<f64>,
    told: Vec<f64>,
    asked: usize,
    exhausted: bool,
}

impl CmaEs {
    /// A search of dimension `dim` (at least 1) seeded with `seed`, from
    /// the box's centre.
    pub fn new(dim: usize, seed: u64) -> Self {
        Self::from(vec![0.5; dim], seed)
    }

    /// A search from the point `centre` of the unit cube.
    pub fn from(centre: Vec<f64>, seed: u64) -> Self {
        Self {
            dim: centre.len(),
            seed,
            centre,
            told: Vec::new(),
            asked: 0,
            exhausted: false,
        }
    }

    /// The start of restart `k`: the given centre first, then uniform
    /// draws.
    fn start(&self, k: usize) -> Vec<f64> {
        if k == 0 {
            return self.centre.clone();
        }
        let mut rng = ChaCha8Rng::seed_from_u64(splitmix64(self.seed ^ ((k as u64) << 32)));
        (0..self.dim).map(|_| rng.gen::<f64>()).collect()
    }

    /// Replays the search on the values told; the points of the first
    /// generation that has none.
    fn replay(&self) -> Vec<Vec<f64>> {
        let tape = Rc::new(RefCell::new(Tape {
            values: self.told.clone(),
            ..Tape::default()
        }));
        let lambda0 = 4 + (3.0 * (self.dim as f64).ln()).floor() as usize;
        for k in 0..=MAX_RESTARTS {
            let t = Rc::clone(&tape);
            let objective = move |x: &DVector<f64>| -> f64 {
                let mut t = t.borrow_mut();
                let i = t.cursor;
                t.cursor += 1;
                if let Some(&v) = t.values.get(i) {
                    return v + penalty(x, v);
                }
                let u: Vec<f64> = x.iter().map(|&c| clip(c)).collect();
                t.pending.push(u);
                0.0
            };
            let options = CMAESOptions::new(self.start(k), INITIAL_STEP)
                .population_size(lambda0 << k)
                .seed(splitmix64(self.seed.wrapping_add(k as u64)));
            let Ok(mut es) = options.build(objective) else {
                return Vec::new();
            };
            loop {
                let done = es.next();
                if !tape.borrow().pending.is_empty() {
                    return std::mem::take(&mut tape.borrow_mut().pending);
                }
                if done.is_some() {
                    break; // restart with a doubled population
                }
            }
        }
        Vec::new()
    }
}

impl Proposer for CmaEs {
    fn ask(&mut self, remaining: usize) -> Vec<Vec<f64>> {
        if self.exhausted || remaining == 0 {
            return Vec::new();
        }
        let mut batch = self.replay();
        if batch.is_empty() {
            self.exhausted = true;
        }
        batch.truncate(remaining);
        self.asked = batch.len();
        batch
    }

    fn tell(&mut self, costs: &[f64]) {
        debug_assert_eq!(costs.len(), self.asked);
        self.told.extend(costs.iter().map(|&c| clamped(c)));
    }
}

/// `start = "vertices"`: the box's `2^d` corners in one batch, then
/// CMA-ES ([`CmaEs`]) from the corner of least cost (the first of a tie).
pub struct VerticesThenCmaEs {
    dim: usize,
    seed: u64,
    corners: Option<Vec<Vec<f64>>>,
    asked: usize,
    inner: Option<CmaEs>,
}

impl VerticesThenCmaEs {
    /// A search of dimension `dim` seeded with `seed`.
    pub fn new(dim: usize, seed: u64) -> Self {
        Self {
            dim,
            seed,
            corners: None,
            asked: 0,
            inner: None,
        }
    }

    /// The corners of the unit cube, corner `i`'s coordinate `j` bit `j`
    /// of `i`.
    pub(super) fn corners(dim: usize) -> Vec<Vec<f64>> {
        (0..1usize << dim)
            .map(|i| (0..dim).map(|j| ((i >> j) & 1) as f64).collect())
            .collect()
    }
}

impl Proposer for VerticesThenCmaEs {
    fn ask(&mut self, remaining: usize) -> Vec<Vec<f64>> {
        if let Some(inner) = &mut self.inner {
            return inner.ask(remaining);
        }
        if self.corners.is_some() || remaining == 0 {
            // The corners' costs not told yet, or nothing left to fly.
            return Vec::new();
        }
        let mut c = Self::corners(self.dim);
        c.truncate(remaining);
        self.asked = c.len();
        self.corners = Some(c.clone());
        c
    }

    fn tell(&mut self, costs: &[f64]) {
        if let Some(inner) = &mut self.inner {
            inner.tell(costs);
            return;
        }
        debug_assert_eq!(costs.len(), self.asked);
        let corners = self.corners.as_ref().expect("the corners were asked first");
        let best = costs
            .iter()
            .enumerate()
            .fold((0, f64::INFINITY), |(bi, bc), (i, &c)| {
                let c = clamped(c);
                if c < bc {
                    (i, c)
                } else {
                    (bi, bc)
                }
            })
            .0;
        self.inner = Some(CmaEs::from(corners[best].clone(), self.seed));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn minimise(
        f: impl Fn(&[f64]) -> f64,
        dim: usize,
        budget: usize,
        seed: u64,
    ) -> (f64, Vec<f64>) {
        minimise_with(&mut CmaEs::new(dim, seed), f, budget).0
    }

    /// A batch of points of the unit cube.
    type Batch = Vec<Vec<f64>>;

    /// The best point of `es` on `f` within `budget`, and the batches.
    fn minimise_with(
        es: &mut dyn Proposer,
        f: impl Fn(&[f64]) -> f64,
        budget: usize,
    ) -> ((f64, Vec<f64>), Vec<Batch>) {
        let mut batches = Vec::new();
        let mut best = (f64::INFINITY, Vec::new());
        let mut used = 0;
        while used < budget {
            let batch = es.ask(budget - used);
            if batch.is_empty() {
                break;
            }
            let costs: Vec<f64> = batch.iter().map(|u| f(u)).collect();
            for (u, c) in batch.iter().zip(&costs) {
                if *c < best.0 {
                    best = (*c, u.clone());
                }
            }
            used += batch.len();
            es.tell(&costs);
            batches.push(batch);
        }
        (best, batches)
    }

    #[test]
    fn clip_projects_onto_the_cube() {
        assert_eq!(clip(0.25), 0.25);
        assert_eq!(clip(1.25), 1.0);
        assert_eq!(clip(-0.25), 0.0);
        assert_eq!(clip(f64::NAN), 0.5);
    }

    /// A shifted sphere with its minimum inside the box, and one whose
    /// minimum is a corner (the typical worst case of a margin).
    #[test]
    fn finds_interior_and_corner_minima() {
        let (c, u) = minimise(
            |u| (u[0] - 0.3).powi(2) + (u[1] - 0.8).powi(2) + (u[2] - 0.1).powi(2),
            3,
            400,
            1,
        );
        assert!(c < 1e-6, "{c} at {u:?}");
        // The corner is flown exactly.
        let (c, u) = minimise(|u| u[0] + 2.0 * (1.0 - u[1]), 2, 60, 2);
        assert!(c == 0.0 && u == [0.0, 1.0], "{c} at {u:?}");
    }

    /// `start = "vertices"`: the first batch is the 2^d corners, so a
    /// corner minimum is flown in it, whatever the seed; an interior
    /// minimum is still found from the best corner.
    #[test]
    fn the_vertex_start_flies_every_corner_first_then_searches_from_the_best() {
        let corner = |u: &[f64]| (1.0 - u[0]) + (1.0 - u[1]) + u[2] + (1.0 - u[3]);
        for seed in 0..5 {
            let mut es = VerticesThenCmaEs::new(4, seed);
            let ((c, u), batches) = minimise_with(&mut es, corner, 31);
            assert_eq!(batches[0].len(), 16);
            let mut firsts = batches[0].clone();
            firsts.sort_by(|a, b| a.partial_cmp(b).unwrap());
            firsts.dedup();
            assert_eq!(firsts.len(), 16, "16 distinct corners");
            assert!(batches[0].iter().flatten().all(|&x| x == 0.0 || x == 1.0));
            assert_eq!((c, u), (0.0, vec![1.0, 1.0, 0.0, 1.0]));
            assert_eq!(batches.iter().map(Vec::len).sum::<usize>(), 31);
        }
        let sphere = |u: &[f64]| (u[0] - 0.3).powi(2) + (u[1] - 0.8).powi(2) + (u[2] - 0.1).powi(2);
        let ((c, u), _) = minimise_with(&mut VerticesThenCmaEs::new(3, 1), sphere, 400);
        assert!(c < 1e-6, "{c} at {u:?}");
    }

    /// The same seed and values give the same batches.
    #[test]
    fn asks_are_deterministic() {
        let f = |u: &[f64]| (u[0] - 0.7).abs();
        let a = minimise(f, 1, 60, 9);
        let b = minimise(f, 1, 60, 9);
        assert_eq!(a, b);
    }
}
