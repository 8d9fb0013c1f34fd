//! Control-oriented prediction models `dX/dt = f(X, u, v)`.
//!
//! Inputs `u = [beta, gamma]` (collective pitch and nacelle yaw, rad), disturbance `v` = the
//! incident wind speed along x at the rotor (m/s). The generator torque is not an MPC input: the
//! constant-power law `tau_g = P_tar / (eta_g N w_r)` of eq (12) is folded into `f`, because that is
//! what acts in closed loop (docs/controller.md §2.1).
//!
//! [`ReducedModel`] has the states `[x, y, v_x, v_y, w_r]` (surge and sway offsets from the neutral
//! position, their rates, rotor speed) and exactly the physics of the plant's turbine module:
//! thrust `0.5 rho A Ct(lambda, beta) |V_rel|^2 (cos g, sin g)`, quadratic drag, the linear damper,
//! the catenary mooring, and the rigid drivetrain `J dw/dt = 0.5 rho A V_perp^3 Cp / w - N tau_g`.

use plant_model::aero::{CpCtTable, PitchCell};
use plant_model::farm::FarmParams;
use plant_model::mooring::MooringSystem;
use std::sync::Arc;

/// Where the measured plant quantities sit in a model's state.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct StateLayout {
    /// Surge offset.
    pub x: usize,
    /// Sway offset.
    pub y: usize,
    /// Surge rate.
    pub vx: usize,
    /// Sway rate.
    pub vy: usize,
    /// Rotor speed.
    pub rotor_speed: usize,
    /// Generator speed (`None`: `N * rotor_speed`).
    pub generator_speed: Option<usize>,
}

/// A prediction model.
pub trait PredictionModel: Send + Sync {
    /// Number of states.
    fn nx(&self) -> usize;
    /// Where the plant's measured quantities are.
    fn layout(&self) -> StateLayout;
    /// Gearbox ratio N.
    fn gearbox_ratio(&self) -> f64;
    /// `dX/dt` for state `x`, inputs `u = [beta, gamma]` \[rad], wind `v` [m/s] and electrical
    /// power target `power` \[W] (constant-power torque law).
    fn derivative(&self, x: &[f64], u: [f64; 2], v: f64, power: f64, dx: &mut [f64]);
    /// Generator speed of a state [rad/s].
    fn generator_speed(&self, x: &[f64]) -> f64 {
        let l = self.layout();
        match l.generator_speed {
            Some(i) => x[i],
            None => self.gearbox_ratio() * x[l.rotor_speed],
        }
    }
    /// A state at rest at offset `(x, y)` and rotor speed `w_r`, other states at their static
    /// values for inputs `u` and wind `v` (used as the trim's starting point and to fill states
    /// the plant does not measure).
    fn rest_state(
        &self,
        x: f64,
        y: f64,
        rotor_speed: f64,
        u: [f64; 2],
        v: f64,
        power: f64,
    ) -> Vec<f64>;
    /// Indices of the states the trim solves for besides `x` (e.g. heave, tilt, twist), which
    /// must balance with zero rates.
    fn static_unknowns(&self) -> Vec<usize>;
    /// Indices of the rows of `f` that must vanish at equilibrium (accelerations and the rotor).
    fn balance_rows(&self) -> Vec<usize>;
    /// A short name.
    fn name(&self) -> &'static str;
    /// Sets the mean wind direction from the x axis \[rad] the wind `v` blows along.
    fn set_wind_direction(&mut self, direction: f64);
    /// A copy of the model (a controller's state is copied with its model).
    fn clone_box(&self) -> Box<dyn PredictionModel>;
}

impl Clone for Box<dyn PredictionModel> {
    fn clone(&self) -> Self {
        self.clone_box()
    }
}

/// Shared turbine data of the prediction models (from the plant's parameter set).
#[derive(Debug, Clone)]
pub struct TurbineData {
    /// Plant parameters (rotor, platform, mooring).
    pub params: FarmParams,
    /// The Cp/Ct table.
    pub table: Arc<CpCtTable>,
    /// Mooring (tabulated catenary, eq 8).
    pub mooring: MooringSystem,
    /// Direction of the wind from the x axis \[rad]: the models' wind `v` blows along
    /// `(cos, sin)` of it.
    pub wind_direction: f64,
}

impl TurbineData {
    /// Builds the data for the plant's default parameters with mooring line length `line_length`.
    ///
    /// # Errors
    /// Invalid mooring parameters.
    pub fn new(mut params: FarmParams, table: Arc<CpCtTable>) -> Result<Self, crate::ControlError> {
        params.platform.fixed = false;
        let mooring = MooringSystem::new(&params.mooring)
            .map_err(|e| crate::ControlError::Parameter(e.to_string()))?;
        Ok(Self {
            params,
            table,
            mooring,
            wind_direction: 0.0,
        })
    }

