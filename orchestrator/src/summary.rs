//! The farm summary (`summary.json`): energy per turbine and farm, mean and final positions,
//! time to target and RMSE per turbine, controller fallbacks and the worst margins to the
//! Table 1 limits and generator-speed range that each turbine's controller ran with
//! ([`crate::limits`]: the scenario's parameter values, else the controller FMU's defaults).
//!
//! The farm is recognised from the variable names: the plant instance exposes
//! `turbine[i].power`, `.x`, `.y`, `.generator_speed`; turbine i's controller is the instance
//! whose input is connected from `turbine[i].y`, and offers `pitch`, `yaw`, `generator_torque`,
//! `fallback_count` and `target_y_used`.

use crate::limits::{Limits, short};
use crate::master::{Bus, Observer, Plan};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

const DEG: f64 = std::f64::consts::PI / 180.0;
use plant_model::reference::RPM;

/// The content of `summary.json`, written by [`FarmSummary`] and read back by
/// [`Summary::read`]. Fields are in alphabetical order, the order of the keys in the file.
/// Numbers that are not finite are written as `null` and read back as NaN.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Summary {
    /// The arrival band around a target \[m].
    #[serde(rename = "arrival_band_m", with = "nullable")]
    pub arrival_band: f64,
    /// Whether the run reached its stop time.
    pub completed: bool,
    /// Time of the last completed step \[s].
    #[serde(rename = "end_time_s", with = "nullable")]
    pub end_time: f64,
    /// Energy of the farm \[MWh].
    #[serde(rename = "farm_energy_MWh", with = "nullable")]
    pub farm_energy_mwh: f64,
    /// Mean power of the farm \[MW].
    #[serde(rename = "farm_mean_power_MW", with = "nullable")]
    pub farm_mean_power_mw: f64,
    /// Per turbine, in the plant's order.
    pub turbines: Vec<TurbineSummary>,
}

/// One turbine of a [`Summary`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TurbineSummary {
    /// The controller instance connected to this turbine, if any.
    pub controller: Option<String>,
    /// Time the controller spent cut out (storm wind) \[s] (`None` without a controller that
    /// reports it).
    #[serde(rename = "cut_out_s", default)]
    pub cut_out_s: Option<f64>,
    /// Energy \[MWh].
    #[serde(rename = "energy_MWh", with = "nullable")]
    pub energy_mwh: f64,
    /// The controller's fallback count at the end (`None` without a controller).
    pub fallbacks: Option<f64>,
    /// Final surge position \[m].
    #[serde(rename = "final_x_m", with = "nullable")]
    pub final_x: f64,
    /// Final sway position \[m].
    #[serde(rename = "final_y_m", with = "nullable")]
    pub final_y: f64,
    /// Mean power \[MW].
    #[serde(rename = "mean_power_MW", with = "nullable")]
    pub mean_power_mw: f64,
    /// Mean surge position over the samples \[m].
    #[serde(rename = "mean_x_m", with = "nullable")]
    pub mean_x: f64,
    /// Mean sway position over the samples \[m].
    #[serde(rename = "mean_y_m", with = "nullable")]
    pub mean_y: f64,
    /// Pitch travel per hour: the summed absolute pitch change over the run, scaled to one
    /// hour \[deg/h] (`None` without a controller).
    #[serde(rename = "pitch_travel_deg_per_h", default)]
    pub pitch_travel_deg_per_h: Option<f64>,
    /// Time with the electrical power above its controller's rated power by more than 0.1 %
    /// \[s] (`None` without a controller that has a rated power). Any time here is flagged.
    #[serde(rename = "power_above_rated_s", default)]
    pub power_above_rated_s: Option<f64>,
    /// Largest electrical power of any sample \[MW].
    #[serde(rename = "power_max_MW", with = "nullable")]
    pub power_max_mw: f64,
    /// RMSE of the sway position after arrival \[m] (`None`: never arrived).
    #[serde(rename = "rmse_after_arrival_m")]
    pub rmse_after_arrival: Option<f64>,
    /// Generator speed range over the samples after the first \[rpm] (`None` without rotor
    /// speed, as in axial-induction mode).
    #[serde(rename = "speed_max_rpm")]
    pub speed_max_rpm: Option<f64>,
    /// Smallest generator speed \[rpm] (see `speed_max_rpm`).
    #[serde(rename = "speed_min_rpm")]
    pub speed_min_rpm: Option<f64>,
    /// The sway target last asked of the controller \[m]: its `target_y_requested` output at the
    /// end when it has one, else the scenario's `target_y` or the controller FMU's start value
    /// (`None` without a controller).
    #[serde(rename = "target_requested_m")]
    pub target_requested: Option<f64>,
    /// The last target the controller used, after clipping the request to the reachable range
    /// \[m] (`None` without one).
    #[serde(rename = "target_y_m")]
    pub target_y: Option<f64>,
    /// Time from the last request to the first entry into the 2 m band of the last target used
    /// \[s] (`None`: never there).
    #[serde(rename = "time_to_target_s")]
    pub time_to_target: Option<f64>,
    /// 1-based turbine number.
    pub turbine: usize,
    /// Worst margin to each limit (negative: violated), by the limit's description.
    pub worst_margins: BTreeMap<String, Margin>,
}

