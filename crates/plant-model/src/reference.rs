//! Facts of the reference turbine (NREL 5-MW, Jonkman et al. 2009, NREL/TP-500-38060) and of the
//! paper's case study that more than one crate needs: the one place each is typed.
//!
//! Speeds are given in rpm as published (`_RPM`); convert at the point of use with
//! [`RPM`] (`value_rpm * RPM` is rad/s).

/// One rpm in rad/s.
pub const RPM: f64 = std::f64::consts::TAU / 60.0;

/// Rated electrical power \[W].
pub const RATED_POWER: f64 = 5.0e6;

/// Rated (and upper limit of the) generator speed \[rpm].
pub const GENERATOR_SPEED_MAX_RPM: f64 = 1173.7;

/// Lower limit of the generator speed \[rpm] (the rotor's 6.9 rpm cut-in speed times the gearbox
/// ratio).
pub const GENERATOR_SPEED_MIN_RPM: f64 = 669.3;

/// Gearbox ratio [-].
pub const GEARBOX_RATIO: f64 = 97.0;

/// Generator efficiency [-].
pub const GENERATOR_EFFICIENCY: f64 = 0.944;

/// Rated generator torque on the high-speed shaft [N m]: rated power over efficiency times rated
/// generator speed.
pub const RATED_GENERATOR_TORQUE: f64 =
    RATED_POWER / (GENERATOR_EFFICIENCY * GENERATOR_SPEED_MAX_RPM * std::f64::consts::TAU / 60.0);

/// Unstretched mooring-line length of the paper's farm \[m] (the OC4 definition has 835.5 m).
pub const LINE_LENGTH: f64 = 920.0;

/// Mean free-stream wind speed of the paper's case study [m/s].
pub const PAPER_MEAN_WIND: f64 = 14.0;

/// Initial surge offset of every platform from its neutral position in the paper's case \[m]
/// (downwind).
pub const INITIAL_SURGE_OFFSET: f64 = 84.0;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rated_torque_is_the_published_value() {
        // Jonkman et al. (2009) Table 7-1: 43,093.55 N m rated generator torque at 1173.7 rpm
        // and 94.4 % efficiency gives 5 MW electrical (their table uses the mechanical 5.297 MW).
        let electrical =
            RATED_GENERATOR_TORQUE * GENERATOR_SPEED_MAX_RPM * RPM * GENERATOR_EFFICIENCY;
        assert!((electrical - RATED_POWER).abs() < 1e-6);
        assert!(
            (RATED_GENERATOR_TORQUE - 43_093.55).abs() < 1.0,
            "{RATED_GENERATOR_TORQUE}"
        );
    }
}
