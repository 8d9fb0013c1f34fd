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
// Index loops mirror the horizon algebra (k = sample, j = block) more clearly than iterators.
#![allow(non_snake_case, clippy::needless_range_loop)]

use crate::ControlError;
use crate::linear::DiscreteModel;
use crate::params::ControllerParams;
use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT,
    SolverStatus,
};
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

impl std::fmt::Debug for Mpc {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Mpc")
            .field("np", &self.np)
            .field("nm", &self.nm)
            .field("rows", &self.b.len())
            .finish()
    }
}

fn settings(p: &ControllerParams) -> Result<DefaultSettings<f64>, ControlError> {
    DefaultSettingsBuilder::default()
        .verbose(false)
        .presolve_enable(false)
        .input_sparse_dropzeros(false)
        .max_iter(p.max_iterations)
        .tol_gap_abs(p.tolerance)
        .tol_gap_rel(p.tolerance)
        .tol_feas(p.tolerance)
        .iterative_refinement_enable(false)
        .build()
        .map_err(|e| ControlError::Parameter(format!("Clarabel settings: {e}")))
}

/// A dense matrix as a CSC matrix with every entry stored (a fixed pattern for in-place updates).
pub fn dense_csc(m: &DMatrix<f64>) -> CscMatrix<f64> {
    let (r, c) = m.shape();
    let colptr = (0..=c).map(|j| j * r).collect();
    let rowval = (0..c).flat_map(|_| 0..r).collect();
    let nzval = m.as_slice().to_vec();
    CscMatrix::new(r, c, colptr, rowval, nzval)
}

/// The upper triangle of a dense symmetric matrix as CSC, every entry stored.
pub fn upper_csc(m: &DMatrix<f64>) -> CscMatrix<f64> {
    let n = m.nrows();
    let mut colptr = vec![0];
    let mut rowval = Vec::new();
    let mut nzval = Vec::new();
    for j in 0..n {
        for i in 0..=j {
            rowval.push(i);
            nzval.push(m[(i, j)]);
        }
        colptr.push(rowval.len());
    }
    CscMatrix::new(n, n, colptr, rowval, nzval)
}

