//! Equilibria of a prediction model, eq (14): `f(X0, u0, v0) = 0` with all rates zero, the sway
//! fixed at the target `y*`, the rotor at its reference speed, and the constant-power torque law.
//!
//! Unknowns: the model's static states (surge and, for the 15-state model, heave, tilts, twist)
//! plus `beta` and `gamma`; equations: the model's balance rows. Solved by damped Newton with a
//! central-difference Jacobian, starting on the stall branch at `beta = -8 deg`; the result must
//! satisfy `-30 deg < beta <= 0`.

use crate::ControlError;
use crate::prediction::PredictionModel;
use nalgebra::{DMatrix, DVector};

/// An operating point.
#[derive(Debug, Clone, PartialEq)]
pub struct OperatingPoint {
    /// State X0.
    pub state: Vec<f64>,
    /// Inputs `[beta0, gamma0]` \[rad].
    pub inputs: [f64; 2],
    /// Wind v0 [m/s].
    pub wind: f64,
    /// Electrical power \[W].
    pub power: f64,
}

/// Solves eq (14) for sway `y` \[m], rotor speed `rotor_speed` [rad/s], wind `wind` [m/s] and
/// power `power` \[W].
///
/// # Errors
/// No convergence, or the equilibrium leaves the stall branch.
pub fn trim(
    model: &dyn PredictionModel,
    y: f64,
    rotor_speed: f64,
    wind: f64,
    power: f64,
) -> Result<OperatingPoint, ControlError> {
    let statics = model.static_unknowns();
    let rows = model.balance_rows();
    let nu = statics.len() + 2;
    if rows.len() != nu {
        return Err(ControlError::Numerical(format!(
            "trim: {} equations for {nu} unknowns",
            rows.len()
        )));
    }
    let l = model.layout();
    let mut u = [(-8f64).to_radians(), 0.0];
    let mut state = model.rest_state(85.0, y, rotor_speed, u, wind, power);
    let nx = model.nx();
    let mut dx = vec![0.0; nx];
    let residual = |state: &[f64], u: [f64; 2], dx: &mut [f64]| -> DVector<f64> {
        model.derivative(state, u, wind, power, dx);
        DVector::from_iterator(rows.len(), rows.iter().map(|r| dx[*r]))
    };
    // Scale: accelerations ~1e-2, rotor ~1e-2; unknowns metres and radians.
    let mut r = residual(&state, u, &mut dx);
    for _ in 0..100 {
        if r.amax() < 1e-11 {
            break;
        }
        let mut jac = DMatrix::zeros(nu, nu);
        for k in 0..nu {
            let h = if k < statics.len() { 1e-4 } else { 1e-6 };
            let mut sp = state.clone();
            let mut sm = state.clone();
            let (mut up, mut um) = (u, u);
            if k < statics.len() {
                sp[statics[k]] += h;
                sm[statics[k]] -= h;
            } else {
                up[k - statics.len()] += h;
                um[k - statics.len()] -= h;
            }
            let col = (residual(&sp, up, &mut dx) - residual(&sm, um, &mut dx)) / (2.0 * h);
            jac.set_column(k, &col);
        }
        let Some(step) = jac.clone().lu().solve(&(-&r)) else {
            return Err(ControlError::Trim(format!(
                "trim at y = {y} m: singular Jacobian"
            )));
        };
        // Damped step: keep pitch moves within 2 deg, yaw within 5 deg, positions within 10 m.
        let mut scale: f64 = 1.0;
        for k in 0..nu {
            let lim = if k < statics.len() {
                10.0
            } else if k == statics.len() {
                2f64.to_radians()
            } else {
                5f64.to_radians()
            };
            if step[k].abs() > lim {
                scale = scale.min(lim / step[k].abs());
            }
        }
        let norm0 = r.norm();
        let mut accepted = false;
        for _ in 0..20 {
            let mut s2 = state.clone();
            let mut u2 = u;
            for k in 0..nu {
                if k < statics.len() {
                    s2[statics[k]] += scale * step[k];
                } else {
                    u2[k - statics.len()] += scale * step[k];
                }
            }
            u2[0] = u2[0].clamp((-29.9f64).to_radians(), 5f64.to_radians());
            let r2 = residual(&s2, u2, &mut dx);
            if r2.norm() < norm0 || r2.amax() < 1e-11 {
                state = s2;
                u = u2;
                r = r2;
                accepted = true;
                break;
            }
            scale *= 0.5;
        }
        if !accepted {
            break;
        }
    }
    if r.amax() > 1e-8 {
        return Err(ControlError::Trim(format!(
            "no equilibrium at y = {y} m, wind {wind:.2} m/s, power {:.3} MW (residual {:.2e})",
            power / 1e6,
            r.amax()
        )));
    }
    if !(u[0] > (-30f64).to_radians() && u[0] <= 1e-9) {
        return Err(ControlError::Trim(format!(
            "equilibrium at y = {y} m needs pitch {:.3} deg, outside the stall branch (-30, 0] deg",
            u[0].to_degrees()
        )));
    }
    let _ = l;
    Ok(OperatingPoint {
        state,
        inputs: u,
        wind,
        power,
    })
}

/// Largest electrical power \[W] the stall branch can deliver at wind `wind` and rotor speed
/// `rotor_speed` (yaw 0): the plant model's [`plant_model::trim::available_power`].
pub fn available_power(
    model_data: &crate::prediction::TurbineData,
    wind: f64,
    rotor_speed: f64,
) -> f64 {
    plant_model::trim::available_power(
        &model_data.params.rotor,
        &model_data.table,
        wind,
        rotor_speed,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::prediction::{ReducedModel, TurbineData};
    use plant_model::aero::CpCtTable;
    use plant_model::farm::FarmParams;
    use std::sync::Arc;

    const WR: f64 = 1173.7 / 97.0 * std::f64::consts::TAU / 60.0;

    #[test]
    fn reduced_trim_matches_the_reference_table() {
        let m = ReducedModel {
            data: TurbineData::new(FarmParams::default(), Arc::new(CpCtTable::fowfsim())).unwrap(),
        };
        for (y, x0, b0, g0) in [
            (0.0, 87.49, -7.358, 0.0),
            (45.0, 86.64, -7.337, 5.418),
            (70.0, 85.52, -7.295, 9.748),
            (72.0, 85.41, -7.290, 10.184),
            (-82.0, 84.89, -7.256, -12.655),
            (-89.0, 84.54, -7.220, -14.744),
        ] {
            let op = trim(&m, y, WR, 14.0, 5.0e6).unwrap();
            assert!((op.state[0] - x0).abs() < 0.02, "y {y}: x0 {}", op.state[0]);
            assert!(
                (op.inputs[0].to_degrees() - b0).abs() < 0.01,
                "y {y}: beta {}",
                op.inputs[0].to_degrees()
            );
            assert!(
                (op.inputs[1].to_degrees() - g0).abs() < 0.01,
                "y {y}: gamma {}",
                op.inputs[1].to_degrees()
            );
        }
    }

    #[test]
    fn impossible_power_is_reported() {
        let m = ReducedModel {
            data: TurbineData::new(FarmParams::default(), Arc::new(CpCtTable::fowfsim())).unwrap(),
        };
        let e = trim(&m, 0.0, WR, 6.0, 5.0e6).unwrap_err();
        assert!(e.to_string().contains("y = 0 m"), "{e}");
        let p = available_power(&m.data, 14.0, WR);
        assert!(p > 5.0e6 && p < 12e6, "{p}");
    }
}
