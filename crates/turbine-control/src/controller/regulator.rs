//! The regulator: every command clipped to Table 1 (saturation and rate), and the generator
//! torque of eq (12), `tau_g = P / (eta_g w_g)`, with the demand `P` the power target limited to
//! the share of the available power the rotor gives at the current yaw.

use crate::trim::available_power;

use super::{Commands, TurbineController};

/// Share of the available power the regulator asks for: the 3 % left over keeps the rotor on the
/// stable side of its power curve when the wind dips between samples.
pub const AVAILABLE_POWER_SHARE: f64 = 0.97;

/// Smallest power target the regulator plans for \[W]: below it the rotor has no trim worth
/// tracking.
pub const MIN_POWER_TARGET: f64 = 0.05e6;

/// Share of the speed reference below which the power demand falls with the speed squared.
pub const SPEED_DROOP_START: f64 = 0.97;

impl TurbineController {
    /// Clips to Table 1 (saturation and rate) and computes the generator torque (eq 12).
    pub(super) fn apply(
        &mut self,
        cmd: [f64; 2],
        power: f64,
        generator_speed: f64,
        _fresh: bool,
    ) -> Commands {
        let p = &self.params;
        let ts = p.sample_time;
        let pitch = cmd[0]
            .clamp(
                self.last.pitch - p.pitch_rate_max * ts,
                self.last.pitch + p.pitch_rate_max * ts,
            )
            .clamp(p.pitch_min, p.pitch_max);
        let yaw = cmd[1]
            .clamp(
                self.last.yaw - p.yaw_rate_max * ts,
                self.last.yaw + p.yaw_rate_max * ts,
            )
            .clamp(-p.yaw_max, p.yaw_max);
        let eta = self.data.params.rotor.generator_efficiency;
        let wg = generator_speed.max(p.generator_speed_min * 0.5);
        // The power the rotor can give at the current yaw (rotor-normal wind ~ wind cos(yaw),
        // docs/controller.md §8): demanding more under constant power would pull the rotor
        // into stall. Below 97 % of the speed reference the demand falls with the speed
        // squared, which makes the torque law stabilising instead of destabilising.
        let wind = self.wind_filtered.unwrap_or(0.0) * yaw.cos();
        let available =
            AVAILABLE_POWER_SHARE * available_power(&self.data, wind.max(0.1), self.rotor_ref());
        let speed_factor = (wg / (SPEED_DROOP_START * p.generator_speed_ref))
            .min(1.0)
            .powi(2);
        let demand = power.min(available) * speed_factor;
        self.power_demand = demand;
        let tau = if demand.is_finite() {
            demand / (eta * wg)
        } else {
            self.last.generator_torque
        };
        let tau = tau
            .clamp(
                self.last.generator_torque - p.torque_rate_max * ts,
                self.last.generator_torque + p.torque_rate_max * ts,
            )
            .clamp(0.0, p.torque_max);
        self.last = Commands {
            pitch,
            generator_torque: tau,
            yaw,
        };
        self.last
    }
}
