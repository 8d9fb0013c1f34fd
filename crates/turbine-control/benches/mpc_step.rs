//! MPC step time over a closed-loop hour (reduced model, paper turbulence, y 0 -> 72 m), with
//! the shortcut (the default) and with Clarabel on every sample, in the same process; the
//! Clarabel sequence also solved by OSQP (sparse ADMM, eps 1e-3, warm start) as a baseline, and
//! the first-move accuracy of both against a tight-tolerance (1e-10) Clarabel solve.
//!
//! `bash scripts/bench.sh` (OSQP's C build needs cmake, which the venv provides).

use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus,
};
use nalgebra::DMatrix;
use std::time::Instant;
use turbine_control::mpc::{dense_csc, reference_solution, upper_csc};
use turbine_control::testbed::SingleTurbine;
use turbine_control::{ControllerParams, Targets};
fn pct(v: &mut [f64], p: f64) -> f64 {
    v.sort_by(f64::total_cmp);
    v[((v.len() - 1) as f64 * p).round() as usize]
}

/// One closed-loop hour: per QP sample the controller step and QP times, the iterations (0: the
/// shortcut solved it), the QP data and its solution; the unsolved count and the final sway.
struct Hour {
    times: Vec<f64>,
    qp_times: Vec<f64>,
    iters: Vec<f64>,
    qps: Vec<QpData>,
    solutions: Vec<Vec<f64>>,
    /// Per entry of `qps`: solved by the shortcut.
    shortcut: Vec<bool>,
    unsolved: usize,
    final_y: f64,
}

type QpData = (DMatrix<f64>, Vec<f64>, DMatrix<f64>, Vec<f64>);

fn hour(qp_shortcut: bool) -> Hour {
    let params = ControllerParams {
        qp_shortcut,
        ..ControllerParams::default()
    };
    let mut tb = SingleTurbine::new(params, true).unwrap();
    let targets = Targets {
        x: 84.0,
        y: 72.0,
        power: 5.0e6,
    };
    let mut h = Hour {
        times: Vec::new(),
        qp_times: Vec::new(),
        iters: Vec::new(),
        qps: Vec::new(),
        solutions: Vec::new(),
        shortcut: Vec::new(),
        unsolved: 0,
        final_y: 0.0,
    };
    for _ in 0..3600 {
        tb.step(&targets).unwrap();
        let d = tb.controller.diagnostics();
        // Samples that (re)built the schedule include trims and linearisations: not a QP step.
        if d.events.iter().all(|e| !e.starts_with("schedule")) {
            h.times.push(d.solve_time);
            h.qp_times.push(d.qp_time);
            h.iters.push(f64::from(d.iterations));
        }
        if d.solver_status.code() >= 2 {
            h.unsolved += 1;
        }
        if let Some(mpc) = tb.controller.active_mpc() {
            h.qps.push(mpc.qp_data());
            h.solutions.push(mpc.solution().to_vec());
            h.shortcut.push(d.iterations == 0);
        }
    }
    h.final_y = tb.outputs().position[1];
    h
}

fn main() {
    let params = ControllerParams::default();
    let nm = params.control_horizon;
    let ts = params.sample_time;
    // The same hour with the shortcut (the default) and with Clarabel on every sample.
    let fast = hour(true);
    let Hour {
        times,
        qp_times,
        iters,
        qps,
        unsolved,
        final_y,
        ..
    } = hour(false);
    println!(
        "closed-loop hour: {} samples, final y = {final_y:.2} m (with the shortcut {:.2} m), unsolved QPs: {unsolved} ({})",
        times.len(),
        fast.final_y,
        fast.unsolved
    );
    let shortcut_share =
        fast.iters.iter().filter(|i| **i == 0.0).count() as f64 / fast.iters.len() as f64;
    let (med_fast, med_full) = (
        pct(&mut fast.times.clone(), 0.5),
        pct(&mut times.clone(), 0.5),
    );
    let (mean_fast, mean_full) = (
        fast.times.iter().sum::<f64>() / fast.times.len() as f64,
        times.iter().sum::<f64>() / times.len() as f64,
    );
    println!(
        "shortcut: {:.1} % of the samples solved without Clarabel; controller step median {:.1} us, mean {:.1} us (Clarabel every sample: median {:.1} us, mean {:.1} us); ratio of means {:.2}",
        100.0 * shortcut_share,
        med_fast * 1e6,
        mean_fast * 1e6,
        med_full * 1e6,
        mean_full * 1e6,
        mean_full / mean_fast
    );
    let med = med_full;
    let p99 = pct(&mut times.clone(), 0.99);
    println!(
        "  of which the QP (update, Clarabel): median {:.1} us; iterations median {}",
        pct(&mut qp_times.clone(), 0.5) * 1e6,
        pct(&mut iters.clone(), 0.5)
    );
    println!(
        "Clarabel (estimator + QP, tol 1e-5, no refinement): median {:.1} us, p99 {:.1} us",
        med * 1e6,
        p99 * 1e6
    );
    // The shortcut's solutions against a 1e-10 Clarabel solve of the same QPs.
    let (mut sc_pitch, mut sc_yaw): (f64, f64) = (0.0, 0.0);
    let mut compared = 0;
    for (((p, q, a, b), z), by_shortcut) in fast.qps.iter().zip(&fast.solutions).zip(&fast.shortcut)
    {
        if !by_shortcut {
            continue;
        }
        compared += 1;
        let r = reference_solution(p, q, a, b, 1e-10).expect("reference solved");
        sc_pitch = sc_pitch.max((z[0] - r[0]).abs().to_degrees());
        sc_yaw = sc_yaw.max(((z[nm] - r[nm]) * ts).abs().to_degrees());
    }
    println!(
        "shortcut's first move vs 1e-10 Clarabel solve ({compared} samples): pitch {sc_pitch:.2e} deg, yaw {sc_yaw:.2e} deg"
    );

    // Tight-tolerance reference and the Clarabel-only solve time on the recorded sequence.
    let mut dev_pitch: f64 = 0.0;
    let mut dev_yaw: f64 = 0.0;
    let mut cl_times = Vec::new();
    let mut refs = Vec::with_capacity(qps.len());
    for (p, q, a, b) in &qps {
        let r = reference_solution(p, q, a, b, 1e-10).expect("reference solved");
        refs.push(r);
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
