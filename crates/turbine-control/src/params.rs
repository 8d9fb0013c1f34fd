//! Controller parameters (SI inside; the defaults are the paper's Table 1 and docs/controller.md §13).

use crate::{ControlError, check_range};
use plant_model::Bounds;
use plant_model::TurbineType;
use serde::{Deserialize, Serialize};

/// Which prediction model the MPC uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PredictionModelKind {
    /// The plant-consistent 5-state model `[x, y, v_x, v_y, w_r]` (docs/controller.md §2.2).
    #[default]
    Reduced,
    /// The 15-state floating-turbine model of the paper (docs/controller.md §2.3, small angles).
    Floating15,
}

impl PredictionModelKind {
    /// Every model.
    pub const ALL: [PredictionModelKind; 2] = [Self::Reduced, Self::Floating15];

    /// The model's name (as in serde and on command lines).
    pub fn name(self) -> &'static str {
        match self {
            Self::Reduced => "reduced",
            Self::Floating15 => "floating15",
        }
    }
}

impl std::str::FromStr for PredictionModelKind {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        Self::ALL
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| {
                let known: Vec<&str> = Self::ALL.iter().map(|m| m.name()).collect();
                format!(
                    "unknown prediction model '{s}' (known: {})",
                    known.join(", ")
                )
            })
    }
}

/// All controller parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ControllerParams {
    /// Prediction model.
    pub model: PredictionModelKind,
    /// Sample time T_s \[s].
    pub sample_time: f64,
    /// Prediction horizon N_p \[samples].
    pub prediction_horizon: usize,
    /// Control horizon N_m \[blocks] (move blocking: N_m blocks of growing length cover N_p).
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
    /// Pitch limits \[rad] (Table 1: -30..0 deg).
    pub pitch_min: f64,
    /// Upper pitch limit \[rad] (0: never switch to pitch-to-feather).
    pub pitch_max: f64,
    /// Pitch rate limit [rad/s] (8 deg/s).
    pub pitch_rate_max: f64,
    /// Yaw limit magnitude \[rad] (60 deg).
    pub yaw_max: f64,
    /// Yaw rate limit [rad/s] (0.3 deg/s).
    pub yaw_rate_max: f64,
    /// Largest planned yaw excursion beyond the target trim yaw \[rad] (8 deg): large yaw costs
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
    /// Surge offset limits from neutral \[m] (0..95, docs/deviations.md D25).
    pub surge_min: f64,
    /// Upper surge offset limit \[m].
    pub surge_max: f64,
    /// Largest |sway offset| accepted as a target \[m]; farther targets are clipped.
    pub sway_max: f64,
    /// Yaw at the target trim may not exceed this \[rad] (reachability).
    pub trim_yaw_max: f64,
    /// Start delay \[s]: until then the turbine holds its initial position (paper: 500 s for
    /// turbine 3 in scenario 1).
    pub start_delay: f64,
    /// Rated electrical power \[W]: a power target above it is clipped to it (and reported).
    pub rated_power: f64,
    /// Linearisation points between the initial and target positions (>= 2: both ends).
    pub schedule_points: usize,
    /// Rebuild the schedule when the filtered wind drifts by more than this [m/s].
    pub reschedule_wind: f64,
    /// Time constant of the wind low-pass used for scheduling and available power \[s].
    pub wind_filter_time: f64,
    /// Consecutive invalid measurements tolerated (plan held) before an error.
    pub max_invalid_samples: usize,
    /// Samples between a command's computation and its effect on the plant (0: at once, as
    /// under a controllers-first Gauss-Seidel master; 1: one sample later, as under a Jacobi
    /// master). With 1 the estimator's time update and the MPC's initial state use the command
    /// the plant is still applying, and the torque law uses the predicted generator speed.
    pub command_delay: usize,
    /// The speed guard (docs/controller.md §11.2): the pitch is moved, within its rate limit,
    /// when the rotor speed predicted over the coming interval would leave the band the MPC
    /// plans in.
    pub speed_guard: bool,
    /// Cut-out: above this mean wind over `cut_out_window` the turbine stops repositioning and
    /// slows its rotor (pitch to `pitch_min`, torque to 0, both at their Table 1 rates, nacelle
    /// to the wind) [m/s] (25).
    pub cut_out_speed: f64,
    /// Resume normal operation when the mean wind falls below this [m/s] (20).
    pub cut_in_speed: f64,
    /// Below this low-passed wind the turbine parks (the turbine type's cut-in) \[m/s].
    pub idle_wind_speed: f64,
    /// Above this low-passed wind a parked turbine starts up (above `idle_wind_speed`) \[m/s].
    pub start_wind_speed: f64,
    /// Averaging window of the cut-out decision \[s] (600: the 10-min mean).
    pub cut_out_window: f64,
    /// Samples the last plan is followed after a failed QP before the safe trim input.
    pub fallback_hold: usize,
    /// Clarabel iteration limit.
    pub max_iterations: u32,
    /// Clarabel gap/feasibility tolerance.
    pub tolerance: f64,
    /// Before Clarabel, solve the QP with the last solution's binding rows as equalities (then
    /// with the slack's bound alone); a candidate that meets the KKT conditions is the QP's exact
    /// minimiser and Clarabel is not called (controller.md §6.4). Off: Clarabel every sample.
    pub qp_shortcut: bool,
}

