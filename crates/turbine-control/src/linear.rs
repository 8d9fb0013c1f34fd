//! Linearisation (eqs 15-16), zero-order-hold discretisation and discrete Riccati equations.
//!
//! `A = df/dX`, `B = df/du` (`u = [beta, gamma]`, rad), `E = df/dv` by central differences with
//! steps small enough to stay inside one cell of the bilinear Cp/Ct table (pitch cells are
//! 0.606 deg wide, the steps 6e-4 deg). The ZOH model follows from the matrix exponential of
//! `[[A, B, E], [0, 0, 0]] T_s`.

use crate::ControlError;
use crate::prediction::PredictionModel;
use crate::trim::OperatingPoint;
use nalgebra::{DMatrix, DVector};

/// A continuous-time linear model at an operating point.
#[derive(Debug, Clone)]
pub struct LinearModel {
    /// State Jacobian.
    pub a: DMatrix<f64>,
    /// Input Jacobian (columns: beta, gamma; per rad).
    pub b: DMatrix<f64>,
    /// Disturbance Jacobian (wind, per m/s).
    pub e: DVector<f64>,
}

/// A discrete-time linear model `x+ = A x + B u + E v`.
#[derive(Debug, Clone)]
pub struct DiscreteModel {
    /// State matrix.
    pub a: DMatrix<f64>,
    /// Input matrix.
    pub b: DMatrix<f64>,
    /// Disturbance matrix.
    pub e: DVector<f64>,
}

/// Linearises `model` at `op`.
pub fn linearise(model: &dyn PredictionModel, op: &OperatingPoint) -> LinearModel {
    let nx = model.nx();
    let l = model.layout();
    let mut fp = vec![0.0; nx];
    let mut fm = vec![0.0; nx];
    let mut a = DMatrix::zeros(nx, nx);
    for j in 0..nx {
        let h = if j == l.x || j == l.y {
            1e-3
        } else if j == l.rotor_speed || Some(j) == l.generator_speed {
            1e-6
        } else {
            1e-5
        };
        let mut sp = op.state.clone();
        let mut sm = op.state.clone();
        sp[j] += h;
        sm[j] -= h;
        model.derivative(&sp, op.inputs, op.wind, op.power, &mut fp);
        model.derivative(&sm, op.inputs, op.wind, op.power, &mut fm);
        for i in 0..nx {
            a[(i, j)] = (fp[i] - fm[i]) / (2.0 * h);
        }
    }
    let mut b = DMatrix::zeros(nx, 2);
    for j in 0..2 {
        let h = 1e-5;
        let (mut up, mut um) = (op.inputs, op.inputs);
        up[j] += h;
        um[j] -= h;
        model.derivative(&op.state, up, op.wind, op.power, &mut fp);
        model.derivative(&op.state, um, op.wind, op.power, &mut fm);
        for i in 0..nx {
            b[(i, j)] = (fp[i] - fm[i]) / (2.0 * h);
        }
    }
    let h = 1e-4;
    model.derivative(&op.state, op.inputs, op.wind + h, op.power, &mut fp);
    model.derivative(&op.state, op.inputs, op.wind - h, op.power, &mut fm);
    let e = DVector::from_iterator(nx, (0..nx).map(|i| (fp[i] - fm[i]) / (2.0 * h)));
    LinearModel { a, b, e }
}

/// Zero-order-hold discretisation at sample time `ts` \[s].
pub fn discretise(m: &LinearModel, ts: f64) -> DiscreteModel {
    let nx = m.a.nrows();
    let n = nx + 3;
    let mut big = DMatrix::zeros(n, n);
    big.view_mut((0, 0), (nx, nx)).copy_from(&(&m.a * ts));
    big.view_mut((0, nx), (nx, 2)).copy_from(&(&m.b * ts));
    big.view_mut((0, nx + 2), (nx, 1)).copy_from(&(&m.e * ts));
    let ex = big.exp();
    DiscreteModel {
        a: ex.view((0, 0), (nx, nx)).into_owned(),
        b: ex.view((0, nx), (nx, 2)).into_owned(),
        e: ex.view((0, nx + 2), (nx, 1)).column(0).into_owned(),
    }
}

