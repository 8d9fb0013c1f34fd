//! The re-optimisation trigger: when the wind has moved from the last optimisation's, and
//! when it has stopped changing.

use super::RealtimeFarmController;

impl RealtimeFarmController {
    /// The wind an optimisation at `t` is due for (the mean estimate of the last
    /// `optimise_window`), if one is due: the first once the estimates span
    /// `optimise_window`, later ones when the trigger has fired (the mean over `window`,
    /// `mean_speed` and `mean_direction`, has moved) and the wind is steady or the trigger has
    /// waited `window`. `first_time` is the time of the first sample.
    pub(super) fn due(
        &mut self,
        t: f64,
        first_time: f64,
        mean_speed: f64,
        mean_direction: f64,
    ) -> Option<(f64, f64)> {
        match self.basis {
            None => (t - first_time >= self.settings.optimise_window)
                .then(|| self.estimate(self.settings.optimise_window))
                .flatten(),
            Some((s0, d0)) => {
                let moved = (mean_direction - d0).abs() > self.settings.direction_trigger
                    || (mean_speed - s0).abs() > self.settings.speed_trigger;
                let rested = t - self.last_time >= self.settings.min_interval;
                let fired = self.settings.reoptimise && moved && rested;
                if !fired {
                    self.fired_at = None;
                }
                let waited = t - *self.fired_at.get_or_insert(t) >= self.settings.window;
                (fired && (self.steady() || waited))
                    .then(|| self.estimate(self.settings.optimise_window))
                    .flatten()
            }
        }
    }

    /// The wind has stopped changing: the mean estimate of the last `optimise_window` is within
    /// half the triggers of the one of the `optimise_window` before it (true while the window
    /// holds less than both).
    pub(super) fn steady(&self) -> bool {
        let span = self.settings.optimise_window;
        let Some(&(t_last, _, _)) = self.window.back() else {
            return true;
        };
        let mean = |a: f64, b: f64| {
            let (mut s, mut d, mut n) = (0.0, 0.0, 0.0);
            for w in self.window.iter().filter(|w| w.0 > a && w.0 <= b) {
                s += w.1;
                d += w.2;
                n += 1.0;
            }
            (n > 0.0).then(|| (s / n, d / n))
        };
        if span <= 0.0
            || self
                .window
                .front()
                .is_none_or(|w| w.0 > t_last - 2.0 * span)
        {
            return true;
        }
        match (
            mean(t_last - span, t_last),
            mean(t_last - 2.0 * span, t_last - span),
        ) {
            (Some((s1, d1)), Some((s0, d0))) => {
                (d1 - d0).abs() <= 0.5 * self.settings.direction_trigger
                    && (s1 - s0).abs() <= 0.5 * self.settings.speed_trigger
            }
            _ => true,
        }
    }
}