/// The worst margin to one limit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Margin {
    /// When it was seen \[s].
    #[serde(rename = "at_s", with = "nullable")]
    pub at: f64,
    /// The margin, in the limit's display unit (deg, deg/s, kN m, kN m/s, rpm).
    #[serde(with = "nullable")]
    pub margin: f64,
}

/// Why a summary cannot be read or written.
#[derive(Debug, thiserror::Error)]
pub enum SummaryError {
    /// The file.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: std::path::PathBuf,
        /// Why.
        #[source]
        source: std::io::Error,
    },
    /// Not a summary.
    #[error("{}: {source}", path.display())]
    Json {
        /// The file.
        path: std::path::PathBuf,
        /// Why.
        #[source]
        source: serde_json::Error,
    },
}

impl Summary {
    /// Reads a `summary.json`.
    ///
    /// # Errors
    /// An unreadable file or one that is not a summary.
    pub fn read(path: &std::path::Path) -> Result<Self, SummaryError> {
        let text = std::fs::read_to_string(path).map_err(|source| SummaryError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        serde_json::from_str(&text).map_err(|source| SummaryError::Json {
            path: path.to_path_buf(),
            source,
        })
    }

    /// The file's text (pretty JSON and a final newline).
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a summary is always serialisable") + "\n"
    }

    /// Writes the file through a temporary one, so that a reader never sees half of it.
    ///
    /// # Errors
    /// I/O.
    pub fn write(&self, path: &std::path::Path) -> std::io::Result<()> {
        let tmp = path.with_extension("json.partial");
        std::fs::write(&tmp, self.to_json())?;
        std::fs::rename(&tmp, path)
    }
}

/// `f64` fields that may be NaN or infinite: written as `null` (as JSON has no such numbers),
/// read back as NaN.
mod nullable {
    use serde::{Deserialize, Deserializer, Serializer};

    pub fn serialize<S: Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
        if v.is_finite() {
            s.serialize_f64(*v)
        } else {
            s.serialize_none()
        }
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
    }
}

struct Turbine {
    power: usize,
    x: usize,
    y: usize,
    speed: Option<usize>,
    ctl: Option<Ctl>,
    energy: f64,
    sum_x: f64,
    sum_y: f64,
    n: u64,
    last: (f64, f64, f64),
    /// Arrival at the last target the controller used, from when the target it was asked for
    /// last changed.
    tracker: Option<farm_metrics::Tracker>,
    /// The requested target of the tracker and the positions `(t, y)` since its start: when
    /// only the used target moves (the controller clipped the same request differently), the
    /// arrival is measured again from that start.
    tracked_since: Option<(f64, Vec<(f64, f64)>)>,
    margins: Vec<(String, f64, f64)>,
    /// The limits of the turbine's controller, in display units.
    limits: Limits,
    /// Its torque limit [N m].
    torque_max: f64,
    /// Last command change: (time it was observed, pitch/yaw/torque).
    prev_cmd: Option<(f64, [f64; 3])>,
    /// Generator speed range seen [rpm] (rotor mode).
    speed_range: Option<(f64, f64)>,
    /// Largest power seen [W].
    power_max: f64,
    /// The target the controller was given at the start [m].
    target_requested: Option<f64>,
    /// Rated power of the turbine's controller [W] (NaN: none).
    rated: f64,
    /// Time above rated \[s].
    above_rated: f64,
    /// Summed absolute pitch change \[rad].
    pitch_travel: f64,
    /// Time spent cut out \[s].
    cut_out_time: f64,
    /// Whether the controller was cut out at the last sample.
    cut_out: bool,
    /// Parked or cut out at the last sample (no generator-speed range).
    idle: bool,
}