impl Mpc {
    /// Builds the QP for one operating point: discrete model `m`, pre-stabilising pitch gain
    /// `k_pitch` (`db = K x`), the measured-output rows and the parameters.
    ///
    /// # Errors
    /// Clarabel refuses the problem data.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        m: &DiscreteModel,
        k_pitch: &DVector<f64>,
        bd: &DMatrix<f64>,
        c_y: DVector<f64>,
        c_speed: DVector<f64>,
        c_surge: DVector<f64>,
        p: &ControllerParams,
    ) -> Result<Self, ControlError> {
        let nx = m.a.nrows();
        let np = p.prediction_horizon;
        let blocks = p.blocks();
        let nm = blocks.len();
        let nz = 2 * nm + 1;
        let ts = p.sample_time;
        let mut block_of = Vec::with_capacity(np);
        let mut block_end = Vec::with_capacity(nm);
        for (j, len) in blocks.iter().enumerate() {
            for _ in 0..*len {
                block_of.push(j);
            }
            block_end.push(block_of.len() - 1);
        }
        let b_pitch = m.b.column(0).into_owned();
        let b_yaw = m.b.column(1).into_owned();
        let ak = &m.a + &b_pitch * k_pitch.transpose();
        // Forced responses: G_k (nx x nz) with x_k = G_k z + h_k.
        let mut g = DMatrix::<f64>::zeros(nx, nz);
        let mut pitch_rows = DMatrix::<f64>::zeros(np, nz);
        let mut yaw_rows = DMatrix::<f64>::zeros(np, nz);
        let mut state_rows: Vec<DMatrix<f64>> = Vec::with_capacity(np + 1);
        state_rows.push(g.clone());
        let mut yaw_acc = DVector::<f64>::zeros(nz);
        for k in 0..np {
            let j = block_of[k];
            let mut a_pitch = g.transpose() * k_pitch;
            a_pitch[j] += 1.0;
            yaw_acc[nm + j] += ts;
            pitch_rows.row_mut(k).copy_from(&a_pitch.transpose());
            yaw_rows.row_mut(k).copy_from(&yaw_acc.transpose());
            let mut next = &m.a * &g;
            // Pitch enters as K x + p: the K x part is already in `ak`, but G must use the full
            // input row, so add B_b a_pitch' and B_g yaw_acc' to A G.
            next += &b_pitch * a_pitch.transpose();
            next += &b_yaw * yaw_acc.transpose();
            g = next;
            state_rows.push(g.clone());
        }
        // The free response h_k = Phi_k theta: h_0 = x0, h_(k+1) = A_K h_k + B_d d + E dv +
        // B_g g_prev.
        let nd = bd.ncols();
        let th = Theta { nx, nd };
        let nt = th.len();
        let unit = |i: usize| {
            let mut r = DVector::<f64>::zeros(nt);
            r[i] = 1.0;
            r
        };
        let mut drive = DMatrix::<f64>::zeros(nx, nt);
        drive.view_mut((0, nx), (nx, nd)).copy_from(bd);
        drive.column_mut(th.wind()).copy_from(&m.e);
        drive.column_mut(th.yaw_prev()).copy_from(&b_yaw);
        let mut phi = Vec::with_capacity(np + 1);
        let mut h = DMatrix::<f64>::zeros(nx, nt);
        h.view_mut((0, 0), (nx, nx)).fill_with_identity();
        phi.push(h.clone());
        for _ in 0..np {
            h = &ak * &h + &drive;
            phi.push(h.clone());
        }
        // An output's free response at step k as a row over theta.
        let free = |c: &DVector<f64>, k: usize| phi[k].transpose() * c;
        let free_pitch_at = |k: usize| free(k_pitch, k);
        let previous_pitch = |k: usize| {
            if k == 0 {
                unit(th.pitch_prev())
            } else {
                free_pitch_at(k - 1)
            }
        };
        // Cost rows: residual = a' z + r' theta, weight w.
        let mut rows: Vec<(DVector<f64>, DVector<f64>, f64)> = Vec::new();
        let wy = p.weight_y * p.weight_y;
        let ws = p.weight_generator_speed * p.weight_generator_speed;
        let wpr = (p.weight_pitch_rate / ts).powi(2);
        let wyr = (p.weight_yaw_rate / ts).powi(2);
        let wp = p.weight_pitch * p.weight_pitch;
        let wg = p.weight_yaw * p.weight_yaw;
        for k in 1..=np {
            rows.push((
                state_rows[k].transpose() * &c_y,
                free(&c_y, k) - unit(th.y_ref()),
                wy,
            ));
            rows.push((
                state_rows[k].transpose() * &c_speed,
                free(&c_speed, k) - unit(th.speed_ref()),
                ws,
            ));
        }
        for k in 0..np {
            let cur = pitch_rows.row(k).transpose();
            let prev = if k == 0 {
                DVector::zeros(nz)
            } else {
                pitch_rows.row(k - 1).transpose()
            };
            rows.push((&cur - prev, free_pitch_at(k) - previous_pitch(k), wpr));
            let cy = yaw_rows.row(k).transpose();
            let py = if k == 0 {
                DVector::zeros(nz)
            } else {
                yaw_rows.row(k - 1).transpose()
            };
            rows.push((&cy - py, DVector::zeros(nt), wyr));
            rows.push((cur, free_pitch_at(k) - unit(th.pitch_ref()), wp));
            rows.push((cy, unit(th.yaw_prev()) - unit(th.yaw_ref()), wg));
        }
        // Normalise the cost so its scale does not depend on the horizon.
        let scale = 1.0 / np as f64;
        let mut hess = DMatrix::<f64>::zeros(nz, nz);
        let mut q_of_theta = DMatrix::<f64>::zeros(nz, nt);
        for (a, r, w) in &rows {
            hess += 2.0 * *w * a * a.transpose();
            q_of_theta += (2.0 * *w * scale) * a * r.transpose();
        }
        hess[(nz - 1, nz - 1)] += 2.0 * p.slack_weight;
        hess *= scale;
        // Constraint rows.
        // Pitch, speed and surge limits are imposed at the first samples (where the applied move
        // is decided) and at every other block end: enough to shape the plan while keeping the
        // QP small (the applied input is clipped to Table 1 regardless).
        let mut sampled: Vec<usize> = (0..np.min(3)).collect();
        for (j, e) in block_end.iter().enumerate() {
            if j % 2 == 0 || j + 1 == block_end.len() {
                sampled.push(*e);
            }
        }
        sampled.sort_unstable();
        sampled.dedup();
        // Each row: a' z <= limit + r' theta (the limit is filled in each sample).
        let mut a_rows: Vec<(DVector<f64>, DVector<f64>)> = Vec::new();
        for &k in &sampled {
            let cur = pitch_rows.row(k).transpose();
            let prev = if k == 0 {
                DVector::zeros(nz)
            } else {
                pitch_rows.row(k - 1).transpose()
            };
            // Beyond the first move the pitch depends on predicted states through the
            // pre-stabilising feedback: soften those rows, or a disturbed prediction can make the
            // QP infeasible. The first move is always feasible (its block offset is free).
            let soft = if k == 0 { 0.0 } else { -1.0 };
            let with_slack = |mut r: DVector<f64>, s: f64| {
                r[nz - 1] = s;
                r
            };
            let pitch_free = free_pitch_at(k);
            let rate_free = &pitch_free - previous_pitch(k);
            a_rows.push((with_slack(cur.clone(), soft), -&pitch_free));
            a_rows.push((with_slack(-cur.clone(), soft), pitch_free.clone()));
            a_rows.push((with_slack(&cur - &prev, soft), -&rate_free));
            a_rows.push((with_slack(-(&cur - &prev), soft), rate_free.clone()));
            let sk = (k + 1).min(np);
            let speed = state_rows[sk].transpose() * &c_speed;
            let speed_free = free(&c_speed, sk);
            a_rows.push((with_slack(speed.clone(), -1.0), -&speed_free));
            a_rows.push((with_slack(-speed, -1.0), speed_free));
            let surge = state_rows[sk].transpose() * &c_surge;
            let surge_free = free(&c_surge, sk);
            a_rows.push((with_slack(surge.clone(), -1.0), -&surge_free));
            a_rows.push((with_slack(-surge, -1.0), surge_free));
        }
        for (j, e) in block_end.iter().enumerate() {
            let yr = yaw_rows.row(*e).transpose();
            a_rows.push((yr.clone(), -unit(th.yaw_prev())));
            a_rows.push((-yr, unit(th.yaw_prev())));
            let mut r = DVector::zeros(nz);
            r[nm + j] = 1.0;
            a_rows.push((r.clone(), DVector::zeros(nt)));
            a_rows.push((-r, DVector::zeros(nt)));
        }
        let mut r = DVector::zeros(nz);
        r[nz - 1] = -1.0;
        a_rows.push((r, DVector::zeros(nt)));
        let mut b_of_theta = DMatrix::zeros(a_rows.len(), nt);
        for (i, (_, r)) in a_rows.iter().enumerate() {
            b_of_theta.row_mut(i).copy_from(&r.transpose());
        }
        let mut free_pitch = DMatrix::zeros(np + 1, nt);
        for k in 0..=np {
            free_pitch
                .row_mut(k)
                .copy_from(&free_pitch_at(k).transpose());
        }
        let a_rows: Vec<DVector<f64>> = a_rows.into_iter().map(|(a, _)| a).collect();
        let mut amat = DMatrix::zeros(a_rows.len(), nz);
        for (i, r) in a_rows.iter().enumerate() {
            amat.row_mut(i).copy_from(&r.transpose());
        }
        let q = vec![0.0; nz];
        let b = vec![1.0; a_rows.len()];
        let cones = [NonnegativeConeT(a_rows.len())];
        let solver = DefaultSolver::new(
            &upper_csc(&hess),
            &q,
            &dense_csc(&amat),
            &b,
            &cones,
            settings(p)?,
        )
        .map_err(|e| ControlError::Numerical(format!("Clarabel setup: {e:?}")))?;
        // Not positive definite (it is for any positive weights): Clarabel every sample.
        let factor = if p.qp_shortcut {
            hess.clone().cholesky()
        } else {
            None
        };
        let rows = a_rows.len();
        Ok(Self {
            np,
            nm,
            nz,
            nx,
            nd,
            ts,
            k_pitch: k_pitch.clone(),
            sampled,
            block_of,
            block_end,
            theta: DVector::zeros(nt),
            q_of_theta,
            b_of_theta,
            free_pitch,
            q,
            b,
            solver,
            factor,
            z: vec![0.0; nz],
            binding: Vec::with_capacity(nz),
            candidate: Vec::with_capacity(nz),
            p_inv_q: DVector::zeros(nz),
            p_inv_aw: DMatrix::zeros(nz, MAX_BINDING.min(nz)),
            schur: vec![0.0; MAX_BINDING.min(nz).pow(2)],
            multipliers: vec![0.0; MAX_BINDING.min(nz)],
            p_q: DVector::zeros(nz),
            z_try: DVector::zeros(nz),
            az: DVector::zeros(rows),
            hess,
            amat,
            slack_linear: p.slack_weight * 0.1,
            pitch_rows,
            yaw_rows,
        })
    }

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

    /// Solves for the current inputs; the status says whether the move can be trusted.
    pub fn solve(&mut self, inp: &MpcInputs) -> MpcSolution {
        let nz = self.nz;
        assert_eq!(
            (inp.x0.len(), inp.disturbance.len()),
            (self.nx, self.nd),
            "MPC inputs of the wrong size"
        );
        let th = Theta {
            nx: self.nx,
            nd: self.nd,
        };
        self.theta.rows_mut(0, th.nx).copy_from(&inp.x0);
        self.theta
            .rows_mut(th.nx, th.nd)
            .copy_from(&inp.disturbance);
        self.theta[th.wind()] = inp.wind;
        self.theta[th.yaw_prev()] = inp.yaw_prev;
        self.theta[th.pitch_prev()] = inp.pitch_prev;
        self.theta[th.y_ref()] = inp.y_ref;
        self.theta[th.speed_ref()] = inp.speed_ref;
        self.theta[th.pitch_ref()] = inp.input_ref[0];
        self.theta[th.yaw_ref()] = inp.input_ref[1];
        // Linear cost term.
        for (j, q) in self.q.iter_mut().enumerate() {
            *q = self.q_of_theta.row(j).dot(&self.theta.transpose());
        }
        // Exact-penalty part of the slack cost: a constraint is only softened when it must be.
        self.q[nz - 1] = self.slack_linear;
        // Constraint right-hand sides: the limits, in the order the rows were built, and the
        // free response.
        let rate = inp.pitch_rate_limit(self.ts);
        let mut r = 0;
        for _ in &self.sampled {
            let limits = [
                inp.pitch_limits[1],
                -inp.pitch_limits[0],
                rate,
                rate,
                inp.speed_limits[1],
                -inp.speed_limits[0],
                inp.surge_limits[1],
                -inp.surge_limits[0],
            ];
            self.b[r..r + 8].copy_from_slice(&limits);
            r += 8;
        }
        for _ in 0..self.nm {
            let limits = [
                inp.yaw_limits[1],
                -inp.yaw_limits[0],
                inp.yaw_rate,
                inp.yaw_rate,
            ];
            self.b[r..r + 4].copy_from_slice(&limits);
            r += 4;
        }
        self.b[r] = 0.0;
        for (i, b) in self.b.iter_mut().enumerate() {
            *b += self.b_of_theta.row(i).dot(&self.theta.transpose());
        }
        if self.shortcut() {
            return MpcSolution {
                pitch: self.k_pitch.dot(&inp.x0) + self.z[0],
                yaw: inp.yaw_prev + self.ts * self.z[self.nm],
                slack: self.z[nz - 1],
                status: SolverStatus::Solved,
                iterations: 0,
            };
        }
        let ok_q = self.solver.update_q(&self.q).is_ok();
        let ok_b = self.solver.update_b(&self.b).is_ok();
        if !(ok_q && ok_b) {
            return MpcSolution {
                pitch: f64::NAN,
                yaw: f64::NAN,
                slack: f64::NAN,
                status: SolverStatus::Unsolved,
                iterations: 0,
            };
        }
        self.solver.solve();
        self.z.copy_from_slice(&self.solver.solution.x);
        let sol = &self.solver.solution;
        self.binding.clear();
        self.binding
            .extend((0..self.b.len()).filter(|&i| sol.z[i] > sol.s[i]));
        let z = &self.z;
        let status = self.solver.solution.status;
        let iterations = self.solver.info.iterations;
        let pitch = self.k_pitch.dot(&inp.x0) + z[0];
        let yaw = inp.yaw_prev + self.ts * z[self.nm];
        MpcSolution {
            pitch,
            yaw,
            slack: z[nz - 1],
            status,
            iterations,
        }
    }

    /// Writes the planned pitch and yaw deviations over the horizon of the last solution into
    /// `out` (used by the fallback to keep following a plan when a later solve fails); `out`
    /// keeps its allocation from sample to sample.
    pub fn plan_into(&self, inp: &MpcInputs, out: &mut Vec<[f64; 2]>) {
        let z = &self.z;
        out.clear();
        for k in 0..self.np {
            let pr = self.pitch_rows.row(k);
            let yr = self.yaw_rows.row(k);
            let mut p = self.free_pitch.row(k).dot(&self.theta.transpose());
            let mut g = inp.yaw_prev;
            for j in 0..self.nz {
                p += pr[j] * z[j];
                g += yr[j] * z[j];
            }
            out.push([p, g]);
        }
    }

    /// The shortcut (module docs): the last binding rows, then the slack's bound alone, as
    /// candidates; true with the minimiser in `self.z` when one satisfies the KKT conditions.
    fn shortcut(&mut self) -> bool {
        if self.factor.is_none() {
            return false;
        }
        let slack_bound = self.b.len() - 1;
        if !self.binding.is_empty() && self.binding != [slack_bound] {
            self.candidate.clear();
            self.candidate.extend_from_slice(&self.binding);
            if self.try_candidate() {
                return true;
            }
        }
        self.candidate.clear();
        self.candidate.push(slack_bound);
        self.try_candidate()
    }

    /// The equality-constrained QP on the rows `self.candidate`; true (and `self.z`,
    /// `self.binding` set) when its solution is the QP's: every multiplier non-negative, every
    /// other row satisfied. Dependent rows (a singular `A_W P^-1 A_W'`) and NaN data fail.
    fn try_candidate(&mut self) -> bool {
        let (nz, m) = (self.nz, self.candidate.len());
        let Some(factor) = self.factor.as_ref() else {
            return false;
        };
        if m > nz.min(MAX_BINDING) {
            return false;
        }
        self.p_inv_q.copy_from_slice(&self.q);
        factor.solve_mut(&mut self.p_inv_q);
        for (c, &i) in self.candidate.iter().enumerate() {
            for j in 0..nz {
                self.p_inv_aw[(j, c)] = self.amat[(i, j)];
            }
        }
        factor.solve_mut(&mut self.p_inv_aw.columns_mut(0, m));
        // S = A_W P^-1 A_W' and its right-hand side -(b_W + A_W P^-1 q).
        for (r, &i) in self.candidate.iter().enumerate() {
            let row = self.amat.row(i);
            for c in 0..m {
                self.schur[r * m + c] = row.dot(&self.p_inv_aw.column(c).transpose());
            }
            self.multipliers[r] = -(self.b[i] + row.dot(&self.p_inv_q.transpose()));
        }
        if !cholesky_solve(&mut self.schur[..m * m], m, &mut self.multipliers[..m]) {
            return false;
        }
        if !self.multipliers[..m]
            .iter()
            .all(|l| l.is_finite() && *l >= 0.0)
        {
            return false;
        }
        // z = -P^-1 q - P^-1 A_W' l.
        self.z_try.copy_from(&self.p_inv_q);
        self.z_try.neg_mut();
        for c in 0..m {
            self.z_try
                .axpy(-self.multipliers[c], &self.p_inv_aw.column(c), 1.0);
        }
        // Stationarity, checked rather than trusted (a nearly singular P, from zero weights, or
        // nearly dependent rows would make the factors inaccurate): P z + q + A_W' l = 0.
        self.p_q.copy_from_slice(&self.q);
        self.p_q.gemv(1.0, &self.hess, &self.z_try, 1.0);
        let mut scale = self.q.iter().fold(1.0f64, |m, v| m.max(v.abs()));
        for (c, &i) in self.candidate.iter().enumerate() {
            let l = self.multipliers[c];
            scale = scale.max(l.abs());
            for j in 0..nz {
                self.p_q[j] += l * self.amat[(i, j)];
            }
        }
        if !self.p_q.iter().all(|r| r.abs() <= 1e-9 * scale) {
            return false;
        }
        self.az.gemv(1.0, &self.amat, &self.z_try, 0.0);
        for (i, (a, b)) in self.az.iter().zip(&self.b).enumerate() {
            let feasible = if self.candidate.contains(&i) {
                (a - b).abs() <= 1e-9 * (1.0 + b.abs())
            } else {
                *a <= *b
            };
            if !feasible {
                return false;
            }
        }
        self.z.copy_from_slice(self.z_try.as_slice());
        self.binding.clear();
        for (c, &i) in self.candidate.iter().enumerate() {
            if self.multipliers[c] > 0.0 {
                self.binding.push(i);
            }
        }
        true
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

impl MpcInputs {
    fn pitch_rate_limit(&self, ts: f64) -> f64 {
        self.pitch_rate_max * ts
    }
}

/// A QP of [`Mpc::qp_data`] solved by Clarabel to `tolerance` (gap and feasibility, 200
/// iterations at most): a reference for tests and benchmarks. `None` when Clarabel refuses the
/// data or ends neither Solved nor AlmostSolved.
pub fn reference_solution(
    p: &DMatrix<f64>,
    q: &[f64],
    a: &DMatrix<f64>,
    b: &[f64],
    tolerance: f64,
) -> Option<Vec<f64>> {
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .tol_gap_abs(tolerance)
        .tol_gap_rel(tolerance)
        .tol_feas(tolerance)
        .max_iter(200)
        .build()
        .ok()?;
    let cones = [NonnegativeConeT(b.len())];
    let mut s = DefaultSolver::new(&upper_csc(p), q, &dense_csc(a), b, &cones, settings).ok()?;
    s.solve();
    matches!(
        s.solution.status,
        SolverStatus::Solved | SolverStatus::AlmostSolved
    )
    .then(|| s.solution.x.clone())
}

/// Most binding rows the shortcut tries as one candidate (more go to Clarabel).
const MAX_BINDING: usize = 16;

/// Solves `S x = rhs` in place (`S`: `m x m` symmetric, row-major, overwritten by its Cholesky
/// factor; `rhs` by `x`); false when `S` is not numerically positive definite.
fn cholesky_solve(s: &mut [f64], m: usize, rhs: &mut [f64]) -> bool {
    for j in 0..m {
        let scale = s[j * m + j].abs().max(f64::MIN_POSITIVE);
        let mut d = s[j * m + j];
        for k in 0..j {
            d -= s[j * m + k] * s[j * m + k];
        }
        if d.is_nan() || d <= 1e-12 * scale {
            return false;
        }
        let d = d.sqrt();
        s[j * m + j] = d;
        for i in j + 1..m {
            let mut v = s[i * m + j];
            for k in 0..j {
                v -= s[i * m + k] * s[j * m + k];
            }
            s[i * m + j] = v / d;
        }
    }
    for i in 0..m {
        let mut v = rhs[i];
        for k in 0..i {
            v -= s[i * m + k] * rhs[k];
        }
        rhs[i] = v / s[i * m + i];
    }
    for i in (0..m).rev() {
        let mut v = rhs[i];
        for k in i + 1..m {
            v -= s[k * m + i] * rhs[k];
        }
        rhs[i] = v / s[i * m + i];
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testbed::SingleTurbine;
    use crate::{ControllerParams, Targets};

    /// The QP `(P, q, A, b)` solved by Clarabel to 1e-10.
    fn reference(p: &DMatrix<f64>, q: &[f64], a: &DMatrix<f64>, b: &[f64]) -> Vec<f64> {
        reference_solution(p, q, a, b, 1e-10).expect("Clarabel solves the reference")
    }

    /// Over a turbulent move 0 -> 60 m and back to 0 m, every sample the shortcut solved agrees
    /// with a tight Clarabel solve of the same QP, and both paths are taken.
    #[test]
    fn the_shortcut_gives_the_qp_minimiser() {
        let mut tb = SingleTurbine::new(ControllerParams::default(), true).unwrap();
        let (mut shortcut, mut clarabel, mut several_rows) = (0, 0, 0);
        for k in 0..900 {
            let y = if k < 500 { 60.0 } else { 0.0 };
            let targets = Targets {
                x: 84.0,
                y,
                power: 5.0e6,
            };
            tb.step(&targets).unwrap();
            let Some(mpc) = tb.controller.active_mpc() else {
                continue;
            };
            if tb.controller.diagnostics().iterations > 0 {
                clarabel += 1;
                continue;
            }
            shortcut += 1;
            // Binding rows besides the slack's bound: the first candidate was accepted.
            several_rows += usize::from(mpc.binding_rows().len() > 1);
            let (p, q, a, b) = mpc.qp_data();
            let exact = reference(&p, &q, &a, &b);
            let z = mpc.solution();
            let scale = exact.iter().fold(1.0f64, |m, v| m.max(v.abs()));
            for (i, (zi, ei)) in z.iter().zip(&exact).enumerate() {
                assert!(
                    (zi - ei).abs() <= 1e-6 * scale,
                    "sample {k}, z[{i}]: shortcut {zi} vs Clarabel {ei}"
                );
            }
            // No feasible point does better (the reference is one), and z is feasible.
            let cost = |x: &[f64]| {
                let x = DVector::from_column_slice(x);
                0.5 * (x.transpose() * &p * &x)[0] + x.dot(&DVector::from_column_slice(&q))
            };
            let (mine, theirs) = (cost(z), cost(&exact));
            assert!(
                mine <= theirs + 1e-9 * (1.0 + theirs.abs()),
                "sample {k}: cost {mine} above Clarabel's {theirs}"
            );
            let az = &a * DVector::from_column_slice(z);
            assert!(
                az.iter()
                    .zip(&b)
                    .all(|(l, r)| *l <= *r + 1e-9 * (1.0 + r.abs())),
                "sample {k}"
            );
        }
        assert!(
            shortcut > 100 && clarabel > 20 && several_rows > 20,
            "{shortcut} {clarabel} {several_rows}"
        );
    }

    #[test]
    fn the_small_cholesky_solves_and_refuses_singular_matrices() {
        // [4 2; 2 3] x = [2; 1] -> x = [0.5, 0].
        let mut s = [4.0, 2.0, 2.0, 3.0];
        let mut rhs = [2.0, 1.0];
        assert!(cholesky_solve(&mut s, 2, &mut rhs));
        assert!(
            (rhs[0] - 0.5).abs() < 1e-15 && rhs[1].abs() < 1e-15,
            "{rhs:?}"
        );
        // Two equal rows of A_W give a singular Schur complement.
        let mut s = [1.0, 1.0, 1.0, 1.0];
        assert!(!cholesky_solve(&mut s, 2, &mut [1.0, 1.0]));
        let mut s = [f64::NAN];
        assert!(!cholesky_solve(&mut s, 1, &mut [1.0]));
    }

    /// With and without the shortcut the closed loop is the same to the solver's tolerance.
    #[test]
    fn the_closed_loop_does_not_depend_on_the_shortcut() {
        let run = |qp_shortcut: bool| {
            let mut tb = SingleTurbine::new(
                ControllerParams {
                    qp_shortcut,
                    ..ControllerParams::default()
                },
                true,
            )
            .unwrap();
            let targets = Targets {
                x: 84.0,
                y: 60.0,
                power: 5.0e6,
            };
            let mut calls = 0;
            let trace: Vec<[f64; 3]> = (0..600)
                .map(|_| {
                    let c = tb.step(&targets).unwrap();
                    calls += usize::from(tb.controller.diagnostics().iterations > 0);
                    [c.pitch, c.yaw, tb.outputs().position[1]]
                })
                .collect();
            (trace, calls)
        };
        let ((on, calls_on), (off, calls_off)) = (run(true), run(false));
        assert!(calls_on < calls_off / 2, "{calls_on} vs {calls_off}");
        for (k, (a, b)) in on.iter().zip(&off).enumerate() {
            assert!(
                (a[0] - b[0]).abs() < 1e-4,
                "sample {k}: pitch {a:?} vs {b:?}"
            );
            assert!((a[1] - b[1]).abs() < 1e-4, "sample {k}: yaw {a:?} vs {b:?}");
            assert!(
                (a[2] - b[2]).abs() < 1e-3,
                "sample {k}: sway {a:?} vs {b:?}"
            );
        }
    }
}
