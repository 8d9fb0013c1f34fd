//! Pair culling: per turbine, the list of upstream wakes that can reach its rotor (rebuilt every
//! internal step). The exact truncation test is still applied per evaluation in
//! [`inflow`](super::inflow::inflow), so culling changes no number.

use super::{Context, Scratch, TURBINE_STATES};
use crate::wake::WakeView;

/// Rebuilds `sc.candidates` (and the wake extents) from the state `s`; with `culling` off every
/// other turbine is a candidate.
pub(super) fn rebuild_candidates(ctx: &Context, s: &[f64], sc: &mut Scratch, culling: bool) {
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
