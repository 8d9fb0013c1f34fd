//! Reference facts of the paper's case study (the NREL 5 MW turbines of the 1x3 farm), for the
//! tools that build scenarios around the plant: one place for the numbers they share.

/// Rated electrical power of a turbine [W].
pub const RATED_POWER: f64 = 5.0e6;
/// Mooring line length [m].
pub const LINE_LENGTH: f64 = 920.0;
/// Initial surge offset of every platform from its neutral position [m].
pub const INITIAL_SURGE_OFFSET: f64 = 84.0;
/// Mean free-stream wind speed of the paper's case study [m/s].
pub const PAPER_MEAN_WIND: f64 = 14.0;
