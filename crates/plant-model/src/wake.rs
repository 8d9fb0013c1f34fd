//! Dynamic wake module of FOWFSim-Dyn: eqs (1)-(4) of the paper.
//!
//! Each turbine `i` carries a wake on a 1-D grid `xh >= 0` in its translating frame, with four
//! fields per node: the centre-line offset `y_w` (relative to the platform), the mean wake
//! velocity `v_w = (v_wx, v_wy)` (relative to the platform velocity) and the top-hat diameter
//! `D_w`. With the advection speed `c = U_inf - v_x,i`:
//!
//! ```text
//! dv_w/dt + c dv_w/dxh = dV_inf/dt - dv_i/dt + (2 k_t / D_w) (V_inf - v_i - v_w)    (1)
//! dy_w/dt + c dy_w/dxh = v_wy                                                     (2)
//! dD_w/dt + c dD_w/dxh = k_t                                                      (3)
//! ```
//!
//! solved by the method of lines on the FOWFSim-Dyn grid (cells of one rotor diameter plus four
//! halving end cells), with central differences (first node against the rotor boundary value,
//! backward difference at the last node) or first-order upwind differences. The rotor boundary
//! condition is `y_w = 0`, `D_w = D`, `|v_w0| = |V_rel| sqrt(|1 - Ct|)` deflected by the Jimenez
//! skew angle `-cos^2(g) sin(g) Ct / 2` (or Bastankhah's). `k_t = k_D U_ref` is constant.
//!
//! The velocity seen by a downstream rotor is a Gaussian profile with standard deviation
//! `b(dx) = D (s dx/D + c)` and an amplitude `0.5 ((D_w/2)/b)^2 (U_inf - U_w)` from momentum
//! equivalence with the top-hat, averaged over the rotor disc (radial trapezoid with the
//! arc-overlap angle, 10 points as FOWFSim-Dyn), ignored beyond the top-hat edge
//! `d >= R + D_w/2`, and wakes are combined by the kinetic-energy-deficit rule (4):
//! `V_i = (|V_inf| - sqrt(sum_q (|V_inf| - V_q->i . n_inf)^2)) n_inf`.
//!
//! Deviation from FOWFSim-Dyn, by default: the radial quadrature is applied to the *deficit*
//! only (the free-stream part of the rotor average is integrated exactly). FOWFSim-Dyn
//! integrates the whole profile with 10 points, which, for an off-centre rotor, creates a
//! spurious deficit or surplus of up to a few percent of `U_inf` even where the wake has none.
//! [`RotorAverage::FowfsimFullProfile`] restores the reference behaviour. Wake interpolation
//! between nodes uses a local C1 cubic (three-point slopes) instead of MATLAB's global spline.
//!
//! Two calibration knobs, both neutral by default (the `paper` preset sets them): the initial
//! wake diameter `e D` (the shed momentum deficit scales with `e^2`) and the wake-added mixing
//! `k_m`, which widens the wake of a waked rotor: `b_q(dx) = D (s (1 + k_m delta_q) dx/D + c)`
//! with `delta_q` the shedding rotor's inflow deficit fraction (evaluated at the current time).
//!
//! # References
//! Kheirabadi & Nagamune (2021), Ocean Eng. 234:109313; Jimenez et al. (2010), Wind Energy 13;
//! Bastankhah & Porte-Agel (2016), JFM 806; Crespo & Hernandez (1996), JWEIA 61;
//! Niayifar & Porte-Agel (2016), Energies 9:741.

use crate::Bounds;
use serde::{Deserialize, Serialize};

/// Finite-difference stencil of the advection term.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Stencil {
    /// Central differences (FOWFSim-Dyn `CentralDiff = 1`, the reference).
    #[default]
    Central,
    /// First-order upwind differences (`CentralDiff = 0`).
    Upwind,
}

/// Rotor boundary condition (near-wake velocity and skew angle).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RotorBoundary {
    /// `|v_w0| = |V_rel| sqrt(|1 - Ct|)`, `theta_0 = -cos^2 g sin g Ct/2` (FOWFSim-Dyn default).
    #[default]
    Jimenez,
    /// `|v_w0| = |V_rel| sqrt(1 - Ct)`, `theta_0 = -0.3 g / cos g (1 - sqrt(1 - Ct cos g))`.
    Bastankhah,
}

