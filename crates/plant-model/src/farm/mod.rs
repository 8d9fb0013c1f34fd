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

mod culling;
mod dynamics;
mod inflow;
mod integration;
mod params;
#[cfg(test)]
mod tests;

pub use params::{
    ActuationMode, Controls, FarmParams, PlatformParams, RotorParams, TurbineOutputs,
};

use culling::rebuild_candidates;
use dynamics::evaluate;
use integration::{RkBuffers, all_finite};

use crate::ModelError;
use crate::aero::CpCtTable;
use crate::layout::Layout;
use crate::mooring::MooringSystem;
use crate::wake::{self, Boundary, WakeGrid, WakeInit, WakeView};
use crate::wind::{WindField, WindSample};
use std::sync::Arc;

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

/// [`FarmModel::solve_steady`]: the lateral and axial margin of a wake's reach while a platform
/// moves toward its equilibrium \[m].
const STEADY_MARGIN: f64 = 300.0;
/// [`FarmModel::solve_steady`]: fixed-point iterations per platform.
const STEADY_ITERATIONS: usize = 200;
/// [`FarmModel::solve_steady`]: the largest imbalance accepted for a platform at a wake's edge,
/// where the deficit steps \[m].
const STEADY_EDGE_RESIDUAL: f64 = 1.0;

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

    /// Current model time \[s].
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

    /// Time `t0`, every platform at rest and every wake the free stream's at `t0` (the common
    /// start of [`FarmModel::initialize`] and [`FarmModel::solve_steady`]); returns the free
    /// stream.
    ///
    /// # Errors
    /// A non-finite or non-positive wind.
    fn start_at_rest(&mut self, t0: f64) -> Result<WindSample, ModelError> {
        self.time = t0;
        let w = self.wind.at(t0);
        if !(w.u.is_finite() && w.v.is_finite()) || w.u <= 0.0 {
            return Err(ModelError::Input(format!(
                "wind at t = {t0} s: U = {} m/s must be finite and positive",
                w.u
            )));
        }
        let d = self.ctx.params.rotor.diameter;
        for i in 0..self.turbines() {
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
        Ok(w)
    }

    /// Turbine `i`'s inflow, rotor, platform forces and wake boundary in free stream `w` with
    /// the current state (its outputs and scratch values updated).
    fn evaluate_one(&mut self, w: &WindSample, i: usize) {
        dynamics::evaluate_turbine(
            &self.ctx,
            w,
            &self.controls,
            &self.state,
            &mut self.rk.k1,
            &mut self.scratch,
            Some(&mut self.outputs),
            i,
        );
    }

    /// Initialises the wakes at time `t0` from the current positions, controls and wind (see
    /// [`WakeInit`]) and computes the outputs.
    ///
    /// # Errors
    /// A non-finite wind.
    pub fn initialize(&mut self, t0: f64) -> Result<(), ModelError> {
        let w = self.start_at_rest(t0)?;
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

    /// The steady state of the farm at time `t0`: every platform at rest at its mooring
    /// equilibrium under its steady thrust, every wake the analytic steady wake
    /// ([`wake::steady_wake`]) of its rotor. Turbine by turbine from upstream (a rotor's inflow
    /// depends only on the wakes upstream of it), each platform's position, inflow and thrust
    /// are iterated to a fixed point, with `controls(i, v_perp)` the controls of turbine `i`
    /// at rotor-normal wind `v_perp` (an induction that follows the wind, a fixed yaw). The
    /// positions set before the call are the first guesses. Returns the most fixed-point
    /// iterations one turbine needed.
    ///
    /// Axial-induction mode only (in rotor mode the rotor speed would have to settle too). Fixed
    /// platforms (`platform.fixed`) keep their positions. Turbines are taken in the order of
    /// their neutral x: a turbine whose settled position ends upstream of one taken before it
    /// (neighbours at the same neutral x, sway pulling them within a wake's width) does not see
    /// its wake; the dynamic model would.
    ///
    /// # Errors
    /// Rotor mode, a non-finite or non-positive wind, invalid controls, or a platform that does
    /// not settle within `tolerance` \[m] in 200 iterations.
    pub fn solve_steady(
        &mut self,
        t0: f64,
        tolerance: f64,
        mut controls: impl FnMut(usize, f64) -> Controls,
    ) -> Result<usize, ModelError> {
        if self.ctx.params.actuation != ActuationMode::AxialInduction {
            return Err(ModelError::Input(
                "the steady state is solved in axial-induction mode only (actuation_mode = 0)"
                    .into(),
            ));
        }
        let fixed = self.ctx.params.platform.fixed;
        let w = self.start_at_rest(t0)?;
        self.scratch.source_deficit.fill(0.0);
        let d = self.ctx.params.rotor.diameter;
        let order = self.ctx.order.clone();
        let rr = 0.5 * d;
        let mut most = 0;
        let mut done: Vec<usize> = Vec::with_capacity(self.turbines());
        for &i in &order {
            let b = TURBINE_STATES * i;
            let neutral = self.ctx.neutral[i];
            // The settled wakes that can reach the rotor wherever the iteration takes it (the
            // wakes not yet set carry no deficit); the exact truncation test of the inflow
            // decides among them.
            let (xi, yi) = (self.state[b], self.state[b + 1]);
            let candidates: Vec<usize> = done
                .iter()
                .copied()
                .filter(|&q| {
                    let (xq, yq) = (
                        self.state[TURBINE_STATES * q],
                        self.state[TURBINE_STATES * q + 1],
                    );
                    let dx = xi - xq;
                    let (ymax, dmax) = self.scratch.extents[q];
                    dx >= -STEADY_MARGIN
                        && dx <= self.ctx.grids[q].length() + STEADY_MARGIN
                        && (yi - yq).abs() < rr + ymax + 0.5 * dmax + STEADY_MARGIN
                })
                .collect();
            self.scratch.candidates[i] = candidates;
            let mut v_perp = w.u.hypot(w.v);
            let mut settled = false;
            let mut best: Option<(f64, [f64; 2])> = None;
            for iteration in 1..=STEADY_ITERATIONS {
                let c = controls(i, v_perp);
                self.set_controls(i, c)?;
                self.evaluate_one(&w, i);
                let o = &self.outputs[i];
                let target = if fixed {
                    [self.state[b], self.state[b + 1]]
                } else {
                    let offset = self.ctx.mooring.equilibrium(o.thrust);
                    [neutral[0] + offset[0], neutral[1] + offset[1]]
                };
                let moved = (target[0] - self.state[b]).hypot(target[1] - self.state[b + 1]);
                let wind_change = (o.wind_normal - v_perp).abs();
                v_perp = o.wind_normal;
                if moved < tolerance && wind_change < 1e-9 {
                    most = most.max(iteration);
                    settled = true;
                    break;
                }
                if best.is_none_or(|(r, _)| moved < r) {
                    best = Some((moved, [self.state[b], self.state[b + 1]]));
                }
                // Damped more and more when it does not settle (a platform on a wake's edge).
                let relax = match iteration {
                    0..=20 => 1.0,
                    21..=60 => 0.5,
                    61..=120 => 0.25,
                    _ => 0.1,
                };
                self.state[b] += relax * (target[0] - self.state[b]);
                self.state[b + 1] += relax * (target[1] - self.state[b + 1]);
            }
            if !settled {
                // The truncated Gaussian deficit steps at a wake's top-hat edge: a platform there
                // has no fixed point and hovers at the edge (as it does in the dynamic model).
                // The iterate closest to balance stands for it when it is that close.
                match best {
                    Some((residual, p)) if residual <= STEADY_EDGE_RESIDUAL => {
                        self.state[b] = p[0];
                        self.state[b + 1] = p[1];
                        // The controls of the restored position's wind.
                        self.evaluate_one(&w, i);
                        let c = controls(i, self.outputs[i].wind_normal);
                        self.set_controls(i, c)?;
                        most = most.max(STEADY_ITERATIONS);
                    }
                    _ => {
                        return Err(ModelError::Input(format!(
                            "steady state: platform {} does not settle within {tolerance} m in {STEADY_ITERATIONS} iterations (closest {:.3} m)",
                            i + 1,
                            best.map_or(f64::NAN, |b| b.0)
                        )));
                    }
                }
            }
            // The wake from the settled rotor.
            self.evaluate_one(&w, i);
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
            self.scratch.extents[i] = WakeView {
                grid: &self.ctx.grids[i],
                state: &self.state[off..off + len],
                boundary: bc,
            }
            .lateral_extent();
            done.push(i);
        }
        rebuild_candidates(&self.ctx, &self.state, &mut self.scratch, self.culling);
        self.refresh_outputs();
        Ok(most)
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

    /// Farm power, eq (9) \[W].
    pub fn farm_power(&self) -> f64 {
        self.outputs.iter().map(|o| o.power).sum()
    }

    /// Free-stream-plus-wakes velocity at a point `(x, y)` \[m] (what a hub there would see from
    /// the current wakes, point value of the Gaussian profiles combined by eq 4) [m/s].
    pub fn velocity_at(&self, x: f64, y: f64) -> [f64; 2] {
        let w = self.wind.at(self.time);
        inflow::inflow(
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
