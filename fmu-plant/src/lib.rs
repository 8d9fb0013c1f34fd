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
use plant_model::farm::{ActuationMode, Controls, FarmModel, FarmParams};
use plant_model::wake::{RotorAverage, RotorBoundary, Stencil, WakeInit};
use plant_model::wind::{VonKarmanParams, WindField, WindSample, WindSeries};
use std::collections::HashMap;
use std::path::Path;
use std::sync::Arc;
use variables::{vr, wind_source};

/// Layout file name inside `resources/`.
pub const FARM_FILE: &str = "farm.toml";
/// Cp/Ct table file name inside `resources/`.
pub const TABLE_FILE: &str = "cp_ct.csv";
/// Longest communication step accepted [s] (one day; longer steps are almost surely a unit
/// mistake, and would be sub-stepped for minutes).
pub const MAX_COMMUNICATION_STEP: f64 = 86_400.0;
/// Reference wind file name inside `resources/`.
pub const WIND_FILE: &str = "wind_reference.csv";

/// Reads the layout from `resources/farm.toml`, or the paper's 1x3 row when there is no
/// resources folder.
///
/// # Errors
/// An unreadable or invalid farm file, with its path.
pub fn layout_from_resources(resources: Option<&Path>) -> Result<Layout, String> {
    match resources {
        Some(dir) => {
            let path = dir.join(FARM_FILE);
            if !path.exists() {
                return Ok(Layout::paper_1x3());
            }
            let text = std::fs::read_to_string(&path)
                .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
            Layout::from_toml(&text).map_err(|e| format!("{}: {e}", path.display()))
        }
        None => Ok(Layout::paper_1x3()),
    }
}

/// The plant instance.
#[derive(Clone)]
pub struct Plant {
    n: usize,
    /// Current value of every parameter and input, by value reference.
    values: HashMap<u32, f64>,
    table: Arc<CpCtTable>,
    reference_wind: Option<Arc<WindSeries>>,
    resources_note: String,
    model: Option<FarmModel>,
    last_clamps: u64,
    snapshot_file: String,
    snapshot_done: bool,
}

impl Plant {
    fn value(&self, vr: u32) -> f64 {
        self.values.get(&vr).copied().unwrap_or(f64::NAN)
    }

    fn flag(&self, vr: u32) -> bool {
        self.value(vr) != 0.0
    }

    fn controls(&self, i: usize) -> Controls {
        let b = vr::TURBINE * (i as u32 + 1);
        Controls {
            axial_induction: self.value(b + vr::T_AXIAL_INDUCTION),
            pitch: self.value(b + vr::T_PITCH),
            generator_torque: self.value(b + vr::T_TORQUE),
            yaw: self.value(b + vr::T_YAW),
        }
    }

    #[allow(clippy::field_reassign_with_default)]
    fn params(&self) -> FarmParams {
        let mut p = FarmParams::default();
        p.actuation = if self.value(vr::ACTUATION_MODE) as i32 == 1 {
            ActuationMode::Rotor
        } else {
            ActuationMode::AxialInduction
        };
        p.mooring.line_length = self.value(vr::LINE_LENGTH);
        p.platform.linear_damping = self.value(vr::LINEAR_DAMPING);
        p.platform.fixed = self.flag(vr::PLATFORM_FIXED);
        p.wake.expansion_constant = self.value(vr::WAKE_EXPANSION);
        p.wake.reference_speed = self.value(vr::WAKE_REFERENCE_SPEED);
        p.wake.sigma_slope = self.value(vr::WAKE_SIGMA_SLOPE);
        p.wake.sigma_intercept = self.value(vr::WAKE_SIGMA_INTERCEPT);
        p.wake.added_mixing = self.value(vr::WAKE_ADDED_MIXING);
        p.wake.initial_diameter_factor = self.value(vr::WAKE_INITIAL_DIAMETER);
        p.wake.stencil = if self.flag(vr::WAKE_CENTRAL) {
            Stencil::Central
        } else {
            Stencil::Upwind
        };
        p.wake.rotor_points = self.value(vr::WAKE_ROTOR_POINTS) as usize;
        p.wake.rotor_average = if self.flag(vr::WAKE_FOWFSIM_AVERAGE) {
            RotorAverage::FowfsimFullProfile
        } else {
            RotorAverage::DeficitOnly
        };
        p.wake.clamp_ct = self.flag(vr::WAKE_CLAMP_CT);
        p.wake.boundary = if self.value(vr::WAKE_BOUNDARY) as i32 == 1 {
            RotorBoundary::Bastankhah
        } else {
            RotorBoundary::Jimenez
        };
        p.wake.initial = if self.flag(vr::WAKE_STEADY_INITIAL) {
            WakeInit::Steady
        } else {
            WakeInit::Freestream
        };
        p.wake.freestream_acceleration = self.flag(vr::WAKE_FREESTREAM_ACCEL);
        p.max_step = self.value(vr::MAX_STEP);
        p
    }

