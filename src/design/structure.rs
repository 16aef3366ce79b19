//! The control law of Figure 6 (and Figure 8, PFCD, reconstructed) as one
//! sample-by-sample runtime, used by the linear simulation and by the
//! autopilot, plus the loop transfers used for margins and peaks.
//!
//! # Signal flow (one law for the four schemes)
//! ```text
//! outer:  a   = K^Theta_pf,r(r_theta)            (1 when absent)
//!         e_o = a - theta_meas
//!         v   = K_Theta(e_o) + K^Theta_ff,r(r_theta)     (v = rate command r_Q)
//! no inner loop (IMC-s):  delta_e = v
//! inner:  b   = K_pf,r(v)                        (1 when absent)
//!         y_a = q_meas + C_qpf(delta_e)          (PFCD only, else y_a = q_meas)
//!         delta_e = K_f(b - y_a) + K_ff,r(v)
//! ```
//! The PFCD compensator is biproper, so `delta_e` appears on both sides: the
//! algebraic loop is solved exactly from the blocks' feedthroughs.
//!
//! # Inner loop in IMC form (option)
//! With [`InnerForm::Imc`] the inner feedback is run as `Q` plus the internal
//! model `G~` (Figure 9) instead of `K_f = Q/(1 - G~ Q)`:
//! ```text
//! d^ = q_meas - G~(delta_e,applied - u_ff);   delta_e = Q(b - d^) + u_ff
//! ```
//! The internal model is driven by the APPLIED command (after saturation and
//! rate limit, minus the feedforward part): when the actuator limits, the
//! model sees what the plant got, `d^` stays the true disturbance estimate
//! and nothing winds up (natural IMC anti-windup, Morari & Zafiriou ch. 6;
//! Zheng, Kothare & Morari 1994). It is exact only for a stable `G~` (the
//! inner `Q_ds2` is), so the outer integrating loops cannot use it.
//!
//! # Anti-windup of the other integrators
//! [`AntiWindup::Conditional`]: when the applied command differs from the
//! commanded one, a feedback block whose error pushes further into the limit
//! (`(u_cmd - u_applied) * e > 0`, valid because every controller here has a
//! positive gain and `Q_d` a positive DC gain) is not advanced for that
//! sample (conditional integration, Astrom & Hagglund 2006, sec. 3.5). For a
//! PI block this is exactly conditional integration; for `K_f` of eq. (21)
//! it also holds its low-pass state, a documented simplification.
//!
//! No allocation happens in [`SchemeLaw::step`].
//!
//! Ref: [Paper, Figures 5, 6, 8, 9, eqs (10), (13)].

use num_complex::Complex64;

use super::blocks::{SchemeBlocks, SchemeDesign};
use super::error::LtiContext;
use super::DesignError;
use nalgebra::DMatrix;

use crate::lti::{
    c2d, C2dMethod, DifferenceEquation, DiscreteBlock, DiscreteStateSpace, FreqResponse,
    TransferFunction,
};

/// One single-input single-output block run sample by sample.
///
/// `output(u)` is the block output for the current sample given its input
/// `u` (it must be affine in `u`: `y = y0 + d u`, `d` the feedthrough), and
/// does not change the state; `advance(u)` moves the state one sample with
/// that input.
pub trait Block {
    /// Output at the current sample for input `u` (state unchanged).
    fn output(&self, u: f64) -> f64;
    /// Advances the state one sample with input `u`.
    fn advance(&mut self, u: f64);
    /// Resets the state to zero.
    fn reset(&mut self);
    /// Length of the block's state vector (for linear analysis).
    fn state_len(&self) -> usize;
    /// Writes the state into `out` (length [`Block::state_len`]).
    fn read_state(&self, out: &mut [f64]);
    /// Sets the state written by [`Block::read_state`].
    fn write_state(&mut self, x: &[f64]);
}

