//! Controller parameters (SI inside; the defaults are the paper's Table 1 and physics.md 7.2 item 9).

use crate::{ControlError, check_range};
use serde::{Deserialize, Serialize};

/// Which prediction model the MPC uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PredictionModelKind {
    /// The plant-consistent 5-state model `[x, y, v_x, v_y, w_r]` (physics.md 5.4 item 1).
    #[default]
    Reduced,
    /// The 15-state floating-turbine model of the paper (physics.md 5.1-5.3, small angles).
    Floating15,
}

/// All controller parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ControllerParams {
    /// Prediction model.
    pub model: PredictionModelKind,
    /// Sample time T_s [s].
    pub sample_time: f64,
    /// Prediction horizon N_p [samples].
    pub prediction_horizon: usize,
    /// Control horizon N_m [blocks] (move blocking: N_m blocks of growing length cover N_p).
    pub control_horizon: usize,
    /// Output weight on sway [1/m] (Q of eq 17).
    pub weight_y: f64,
    /// Output weight on generator speed [1/(rad/s)].
    pub weight_generator_speed: f64,
    /// Rate weight on pitch [1/(rad/s)] (R of eq 17).
    pub weight_pitch_rate: f64,
    /// Rate weight on yaw [1/(rad/s)].
    pub weight_yaw_rate: f64,
    /// Input weight on pitch deviation from the target trim [1/rad] (S of eq 17).
    pub weight_pitch: f64,
    /// Input weight on yaw deviation from the target trim [1/rad].
    pub weight_yaw: f64,
    /// Penalty on the soft-constraint slack (quadratic) [1/unit^2].
    pub slack_weight: f64,
    /// Pitch limits [rad] (Table 1: -30..0 deg).
    pub pitch_min: f64,
    /// Upper pitch limit [rad] (0: never switch to pitch-to-feather).
    pub pitch_max: f64,
    /// Pitch rate limit [rad/s] (8 deg/s).
    pub pitch_rate_max: f64,
    /// Yaw limit magnitude [rad] (60 deg).
    pub yaw_max: f64,
    /// Yaw rate limit [rad/s] (0.3 deg/s).
    pub yaw_rate_max: f64,
    /// Largest planned yaw excursion beyond the target trim yaw [rad] (8 deg): large yaw costs
    /// rotor-normal wind (cos^3) that the linear prediction does not see, so the plan may
    /// overshoot the trim only this much.
    pub yaw_excursion_max: f64,
    /// Generator torque limit [N m] (47,402.9).
    pub torque_max: f64,
    /// Generator torque rate limit [N m/s] (15,000).
    pub torque_rate_max: f64,
    /// Generator speed limits [rad/s] (669.3..1173.7 rpm).
    pub generator_speed_min: f64,
    /// Upper generator speed limit [rad/s].
    pub generator_speed_max: f64,
    /// Generator speed reference [rad/s] (1130 rpm: 3.7 % below the upper limit, so turbulence
    /// does not push the speed over it while tracking).
    pub generator_speed_ref: f64,
    /// Relative margin the QP keeps inside the generator-speed range (0.03: the planned speed
    /// stays within 689-1138 rpm, so gusts between samples do not leave 669.3-1173.7 rpm).
    pub speed_margin: f64,
    /// Surge offset limits from neutral [m] (0..95, physics.md 7.2 item 10).
    pub surge_min: f64,
    /// Upper surge offset limit [m].
    pub surge_max: f64,
    /// Largest |sway offset| accepted as a target [m]; farther targets are clipped.
    pub sway_max: f64,
    /// Yaw at the target trim may not exceed this [rad] (reachability).
    pub trim_yaw_max: f64,
    /// Start delay [s]: until then the turbine holds its initial position (paper: 500 s for
    /// turbine 3 in scenario 1).
    pub start_delay: f64,
    /// Linearisation points between the initial and target positions (>= 2: both ends).
    pub schedule_points: usize,
    /// Rebuild the schedule when the filtered wind drifts by more than this [m/s].
    pub reschedule_wind: f64,
    /// Time constant of the wind low-pass used for scheduling and available power [s].
    pub wind_filter_time: f64,
    /// Consecutive invalid measurements tolerated (plan held) before an error.
    pub max_invalid_samples: usize,
    /// Samples the last plan is followed after a failed QP before the safe trim input.
    pub fallback_hold: usize,
    /// Clarabel iteration limit.
    pub max_iterations: u32,
    /// Clarabel gap/feasibility tolerance.
    pub tolerance: f64,
}

