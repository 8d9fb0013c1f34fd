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
    // A centred rotor: the circles inside it are integrated in closed form (D17), so the
    // 10-point and the 400-point rules agree (FOWFSim-Dyn's 10-point rule gives 11.3342).
    assert!((v10 - 11.3287).abs() < 1e-3, "{v10}");
    assert!((v400 - 11.3287).abs() < 1e-3, "{v400}");
    assert!((v10 - v400).abs() < 1e-9, "{v10} vs {v400}");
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
        // The reference: the closed-form inside part and the same trapezoid rule over the
        // annulus with one exp per point.
        let rr = 63.0;
        let inside = (rr - d).max(0.0);
        let full = std::f64::consts::TAU * b * b * (1.0 - (-inside * inside / (2.0 * b * b)).exp());
        let lo = (d - rr).abs();
        let step = (d + rr - lo) / (points - 1) as f64;
        let mut sum = 0.0;
        for k in 0..points {
            let r = lo + step * k as f64;
            let w = if k == 0 || k == points - 1 { 0.5 } else { 1.0 };
            sum += w * r * overlap_angle(d, r, rr) * (-r * r / (2.0 * b * b)).exp();
        }
        let direct = (full + sum * step) / (std::f64::consts::PI * rr * rr);
        let f = rotor_shape_factor(d, rr, b, points);
        // Rounding of the product recurrence accumulates over up to 100 points: 1e-12 relative.
        proptest::prop_assert!((f - direct).abs() <= 1e-12 * direct.abs() + 1e-300, "{f} vs {direct}");
    }

    #[test]
    fn the_rotor_average_is_continuous_in_the_offset(d in 0.0f64..200.0, b in 20.0f64..200.0) {
        // A 1e-9 m move changes the average by no more than its slope allows (FOWFSim-Dyn's
        // rule jumped by a tenth at d = 0).
        let rr = 63.0;
        let a = rotor_shape_factor(d, rr, b, 10);
        let c = rotor_shape_factor(d + 1e-9, rr, b, 10);
        proptest::prop_assert!((a - c).abs() < 1e-8, "{a} vs {c} at d = {d}");
    }

    #[test]
    fn shape_factor_is_a_fraction(d in 0.0f64..400.0, b in 20.0f64..200.0) {
        let f = rotor_shape_factor(d, 63.0, b, 50);
        proptest::prop_assert!((-1e-12..=1.0 + 1e-9).contains(&f));
    }
}
