//! The free-stream estimator: what the farm controller reads from the turbines, the
//! free-stream speed and direction of one sample, and the mean and spread of the estimates.

use super::RealtimeFarmController;

/// What the farm controller reads from turbine `i` at a sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measurement {
    /// Platform position \[m].
    pub position: [f64; 2],
    /// Incident wind speed at the rotor [m/s].
    pub wind_speed: f64,
    /// Nacelle wind direction from the x axis, toward +y \[rad].
    pub wind_direction: f64,
}

impl RealtimeFarmController {
    /// The mean estimate over the last `span` seconds of the window: speed and direction, or
    /// none before the first sample.
    pub fn estimate(&self, span: f64) -> Option<(f64, f64)> {
        let &(t_last, _, _) = self.window.back()?;
        let (mut s, mut d, mut n) = (0.0, 0.0, 0.0);
        for w in self
            .window
            .iter()
            .rev()
            .take_while(|w| w.0 >= t_last - span)
        {
            s += w.1;
            d += w.2;
            n += 1.0;
        }
        Some((s / n, d / n))
    }

    /// Standard deviation of the free-stream speed estimates over the trigger window [m/s]:
    /// the turbulence and the gusts a layout must hold through.
    pub(super) fn speed_spread(&self) -> f64 {
        let n = self.window.len() as f64;
        if n < 2.0 {
            return 0.0;
        }
        let mean = self.window.iter().map(|w| w.1).sum::<f64>() / n;
        (self
            .window
            .iter()
            .map(|w| (w.1 - mean).powi(2))
            .sum::<f64>()
            / (n - 1.0))
            .sqrt()
    }
}

/// Free-stream speed and direction from one sample of measurements (see the module docs).
pub fn free_stream(measurements: &[Measurement], free_share: f64) -> (f64, f64) {
    let fastest = measurements
        .iter()
        .map(|m| m.wind_speed)
        .fold(0.0, f64::max);
    let (mut s, mut d, mut k) = (0.0, 0.0, 0.0);
    for m in measurements {
        if m.wind_speed >= free_share * fastest {
            s += m.wind_speed;
            d += m.wind_direction;
            k += 1.0;
        }
    }
    (s / k, d / k)
}
