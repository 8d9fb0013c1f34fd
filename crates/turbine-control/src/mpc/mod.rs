//! The model predictive controller of eq (17), condensed and move-blocked, solved by Clarabel.
//!
//! Prediction model (deviation coordinates around one operating point): the ZOH model
//! `x+ = A x + B [db; dg] + E dv + B_d d`, with the unstable rotor mode pre-stabilised by a fixed
//! pitch feedback `db_k = K x_k + p_b(k)` (LQR on pitch), because the condensed predictions of an
//! open-loop unstable mode over a 150-step horizon would be numerically meaningless. The yaw is
//! planned as a rate `g_k = g_(k-1) + T_s r_b(k)`, so the 0.3 deg/s limit is a simple bound. Both
//! plans are blocked: `N_m` blocks of growing length cover `N_p` samples.
//!
//! Decision vector `z = [p_0..p_(Nm-1), r_0..r_(Nm-1), s]` (`s` >= 0: one slack softening the
//! generator-speed and surge limits, so the QP is always feasible). Cost (eq 17, summed over the
//! whole horizon): `Q_y (y - y*)^2 + Q_w (w_g - w*)^2 + R_b (db/dt)^2 + R_g (dg/dt)^2 +
//! S_b (b - b*)^2 + S_g (g - g*)^2 + rho s^2`. Constraints at sampled steps: pitch limits and
//! rate, generator speed and surge (soft); at every block end: the yaw limits; per block: the
//! yaw rate.
//!
//! Everything that multiplies `z` depends only on the operating point, so `P` and `A` of the QP
//! are built once per operating point; each sample only updates `q` and `b` in place (Clarabel's
//! `update_q`/`update_b`, presolve off, structural zeros kept), with no allocation in the solve
//! path beyond Clarabel's own.
//!
//! Shortcut (`qp_shortcut`, on by default): from one sample to the next the set of limits that
//! bind rarely changes (none, or the pitch at its bound and the slack at zero). Before Clarabel
//! is called, the equality-constrained QP on the last solution's binding rows `W` is solved
//! (`z = -P^-1 (q + A_W' l)`, `(A_W P^-1 A_W') l = -(b_W + A_W P^-1 q)`, from a Cholesky factor
//! of `P` built with the QP), then with `W` the slack's bound alone. When a candidate has every
//! multiplier `l >= 0` and satisfies every other row, the KKT conditions hold, so `z` is the
//! QP's unique minimiser (`P` is positive definite) and Clarabel is not called. Otherwise
//! Clarabel solves the QP as above, and its binding rows (dual above primal slack) are the
//! next sample's `W`. Both give the same minimiser, the shortcut without the interior point's
//! residual (tolerance 1e-5). The candidate's stationarity is checked too. No allocation: the
//! buffers are sized for `W` of up to 16 rows (larger sets go to Clarabel).
//!
//! Files: `condense.rs` (the condensed, move-blocked QP of an operating point and the plan it
//! gives), `solve.rs` (a sample's `q` and `b`, and the Clarabel solve), `kkt.rs` (the shortcut:
//! the equality-constrained QP on a candidate binding set, with its own small Cholesky).
// Index loops mirror the horizon algebra (k = sample, j = block) more clearly than iterators.
#![allow(non_snake_case, clippy::needless_range_loop)]

mod condense;
mod kkt;
mod solve;
#[cfg(test)]
mod tests;

pub use solve::{dense_csc, reference_solution, upper_csc};

use clarabel::solver::{DefaultSettings, DefaultSolver, SolverStatus};
use nalgebra::{Cholesky, DMatrix, DVector, Dyn};