/// Solves the discrete algebraic Riccati equation `P = Q + A'PA - A'PB (R + B'PB)^-1 B'PA` by
/// structure-preserving doubling, and returns `(P, K)` with the stabilising feedback
/// `u = -K x`.
///
/// # Errors
/// Non-convergence or a singular intermediate (the pair is not stabilisable/detectable).
pub fn dare(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> Result<(DMatrix<f64>, DMatrix<f64>), ControlError> {
    let n = a.nrows();
    let rinv = r
        .clone()
        .try_inverse()
        .ok_or_else(|| ControlError::Numerical("DARE: R is singular".into()))?;
    let mut ak = a.clone();
    let mut gk = b * &rinv * b.transpose();
    let mut hk = q.clone();
    let eye = DMatrix::<f64>::identity(n, n);
    for _ in 0..100 {
        let w = (&eye + &gk * &hk)
            .try_inverse()
            .ok_or_else(|| ControlError::Numerical("DARE: singular doubling step".into()))?;
        let a1 = &ak * &w * &ak;
        let g1 = &gk + &ak * &w * &gk * ak.transpose();
        let h1 = &hk + ak.transpose() * &hk * &w * &ak;
        let diff = (&h1 - &hk).amax() / h1.amax().max(1e-300);
        ak = a1;
        gk = g1;
        hk = h1;
        if diff < 1e-13 {
            let p = (&hk + hk.transpose()) * 0.5;
            let s = r + b.transpose() * &p * b;
            let k = s
                .try_inverse()
                .ok_or_else(|| ControlError::Numerical("DARE: R + B'PB is singular".into()))?
                * b.transpose()
                * &p
                * a;
            if !p.iter().all(|v| v.is_finite()) {
                return Err(ControlError::Numerical("DARE: non-finite solution".into()));
            }
            return Ok((p, k));
        }
    }
    Err(ControlError::Numerical(
        "DARE: doubling did not converge in 100 iterations".into(),
    ))
}

/// Spectral radius estimate of `a` (largest |eigenvalue|), from its complex eigenvalues.
pub fn spectral_radius(a: &DMatrix<f64>) -> f64 {
    a.complex_eigenvalues()
        .iter()
        .map(|c| c.norm())
        .fold(0.0, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::prediction::{ReducedModel, TurbineData};
    use crate::trim::trim;
    use plant_model::aero::CpCtTable;
    use plant_model::farm::FarmParams;
    use std::sync::Arc;

    const WR: f64 = 1173.7 / 97.0 * std::f64::consts::TAU / 60.0;

    fn model() -> ReducedModel {
        ReducedModel {
            data: TurbineData::new(FarmParams::default(), Arc::new(CpCtTable::fowfsim())).unwrap(),
        }
    }

    fn close(a: f64, b: f64, rel: f64) -> bool {
        (a - b).abs() <= rel * b.abs().max(1e-9)
    }

    #[test]
    fn reduced_jacobians_match_the_reference_at_y0() {
        let m = model();
        let op = trim(&m, 0.0, WR, 14.0, 5.0e6).unwrap();
        let lin = linearise(&m, &op);
        let deg = std::f64::consts::PI / 180.0;
        // docs/validation.md §2.7 (B's pitch column is per degree there). The mooring reference used a 1 m
        // table and a spline, ours a 0.25 m Hermite: stiffness terms agree to ~1 %.
        assert!(close(lin.a[(2, 0)], -2.4326e-3, 0.02), "{}", lin.a[(2, 0)]);
        assert!(close(lin.a[(2, 2)], -4.4973e-2, 0.01), "{}", lin.a[(2, 2)]);
        assert!(close(lin.a[(2, 4)], 6.0327e-2, 0.01), "{}", lin.a[(2, 4)]);
        assert!(close(lin.a[(3, 1)], -9.1358e-5, 0.03), "{}", lin.a[(3, 1)]);
        assert!(close(lin.a[(3, 3)], -4.3899e-2, 0.01), "{}", lin.a[(3, 3)]);
        assert!(close(lin.a[(4, 2)], -5.1263e-3, 0.01), "{}", lin.a[(4, 2)]);
        assert!(close(lin.a[(4, 4)], 1.6981e-1, 0.01), "{}", lin.a[(4, 4)]);
        assert!(
            close(lin.b[(2, 0)] * deg, -2.34267e-4, 0.01),
            "{}",
            lin.b[(2, 0)] * deg
        );
        assert!(close(lin.b[(3, 1)], 4.57435e-2, 0.01), "{}", lin.b[(3, 1)]);
        assert!(
            close(lin.b[(4, 0)] * deg, 1.53661e-2, 0.01),
            "{}",
            lin.b[(4, 0)] * deg
        );
        assert!(
            close(lin.e[2], 1.07474e-3, 0.01) && close(lin.e[4], 5.12627e-3, 0.01),
            "{:?}",
            lin.e
        );
        let mut eig: Vec<f64> = lin.a.complex_eigenvalues().iter().map(|c| c.re).collect();
        eig.sort_by(f64::total_cmp);
        assert!(close(*eig.last().unwrap(), 0.16845, 0.01), "{eig:?}");
    }

    #[test]
    fn reduced_jacobians_match_the_reference_at_y72() {
        let m = model();
        let op = trim(&m, 72.0, WR, 14.0, 5.0e6).unwrap();
        let lin = linearise(&m, &op);
        let deg = std::f64::consts::PI / 180.0;
        assert!(close(lin.b[(2, 1)], 5.8888e-3, 0.02), "{}", lin.b[(2, 1)]);
        assert!(close(lin.b[(3, 1)], 4.8781e-2, 0.01), "{}", lin.b[(3, 1)]);
        assert!(
            close(lin.b[(4, 0)] * deg, 1.5374e-2, 0.01),
            "{}",
            lin.b[(4, 0)] * deg
        );
        assert!(close(lin.b[(4, 1)], -1.0547e-2, 0.02), "{}", lin.b[(4, 1)]);
        assert!(close(lin.e[3], 1.7259e-4, 0.03), "{}", lin.e[3]);
    }

    #[test]
    fn zoh_of_a_scalar_system_is_exact() {
        let lin = LinearModel {
            a: DMatrix::from_element(1, 1, -0.5),
            b: DMatrix::from_row_slice(1, 2, &[1.0, 0.0]),
            e: DVector::from_element(1, 2.0),
        };
        let d = discretise(&lin, 1.0);
        assert!((d.a[(0, 0)] - (-0.5f64).exp()).abs() < 1e-12);
        assert!((d.b[(0, 0)] - (1.0 - (-0.5f64).exp()) / 0.5).abs() < 1e-12);
        assert!((d.e[0] - 2.0 * (1.0 - (-0.5f64).exp()) / 0.5).abs() < 1e-12);
    }

    #[test]
    fn dare_stabilises_the_unstable_rotor_mode() {
        let m = model();
        let op = trim(&m, 0.0, WR, 14.0, 5.0e6).unwrap();
        let d = discretise(&linearise(&m, &op), 1.0);
        assert!(spectral_radius(&d.a) > 1.1);
        let q = DMatrix::from_diagonal(&DVector::from_vec(vec![1e-4, 1e-4, 1e-2, 1e-2, 100.0]));
        let r = DMatrix::from_diagonal(&DVector::from_vec(vec![1.0, 1e4]));
        let (_p, k) = dare(&d.a, &d.b, &q, &r).unwrap();
        let closed = &d.a - &d.b * &k;
        assert!(
            spectral_radius(&closed) < 1.0,
            "{}",
            spectral_radius(&closed)
        );
    }
}
