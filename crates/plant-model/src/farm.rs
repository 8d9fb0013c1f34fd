//! The assembled FOWFSim-Dyn farm: state layout, right-hand side, RK4 integration, outputs.
//!
//! Per turbine `i` the platform obeys eq (5) with drag (7), mooring (8) and FOWFSim-Dyn's linear
//! damper: `(m + m_a) dv_i/dt = F_a + F_h + F_m - c_lin v_i`, `dr_i/dt = v_i`, with thrust
//! `F_a = 0.5 rho A Ct |V_rel|^2 n_i` (eq 6) along the rotor normal `n_i = (cos g, sin g)` and
//! `F_h = -C_q |v_i| v_i`. In rotor mode the rigid drivetrain adds
//! `J dw_r/dt = 0.5 rho A V_perp^3 Cp(lambda, beta) / w_r - N tau_g` and the electrical power is
//! eq (10), `P = tau_g N w_r eta_g`; in axial-induction mode `P = 0.5 rho A Cp |V_rel|^3`
//! (mechanical, not capped at rated, as in FOWFSim-Dyn).
//!
//! The state vector is `[x, y, v_x, v_y, w_r]` per turbine followed by each wake's
//! `[y_w | v_wx | v_wy | D_w]` block; it is advanced by classical RK4 at a fixed internal step
//! `dt <= max_step`, independent of the caller's step (`n = ceil(h / max_step)` sub-steps of
//! `h / n`). Inputs are held over a call to [`FarmModel::step`].
//!
//! Turbine pairs that cannot interact (the downstream rotor lies beyond the upstream wake's
//! top-hat edge, or upstream of it) are skipped with a candidate list rebuilt every internal step;
//! the exact truncation test is still applied per evaluation, so culling changes no number.

use crate::aero::{ActuatorDisc, CpCtTable};
use crate::layout::Layout;
use crate::mooring::{MooringParams, MooringSystem};
use crate::wake::{
    self, Boundary, RotorAverage, WakeForcing, WakeGrid, WakeInit, WakeParams, WakeView,
};
use crate::wind::{WindField, WindSample};
use crate::{Bounds, ModelError};
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// How the rotor is driven.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ActuationMode {
    /// Axial induction and yaw (the FOWFSim-Dyn mode used by the paper's optimiser).
    #[default]
    AxialInduction,
    /// Pitch, generator torque and yaw, with the Cp/Ct table and rotor-speed dynamics.
    Rotor,
}

/// Rotor and drivetrain parameters (NREL 5-MW).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RotorParams {
    /// Rotor diameter D [m].
    pub diameter: f64,
    /// Air density [kg/m^3].
    pub air_density: f64,
    /// Drivetrain inertia about the low-speed shaft [kg m^2] (FOWFSim-Dyn 4.3703e7).
    pub drivetrain_inertia: f64,
    /// Gearbox ratio N [-].
    pub gearbox_ratio: f64,
    /// Generator efficiency eta_g [-].
    pub generator_efficiency: f64,
    /// Below this incident speed the axial induction is set to 0 [m/s].
    pub cut_in_speed: f64,
    /// Actuator-disc model of the axial-induction mode.
    pub actuator_disc: ActuatorDisc,
    /// Initial rotor speed in rotor mode [rad/s] (12.1 rpm).
    pub initial_rotor_speed: f64,
}

impl Default for RotorParams {
    fn default() -> Self {
        Self {
            diameter: 126.0,
            air_density: 1.225,
            drivetrain_inertia: 4.3703e7,
            gearbox_ratio: crate::reference::GEARBOX_RATIO,
            generator_efficiency: crate::reference::GENERATOR_EFFICIENCY,
            cut_in_speed: 3.0,
            actuator_disc: ActuatorDisc::Vortex,
            initial_rotor_speed: 12.1 * std::f64::consts::TAU / 60.0,
        }
    }
}

impl RotorParams {
    /// Swept area [m^2].
    pub fn area(&self) -> f64 {
        std::f64::consts::PI * 0.25 * self.diameter * self.diameter
    }
}

/// Platform parameters (OC4 semi-submersible as in FOWFSim-Dyn).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PlatformParams {
    /// Structural mass [kg].
    pub mass: f64,
    /// Horizontal added mass [kg].
    pub added_mass: f64,
    /// Quadratic drag factor C_q = 0.5 rho_w sum Cd A [N s^2/m^2].
    pub drag_factor: f64,
    /// Linear damping [N s/m] (FOWFSim-Dyn's undocumented 1e6 damper).
    pub linear_damping: f64,
    /// Hold every platform at its initial position (fixed-bottom comparison, validation).
    pub fixed: bool,
}

impl PlatformParams {
    /// Range of the linear damper.
    pub const LINEAR_DAMPING: Bounds = Bounds::new("platform.linear_damping", 0.0, 1e10, "N.s/m");
}

impl Default for PlatformParams {
    fn default() -> Self {
        Self {
            mass: 1.4e7,
            added_mass: 8_779_898.6,
            drag_factor: 346_436.0,
            linear_damping: 1.0e6,
            fixed: false,
        }
    }
}

/// All model parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FarmParams {
    /// Actuation mode.
    pub actuation: ActuationMode,
    /// Rotor.
    pub rotor: RotorParams,
    /// Platform.
    pub platform: PlatformParams,
    /// Mooring.
    pub mooring: MooringParams,
    /// Wake.
    pub wake: WakeParams,
    /// Largest internal RK4 step [s] (0 means the default 0.5 s).
    pub max_step: f64,
}

impl Default for FarmParams {
    fn default() -> Self {
        Self {
            actuation: ActuationMode::default(),
            rotor: RotorParams::default(),
            platform: PlatformParams::default(),
            mooring: MooringParams::default(),
            wake: WakeParams::default(),
            max_step: Self::DEFAULT_MAX_STEP,
        }
    }
}

impl FarmParams {
    /// Range of the internal step.
    pub const MAX_STEP: Bounds = Bounds::new("solver.max_step", 1e-3, 2.0, "s");
    /// The default internal step [s].
    pub const DEFAULT_MAX_STEP: f64 = 0.5;

    /// The internal step bound [s].
    pub fn max_step(&self) -> f64 {
        if self.max_step > 0.0 {
            self.max_step
        } else {
            Self::DEFAULT_MAX_STEP
        }
    }

