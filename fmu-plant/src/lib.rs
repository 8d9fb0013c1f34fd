//! The FOWFSim-Dyn farm plant as an FMI 2.0 Co-Simulation FMU: a thin adapter over
//! [`plant_model`].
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
use plant_model::wind::{VonKarmanParams, WindField, WindSample, WindSeries};
use std::path::Path;
use std::sync::Arc;

/// Layout file name inside `resources/`.
pub const FARM_FILE: &str = "farm.toml";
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
    match resources {
        Some(dir) => {
            let path = dir.join(FARM_FILE);
            if !path.exists() {
                return Ok(Layout::paper_1x3());
            }
            let text = std::fs::read_to_string(&path)
                .map_err(|e| ModelError::error(format!("cannot read {}: {e}", path.display())))?;
            Layout::from_toml(&text)
                .map_err(|e| ModelError::error(format!("{}: {e}", path.display())))
        }
        None => Ok(Layout::paper_1x3()),
    }
}

/// Range of the `wind_in.u` input [m/s].
pub const WIND_IN_U_BOUNDS: plant_model::Bounds =
    plant_model::Bounds::new("wind_in.u", 0.0, 80.0, "m/s");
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
    /// Written already.
    pub done: bool,
}

impl Default for Snapshot {
    fn default() -> Self {
        Self {
            time: -1.0,
            file: String::new(),
            spacing: 10.0,
            done: false,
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

    fn wind_field(&self) -> Result<WindField, ModelError> {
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

    fn push_inputs(&mut self) -> Result<(), ModelError> {
        let wind = self.external_wind();
        let external = self.wind_source == wind_source::INPUTS;
        let Some(m) = self.model.as_mut() else {
            return Ok(());
        };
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
        let wind = self.wind_field()?;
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
        self.push_inputs()?;
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64, log: &mut Log) -> Result<(), ModelError> {
        if h > MAX_COMMUNICATION_STEP {
            return Err(ModelError::error(format!(
                "communication step h = {h} s above the limit of {MAX_COMMUNICATION_STEP} s"
            )));
        }
        self.push_inputs()?;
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
        let snap = &self.snapshot;
        if !snap.done && snap.time >= 0.0 && t + h >= snap.time - 1e-9 && !snap.file.is_empty() {
            self.snapshot.done = true;
            if let Some(m) = self.model.as_ref() {
                let file = &self.snapshot.file;
                write_snapshot(m, Path::new(file), self.snapshot.spacing)
                    .map_err(|e| ModelError::error(format!("snapshot.file '{file}': {e}")))?;
                log.info(
                    "logEvents",
                    format!("t = {} s: velocity snapshot written to {file}", t + h),
                );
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

fmi2_export::export_fmu!(Plant);