    fn wind_field(&self) -> Result<WindField, ModelError> {
        let source = self.value(vr::WIND_SOURCE) as i32;
        match source {
            wind_source::CONSTANT => Ok(WindField::Constant {
                u: self.value(vr::WIND_MEAN_U),
                v: self.value(vr::WIND_MEAN_V),
            }),
            wind_source::VON_KARMAN => {
                let p = VonKarmanParams {
                    mean_u: self.value(vr::WIND_MEAN_U),
                    mean_v: self.value(vr::WIND_MEAN_V),
                    turbulence_intensity: self.value(vr::WIND_TI),
                    length_scale: self.value(vr::WIND_LENGTH_SCALE),
                    seed: self.value(vr::WIND_SEED) as u64,
                    duration: self.value(vr::WIND_DURATION),
                    dt: self.value(vr::WIND_SAMPLE_INTERVAL),
                };
                let s = p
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
            other => Err(ModelError::error(format!(
                "wind.source = {other} outside [0, 3]"
            ))),
        }
    }

    fn external_wind(&self) -> WindSample {
        WindSample {
            u: self.value(vr::WIND_IN_U),
            v: self.value(vr::WIND_IN_V),
            du: 0.0,
            dv: 0.0,
        }
    }

    fn layout(&self) -> Layout {
        let sites = (0..self.n)
            .map(|i| {
                let b = vr::TURBINE * (i as u32 + 1);
                plant_model::Site {
                    neutral: [
                        self.value(b + vr::T_NEUTRAL_X),
                        self.value(b + vr::T_NEUTRAL_Y),
                    ],
                    initial: Some([
                        self.value(b + vr::T_INITIAL_X),
                        self.value(b + vr::T_INITIAL_Y),
                    ]),
                }
            })
            .collect();
        Layout { sites }
    }

    /// The model, once initialised (for adapters and tests).
    pub fn model(&self) -> Option<&FarmModel> {
        self.model.as_ref()
    }

    fn push_inputs(&mut self) -> Result<(), ModelError> {
        let controls: Vec<Controls> = (0..self.n).map(|i| self.controls(i)).collect();
        let wind = self.external_wind();
        let external = self.value(vr::WIND_SOURCE) as i32 == wind_source::INPUTS;
        let Some(m) = self.model.as_mut() else {
            return Ok(());
        };
        for (i, c) in controls.into_iter().enumerate() {
            m.set_controls(i, c)
                .map_err(|e| ModelError::error(e.to_string()))?;
        }
        if external {
            if wind.u <= 0.0 || wind.u.is_nan() {
                return Err(ModelError::error(format!(
                    "wind_in.u = {} m/s must be positive",
                    wind.u
                )));
            }
            m.set_wind(WindField::External(wind));
        }
        Ok(())
    }
}

impl CoSimModel for Plant {
    fn variables(resources: Option<&Path>) -> Result<VarTable, String> {
        Ok(variables::variables(&layout_from_resources(resources)?))
    }

    fn instantiate(resources: Option<&Path>, table: &VarTable) -> Result<Self, ModelError> {
        let layout = layout_from_resources(resources).map_err(ModelError::error)?;
        let values = table
            .variables
            .iter()
            .filter_map(|v| v.start_as_f64().map(|s| (v.vr, s)))
            .collect();
        let mut cp_table = None;
        let mut reference_wind = None;
        let resources_note = match resources {
            Some(dir) => {
                let t = dir.join(TABLE_FILE);
                if t.exists() {
                    let text = std::fs::read_to_string(&t).map_err(|e| {
                        ModelError::error(format!("cannot read {}: {e}", t.display()))
                    })?;
                    cp_table =
                        Some(Arc::new(CpCtTable::from_csv(&text).map_err(|e| {
                            ModelError::error(format!("{}: {e}", t.display()))
                        })?));
                }
                let w = dir.join(WIND_FILE);
                if w.exists() {
                    let text = std::fs::read_to_string(&w).map_err(|e| {
                        ModelError::error(format!("cannot read {}: {e}", w.display()))
                    })?;
                    reference_wind =
                        Some(Arc::new(WindSeries::from_csv(&text).map_err(|e| {
                            ModelError::error(format!("{}: {e}", w.display()))
                        })?));
                }
                format!("resources at {}", dir.display())
            }
            None => "no resource location given".to_string(),
        };
        Ok(Self {
            n: layout.len(),
            values,
            table: cp_table.unwrap_or_else(|| Arc::new(CpCtTable::fowfsim())),
            reference_wind,
            resources_note,
            model: None,
            last_clamps: 0,
            snapshot_file: String::new(),
            snapshot_done: false,
        })
    }

    fn set_real(&mut self, vr: u32, value: f64) -> Result<(), ModelError> {
        self.values.insert(vr, value);
        Ok(())
    }