impl Default for ControllerParams {
    fn default() -> Self {
        let rpm = std::f64::consts::TAU / 60.0;
        Self {
            model: PredictionModelKind::Reduced,
            sample_time: 1.0,
            prediction_horizon: 150,
            control_horizon: 6,
            weight_y: 1.0,
            weight_generator_speed: 1.0 / (2.5 * rpm),
            weight_pitch_rate: 1.0 / 2f64.to_radians(),
            weight_yaw_rate: 1.0 / 0.1f64.to_radians(),
            weight_pitch: 1.0 / 5f64.to_radians(),
            weight_yaw: 1.0 / 5f64.to_radians(),
            slack_weight: 1.0e4,
            pitch_min: (-30f64).to_radians(),
            pitch_max: 0.0,
            pitch_rate_max: 8f64.to_radians(),
            yaw_max: 60f64.to_radians(),
            yaw_rate_max: 0.3f64.to_radians(),
            yaw_excursion_max: 8f64.to_radians(),
            torque_max: 47_402.91,
            torque_rate_max: 15_000.0,
            generator_speed_min: 669.3 * rpm,
            generator_speed_max: 1173.7 * rpm,
            generator_speed_ref: 1130.0 * rpm,
            speed_margin: 0.03,
            surge_min: 0.0,
            surge_max: 95.0,
            sway_max: 150.0,
            trim_yaw_max: 30f64.to_radians(),
            start_delay: 0.0,
            schedule_points: 4,
            reschedule_wind: 0.75,
            wind_filter_time: 30.0,
            max_invalid_samples: 3,
            fallback_hold: 10,
            max_iterations: 60,
            tolerance: 1e-5,
        }
    }
}

impl ControllerParams {
    /// Checks every parameter; the error names it, its value and the limit.
    ///
    /// # Errors
    /// [`ControlError::Parameter`].
    pub fn validate(&self) -> Result<(), ControlError> {
        check_range("sample_time", self.sample_time, 0.05, 10.0, "s")?;
        check_range(
            "prediction_horizon",
            self.prediction_horizon as f64,
            2.0,
            2000.0,
            "samples",
        )?;
        check_range(
            "control_horizon",
            self.control_horizon as f64,
            1.0,
            self.prediction_horizon as f64,
            "blocks",
        )?;
        for (n, v) in [
            ("weight_y", self.weight_y),
            ("weight_generator_speed", self.weight_generator_speed),
            ("weight_pitch_rate", self.weight_pitch_rate),
            ("weight_yaw_rate", self.weight_yaw_rate),
            ("weight_pitch", self.weight_pitch),
            ("weight_yaw", self.weight_yaw),
        ] {
            check_range(n, v, 0.0, 1e8, "")?;
        }
        if self.weight_y == 0.0 {
            return Err(ControlError::Parameter(
                "weight_y = 0: the position would not be tracked (need > 0)".into(),
            ));
        }
        check_range("slack_weight", self.slack_weight, 1e-3, 1e12, "")?;
        check_range(
            "pitch_min",
            self.pitch_min,
            (-30.0f64).to_radians(),
            0.0,
            "rad",
        )?;
        check_range(
            "pitch_max",
            self.pitch_max,
            self.pitch_min,
            30f64.to_radians(),
            "rad",
        )?;
        check_range("pitch_rate_max", self.pitch_rate_max, 1e-4, 1.0, "rad/s")?;
        check_range(
            "yaw_max",
            self.yaw_max,
            1e-3,
            std::f64::consts::FRAC_PI_2,
            "rad",
        )?;
        check_range("yaw_rate_max", self.yaw_rate_max, 1e-5, 0.2, "rad/s")?;
        check_range(
            "yaw_excursion_max",
            self.yaw_excursion_max,
            1e-3,
            self.yaw_max,
            "rad",
        )?;
        check_range("torque_max", self.torque_max, 1.0, 1e6, "N.m")?;
        check_range("torque_rate_max", self.torque_rate_max, 1.0, 1e7, "N.m/s")?;
        check_range(
            "generator_speed_min",
            self.generator_speed_min,
            0.0,
            self.generator_speed_max,
            "rad/s",
        )?;
        check_range(
            "generator_speed_max",
            self.generator_speed_max,
            1.0,
            1000.0,
            "rad/s",
        )?;
        check_range(
            "generator_speed_ref",
            self.generator_speed_ref,
            self.generator_speed_min,
            self.generator_speed_max,
            "rad/s",
        )?;
        check_range(
            "surge_max",
            self.surge_max,
            self.surge_min + 1.0,
            500.0,
            "m",
        )?;
        check_range("sway_max", self.sway_max, 1.0, 500.0, "m")?;
        check_range("trim_yaw_max", self.trim_yaw_max, 1e-3, self.yaw_max, "rad")?;
        check_range("start_delay", self.start_delay, 0.0, 1e6, "s")?;
        check_range(
            "schedule_points",
            self.schedule_points as f64,
            2.0,
            20.0,
            "",
        )?;
        check_range("reschedule_wind", self.reschedule_wind, 0.01, 10.0, "m/s")?;
        check_range("wind_filter_time", self.wind_filter_time, 0.0, 3600.0, "s")?;
        check_range(
            "max_invalid_samples",
            self.max_invalid_samples as f64,
            0.0,
            1000.0,
            "",
        )?;
        check_range(
            "max_iterations",
            f64::from(self.max_iterations),
            5.0,
            1000.0,
            "",
        )?;
        check_range("tolerance", self.tolerance, 1e-12, 1e-2, "")?;
        Ok(())
    }

