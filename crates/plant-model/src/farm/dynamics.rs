//! One evaluation of the farm's right-hand side: per turbine (upstream first) the inflow, the
//! rotor (eqs 6, 10), the platform (eqs 5, 7, 8) and the wake boundary condition; then every
//! wake's transport equations (eqs 1-3).

use super::inflow::inflow;
use super::{Context, Scratch, TURBINE_STATES};
use crate::farm::{ActuationMode, Controls, TurbineOutputs};
use crate::wake::{self, WakeForcing};
use crate::wind::{WindField, WindSample};

/// One evaluation of the farm right-hand side. Fills `ds`, the scratch boundary values and
/// accelerations, and (when given) the turbine outputs.
#[allow(clippy::too_many_arguments)]
pub(super) fn evaluate(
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
pub(super) fn wake_forcing(
    ctx: &Context,
    w: &WindSample,
    s: &[f64],
    sc: &Scratch,
    i: usize,
) -> WakeForcing {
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
pub(super) fn evaluate_turbines(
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
    for &i in &ctx.order {
        evaluate_turbine(ctx, &w, controls, s, ds, sc, outputs.as_deref_mut(), i);
    }
    w
}

/// Turbine `i`'s part of [`evaluate_turbines`] in free stream `w`, with the wakes of `s` (the
/// upstream turbines' scratch values must be current).
#[allow(clippy::too_many_arguments)]
#[inline]
pub(super) fn evaluate_turbine(
    ctx: &Context,
    w: &WindSample,
    controls: &[Controls],
    s: &[f64],
    ds: &mut [f64],
    sc: &mut Scratch,
    outputs: Option<&mut [TurbineOutputs]>,
    i: usize,
) {
    let p = &ctx.params;
    let rr = 0.5 * p.rotor.diameter;
    let half_rho_a = 0.5 * p.rotor.air_density * p.rotor.area();
    let total_mass = p.platform.mass + p.platform.added_mass;
    {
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
            w,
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
        if let Some(out) = outputs {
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
}