/// The toolbox's exact (ZOH-input) discretisation of a continuous block.
impl Block for DiscreteBlock {
    #[inline]
    fn output(&self, u: f64) -> f64 {
        DiscreteBlock::output(self, u)
    }
    #[inline]
    fn advance(&mut self, u: f64) {
        DiscreteBlock::advance(self, u)
    }
    fn reset(&mut self) {
        DiscreteBlock::reset(self)
    }
    fn state_len(&self) -> usize {
        DiscreteBlock::state_len(self)
    }
    fn read_state(&self, out: &mut [f64]) {
        DiscreteBlock::read_state(self, out)
    }
    fn write_state(&mut self, x: &[f64]) {
        DiscreteBlock::write_state(self, x)
    }
}

/// A difference equation from [`c2d`] (Tustin or ZOH), the autopilot's blocks.
impl Block for DifferenceEquation {
    #[inline]
    fn output(&self, u: f64) -> f64 {
        DifferenceEquation::output(self, u)
    }
    #[inline]
    fn advance(&mut self, u: f64) {
        DifferenceEquation::advance(self, u)
    }
    fn reset(&mut self) {
        DifferenceEquation::reset(self)
    }
    fn state_len(&self) -> usize {
        DifferenceEquation::state_len(self)
    }
    fn read_state(&self, out: &mut [f64]) {
        DifferenceEquation::read_state(self, out)
    }
    fn write_state(&mut self, x: &[f64]) {
        DifferenceEquation::write_state(self, x)
    }
}

/// A static gain block (used where a block is a pure gain in the structure).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gain(pub f64);

impl Block for Gain {
    fn output(&self, u: f64) -> f64 {
        self.0 * u
    }
    fn advance(&mut self, _u: f64) {}
    fn reset(&mut self) {}
    fn state_len(&self) -> usize {
        0
    }
    fn read_state(&self, _out: &mut [f64]) {}
    fn write_state(&mut self, _x: &[f64]) {}
}

/// How the inner feedback is run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum InnerForm {
    /// The classical controller `K_f` (eq. (13)).
    #[default]
    Classic,
    /// `Q` plus the internal model (Figure 9), driven by the applied command.
    Imc,
}

/// Anti-windup of the integrating feedback blocks.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum AntiWindup {
    /// None (linear analysis).
    None,
    /// Conditional integration (see the module docs).
    #[default]
    Conditional,
}

/// Options of the runtime law.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct LawOptions {
    /// Inner feedback form.
    pub inner_form: InnerForm,
    /// Anti-windup.
    pub anti_windup: AntiWindup,
    /// PFCD: run `C_qpf` as its own block in the algebraic loop, driven by
    /// the applied command (`true`), or eliminate it analytically first
    /// (`false`, default: [`eliminate_parallel_compensator`], exact for the
    /// discretised blocks; the explicit loop has an `O(dt)` error).
    pub explicit_compensator: bool,
}

/// The signals of the last [`SchemeLaw::step`], for logging.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LawSignals {
    /// Outer error `K^Theta_pf,r(r) - theta_meas`, rad.
    pub outer_error: f64,
    /// Rate command `v = r_Q`, rad/s (IMC-s: equals the elevon command).
    pub rate_command: f64,
    /// Inner error (`b - y_a`, or `b - d^` in IMC form), rad/s.
    pub inner_error: f64,
    /// Commanded elevon (before the actuator).
    pub command: f64,
    /// Applied elevon (after the actuator).
    pub applied: f64,
}

struct Inner<B> {
    prefilter: Option<B>,
    feedback: B,
    feedforward: Option<B>,
    compensator: Option<B>,
    /// IMC form: (Q, internal model).
    imc: Option<(B, B)>,
}

/// The runtime of one scheme (Figure 6 / Figure 8), generic over the block
/// implementation (continuous-exact or discretised).
pub struct SchemeLaw<B: Block> {
    outer_prefilter: Option<B>,
    outer_feedback: B,
    outer_feedforward: Option<B>,
    inner: Option<Inner<B>>,
    options: LawOptions,
    signals: LawSignals,
}

