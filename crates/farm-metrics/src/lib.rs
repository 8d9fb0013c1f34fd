//! Metrics of floating wind farm runs, with no FMI and no physics in them: one definition of
//! when a platform *arrived* at its target and how well it held it afterwards, used by the
//! orchestrator's `summary.json`, its `reproduce` table and the controller's closed-loop tests.
//!
//! * **Time to target**: the time from the turbine's start (`start`, e.g. its start delay, or
//!   the instant its controller began to use the target) to the first sample at or after the
//!   start whose distance to the target is within the band (`|y - target| <= band`, 2 m in the
//!   paper).
//! * **RMSE after arrival**: the root mean square of `y - target` over that first sample and
//!   every later one, `sqrt(sum e^2 / n)`, summed in time order.
//!
//! [`arrival`] takes a whole series; [`Tracker`] computes the same thing one sample at a time
//! (for observers that do not keep the series). Both give bit-identical results.
//!
//! ```
//! let t = [0.0, 1.0, 2.0, 3.0, 4.0];
//! let y = [0.0, 40.0, 69.0, 71.0, 70.5];
//! let a = farm_metrics::arrival(&t, &y, 70.0, 2.0, 0.0).unwrap();
//! assert_eq!((a.index, a.time), (2, 2.0));
//! assert_eq!(a.rmse, ((1.0 + 1.0 + 0.25) / 3.0_f64).sqrt());
//! assert_eq!(a.max_error, 1.0);
//! // Measured from a start delay of 1 s:
//! assert_eq!(farm_metrics::arrival(&t, &y, 70.0, 2.0, 1.0).unwrap().time, 1.0);
//! // Never within 0.1 m:
//! assert!(farm_metrics::arrival(&t, &y, 70.0, 0.1, 0.0).is_none());
//! ```
#![forbid(unsafe_code)]

pub mod energy;

/// The paper's arrival band around a target \[m].
pub const ARRIVAL_BAND: f64 = 2.0;

/// When a platform arrived at its target, and how well it held it from then on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Arrival {
    /// Time from the start to the first sample within the band \[s].
    pub time: f64,
    /// Index of that sample in the series.
    pub index: usize,
    /// RMSE of `y - target` over that sample and every later one \[m].
    pub rmse: f64,
    /// Largest `|y - target|` over the same samples \[m].
    pub max_error: f64,
}

/// Time to target and RMSE after arrival of the series `y(t)` (see the crate documentation):
/// the first sample with `t >= start` and `|y - target| <= band`, and the RMSE of `y - target`
/// from that sample to the end. `None` when no sample at or after `start` is within the band
/// (NaN positions never are).
///
/// # Panics
/// When `t` and `y` have different lengths.
pub fn arrival(t: &[f64], y: &[f64], target: f64, band: f64, start: f64) -> Option<Arrival> {
    assert_eq!(t.len(), y.len(), "times and positions of different lengths");
    let mut tracker = Tracker::new(target, band, start);
    for (t, y) in t.iter().zip(y) {
        tracker.push(*t, *y);
    }
    tracker.arrival()
}

/// [`arrival`] one sample at a time: push the samples in time order, then ask for the
/// [`Arrival`] (at any point: it covers the samples pushed so far).
#[derive(Debug, Clone, PartialEq)]
pub struct Tracker {
    target: f64,
    band: f64,
    start: f64,
    /// Samples pushed.
    seen: usize,
    /// (time from the start, index) of the first sample within the band.
    arrived: Option<(f64, usize)>,
    sum_sq: f64,
    n_after: u64,
    max_error: f64,
}

impl Tracker {
    /// For a target \[m], a band \[m] around it and the start time \[s].
    pub fn new(target: f64, band: f64, start: f64) -> Self {
        Self {
            target,
            band,
            start,
            seen: 0,
            arrived: None,
            sum_sq: 0.0,
            n_after: 0,
            max_error: 0.0,
        }
    }

    /// The target this tracker measures against \[m].
    pub fn target(&self) -> f64 {
        self.target
    }

    /// The next sample: time \[s] and position \[m].
    pub fn push(&mut self, t: f64, y: f64) {
        let index = self.seen;
        self.seen += 1;
        let err = (y - self.target).abs();
        if self.arrived.is_none() && t >= self.start && err <= self.band {
            self.arrived = Some((t - self.start, index));
        }
        if self.arrived.is_some() {
            self.sum_sq += err * err;
            self.n_after += 1;
            self.max_error = self.max_error.max(err);
        }
    }