    /// Checks every parameter's physical range.
    ///
    /// # Errors
    /// The first parameter out of range, named with its value and limits.
    pub fn validate(&self) -> Result<(), ModelError> {
        let r = &self.rotor;
        crate::check_range("rotor.diameter", r.diameter, 1.0, 500.0, "m")?;
        crate::check_range("rotor.air_density", r.air_density, 0.5, 2.0, "kg/m3")?;
        crate::check_range(
            "rotor.drivetrain_inertia",
            r.drivetrain_inertia,
            1e3,
            1e10,
            "kg.m2",
        )?;
        crate::check_range("rotor.gearbox_ratio", r.gearbox_ratio, 1.0, 1000.0, "-")?;
        crate::check_range(
            "rotor.generator_efficiency",
            r.generator_efficiency,
            0.1,
            1.0,
            "-",
        )?;
        crate::check_range("rotor.cut_in_speed", r.cut_in_speed, 0.0, 20.0, "m/s")?;
        crate::check_range(
            "rotor.initial_rotor_speed",
            r.initial_rotor_speed,
            0.0,
            10.0,
            "rad/s",
        )?;
        let p = &self.platform;
        crate::check_range("platform.mass", p.mass, 1e3, 1e10, "kg")?;
        crate::check_range("platform.added_mass", p.added_mass, 0.0, 1e10, "kg")?;
        crate::check_range("platform.drag_factor", p.drag_factor, 0.0, 1e9, "N.s2/m2")?;
        PlatformParams::LINEAR_DAMPING.check(p.linear_damping)?;
        self.mooring.validate()?;
        self.wake.validate()?;
        Self::MAX_STEP.check(self.max_step())?;
        Ok(())
    }
}

/// Control inputs of one turbine (SI: rad, N m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Controls {
    /// Axial induction factor (axial-induction mode) [-].
    pub axial_induction: f64,
    /// Collective blade pitch (rotor mode) [rad].
    pub pitch: f64,
    /// Generator torque on the high-speed shaft (rotor mode) [N m].
    pub generator_torque: f64,
    /// Nacelle yaw from +x, positive toward +y [rad].
    pub yaw: f64,
}

impl Default for Controls {
    /// a = 0.3; the stall-side rated trim at 14 m/s for rotor mode (beta = -7.358 deg, rated
    /// generator torque); yaw 0.
    fn default() -> Self {
        Self {
            axial_induction: 0.3,
            pitch: (-7.358f64).to_radians(),
            generator_torque: crate::reference::RATED_GENERATOR_TORQUE,
            yaw: 0.0,
        }
    }
}

impl Controls {
    /// Range of the axial induction.
    pub const AXIAL_INDUCTION: Bounds = Bounds::new("axial_induction", 0.0, 0.5, "-");
    /// Range of the pitch (+-30 deg).
    pub const PITCH: Bounds = Bounds::new(
        "pitch",
        -30.0 * (std::f64::consts::PI / 180.0),
        30.0 * (std::f64::consts::PI / 180.0),
        "rad",
    );
    /// Range of the generator torque.
    pub const GENERATOR_TORQUE: Bounds = Bounds::new("generator_torque", 0.0, 1.0e6, "N.m");
    /// Range of the yaw.
    pub const YAW: Bounds = Bounds::new(
        "yaw",
        -std::f64::consts::FRAC_PI_2,
        std::f64::consts::FRAC_PI_2,
        "rad",
    );

    /// Range limits: (name, value, min, max, unit).
    pub fn limits(&self) -> [(&'static str, f64, f64, f64, &'static str); 4] {
        [
            (Self::AXIAL_INDUCTION, self.axial_induction),
            (Self::PITCH, self.pitch),
            (Self::GENERATOR_TORQUE, self.generator_torque),
            (Self::YAW, self.yaw),
        ]
        .map(|(b, v)| (b.name, v, b.min, b.max, b.unit))
    }
}

/// What one turbine reports after an evaluation.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TurbineOutputs {
    /// Platform position [m].
    pub position: [f64; 2],
    /// Platform velocity [m/s].
    pub velocity: [f64; 2],
    /// Incident effective wind V_i from eq (4) [m/s].
    pub inflow: [f64; 2],
    /// Relative wind V_rel = V_i - v_i [m/s].
    pub relative_wind: [f64; 2],
    /// Rotor-normal wind V_perp = |V_rel| cos(gamma - theta_rel) [m/s].
    pub wind_normal: f64,
    /// Relative yaw gamma - theta_rel [rad].
    pub relative_yaw: f64,
    /// Thrust coefficient.
    pub ct: f64,
    /// Power coefficient.
    pub cp: f64,
    /// Thrust force vector [N].
    pub thrust: [f64; 2],
    /// Reported power [W]: eq (10) in rotor mode, aerodynamic in axial-induction mode.
    pub power: f64,
    /// Aerodynamic (rotor) power [W].
    pub aero_power: f64,
    /// Rotor speed [rad/s] (0 in axial-induction mode, which has no rotor dynamics).
    pub rotor_speed: f64,
    /// Generator speed [rad/s] (N w_r).
    pub generator_speed: f64,
    /// Tip-speed ratio (rotor mode).
    pub tip_speed_ratio: f64,
    /// Horizontal mooring force [N].
    pub mooring_force: [f64; 2],
    /// The Cp/Ct lookup had to clamp (lambda or beta outside the table).
    pub table_clamped: bool,
}

/// Immutable model data shared by every evaluation.
#[derive(Debug, Clone)]
struct Context {
    params: FarmParams,
    neutral: Vec<[f64; 2]>,
    table: Arc<CpCtTable>,
    mooring: MooringSystem,
    /// Wake grid of each turbine; turbines with the same domain length share one grid, so the
    /// stencil coefficients stay in cache.
    grids: Vec<Arc<WakeGrid>>,
    wake_offset: Vec<usize>,
    /// Turbines by neutral x, upstream first.
    order: Vec<usize>,
    expansion_rate: f64,
}

const TURBINE_STATES: usize = 5;

/// Scratch of one evaluation.
#[derive(Debug, Clone)]
struct Scratch {
    boundary: Vec<Boundary>,
    /// Per turbine: inflow deficit fraction `max(0, 1 - |V_i|/|V_inf|)` of the last evaluation
    /// (sets the width of the wake it sheds, [`WakeParams::added_mixing`]).
    source_deficit: Vec<f64>,
    accel: Vec<[f64; 2]>,
    candidates: Vec<Vec<usize>>,
    /// Per wake: largest |y_w| and D_w (rebuilt with the candidate lists).
    extents: Vec<(f64, f64)>,
}