/// How the rotor-averaged wake velocity is integrated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RotorAverage {
    /// Quadrature of the Gaussian deficit only; the free stream integrates exactly.
    #[default]
    DeficitOnly,
    /// FOWFSim-Dyn: quadrature of the whole velocity profile.
    FowfsimFullProfile,
}

/// How the wakes start.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WakeInit {
    /// Analytic steady state of eqs (1)-(3) for the initial inflow and controls, turbine by
    /// turbine from upstream (no start-up transient).
    #[default]
    Steady,
    /// FOWFSim-Dyn: no deficit, `D_w = D + (k_t/|V|) xh`; the wake fills in at the advection speed.
    Freestream,
}

/// Wake-model parameters (FOWFSim-Dyn defaults).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct WakeParams {
    /// Diametral spatial expansion constant k_D [-] (`k_t = k_D U_ref`).
    pub expansion_constant: f64,
    /// Reference speed U_ref for `k_t` [m/s]; FOWFSim-Dyn uses the mean wind speed.
    pub reference_speed: f64,
    /// Slope s of the Gaussian width `b = D (s dx/D + c)` [-].
    pub sigma_slope: f64,
    /// Intercept c of the Gaussian width [-].
    pub sigma_intercept: f64,
    /// Wake-added mixing `k_m` [-]: the width slope of turbine q's wake is
    /// `s (1 + k_m delta_q)`, with `delta_q = max(0, 1 - |V_q| / |V_inf|)` the inflow deficit
    /// of the turbine shedding it. A waked rotor sheds a wake into turbulent flow, which spreads
    /// faster (the wake-added turbulence of Crespo & Hernandez 1996, used for Gaussian widths by
    /// Niayifar & Porte-Agel 2016). 0 is FOWFSim-Dyn (one width law for every wake).
    pub added_mixing: f64,
    /// Initial wake diameter as a multiple of D [-]: the top-hat wake leaves the rotor with
    /// diameter `factor D` (a near-wake expansion; momentum theory's fully expanded wake is
    /// `sqrt((1 - a) / (1 - 2a)) D`, 1.31 D at a = 0.3). The wake's momentum deficit, and so
    /// its steady Gaussian deficit, scales with the factor squared. 1 is FOWFSim-Dyn.
    pub initial_diameter_factor: f64,
    /// Advection stencil.
    pub stencil: Stencil,
    /// Rotor boundary condition.
    pub boundary: RotorBoundary,
    /// Clamp Ct to <= 1 in the boundary condition (FOWFSim-Dyn's `|1 - Ct|` makes Ct > 1 shrink
    /// the deficit).
    pub clamp_ct: bool,
    /// Radial quadrature points of the rotor average (10 = FOWFSim-Dyn).
    pub rotor_points: usize,
    /// Rotor-average integration mode.
    pub rotor_average: RotorAverage,
    /// Include `dV_inf/dt` in eq (1) (FOWFSim-Dyn sets it to zero).
    pub freestream_acceleration: bool,
    /// Initial wake state.
    pub initial: WakeInit,
    /// Main cell length as a multiple of D [-].
    pub cell_diameters: f64,
    /// Halving end cells (FOWFSim-Dyn `NumMeshRedElm = 4`).
    pub end_cells: usize,
}

impl Default for WakeParams {
    fn default() -> Self {
        Self {
            expansion_constant: 0.08,
            reference_speed: crate::reference::PAPER_MEAN_WIND,
            sigma_slope: 0.0250176061678923,
            sigma_intercept: 0.396350723166689,
            added_mixing: 0.0,
            initial_diameter_factor: 1.0,
            stencil: Stencil::Central,
            boundary: RotorBoundary::Jimenez,
            clamp_ct: true,
            rotor_points: 10,
            rotor_average: RotorAverage::DeficitOnly,
            freestream_acceleration: false,
            initial: WakeInit::Steady,
            cell_diameters: 1.0,
            end_cells: 4,
        }
    }
}