struct Ctl {
    name: String,
    pitch: usize,
    yaw: usize,
    torque: usize,
    fallbacks: Option<usize>,
    target: Option<usize>,
    requested: Option<usize>,
    cut_out: Option<usize>,
    /// `operating_state` (this toolkit's controller; absent for others).
    operating_state: Option<usize>,
}

/// Share of rated power above which a sample counts as above rated (0.1 %).
pub const ABOVE_RATED: f64 = 1e-3;

/// The summary observer.
pub struct FarmSummary {
    path: std::path::PathBuf,
    turbines: Vec<Turbine>,
    t_prev: f64,
    t0: f64,
    bus_prev: Vec<f64>,
    band: f64,
}

impl FarmSummary {
    /// Finds the farm in the plan (registering the reads it needs); `None` when the scenario has
    /// no plant with `turbine[i].power` outputs.
    pub fn new(path: &std::path::Path, plan: &mut Plan) -> Option<Self> {
        let plant = plan
            .instances
            .iter()
            .find(|i| {
                plan.fmus[i.fmu]
                    .1
                    .model_description()
                    .variable("turbine[1].power")
                    .is_some()
            })?
            .name
            .clone();
        let mut turbines = Vec::new();
        for i in 1.. {
            let p = |v: &str| format!("{plant}.turbine[{i}].{v}");
            let Some(power) = plan.read(&p("power")) else {
                break;
            };
            let x = plan.read(&p("x"))?;
            let y = plan.read(&p("y"))?;
            let speed = plan.read(&p("generator_speed"));
            // The turbine controller: an instance that reads the turbine's y and commands a
            // yaw (a farm controller reads y too, but sets targets).
            let readers: Vec<(usize, String)> = plan
                .instances
                .iter()
                .enumerate()
                .filter(|(_, inst)| inst.input_slots.contains(&y))
                .map(|(k, inst)| (k, inst.name.clone()))
                .collect();
            let ci = readers
                .into_iter()
                .find(|(_, name)| plan.read(&format!("{name}.yaw")).is_some())
                .map(|(k, _)| k);
            let limits = ci.map(|ci| Limits::of_instance(plan, ci));
            let target_requested = ci.and_then(|ci| crate::limits::parameter(plan, ci, "target_y"));
            let rated = ci
                .and_then(|ci| crate::limits::parameter(plan, ci, "rated_power"))
                .unwrap_or(f64::NAN);
            let ctl = ci.map(|ci| plan.instances[ci].name.clone());
            let ctl = ctl.and_then(|c| {
                Some(Ctl {
                    pitch: plan.read(&format!("{c}.pitch"))?,
                    yaw: plan.read(&format!("{c}.yaw"))?,
                    torque: plan.read(&format!("{c}.generator_torque"))?,
                    fallbacks: plan.read(&format!("{c}.fallback_count")),
                    target: plan.read(&format!("{c}.target_y_used")),
                    requested: plan.read(&format!("{c}.target_y_requested")),
                    cut_out: plan.read(&format!("{c}.cut_out")),
                    operating_state: plan.read(&format!("{c}.operating_state")),
                    name: c,
                })
            });
            turbines.push(Turbine {
                power,
                x,
                y,
                speed,
                ctl,
                energy: 0.0,
                sum_x: 0.0,
                sum_y: 0.0,
                n: 0,
                last: (0.0, 0.0, 0.0),
                tracker: None,
                tracked_since: None,
                margins: margins(limits.as_ref()),
                limits: limits.unwrap_or(Limits::NONE).display(),
                torque_max: limits.map_or(f64::NAN, |l| l.torque_max),
                prev_cmd: None,
                speed_range: None,
                power_max: f64::NEG_INFINITY,
                target_requested,
                rated,
                above_rated: 0.0,
                pitch_travel: 0.0,
                cut_out_time: 0.0,
                cut_out: false,
                idle: false,
            });
        }
        if turbines.is_empty() {
            return None;
        }
        Some(Self {
            path: path.to_path_buf(),
            turbines,
            t_prev: plan.t0,
            t0: plan.t0,
            bus_prev: Vec::new(),
            band: farm_metrics::ARRIVAL_BAND,
        })
    }
}