/// RK4 registers besides the state: the stage input, `k1` and `k2 + k3`.
///
/// A stage evaluates the wakes one at a time into `work` (a few kB, cache-resident) and folds
/// the derivative straight into the registers, so the full-length derivative vectors `k2`,
/// `k3`, `k4` never exist and every stage makes a single pass over the large arrays.
#[derive(Debug, Clone)]
struct RkBuffers {
    tmp: Vec<f64>,
    k1: Vec<f64>,
    k23: Vec<f64>,
    /// Derivative of one wake.
    work: Vec<f64>,
    /// Derivatives of the turbine states.
    dturb: Vec<f64>,
}

/// The four evaluations of a classical RK4 step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Stage {
    K1,
    K2,
    K3,
    K4,
}

/// The farm model.
#[derive(Debug, Clone)]
pub struct FarmModel {
    ctx: Context,
    wind: WindField,
    controls: Vec<Controls>,
    state: Vec<f64>,
    rk: RkBuffers,
    backup: Vec<f64>,
    scratch: Scratch,
    outputs: Vec<TurbineOutputs>,
    time: f64,
    clamp_events: u64,
    culling: bool,
}

impl FarmModel {
    /// Builds the model for a layout. Call [`FarmModel::initialize`] before stepping.
    ///
    /// # Errors
    /// Invalid parameters or layout (turbines closer than one rotor diameter).
    pub fn new(
        layout: &Layout,
        params: FarmParams,
        wind: WindField,
        table: Arc<CpCtTable>,
    ) -> Result<Self, ModelError> {
        Self::with_tension_table(layout, params, wind, table, None)
    }

    /// As [`FarmModel::new`], reusing a mooring tension table built for the same line
    /// parameters ([`FarmModel::tension_table`] of another model): many short runs (optimiser
    /// episodes) then skip rebuilding it.
    ///
    /// # Errors
    /// As [`FarmModel::new`].
    pub fn with_tension_table(
        layout: &Layout,
        params: FarmParams,
        wind: WindField,
        table: Arc<CpCtTable>,
        tension: Option<Arc<crate::mooring::TensionTable>>,
    ) -> Result<Self, ModelError> {
        params.validate()?;
        layout.validate(params.rotor.diameter)?;
        let n = layout.len();
        let d = params.rotor.diameter;
        let neutral: Vec<[f64; 2]> = layout.sites.iter().map(|s| s.neutral).collect();
        let x_min = neutral.iter().map(|p| p[0]).fold(f64::INFINITY, f64::min);
        let x_max = neutral
            .iter()
            .map(|p| p[0])
            .fold(f64::NEG_INFINITY, f64::max);
        let span = x_max - x_min;
        let mut unique: std::collections::HashMap<u64, Arc<WakeGrid>> =
            std::collections::HashMap::new();
        let grids: Vec<Arc<WakeGrid>> = neutral
            .iter()
            .map(|p| {
                let domain = 2.0 * span + 7.0 * d - (p[0] - x_min);
                // The grid is a function of the domain length alone: share identical ones.
                let grid = unique.entry(domain.to_bits()).or_insert_with(|| {
                    Arc::new(WakeGrid::new(
                        domain,
                        params.wake.cell_diameters * d,
                        params.wake.end_cells,
                        params.wake.stencil,
                    ))
                });
                Arc::clone(grid)
            })
            .collect();
        let mut wake_offset = Vec::with_capacity(n);
        let mut len = TURBINE_STATES * n;
        for g in &grids {
            wake_offset.push(len);
            len += 4 * g.nodes();
        }
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by(|a, b| neutral[*a][0].total_cmp(&neutral[*b][0]));
        let mooring = match tension {
            Some(t) => MooringSystem::with_table(&params.mooring, t),
            None => MooringSystem::new(&params.mooring)?,
        };
        let expansion_rate = params.wake.expansion_rate();
        let mut state = vec![0.0; len];
        for (i, s) in layout.sites.iter().enumerate() {
            let p = s.initial_position();
            state[TURBINE_STATES * i] = p[0];
            state[TURBINE_STATES * i + 1] = p[1];
            state[TURBINE_STATES * i + 4] = params.rotor.initial_rotor_speed;
        }
        let ctx = Context {
            params,
            neutral,
            table,
            mooring,
            grids,
            wake_offset,
            order,
            expansion_rate,
        };
        let scratch = Scratch {
            boundary: vec![[0.0, 0.0, 0.0, d]; n],
            source_deficit: vec![0.0; n],
            accel: vec![[0.0; 2]; n],
            candidates: vec![Vec::new(); n],
            extents: vec![(0.0, 0.0); n],
        };
        let max_wake = ctx.grids.iter().map(|g| 4 * g.nodes()).max().unwrap_or(0);
        let rk = RkBuffers {
            tmp: vec![0.0; len],
            k1: vec![0.0; len],
            k23: vec![0.0; len],
            work: vec![0.0; max_wake],
            dturb: vec![0.0; TURBINE_STATES * n],
        };
        Ok(Self {
            ctx,
            wind,
            controls: vec![Controls::default(); n],
            rk,
            backup: vec![0.0; len],
            state,
            scratch,
            outputs: vec![TurbineOutputs::default(); n],
            time: 0.0,
            clamp_events: 0,
            culling: true,
        })
    }

    /// Switches the pair culling off (every wake is sampled for every rotor). Results are the
    /// same; this exists for benchmarks and tests.
    pub fn set_pair_culling(&mut self, on: bool) {
        self.culling = on;
    }

    /// The mooring tension table (shareable with models of the same line parameters).
    pub fn tension_table(&self) -> Arc<crate::mooring::TensionTable> {
        self.ctx.mooring.table().clone()
    }

    /// Number of turbines.
    pub fn turbines(&self) -> usize {
        self.controls.len()
    }

    /// Number of states (turbines and wakes).
    pub fn state_len(&self) -> usize {
        self.state.len()
    }

    /// Parameters.
    pub fn params(&self) -> &FarmParams {
        &self.ctx.params
    }

    /// The neutral positions.
    pub fn neutral_positions(&self) -> &[[f64; 2]] {
        &self.ctx.neutral
    }

    /// The wake grid of turbine `i`.
    pub fn wake_grid(&self, i: usize) -> &WakeGrid {
        &self.ctx.grids[i]
    }