impl Default for ControllerParams {
    fn default() -> Self {
        Self::of(TurbineType::nrel_5mw_oc4())
    }
}

impl ControllerParams {
    /// The controller of a turbine type: its limits (the paper's Table 1 for the NREL 5-MW),
    /// generator-speed range and rated power, with the tuning of docs/controller.md §13.
    pub fn of(t: &TurbineType) -> Self {
        let rpm = plant_model::reference::RPM;
        let l = &t.limits;
        let o = &t.operation;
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
            pitch_min: l.pitch_min,
            pitch_max: l.pitch_max,
            pitch_rate_max: l.pitch_rate_max,
            yaw_max: l.yaw_max,
            yaw_rate_max: l.yaw_rate_max,
            yaw_excursion_max: 8f64.to_radians(),
            torque_max: l.torque_max,
            torque_rate_max: l.torque_rate_max,
            generator_speed_min: o.generator_speed_min(),
            generator_speed_max: o.generator_speed_max(),
            generator_speed_ref: o.generator_speed_ref(),
            speed_margin: 0.03,
            surge_min: 0.0,
            surge_max: 95.0,
            sway_max: 150.0,
            trim_yaw_max: 30f64.to_radians(),
            start_delay: 0.0,
            rated_power: o.rated_power,
            schedule_points: 4,
            reschedule_wind: 0.75,
            wind_filter_time: 30.0,
            max_invalid_samples: 3,
            command_delay: 0,
            speed_guard: true,
            cut_out_speed: o.cut_out_speed,
            cut_in_speed: 20.0,
            idle_wind_speed: o.cut_in_speed,
            start_wind_speed: o.cut_in_speed + 0.5,
            cut_out_window: 600.0,
            fallback_hold: 10,
            max_iterations: 60,
            tolerance: 1e-5,
            qp_shortcut: true,
        }
    }
}

