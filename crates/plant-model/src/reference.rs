//! Facts of the paper's case study that more than one crate needs, and the rpm conversion: the
//! one place each is typed. The turbine's own facts (the NREL 5-MW on the OC4
//! semi-submersible) are in [`crate::turbine_type`].

/// One rpm in rad/s.
pub const RPM: f64 = std::f64::consts::TAU / 60.0;

/// One rad/s in rpm (for display: `value * RAD_S_IN_RPM` is rpm).
pub const RAD_S_IN_RPM: f64 = 60.0 / std::f64::consts::TAU;

/// Unstretched mooring-line length of the paper's farm \[m] (the OC4 definition has 835.5 m).
pub const LINE_LENGTH: f64 = 920.0;

/// Mean free-stream wind speed of the paper's case study [m/s].
pub const PAPER_MEAN_WIND: f64 = 14.0;

/// Initial surge offset of every platform from its neutral position in the paper's case \[m]
/// (downwind).
pub const INITIAL_SURGE_OFFSET: f64 = 84.0;

/// Turbulence intensity of the paper's Von Karman wind [-].
pub const TURBULENCE_INTENSITY: f64 = 0.036;

/// Length scale of the paper's Von Karman wind \[m].
pub const LENGTH_SCALE: f64 = 170.0;

/// The farm's power demand in the paper's scenario 2 \[W].
pub const DEMAND: f64 = 13.0e6;

/// The constant axial induction of the paper's optimiser episodes [-].
pub const EPISODE_INDUCTION: f64 = 0.3;

/// Length of the paper's optimiser episodes \[s].
pub const EPISODE_DURATION: f64 = 2000.0;

/// Averaging window at the end of an optimiser episode \[s].
pub const EPISODE_AVERAGE: f64 = 200.0;

/// Time step of an optimiser episode \[s].
pub const EPISODE_STEP: f64 = 2.0;