impl<B: Block> SchemeLaw<B> {
    /// Builds the law of `design`, turning every continuous block into a `B`
    /// with `make` (e.g. `|tf| DifferenceEquation::tustin(tf, dt)`).
    ///
    /// # Errors
    /// What `make` returns; [`DesignError::BadModel`] (converted with
    /// `From`) when [`InnerForm::Imc`] is asked for a scheme without `Q` and
    /// internal model, or with an internal model that has a feedthrough.
    pub fn new<E: From<DesignError>>(
        design: &SchemeDesign,
        options: LawOptions,
        mut make: impl FnMut(&TransferFunction) -> Result<B, E>,
    ) -> Result<Self, E> {
        let eliminated;
        let b = if options.explicit_compensator {
            &design.blocks
        } else {
            eliminated = eliminate_parallel_compensator(&design.blocks).map_err(E::from)?;
            &eliminated
        };
        fn opt<B, E>(
            make: &mut impl FnMut(&TransferFunction) -> Result<B, E>,
            t: &Option<TransferFunction>,
        ) -> Result<Option<B>, E> {
            t.as_ref().map(make).transpose()
        }
        let outer_prefilter = opt(&mut make, &b.outer_prefilter)?;
        let outer_feedforward = opt(&mut make, &b.outer_feedforward)?;
        let inner = match &b.inner_feedback {
            None => None,
            Some(kf) => {
                let imc = if options.inner_form == InnerForm::Imc {
                    match (&b.inner_q, &b.inner_model) {
                        (Some(q), Some(m)) if m.is_strictly_proper() && m.delay_s() == 0.0 => {
                            let mb = make(m)?;
                            // The law reads the model before the current
                            // command exists: its discrete form must have no
                            // feedthrough (Tustin gives one; use ZOH).
                            let (_, d) = affine(&mb);
                            if d != 0.0 {
                                return Err(E::from(DesignError::BadModel {
                                    what: "IMC-form inner loop",
                                    reason: format!(
                                        "the discretised internal model has a feedthrough {d} (Tustin maps s = inf to z = -1); discretise it by ZOH"
                                    ),
                                }));
                            }
                            Some((make(q)?, mb))
                        }
                        _ => {
                            return Err(E::from(DesignError::BadModel {
                                what: "IMC-form inner loop",
                                reason: format!(
                                    "{} has no Q with a strictly proper, delay-free internal model",
                                    design.scheme.name()
                                ),
                            }))
                        }
                    }
                } else {
                    None
                };
                Some(Inner {
                    prefilter: opt(&mut make, &b.inner_prefilter)?,
                    feedback: make(kf)?,
                    feedforward: opt(&mut make, &b.inner_feedforward)?,
                    compensator: opt(&mut make, &b.parallel_compensator)?,
                    imc,
                })
            }
        };
        Ok(SchemeLaw {
            outer_prefilter,
            outer_feedback: make(&b.outer_feedback)?,
            outer_feedforward,
            inner,
            options,
            signals: LawSignals::default(),
        })
    }

    /// One sample of the law: returns the APPLIED elevon command.
    ///
    /// `actuator` maps the commanded elevon to the applied one (saturation,
    /// rate limit, identity for linear analysis); it is called exactly once.
    pub fn step(
        &mut self,
        r_theta: f64,
        theta_meas: f64,
        q_meas: f64,
        actuator: &mut impl FnMut(f64) -> f64,
    ) -> f64 {
        let a = self
            .outer_prefilter
            .as_ref()
            .map_or(r_theta, |b| b.output(r_theta));
        let e_o = a - theta_meas;
        let v = self.outer_feedback.output(e_o)
            + self
                .outer_feedforward
                .as_ref()
                .map_or(0.0, |b| b.output(r_theta));
        let cond = self.options.anti_windup == AntiWindup::Conditional;
        let (u_cmd, applied, e_i) = match &mut self.inner {
            None => {
                let applied = actuator(v);
                (v, applied, 0.0)
            }
            Some(inner) => {
                let b = inner.prefilter.as_ref().map_or(v, |p| p.output(v));
                let u_ff = inner.feedforward.as_ref().map_or(0.0, |p| p.output(v));
                match &mut inner.imc {
                    Some((q, model)) => {
                        let x = b - q_meas + model.output(0.0);
                        let u_cmd = q.output(x) + u_ff;
                        let applied = actuator(u_cmd);
                        q.advance(x);
                        model.advance(applied - u_ff);
                        (u_cmd, applied, x)
                    }
                    None => {
                        let (c0, cd) = inner.compensator.as_ref().map_or((0.0, 0.0), |c| affine(c));
                        let (k0, kd) = affine(&inner.feedback);
                        let u_cmd = (k0 + kd * (b - q_meas - c0) + u_ff) / (1.0 + kd * cd);
                        let e_i = b - q_meas - (c0 + cd * u_cmd);
                        let applied = actuator(u_cmd);
                        let excess = u_cmd - applied;
                        if !(cond && excess * e_i > 0.0) {
                            inner.feedback.advance(e_i);
                        }
                        if let Some(c) = &mut inner.compensator {
                            c.advance(applied);
                        }
                        (u_cmd, applied, e_i)
                    }
                }
            }
        };
        let excess = u_cmd - applied;
        if !(cond && excess * e_o > 0.0) {
            self.outer_feedback.advance(e_o);
        }
        if let Some(p) = &mut self.outer_prefilter {
            p.advance(r_theta);
        }
        if let Some(p) = &mut self.outer_feedforward {
            p.advance(r_theta);
        }
        if let Some(inner) = &mut self.inner {
            if let Some(p) = &mut inner.prefilter {
                p.advance(v);
            }
            if let Some(p) = &mut inner.feedforward {
                p.advance(v);
            }
        }
        self.signals = LawSignals {
            outer_error: e_o,
            rate_command: v,
            inner_error: e_i,
            command: u_cmd,
            applied,
        };
        applied
    }

