//! Unit tests of the MPC: the shortcut against Clarabel, the small Cholesky, and the closed loop
//! with and without the shortcut.

use super::kkt::cholesky_solve;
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
