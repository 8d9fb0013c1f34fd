//! The FOWFSim-Dyn grid of one wake (cells of one rotor diameter plus halving end cells) with
//! its finite-difference coefficients, and the read-only view of a wake's state that samples it
//! between nodes.

use super::Stencil;

/// The FOWFSim-Dyn grid of one wake.
#[derive(Debug, Clone, PartialEq)]
pub struct WakeGrid {
    /// Node positions including the rotor node 0: `xe[0] = 0`, states at `xe[1..]`.
    pub xe: Vec<f64>,
    /// Per state node j: coefficients of `f[j-1]`, `f[j]`, `f[j+1]` (extended indices) in df/dx,
    /// stored as three separate arrays so the right-hand-side loops run over plain slices.
    pub(super) coef: [Vec<f64>; 3],
    /// Interpolation slopes' weights per extended node: (w_left, w_right) for a 3-point slope.
    slope_w: Vec<(f64, f64)>,
    /// `1 / dx` of the uniform main cells: a first guess of the segment holding a point.
    inv_cell: f64,
    /// The centre coefficient is zero at every interior node (central differences).
    pub(super) interior_mid_zero: bool,
}

impl WakeGrid {
    /// Builds the grid of a wake of length `domain` \[m] with main cells of about `cell` \[m].
    pub fn new(domain: f64, cell: f64, end_cells: usize, stencil: Stencil) -> Self {
        let n = (domain / cell).ceil().max(1.0) as usize;
        let dx = domain / n as f64;
        let mut xe = vec![0.0];
        for k in 0..n {
            xe.push(dx * (k + 1) as f64);
        }
        let mut h = dx / 2.0;
        for _ in 0..end_cells {
            let last = *xe.last().expect("non-empty");
            xe.push(last + h);
            h /= 2.0;
        }
        let m = xe.len() - 1;
        let mut coef = [
            Vec::with_capacity(m),
            Vec::with_capacity(m),
            Vec::with_capacity(m),
        ];
        for je in 1..=m {
            let k = if stencil == Stencil::Upwind || je == m {
                let inv = 1.0 / (xe[je] - xe[je - 1]);
                [-inv, inv, 0.0]
            } else {
                let inv = 1.0 / (xe[je + 1] - xe[je - 1]);
                [-inv, 0.0, inv]
            };
            for (c, v) in coef.iter_mut().zip(k) {
                c.push(v);
            }
        }
        let slope_w = (0..xe.len())
            .map(|j| {
                if j == 0 || j == xe.len() - 1 {
                    (0.0, 0.0)
                } else {
                    let hl = xe[j] - xe[j - 1];
                    let hr = xe[j + 1] - xe[j];
                    (hr / (hl + hr), hl / (hl + hr))
                }
            })
            .collect();
        let interior_mid_zero = coef[1]
            .iter()
            .take(m.saturating_sub(1))
            .skip(1)
            .all(|k| *k == 0.0);
        Self {
            xe,
            coef,
            slope_w,
            inv_cell: 1.0 / dx,
            interior_mid_zero,
        }
    }

    /// Number of state nodes (without the rotor node).
    pub fn nodes(&self) -> usize {
        self.xe.len() - 1
    }

    /// Downstream end of the grid \[m].
    pub fn length(&self) -> f64 {
        *self.xe.last().expect("non-empty")
    }

    /// The segment `i` with `xe[i] <= x < xe[i + 1]` (the last segment for `x = xe[last]`), for
    /// `0 <= x <= xe[last]`. The uniform main cells give a guess that the comparisons then
    /// correct, so the answer is exactly that of a binary search, without its unpredictable
    /// branches.
    #[inline]
    fn segment(&self, x: f64) -> usize {
        let xe = &self.xe;
        let last = xe.len() - 1;
        // `as usize` saturates (and maps NaN to 0), so the guess is always an index.
        let mut i = ((x * self.inv_cell) as usize).min(last - 1);
        while i > 0 && xe[i] > x {
            i -= 1;
        }
        while i + 1 < last && xe[i + 1] <= x {
            i += 1;
        }
        i
    }
}

/// Rotor boundary values `[y_w, v_wx, v_wy, D_w]` of a wake.
pub type Boundary = [f64; 4];