/// The static ranges of the parameters an FMU exposes (the validator checks these, and the
/// dependent limits on top; the FMU table declares them).
impl ControllerParams {
    /// Range of `sample_time`.
    pub const SAMPLE_TIME: Bounds = Bounds::new("sample_time", 0.05, 10.0, "s");
    /// Range of `prediction_horizon`.
    pub const PREDICTION_HORIZON: Bounds =
        Bounds::new("prediction_horizon", 2.0, 2000.0, "samples");
    /// Range of `control_horizon` (and at most `prediction_horizon`).
    pub const CONTROL_HORIZON: Bounds = Bounds::new("control_horizon", 1.0, 2000.0, "blocks");
    /// Range of `weight_y`.
    pub const WEIGHT_Y: Bounds = Bounds::new("weight_y", 0.0, 1e8, "1/m");
    /// Range of `weight_generator_speed`.
    pub const WEIGHT_GENERATOR_SPEED: Bounds =
        Bounds::new("weight_generator_speed", 0.0, 1e8, "s/rad");
    /// Range of `weight_pitch_rate`.
    pub const WEIGHT_PITCH_RATE: Bounds = Bounds::new("weight_pitch_rate", 0.0, 1e8, "s/rad");
    /// Range of `weight_yaw_rate`.
    pub const WEIGHT_YAW_RATE: Bounds = Bounds::new("weight_yaw_rate", 0.0, 1e8, "s/rad");
    /// Range of `weight_pitch`.
    pub const WEIGHT_PITCH: Bounds = Bounds::new("weight_pitch", 0.0, 1e8, "1/rad");
    /// Range of `weight_yaw`.
    pub const WEIGHT_YAW: Bounds = Bounds::new("weight_yaw", 0.0, 1e8, "1/rad");
    /// Range of `pitch_min` (Table 1: -30 deg).
    pub const PITCH_MIN: Bounds = Bounds::new("pitch_min", -30.0 * DEG, 0.0, "rad");
    /// Range of `pitch_max` (and at least `pitch_min`).
    pub const PITCH_MAX: Bounds = Bounds::new("pitch_max", -30.0 * DEG, 30.0 * DEG, "rad");
    /// Range of `pitch_rate_max`.
    pub const PITCH_RATE_MAX: Bounds = Bounds::new("pitch_rate_max", 1e-4, 1.0, "rad/s");
    /// Range of `yaw_max`.
    pub const YAW_MAX: Bounds = Bounds::new("yaw_max", 1e-3, std::f64::consts::FRAC_PI_2, "rad");
    /// Range of `yaw_rate_max`.
    pub const YAW_RATE_MAX: Bounds = Bounds::new("yaw_rate_max", 1e-5, 0.2, "rad/s");
    /// Range of `yaw_excursion_max` (and at most `yaw_max`).
    pub const YAW_EXCURSION_MAX: Bounds = Bounds::new(
        "yaw_excursion_max",
        1e-3,
        std::f64::consts::FRAC_PI_2,
        "rad",
    );
    /// Range of `torque_max`.
    pub const TORQUE_MAX: Bounds = Bounds::new("torque_max", 1.0, 1e6, "N.m");
    /// Range of `torque_rate_max`.
    pub const TORQUE_RATE_MAX: Bounds = Bounds::new("torque_rate_max", 1.0, 1e7, "N.m/s");
    /// Range of `generator_speed_min` (and at most `generator_speed_max`).
    pub const GENERATOR_SPEED_MIN: Bounds =
        Bounds::new("generator_speed_min", 0.0, 1000.0, "rad/s");
    /// Range of `generator_speed_max`.
    pub const GENERATOR_SPEED_MAX: Bounds =
        Bounds::new("generator_speed_max", 1.0, 1000.0, "rad/s");
    /// Range of `generator_speed_ref` (and inside the speed range).
    pub const GENERATOR_SPEED_REF: Bounds =
        Bounds::new("generator_speed_ref", 0.0, 1000.0, "rad/s");
    /// Range of `surge_min`.
    pub const SURGE_MIN: Bounds = Bounds::new("surge_min", -500.0, 500.0, "m");
    /// Range of `surge_max` (and at least `surge_min` + 1 m).
    pub const SURGE_MAX: Bounds = Bounds::new("surge_max", -500.0, 500.0, "m");
    /// Range of `start_delay`.
    pub const START_DELAY: Bounds = Bounds::new("start_delay", 0.0, 1e6, "s");
    /// Range of `rated_power`.
    pub const RATED_POWER: Bounds = Bounds::new("rated_power", 1e5, 1e8, "W");
    /// Range of `schedule_points`.
    pub const SCHEDULE_POINTS: Bounds = Bounds::new("schedule_points", 2.0, 20.0, "-");
    /// Range of `max_invalid_samples`.
    pub const MAX_INVALID_SAMPLES: Bounds = Bounds::new("max_invalid_samples", 0.0, 1000.0, "-");
    /// Range of `cut_out_speed`.
    pub const CUT_OUT_SPEED: Bounds = Bounds::new("cut_out_speed", 1.0, 100.0, "m/s");
    /// Range of `cut_in_speed` (and below `cut_out_speed`).
    pub const CUT_IN_SPEED: Bounds = Bounds::new("cut_in_speed", 0.5, 100.0, "m/s");
    /// Range of `idle_wind_speed` (and below `start_wind_speed`).
    pub const IDLE_WIND_SPEED: Bounds = Bounds::new("idle_wind_speed", 0.0, 20.0, "m/s");
    /// Range of `start_wind_speed` (and below `cut_in_speed`).
    pub const START_WIND_SPEED: Bounds = Bounds::new("start_wind_speed", 0.0, 25.0, "m/s");
    /// Range of `cut_out_window`.
    pub const CUT_OUT_WINDOW: Bounds = Bounds::new("cut_out_window", 1.0, 86_400.0, "s");
    /// Range of `command_delay`.
    pub const COMMAND_DELAY: Bounds = Bounds::new("command_delay", 0.0, 1.0, "samples");
}

/// One degree in radians (as `f64::to_radians` computes it).
const DEG: f64 = std::f64::consts::PI / 180.0;

