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
use nalgebra::{DMatrix, DVector};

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
    /// Clarabel status.
    pub status: SolverStatus,
    /// Interior-point iterations.
    pub iterations: u32,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum CostKind {
    Y,
    Speed,
    PitchRate,
    YawRate,
    Pitch,
    Yaw,
}

/// One operating point's condensed QP and its Clarabel solver.
pub struct Mpc {
    np: usize,
    nm: usize,
    nz: usize,
    ts: f64,
    ak: DMatrix<f64>,
    k_pitch: DVector<f64>,
    b_yaw: DVector<f64>,
    e: DVector<f64>,
    bd: DMatrix<f64>,
    c_y: DVector<f64>,
    c_speed: DVector<f64>,
    c_surge: DVector<f64>,
    block_of: Vec<usize>,
    block_end: Vec<usize>,
    sampled: Vec<usize>,
    /// Cost rows: kind, step, weight; their `a` vectors are the rows of `cost_a`.
    cost: Vec<(CostKind, usize, f64)>,
    cost_a: DMatrix<f64>,
    q: Vec<f64>,
    b: Vec<f64>,
    hx: Vec<DVector<f64>>,
    solver: DefaultSolver<f64>,
    hess: DMatrix<f64>,
    amat: DMatrix<f64>,
    drive: DVector<f64>,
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
        // Cost rows.
        let mut cost = Vec::new();
        let mut rows: Vec<DVector<f64>> = Vec::new();
        let wy = p.weight_y * p.weight_y;
        let ws = p.weight_generator_speed * p.weight_generator_speed;
        let wpr = (p.weight_pitch_rate / ts).powi(2);
        let wyr = (p.weight_yaw_rate / ts).powi(2);
        let wp = p.weight_pitch * p.weight_pitch;
        let wg = p.weight_yaw * p.weight_yaw;
        for k in 1..=np {
            rows.push(state_rows[k].transpose() * &c_y);
            cost.push((CostKind::Y, k, wy));
            rows.push(state_rows[k].transpose() * &c_speed);
            cost.push((CostKind::Speed, k, ws));
        }
        for k in 0..np {
            let cur = pitch_rows.row(k).transpose();
            let prev = if k == 0 {
                DVector::zeros(nz)
            } else {
                pitch_rows.row(k - 1).transpose()
            };
            rows.push(&cur - prev);
            cost.push((CostKind::PitchRate, k, wpr));
            let cy = yaw_rows.row(k).transpose();
            let py = if k == 0 {
                DVector::zeros(nz)
            } else {
                yaw_rows.row(k - 1).transpose()
            };
            rows.push(&cy - py);
            cost.push((CostKind::YawRate, k, wyr));
            rows.push(cur);
            cost.push((CostKind::Pitch, k, wp));
            rows.push(cy);
            cost.push((CostKind::Yaw, k, wg));
        }
        let mut cost_a = DMatrix::zeros(rows.len(), nz);
        for (i, r) in rows.iter().enumerate() {
            cost_a.row_mut(i).copy_from(&r.transpose());
        }
        let mut hess = DMatrix::<f64>::zeros(nz, nz);
        for (i, (_, _, w)) in cost.iter().enumerate() {
            let a = cost_a.row(i);
            hess += 2.0 * *w * a.transpose() * a;
        }
        hess[(nz - 1, nz - 1)] += 2.0 * p.slack_weight;
        // Normalise the cost so its scale does not depend on the horizon.
        let scale = 1.0 / np as f64;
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
        let mut a_rows: Vec<DVector<f64>> = Vec::new();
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
            let mut r = cur.clone();
            r[nz - 1] = soft;
            a_rows.push(r);
            let mut r = -cur.clone();
            r[nz - 1] = soft;
            a_rows.push(r);
            let mut r = &cur - &prev;
            r[nz - 1] = soft;
            a_rows.push(r);
            let mut r = -(&cur - &prev);
            r[nz - 1] = soft;
            a_rows.push(r);
            let sk = (k + 1).min(np);
            let mut r = state_rows[sk].transpose() * &c_speed;
            r[nz - 1] = -1.0;
            a_rows.push(r);
            let mut r = -(state_rows[sk].transpose() * &c_speed);
            r[nz - 1] = -1.0;
            a_rows.push(r);
            let mut r = state_rows[sk].transpose() * &c_surge;
            r[nz - 1] = -1.0;
            a_rows.push(r);
            let mut r = -(state_rows[sk].transpose() * &c_surge);
            r[nz - 1] = -1.0;
            a_rows.push(r);
        }
        for (j, e) in block_end.iter().enumerate() {
            let yr = yaw_rows.row(*e).transpose();
            a_rows.push(yr.clone());
            a_rows.push(-yr);
            let mut r = DVector::zeros(nz);
            r[nm + j] = 1.0;
            a_rows.push(r.clone());
            a_rows.push(-r);
        }
        let mut r = DVector::zeros(nz);
        r[nz - 1] = -1.0;
        a_rows.push(r);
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
        Ok(Self {
            np,
            nm,
            nz,
            ts,
            ak,
            k_pitch: k_pitch.clone(),
            b_yaw,
            e: m.e.clone(),
            bd: bd.clone(),
            c_y,
            c_speed,
            c_surge,
            block_of,
            block_end,
            sampled,
            cost,
            cost_a: cost_a * scale,
            q,
            b,
            hx: vec![DVector::zeros(nx); np + 1],
            solver,
            hess,
            amat,
            drive: DVector::zeros(nx),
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
        // Free response h_k.
        self.hx[0].copy_from(&inp.x0);
        // drive = B_g g0 + E dv + B_d d, then h_(k+1) = A_K h_k + drive, in preallocated buffers.
        self.drive.copy_from(&self.e);
        self.drive *= inp.wind;
        self.drive.axpy(inp.yaw_prev, &self.b_yaw, 1.0);
        self.drive.gemv(1.0, &self.bd, &inp.disturbance, 1.0);
        for k in 0..self.np {
            let (done, rest) = self.hx.split_at_mut(k + 1);
            rest[0].copy_from(&self.drive);
            rest[0].gemv(1.0, &self.ak, &done[k], 1.0);
        }
        let pitch_c = |k: usize, hx: &[DVector<f64>], kp: &DVector<f64>| -> f64 { kp.dot(&hx[k]) };
        // Linear cost term.
        self.q.iter_mut().for_each(|v| *v = 0.0);
        // Exact-penalty part of the slack cost: a constraint is only softened when it must be.
        self.q[nz - 1] = self.slack_linear;
        for (i, (kind, k, w)) in self.cost.iter().enumerate() {
            let c = match kind {
                CostKind::Y => self.c_y.dot(&self.hx[*k]) - inp.y_ref,
                CostKind::Speed => self.c_speed.dot(&self.hx[*k]) - inp.speed_ref,
                CostKind::PitchRate => {
                    let prev = if *k == 0 {
                        inp.pitch_prev
                    } else {
                        pitch_c(*k - 1, &self.hx, &self.k_pitch)
                    };
                    pitch_c(*k, &self.hx, &self.k_pitch) - prev
                }
                CostKind::YawRate => 0.0,
                CostKind::Pitch => pitch_c(*k, &self.hx, &self.k_pitch) - inp.input_ref[0],
                CostKind::Yaw => inp.yaw_prev - inp.input_ref[1],
            };
            if c != 0.0 {
                let f = 2.0 * w * c;
                for j in 0..nz {
                    self.q[j] += f * self.cost_a[(i, j)];
                }
            }
        }
        // Constraint right-hand sides, in the order the rows were built.
        let mut r = 0;
        let rate = self.ts;
        for &k in &self.sampled {
            let ck = pitch_c(k, &self.hx, &self.k_pitch);
            let cprev = if k == 0 {
                inp.pitch_prev
            } else {
                pitch_c(k - 1, &self.hx, &self.k_pitch)
            };
            let sk = (k + 1).min(self.np);
            self.b[r] = inp.pitch_limits[1] - ck;
            self.b[r + 1] = -(inp.pitch_limits[0] - ck);
            self.b[r + 2] = inp.pitch_rate_limit(rate) - (ck - cprev);
            self.b[r + 3] = inp.pitch_rate_limit(rate) + (ck - cprev);
            let cs = self.c_speed.dot(&self.hx[sk]);
            self.b[r + 4] = inp.speed_limits[1] - cs;
            self.b[r + 5] = -(inp.speed_limits[0] - cs);
            let cx = self.c_surge.dot(&self.hx[sk]);
            self.b[r + 6] = inp.surge_limits[1] - cx;
            self.b[r + 7] = -(inp.surge_limits[0] - cx);
            r += 8;
        }
        for _ in 0..self.nm {
            self.b[r] = inp.yaw_limits[1] - inp.yaw_prev;
            self.b[r + 1] = -(inp.yaw_limits[0] - inp.yaw_prev);
            self.b[r + 2] = inp.yaw_rate;
            self.b[r + 3] = inp.yaw_rate;
            r += 4;
        }
        self.b[r] = 0.0;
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
        let z = &self.solver.solution.x;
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
        let z = &self.solver.solution.x;
        out.clear();
        for k in 0..self.np {
            let pr = self.pitch_rows.row(k);
            let yr = self.yaw_rows.row(k);
            let mut p = self.k_pitch.dot(&self.hx[k]);
            let mut g = inp.yaw_prev;
            for j in 0..self.nz {
                p += pr[j] * z[j];
                g += yr[j] * z[j];
            }
            out.push([p, g]);
        }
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