    /// A view of turbine `i`'s wake state (as of the last evaluation's boundary values).
    pub fn wake_view(&self, i: usize) -> WakeView<'_> {
        let off = self.ctx.wake_offset[i];
        let n = self.ctx.grids[i].nodes();
        WakeView {
            grid: &self.ctx.grids[i],
            state: &self.state[off..off + 4 * n],
            boundary: self.scratch.boundary[i],
        }
    }

    /// Sets the controls of turbine `i`.
    ///
    /// # Errors
    /// A non-finite or out-of-range value, named with its limits.
    pub fn set_controls(&mut self, i: usize, c: Controls) -> Result<(), ModelError> {
        for (name, v, lo, hi, unit) in c.limits() {
            if !v.is_finite() || v < lo || v > hi {
                return Err(ModelError::Input(format!(
                    "turbine {}: {name} = {v} {unit} outside [{lo}, {hi}] {unit}",
                    i + 1
                )));
            }
        }
        self.controls[i] = c;
        Ok(())
    }

    /// Controls of turbine `i`.
    pub fn controls(&self, i: usize) -> Controls {
        self.controls[i]
    }

    /// Replaces the wind field (e.g. external wind from FMU inputs).
    pub fn set_wind(&mut self, wind: WindField) {
        self.wind = wind;
    }

    /// The wind field.
    pub fn wind(&self) -> &WindField {
        &self.wind
    }

    /// Overrides a platform position (before [`FarmModel::initialize`]).
    pub fn set_position(&mut self, i: usize, p: [f64; 2]) {
        self.state[TURBINE_STATES * i] = p[0];
        self.state[TURBINE_STATES * i + 1] = p[1];
    }

    /// Current model time [s].
    pub fn time(&self) -> f64 {
        self.time
    }

    /// How many Cp/Ct lookups were clamped so far.
    pub fn table_clamp_events(&self) -> u64 {
        self.clamp_events
    }

    /// The free stream at the current time.
    pub fn freestream(&self) -> WindSample {
        self.wind.at(self.time)
    }

    /// Initialises the wakes at time `t0` from the current positions, controls and wind (see
    /// [`WakeInit`]) and computes the outputs.
    ///
    /// # Errors
    /// A non-finite wind.
    pub fn initialize(&mut self, t0: f64) -> Result<(), ModelError> {
        self.time = t0;
        let w = self.wind.at(t0);
        if !(w.u.is_finite() && w.v.is_finite()) || w.u <= 0.0 {
            return Err(ModelError::Input(format!(
                "wind at t = {t0} s: U = {} m/s must be finite and positive",
                w.u
            )));
        }
        let n = self.turbines();
        let d = self.ctx.params.rotor.diameter;
        for i in 0..n {
            let b = TURBINE_STATES * i;
            self.state[b + 2] = 0.0;
            self.state[b + 3] = 0.0;
            let off = self.ctx.wake_offset[i];
            let len = 4 * self.ctx.grids[i].nodes();
            wake::freestream_wake(
                &self.ctx.grids[i],
                d,
                [w.u, w.v],
                self.ctx.expansion_rate,
                &mut self.state[off..off + len],
            );
            self.scratch.boundary[i] = [0.0, w.u, w.v, d];
        }
        rebuild_candidates(&self.ctx, &self.state, &mut self.scratch, self.culling);
        if self.ctx.params.wake.initial == WakeInit::Steady {
            let order = self.ctx.order.clone();
            for &i in &order {
                // Evaluate with the wakes set so far: turbine i's inflow, Ct and boundary value.
                let ds = &mut self.rk.k1;
                evaluate(
                    &self.ctx,
                    &self.wind,
                    &self.controls,
                    t0,
                    &self.state,
                    ds,
                    &mut self.scratch,
                    Some(&mut self.outputs),
                );
                let off = self.ctx.wake_offset[i];
                let len = 4 * self.ctx.grids[i].nodes();
                let bc = self.scratch.boundary[i];
                wake::steady_wake(
                    &self.ctx.grids[i],
                    &bc,
                    w.u,
                    w.v,
                    self.ctx.expansion_rate,
                    &mut self.state[off..off + len],
                );
            }
            rebuild_candidates(&self.ctx, &self.state, &mut self.scratch, self.culling);
        }
        self.refresh_outputs();
        Ok(())
    }

    /// Advances from `t` to `t + h` with the current controls and wind held.
    ///
    /// # Errors
    /// `h` not positive and finite, or a non-finite state (the previous state is kept).
    pub fn step(&mut self, t: f64, h: f64) -> Result<(), ModelError> {
        if !(h.is_finite() && h > 0.0 && t.is_finite()) {
            return Err(ModelError::Input(format!(
                "step from t = {t} s with h = {h} s: h must be positive and finite"
            )));
        }
        let n_sub = ((h / self.ctx.params.max_step()) - 1e-9).ceil().max(1.0) as usize;
        let dt = h / n_sub as f64;
        self.backup.copy_from_slice(&self.state);
        for k in 0..n_sub {
            let ts = t + k as f64 * dt;
            rebuild_candidates(&self.ctx, &self.state, &mut self.scratch, self.culling);
            self.rk4(ts, dt);
        }
        if !all_finite(&self.state) {
            let bad = self.state.iter().position(|v| !v.is_finite()).unwrap_or(0);
            self.state.copy_from_slice(&self.backup);
            let what = if bad < TURBINE_STATES * self.turbines() {
                format!(
                    "turbine {} state {}",
                    bad / TURBINE_STATES + 1,
                    bad % TURBINE_STATES
                )
            } else {
                let i = self
                    .ctx
                    .wake_offset
                    .iter()
                    .rposition(|o| *o <= bad)
                    .unwrap_or(0);
                format!("wake of turbine {}", i + 1)
            };
            return Err(ModelError::Diverged(format!(
                "the state became non-finite ({what}) while stepping from t = {t} s by {h} s; the state at t = {t} s is kept"
            )));
        }
        self.time = t + h;
        self.refresh_outputs();
        Ok(())
    }

    fn rk4(&mut self, t: f64, dt: f64) {
        let (ctx, wind, controls) = (&self.ctx, &self.wind, &self.controls);
        let (state, rk, sc) = (&mut self.state, &mut self.rk, &mut self.scratch);
        rk_stage(ctx, wind, controls, t, dt, Stage::K1, state, rk, sc);
        rk_stage(
            ctx,
            wind,
            controls,
            t + 0.5 * dt,
            dt,
            Stage::K2,
            state,
            rk,
            sc,
        );
        rk_stage(
            ctx,
            wind,
            controls,
            t + 0.5 * dt,
            dt,
            Stage::K3,
            state,
            rk,
            sc,
        );
        rk_stage(ctx, wind, controls, t + dt, dt, Stage::K4, state, rk, sc);
    }

    fn refresh_outputs(&mut self) {
        let ds = &mut self.rk.k1;
        evaluate(
            &self.ctx,
            &self.wind,
            &self.controls,
            self.time,
            &self.state,
            ds,
            &mut self.scratch,
            Some(&mut self.outputs),
        );
        self.clamp_events += self.outputs.iter().filter(|o| o.table_clamped).count() as u64;
    }

    /// Outputs of turbine `i` at the current time.
    pub fn outputs(&self, i: usize) -> &TurbineOutputs {
        &self.outputs[i]
    }

    /// Outputs of all turbines.
    pub fn all_outputs(&self) -> &[TurbineOutputs] {
        &self.outputs
    }

    /// Farm power, eq (9) [W].
    pub fn farm_power(&self) -> f64 {
        self.outputs.iter().map(|o| o.power).sum()
    }

    /// Free-stream-plus-wakes velocity at a point `(x, y)` [m] (what a hub there would see from
    /// the current wakes, point value of the Gaussian profiles combined by eq 4) [m/s].
    pub fn velocity_at(&self, x: f64, y: f64) -> [f64; 2] {
        let w = self.wind.at(self.time);
        inflow(
            &self.ctx,
            &self.state,
            &self.scratch.boundary,
            &self.scratch.source_deficit,
            None,
            [x, y],
            0.0,
            usize::MAX,
            &w,
        )
    }
}

