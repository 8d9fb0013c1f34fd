//! The solve: a sample's parameters into `q` and `b` in place, then the shortcut or Clarabel;
//! Clarabel's settings, the dense-to-CSC conversions, and a reference solve for tests.

use super::{Mpc, MpcInputs, MpcSolution, Theta};
use crate::ControlError;
use crate::params::ControllerParams;
use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT,
    SolverStatus,
};
use nalgebra::DMatrix;

pub(super) fn settings(p: &ControllerParams) -> Result<DefaultSettings<f64>, ControlError> {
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
}

impl MpcInputs {
    pub(super) fn pitch_rate_limit(&self, ts: f64) -> f64 {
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
