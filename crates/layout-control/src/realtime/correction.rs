//! The model correction (calibration): each rotor's predicted winds scaled by its measured
//! mean incident speed over the model's.

use super::RealtimeFarmController;
use crate::LayoutError;

/// Bounds of a model correction factor.
pub const CORRECTION_BOUNDS: [f64; 2] = [0.8, 1.2];

impl RealtimeFarmController {
    /// The model corrections now (1 until the first calibration).
    pub fn correction(&self) -> &[f64] {
        &self.correction
    }

    /// An episode's result with the model corrections applied to its rotor winds.
    pub(super) fn corrected(&self, r: &crate::EpisodeResult) -> crate::EpisodeResult {
        let mut r = r.clone();
        for (i, c) in self.correction.iter().enumerate() {
            r.wind_normal[i] *= c;
            r.wind_speed[i] *= c;
        }
        r
    }

    /// Updates the model corrections from the trigger window, if every platform stood at its
    /// target throughout it and it spans at least `optimise_window`: the measured mean incident
    /// speed of each rotor over the model's, for the held yaws in the window's mean wind.
    pub(super) fn calibrate(&mut self) -> Result<bool, LayoutError> {
        let (Some(&first), Some(&last)) = (self.window.front(), self.window.back()) else {
            return Ok(false);
        };
        if last.0 - first.0 < self.settings.optimise_window.max(1.0)
            || !self.rotors.iter().all(|r| r.1)
        {
            return Ok(false);
        }
        let Some((speed, direction)) = self.estimate(self.settings.window) else {
            return Ok(false);
        };
        let episode = self.episode_in(speed, direction);
        let model = episode.run(&self.yaw)?;
        let k = self.rotors.len() as f64;
        for (i, c) in self.correction.iter_mut().enumerate() {
            let measured = self.rotors.iter().map(|r| r.0[i]).sum::<f64>() / k;
            if model.wind_speed[i] > 0.0 {
                *c = (measured / model.wind_speed[i])
                    .clamp(CORRECTION_BOUNDS[0], CORRECTION_BOUNDS[1]);
            }
        }
        self.calibrated_at = last.0;
        Ok(true)
    }
}