impl ControllerParams {
    /// Checks every parameter; the error names it, its value and the limit.
    ///
    /// # Errors
    /// [`ControlError::Parameter`].
    pub fn validate(&self) -> Result<(), ControlError> {
        let check = |b: Bounds, v: f64| {
            b.check(v)
                .map_err(|e| ControlError::Parameter(e.to_string()))
        };
        // Limits that depend on another parameter, checked after the static range.
        let within = |b: Bounds, v: f64, lo: f64, hi: f64| {
            check(b, v)?;
            check_range(b.name, v, lo, hi, b.unit)
        };
        check(Self::SAMPLE_TIME, self.sample_time)?;
        check(Self::PREDICTION_HORIZON, self.prediction_horizon as f64)?;
        within(
            Self::CONTROL_HORIZON,
            self.control_horizon as f64,
            Self::CONTROL_HORIZON.min,
            self.prediction_horizon as f64,
        )?;
        for (b, v) in [
            (Self::WEIGHT_Y, self.weight_y),
            (Self::WEIGHT_GENERATOR_SPEED, self.weight_generator_speed),
            (Self::WEIGHT_PITCH_RATE, self.weight_pitch_rate),
            (Self::WEIGHT_YAW_RATE, self.weight_yaw_rate),
            (Self::WEIGHT_PITCH, self.weight_pitch),
            (Self::WEIGHT_YAW, self.weight_yaw),
        ] {
            check(b, v)?;
        }
        if self.weight_y == 0.0 {
            return Err(ControlError::Parameter(
                "weight_y = 0: the position would not be tracked (need > 0)".into(),
            ));
        }
        check_range("slack_weight", self.slack_weight, 1e-3, 1e12, "")?;
        check(Self::PITCH_MIN, self.pitch_min)?;
        within(
            Self::PITCH_MAX,
            self.pitch_max,
            self.pitch_min,
            Self::PITCH_MAX.max,
        )?;
        check(Self::PITCH_RATE_MAX, self.pitch_rate_max)?;
        check(Self::YAW_MAX, self.yaw_max)?;
        check(Self::YAW_RATE_MAX, self.yaw_rate_max)?;
        within(
            Self::YAW_EXCURSION_MAX,
            self.yaw_excursion_max,
            Self::YAW_EXCURSION_MAX.min,
            self.yaw_max,
        )?;
        check(Self::TORQUE_MAX, self.torque_max)?;
        check(Self::TORQUE_RATE_MAX, self.torque_rate_max)?;
        check(Self::GENERATOR_SPEED_MAX, self.generator_speed_max)?;
        within(
            Self::GENERATOR_SPEED_MIN,
            self.generator_speed_min,
            Self::GENERATOR_SPEED_MIN.min,
            self.generator_speed_max,
        )?;
        within(
            Self::GENERATOR_SPEED_REF,
            self.generator_speed_ref,
            self.generator_speed_min,
            self.generator_speed_max,
        )?;
        check(Self::SURGE_MIN, self.surge_min)?;
        within(
            Self::SURGE_MAX,
            self.surge_max,
            self.surge_min + 1.0,
            Self::SURGE_MAX.max,
        )?;
        check_range("sway_max", self.sway_max, 1.0, 500.0, "m")?;
        check_range("trim_yaw_max", self.trim_yaw_max, 1e-3, self.yaw_max, "rad")?;
        check(Self::START_DELAY, self.start_delay)?;
        check(Self::RATED_POWER, self.rated_power)?;
        check(Self::SCHEDULE_POINTS, self.schedule_points as f64)?;
        check_range("reschedule_wind", self.reschedule_wind, 0.01, 10.0, "m/s")?;
        check_range("wind_filter_time", self.wind_filter_time, 0.0, 3600.0, "s")?;
        check(Self::MAX_INVALID_SAMPLES, self.max_invalid_samples as f64)?;
        check(Self::COMMAND_DELAY, self.command_delay as f64)?;
        check(Self::CUT_OUT_SPEED, self.cut_out_speed)?;
        within(
            Self::CUT_IN_SPEED,
            self.cut_in_speed,
            Self::CUT_IN_SPEED.min,
            self.cut_out_speed - 0.5,
        )?;
        check(Self::CUT_OUT_WINDOW, self.cut_out_window)?;
        check(Self::IDLE_WIND_SPEED, self.idle_wind_speed)?;
        within(
            Self::START_WIND_SPEED,
            self.start_wind_speed,
            self.idle_wind_speed,
            self.cut_in_speed.min(Self::START_WIND_SPEED.max),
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

    /// The defaults are the paper's Table 1 (golden values typed here, and only here, as the
    /// paper prints them) and the NREL 5-MW generator-speed range.
    #[test]
    fn defaults_are_the_papers_table_1() {
        let p = ControllerParams::default();
        let deg = |x: f64| x.to_radians();
        let rpm = |x: f64| x * std::f64::consts::TAU / 60.0;
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * b.abs().max(1.0);
        assert!(close(p.pitch_min, deg(-30.0)) && close(p.pitch_max, 0.0));
        assert!(close(p.pitch_rate_max, deg(8.0)));
        assert!(close(p.yaw_max, deg(60.0)) && close(p.yaw_rate_max, deg(0.3)));
        assert!((p.torque_max - 47_402.91).abs() < 0.01, "{}", p.torque_max);
        assert!(close(p.torque_rate_max, 15_000.0));
        assert!(close(p.generator_speed_min, rpm(669.3)));
        assert!(close(p.generator_speed_max, rpm(1173.7)));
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