    /// The arrival over the samples pushed so far (`None`: not arrived).
    pub fn arrival(&self) -> Option<Arrival> {
        let (time, index) = self.arrived?;
        Some(Arrival {
            time,
            index,
            rmse: (self.sum_sq / self.n_after as f64).sqrt(),
            max_error: self.max_error,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn samples_before_the_start_do_not_count() {
        // In the band at t = 0 (before the start at 2 s), out at 2 s, in again at 3 s.
        let t = [0.0, 1.0, 2.0, 3.0];
        let y = [5.0, 5.0, 9.0, 6.0];
        let a = arrival(&t, &y, 5.0, 2.0, 2.0).unwrap();
        assert_eq!((a.index, a.time), (3, 1.0));
        assert_eq!(a.rmse, 1.0);
        let a = arrival(&t, &y, 5.0, 2.0, 0.0).unwrap();
        assert_eq!((a.index, a.time), (0, 0.0));
        assert_eq!(a.rmse, ((0.0 + 0.0 + 16.0 + 1.0) / 4.0_f64).sqrt());
        assert_eq!(a.max_error, 4.0);
    }

    #[test]
    fn the_band_edge_counts_and_nan_never_arrives() {
        assert_eq!(arrival(&[0.0], &[72.0], 70.0, 2.0, 0.0).unwrap().time, 0.0);
        assert!(arrival(&[0.0, 1.0], &[f64::NAN, 80.0], 70.0, 2.0, 0.0).is_none());
        assert!(arrival(&[], &[], 70.0, 2.0, 0.0).is_none());
        // A NaN after arrival makes the RMSE NaN: the run did not hold its target.
        let a = arrival(&[0.0, 1.0], &[70.0, f64::NAN], 70.0, 2.0, 0.0).unwrap();
        assert!(a.rmse.is_nan());
    }

    #[test]
    fn a_platform_at_its_target_from_the_start_has_time_and_rmse_zero() {
        let t: Vec<f64> = (0..10).map(f64::from).collect();
        let a = arrival(&t, &[3.5; 10], 3.5, 2.0, 0.0).unwrap();
        assert_eq!((a.time, a.rmse, a.max_error), (0.0, 0.0, 0.0));
    }

    #[test]
    #[should_panic(expected = "different lengths")]
    fn series_of_different_lengths_are_refused() {
        arrival(&[0.0, 1.0], &[0.0], 0.0, 2.0, 0.0);
    }

    proptest! {
        #[test]
        fn arrival_is_the_first_sample_in_the_band_after_the_start(
            y in proptest::collection::vec(-100.0..100.0f64, 0..60),
            target in -100.0..100.0f64,
            band in 0.0..30.0f64,
            start in -5.0..40.0f64,
        ) {
            let t: Vec<f64> = (0..y.len()).map(|k| 0.5 * k as f64).collect();
            let first = (0..y.len()).find(|&k| t[k] >= start && (y[k] - target).abs() <= band);
            let a = arrival(&t, &y, target, band, start);
            prop_assert_eq!(a.map(|a| a.index), first);
            if let (Some(a), Some(k)) = (a, first) {
                prop_assert_eq!(a.time, t[k] - start);
                let errs: Vec<f64> = y[k..].iter().map(|v| (v - target).abs()).collect();
                let mean_sq = errs.iter().map(|e| e * e).sum::<f64>() / errs.len() as f64;
                prop_assert_eq!(a.rmse, mean_sq.sqrt());
                prop_assert_eq!(a.max_error, errs.iter().cloned().fold(0.0, f64::max));
                prop_assert!(a.rmse <= a.max_error * (1.0 + 1e-12));
                prop_assert!(errs[0] <= band);
            }
        }

        #[test]
        fn the_tracker_agrees_with_the_function_at_every_prefix(
            y in proptest::collection::vec(-10.0..10.0f64, 1..40),
            band in 0.0..5.0f64,
        ) {
            let t: Vec<f64> = (0..y.len()).map(|k| k as f64).collect();
            let mut tracker = Tracker::new(1.0, band, 0.0);
            for k in 0..y.len() {
                tracker.push(t[k], y[k]);
                prop_assert_eq!(tracker.arrival(), arrival(&t[..=k], &y[..=k], 1.0, band, 0.0));
            }
        }
    }
}