impl WakeParams {
    /// Checks ranges.
    ///
    /// # Errors
    /// The first parameter out of range.
    pub fn validate(&self) -> Result<(), crate::ModelError> {
        Self::EXPANSION_CONSTANT.check(self.expansion_constant)?;
        Self::REFERENCE_SPEED.check(self.reference_speed)?;
        Self::SIGMA_SLOPE.check(self.sigma_slope)?;
        Self::SIGMA_INTERCEPT.check(self.sigma_intercept)?;
        Self::ADDED_MIXING.check(self.added_mixing)?;
        Self::INITIAL_DIAMETER_FACTOR.check(self.initial_diameter_factor)?;
        Self::ROTOR_POINTS.check(self.rotor_points as f64)?;
        crate::check_range("wake.cell_diameters", self.cell_diameters, 0.05, 10.0, "-")?;
        crate::check_range("wake.end_cells", self.end_cells as f64, 0.0, 10.0, "-")?;
        Ok(())
    }

    /// Range of `expansion_constant`.
    pub const EXPANSION_CONSTANT: Bounds = Bounds::new("wake.expansion_constant", 1e-4, 1.0, "-");
    /// Range of `reference_speed`.
    pub const REFERENCE_SPEED: Bounds = Bounds::new("wake.reference_speed", 1.0, 60.0, "m/s");
    /// Range of `sigma_slope`.
    pub const SIGMA_SLOPE: Bounds = Bounds::new("wake.sigma_slope", 0.0, 1.0, "-");
    /// Range of `sigma_intercept`.
    pub const SIGMA_INTERCEPT: Bounds = Bounds::new("wake.sigma_intercept", 0.01, 5.0, "-");
    /// Range of `added_mixing`.
    pub const ADDED_MIXING: Bounds = Bounds::new("wake.added_mixing", 0.0, 50.0, "-");
    /// Range of `initial_diameter_factor`.
    pub const INITIAL_DIAMETER_FACTOR: Bounds =
        Bounds::new("wake.initial_diameter_factor", 0.5, 3.0, "-");
    /// Range of `rotor_points`.
    pub const ROTOR_POINTS: Bounds = Bounds::new("wake.rotor_points", 2.0, 10_000.0, "-");

    /// Temporal expansion rate k_t [m/s].
    pub fn expansion_rate(&self) -> f64 {
        self.expansion_constant * self.reference_speed
    }

    /// Gaussian standard deviation b [m] at downstream distance `dx` for rotor diameter `d`.
    #[inline]
    pub fn gauss_width(&self, dx: f64, d: f64) -> f64 {
        d * (self.sigma_slope * dx / d + self.sigma_intercept)
    }

    /// Gaussian standard deviation b [m] of a wake shed by a turbine whose inflow deficit
    /// fraction is `source_deficit` (see [`WakeParams::added_mixing`]).
    #[inline]
    pub fn gauss_width_mixed(&self, dx: f64, d: f64, source_deficit: f64) -> f64 {
        let slope = self.sigma_slope * (1.0 + self.added_mixing * source_deficit);
        d * (slope * dx / d + self.sigma_intercept)
    }
}

/// The FOWFSim-Dyn grid of one wake.
#[derive(Debug, Clone, PartialEq)]
pub struct WakeGrid {
    /// Node positions including the rotor node 0: `xe[0] = 0`, states at `xe[1..]`.
    pub xe: Vec<f64>,
    /// Per state node j: coefficients of `f[j-1]`, `f[j]`, `f[j+1]` (extended indices) in df/dx,
    /// stored as three separate arrays so the right-hand-side loops run over plain slices.
    coef: [Vec<f64>; 3],
    /// Interpolation slopes' weights per extended node: (w_left, w_right) for a 3-point slope.
    slope_w: Vec<(f64, f64)>,
    /// `1 / dx` of the uniform main cells: a first guess of the segment holding a point.
    inv_cell: f64,
    /// The centre coefficient is zero at every interior node (central differences).
    interior_mid_zero: bool,
}

impl WakeGrid {
    /// Builds the grid of a wake of length `domain` [m] with main cells of about `cell` [m].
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