/// The tracked margins (name, worst, when), in the order the observer updates them, named
/// after the limits. A margin to a NaN limit is NaN, never the worst: it is left out.
fn margins(limits: Option<&Limits>) -> Vec<(String, f64, f64)> {
    let l = limits.unwrap_or(&Limits::NONE).display();
    [
        format!("pitch <= {} deg", short(l.pitch_max)),
        format!("pitch >= {} deg", short(l.pitch_min)),
        format!("pitch rate <= {} deg/s", short(l.pitch_rate)),
        format!("yaw within +-{} deg", short(l.yaw_max)),
        format!("yaw rate <= {} deg/s", short(l.yaw_rate)),
        format!("torque within 0..{} kN m", short(l.torque_max)),
        format!("torque rate <= {} kN m/s", short(l.torque_rate)),
        format!(
            "generator speed within {}..{} rpm",
            short(l.speed_min),
            short(l.speed_max)
        ),
    ]
    .into_iter()
    .map(|name| (name, f64::INFINITY, f64::NAN))
    .collect()
}

fn worst(m: &mut (String, f64, f64), value: f64, t: f64) {
    if value < m.1 {
        m.1 = value;
        m.2 = t;
    }
}

impl Observer for FarmSummary {
    fn observe(&mut self, tick: u64, t: f64, bus: Bus<'_>) -> std::io::Result<()> {
        let bus = bus.values;
        let dt = t - self.t_prev;
        for tb in &mut self.turbines {
            let (p, x, y) = (bus[tb.power], bus[tb.x], bus[tb.y]);
            if tick > 0 {
                tb.energy += farm_metrics::energy::segment(self.bus_prev[tb.power], p, dt);
                if p > tb.rated * (1.0 + ABOVE_RATED) {
                    tb.above_rated += dt;
                }
            }
            tb.sum_x += x;
            tb.sum_y += y;
            tb.n += 1;
            tb.power_max = tb.power_max.max(p);
            tb.last = (p, x, y);
            if let Some(c) = &tb.ctl {
                let cut_out = c.cut_out.is_some_and(|s| bus[s] > 0.5);
                if tb.cut_out && tick > 0 {
                    tb.cut_out_time += dt;
                }
                tb.cut_out = cut_out;
                // Parked (below cut-in, or a sensor fault), cut out or starting up: the rotor
                // idles outside the generator-speed range, or spins up into it.
                tb.idle = cut_out
                    || c.operating_state
                        .is_some_and(|s| matches!(bus[s] as i32, 2..=5));
                // A new request starts a new measurement, from now; a new clip of the same
                // request measures again from the request's start.
                let target = c.target.map_or(f64::NAN, |s| bus[s]);
                let requested = c.requested.map_or(target, |s| bus[s]);
                if target.is_finite()
                    && tb
                        .tracker
                        .as_ref()
                        .is_none_or(|tr| (target - tr.target()).abs() > 1e-9)
                {
                    let same_request = tb
                        .tracked_since
                        .as_ref()
                        .is_some_and(|(r, _)| (requested - r).abs() <= 1e-9);
                    if !same_request {
                        tb.tracked_since = Some((requested, Vec::new()));
                    }
                    let history = tb.tracked_since.as_ref().map_or(&[][..], |h| &h.1[..]);
                    let start = history.first().map_or(t, |s| s.0);
                    let mut tracker = farm_metrics::Tracker::new(target, self.band, start);
                    for &(ts, ys) in history {
                        tracker.push(ts, ys);
                    }
                    tb.tracker = Some(tracker);
                }
                if let Some(tr) = &mut tb.tracker {
                    tr.push(t, y);
                }
                if let Some((_, history)) = &mut tb.tracked_since {
                    history.push((t, y));
                }
                let l = &tb.limits;
                let cmd = [bus[c.pitch], bus[c.yaw], bus[c.torque]];
                let pitch = cmd[0] / DEG;
                worst(&mut tb.margins[0], l.pitch_max - pitch, t);
                worst(&mut tb.margins[1], pitch - l.pitch_min, t);
                worst(&mut tb.margins[3], l.yaw_max - cmd[1].abs() / DEG, t);
                worst(
                    &mut tb.margins[5],
                    cmd[2].min(tb.torque_max - cmd[2]) / 1000.0,
                    t,
                );
                // Rates between changes of the (discrete) commands: a controller's outputs hold
                // between its samples, so the rate is the change over the time since the last one.
                if let Some((_, prev)) = tb.prev_cmd {
                    tb.pitch_travel += (cmd[0] - prev[0]).abs();
                }
                match tb.prev_cmd {
                    Some((tc, prev)) if cmd != prev => {
                        let span = (t - tc).max(1e-9);
                        worst(
                            &mut tb.margins[2],
                            l.pitch_rate - (cmd[0] - prev[0]).abs() / DEG / span,
                            t,
                        );
                        worst(
                            &mut tb.margins[4],
                            l.yaw_rate - (cmd[1] - prev[1]).abs() / DEG / span,
                            t,
                        );
                        worst(
                            &mut tb.margins[6],
                            l.torque_rate - (cmd[2] - prev[2]).abs() / 1000.0 / span,
                            t,
                        );
                        tb.prev_cmd = Some((t, cmd));
                    }
                    Some(_) => {}
                    None => tb.prev_cmd = Some((t, cmd)),
                }
            }
            if let Some(s) = tb.speed {
                let w = bus[s] / RPM;
                // Rotor mode only (axial-induction mode has no rotor speed: 0); a cut-out rotor
                // idles outside the range.
                if w > 0.0 && tick > 0 && !tb.idle {
                    tb.speed_range = Some(match tb.speed_range {
                        Some((lo, hi)) => (lo.min(w), hi.max(w)),
                        None => (w, w),
                    });
                    let l = &tb.limits;
                    worst(
                        &mut tb.margins[7],
                        (w - l.speed_min).min(l.speed_max - w),
                        t,
                    );
                }
            }
        }
        self.bus_prev.clear();
        self.bus_prev.extend_from_slice(bus);
        self.t_prev = t;
        Ok(())
    }

