//! The FOWFSim-Dyn farm plant as an FMI 2.0 Co-Simulation model: a thin adapter over
//! [`plant_model`].
//! This crate has no C exports: `fmu-plant` exports the model through the FMI C ABI, and hosts
//! (the orchestrator, the tests) use the variable table without linking an FMU's C symbols.
//!
//! * The farm layout comes from `resources/farm.toml` (any N >= 1, grid or list; the paper's 1x3
//!   row when no resources are given); the variable table, and so the GUID, follows from it
//!   ([`variables`]).
//! * Cp/Ct table: `resources/cp_ct.csv` if present, else the FOWFSim-Dyn grid built into the
//!   binary. The stored reference wind is `resources/wind_reference.csv` (`wind.source = 3`).
//! * Parameters are read at `fmi2ExitInitializationMode`, where the [`FarmModel`] is built and
//!   validated; every error names the parameter, its value and its limit.
//! * `fmi2DoStep` sub-steps RK4 at `solver.max_step` for any `h > 0`.
#![forbid(unsafe_code)]

pub mod variables;

use fmi2::VarTable;
use fmi2_export::{CoSimModel, Log, ModelError};
use plant_model::Layout;
use plant_model::aero::CpCtTable;
use plant_model::farm::{Controls, FarmModel, FarmParams, TurbineOutputs};
use plant_model::mean_wind::{MeanWindPoint, MeanWindSchedule, TurningWind, check_direction};
use plant_model::wind::{VonKarmanParams, WindField, WindSample, WindSeries};
use std::path::Path;
use std::sync::Arc;

/// Layout file name inside `resources/`.
pub const FARM_FILE: &str = plant_model::layout::FARM_FILE;
/// Cp/Ct table file name inside `resources/`.
pub const TABLE_FILE: &str = "cp_ct.csv";
/// Longest communication step accepted \[s] (one day; longer steps are almost surely a unit
/// mistake, and would be sub-stepped for minutes).
pub const MAX_COMMUNICATION_STEP: f64 = 86_400.0;
/// Reference wind file name inside `resources/`.
pub const WIND_FILE: &str = "wind_reference.csv";

/// Reads the layout from `resources/farm.toml`, or the paper's 1x3 row when there is no
/// resources folder.
///
/// # Errors
/// An unreadable or invalid farm file, with its path.
pub fn layout_from_resources(resources: Option<&Path>) -> Result<Layout, ModelError> {
    Layout::from_resources(resources).map_err(|e| ModelError::error(e.to_string()))
}

/// Range of the `wind_in.u` input [m/s].
pub const WIND_IN_U_BOUNDS: plant_model::Bounds =
    plant_model::Bounds::new("wind_in.u", 0.0, plant_model::wind::MAX_WIND_SPEED, "m/s");
/// Range of the `wind_in.v` input [m/s].
pub const WIND_IN_V_BOUNDS: plant_model::Bounds =
    plant_model::Bounds::new("wind_in.v", -40.0, 40.0, "m/s");

/// Wind sources selectable by `wind.source`.
pub mod wind_source {
    /// Constant `wind.mean_u`, `wind.mean_v`.
    pub const CONSTANT: i32 = 0;
    /// Built-in seeded Von Karman generator.
    pub const VON_KARMAN: i32 = 1;
    /// The inputs `wind_in.u`, `wind_in.v`.
    pub const INPUTS: i32 = 2;
    /// The stored 1-h reference series `resources/wind_reference.csv`.
    pub const REFERENCE_SERIES: i32 = 3;
    /// The series in the file named by `wind.file`.
    pub const FILE: i32 = 4;
}

/// Where a changing mean wind comes from (`wind.mean_source`); the turbulence of
/// `wind.source` rides on it.
pub mod mean_source {
    /// The source's own mean, constant.
    pub const CONSTANT: i32 = 0;
    /// One change by parameters: from the source's mean to `wind.change.speed` and
    /// `wind.change.direction`, a ramp from `wind.change.start` over `wind.change.duration`
    /// (0: a step).
    pub const CHANGE: i32 = 1;
    /// The inputs `wind_mean_in.speed`, `wind_mean_in.direction` (e.g. from an input file).
    pub const INPUTS: i32 = 2;
}

/// One change of the mean wind, by parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeanWindChange {
    /// Start of the ramp \[s].
    pub start: f64,
    /// Duration of the ramp \[s] (0: a step).
    pub duration: f64,
    /// Speed after the change [m/s].
    pub speed: f64,
    /// Direction after the change \[rad].
    pub direction: f64,
}