/// Whether every value is finite: `v - v` is 0 for finite `v` and NaN otherwise, and NaN
/// survives the sums. Branch-free over independent lanes, so it vectorises.
#[allow(clippy::eq_op)] // `x - x` is the point: it is NaN exactly when `x` is not finite.
fn all_finite(v: &[f64]) -> bool {
    let mut acc = [0.0f64; 8];
    let mut chunks = v.chunks_exact(8);
    for c in &mut chunks {
        for (a, x) in acc.iter_mut().zip(c) {
            *a += x - x;
        }
    }
    acc.iter().chain(chunks.remainder()).all(|a| a.is_finite())
}

/// Folds the derivative `d` of one stage into the RK4 registers over one block of the state
/// (`x0` the step's initial state, `tmp` the next stage's input). The arithmetic is that of
/// `tmp = x0 + a k` and `x0 += dt/6 (k1 + 2 (k2 + k3) + k4)`, element by element.
#[inline]
fn rk_fold(
    stage: Stage,
    dt: f64,
    d: &[f64],
    x0: &mut [f64],
    tmp: &mut [f64],
    k1: &mut [f64],
    k23: &mut [f64],
) {
    let n = d.len();
    let (x0, tmp, k1, k23) = (&mut x0[..n], &mut tmp[..n], &mut k1[..n], &mut k23[..n]);
    match stage {
        Stage::K1 => {
            let a = 0.5 * dt;
            for j in 0..n {
                k1[j] = d[j];
                tmp[j] = x0[j] + a * d[j];
            }
        }
        Stage::K2 => {
            let a = 0.5 * dt;
            for j in 0..n {
                k23[j] = d[j];
                tmp[j] = x0[j] + a * d[j];
            }
        }
        Stage::K3 => {
            for j in 0..n {
                k23[j] += d[j];
                tmp[j] = x0[j] + dt * d[j];
            }
        }
        Stage::K4 => {
            let c = dt / 6.0;
            for j in 0..n {
                x0[j] += c * (k1[j] + 2.0 * k23[j] + d[j]);
            }
        }
    }
}

/// One RK4 stage: evaluates the right-hand side at the stage input (`state` for `K1`, else
/// `rk.tmp`) and folds it into the registers wake by wake (see [`RkBuffers`]).
///
/// Overwriting `rk.tmp` (or, in `K4`, `state`) block by block is safe: the rotor inflows, the
/// only coupling between blocks, are all computed before the first wake is advanced, a wake's
/// derivative reads only its own block and its turbine's states, and the turbine block is
/// folded last.
#[allow(clippy::too_many_arguments)]
fn rk_stage(
    ctx: &Context,
    wind: &WindField,
    controls: &[Controls],
    t: f64,
    dt: f64,
    stage: Stage,
    state: &mut [f64],
    rk: &mut RkBuffers,
    sc: &mut Scratch,
) {
    let nt = TURBINE_STATES * ctx.neutral.len();
    let w = {
        let input: &[f64] = if stage == Stage::K1 { state } else { &rk.tmp };
        evaluate_turbines(ctx, wind, controls, t, input, &mut rk.dturb, sc, None)
    };
    for i in 0..ctx.neutral.len() {
        let off = ctx.wake_offset[i];
        let m = 4 * ctx.grids[i].nodes();
        let work = &mut rk.work[..m];
        {
            let input: &[f64] = if stage == Stage::K1 { state } else { &rk.tmp };
            let forcing = wake_forcing(ctx, &w, input, sc, i);
            wake::wake_rhs(
                &ctx.grids[i],
                &input[off..off + m],
                &sc.boundary[i],
                &forcing,
                work,
            );
        }
        let r = off..off + m;
        rk_fold(
            stage,
            dt,
            &rk.work[..m],
            &mut state[r.clone()],
            &mut rk.tmp[r.clone()],
            &mut rk.k1[r.clone()],
            &mut rk.k23[r],
        );
    }
    rk_fold(
        stage,
        dt,
        &rk.dturb,
        &mut state[..nt],
        &mut rk.tmp[..nt],
        &mut rk.k1[..nt],
        &mut rk.k23[..nt],
    );
}

fn rebuild_candidates(ctx: &Context, s: &[f64], sc: &mut Scratch, culling: bool) {
    let n = ctx.neutral.len();
    if !culling {
        for (i, list) in sc.candidates.iter_mut().enumerate() {
            list.clear();
            list.extend((0..n).filter(|q| *q != i));
        }
        return;
    }
    let rr = 0.5 * ctx.params.rotor.diameter;
    const MARGIN: f64 = 25.0;
    for (q, e) in sc.extents.iter_mut().enumerate() {
        let off = ctx.wake_offset[q];
        let m = ctx.grids[q].nodes();
        *e = WakeView {
            grid: &ctx.grids[q],
            state: &s[off..off + 4 * m],
            boundary: sc.boundary[q],
        }
        .lateral_extent();
    }
    let extents = &sc.extents;
    for i in 0..n {
        let (xi, yi) = (s[TURBINE_STATES * i], s[TURBINE_STATES * i + 1]);
        let list = &mut sc.candidates[i];
        list.clear();
        for q in 0..n {
            if q == i {
                continue;
            }
            let (xq, yq) = (s[TURBINE_STATES * q], s[TURBINE_STATES * q + 1]);
            let dx = xi - xq;
            if dx < -MARGIN || dx > ctx.grids[q].length() + MARGIN {
                continue;
            }
            let (ymax, dmax) = extents[q];
            if (yi - yq).abs() >= rr + ymax + 0.5 * dmax + MARGIN {
                continue;
            }
            list.push(q);
        }
    }
}

