//! The sample clock of a sampled-data FMU: samples at `start + k T`, run by the
//! `fmi2DoStep(t, h)` whose interval `[t, t + h)` holds them. Outputs are discrete and hold
//! between samples, so they are right for any communication step.
//!
//! Two guards found by fuzzing the controller FMU's C functions:
//! * a master that skips time (`t` beyond the last step's end) gets the samples from `t` on;
//!   the skipped ones are not run late, all at once;
//! * beyond 2^53 sample periods consecutive sample times round to the same double, and a loop
//!   over them never ends: such a time is refused.

use crate::ModelError;

/// Sample instants `start + k period` (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SampleClock {
    start: f64,
    period: f64,
    next: u64,
}

impl SampleClock {
    /// A clock with its first sample at `start` \[s].
    pub fn new(start: f64, period: f64) -> Self {
        Self {
            start,
            period,
            next: 0,
        }
    }

    /// The sample period \[s].
    pub fn period(&self) -> f64 {
        self.period
    }

    /// The samples of the step `[t, t + h)`; at most `max_samples` of them.
    ///
    /// # Errors
    /// A step spanning more than `max_samples` periods, named with the period and the limit.
    pub fn step(
        &mut self,
        t: f64,
        h: f64,
        max_samples: f64,
    ) -> Result<StepSamples<'_>, ModelError> {
        let ts = self.period;
        let samples = h / ts;
        if samples > max_samples {
            return Err(ModelError::error(format!(
                "communication step h = {h} s spans {samples:.0} samples (sample_time = {ts} s), above the limit of {max_samples} per step"
            )));
        }
        let first = ((t - self.start) / ts - 1e-9).ceil();
        if first.is_finite() && first > self.next as f64 {
            self.next = first as u64;
        }
        Ok(StepSamples {
            clock: self,
            end: t + h,
            previous: f64::NEG_INFINITY,
        })
    }
}

/// The sample instants of one step, in order ([`SampleClock::step`]).
#[derive(Debug)]
pub struct StepSamples<'a> {
    clock: &'a mut SampleClock,
    end: f64,
    previous: f64,
}

impl StepSamples<'_> {
    /// The next sample instant in the step, or none; the clock counts it as taken.
    ///
    /// # Errors
    /// A time so large that consecutive samples round to the same double.
    pub fn next_sample(&mut self) -> Result<Option<f64>, ModelError> {
        let c = &mut *self.clock;
        let s = c.start + c.next as f64 * c.period;
        // Sample instants in [t, t + h), with float noise in t and h tolerated.
        if s >= self.end - 1e-9 * c.period.max(1.0) {
            return Ok(None);
        }
        if s <= self.previous {
            return Err(ModelError::error(format!(
                "t = {s} s: time too large for sample_time = {} s (consecutive samples round to the same time)",
                c.period
            )));
        }
        self.previous = s;
        c.next += 1;
        Ok(Some(s))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn all(c: &mut SampleClock, t: f64, h: f64) -> Vec<f64> {
        let mut s = c.step(t, h, 3600.0).unwrap();
        let mut out = Vec::new();
        while let Some(x) = s.next_sample().unwrap() {
            out.push(x);
        }
        out
    }

    #[test]
    fn samples_fall_in_their_steps_for_any_step() {
        let mut c = SampleClock::new(0.0, 1.0);
        assert_eq!(all(&mut c, 0.0, 0.4), vec![0.0]);
        assert_eq!(all(&mut c, 0.4, 0.4), Vec::<f64>::new());
        assert_eq!(all(&mut c, 0.8, 2.2), vec![1.0, 2.0]);
        // Float noise in t + h: 3 - 1e-12 still ends before the sample at 3.
        assert_eq!(all(&mut c, 3.0 - 1e-12, 1.0), vec![3.0]);
    }

    #[test]
    fn skipped_time_is_not_run_late_and_huge_times_are_refused() {
        let mut c = SampleClock::new(0.0, 1.0);
        assert_eq!(all(&mut c, 0.0, 1.0), vec![0.0]);
        assert_eq!(all(&mut c, 100.0, 2.0), vec![100.0, 101.0]);
        let e = c.step(0.0, 1e6, 3600.0).unwrap_err();
        assert!(e.message().contains("above the limit of 3600"), "{e}");
        let mut c = SampleClock::new(1e17, 1.0);
        let mut s = c.step(1e17, 100.0, 3600.0).unwrap();
        assert_eq!(s.next_sample().unwrap(), Some(1e17));
        assert!(
            s.next_sample()
                .unwrap_err()
                .message()
                .contains("time too large")
        );
    }
}
