//! The objectives of the two scenarios, evaluated on an episode's averages.
//!
//! * Scenario 1, power maximisation: maximise `sum_i V_perp,i` (the paper's alternative
//!   formulation; maximising a-mode power would overweight the free-stream turbine, whose a-mode
//!   power is not capped at rated).
//! * Scenario 2, power tracking: minimise `sum_i gamma_i^2` (deg^2) subject to
//!   `sum_i A_i >= (1 + h) P_demand`, `A_i = min(P_rated, m eta_g 0.5 rho A V_perp,i^3 Cp*)`
//!   with `Cp* = 0.482` (docs/farm-controller.md §3.2), `m = 0.97` the share of the available power
//!   the turbine controller's regulator demands at most, and `h = 0.1` headroom so that the
//!   turbines can hold their targets through the turbulence (at TI 0.036 the available power,
//!   which goes with V^3, varies by about 11 %: without headroom the farm falls 5-6 % short of
//!   the demand in the closed loop); the constraint enters as a
//!   quadratic penalty weighted so that a 1 kW shortfall outweighs any yaw. The demand is
//!   dispatched in proportion to the capacities `A_i` ([`Objective::dispatch`]): every turbine
//!   keeps the same relative headroom (an equal split would ask a waked turbine for more than
//!   it has).

use crate::episode::EpisodeResult;

/// Rotor constants for the available power.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PowerModel {
    /// Generator efficiency.
    pub efficiency: f64,
    /// Air density [kg/m^3].
    pub air_density: f64,
    /// Rotor diameter \[m].
    pub diameter: f64,
    /// Peak power coefficient (NREL 5-MW: 0.482).
    pub cp_max: f64,
    /// Rated electrical power \[W].
    pub rated: f64,
    /// Share of the available power the turbine controller demands at most.
    pub regulator_margin: f64,
    /// Capacity headroom over the demand in scenario 2.
    pub headroom: f64,
}

impl Default for PowerModel {
    fn default() -> Self {
        let rotor = plant_model::RotorParams::default();
        let turbine = plant_model::TurbineType::nrel_5mw_oc4();
        Self {
            efficiency: turbine.drivetrain.generator_efficiency,
            air_density: rotor.air_density,
            diameter: rotor.diameter,
            cp_max: turbine.rotor.cp_max,
            rated: turbine.operation.rated_power,
            regulator_margin: turbine.operation.available_power_share,
            headroom: 0.1,
        }
    }
}

impl PowerModel {
    /// Power a turbine controller can deliver at rotor-normal wind `v` \[W]: the regulator's
    /// share of the available power, capped at rated.
    pub fn available(&self, v: f64) -> f64 {
        let a = std::f64::consts::PI * 0.25 * self.diameter * self.diameter;
        (self.regulator_margin
            * self.efficiency
            * 0.5
            * self.air_density
            * a
            * v.max(0.0).powi(3)
            * self.cp_max)
            .min(self.rated)
    }
}

/// An objective to minimise.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Objective {
    /// Scenario 1 as the paper states it: maximise the sum of rotor-normal winds
    /// (cost = -sum V_perp).
    MaxWind,
    /// Scenario 1 as power: maximise the power the turbine controllers can deliver,
    /// `sum_i min(P_rated, m eta_g 0.5 rho A V_perp,i^3 Cp*)` (cost in MW, negated). Unlike the
    /// sum of winds it stops gaining when a turbine is capped at rated, and weighs what a yawed
    /// turbine loses against what its neighbours gain.
    MaxPower {
        /// Rotor constants.
        power: PowerModel,
    },
    /// Scenario 2: meet `demand` \[W] with the least yaw.
    PowerTracking {
        /// Farm power demand \[W].
        demand: f64,
        /// Rotor constants.
        power: PowerModel,
    },
}

impl Objective {
    /// The cost of an episode (lower is better).
    pub fn cost(&self, r: &EpisodeResult) -> f64 {
        match self {
            Objective::MaxWind => -r.wind_normal.iter().sum::<f64>(),
            Objective::MaxPower { power } => {
                -r.wind_normal
                    .iter()
                    .map(|v| power.available(*v))
                    .sum::<f64>()
                    / 1e6
            }
            Objective::PowerTracking { demand, power } => {
                let yaw2: f64 = r.yaw.iter().map(|g| g.to_degrees().powi(2)).sum();
                let supplied: f64 = r.wind_normal.iter().map(|v| power.available(*v)).sum();
                let needed = demand * (1.0 + power.headroom);
                let shortfall_kw = ((needed - supplied) / 1e3).max(0.0);
                yaw2 + 1e6 * shortfall_kw * shortfall_kw
                    + if shortfall_kw > 0.0 { 1e6 } else { 0.0 }
            }
        }
    }

    /// Power targets per turbine \[W] for an episode's operating point. Scenario 1 asks every
    /// turbine for rated power: its controller limits the demand to what its rotor can give,
    /// online, so a model that underrates a waked rotor's wind does not cap its power
    /// (docs/farm-controller.md §3.3). Scenario 2 splits the demand in proportion to the
    /// capacities.
    pub fn dispatch(&self, r: &EpisodeResult) -> Vec<f64> {
        match self {
            Objective::MaxWind => vec![PowerModel::default().rated; r.wind_normal.len()],
            Objective::MaxPower { power } => vec![power.rated; r.wind_normal.len()],
            Objective::PowerTracking { demand, power } => {
                let cap: Vec<f64> = r.wind_normal.iter().map(|v| power.available(*v)).collect();
                let total: f64 = cap.iter().sum();
                if total > 0.0 {
                    cap.iter().map(|c| c * demand / total).collect()
                } else {
                    vec![demand / cap.len().max(1) as f64; cap.len()]
                }
            }
        }
    }

    /// Farm power the turbine controllers can deliver at an episode's operating point \[W]:
    /// `sum_i A_i` with the objective's rotor constants (the defaults for [`Objective::MaxWind`]).
    /// It is what the farm controller weighs a yawed layout against the unyawed one with.
    pub fn deliverable(&self, r: &EpisodeResult) -> f64 {
        let power = match self {
            Objective::MaxWind => PowerModel::default(),
            Objective::PowerTracking { power, .. } | Objective::MaxPower { power } => *power,
        };
        r.wind_normal.iter().map(|v| power.available(*v)).sum()
    }

    /// Scenario 2: the episode's capacity meets the demand with its headroom (scenario 1:
    /// always true).
    pub fn meets_demand(&self, r: &EpisodeResult) -> bool {
        match self {
            Objective::PowerTracking { demand, power } => {
                self.supplied(r) >= demand * (1.0 + power.headroom)
            }
            _ => true,
        }
    }

    /// Farm power the objective can supply for an episode \[W] (scenario 2's constraint).
    pub fn supplied(&self, r: &EpisodeResult) -> f64 {
        match self {
            Objective::MaxWind => PowerModel::default().rated * r.wind_normal.len() as f64,
            Objective::PowerTracking { power, .. } | Objective::MaxPower { power } => {
                r.wind_normal.iter().map(|v| power.available(*v)).sum()
            }
        }
    }
}