impl Default for MeanWindChange {
    fn default() -> Self {
        Self {
            start: 1800.0,
            duration: 600.0,
            speed: plant_model::reference::PAPER_MEAN_WIND,
            direction: 8f64.to_radians(),
        }
    }
}

/// Range of `wind.change.start` \[s].
pub const CHANGE_START_BOUNDS: plant_model::Bounds =
    plant_model::Bounds::new("wind.change.start", -1e9, 1e9, "s");
/// Range of `wind.change.duration` \[s].
pub const CHANGE_DURATION_BOUNDS: plant_model::Bounds =
    plant_model::Bounds::new("wind.change.duration", 0.0, 1e7, "s");

/// Initial and neutral position of one platform \[m].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SitePositions {
    /// Initial platform position.
    pub initial: [f64; 2],
    /// Neutral position (centre of the anchor pattern).
    pub neutral: [f64; 2],
}

/// The velocity-snapshot request.
#[derive(Debug, Clone, PartialEq)]
pub struct Snapshot {
    /// Time of the snapshot \[s] (< 0: never).
    pub time: f64,
    /// Output file (empty: none).
    pub file: String,
    /// Grid spacing \[m].
    pub spacing: f64,
    /// Repeat every this many seconds after `time` (0: once); the file name's `{t}` becomes
    /// each snapshot's time in whole seconds.
    pub every: f64,
    /// Snapshots written so far.
    pub written: u32,
}

impl Snapshot {
    /// Time of the next snapshot \[s], if one is due at all.
    fn next_time(&self) -> Option<f64> {
        if self.time < 0.0 || self.file.is_empty() || (self.every <= 0.0 && self.written > 0) {
            return None;
        }
        Some(self.time + f64::from(self.written) * self.every.max(0.0))
    }

    /// The file of the snapshot at `time`.
    fn file_at(&self, time: f64) -> String {
        self.file.replace("{t}", &format!("{}", time.round()))
    }

    /// A repeated snapshot needs `{t}` in its file name, or each would overwrite the last.
    fn check(&self) -> Result<(), ModelError> {
        if self.every > 0.0 && self.every < 1.0 {
            return Err(ModelError::error(format!(
                "snapshot.every = {} s: 0 (once) or at least 1 s",
                self.every
            )));
        }
        if self.every > 0.0 && !self.file.is_empty() && !self.file.contains("{t}") {
            return Err(ModelError::error(format!(
                "snapshot.every = {} s needs '{{t}}' in snapshot.file ('{}'), or each snapshot would overwrite the last",
                self.every, self.file
            )));
        }
        Ok(())
    }
}

impl Default for Snapshot {
    fn default() -> Self {
        Self {
            time: -1.0,
            file: String::new(),
            spacing: 10.0,
            every: 0.0,
            written: 0,
        }
    }
}

/// The plant instance: every parameter and input in its library type, mapped to the FMU's
/// variables by [`variables`].
#[derive(Clone)]
pub struct Plant {
    params: FarmParams,
    wind_source: i32,
    wind: VonKarmanParams,
    wind_in: [f64; 2],
    wind_file: String,
    mean_source: i32,
    change: MeanWindChange,
    mean_in: [f64; 2],
    /// The turbulence the scheduled mean carries, kept for `wind.mean_source = 2`.
    turbulence: Option<Arc<WindSeries>>,
    /// Mean speed and direction when the mean does not change (sources 0, 1, 3, 4).
    steady_mean: Option<[f64; 2]>,
    /// A direction warning was logged for the inputs.
    warned_direction: bool,
    controls: Vec<Controls>,
    sites: Vec<SitePositions>,
    snapshot: Snapshot,
    table: Arc<CpCtTable>,
    reference_wind: Option<Arc<WindSeries>>,
    resources_note: String,
    model: Option<FarmModel>,
    last_clamps: u64,
}

impl Plant {
    /// A plant for `layout` with the library defaults and the built-in tables.
    pub fn new(layout: &Layout) -> Self {
        Self {
            params: FarmParams::default(),
            wind_source: wind_source::VON_KARMAN,
            wind: VonKarmanParams::default(),
            wind_in: [plant_model::reference::PAPER_MEAN_WIND, 0.0],
            wind_file: String::new(),
            mean_source: mean_source::CONSTANT,
            change: MeanWindChange::default(),
            mean_in: [plant_model::reference::PAPER_MEAN_WIND, 0.0],
            turbulence: None,
            steady_mean: None,
            warned_direction: false,
            controls: vec![Controls::default(); layout.len()],
            sites: layout
                .sites
                .iter()
                .map(|s| SitePositions {
                    initial: s.initial_position(),
                    neutral: s.neutral,
                })
                .collect(),
            snapshot: Snapshot::default(),
            table: Arc::new(CpCtTable::fowfsim()),
            reference_wind: None,
            resources_note: "no resource location given".to_string(),
            model: None,
            last_clamps: 0,
        }
    }

