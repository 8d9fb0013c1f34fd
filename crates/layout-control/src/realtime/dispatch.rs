//! The dispatch of the power targets: the provisional one before the first optimisation,
//! and scenario 2's split of the demand by the measured capacities between optimisations.

use super::RealtimeFarmController;
use crate::{LayoutError, Objective};

/// Seconds between two dispatches of the demand from the measured capacities (scenario 2).
pub const DISPATCH_INTERVAL: f64 = 60.0;

impl RealtimeFarmController {
    /// Power targets of the unyawed layout for a first estimate, until the first optimisation.
    pub(super) fn provisional_dispatch(
        &mut self,
        speed: f64,
        direction: f64,
    ) -> Result<(), LayoutError> {
        let episode = self.episode_in(speed, direction);
        let unyawed = episode.run(&vec![0.0; self.yaw.len()])?;
        self.power_targets = self.objective.dispatch(&unyawed);
        Ok(())
    }

    /// Scenario 2, between optimisations: the demand split in proportion to the capacities the
    /// rotors show, once every platform has stood at its target for `optimise_window`. A
    /// rotor's capacity is [`crate::objective::PowerModel::available`] at its measured mean
    /// incident speed of that span times the model's rotor-normal share for the held layout.
    /// Capacities from the model alone leave a rotor it overrates short of its share while
    /// the others hold back.
    pub(super) fn measured_dispatch(&mut self, t: f64) -> Result<(), LayoutError> {
        let Objective::PowerTracking { demand, power } = self.objective else {
            return Ok(());
        };
        let span = self.settings.optimise_window.max(1.0);
        let Some(&(t_last, _, _)) = self.window.back() else {
            return Ok(());
        };
        if self.window.front().is_none_or(|w| w.0 > t_last - span) {
            return Ok(());
        }
        let recent: Vec<&(Vec<f64>, bool)> = self
            .window
            .iter()
            .zip(&self.rotors)
            .filter(|(w, _)| w.0 > t_last - span)
            .map(|(_, r)| r)
            .collect();
        if recent.is_empty() || !recent.iter().all(|r| r.1) {
            return Ok(());
        }
        let Some((speed, direction)) = self.estimate(span) else {
            return Ok(());
        };
        let episode = self.episode_in(speed, direction);
        let held = episode.run(&self.yaw)?;
        let k = recent.len() as f64;
        let capacity: Vec<f64> = (0..self.yaw.len())
            .map(|i| {
                let measured = recent.iter().map(|r| r.0[i]).sum::<f64>() / k;
                let normal = if held.wind_speed[i] > 0.0 {
                    held.wind_normal[i] / held.wind_speed[i]
                } else {
                    1.0
                };
                power.available(measured * normal)
            })
            .collect();
        let total: f64 = capacity.iter().sum();
        if total > 0.0 {
            self.power_targets = capacity.iter().map(|c| c * demand / total).collect();
        }
        self.dispatched_at = t;
        Ok(())
    }
}
