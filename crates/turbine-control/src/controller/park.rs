//! Parked below cut-in, or for want of an operating point: no physical wind is an error.
//!
//! - **Entry**: the low-passed wind (`wind_filter_time`, 30 s) falls below `idle_wind_speed`
//!   (the turbine type's cut-in, 3 m/s for the NREL 5-MW); or no schedule can be built for the
//!   wind and none exists yet (a lull or a deep wake at start-up: no stall-side trim gives the
//!   smallest power target at the requested position). A schedule that exists is kept while a
//!   new one cannot be built (a dip in the wind), for at most [`RETRY_SAMPLES`] samples.
//! - **While parked**: the commands of a cut-out ([`TurbineController::parking_commands`]:
//!   pitch toward the stall limit, no torque, nacelle to the wind, at the Table 1 rates); no
//!   repositioning, no power. `operating_state` is 2, `solver_status` 6.
//! - **Exit (start-up)**: the low-passed wind above `start_wind_speed` (hysteresis above
//!   `idle_wind_speed`), and, after a failed schedule, at most every [`RETRY_SAMPLES`]
//!   samples: a fresh schedule and estimate from where the platform is (as after a cut-out),
//!   then `operating_state` 5 (start-up) until the generator speed is back in its range.
//!   Entry and exit are logged once each.

use super::{Commands, ControlError, OperatingState, Status, TurbineController};

/// Samples between two attempts to build a schedule while parked for want of one.
pub const RETRY_SAMPLES: u64 = 30;

impl TurbineController {
    /// While the wind is below cut-in (with the start-up hysteresis), the parked commands.
    pub(super) fn park_below_cut_in(&mut self, t: f64, wind: f64) -> Option<Commands> {
        let (idle, start) = (self.params.idle_wind_speed, self.params.start_wind_speed);
        if self.parked {
            let retry_due = self.park_samples.is_multiple_of(RETRY_SAMPLES);
            if wind > start && retry_due {
                self.parked = false;
                if !self.schedule_failing {
                    self.diag.events.push(format!(
                        "t = {t} s: starting up: the low-passed wind {wind:.2} m/s is above {start:.1} m/s"
                    ));
                }
                self.restart();
                self.starting = true;
                return None;
            }
        } else if wind < idle {
            self.parked = true;
            self.park_samples = 0;
            self.diag.events.push(format!(
                "t = {t} s: parked: the low-passed wind {wind:.2} m/s is below cut-in ({idle:.1} m/s)"
            ));
        } else {
            return None;
        }
        Some(self.parked_sample())
    }

    /// Parks when the first schedule cannot be built; the start-up tries again later.
    pub(super) fn park_without_operating_point(&mut self, t: f64, why: &ControlError) -> Commands {
        if !self.schedule_failing {
            self.diag.events.push(format!(
                "t = {t} s: parked: no operating point for this wind ({why}); trying again every {RETRY_SAMPLES} samples"
            ));
        }
        self.schedule_failing = true;
        self.schedule_fail_samples = 0;
        self.parked = true;
        self.park_samples = 0;
        self.parked_sample()
    }

    fn parked_sample(&mut self) -> Commands {
        self.park_samples += 1;
        self.diag.solver_status = Status::Parked;
        self.diag.operating_state = OperatingState::Parked;
        self.parking_commands()
    }
}
