//! The wake transport equations (1)-(3) by the method of lines, the rotor boundary condition
//! (Jimenez or Bastankhah skew) and the initial wake states (analytic steady or free stream).

use super::{Boundary, RotorBoundary, WakeGrid, WakeParams};

/// Inputs of one wake's right-hand side.
#[derive(Debug, Clone, Copy)]
pub struct WakeForcing {
    /// Advection speed `U_inf - v_x,i` [m/s].
    pub advection: f64,
    /// `dV_inf/dt - dv_i/dt` [m/s^2].
    pub acceleration: [f64; 2],
    /// `V_inf - v_i` [m/s]: the velocity the wake recovers toward, in the platform frame.
    pub recovery_target: [f64; 2],
    /// `k_t` [m/s].
    pub expansion_rate: f64,
}

/// Spatial derivative of field `f` at the first and last state nodes (node 0 uses the rotor
/// boundary value `left`, the last node has no right neighbour).
#[inline]
fn end_gradients(grid: &WakeGrid, f: &[f64], left: f64) -> (f64, f64) {
    let n = f.len();
    let [k0, k1, k2] = &grid.coef;
    let right0 = if n > 1 { f[1] } else { 0.0 };
    let g0 = k0[0] * left + k1[0] * f[0] + k2[0] * right0;
    let j = n - 1;
    let lj = if j == 0 { left } else { f[j - 1] };
    let gl = k0[j] * lj + k1[j] * f[j] + k2[j] * 0.0;
    (g0, gl)
}

/// The interior nodes `1..n-1` of [`wake_rhs`]: one branch-free pass over equal-length slices
/// (so it vectorises) computing all four fields, which share their loads and the recovery rate
/// `2 k_t / D_w`. `MID = false` drops the centre coefficient, for grids where it is exactly zero
/// at every interior node (central differences): the term it drops is `0 * f[j]`.
#[inline(always)]
fn rhs_interior<const MID: bool>(
    grid: &WakeGrid,
    state: &[f64],
    dstate: &mut [f64],
    forcing: &WakeForcing,
) {
    let n = grid.nodes();
    let m = n - 2;
    let c = forcing.advection;
    let kt = forcing.expansion_rate;
    let two_kt = 2.0 * kt;
    let [ax, ay] = forcing.acceleration;
    let [wx, wy] = forcing.recovery_target;
    let [k0, k1, k2] = &grid.coef;
    let (k0, k1, k2) = (&k0[1..m + 1], &k1[1..m + 1], &k2[1..m + 1]);
    // Field f's values at nodes j-1, j, j+1 for interior node j + 1 of the loop below.
    let shifted = |f: usize| {
        let x = &state[f * n..(f + 1) * n];
        (&x[..m], &x[1..m + 1], &x[2..m + 2])
    };
    let (yl, ym, yr) = shifted(0);
    let (xl, xm, xr) = shifted(1);
    let (vl, vm, vr) = shifted(2);
    let (dl, dm, dr) = shifted(3);
    let (dy, rest) = dstate[..4 * n].split_at_mut(n);
    let (dvx, rest) = rest.split_at_mut(n);
    let (dvy, ddw) = rest.split_at_mut(n);
    let (dy, dvx, dvy, ddw) = (
        &mut dy[1..m + 1],
        &mut dvx[1..m + 1],
        &mut dvy[1..m + 1],
        &mut ddw[1..m + 1],
    );
    let grad = |j: usize, l: &[f64], mid: &[f64], r: &[f64]| {
        if MID {
            k0[j] * l[j] + k1[j] * mid[j] + k2[j] * r[j]
        } else {
            k0[j] * l[j] + k2[j] * r[j]
        }
    };
    for j in 0..m {
        let rec = two_kt / dm[j];
        dy[j] = vm[j] - c * grad(j, yl, ym, yr);
        dvx[j] = ax + rec * (wx - xm[j]) - c * grad(j, xl, xm, xr);
        dvy[j] = ay + rec * (wy - vm[j]) - c * grad(j, vl, vm, vr);
        ddw[j] = kt - c * grad(j, dl, dm, dr);
    }
}