/// Incident wind at `at` from the wakes (eq 4). `candidates = None` scans every wake.
#[allow(clippy::too_many_arguments)]
#[inline]
fn inflow(
    ctx: &Context,
    s: &[f64],
    boundary: &[Boundary],
    source_deficit: &[f64],
    candidates: Option<&[usize]>,
    at: [f64; 2],
    rotor_radius: f64,
    skip: usize,
    w: &WindSample,
) -> [f64; 2] {
    let speed = w.u.hypot(w.v);
    if speed <= 0.0 {
        return [w.u, w.v];
    }
    let n_inf = [w.u / speed, w.v / speed];
    let p = &ctx.params;
    let trunc_r = if rotor_radius > 0.0 {
        rotor_radius
    } else {
        0.5 * p.rotor.diameter
    };
    let mut sum = 0.0;
    let all: Vec<usize>;
    let list: &[usize] = match candidates {
        Some(c) => c,
        None => {
            all = (0..ctx.neutral.len()).collect();
            &all
        }
    };
    for &q in list {
        if q == skip {
            continue;
        }
        let (xq, yq) = (s[TURBINE_STATES * q], s[TURBINE_STATES * q + 1]);
        let dx = at[0] - xq;
        if dx < 0.0 {
            continue;
        }
        let off = ctx.wake_offset[q];
        let m = ctx.grids[q].nodes();
        let view = WakeView {
            grid: &ctx.grids[q],
            state: &s[off..off + 4 * m],
            boundary: boundary[q],
        };
        let Some([yw, vwx, vwy, dw]) = view.sample(dx) else {
            continue;
        };
        let d = (yq + yw - at[1]).abs();
        if d >= trunc_r + 0.5 * dw {
            continue;
        }
        let b = p
            .wake
            .gauss_width_mixed(dx, p.rotor.diameter, source_deficit[q]);
        let f = 0.5 * (0.5 * dw / b) * (0.5 * dw / b);
        let ax = f * (w.u - (s[TURBINE_STATES * q + 2] + vwx));
        let ay = f * (w.v - (s[TURBINE_STATES * q + 3] + vwy));
        let term = if rotor_radius <= 0.0 {
            let g = (-d * d / (2.0 * b * b)).exp();
            (ax * n_inf[0] + ay * n_inf[1]) * g
        } else {
            let shape = wake::rotor_shape_factor(d, rotor_radius, b, p.wake.rotor_points);
            match p.wake.rotor_average {
                RotorAverage::DeficitOnly => (ax * n_inf[0] + ay * n_inf[1]) * shape,
                RotorAverage::FowfsimFullProfile => {
                    let unit = wake::rotor_unit_factor(d, rotor_radius, p.wake.rotor_points);
                    let vbar = [w.u * unit - ax * shape, w.v * unit - ay * shape];
                    speed - (vbar[0] * n_inf[0] + vbar[1] * n_inf[1])
                }
            }
        };
        sum += term * term;
    }
    let mag = (speed - sum.sqrt()).max(0.0);
    [mag * n_inf[0], mag * n_inf[1]]
}

/// One evaluation of the farm right-hand side. Fills `ds`, the scratch boundary values and
/// accelerations, and (when given) the turbine outputs.
#[allow(clippy::too_many_arguments)]
fn evaluate(
    ctx: &Context,
    wind: &WindField,
    controls: &[Controls],
    t: f64,
    s: &[f64],
    ds: &mut [f64],
    sc: &mut Scratch,
    outputs: Option<&mut [TurbineOutputs]>,
) {
    let nt = TURBINE_STATES * ctx.neutral.len();
    let w = evaluate_turbines(ctx, wind, controls, t, s, &mut ds[..nt], sc, outputs);
    for i in 0..ctx.neutral.len() {
        let forcing = wake_forcing(ctx, &w, s, sc, i);
        let off = ctx.wake_offset[i];
        let m = 4 * ctx.grids[i].nodes();
        wake::wake_rhs(
            &ctx.grids[i],
            &s[off..off + m],
            &sc.boundary[i],
            &forcing,
            &mut ds[off..off + m],
        );
    }
}

/// Forcing of turbine `i`'s wake equations (after [`evaluate_turbines`] filled the scratch).
#[inline]
fn wake_forcing(ctx: &Context, w: &WindSample, s: &[f64], sc: &Scratch, i: usize) -> WakeForcing {
    let (du, dv) = if ctx.params.wake.freestream_acceleration {
        (w.du, w.dv)
    } else {
        (0.0, 0.0)
    };
    let b = TURBINE_STATES * i;
    let (vx, vy) = (s[b + 2], s[b + 3]);
    WakeForcing {
        advection: w.u - vx,
        acceleration: [du - sc.accel[i][0], dv - sc.accel[i][1]],
        recovery_target: [w.u - vx, w.v - vy],
        expansion_rate: ctx.expansion_rate,
    }
}