    /// Outputs of turbine `i`; before initialisation the initial position and zeros.
    fn output(&self, i: usize) -> TurbineOutputs {
        match &self.model {
            Some(m) => *m.outputs(i),
            None => TurbineOutputs {
                position: self.sites[i].initial,
                ..TurbineOutputs::default()
            },
        }
    }

    /// The free stream of `wind.source`, with the changing mean of `wind.mean_source` (and its
    /// direction warnings).
    fn wind_field(&mut self) -> Result<(WindField, Vec<String>), ModelError> {
        let source = self.source_field()?;
        let (mean, turbulence) = match &source {
            WindField::Constant { u, v } => (MeanWindPoint::from_components(0.0, *u, *v), None),
            WindField::Series(s) => {
                let [(mu, _), (mv, _)] = s.statistics();
                (MeanWindPoint::from_components(0.0, mu, mv), Some(s.clone()))
            }
            _ => {
                if self.mean_source != mean_source::CONSTANT {
                    return Err(ModelError::error(format!(
                        "wind.mean_source = {} needs a wind.source with a mean (0, 1, 3 or 4); wind.source = 2 takes the whole wind from wind_in.u/v",
                        self.mean_source
                    )));
                }
                return Ok((source, Vec::new()));
            }
        };
        let what = match self.wind_source {
            wind_source::CONSTANT | wind_source::VON_KARMAN => "wind.mean_u, wind.mean_v",
            wind_source::REFERENCE_SERIES => "the reference wind series' mean",
            _ => "the mean of wind.file",
        };
        let bad = |e: plant_model::ModelError| ModelError::error(e.to_string());
        let mut warnings: Vec<String> = check_direction(what, mean.direction)
            .map_err(bad)?
            .into_iter()
            .collect();
        let schedule = match self.mean_source {
            mean_source::CONSTANT => {
                self.steady_mean = Some([mean.speed, mean.direction]);
                return Ok((source, warnings));
            }
            mean_source::CHANGE => {
                let c = self.change;
                let from = MeanWindPoint {
                    time: c.start,
                    ..mean
                };
                let to = MeanWindPoint {
                    time: c.start + c.duration,
                    speed: c.speed,
                    direction: c.direction,
                };
                let s = MeanWindSchedule::new(vec![from, to])
                    .map_err(|e| ModelError::error(format!("wind.change: {e}")))?;
                warnings
                    .extend(check_direction("wind.change.direction", c.direction).map_err(bad)?);
                s
            }
            mean_source::INPUTS => {
                let (s, warning) = self.input_schedule()?;
                self.warned_direction = warning.is_some();
                warnings.extend(warning);
                s
            }
            other => {
                return Err(ModelError::error(format!(
                    "wind.mean_source = {other} outside [0, 2]"
                )));
            }
        };
        self.steady_mean = None;
        self.turbulence = turbulence.clone();
        let wind = TurningWind::new(schedule, turbulence).map_err(bad)?;
        Ok((WindField::Turning(Arc::new(wind)), warnings))
    }

    /// The held mean of the inputs `wind_mean_in.*`, and a direction warning.
    fn input_schedule(&self) -> Result<(MeanWindSchedule, Option<String>), ModelError> {
        let [speed, direction] = self.mean_in;
        let bad = |e: plant_model::ModelError| ModelError::error(e.to_string());
        let speed_bounds = plant_model::mean_wind::SPEED;
        plant_model::check_range(
            "wind_mean_in.speed",
            speed,
            speed_bounds.min,
            speed_bounds.max,
            speed_bounds.unit,
        )
        .map_err(bad)?;
        let warning = check_direction("wind_mean_in.direction", direction).map_err(bad)?;
        let schedule = MeanWindSchedule::constant(speed, direction).map_err(bad)?;
        Ok((schedule, warning))
    }

    /// The mean wind speed and direction now.
    fn mean_wind_now(&self) -> [f64; 2] {
        match self.model.as_ref().map(|m| (m.wind(), m.time())) {
            Some((WindField::Turning(w), t)) => {
                let m = w.schedule().at(t);
                [m.speed, m.direction]
            }
            Some((WindField::External(w), _)) => [w.u.hypot(w.v), w.v.atan2(w.u)],
            _ => self.steady_mean.unwrap_or([0.0, 0.0]),
        }
    }