    fn get_real(&self, vr: u32) -> Result<f64, ModelError> {
        let Some(m) = &self.model else {
            // Before initialisation: parameters and inputs answer their values, outputs the
            // initial positions and zeros.
            if let Some(v) = self.values.get(&vr) {
                return Ok(*v);
            }
            if vr >= vr::TURBINE {
                let b = vr - vr % vr::TURBINE;
                return Ok(match vr % vr::TURBINE {
                    vr::T_X => self.value(b + vr::T_INITIAL_X),
                    vr::T_Y => self.value(b + vr::T_INITIAL_Y),
                    _ => 0.0,
                });
            }
            return Ok(0.0);
        };
        if vr >= vr::TURBINE {
            let i = (vr / vr::TURBINE) as usize - 1;
            let o = m.outputs(i);
            let val =
                match vr % vr::TURBINE {
                    vr::T_X => o.position[0],
                    vr::T_Y => o.position[1],
                    vr::T_VX => o.velocity[0],
                    vr::T_VY => o.velocity[1],
                    vr::T_WIND_NORMAL => o.wind_normal,
                    vr::T_WIND_SPEED => o.inflow[0].hypot(o.inflow[1]),
                    vr::T_ROTOR_SPEED => o.rotor_speed,
                    vr::T_GENERATOR_SPEED => o.generator_speed,
                    vr::T_THRUST => o.thrust[0].hypot(o.thrust[1]),
                    vr::T_POWER => o.power,
                    vr::T_CT => o.ct,
                    vr::T_CP => o.cp,
                    vr::T_RELATIVE_YAW => o.relative_yaw,
                    vr::T_INFLOW_U => o.inflow[0],
                    vr::T_INFLOW_V => o.inflow[1],
                    _ => {
                        return self.values.get(&vr).copied().ok_or_else(|| {
                            ModelError::error(format!("unknown value reference {vr}"))
                        });
                    }
                };
            return Ok(val);
        }
        match vr {
            vr::FARM_POWER => Ok(m.farm_power()),
            vr::WIND_U => Ok(m.freestream().u),
            vr::WIND_V => Ok(m.freestream().v),
            _ => self
                .values
                .get(&vr)
                .copied()
                .ok_or_else(|| ModelError::error(format!("unknown value reference {vr}"))),
        }
    }

    fn set_integer(&mut self, vr: u32, value: i32) -> Result<(), ModelError> {
        self.values.insert(vr, f64::from(value));
        Ok(())
    }

    fn get_integer(&self, vr: u32) -> Result<i32, ModelError> {
        if vr == vr::TABLE_CLAMPS {
            return Ok(self.last_clamps.min(i32::MAX as u64) as i32);
        }
        self.values
            .get(&vr)
            .map(|v| *v as i32)
            .ok_or_else(|| ModelError::error(format!("unknown value reference {vr}")))
    }

    fn set_boolean(&mut self, vr: u32, value: bool) -> Result<(), ModelError> {
        self.values.insert(vr, if value { 1.0 } else { 0.0 });
        Ok(())
    }

    fn get_boolean(&self, vr: u32) -> Result<bool, ModelError> {
        self.values
            .get(&vr)
            .map(|v| *v != 0.0)
            .ok_or_else(|| ModelError::error(format!("unknown value reference {vr}")))
    }

    fn set_string(&mut self, vr: u32, value: &str) -> Result<(), ModelError> {
        if vr != vr::SNAPSHOT_FILE {
            return Err(ModelError::error(format!(
                "unknown String value reference {vr}"
            )));
        }
        self.snapshot_file = value.to_string();
        Ok(())
    }

    fn get_string(&self, vr: u32) -> Result<String, ModelError> {
        if vr != vr::SNAPSHOT_FILE {
            return Err(ModelError::error(format!(
                "unknown String value reference {vr}"
            )));
        }
        Ok(self.snapshot_file.clone())
    }

    fn exit_initialization(&mut self, log: &mut Log) -> Result<(), ModelError> {
        let params = self.params();
        let wind = self.wind_field()?;
        let layout = self.layout();
        let mut model = FarmModel::new(&layout, params, wind, self.table.clone())
            .map_err(|e| ModelError::error(e.to_string()))?;
        for i in 0..self.n {
            model
                .set_controls(i, self.controls(i))
                .map_err(|e| ModelError::error(e.to_string()))?;
        }
        model
            .initialize(0.0)
            .map_err(|e| ModelError::error(e.to_string()))?;
        log.info(
            "logEvents",
            format!(
                "plant initialised: {} turbines, {} states, {:?} mode",
                self.n,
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
        let when = self.value(vr::SNAPSHOT_TIME);
        if !self.snapshot_done
            && when >= 0.0
            && t + h >= when - 1e-9
            && !self.snapshot_file.is_empty()
        {
            self.snapshot_done = true;
            let spacing = self.value(vr::SNAPSHOT_SPACING);
            if let Some(m) = self.model.as_ref() {
                write_snapshot(m, Path::new(&self.snapshot_file), spacing).map_err(|e| {
                    ModelError::error(format!("snapshot.file '{}': {e}", self.snapshot_file))
                })?;
                log.info(
                    "logEvents",
                    format!(
                        "t = {} s: velocity snapshot written to {}",
                        t + h,
                        self.snapshot_file
                    ),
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