/// Right-hand side of eqs (1)-(3) for one wake: writes `dstate` (same layout as the state).
pub fn wake_rhs(
    grid: &WakeGrid,
    state: &[f64],
    boundary: &Boundary,
    forcing: &WakeForcing,
    dstate: &mut [f64],
) {
    let n = grid.nodes();
    if n >= 3 {
        if grid.interior_mid_zero {
            rhs_interior::<false>(grid, state, dstate, forcing);
        } else {
            rhs_interior::<true>(grid, state, dstate, forcing);
        }
    }
    // The end nodes use the boundary/backward rules, with the same expressions.
    let c = forcing.advection;
    let kt = forcing.expansion_rate;
    let two_kt = 2.0 * kt;
    let [ax, ay] = forcing.acceleration;
    let [wx, wy] = forcing.recovery_target;
    let (y, rest) = state[..4 * n].split_at(n);
    let (vx, rest) = rest.split_at(n);
    let (vy, dw) = rest.split_at(n);
    let ends = [
        end_gradients(grid, y, boundary[0]),
        end_gradients(grid, vx, boundary[1]),
        end_gradients(grid, vy, boundary[2]),
        end_gradients(grid, dw, boundary[3]),
    ];
    let mut node = |j: usize, g: [f64; 4]| {
        let rec = two_kt / dw[j];
        dstate[j] = vy[j] - c * g[0];
        dstate[n + j] = ax + rec * (wx - vx[j]) - c * g[1];
        dstate[2 * n + j] = ay + rec * (wy - vy[j]) - c * g[2];
        dstate[3 * n + j] = kt - c * g[3];
    };
    node(0, ends.map(|e| e.0));
    if n >= 2 {
        node(n - 1, ends.map(|e| e.1));
    }
}

/// Rotor boundary values from the rotor's relative wind, relative yaw and thrust coefficient.
pub fn rotor_boundary(
    p: &WakeParams,
    rotor_diameter: f64,
    v_rel: [f64; 2],
    yaw_rel: f64,
    ct: f64,
) -> Boundary {
    rotor_boundary_with_direction(
        p,
        rotor_diameter,
        v_rel,
        v_rel[1].atan2(v_rel[0]),
        yaw_rel,
        ct,
    )
}

/// [`rotor_boundary`] for a caller that already has the direction `theta_rel = atan2(v_rel)`.
#[inline]
pub(crate) fn rotor_boundary_with_direction(
    p: &WakeParams,
    rotor_diameter: f64,
    v_rel: [f64; 2],
    theta_rel: f64,
    yaw_rel: f64,
    ct: f64,
) -> Boundary {
    let speed = v_rel[0].hypot(v_rel[1]);
    let ct_bc = if p.clamp_ct { ct.min(1.0) } else { ct };
    let (mag, skew) = match p.boundary {
        RotorBoundary::Jimenez => {
            let c = yaw_rel.cos();
            (
                speed * (1.0 - ct_bc).abs().sqrt(),
                -c * c * yaw_rel.sin() * ct_bc / 2.0,
            )
        }
        RotorBoundary::Bastankhah => {
            let c = yaw_rel.cos();
            let s = (1.0 - ct_bc.min(1.0)).max(0.0).sqrt();
            let inner = (1.0 - ct_bc * c).max(0.0).sqrt();
            (speed * s, -0.3 * yaw_rel / c * (1.0 - inner))
        }
    };
    let dir = theta_rel + skew;
    [
        0.0,
        mag * dir.cos(),
        mag * dir.sin(),
        rotor_diameter * p.initial_diameter_factor,
    ]
}

/// Analytic steady state of eqs (1)-(3) for a fixed turbine: fills `state` with the wake of a
/// rotor with boundary `bc` in a steady free stream `(u, v)`.
pub fn steady_wake(
    grid: &WakeGrid,
    bc: &Boundary,
    u: f64,
    v: f64,
    expansion_rate: f64,
    state: &mut [f64],
) {
    let n = grid.nodes();
    let d0 = bc[3];
    let s = expansion_rate / u;
    for j in 0..n {
        let x = grid.xe[j + 1];
        let dw = d0 + s * x;
        let fac = (d0 / dw) * (d0 / dw);
        state[j] = (v * x - (v - bc[2]) * (d0 / s) * (1.0 - d0 / dw)) / u;
        state[n + j] = u - (u - bc[1]) * fac;
        state[2 * n + j] = v - (v - bc[2]) * fac;
        state[3 * n + j] = dw;
    }
}

/// FOWFSim-Dyn initial wake: no deficit, linear expansion.
pub fn freestream_wake(
    grid: &WakeGrid,
    d0: f64,
    rel_wind: [f64; 2],
    expansion_rate: f64,
    state: &mut [f64],
) {
    let n = grid.nodes();
    let speed = rel_wind[0].hypot(rel_wind[1]).max(1e-6);
    for j in 0..n {
        let x = grid.xe[j + 1];
        state[j] = rel_wind[1] / rel_wind[0].max(1e-6) * x;
        state[n + j] = rel_wind[0];
        state[2 * n + j] = rel_wind[1];
        state[3 * n + j] = d0 + expansion_rate / speed * x;
    }
}
