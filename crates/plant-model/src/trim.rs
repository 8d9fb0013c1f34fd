//! Steady operating points of one free-stream turbine in the plant.
//!
//! * [`rotor_trim`]: the 3-input-mode operating point at wind speed `U`, rotor speed `w_r` and
//!   electrical power `P`: the pitch `beta` on the stall (`beta <= 0`) or feather branch solving
//!   `0.5 rho A U^3 Cp(lambda, beta) = P / eta_g` at `lambda = w_r R / U`, with its Ct, thrust
//!   and the platform's surge equilibrium under that thrust.
//! * [`amode_equilibrium`]: the platform equilibrium of the axial-induction mode for a yaw.

use crate::ModelError;
use crate::aero::CpCtTable;
use crate::farm::FarmParams;
use crate::mooring::MooringSystem;

/// Which side of the power-coefficient ridge to trim on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PitchBranch {
    /// `-30 deg < beta <= 0` (pitch to stall, the paper's choice).
    Stall,
    /// `beta > 0` (pitch to feather, the usual NREL 5-MW controller).
    Feather,
}

/// A trimmed operating point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RotorTrim {
    /// Pitch \[rad].
    pub pitch: f64,
    /// Tip-speed ratio.
    pub tip_speed_ratio: f64,
    /// Power coefficient.
    pub cp: f64,
    /// Thrust coefficient.
    pub ct: f64,
    /// Thrust \[N].
    pub thrust: f64,
    /// Generator torque (HSS) [N m].
    pub generator_torque: f64,
    /// Surge offset of the platform from neutral under this thrust \[m].
    pub surge_offset: f64,
}

/// Trims the rotor at wind speed `wind` [m/s], rotor speed `rotor_speed` [rad/s] and electrical
/// power `power` \[W], yaw 0.
///
/// # Errors
/// No pitch on the requested branch delivers the power.
pub fn rotor_trim(
    params: &FarmParams,
    table: &CpCtTable,
    wind: f64,
    rotor_speed: f64,
    power: f64,
    branch: PitchBranch,
) -> Result<RotorTrim, ModelError> {
    let moor = MooringSystem::new(&params.mooring)?;
    rotor_trim_moored(params, table, &moor, wind, rotor_speed, power, branch)
}

/// As [`rotor_trim`], with the mooring system given (built once for many trims: building one
/// tabulates the catenary).
///
/// # Errors
/// As [`rotor_trim`].
pub fn rotor_trim_moored(
    params: &FarmParams,
    table: &CpCtTable,
    moor: &MooringSystem,
    wind: f64,
    rotor_speed: f64,
    power: f64,
    branch: PitchBranch,
) -> Result<RotorTrim, ModelError> {
    let r = &params.rotor;
    let half_rho_a = 0.5 * r.air_density * r.area();
    let tsr = rotor_speed * 0.5 * r.diameter / wind;
    let cp_needed = power / r.generator_efficiency / (half_rho_a * wind.powi(3));
    let residual = |beta: f64| table.lookup(tsr, beta).cp - cp_needed;
    let (mut lo, mut hi) = match branch {
        PitchBranch::Stall => ((-29.99f64).to_radians(), 0.0),
        PitchBranch::Feather => (0.0, 29.99f64.to_radians()),
    };
    // Cp rises toward beta = 0 on the stall side and falls on the feather side.
    let (flo, fhi) = (residual(lo), residual(hi));
    if flo.signum() == fhi.signum() {
        return Err(ModelError::Parameter(format!(
            "rotor trim: no {branch:?}-side pitch gives {power} W at {wind} m/s (Cp needed {cp_needed:.4} at lambda {tsr:.3})"
        )));
    }
    let increasing = fhi > flo;
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        let f = residual(mid);
        if (f < 0.0) == increasing {
            lo = mid
        } else {
            hi = mid
        }
        if hi - lo < 1e-12 {
            break;
        }
    }
    let pitch = 0.5 * (lo + hi);
    let c = table.lookup(tsr, pitch);
    let thrust = half_rho_a * c.ct * wind * wind;
    let eq = moor.equilibrium([thrust, 0.0]);
    Ok(RotorTrim {
        pitch,
        tip_speed_ratio: tsr,
        cp: c.cp,
        ct: c.ct,
        thrust,
        generator_torque: power / (r.generator_efficiency * rotor_speed * r.gearbox_ratio),
        surge_offset: eq[0],
    })
}