/// What changes every sample (deviation coordinates of the operating point).
#[derive(Debug, Clone)]
pub struct MpcInputs {
    /// Estimated state deviation.
    pub x0: DVector<f64>,
    /// Estimated disturbances (accelerations on surge, sway, rotor).
    pub disturbance: DVector<f64>,
    /// Wind deviation, held over the horizon [m/s].
    pub wind: f64,
    /// Previously applied pitch deviation \[rad].
    pub pitch_prev: f64,
    /// Previously applied yaw deviation \[rad].
    pub yaw_prev: f64,
    /// Sway reference deviation \[m].
    pub y_ref: f64,
    /// Generator-speed reference deviation [rad/s].
    pub speed_ref: f64,
    /// Pitch and yaw references (target trim) \[rad].
    pub input_ref: [f64; 2],
    /// Pitch limits (deviation) \[rad].
    pub pitch_limits: [f64; 2],
    /// Yaw limits (deviation) \[rad].
    pub yaw_limits: [f64; 2],
    /// Generator-speed limits (deviation) [rad/s].
    pub speed_limits: [f64; 2],
    /// Surge limits (deviation) \[m].
    pub surge_limits: [f64; 2],
    /// Pitch rate limit [rad/s].
    pub pitch_rate_max: f64,
    /// Yaw rate limit [rad/s].
    pub yaw_rate: f64,
}

/// The outcome of one solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MpcSolution {
    /// First pitch move (deviation) \[rad].
    pub pitch: f64,
    /// First yaw (deviation) \[rad].
    pub yaw: f64,
    /// Slack used.
    pub slack: f64,
    /// Clarabel status (`Solved` for the shortcut).
    pub status: SolverStatus,
    /// Interior-point iterations (0: solved by the shortcut, no Clarabel call).
    pub iterations: u32,
}

/// Positions in the parameter vector `theta` of a sample: `[x0 (nx), d (3), wind, yaw_prev,
/// pitch_prev, y_ref, speed_ref, pitch_ref, yaw_ref]`; the free response `h_k = Phi_k theta`
/// depends on the first `nx + 5` only.
struct Theta {
    nx: usize,
    nd: usize,
}

impl Theta {
    fn wind(&self) -> usize {
        self.nx + self.nd
    }
    fn yaw_prev(&self) -> usize {
        self.nx + self.nd + 1
    }
    fn pitch_prev(&self) -> usize {
        self.nx + self.nd + 2
    }
    fn y_ref(&self) -> usize {
        self.nx + self.nd + 3
    }
    fn speed_ref(&self) -> usize {
        self.nx + self.nd + 4
    }
    fn pitch_ref(&self) -> usize {
        self.nx + self.nd + 5
    }
    fn yaw_ref(&self) -> usize {
        self.nx + self.nd + 6
    }
    fn len(&self) -> usize {
        self.nx + self.nd + 7
    }
}

/// One operating point's condensed QP and its Clarabel solver.
pub struct Mpc {
    np: usize,
    nm: usize,
    nz: usize,
    /// State and disturbance counts of the inputs (`theta`'s layout).
    nx: usize,
    nd: usize,
    ts: f64,
    k_pitch: DVector<f64>,
    /// Sampled steps of the pitch, speed and surge rows.
    sampled: Vec<usize>,
    block_of: Vec<usize>,
    block_end: Vec<usize>,
    /// The sample's parameters `theta` (see [`Theta`]), and the maps from it to `q` and to the
    /// part of `b` that is not a limit: `q = Q theta (+ the slack's linear cost)`,
    /// `b = limits + B theta`.
    theta: DVector<f64>,
    q_of_theta: DMatrix<f64>,
    b_of_theta: DMatrix<f64>,
    /// `K x_k` of the free response over the horizon (k = 0..Np) as rows over `theta`.
    free_pitch: DMatrix<f64>,
    q: Vec<f64>,
    b: Vec<f64>,
    solver: DefaultSolver<f64>,
    /// The settings `solver` was made with (a clone makes its own solver from them).
    solver_settings: DefaultSettings<f64>,
    /// Cholesky factor of the Hessian (`None`: shortcut off).
    factor: Option<Cholesky<f64, Dyn>>,
    /// The last solution `z` (from the shortcut or Clarabel) and its binding rows.
    z: Vec<f64>,
    binding: Vec<usize>,
    /// The shortcut's buffers: a candidate set, `P^-1 q`, `P^-1 A_W'` (nz x nz), `A_W P^-1 A_W'`
    /// and its right-hand side (nz x nz, nz), the candidate `z` and `A z`.
    candidate: Vec<usize>,
    p_inv_q: DVector<f64>,
    p_inv_aw: DMatrix<f64>,
    schur: Vec<f64>,
    multipliers: Vec<f64>,
    /// `P z + q` of a candidate (its stationarity check).
    p_q: DVector<f64>,
    z_try: DVector<f64>,
    az: DVector<f64>,
    hess: DMatrix<f64>,
    amat: DMatrix<f64>,
    slack_linear: f64,
    /// Pitch-input rows a_b,k of the constraint/cost algebra (k = 0..Np-1) and yaw rows.
    pitch_rows: DMatrix<f64>,
    yaw_rows: DMatrix<f64>,
}

