//! Classical RK4 at a fixed internal step, fused so that each stage makes one pass over the
//! large wake arrays (see [`RkBuffers`]), and the finiteness check of the state.

use super::dynamics::{evaluate_turbines, wake_forcing};
use super::{Context, FarmModel, Scratch, TURBINE_STATES};
use crate::farm::Controls;
use crate::wake;
use crate::wind::WindField;

/// RK4 registers besides the state: the stage input, `k1` and `k2 + k3`.
///
/// A stage evaluates the wakes one at a time into `work` (a few kB, cache-resident) and folds
/// the derivative straight into the registers, so the full-length derivative vectors `k2`,
/// `k3`, `k4` never exist and every stage makes a single pass over the large arrays.
#[derive(Debug, Clone)]
pub(super) struct RkBuffers {
    pub(super) tmp: Vec<f64>,
    pub(super) k1: Vec<f64>,
    pub(super) k23: Vec<f64>,
    /// Derivative of one wake.
    pub(super) work: Vec<f64>,
    /// Derivatives of the turbine states.
    pub(super) dturb: Vec<f64>,
}

/// The four evaluations of a classical RK4 step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Stage {
    K1,
    K2,
    K3,
    K4,
}

impl FarmModel {
    /// One RK4 step of `dt` from `t`.
    pub(super) fn rk4(&mut self, t: f64, dt: f64) {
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
        // A rotor braked to standstill stays there: the stages' guard keeps the derivative from
        // pushing a stopped rotor backwards, and this keeps a step from overshooting past zero.
        for i in 0..ctx.neutral.len() {
            let w = &mut state[TURBINE_STATES * i + 4];
            if *w < 0.0 {
                *w = 0.0;
            }
        }
    }
}

/// Whether every value is finite: `v - v` is 0 for finite `v` and NaN otherwise, and NaN
/// survives the sums. Branch-free over independent lanes, so it vectorises.
#[allow(clippy::eq_op)] // `x - x` is the point: it is NaN exactly when `x` is not finite.
pub(super) fn all_finite(v: &[f64]) -> bool {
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
pub(super) fn rk_fold(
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
pub(super) fn rk_stage(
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
