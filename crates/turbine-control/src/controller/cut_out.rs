//! Cut-out in storm wind: when the mean wind over `cut_out_window` (the 10-min mean) exceeds
//! `cut_out_speed` (25 m/s) the turbine stops repositioning and slows its rotor: pitch toward
//! `pitch_min` (deep stall, negative Cp on the stall side), generator torque toward 0, nacelle to
//! the wind, each at its Table 1 rate. It resumes when that mean falls below `cut_in_speed`
//! (20 m/s): a new schedule from where the platform is, the rotor speeding up on the trim
//! pitch under the speed-squared droop of the torque law. Both transitions are reported as
//! events. The generator-speed range does not hold while cut out (the rotor idles), so the
//! `cut_out` output lets a master leave those samples out of that check.

use super::{Commands, Measurements, Status, TurbineController};

impl TurbineController {
    /// Updates the cut-out window with this sample's wind and, while cut out, returns the
    /// commands of the sample.
    pub(super) fn cut_out_sample(&mut self, t: f64, m: &Measurements) -> Option<Commands> {
        let p = &self.params;
        let ts = p.sample_time;
        let capacity = ((p.cut_out_window / ts).round() as usize).max(1);
        self.wind_window.push_back(m.wind_speed);
        self.wind_window_sum += m.wind_speed;
        while self.wind_window.len() > capacity {
            if let Some(old) = self.wind_window.pop_front() {
                self.wind_window_sum -= old;
            }
        }
        let full = self.wind_window.len() == capacity;
        let mean = self.wind_window_sum / self.wind_window.len() as f64;
        if self.diag.cut_out {
            if mean < p.cut_in_speed {
                self.diag.cut_out = false;
                self.diag.events.push(format!(
                    "t = {t} s: resuming: the {:.0}-s mean wind {mean:.2} m/s is below {:.1} m/s",
                    p.cut_out_window, p.cut_in_speed
                ));
                // A fresh schedule and estimate from where the platform is now.
                self.restart();
                return None;
            }
        } else if full && mean > p.cut_out_speed {
            self.diag.cut_out = true;
            self.diag.events.push(format!(
                "t = {t} s: cut-out: the {:.0}-s mean wind {mean:.2} m/s is above {:.1} m/s (no repositioning, rotor slowing)",
                p.cut_out_window, p.cut_out_speed
            ));
        } else {
            return None;
        }
        let c = self.parking_commands();
        self.diag.solver_status = Status::CutOut;
        Some(c)
    }

    /// The commands of a parked rotor, one sample on from the last: pitch toward the stall
    /// limit, no generator torque, the nacelle toward the wind, each at its rate limit (inside
    /// Table 1); no power demand.
    pub(super) fn parking_commands(&mut self) -> Commands {
        let p = &self.params;
        let ts = p.sample_time;
        let toward = |from: f64, to: f64, rate: f64| {
            let step = rate * ts * super::regulator::RATE_INSIDE;
            from + (to - from).clamp(-step, step)
        };
        let direction = self.direction_filtered.unwrap_or(0.0);
        let c = Commands {
            pitch: toward(self.last.pitch, p.pitch_min, p.pitch_rate_max),
            generator_torque: toward(self.last.generator_torque, 0.0, p.torque_rate_max),
            yaw: toward(
                self.last.yaw,
                direction.clamp(-p.yaw_max, p.yaw_max),
                p.yaw_rate_max,
            ),
        };
        self.last = c;
        self.power_demand = 0.0;
        self.diag.power_target = 0.0;
        c
    }

    /// Forgets the schedule and the estimate, to start afresh from where the platform is now
    /// (after a cut-out, a park or a sensor fault).
    pub(super) fn restart(&mut self) {
        self.schedule.clear();
        self.posterior = None;
        self.requested = None;
        self.plan.clear();
        self.predicted_speed = None;
        // The winds before are no worst case for the restart, and the sway correction was
        // learnt for a platform that has since drifted.
        self.recent_winds.clear();
        self.sway_bias = (0.0, f64::NAN);
    }
}