    /// Downstream end of the grid [m].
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

/// Angle of the circle of radius `r` about the wake centre that lies inside a rotor of radius
/// `rr` whose centre is `d` away (FOWFSim-Dyn's rule, with its 1 mm tolerance).
#[inline]
pub fn overlap_angle(d: f64, r: f64, rr: f64) -> f64 {
    if d <= (r - rr).abs() + 0.001 {
        if r <= rr { std::f64::consts::TAU } else { 0.0 }
    } else if d < r + rr && r > 0.0 {
        let c = ((r * r - rr * rr + d * d) / (2.0 * r * d)).clamp(-1.0, 1.0);
        2.0 * c.acos()
    } else {
        0.0
    }
}

/// Rotor-averaged Gaussian deficit: `(1/A) int r theta(r) exp(-r^2/(2 b^2)) dr` over
/// `[max(d - R, 0), d + R]` by the trapezoid rule with `points` nodes (the wake "shape factor";
/// multiply by the amplitude to get the averaged deficit).
///
/// The Gaussian at the equally spaced radii `r_k = lo + k s` is evaluated by the exact identity
/// `g_{k+1} = g_k rho_k`, `rho_{k+1} = rho_k q` with `rho_0 = exp(-(2 lo s + s^2) a)` and
/// `q = exp(-2 s^2 a)` (`a = 1/(2 b^2)`): three `exp` instead of one per point. The recurrence
/// restarts from a direct `exp` every [`GAUSS_RESTART`] points so the rounding it accumulates
/// stays at a few ulp for any number of points. The products are non-increasing from `g_0`, so
/// an underflow only ever happens where the exact value is itself below the smallest double.
#[inline]
pub fn rotor_shape_factor(d: f64, rr: f64, b: f64, points: usize) -> f64 {
    let lo = (d - rr).max(0.0);
    let hi = d + rr;
    let n = points.max(2);
    let step = (hi - lo) / (n - 1) as f64;
    let inv2b2 = 1.0 / (2.0 * b * b);
    let q = (-2.0 * step * step * inv2b2).exp();
    let mut sum = 0.0;
    let (mut g, mut rho) = (0.0, 0.0);
    for k in 0..n {
        let r = lo + step * k as f64;
        if k % GAUSS_RESTART == 0 {
            g = (-r * r * inv2b2).exp();
            rho = (-(2.0 * r * step + step * step) * inv2b2).exp();
        } else {
            g *= rho;
            rho *= q;
        }
        let w = if k == 0 || k == n - 1 { 0.5 } else { 1.0 };
        sum += w * r * overlap_angle(d, r, rr) * g;
    }
    sum * step / (std::f64::consts::PI * rr * rr)
}

/// Points between direct `exp` evaluations in [`rotor_shape_factor`]'s Gaussian recurrence (the
/// FOWFSim-Dyn rule has 10 points, so it uses three `exp` per rotor).
const GAUSS_RESTART: usize = 16;

/// Same quadrature applied to a constant (the free-stream part): equals 1 up to quadrature error.
#[inline]
pub fn rotor_unit_factor(d: f64, rr: f64, points: usize) -> f64 {
    let lo = (d - rr).max(0.0);
    let hi = d + rr;
    let n = points.max(2);
    let step = (hi - lo) / (n - 1) as f64;
    let mut sum = 0.0;
    for k in 0..n {
        let r = lo + step * k as f64;
        let w = if k == 0 || k == n - 1 { 0.5 } else { 1.0 };
        sum += w * r * overlap_angle(d, r, rr);
    }
    sum * step / (std::f64::consts::PI * rr * rr)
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

#[cfg(test)]
mod tests {
    use super::*;

    const D: f64 = 126.0;
    const U: f64 = 14.0;

    fn amplitude(p: &WakeParams, x: f64, dw: f64, vx: f64) -> f64 {
        let b = p.gauss_width(x, D);
        0.5 * (dw / 2.0 / b).powi(2) * (U - vx)
    }

    #[test]
    fn w2_w3_steady_wake_at_7d() {
        let p = WakeParams::default();
        let grid = WakeGrid::new(4410.0, D, 4, Stencil::Central);
        let bc = rotor_boundary(&p, D, [U, 0.0], 0.0, 0.84);
        let mut s = vec![0.0; 4 * grid.nodes()];
        steady_wake(&grid, &bc, U, 0.0, p.expansion_rate(), &mut s);
        let view = WakeView {
            grid: &grid,
            state: &s,
            boundary: bc,
        };
        let f = view.sample(7.0 * D).unwrap();
        let b = p.gauss_width(7.0 * D, D);
        let ax = amplitude(&p, 7.0 * D, f[3], f[1]);
        assert!((f[1] - 10.5483).abs() < 1e-3, "v_wx {}", f[1]);
        assert!((f[3] - 196.56).abs() < 1e-2, "D_w {}", f[3]);
        assert!(
            (b - 72.01).abs() < 1e-2 && (ax - 3.2151).abs() < 1e-3,
            "b {b} a {ax}"
        );
        let v10 = U - ax * rotor_shape_factor(0.0, D / 2.0, b, 10);
        let v400 = U - ax * rotor_shape_factor(0.0, D / 2.0, b, 400);
        assert!((v10 - 11.3342).abs() < 1e-3, "{v10}");
        assert!((v400 - 11.3287).abs() < 1e-3, "{v400}");
        // Closed form of the aligned average.
        let rr = D / 2.0;
        let closed = U - ax * (2.0 * b * b / (rr * rr)) * (1.0 - (-rr * rr / (2.0 * b * b)).exp());
        assert!((v400 - closed).abs() < 2e-4);
    }

    fn march(stencil: Stencil, yaw: f64, t_end: f64) -> (WakeGrid, Vec<f64>, Boundary) {
        let p = WakeParams {
            stencil,
            ..Default::default()
        };
        let grid = WakeGrid::new(4410.0, D, 4, stencil);
        let (ct, _) = crate::aero::ActuatorDisc::Vortex.coefficients(0.3, yaw);
        let bc = rotor_boundary(&p, D, [U, 0.0], yaw, ct);
        let n = grid.nodes();
        let mut s = vec![0.0; 4 * n];
        freestream_wake(&grid, D, [U, 0.0], p.expansion_rate(), &mut s);
        let forcing = WakeForcing {
            advection: U,
            acceleration: [0.0, 0.0],
            recovery_target: [U, 0.0],
            expansion_rate: p.expansion_rate(),
        };
        let dt = 0.5;
        let mut k = [
            vec![0.0; 4 * n],
            vec![0.0; 4 * n],
            vec![0.0; 4 * n],
            vec![0.0; 4 * n],
        ];
        let mut tmp = vec![0.0; 4 * n];
        for _ in 0..(t_end / dt) as usize {
            wake_rhs(&grid, &s, &bc, &forcing, &mut k[0]);
            for i in 0..s.len() {
                tmp[i] = s[i] + 0.5 * dt * k[0][i];
            }
            wake_rhs(&grid, &tmp, &bc, &forcing, &mut k[1]);
            for i in 0..s.len() {
                tmp[i] = s[i] + 0.5 * dt * k[1][i];
            }
            wake_rhs(&grid, &tmp, &bc, &forcing, &mut k[2]);
            for i in 0..s.len() {
                tmp[i] = s[i] + dt * k[2][i];
            }
            wake_rhs(&grid, &tmp, &bc, &forcing, &mut k[3]);
            for i in 0..s.len() {
                s[i] += dt / 6.0 * (k[0][i] + 2.0 * k[1][i] + 2.0 * k[2][i] + k[3][i]);
            }
        }
        (grid, s, bc)
    }

    #[test]
    fn w4_method_of_lines_converges_to_the_reference() {
        let (grid, s, bc) = march(Stencil::Central, 0.0, 1500.0);
        let n = grid.nodes();
        let view = WakeView {
            grid: &grid,
            state: &s,
            boundary: bc,
        };
        assert!((s[n + 6] - 10.5229).abs() < 5e-3, "7D {}", s[n + 6]);
        assert!((s[n + 13] - 12.1128).abs() < 5e-3, "14D {}", s[n + 13]);
        assert!((view.sample(7.0 * D).unwrap()[3] - 196.56).abs() < 1e-6);
        let (_, su, _) = march(Stencil::Upwind, 0.0, 1500.0);
        assert!(
            (su[n + 6] - 10.2693).abs() < 5e-3,
            "upwind 7D {}",
            su[n + 6]
        );
    }

    #[test]
    fn w5_yawed_centre_line() {
        let p = WakeParams::default();
        let grid = WakeGrid::new(4410.0, D, 4, Stencil::Central);
        for (deg, y7) in [(10.0, -16.00), (20.0, -28.74), (30.0, -35.87)] {
            let g = f64::to_radians(deg);
            let (ct, _) = crate::aero::ActuatorDisc::Vortex.coefficients(0.3, g);
            let bc = rotor_boundary(&p, D, [U, 0.0], g, ct);
            let mut s = vec![0.0; 4 * grid.nodes()];
            steady_wake(&grid, &bc, U, 0.0, p.expansion_rate(), &mut s);
            let y = WakeView {
                grid: &grid,
                state: &s,
                boundary: bc,
            }
            .sample(7.0 * D)
            .unwrap()[0];
            assert!((y - y7).abs() < 0.05, "yaw {deg}: {y} vs {y7}");
        }
        // The dynamic solution reaches the same deflection.
        let (grid, s, bc) = march(Stencil::Central, 20f64.to_radians(), 1500.0);
        let y = WakeView {
            grid: &grid,
            state: &s,
            boundary: bc,
        }
        .sample(7.0 * D)
        .unwrap()[0];
        assert!((y + 28.74).abs() < 0.5, "dynamic yaw 20: {y}");
    }

    #[test]
    fn overlap_angle_limits() {
        assert_eq!(overlap_angle(0.0, 10.0, 63.0), std::f64::consts::TAU);
        assert_eq!(overlap_angle(0.0, 70.0, 63.0), 0.0);
        assert_eq!(overlap_angle(200.0, 10.0, 63.0), 0.0);
        let a = overlap_angle(63.0, 63.0, 63.0);
        assert!((a - 2.0 * (0.5f64).acos()).abs() < 1e-12);
    }

    #[test]
    fn deficit_only_average_has_no_spurious_deficit() {
        // Far from the wake centre the Gaussian is ~0, so the deficit vanishes; the full-profile
        // FOWFSim rule instead shows the quadrature error of the free-stream part.
        let f = rotor_shape_factor(150.0, 63.0, 20.0, 10);
        assert!(f.abs() < 1e-6);
        let unit = rotor_unit_factor(100.0, 63.0, 10);
        assert!(
            (unit - 1.0).abs() > 1e-3,
            "the 10-point rule is inexact off-centre: {unit}"
        );
        let unit_fine = rotor_unit_factor(100.0, 63.0, 4000);
        assert!((unit_fine - 1.0).abs() < 1e-3, "{unit_fine}");
    }

    proptest::proptest! {
        #[test]
        fn steady_deficit_decays_downstream(ct in 0.05f64..0.99, yaw in -0.5f64..0.5) {
            let p = WakeParams::default();
            let grid = WakeGrid::new(3000.0, D, 4, Stencil::Central);
            let bc = rotor_boundary(&p, D, [U, 0.0], yaw, ct);
            let mut s = vec![0.0; 4 * grid.nodes()];
            steady_wake(&grid, &bc, U, 0.0, p.expansion_rate(), &mut s);
            let n = grid.nodes();
            for j in 1..n {
                proptest::prop_assert!(s[n + j] >= s[n + j - 1] - 1e-12);
                proptest::prop_assert!(s[n + j] <= U + 1e-12);
            }
        }

        #[test]
        fn shape_factor_recurrence_matches_direct_exp(d in 0.0f64..400.0, b in 5.0f64..200.0, points in 2usize..100) {
            // The reference: the same trapezoid rule with one exp per point.
            let rr = 63.0;
            let lo = (d - rr).max(0.0);
            let step = (d + rr - lo) / (points - 1) as f64;
            let mut sum = 0.0;
            for k in 0..points {
                let r = lo + step * k as f64;
                let w = if k == 0 || k == points - 1 { 0.5 } else { 1.0 };
                sum += w * r * overlap_angle(d, r, rr) * (-r * r / (2.0 * b * b)).exp();
            }
            let direct = sum * step / (std::f64::consts::PI * rr * rr);
            let f = rotor_shape_factor(d, rr, b, points);
            // Rounding of the product recurrence accumulates over up to 100 points: 1e-12 relative.
            proptest::prop_assert!((f - direct).abs() <= 1e-12 * direct.abs() + 1e-300, "{f} vs {direct}");
        }

        #[test]
        fn shape_factor_is_a_fraction(d in 0.0f64..400.0, b in 20.0f64..200.0) {
            let f = rotor_shape_factor(d, 63.0, b, 50);
            proptest::prop_assert!((-1e-12..=1.0 + 1e-9).contains(&f));
        }
    }
}