/// Read-only view of one wake's state.
#[derive(Debug, Clone, Copy)]
pub struct WakeView<'a> {
    /// The grid.
    pub grid: &'a WakeGrid,
    /// `[y_w | v_wx | v_wy | D_w]`, each of `grid.nodes()` values.
    pub state: &'a [f64],
    /// Rotor boundary values.
    pub boundary: Boundary,
}

impl WakeView<'_> {
    /// The four fields at extended node `je` (node 0 is the rotor boundary).
    #[inline]
    fn node(&self, je: usize) -> [f64; 4] {
        if je == 0 {
            self.boundary
        } else {
            let n = self.grid.nodes();
            let s = &self.state[..4 * n];
            [
                s[je - 1],
                s[n + je - 1],
                s[2 * n + je - 1],
                s[3 * n + je - 1],
            ]
        }
    }

    /// The four fields at downstream distance `x` (local C1 cubic Hermite), or `None` beyond the
    /// grid.
    #[inline]
    pub fn sample(&self, x: f64) -> Option<[f64; 4]> {
        let xe = &self.grid.xe;
        let last = xe.len() - 1;
        if !(0.0..=xe[last]).contains(&x) {
            return None;
        }
        let i = self.grid.segment(x);
        let h = xe[i + 1] - xe[i];
        let t = (x - xe[i]) / h;
        let t2 = t * t;
        let t3 = t2 * t;
        let (h00, h10, h01, h11) = (
            2.0 * t3 - 3.0 * t2 + 1.0,
            t3 - 2.0 * t2 + t,
            -2.0 * t3 + 3.0 * t2,
            t3 - t2,
        );
        // Node slopes are weighted divided differences of the neighbouring segments (one-sided
        // at the grid ends); segment i's own difference is shared by both end slopes, so each
        // field needs at most three divisions. Fields are handled together as [f64; 4] lanes.
        let v1 = self.node(i);
        let v2 = self.node(i + 1);
        let mut mid = [0.0; 4];
        for f in 0..4 {
            mid[f] = (v2[f] - v1[f]) / h;
        }
        let s1 = if i == 0 {
            mid
        } else {
            let v0 = self.node(i - 1);
            let hl = xe[i] - xe[i - 1];
            let (wl, wr) = self.grid.slope_w[i];
            let mut s = [0.0; 4];
            for f in 0..4 {
                s[f] = wl * ((v1[f] - v0[f]) / hl) + wr * mid[f];
            }
            s
        };
        let s2 = if i + 1 == last {
            mid
        } else {
            let v3 = self.node(i + 2);
            let hr = xe[i + 2] - xe[i + 1];
            let (wl, wr) = self.grid.slope_w[i + 1];
            let mut s = [0.0; 4];
            for f in 0..4 {
                s[f] = wl * mid[f] + wr * ((v3[f] - v2[f]) / hr);
            }
            s
        };
        let (a1, a2) = (h10 * h, h11 * h);
        let mut out = [0.0; 4];
        for f in 0..4 {
            out[f] = h00 * v1[f] + a1 * s1[f] + h01 * v2[f] + a2 * s2[f];
        }
        Some(out)
    }

    /// Largest |y_w| and D_w over the grid (for culling pairs that cannot interact).
    pub fn lateral_extent(&self) -> (f64, f64) {
        let n = self.grid.nodes();
        (
            max_abs(&self.state[..n]),
            max_value(&self.state[3 * n..4 * n]).max(self.boundary[3]),
        )
    }
}

/// Largest `map(v)` over a slice, starting from `init`. Eight independent accumulators let the
/// loop vectorise; `max` is exact, so the grouping does not change the result.
#[inline]
fn chunked_max(v: &[f64], init: f64, map: impl Fn(f64) -> f64) -> f64 {
    let mut acc = [init; 8];
    let mut chunks = v.chunks_exact(8);
    for c in &mut chunks {
        for (a, x) in acc.iter_mut().zip(c) {
            *a = a.max(map(*x));
        }
    }
    let tail = chunks.remainder().iter().fold(init, |m, x| m.max(map(*x)));
    acc.iter().fold(tail, |m, a| m.max(*a))
}

/// Largest `|v|` of a slice (0 for an empty one).
fn max_abs(v: &[f64]) -> f64 {
    chunked_max(v, 0.0, f64::abs)
}

/// Largest value of a slice (-inf for an empty one).
fn max_value(v: &[f64]) -> f64 {
    chunked_max(v, f64::NEG_INFINITY, |x| x)
}