    fn source_field(&self) -> Result<WindField, ModelError> {
        match self.wind_source {
            wind_source::CONSTANT => Ok(WindField::Constant {
                u: self.wind.mean_u,
                v: self.wind.mean_v,
            }),
            wind_source::VON_KARMAN => {
                let s = self
                    .wind
                    .synthesise(true)
                    .map_err(|e| ModelError::error(e.to_string()))?;
                Ok(WindField::Series(Arc::new(s)))
            }
            wind_source::INPUTS => Ok(WindField::External(self.external_wind())),
            wind_source::REFERENCE_SERIES => match &self.reference_wind {
                Some(s) => Ok(WindField::Series(s.clone())),
                None => Err(ModelError::error(format!(
                    "wind.source = 3 needs resources/{WIND_FILE}, which was not found ({})",
                    self.resources_note
                ))),
            },
            wind_source::FILE => {
                if self.wind_file.is_empty() {
                    return Err(ModelError::error(
                        "wind.source = 4 needs wind.file, the CSV wind series (it is empty)",
                    ));
                }
                let text = std::fs::read_to_string(&self.wind_file).map_err(|e| {
                    ModelError::error(format!("wind.file: cannot read {}: {e}", self.wind_file))
                })?;
                let s = WindSeries::from_csv(&text)
                    .map_err(|e| ModelError::error(format!("wind.file {}: {e}", self.wind_file)))?;
                Ok(WindField::Series(Arc::new(s)))
            }
            other => Err(ModelError::error(format!(
                "wind.source = {other} outside [0, 4]"
            ))),
        }
    }

    fn external_wind(&self) -> WindSample {
        WindSample {
            u: self.wind_in[0],
            v: self.wind_in[1],
            du: 0.0,
            dv: 0.0,
        }
    }

    fn layout(&self) -> Layout {
        let sites = self
            .sites
            .iter()
            .map(|s| plant_model::Site {
                neutral: s.neutral,
                initial: Some(s.initial),
            })
            .collect();
        Layout { sites }
    }

    /// The model, once initialised (for adapters and tests).
    pub fn model(&self) -> Option<&FarmModel> {
        self.model.as_ref()
    }

    fn push_inputs(&mut self, log: &mut Log) -> Result<(), ModelError> {
        let wind = self.external_wind();
        let external = self.wind_source == wind_source::INPUTS;
        let mean_inputs = if self.mean_source == mean_source::INPUTS && self.model.is_some() {
            let (schedule, warning) = self.input_schedule()?;
            if let Some(w) = warning.filter(|_| !self.warned_direction) {
                self.warned_direction = true;
                log.warning(w);
            }
            let wind = TurningWind::new(schedule, self.turbulence.clone())
                .map_err(|e| ModelError::error(e.to_string()))?;
            Some(WindField::Turning(Arc::new(wind)))
        } else {
            None
        };
        let Some(m) = self.model.as_mut() else {
            return Ok(());
        };
        if let Some(w) = mean_inputs {
            m.set_wind(w);
        }
        for (i, c) in self.controls.iter().enumerate() {
            m.set_controls(i, *c)
                .map_err(|e| ModelError::error(e.to_string()))?;
        }
        if external {
            if wind.u <= 0.0 || wind.u.is_nan() {
                return Err(ModelError::error(format!(
                    "{} = {} m/s must be positive",
                    WIND_IN_U_BOUNDS.name, wind.u
                )));
            }
            m.set_wind(WindField::External(wind));
        }
        Ok(())
    }

    /// Reads the Cp/Ct table and the reference wind from `resources/`, where present.
    fn load_resources(&mut self, dir: &Path) -> Result<(), ModelError> {
        let read = |name: &str| -> Result<Option<String>, ModelError> {
            let path = dir.join(name);
            if !path.exists() {
                return Ok(None);
            }
            std::fs::read_to_string(&path)
                .map(Some)
                .map_err(|e| ModelError::error(format!("cannot read {}: {e}", path.display())))
        };
        let in_file = |name: &str, e: plant_model::ModelError| {
            ModelError::error(format!("{}: {e}", dir.join(name).display()))
        };
        if let Some(text) = read(TABLE_FILE)? {
            self.table = Arc::new(CpCtTable::from_csv(&text).map_err(|e| in_file(TABLE_FILE, e))?);
        }
        if let Some(text) = read(WIND_FILE)? {
            self.reference_wind = Some(Arc::new(
                WindSeries::from_csv(&text).map_err(|e| in_file(WIND_FILE, e))?,
            ));
        }
        self.resources_note = format!("resources at {}", dir.display());
        Ok(())
    }
}