    /// The signals of the last step.
    #[inline]
    pub fn signals(&self) -> LawSignals {
        self.signals
    }

    /// Every block of the law, in a fixed order (the order of the state
    /// vector of [`SchemeLaw::state_space`]).
    fn blocks(&self) -> Vec<&B> {
        let mut v: Vec<&B> = Vec::new();
        v.extend(self.outer_prefilter.as_ref());
        v.push(&self.outer_feedback);
        v.extend(self.outer_feedforward.as_ref());
        if let Some(i) = &self.inner {
            v.extend(i.prefilter.as_ref());
            // In IMC form `K_f` is not run (Q and the model are): its frozen
            // state would be spurious modes at z = 1.
            if i.imc.is_none() {
                v.push(&i.feedback);
            }
            v.extend(i.feedforward.as_ref());
            v.extend(i.compensator.as_ref());
            if let Some((q, m)) = &i.imc {
                v.push(q);
                v.push(m);
            }
        }
        v
    }

    /// As [`SchemeLaw::blocks`], mutably.
    fn blocks_mut(&mut self) -> Vec<&mut B> {
        let mut v: Vec<&mut B> = Vec::new();
        v.extend(self.outer_prefilter.as_mut());
        v.push(&mut self.outer_feedback);
        v.extend(self.outer_feedforward.as_mut());
        if let Some(i) = &mut self.inner {
            v.extend(i.prefilter.as_mut());
            if i.imc.is_none() {
                v.push(&mut i.feedback);
            }
            v.extend(i.feedforward.as_mut());
            v.extend(i.compensator.as_mut());
            if let Some((q, m)) = &mut i.imc {
                v.push(q);
                v.push(m);
            }
        }
        v
    }

    fn read_state(&self) -> Vec<f64> {
        let mut x = Vec::new();
        for b in self.blocks() {
            let k = x.len();
            x.resize(k + b.state_len(), 0.0);
            b.read_state(&mut x[k..]);
        }
        x
    }

    fn write_state(&mut self, x: &[f64]) {
        let mut k = 0;
        for b in self.blocks_mut() {
            let n = b.state_len();
            b.write_state(&x[k..k + n]);
            k += n;
        }
    }

