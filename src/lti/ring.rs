//! The preallocated delay line shared by the sample-by-sample runtimes
//! ([`super::DiscreteBlock`] and [`super::DifferenceEquation`]).

/// A ring buffer of the last `len` inputs `u[k-1], ..., u[k-len]`
/// (no allocation after construction).
#[derive(Debug, Clone)]
pub(super) struct DelayLine {
    hist: Vec<f64>,
    /// Index of the oldest entry `u[k-len]` (the next one overwritten).
    pos: usize,
}

impl DelayLine {
    /// A line of `len` samples at rest (all zero); `len = 0` is a wire.
    pub(super) fn new(len: usize) -> Self {
        Self {
            hist: vec![0.0; len],
            pos: 0,
        }
    }

    /// `true` for a zero-length line (no delay).
    #[inline]
    pub(super) fn is_empty(&self) -> bool {
        self.hist.is_empty()
    }

    /// `u[k - lag]`, where `u = u[k]` is the current (not yet pushed) input.
    /// `lag` must not exceed the length (an internal invariant of the callers).
    #[inline]
    pub(super) fn lag(&self, u: f64, lag: usize) -> f64 {
        if lag == 0 {
            u
        } else {
            debug_assert!(lag <= self.hist.len());
            // lag <= l, so one conditional wrap replaces a modulo.
            let l = self.hist.len();
            let i = self.pos + l - lag;
            self.hist[if i >= l { i - l } else { i }]
        }
    }

    /// Commits `u[k] = u`: it overwrites the oldest entry `u[k-len]`.
    #[inline]
    pub(super) fn push(&mut self, u: f64) {
        let l = self.hist.len();
        if l > 0 {
            self.hist[self.pos] = u;
            self.pos += 1;
            if self.pos == l {
                self.pos = 0;
            }
        }
    }

    /// Writes the history `u[k-1], ..., u[k-len]` into `out` (length `len`),
    /// most recent first (the line's state, for linear analysis).
    pub(super) fn read_ordered(&self, out: &mut [f64]) {
        for (i, o) in out.iter_mut().enumerate() {
            *o = self.lag(0.0, i + 1);
        }
    }

    /// Sets the history to `x = [u[k-1], ..., u[k-len]]`, most recent first
    /// (the inverse of [`Self::read_ordered`]).
    pub(super) fn write_ordered(&mut self, x: &[f64]) {
        let l = self.hist.len();
        self.pos = 0;
        // With pos = 0, lag(i) reads hist[l - i].
        for (i, v) in x.iter().enumerate() {
            self.hist[l - 1 - i] = *v;
        }
    }

    /// Fills the line with `u0` (a constant input held forever in the past).
    pub(super) fn fill(&mut self, u0: f64) {
        self.hist.iter_mut().for_each(|v| *v = u0);
        self.pos = 0;
    }
}

#[cfg(test)]
mod tests {
    use super::DelayLine;

    #[test]
    fn lags_and_wraps() {
        let mut d = DelayLine::new(3);
        for k in 1..=5 {
            d.push(k as f64);
        }
        // Pushed 1..=5: u[k-1] = 5, u[k-2] = 4, u[k-3] = 3 (exact copies).
        assert_eq!(d.lag(9.0, 0), 9.0);
        assert_eq!(d.lag(9.0, 1), 5.0);
        assert_eq!(d.lag(9.0, 2), 4.0);
        assert_eq!(d.lag(9.0, 3), 3.0);
        d.fill(0.5);
        assert_eq!(d.lag(9.0, 3), 0.5);
        // The ordered history round-trips and keeps the lag semantics.
        let mut h = [0.0; 3];
        d.push(7.0);
        d.push(8.0);
        d.read_ordered(&mut h);
        assert_eq!(h, [8.0, 7.0, 0.5]);
        let mut e = DelayLine::new(3);
        e.write_ordered(&h);
        assert_eq!(
            (e.lag(0.0, 1), e.lag(0.0, 2), e.lag(0.0, 3)),
            (8.0, 7.0, 0.5)
        );
        e.push(9.0);
        assert_eq!((e.lag(0.0, 1), e.lag(0.0, 3)), (9.0, 7.0));
        let mut w = DelayLine::new(0);
        w.push(1.0);
        assert!(w.is_empty());
        assert_eq!(w.lag(2.0, 0), 2.0);
    }
}
