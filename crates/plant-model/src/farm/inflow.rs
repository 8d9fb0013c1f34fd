//! The incident wind of a rotor (eq 4): the Gaussian deficits of the upstream wakes, averaged
//! over the rotor disc and combined by the wake model's superposition rule
//! ([`Superposition`](crate::wake::Superposition)).

use super::{Context, TURBINE_STATES};
use crate::wake::{self, Boundary, RotorAverage, WakeView};
use crate::wind::WindSample;

/// Incident wind at `at` from the wakes (eq 4). `candidates = None` scans every wake.
#[allow(clippy::too_many_arguments)]
#[inline]
pub(super) fn inflow(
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
    let rule = p.wake.superposition;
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
        sum = rule.accumulate(sum, term);
    }
    let mag = (speed - rule.total(sum)).max(0.0);
    [mag * n_inf[0], mag * n_inf[1]]
}