/// Axial-induction-mode equilibrium in a free stream `wind` [m/s] with induction `a` and yaw
/// `yaw` \[rad]: `(Ct, Cp, [dx, dy])`, the offset from neutral where thrust and mooring balance.
///
/// # Errors
/// Invalid mooring parameters.
pub fn amode_equilibrium(
    params: &FarmParams,
    wind: f64,
    a: f64,
    yaw: f64,
) -> Result<(f64, f64, [f64; 2]), ModelError> {
    let (ct, cp) = params.rotor.actuator_disc.coefficients(a, yaw);
    let t = 0.5 * params.rotor.air_density * params.rotor.area() * ct * wind * wind;
    let moor = MooringSystem::new(&params.mooring)?;
    Ok((ct, cp, moor.equilibrium([t * yaw.cos(), t * yaw.sin()])))
}

/// Largest electrical power \[W] the stall branch (-30 deg < beta <= 0) can deliver at rotor-normal
/// wind `wind` [m/s] and rotor speed `rotor_speed` [rad/s]: the best Cp over the pitch range
/// (exact for the bilinear table, [`CpCtTable::max_cp`]; never below 0).
pub fn available_power(
    rotor: &crate::farm::RotorParams,
    table: &CpCtTable,
    wind: f64,
    rotor_speed: f64,
) -> f64 {
    let tsr = rotor_speed * 0.5 * rotor.diameter / wind.max(0.1);
    let limits = &crate::TurbineType::nrel_5mw_oc4().limits;
    let best = table
        .max_cp(tsr, limits.pitch_min, limits.pitch_max)
        .max(0.0);
    rotor.generator_efficiency * 0.5 * rotor.air_density * rotor.area() * wind.powi(3) * best
}

#[cfg(test)]
mod tests {
    use super::*;

    const WR: f64 = 1173.7 / 97.0 * std::f64::consts::TAU / 60.0;

    #[test]
    fn e1_stall_branch_rated_point() {
        let p = FarmParams::default();
        let t = rotor_trim(
            &p,
            &CpCtTable::fowfsim(),
            14.0,
            WR,
            5.0e6,
            PitchBranch::Stall,
        )
        .unwrap();
        assert!(
            (t.pitch.to_degrees() + 7.358).abs() < 0.01,
            "{}",
            t.pitch.to_degrees()
        );
        assert!((t.ct - 0.6961).abs() < 1e-4, "{}", t.ct);
        assert!((t.thrust - 1_042.0e3).abs() < 0.1e3, "{}", t.thrust);
        assert!((t.surge_offset - 87.49).abs() < 0.02, "{}", t.surge_offset);
    }

    #[test]
    fn e2_feather_branch_rated_point() {
        let p = FarmParams::default();
        let t = rotor_trim(
            &p,
            &CpCtTable::fowfsim(),
            14.0,
            WR,
            5.0e6,
            PitchBranch::Feather,
        )
        .unwrap();
        assert!(
            (t.pitch.to_degrees() - 8.875).abs() < 0.01,
            "{}",
            t.pitch.to_degrees()
        );
        assert!((t.ct - 0.3032).abs() < 1e-4);
        assert!((t.thrust - 453.8e3).abs() < 0.1e3, "{}", t.thrust);
        assert!((t.surge_offset - 69.77).abs() < 0.02, "{}", t.surge_offset);
    }

    #[test]
    fn amode_reference_map() {
        let p = FarmParams::default();
        for (deg, x, y) in [
            (0.0, 90.92, 0.0),
            (10.0, 87.99, 75.83),
            (20.0, 85.12, 105.18),
            (30.0, 83.08, 118.41),
        ] {
            let (_, _, eq) = amode_equilibrium(&p, 14.0, 0.3, f64::to_radians(deg)).unwrap();
            assert!(
                (eq[0] - x).abs() < 0.05 && (eq[1] - y).abs() < 0.05,
                "yaw {deg}: {eq:?}"
            );
        }
    }

    #[test]
    fn impossible_power_is_an_error() {
        let p = FarmParams::default();
        assert!(
            rotor_trim(
                &p,
                &CpCtTable::fowfsim(),
                5.0,
                WR,
                5.0e6,
                PitchBranch::Stall
            )
            .is_err()
        );
    }
}