/// The turbine part of an evaluation: inflows, rotors and platforms, upstream first. Writes the
/// turbine-state derivatives `ds` (`TURBINE_STATES` per turbine), the scratch boundary values
/// and accelerations, and (when given) the outputs; returns the free stream at `t`.
#[allow(clippy::too_many_arguments)]
fn evaluate_turbines(
    ctx: &Context,
    wind: &WindField,
    controls: &[Controls],
    t: f64,
    s: &[f64],
    ds: &mut [f64],
    sc: &mut Scratch,
    mut outputs: Option<&mut [TurbineOutputs]>,
) -> WindSample {
    let w = wind.at(t);
    let p = &ctx.params;
    let rr = 0.5 * p.rotor.diameter;
    let half_rho_a = 0.5 * p.rotor.air_density * p.rotor.area();
    let total_mass = p.platform.mass + p.platform.added_mass;
    for &i in &ctx.order {
        let b = TURBINE_STATES * i;
        let (x, y, vx, vy, omega) = (s[b], s[b + 1], s[b + 2], s[b + 3], s[b + 4]);
        let v_in = inflow(
            ctx,
            s,
            &sc.boundary,
            &sc.source_deficit,
            Some(&sc.candidates[i]),
            [x, y],
            rr,
            i,
            &w,
        );
        let free = w.u.hypot(w.v);
        sc.source_deficit[i] = if free > 0.0 {
            (1.0 - v_in[0].hypot(v_in[1]) / free).max(0.0)
        } else {
            0.0
        };
        let c = controls[i];
        let v_rel = [v_in[0] - vx, v_in[1] - vy];
        let speed2 = v_rel[0] * v_rel[0] + v_rel[1] * v_rel[1];
        let speed = speed2.sqrt();
        let theta_rel = v_rel[1].atan2(v_rel[0]);
        let yaw_rel = c.yaw - theta_rel;
        let v_perp = speed * yaw_rel.cos();
        let (ct, cp, omega_dot, power, aero_power, tsr, clamped) = match p.actuation {
            ActuationMode::AxialInduction => {
                let a = if v_in[0] > p.rotor.cut_in_speed {
                    c.axial_induction
                } else {
                    0.0
                };
                let (ct, cp) = p.rotor.actuator_disc.coefficients(a, yaw_rel);
                let pw = half_rho_a * cp * speed2 * speed;
                (ct, cp, 0.0, pw, pw, 0.0, false)
            }
            ActuationMode::Rotor => {
                let vp = v_perp.max(0.1);
                let wr = omega.max(1e-3);
                let tsr = wr * rr / vp;
                let co = ctx.table.lookup(tsr, c.pitch);
                let aero = half_rho_a * vp * vp * vp * co.cp;
                let torque = aero / wr;
                let mut wdot = (torque - p.rotor.gearbox_ratio * c.generator_torque)
                    / p.rotor.drivetrain_inertia;
                if omega <= 0.0 && wdot < 0.0 {
                    wdot = 0.0;
                }
                let pw = c.generator_torque
                    * p.rotor.gearbox_ratio
                    * omega.max(0.0)
                    * p.rotor.generator_efficiency;
                (co.ct, co.cp, wdot, pw, aero, tsr, co.clamped)
            }
        };
        let thrust_mag = half_rho_a * ct * speed2;
        let thrust = [thrust_mag * c.yaw.cos(), thrust_mag * c.yaw.sin()];
        let neutral = ctx.neutral[i];
        let moor = ctx.mooring.force(x - neutral[0], y - neutral[1]);
        let accel = if p.platform.fixed {
            ds[b] = 0.0;
            ds[b + 1] = 0.0;
            [0.0, 0.0]
        } else {
            ds[b] = vx;
            ds[b + 1] = vy;
            let vmag = vx.hypot(vy);
            let cq = p.platform.drag_factor * vmag;
            let cl = p.platform.linear_damping;
            [
                (thrust[0] + moor[0] - (cq + cl) * vx) / total_mass,
                (thrust[1] + moor[1] - (cq + cl) * vy) / total_mass,
            ]
        };
        ds[b + 2] = accel[0];
        ds[b + 3] = accel[1];
        ds[b + 4] = omega_dot;
        sc.accel[i] = accel;
        sc.boundary[i] = wake::rotor_boundary_with_direction(
            &p.wake,
            p.rotor.diameter,
            v_rel,
            theta_rel,
            yaw_rel,
            ct,
        );
        if let Some(out) = outputs.as_deref_mut() {
            out[i] = TurbineOutputs {
                position: [x, y],
                velocity: [vx, vy],
                inflow: v_in,
                relative_wind: v_rel,
                wind_normal: v_perp,
                relative_yaw: yaw_rel,
                ct,
                cp,
                thrust,
                power,
                aero_power,
                rotor_speed: if p.actuation == ActuationMode::Rotor {
                    omega
                } else {
                    0.0
                },
                generator_speed: if p.actuation == ActuationMode::Rotor {
                    omega * p.rotor.gearbox_ratio
                } else {
                    0.0
                },
                tip_speed_ratio: tsr,
                mooring_force: moor,
                table_clamped: clamped,
            };
        }
    }
    w
}

#[cfg(test)]
mod tests {
    use super::*;

    fn model(params: FarmParams, wind: WindField) -> FarmModel {
        let mut m = FarmModel::new(
            &Layout::paper_1x3(),
            params,
            wind,
            Arc::new(CpCtTable::fowfsim()),
        )
        .unwrap();
        m.initialize(0.0).unwrap();
        m
    }

    fn fixed() -> FarmParams {
        FarmParams {
            platform: PlatformParams {
                fixed: true,
                ..Default::default()
            },
            ..Default::default()
        }
    }

    #[test]
    fn grid_sizes_match_fowfsim() {
        let m = model(
            FarmParams::default(),
            WindField::Constant { u: 14.0, v: 0.0 },
        );
        let sizes: Vec<usize> = (0..3).map(|i| m.wake_grid(i).nodes()).collect();
        assert_eq!(sizes, vec![39, 32, 25]);
        assert!((m.wake_grid(0).length() - 4528.125).abs() < 1e-9);
        assert_eq!(m.state_len(), 15 + 4 * 96);
    }

    #[test]
    fn w6_aligned_row_steady_inflow_initial_and_dynamic() {
        for init in [WakeInit::Steady, WakeInit::Freestream] {
            let mut p = fixed();
            p.wake.initial = init;
            let mut m = model(p, WindField::Constant { u: 14.0, v: 0.0 });
            for k in 0..1800 {
                m.step(k as f64, 1.0).unwrap();
            }
            let v: Vec<f64> = m.all_outputs().iter().map(|o| o.inflow[0]).collect();
            assert!((v[0] - 14.0).abs() < 1e-12);
            // Discretised wake (W4 is 0.025 m/s below the analytic 7D value): within 0.05 m/s.
            assert!((v[1] - 11.334).abs() < 0.05, "{init:?}: V2 {}", v[1]);
            assert!((v[2] - 10.555).abs() < 0.05, "{init:?}: V3 {}", v[2]);
        }
    }

    #[test]
    fn steady_initialisation_is_the_analytic_w6() {
        let m = model(fixed(), WindField::Constant { u: 14.0, v: 0.0 });
        let v: Vec<f64> = m.all_outputs().iter().map(|o| o.inflow[0]).collect();
        assert!((v[1] - 11.334).abs() < 5e-3, "{v:?}");
        assert!((v[2] - 10.555).abs() < 5e-3, "{v:?}");
    }

    #[test]
    fn v7_free_floating_turbine_settles_at_the_surge_equilibrium() {
        let mut m = model(
            FarmParams::default(),
            WindField::Constant { u: 14.0, v: 0.0 },
        );
        for k in 0..900 {
            m.step(4.0 * k as f64, 4.0).unwrap();
        }
        let o = m.outputs(0);
        assert!((o.position[0] - 90.92).abs() < 0.1, "x1 {}", o.position[0]);
        assert!((o.thrust[0] - 1.2574e6).abs() < 1e3);
        assert!(o.position[1].abs() < 1e-9);
    }