impl Clone for Mpc {
    /// A copy with a solver of its own, set up as [`Mpc::new`] sets it up: Clarabel keeps no
    /// state between solves (no warm start; every solve updates `q` and `b` first), so the copy
    /// solves every later QP to the same bits.
    fn clone(&self) -> Self {
        let solver = condense::new_solver(&self.hess, &self.amat, self.solver_settings.clone())
            .expect("a QP that was set up once sets up again");
        Self {
            np: self.np,
            nm: self.nm,
            nz: self.nz,
            nx: self.nx,
            nd: self.nd,
            ts: self.ts,
            k_pitch: self.k_pitch.clone(),
            sampled: self.sampled.clone(),
            block_of: self.block_of.clone(),
            block_end: self.block_end.clone(),
            theta: self.theta.clone(),
            q_of_theta: self.q_of_theta.clone(),
            b_of_theta: self.b_of_theta.clone(),
            free_pitch: self.free_pitch.clone(),
            q: self.q.clone(),
            b: self.b.clone(),
            solver,
            solver_settings: self.solver_settings.clone(),
            factor: self.factor.clone(),
            z: self.z.clone(),
            binding: self.binding.clone(),
            candidate: self.candidate.clone(),
            p_inv_q: self.p_inv_q.clone(),
            p_inv_aw: self.p_inv_aw.clone(),
            schur: self.schur.clone(),
            multipliers: self.multipliers.clone(),
            p_q: self.p_q.clone(),
            z_try: self.z_try.clone(),
            az: self.az.clone(),
            hess: self.hess.clone(),
            amat: self.amat.clone(),
            slack_linear: self.slack_linear,
            pitch_rows: self.pitch_rows.clone(),
            yaw_rows: self.yaw_rows.clone(),
        }
    }
}

impl std::fmt::Debug for Mpc {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Mpc")
            .field("np", &self.np)
            .field("nm", &self.nm)
            .field("rows", &self.b.len())
            .finish()
    }
}

impl Mpc {
    /// The QP of the last solve, dense: `(P (upper and lower), q, A, b)` for `min 1/2 z'Pz + q'z`
    /// s.t. `A z <= b` (for baselines and offline replay).
    pub fn qp_data(&self) -> (DMatrix<f64>, Vec<f64>, DMatrix<f64>, Vec<f64>) {
        (
            self.hess.clone(),
            self.q.clone(),
            self.amat.clone(),
            self.b.clone(),
        )
    }

    /// The decision vector `z` of the last solve (shortcut or Clarabel).
    pub fn solution(&self) -> &[f64] {
        &self.z
    }

    /// The rows binding at the last solution (the shortcut's next candidate).
    pub fn binding_rows(&self) -> &[usize] {
        &self.binding
    }

    /// Length of the sample step \[s] and the number of blocks (the first yaw rate is `z[nm]`).
    pub fn first_move_indices(&self) -> (usize, usize) {
        (0, self.nm)
    }

    /// Number of QP constraint rows.
    pub fn constraint_rows(&self) -> usize {
        self.b.len()
    }

    /// Number of decision variables.
    pub fn variables(&self) -> usize {
        self.nz
    }

    /// Index of the block of step `k`.
    pub fn block_of(&self, k: usize) -> usize {
        self.block_of[k]
    }

    /// Last step of each block.
    pub fn block_ends(&self) -> &[usize] {
        &self.block_end
    }
}