    /// The law as a discrete-time state space at its own sample time `ts_s`,
    /// with the actuator a unit (no limits): inputs `[r_theta, theta_meas,
    /// q_meas]`, output the elevon command.
    ///
    /// # Formula
    /// ```text
    /// x[k+1] = A x[k] + B [r; theta; q][k],   u[k] = C x[k] + D [r; theta; q][k]
    /// ```
    /// The matrices are read off the runtime itself (unit states and unit
    /// inputs through [`SchemeLaw::step`]): the law is linear in its state
    /// and inputs while no limit acts, so this is the law exactly as the
    /// autopilot runs it (block order, the PFCD algebraic loop, the IMC
    /// form), not a re-derivation. The state is every block's own state
    /// (recursion values and delayed inputs), not a minimal realisation.
    /// The law's state is left as it was.
    ///
    /// # Errors
    /// [`DesignError::Lti`] for a bad `ts_s` or non-finite matrices.
    pub fn state_space(&mut self, ts_s: f64) -> Result<DiscreteStateSpace, DesignError> {
        let saved = self.read_state();
        let saved_signals = self.signals;
        let n = saved.len();
        let mut a = DMatrix::zeros(n, n);
        let mut b = DMatrix::zeros(n, 3);
        let mut c = DMatrix::zeros(1, n);
        let mut d = DMatrix::zeros(1, 3);
        let mut x = vec![0.0; n];
        for j in 0..n + 3 {
            x.iter_mut().for_each(|v| *v = 0.0);
            let mut inp = [0.0; 3];
            if j < n {
                x[j] = 1.0;
            } else {
                inp[j - n] = 1.0;
            }
            self.write_state(&x);
            let u = self.step(inp[0], inp[1], inp[2], &mut |u| u);
            let xn = self.read_state();
            if j < n {
                a.set_column(j, &nalgebra::DVector::from_vec(xn));
                c[(0, j)] = u;
            } else {
                b.set_column(j - n, &nalgebra::DVector::from_vec(xn));
                d[(0, j - n)] = u;
            }
        }
        self.write_state(&saved);
        self.signals = saved_signals;
        DiscreteStateSpace::new(a, b, c, d, ts_s).ctx("state space of the control law")
    }

    /// Resets every block to zero state.
    pub fn reset(&mut self) {
        let r = |b: &mut Option<B>| {
            if let Some(b) = b {
                b.reset();
            }
        };
        r(&mut self.outer_prefilter);
        r(&mut self.outer_feedforward);
        self.outer_feedback.reset();
        if let Some(i) = &mut self.inner {
            i.feedback.reset();
            for b in [&mut i.prefilter, &mut i.feedforward, &mut i.compensator]
                .into_iter()
                .flatten()
            {
                b.reset();
            }
            if let Some((q, m)) = &mut i.imc {
                q.reset();
                m.reset();
            }
        }
        self.signals = LawSignals::default();
    }
}

impl SchemeLaw<DifferenceEquation> {
    /// The law with every block discretised by [`c2d`] at `ts_s` into a
    /// [`DifferenceEquation`] (the autopilot's form). In the IMC form the
    /// internal model is discretised by ZOH whatever `method` is (the
    /// sampled plant's step-invariant model; Tustin would give it a
    /// feedthrough the law cannot use).
    ///
    /// # Errors
    /// [`DesignError::Lti`] from `c2d` (bad `ts_s`, pre-warp above Nyquist);
    /// as [`SchemeLaw::new`].
    pub fn discretize(
        design: &SchemeDesign,
        ts_s: f64,
        method: C2dMethod,
        options: LawOptions,
    ) -> Result<Self, DesignError> {
        let model = match options.inner_form {
            InnerForm::Imc => design.blocks.inner_model.as_ref(),
            InnerForm::Classic => None,
        };
        SchemeLaw::new(design, options, |tf| {
            // The internal model stands for the plant behind the autopilot's
            // zero-order hold: its step-invariant (ZOH) form, strictly proper.
            let m = if Some(tf) == model {
                C2dMethod::Zoh
            } else {
                method
            };
            c2d(tf, ts_s, m)
                .map(|d| DifferenceEquation::new(&d))
                .ctx("c2d of a controller block")
        })
    }
}