impl CoSimModel for Plant {
    fn variables(resources: Option<&Path>) -> Result<VarTable, ModelError> {
        Ok(variables::variables(&layout_from_resources(resources)?))
    }

    fn instantiate(resources: Option<&Path>, _table: &VarTable) -> Result<Self, ModelError> {
        let layout = layout_from_resources(resources)?;
        let mut plant = Plant::new(&layout);
        if let Some(dir) = resources {
            plant.load_resources(dir)?;
        }
        Ok(plant)
    }

    fmi2_export::table_access!();

    fn exit_initialization(&mut self, log: &mut Log) -> Result<(), ModelError> {
        self.snapshot.check()?;
        let (wind, warnings) = self.wind_field()?;
        for w in warnings {
            log.warning(w);
        }
        let layout = self.layout();
        let mut model = FarmModel::new(&layout, self.params.clone(), wind, self.table.clone())
            .map_err(|e| ModelError::error(e.to_string()))?;
        for (i, c) in self.controls.iter().enumerate() {
            model
                .set_controls(i, *c)
                .map_err(|e| ModelError::error(e.to_string()))?;
        }
        model
            .initialize(0.0)
            .map_err(|e| ModelError::error(e.to_string()))?;
        log.info(
            "logEvents",
            format!(
                "plant initialised: {} turbines, {} states, {:?} mode",
                self.controls.len(),
                model.state_len(),
                model.params().actuation
            ),
        );
        self.model = Some(model);
        self.push_inputs(log)?;
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64, log: &mut Log) -> Result<(), ModelError> {
        if h > MAX_COMMUNICATION_STEP {
            return Err(ModelError::error(format!(
                "communication step h = {h} s above the limit of {MAX_COMMUNICATION_STEP} s"
            )));
        }
        self.push_inputs(log)?;
        let m = self
            .model
            .as_mut()
            .ok_or_else(|| ModelError::error("do_step before initialisation"))?;
        m.step(t, h).map_err(|e| ModelError::error(e.to_string()))?;
        let clamps = m.table_clamp_events();
        if clamps > self.last_clamps && self.last_clamps == 0 {
            log.warning(format!("t = {} s: a Cp/Ct lookup left the table range and was clamped (counted in farm.table_clamps)", t + h));
        }
        self.last_clamps = clamps;
        while let Some(due) = self.snapshot.next_time() {
            if t + h < due - 1e-9 {
                break;
            }
            self.snapshot.written += 1;
            if let Some(m) = self.model.as_ref() {
                let file = self.snapshot.file_at(due);
                write_snapshot(m, Path::new(&file), self.snapshot.spacing)
                    .map_err(|e| ModelError::error(format!("snapshot.file '{file}': {e}")))?;
                log.info(
                    "logEvents",
                    format!("t = {} s: velocity snapshot written to {file}", t + h),
                );
            }
            if self.snapshot.every <= 0.0 {
                break;
            }
        }
        Ok(())
    }
}

/// Writes the farm's velocity field (what a hub at each grid point would see from the current
/// wakes, eq 4) as `x,y,u,v` rows over the farm extent plus 2 D upstream, 10 D downstream and
/// 4 D to each side.
///
/// # Errors
/// I/O.
pub fn write_snapshot(m: &FarmModel, path: &Path, spacing: f64) -> std::io::Result<()> {
    use std::io::Write;
    let d = m.params().rotor.diameter;
    let pos: Vec<[f64; 2]> = m.all_outputs().iter().map(|o| o.position).collect();
    let (x0, x1) = pos.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |a, p| {
        (a.0.min(p[0]), a.1.max(p[0]))
    });
    let (y0, y1) = pos.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |a, p| {
        (a.0.min(p[1]), a.1.max(p[1]))
    });
    let (xa, xb, ya, yb) = (x0 - 2.0 * d, x1 + 10.0 * d, y0 - 4.0 * d, y1 + 4.0 * d);
    let nx = ((xb - xa) / spacing).ceil() as usize + 1;
    let ny = ((yb - ya) / spacing).ceil() as usize + 1;
    let mut out = std::io::BufWriter::new(std::fs::File::create(path)?);
    writeln!(
        out,
        "# velocity field at t = {} s (plant FMU snapshot); turbines at {:?}",
        m.time(),
        pos
    )?;
    writeln!(out, "x [m],y [m],u [m/s],v [m/s]")?;
    for j in 0..ny {
        let y = ya + j as f64 * spacing;
        for i in 0..nx {
            let x = xa + i as f64 * spacing;
            let [u, v] = m.velocity_at(x, y);
            writeln!(out, "{x},{y},{u},{v}")?;
        }
    }
    out.flush()
}