    fn finish(&mut self, t: f64, completed: bool) -> std::io::Result<()> {
        let span = t - self.t0;
        let mean_mw = |energy: f64| if span > 0.0 { energy / span / 1e6 } else { 0.0 };
        let turbines: Vec<TurbineSummary> = self
            .turbines
            .iter()
            .enumerate()
            .map(|(i, tb)| {
                let arrival = tb.tracker.as_ref().and_then(|tr| tr.arrival());
                TurbineSummary {
                    controller: tb.ctl.as_ref().map(|c| c.name.clone()),
                    energy_mwh: tb.energy / 3.6e9,
                    fallbacks: tb.ctl.as_ref().and_then(|c| {
                        c.fallbacks
                            .map(|s| self.bus_prev.get(s).copied().unwrap_or(0.0))
                    }),
                    final_x: tb.last.1,
                    final_y: tb.last.2,
                    mean_power_mw: mean_mw(tb.energy),
                    mean_x: tb.sum_x / tb.n.max(1) as f64,
                    mean_y: tb.sum_y / tb.n.max(1) as f64,
                    power_max_mw: tb.power_max / 1e6,
                    rmse_after_arrival: arrival.map(|a| a.rmse),
                    speed_max_rpm: tb.speed_range.map(|r| r.1),
                    speed_min_rpm: tb.speed_range.map(|r| r.0),
                    target_requested: tb
                        .tracked_since
                        .as_ref()
                        .map(|(r, _)| *r)
                        .filter(|r| r.is_finite())
                        .or(tb.target_requested),
                    power_above_rated_s: tb.rated.is_finite().then_some(tb.above_rated),
                    target_y: tb.tracker.as_ref().map(|tr| tr.target()),
                    time_to_target: arrival.map(|a| a.time),
                    turbine: i + 1,
                    cut_out_s: tb
                        .ctl
                        .as_ref()
                        .and_then(|c| c.cut_out)
                        .map(|_| tb.cut_out_time),
                    pitch_travel_deg_per_h: tb.ctl.as_ref().map(|_| {
                        if span > 0.0 {
                            tb.pitch_travel / DEG * 3600.0 / span
                        } else {
                            0.0
                        }
                    }),
                    worst_margins: tb
                        .margins
                        .iter()
                        .filter(|m| m.1.is_finite())
                        .map(|m| {
                            (
                                m.0.clone(),
                                Margin {
                                    at: m.2,
                                    margin: m.1,
                                },
                            )
                        })
                        .collect(),
                }
            })
            .collect();
        let farm_energy: f64 = self.turbines.iter().map(|tb| tb.energy).sum();
        Summary {
            arrival_band: self.band,
            completed,
            end_time: t,
            farm_energy_mwh: farm_energy / 3.6e9,
            farm_mean_power_mw: mean_mw(farm_energy),
            turbines,
        }
        .write(&self.path)
    }
}
