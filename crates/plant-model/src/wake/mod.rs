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

mod grid;
mod profile;
#[cfg(test)]
mod tests;
mod transport;

pub use grid::{Boundary, WakeGrid, WakeView};
pub use profile::{overlap_angle, rotor_shape_factor, rotor_unit_factor};
pub(crate) use transport::rotor_boundary_with_direction;
pub use transport::{WakeForcing, freestream_wake, rotor_boundary, steady_wake, wake_rhs};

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

/// How the deficits of the wakes reaching one rotor combine (eq 4 is the root sum of squares).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Superposition {
    /// Root sum of squares: the kinetic-energy-deficit rule of FOWFSim-Dyn and the paper (eq 4;
    /// Katic et al. 1986).
    #[default]
    RootSumSquare,
    /// Linear sum of the deficits (Lissaman 1979): deeper waked inflow where wakes overlap.
    Linear,
    /// The largest single deficit (the dominant-wake rule).
    Maximum,
}

impl Superposition {
    /// Adds one wake's deficit `term` [m/s] to the running `acc` (start from 0).
    #[inline]
    pub fn accumulate(self, acc: f64, term: f64) -> f64 {
        match self {
            Superposition::RootSumSquare => acc + term * term,
            Superposition::Linear => acc + term,
            Superposition::Maximum => acc.max(term),
        }
    }

    /// The combined deficit [m/s] from the accumulated value.
    #[inline]
    pub fn total(self, acc: f64) -> f64 {
        match self {
            Superposition::RootSumSquare => acc.sqrt(),
            Superposition::Linear | Superposition::Maximum => acc,
        }
    }

    /// The FMU code of the rule (0, 1, 2), in declaration order.
    pub fn code(self) -> i32 {
        self as i32
    }

    /// The rule of an FMU code.
    pub fn from_code(code: i32) -> Option<Self> {
        [Self::RootSumSquare, Self::Linear, Self::Maximum]
            .into_iter()
            .find(|r| r.code() == code)
    }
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
    /// How the deficits of several wakes combine at a rotor.
    pub superposition: Superposition,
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
            superposition: Superposition::RootSumSquare,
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

    /// Gaussian standard deviation b \[m] at downstream distance `dx` for rotor diameter `d`.
    #[inline]
    pub fn gauss_width(&self, dx: f64, d: f64) -> f64 {
        d * (self.sigma_slope * dx / d + self.sigma_intercept)
    }

    /// Gaussian standard deviation b \[m] of a wake shed by a turbine whose inflow deficit
    /// fraction is `source_deficit` (see [`WakeParams::added_mixing`]).
    #[inline]
    pub fn gauss_width_mixed(&self, dx: f64, d: f64, source_deficit: f64) -> f64 {
        let slope = self.sigma_slope * (1.0 + self.added_mixing * source_deficit);
        d * (slope * dx / d + self.sigma_intercept)
    }
}
