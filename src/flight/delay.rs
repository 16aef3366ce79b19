//! A transport delay at a fixed step for signals that are held constant over
//! each step (the input of a fixed-step integrator such as JSBSim's).

use super::FlightError;

pub use crate::lti::MAX_DELAY_STEPS;

/// A delay of `N + f` steps (`0 <= f < 1`) for a staircase input.
///
/// The delayed staircase covers step `k` with `u[k-N]` for a fraction
/// `1 - f` and `u[k-N-1]` for a fraction `f`; the value handed to a plant that
/// holds its input over the step is that step average, which is exact for any
/// plant that responds to the input's integral over the step and second-order
/// accurate otherwise.
///
/// # Formula
/// ```text
/// y[k] = (1 - f) u[k - N] + f u[k - N - 1],   N + f = delay_s / dt_s
/// ```
#[derive(Debug, Clone)]
pub struct DelayLine {
    buf: Vec<f64>,
    head: usize,
    whole: usize,
    frac: f64,
}

impl DelayLine {
    /// A delay of `delay_s` at step `dt_s`, initially holding zeros.
    ///
    /// # Errors
    /// [`FlightError::Invalid`] naming `what` when the delay is negative or
    /// not finite, or longer than [`MAX_DELAY_STEPS`] steps.
    pub fn new(what: &str, delay_s: f64, dt_s: f64) -> Result<Self, FlightError> {
        if !(delay_s.is_finite() && delay_s >= 0.0) {
            return Err(FlightError::Invalid(format!(
                "{what} must be finite and >= 0 s, got {delay_s}"
            )));
        }
        let steps = delay_s / dt_s;
        if steps > MAX_DELAY_STEPS as f64 {
            return Err(FlightError::Invalid(format!(
                "{what} = {delay_s} s is more than {MAX_DELAY_STEPS} steps of {dt_s} s"
            )));
        }
        // Snap to a whole step when within rounding of one, so that an exact
        // multiple of the step (0.063 s at 1 kHz) is a pure shift.
        let rounded = steps.round();
        let steps = if (steps - rounded).abs() < 1e-9 {
            rounded
        } else {
            steps
        };
        let whole = steps.floor() as usize;
        let frac = steps - whole as f64;
        Ok(Self {
            buf: vec![0.0; whole + 2],
            head: 0,
            whole,
            frac,
        })
    }

    /// Clears the line to zeros.
    pub fn reset(&mut self) {
        self.buf.iter_mut().for_each(|x| *x = 0.0);
        self.head = 0;
    }

    /// Pushes this step's input and returns the delayed value for this step.
    #[inline]
    pub fn push(&mut self, u: f64) -> f64 {
        let n = self.buf.len();
        self.buf[self.head] = u;
        let a = self.buf[(self.head + n - self.whole) % n];
        let y = if self.frac > 0.0 {
            let b = self.buf[(self.head + n - self.whole - 1) % n];
            (1.0 - self.frac) * a + self.frac * b
        } else {
            a
        };
        self.head = (self.head + 1) % n;
        y
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn whole_and_fractional_delays() {
        let mut d = DelayLine::new("d", 0.002, 0.001).unwrap();
        let y: Vec<f64> = [1.0, 2.0, 3.0, 4.0].iter().map(|&u| d.push(u)).collect();
        assert_eq!(y, vec![0.0, 0.0, 1.0, 2.0]);
        let mut d = DelayLine::new("d", 0.0015, 0.001).unwrap();
        let y: Vec<f64> = [1.0, 1.0, 1.0, 1.0].iter().map(|&u| d.push(u)).collect();
        // A unit step delayed by 1.5 steps: the step average of step 1 is 0.5.
        assert_eq!(y, vec![0.0, 0.5, 1.0, 1.0]);
        let mut d = DelayLine::new("d", 0.0, 0.001).unwrap();
        assert_eq!(d.push(3.0), 3.0);
        // 0.063 s at 1 kHz is exactly 63 steps even though 0.063/0.001 is not.
        let d = DelayLine::new("d", 0.063, 0.001).unwrap();
        assert_eq!((d.whole, d.frac), (63, 0.0));
        assert!(DelayLine::new("extra delay", -1.0, 0.001).is_err());
    }
}
