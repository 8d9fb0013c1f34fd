//! MPC step time over a closed-loop hour (reduced model, paper turbulence, y 0 -> 72 m), with
//! the same QP sequence solved by OSQP (sparse ADMM, eps 1e-3, warm start) as a baseline in the
//! same process, and the first-move accuracy against a tight-tolerance (1e-10) Clarabel solve.
//!
//! `bash scripts/bench.sh` (OSQP's C build needs cmake, which the venv provides).

use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus,
};
use nalgebra::DMatrix;
use std::time::Instant;
use turbine_control::mpc::{dense_csc, upper_csc};
use turbine_control::testbed::SingleTurbine;
use turbine_control::{ControllerParams, Targets};
fn pct(v: &mut [f64], p: f64) -> f64 {
    v.sort_by(f64::total_cmp);
    v[((v.len() - 1) as f64 * p).round() as usize]
}

fn main() {
    let params = ControllerParams::default();
    let nm = params.control_horizon;
    let ts = params.sample_time;
    let mut tb = SingleTurbine::new(params, true).unwrap();
    let targets = Targets {
        x: 84.0,
        y: 72.0,
        power: 5.0e6,
    };
    let mut times = Vec::new();
    let mut qp_times = Vec::new();
    let mut iters = Vec::new();
    let mut unsolved = 0;
    let mut qps = Vec::new();
    for _ in 0..3600 {
        tb.step(&targets).unwrap();
        let d = tb.controller.diagnostics();
        // Samples that (re)built the schedule include trims and linearisations: not a QP step.
        if d.events.iter().all(|e| !e.starts_with("schedule")) {
            times.push(d.solve_time);
            qp_times.push(d.qp_time);
            iters.push(f64::from(d.iterations));
        }
        if d.solver_status.code() >= 2 {
            unsolved += 1;
        }
        if let Some(mpc) = tb.controller.active_mpc() {
            qps.push(mpc.qp_data());
        }
    }
    println!(
        "closed-loop hour: {} samples, final y = {:.2} m, unsolved QPs: {unsolved}",
        times.len(),
        tb.outputs().position[1]
    );
    let med = pct(&mut times.clone(), 0.5);
    let p99 = pct(&mut times.clone(), 0.99);
    println!(
        "  of which the QP (free response, update, Clarabel): median {:.1} us; iterations median {}",
        pct(&mut qp_times.clone(), 0.5) * 1e6,
        pct(&mut iters.clone(), 0.5)
    );
    println!(
        "Clarabel (estimator + QP, tol 1e-5, no refinement): median {:.1} us, p99 {:.1} us",
        med * 1e6,
        p99 * 1e6
    );

    // Tight-tolerance reference and the Clarabel-only solve time on the recorded sequence.
    let mut dev_pitch: f64 = 0.0;
    let mut dev_yaw: f64 = 0.0;
    let mut cl_times = Vec::new();
    let mut refs = Vec::with_capacity(qps.len());
    for (p, q, a, b) in &qps {
        let settings = DefaultSettingsBuilder::default()
            .verbose(false)
            .tol_gap_abs(1e-10)
            .tol_gap_rel(1e-10)
            .tol_feas(1e-10)
            .max_iter(200)
            .build()
            .unwrap();
        let mut s = DefaultSolver::new(
            &upper_csc(p),
            q,
            &dense_csc(a),
            b,
            &[NonnegativeConeT(b.len())],
            settings,
        )
        .unwrap();
        s.solve();
        refs.push(s.solution.x.clone());
        let settings = DefaultSettingsBuilder::default()
            .verbose(false)
            .presolve_enable(false)
            .input_sparse_dropzeros(false)
            .tol_gap_abs(1e-7)
            .tol_gap_rel(1e-7)
            .tol_feas(1e-7)
            .build()
            .unwrap();
        let mut s2 = DefaultSolver::new(
            &upper_csc(p),
            q,
            &dense_csc(a),
            b,
            &[NonnegativeConeT(b.len())],
            settings,
        )
        .unwrap();
        let t0 = Instant::now();
        s2.solve();
        cl_times.push(t0.elapsed().as_secs_f64());
        assert!(matches!(
            s2.solution.status,
            SolverStatus::Solved | SolverStatus::AlmostSolved
        ));
        let x = &s2.solution.x;
        let r = refs.last().unwrap();
        dev_pitch = dev_pitch.max((x[0] - r[0]).abs().to_degrees());
        dev_yaw = dev_yaw.max(((x[nm] - r[nm]) * ts).abs().to_degrees());
    }
    println!(
        "Clarabel QP only (fresh solver, same sequence): median {:.1} us, p99 {:.1} us; first move vs 1e-10 solve: pitch {:.2e} deg, yaw {:.2e} deg",
        pct(&mut cl_times.clone(), 0.5) * 1e6,
        pct(&mut cl_times.clone(), 0.99) * 1e6,
        dev_pitch,
        dev_yaw
    );

    // OSQP baseline on the same QPs (A z <= b -> l = -inf, u = b), warm-started across samples.
    let mut os_times = Vec::new();
    let mut os_dev_pitch: f64 = 0.0;
    let mut os_dev_yaw: f64 = 0.0;
    let mut os_fail = 0;
    let settings = osqp::Settings::default()
        .verbose(false)
        .eps_abs(1e-3)
        .eps_rel(1e-3)
        .warm_start(true)
        .polish(false);
    let mut prob: Option<(osqp::Problem, DMatrix<f64>, DMatrix<f64>)> = None;
    for ((p, q, a, b), r) in qps.iter().zip(&refs) {
        let l = vec![-f64::INFINITY; b.len()];
        let rebuild = prob.as_ref().is_none_or(|(_, pp, aa)| pp != p || aa != a);
        let t0 = Instant::now();
        if rebuild {
            let pc =
                osqp::CscMatrix::from_column_iter_dense(p.nrows(), p.ncols(), p.iter().cloned())
                    .into_upper_tri();
            let ac =
                osqp::CscMatrix::from_column_iter_dense(a.nrows(), a.ncols(), a.iter().cloned());
            prob = Some((
                osqp::Problem::new(pc, q, ac, &l, b, &settings).unwrap(),
                p.clone(),
                a.clone(),
            ));
        } else if let Some((pr, _, _)) = prob.as_mut() {
            pr.update_lin_cost(q);
            pr.update_bounds(&l, b);
        }
        let (pr, _, _) = prob.as_mut().unwrap();
        let res = pr.solve();
        let dt = t0.elapsed().as_secs_f64();
        match res.x() {
            Some(x) => {
                if !rebuild {
                    os_times.push(dt);
                }
                os_dev_pitch = os_dev_pitch.max((x[0] - r[0]).abs().to_degrees());
                os_dev_yaw = os_dev_yaw.max(((x[nm] - r[nm]) * ts).abs().to_degrees());
            }
            None => os_fail += 1,
        }
    }
    let os_med = pct(&mut os_times.clone(), 0.5);
    println!(
        "OSQP 0.6 (eps 1e-3, warm start): median {:.1} us, p99 {:.1} us, not solved {os_fail}; first move vs 1e-10 solve: pitch {:.2e} deg, yaw {:.2e} deg",
        os_med * 1e6,
        pct(&mut os_times.clone(), 0.99) * 1e6,
        os_dev_pitch,
        os_dev_yaw
    );
    println!(
        "ratio OSQP / Clarabel (QP only, medians): {:.2}",
        os_med / pct(&mut cl_times.clone(), 0.5)
    );
}
