//! Condensing: the QP of one operating point, built once (the forced and free responses over
//! the horizon, the cost and constraint rows, the maps from a sample's parameters to `q` and
//! `b`), and the plan over the horizon read back from a solution.

use super::kkt::MAX_BINDING;
use super::solve::settings;
use super::{Mpc, MpcInputs, Theta, dense_csc, upper_csc};
use crate::ControlError;
use crate::linear::DiscreteModel;
use crate::params::ControllerParams;
use clarabel::solver::{DefaultSettings, DefaultSolver, NonnegativeConeT};
use nalgebra::{DMatrix, DVector};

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
        let solver_settings = settings(p)?;
        let solver = new_solver(&hess, &amat, solver_settings.clone())?;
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
            solver_settings,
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
}

/// The Clarabel solver of a condensed QP `min 1/2 z'Pz + q'z` s.t. `A z <= b`, set up with
/// `q = 0`, `b = 1` (every solve updates both first).
pub(super) fn new_solver(
    hess: &DMatrix<f64>,
    amat: &DMatrix<f64>,
    settings: DefaultSettings<f64>,
) -> Result<DefaultSolver<f64>, ControlError> {
    let q = vec![0.0; hess.nrows()];
    let b = vec![1.0; amat.nrows()];
    let cones = [NonnegativeConeT(amat.nrows())];
    DefaultSolver::new(&upper_csc(hess), &q, &dense_csc(amat), &b, &cones, settings)
        .map_err(|e| ControlError::Numerical(format!("Clarabel setup: {e:?}")))
}