/// The inner loop of `blocks` with the parallel compensator eliminated
/// analytically (a linear-analysis form of Figure 8):
///
/// # Formula
/// ```text
/// delta_e = K_f (b - q - C delta_e) + K_ff v
///   =>  delta_e = K_f/(1 + K_f C) (b - q) + K_ff/(1 + K_f C) v
/// ```
/// Identical to the original law while the actuator does not limit. The
/// sample-by-sample solution of the algebraic loop through the biproper
/// `C_qpf` (gain 142 at high frequency) has an `O(dt)` error (PFCD `T_s` 2.47 s
/// at 1 kHz vs 2.54 s at 10 kHz); this form is exact for the ZOH-input blocks
/// at any rate, so every law uses it by default (the design's reference
/// flight, [`crate::flight::fly_reference`], and the autopilot). Blocks without a
/// compensator are returned unchanged.
///
/// # Errors
/// [`DesignError::Lti`] from the compositions.
pub fn eliminate_parallel_compensator(blocks: &SchemeBlocks) -> Result<SchemeBlocks, DesignError> {
    let (Some(c), Some(kf)) = (&blocks.parallel_compensator, &blocks.inner_feedback) else {
        return Ok(blocks.clone());
    };
    let tol = super::imc::CANCEL_TOL;
    let k1 = kf
        .feedback(c)
        .ctx("K_f/(1 + K_f C_qpf)")?
        .minreal(tol)
        .ctx("K_f/(1 + K_f C_qpf)")?;
    let one = TransferFunction::gain(1.0).ctx("unity")?;
    let sens = one.feedback(&kf.series(c)).ctx("1/(1 + K_f C_qpf)")?;
    let k2 = blocks
        .inner_feedforward
        .as_ref()
        .map(|kff| kff.series(&sens).minreal(tol).ctx("K_ff/(1 + K_f C_qpf)"))
        .transpose()?;
    Ok(SchemeBlocks {
        inner_feedback: Some(k1.normalized_time_constant()),
        inner_feedforward: k2.map(|k| k.normalized_time_constant()),
        parallel_compensator: None,
        ..blocks.clone()
    })
}

/// `(y0, d)` of an affine block output `y = y0 + d u`.
fn affine<B: Block>(b: &B) -> (f64, f64) {
    let y0 = b.output(0.0);
    (y0, b.output(1.0) - y0)
}

fn fr(t: &Option<TransferFunction>, w: f64, absent: f64) -> Complex64 {
    t.as_ref()
        .map_or(Complex64::new(absent, 0.0), |t| t.freq_response(w))
}

/// The controller seen from the plant: `delta_e = C_r(jw) r_Q - C_q(jw) q`
/// with `C_r = (K_f K_pf,r + K_ff,r)/(1 + K_f C_qpf)` and
/// `C_q = K_f/(1 + K_f C_qpf)`. Without inner loop `C_r = 1`, `C_q = 0`.
fn inner_parts(b: &SchemeBlocks, w: f64) -> (Complex64, Complex64) {
    match &b.inner_feedback {
        None => (Complex64::new(1.0, 0.0), Complex64::new(0.0, 0.0)),
        Some(kf) => {
            let kf = kf.freq_response(w);
            let den = 1.0 + kf * fr(&b.parallel_compensator, w, 0.0);
            let cr = (kf * fr(&b.inner_prefilter, w, 1.0) + fr(&b.inner_feedforward, w, 0.0)) / den;
            (cr, kf / den)
        }
    }
}

/// The outer loop broken at the pitch-angle measurement, inner loop closed,
/// on `plant` (`q/delta_e`, e.g. `Q_d` with its exact delay or a JSBSim
/// linearisation):
///
/// # Formula
/// ```text
/// L_o = K_Theta * (1/s) * P C_r / (1 + P C_q)
/// ```
/// This is the loop of Table 2's sensitivity peak (see `results/table2.md`).
pub fn outer_loop<'a>(
    b: &'a SchemeBlocks,
    plant: &'a impl FreqResponse,
) -> impl Fn(f64) -> Complex64 + 'a {
    move |w: f64| {
        let p = plant.freq_response(w);
        let (cr, cq) = inner_parts(b, w);
        let s = Complex64::new(0.0, w);
        b.outer_feedback.freq_response(w) * p * cr / ((1.0 + p * cq) * s)
    }
}

/// The plant seen by the outer controller (inner loop closed):
/// `G_o = (1/s) P C_r/(1 + P C_q)` (rate command to pitch angle).
pub fn outer_plant<'a>(
    b: &'a SchemeBlocks,
    plant: &'a impl FreqResponse,
) -> impl Fn(f64) -> Complex64 + 'a {
    move |w: f64| {
        let p = plant.freq_response(w);
        let (cr, cq) = inner_parts(b, w);
        p * cr / ((1.0 + p * cq) * Complex64::new(0.0, w))
    }
}