    #[test]
    fn results_do_not_depend_on_the_communication_step() {
        let run = |h: f64| {
            let mut m = model(
                FarmParams::default(),
                WindField::Constant { u: 14.0, v: 0.0 },
            );
            let n = (200.0 / h).round() as usize;
            for k in 0..n {
                m.step(k as f64 * h, h).unwrap();
            }
            m.outputs(2).position[0]
        };
        // 0.5 s steps and 2 s steps (4 sub-steps of 0.5 s) follow the same RK4 path.
        assert!((run(0.5) - run(2.0)).abs() < 1e-9);
        assert!((run(0.5) - run(0.3)).abs() < 1e-3);
    }

    #[test]
    fn yaw_pushes_the_platform_toward_positive_y_and_deflects_the_wake_negative() {
        let mut m = model(
            FarmParams::default(),
            WindField::Constant { u: 14.0, v: 0.0 },
        );
        m.set_controls(
            0,
            Controls {
                yaw: 10f64.to_radians(),
                ..Controls::default()
            },
        )
        .unwrap();
        for k in 0..1500 {
            m.step(2.0 * k as f64, 2.0).unwrap();
        }
        let y = m.outputs(0).position[1];
        assert!((y - 75.83).abs() < 1.0, "y_eq at 10 deg: {y}");
        let wake_y = m.wake_view(0).sample(882.0).unwrap()[0];
        assert!(wake_y < -5.0, "{wake_y}");
    }

    #[test]
    fn rotor_mode_holds_the_stall_trim_briefly() {
        let p = FarmParams {
            actuation: ActuationMode::Rotor,
            ..fixed()
        };
        let mut m = FarmModel::new(
            &Layout::grid(&crate::GridLayout {
                rows: 1,
                columns: 1,
                spacing_x: 882.0,
                spacing_y: 882.0,
                initial_offset_x: 0.0,
                initial_offset_y: 0.0,
            })
            .unwrap(),
            p,
            WindField::Constant { u: 14.0, v: 0.0 },
            Arc::new(CpCtTable::fowfsim()),
        )
        .unwrap();
        m.initialize(0.0).unwrap();
        let o = *m.outputs(0);
        assert!((o.power - 5.0e6).abs() < 2e4, "{}", o.power);
        assert!((o.ct - 0.6961).abs() < 2e-3, "{}", o.ct);
        m.step(0.0, 1.0).unwrap();
        assert!((m.outputs(0).rotor_speed - o.rotor_speed).abs() < 0.01);
    }

    #[test]
    fn bad_inputs_are_rejected() {
        let mut m = model(
            FarmParams::default(),
            WindField::Constant { u: 14.0, v: 0.0 },
        );
        let e = m
            .set_controls(
                1,
                Controls {
                    yaw: f64::NAN,
                    ..Controls::default()
                },
            )
            .unwrap_err();
        assert!(e.to_string().contains("turbine 2: yaw = NaN"), "{e}");
        assert!(m.step(0.0, 0.0).is_err());
        assert!(m.step(0.0, -1.0).is_err());
        let mut p = FarmParams::default();
        p.mooring.line_length = -1.0;
        assert!(
            FarmModel::new(
                &Layout::paper_1x3(),
                p,
                WindField::Constant { u: 14.0, v: 0.0 },
                Arc::new(CpCtTable::fowfsim())
            )
            .is_err()
        );
    }

    #[test]
    fn fused_rk4_is_classical_rk4() {
        // The stage-by-stage fold must give exactly the textbook sequence of full evaluations.
        let mut m = model(
            FarmParams::default(),
            WindField::Constant { u: 14.0, v: 0.5 },
        );
        m.set_controls(
            0,
            Controls {
                yaw: 0.2,
                ..Controls::default()
            },
        )
        .unwrap();
        m.step(0.0, 20.0).unwrap();
        let mut r = m.clone();
        let (t, dt) = (20.0, 0.5);
        rebuild_candidates(&m.ctx, &m.state, &mut m.scratch, true);
        m.rk4(t, dt);
        let s0 = r.state.clone();
        let len = s0.len();
        let mut k = vec![vec![0.0; len]; 4];
        let mut tmp = s0.clone();
        rebuild_candidates(&r.ctx, &r.state, &mut r.scratch, true);
        for (stage, (ts, a)) in [
            (t, 0.5 * dt),
            (t + 0.5 * dt, 0.5 * dt),
            (t + 0.5 * dt, dt),
            (t + dt, 0.0),
        ]
        .into_iter()
        .enumerate()
        {
            let input = if stage == 0 { s0.clone() } else { tmp.clone() };
            evaluate(
                &r.ctx,
                &r.wind,
                &r.controls,
                ts,
                &input,
                &mut k[stage],
                &mut r.scratch,
                None,
            );
            for i in 0..len {
                tmp[i] = s0[i] + a * k[stage][i];
            }
        }
        let c = dt / 6.0;
        for i in 0..len {
            assert_eq!(
                m.state[i],
                s0[i] + c * (k[0][i] + 2.0 * (k[1][i] + k[2][i]) + k[3][i]),
                "state {i}"
            );
        }
    }

    #[test]
    fn all_finite_finds_any_bad_value() {
        for len in [0, 1, 7, 8, 9, 23] {
            let v = vec![1.5; len];
            assert!(all_finite(&v));
            for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                for at in 0..len {
                    let mut w = v.clone();
                    w[at] = bad;
                    assert!(!all_finite(&w), "len {len}, {bad} at {at}");
                }
            }
        }
    }

    #[test]
    fn culling_changes_no_number() {
        // A 3x3 grid whose rows are 3D apart: the candidate lists keep every pair that the
        // truncation test can accept, so a scan over all wakes gives the same inflow.
        let l = Layout::grid(&crate::GridLayout {
            rows: 3,
            columns: 3,
            spacing_x: 882.0,
            spacing_y: 378.0,
            initial_offset_x: 84.0,
            initial_offset_y: 0.0,
        })
        .unwrap();
        let mut m = FarmModel::new(
            &l,
            FarmParams::default(),
            WindField::Constant { u: 14.0, v: 0.5 },
            Arc::new(CpCtTable::fowfsim()),
        )
        .unwrap();
        m.initialize(0.0).unwrap();
        for k in 0..100 {
            m.step(k as f64, 1.0).unwrap();
        }
        let w = m.freestream();
        for i in 0..9 {
            let o = m.outputs(i);
            let full = inflow(
                &m.ctx,
                &m.state,
                &m.scratch.boundary,
                &m.scratch.source_deficit,
                None,
                o.position,
                63.0,
                i,
                &w,
            );
            assert!((full[0] - o.inflow[0]).abs() < 1e-12 && (full[1] - o.inflow[1]).abs() < 1e-12);
        }
    }
}