    /// Block lengths of the move blocking: `control_horizon` blocks of growing length summing to
    /// `prediction_horizon` (short blocks first, where the plan matters most).
    pub fn blocks(&self) -> Vec<usize> {
        let (np, nm) = (
            self.prediction_horizon,
            self.control_horizon.min(self.prediction_horizon),
        );
        // Lengths proportional to a geometric sequence, each at least 1.
        let ratio: f64 = if nm > 1 {
            (np as f64 / nm as f64)
                .powf(1.0 / (nm as f64 - 1.0))
                .max(1.0)
        } else {
            1.0
        };
        let raw: Vec<f64> = (0..nm).map(|j| ratio.powi(j as i32)).collect();
        let total: f64 = raw.iter().sum();
        let mut lens: Vec<usize> = raw
            .iter()
            .map(|r| ((r / total) * np as f64).floor().max(1.0) as usize)
            .collect();
        let mut sum: usize = lens.iter().sum();
        let mut j = nm - 1;
        while sum < np {
            lens[j] += 1;
            sum += 1;
            j = if j == 0 { nm - 1 } else { j - 1 };
        }
        while sum > np {
            let k = lens.iter().rposition(|l| *l > 1).expect("np >= nm");
            lens[k] -= 1;
            sum -= 1;
        }
        lens
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blocks_cover_the_horizon() {
        for (np, nm) in [(150, 10), (20, 5), (10, 10), (7, 1), (2000, 20)] {
            let p = ControllerParams {
                prediction_horizon: np,
                control_horizon: nm,
                ..Default::default()
            };
            let b = p.blocks();
            assert_eq!(b.len(), nm);
            assert_eq!(b.iter().sum::<usize>(), np);
            assert!(b.iter().all(|l| *l >= 1));
            assert!(b.windows(2).all(|w| w[0] <= w[1] + 1), "{b:?}");
        }
    }

    #[test]
    fn nonsense_is_rejected_with_the_limit() {
        let p = ControllerParams {
            control_horizon: 200,
            ..Default::default()
        };
        let e = p.validate().unwrap_err().to_string();
        assert!(
            e.contains("control_horizon = 200") && e.contains("150"),
            "{e}"
        );
        let p = ControllerParams {
            weight_y: -1.0,
            ..Default::default()
        };
        assert!(p.validate().unwrap_err().to_string().contains("weight_y"));
        assert!(ControllerParams::default().validate().is_ok());
    }
}