    /// Rotor aerodynamics at relative wind `v_rel` (platform frame), rotor speed `w`, pitch and
    /// yaw: `(thrust vector [N], aerodynamic torque [N m])`.
    #[inline]
    pub fn rotor(&self, v_rel: [f64; 2], w: f64, pitch: f64, yaw: f64) -> ([f64; 2], f64) {
        let r = &self.params.rotor;
        let half_rho_a = 0.5 * r.air_density * r.area();
        let speed2 = v_rel[0] * v_rel[0] + v_rel[1] * v_rel[1];
        let v_perp = Self::normal_wind(v_rel, yaw);
        let wr = w.max(1e-3);
        let c = self.table.lookup(wr * 0.5 * r.diameter / v_perp, pitch);
        let thrust = half_rho_a * c.ct * speed2;
        (
            [thrust * yaw.cos(), thrust * yaw.sin()],
            half_rho_a * v_perp.powi(3) * c.cp / wr,
        )
    }

    /// Rotor-normal wind [m/s] (at least 0.1) of the relative wind `v_rel` at yaw `yaw`.
    pub fn normal_wind(v_rel: [f64; 2], yaw: f64) -> f64 {
        let speed2 = v_rel[0] * v_rel[0] + v_rel[1] * v_rel[1];
        let theta = v_rel[1].atan2(v_rel[0]);
        (speed2.sqrt() * (yaw - theta).cos()).max(0.1)
    }

    /// The aerodynamic torque of [`Self::rotor`] [N m] from the rotor-normal wind `v_perp`
    /// ([`Self::normal_wind`]) and the pitch's table cell ([`CpCtTable::pitch_cell`]): the same
    /// value, without the thrust (for loops over the rotor speed at a fixed wind, pitch and yaw).
    pub fn aero_torque(&self, v_perp: f64, w: f64, pitch: PitchCell) -> f64 {
        let r = &self.params.rotor;
        let half_rho_a = 0.5 * r.air_density * r.area();
        let wr = w.max(1e-3);
        let cp = self.table.cp_at(wr * 0.5 * r.diameter / v_perp, pitch);
        half_rho_a * v_perp.powi(3) * cp / wr
    }
}

/// The plant-consistent reduced model, states `[x, y, v_x, v_y, w_r]`.
#[derive(Debug, Clone)]
pub struct ReducedModel {
    /// Turbine data.
    pub data: TurbineData,
}

impl PredictionModel for ReducedModel {
    fn nx(&self) -> usize {
        5
    }

    fn layout(&self) -> StateLayout {
        StateLayout {
            x: 0,
            y: 1,
            vx: 2,
            vy: 3,
            rotor_speed: 4,
            generator_speed: None,
        }
    }

    fn gearbox_ratio(&self) -> f64 {
        self.data.params.rotor.gearbox_ratio
    }

    fn derivative(&self, x: &[f64], u: [f64; 2], v: f64, power: f64, dx: &mut [f64]) {
        let p = &self.data.params;
        let (vx, vy, w) = (x[2], x[3], x[4]);
        let (sin, cos) = self.data.wind_direction.sin_cos();
        let (thrust, torque) = self.data.rotor([v * cos - vx, v * sin - vy], w, u[0], u[1]);
        let moor = self.data.mooring.force(x[0], x[1]);
        let m = p.platform.mass + p.platform.added_mass;
        let damp = p.platform.drag_factor * vx.hypot(vy) + p.platform.linear_damping;
        let n = p.rotor.gearbox_ratio;
        let tau_g = power / (p.rotor.generator_efficiency * n * w.max(1e-3));
        dx[0] = vx;
        dx[1] = vy;
        dx[2] = (thrust[0] + moor[0] - damp * vx) / m;
        dx[3] = (thrust[1] + moor[1] - damp * vy) / m;
        dx[4] = (torque - n * tau_g) / p.rotor.drivetrain_inertia;
    }

    fn rest_state(
        &self,
        x: f64,
        y: f64,
        rotor_speed: f64,
        _u: [f64; 2],
        _v: f64,
        _power: f64,
    ) -> Vec<f64> {
        vec![x, y, 0.0, 0.0, rotor_speed]
    }

    fn static_unknowns(&self) -> Vec<usize> {
        vec![0]
    }

    fn balance_rows(&self) -> Vec<usize> {
        vec![2, 3, 4]
    }

    fn clone_box(&self) -> Box<dyn PredictionModel> {
        Box::new(self.clone())
    }

    fn name(&self) -> &'static str {
        "reduced"
    }

    fn set_wind_direction(&mut self, direction: f64) {
        self.data.wind_direction = direction;
    }
}