/// Feedforward sensitivity of the outer 2-DoF loop, eq. (10) on the angle:
/// `S'_ff = K^Theta_pf,r - G_o K^Theta_ff,r` (Figure 12's "feedforward
/// sensitivity"; 1 for the schemes without outer feedforward).
pub fn outer_feedforward_sensitivity<'a>(
    b: &'a SchemeBlocks,
    plant: &'a impl FreqResponse,
) -> impl Fn(f64) -> Complex64 + 'a {
    let go = outer_plant(b, plant);
    move |w: f64| fr(&b.outer_prefilter, w, 1.0) - go(w) * fr(&b.outer_feedforward, w, 0.0)
}

/// The inner rate loop broken at the rate measurement, outer loop open:
/// `L_i = P K_f/(1 + K_f C_qpf)` (zero for IMC-s).
pub fn inner_loop<'a>(
    b: &'a SchemeBlocks,
    plant: &'a impl FreqResponse,
) -> impl Fn(f64) -> Complex64 + 'a {
    move |w: f64| plant.freq_response(w) * inner_parts(b, w).1
}

/// The loop broken at the plant input (elevon), both loops closed:
///
/// # Formula
/// ```text
/// L_u = P (C_q + C_r K_Theta / s)
/// ```
/// Margins of this loop are what the actuator sees (campaign helper).
pub fn loop_at_plant_input<'a>(
    design: &'a SchemeDesign,
    plant: &'a impl FreqResponse,
) -> impl Fn(f64) -> Complex64 + 'a {
    let b = &design.blocks;
    move |w: f64| {
        let p = plant.freq_response(w);
        let (cr, cq) = inner_parts(b, w);
        let s = Complex64::new(0.0, w);
        p * (cq + cr * b.outer_feedback.freq_response(w) / s)
    }
}

/// Sensitivity `S = 1/(1 + L)` of a loop.
pub fn sensitivity(l: impl Fn(f64) -> Complex64) -> impl Fn(f64) -> Complex64 {
    move |w| 1.0 / (1.0 + l(w))
}

/// Complementary sensitivity `T = L/(1 + L)` of a loop.
pub fn complementary_sensitivity(l: impl Fn(f64) -> Complex64) -> impl Fn(f64) -> Complex64 {
    move |w| {
        let v = l(w);
        v / (1.0 + v)
    }
}

/// The reference-to-pitch-angle closed loop `Theta/R_theta` of the scheme on
/// `plant` (pre-filter and feedforward included), for Figure 19's `T`.
///
/// # Formula
/// ```text
/// Theta/R = (K_Theta K^Theta_pf + K^Theta_ff) G_o / (1 + K_Theta G_o),
/// G_o = (1/s) P C_r / (1 + P C_q)
/// ```
pub fn reference_to_pitch<'a>(
    b: &'a SchemeBlocks,
    plant: &'a impl FreqResponse,
) -> impl Fn(f64) -> Complex64 + 'a {
    move |w: f64| {
        let p = plant.freq_response(w);
        let (cr, cq) = inner_parts(b, w);
        let s = Complex64::new(0.0, w);
        let go = p * cr / ((1.0 + p * cq) * s);
        let k = b.outer_feedback.freq_response(w);
        (k * fr(&b.outer_prefilter, w, 1.0) + fr(&b.outer_feedforward, w, 0.0)) * go
            / (1.0 + k * go)
    }
}

/// Feedforward sensitivity of the inner 2-DoF rate loop, eq. (10):
/// `S'_ff,r = K_pf,r - P K_ff,r` (zero on the design model).
pub fn inner_feedforward_sensitivity<'a>(
    b: &'a SchemeBlocks,
    plant: &'a impl FreqResponse,
) -> impl Fn(f64) -> Complex64 + 'a {
    move |w: f64| {
        fr(&b.inner_prefilter, w, 1.0) - plant.freq_response(w) * fr(&b.inner_feedforward, w, 0.0)
    }
}
