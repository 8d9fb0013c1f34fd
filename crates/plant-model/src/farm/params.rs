//! Parameters, inputs and outputs of the farm model: rotor and drivetrain (NREL 5-MW), platform
//! (OC4 semi-submersible as in FOWFSim-Dyn), the assembled [`FarmParams`] with its validator,
//! the per-turbine [`Controls`] and [`TurbineOutputs`]. See `docs/plant.md` for the sources.

use crate::aero::ActuatorDisc;
use crate::mooring::MooringParams;
use crate::turbine_type::TurbineType;
use crate::wake::WakeParams;
use crate::{Bounds, ModelError};
use serde::{Deserialize, Serialize};

/// How the rotor is driven.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ActuationMode {
    /// Axial induction and yaw (the FOWFSim-Dyn mode used by the paper's optimiser).
    #[default]
    AxialInduction,
    /// Pitch, generator torque and yaw, with the Cp/Ct table and rotor-speed dynamics.
    Rotor,
}

/// Rotor and drivetrain parameters (NREL 5-MW).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RotorParams {
    /// Rotor diameter D \[m].
    pub diameter: f64,
    /// Air density [kg/m^3].
    pub air_density: f64,
    /// Drivetrain inertia about the low-speed shaft [kg m^2] (FOWFSim-Dyn 4.3703e7).
    pub drivetrain_inertia: f64,
    /// Gearbox ratio N [-].
    pub gearbox_ratio: f64,
    /// Generator efficiency eta_g [-].
    pub generator_efficiency: f64,
    /// Below this incident speed the axial induction is set to 0 [m/s].
    pub cut_in_speed: f64,
    /// Actuator-disc model of the axial-induction mode.
    pub actuator_disc: ActuatorDisc,
    /// Initial rotor speed in rotor mode [rad/s] (12.1 rpm).
    pub initial_rotor_speed: f64,
}

impl Default for RotorParams {
    fn default() -> Self {
        Self::of(TurbineType::nrel_5mw_oc4())
    }
}

impl RotorParams {
    /// The rotor and drivetrain of a turbine type.
    pub fn of(t: &TurbineType) -> Self {
        Self {
            diameter: t.rotor.diameter,
            air_density: 1.225,
            drivetrain_inertia: t.drivetrain.inertia,
            gearbox_ratio: t.drivetrain.gear_ratio,
            generator_efficiency: t.drivetrain.generator_efficiency,
            cut_in_speed: t.operation.cut_in_speed,
            actuator_disc: ActuatorDisc::Vortex,
            initial_rotor_speed: t.operation.initial_rotor_speed(),
        }
    }
}

impl RotorParams {
    /// Range of `initial_rotor_speed`.
    pub const INITIAL_ROTOR_SPEED: Bounds =
        Bounds::new("rotor.initial_rotor_speed", 0.0, 10.0, "rad/s");

    /// Swept area [m^2].
    pub fn area(&self) -> f64 {
        std::f64::consts::PI * 0.25 * self.diameter * self.diameter
    }
}

/// Platform parameters (OC4 semi-submersible as in FOWFSim-Dyn).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PlatformParams {
    /// Structural mass \[kg].
    pub mass: f64,
    /// Horizontal added mass \[kg].
    pub added_mass: f64,
    /// Quadratic drag factor C_q = 0.5 rho_w sum Cd A [N s^2/m^2].
    pub drag_factor: f64,
    /// Linear damping [N s/m] (FOWFSim-Dyn's undocumented 1e6 damper).
    pub linear_damping: f64,
    /// Hold every platform at its initial position (fixed-bottom comparison, validation).
    pub fixed: bool,
}

impl PlatformParams {
    /// Range of the linear damper.
    pub const LINEAR_DAMPING: Bounds = Bounds::new("platform.linear_damping", 0.0, 1e10, "N.s/m");
}

impl Default for PlatformParams {
    fn default() -> Self {
        Self::of(TurbineType::nrel_5mw_oc4())
    }
}

impl PlatformParams {
    /// The platform of a turbine type (free to move).
    pub fn of(t: &TurbineType) -> Self {
        Self {
            mass: t.platform.mass,
            added_mass: t.platform.added_mass,
            drag_factor: t.platform.drag_factor,
            linear_damping: t.platform.linear_damping,
            fixed: false,
        }
    }
}

/// All model parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FarmParams {
    /// Actuation mode.
    pub actuation: ActuationMode,
    /// Rotor.
    pub rotor: RotorParams,
    /// Platform.
    pub platform: PlatformParams,
    /// Mooring.
    pub mooring: MooringParams,
    /// Wake.
    pub wake: WakeParams,
    /// Largest internal RK4 step \[s] (0 means the default 0.5 s).
    pub max_step: f64,
}

impl Default for FarmParams {
    fn default() -> Self {
        Self {
            actuation: ActuationMode::default(),
            rotor: RotorParams::default(),
            platform: PlatformParams::default(),
            mooring: MooringParams::default(),
            wake: WakeParams::default(),
            max_step: Self::DEFAULT_MAX_STEP,
        }
    }
}

impl FarmParams {
    /// Range of the internal step.
    pub const MAX_STEP: Bounds = Bounds::new("solver.max_step", 1e-3, 2.0, "s");
    /// The default internal step \[s].
    pub const DEFAULT_MAX_STEP: f64 = 0.5;

    /// The internal step bound \[s].
    pub fn max_step(&self) -> f64 {
        if self.max_step > 0.0 {
            self.max_step
        } else {
            Self::DEFAULT_MAX_STEP
        }
    }

    /// Checks every parameter's physical range.
    ///
    /// # Errors
    /// The first parameter out of range, named with its value and limits.
    pub fn validate(&self) -> Result<(), ModelError> {
        let r = &self.rotor;
        crate::check_range("rotor.diameter", r.diameter, 1.0, 500.0, "m")?;
        crate::check_range("rotor.air_density", r.air_density, 0.5, 2.0, "kg/m3")?;
        crate::check_range(
            "rotor.drivetrain_inertia",
            r.drivetrain_inertia,
            1e3,
            1e10,
            "kg.m2",
        )?;
        crate::check_range("rotor.gearbox_ratio", r.gearbox_ratio, 1.0, 1000.0, "-")?;
        crate::check_range(
            "rotor.generator_efficiency",
            r.generator_efficiency,
            0.1,
            1.0,
            "-",
        )?;
        crate::check_range("rotor.cut_in_speed", r.cut_in_speed, 0.0, 20.0, "m/s")?;
        RotorParams::INITIAL_ROTOR_SPEED.check(r.initial_rotor_speed)?;
        let p = &self.platform;
        crate::check_range("platform.mass", p.mass, 1e3, 1e10, "kg")?;
        crate::check_range("platform.added_mass", p.added_mass, 0.0, 1e10, "kg")?;
        crate::check_range("platform.drag_factor", p.drag_factor, 0.0, 1e9, "N.s2/m2")?;
        PlatformParams::LINEAR_DAMPING.check(p.linear_damping)?;
        self.mooring.validate()?;
        self.wake.validate()?;
        Self::MAX_STEP.check(self.max_step())?;
        Ok(())
    }
}

/// Control inputs of one turbine (SI: rad, N m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Controls {
    /// Axial induction factor (axial-induction mode) [-].
    pub axial_induction: f64,
    /// Collective blade pitch (rotor mode) \[rad].
    pub pitch: f64,
    /// Generator torque on the high-speed shaft (rotor mode) [N m].
    pub generator_torque: f64,
    /// Nacelle yaw from +x, positive toward +y \[rad].
    pub yaw: f64,
}

impl Default for Controls {
    /// a = 0.3; the stall-side rated trim at 14 m/s for rotor mode (beta = -7.358 deg, rated
    /// generator torque); yaw 0.
    fn default() -> Self {
        Self {
            axial_induction: crate::reference::EPISODE_INDUCTION,
            pitch: (-7.358f64).to_radians(),
            generator_torque: TurbineType::nrel_5mw_oc4().rated_generator_torque(),
            yaw: 0.0,
        }
    }
}

impl Controls {
    /// Range of the axial induction.
    pub const AXIAL_INDUCTION: Bounds = Bounds::new("axial_induction", 0.0, 0.5, "-");
    /// Range of the pitch (+-30 deg).
    pub const PITCH: Bounds = Bounds::new(
        "pitch",
        -30.0 * (std::f64::consts::PI / 180.0),
        30.0 * (std::f64::consts::PI / 180.0),
        "rad",
    );
    /// Range of the generator torque.
    pub const GENERATOR_TORQUE: Bounds = Bounds::new("generator_torque", 0.0, 1.0e6, "N.m");
    /// Range of the yaw.
    pub const YAW: Bounds = Bounds::new(
        "yaw",
        -std::f64::consts::FRAC_PI_2,
        std::f64::consts::FRAC_PI_2,
        "rad",
    );

    /// Range limits: (name, value, min, max, unit).
    pub fn limits(&self) -> [(&'static str, f64, f64, f64, &'static str); 4] {
        [
            (Self::AXIAL_INDUCTION, self.axial_induction),
            (Self::PITCH, self.pitch),
            (Self::GENERATOR_TORQUE, self.generator_torque),
            (Self::YAW, self.yaw),
        ]
        .map(|(b, v)| (b.name, v, b.min, b.max, b.unit))
    }
}

/// What one turbine reports after an evaluation.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TurbineOutputs {
    /// Platform position \[m].
    pub position: [f64; 2],
    /// Platform velocity [m/s].
    pub velocity: [f64; 2],
    /// Incident effective wind V_i from eq (4) [m/s].
    pub inflow: [f64; 2],
    /// Relative wind V_rel = V_i - v_i [m/s].
    pub relative_wind: [f64; 2],
    /// Rotor-normal wind V_perp = |V_rel| cos(gamma - theta_rel) [m/s].
    pub wind_normal: f64,
    /// Relative yaw gamma - theta_rel \[rad].
    pub relative_yaw: f64,
    /// Thrust coefficient.
    pub ct: f64,
    /// Power coefficient.
    pub cp: f64,
    /// Thrust force vector \[N].
    pub thrust: [f64; 2],
    /// Reported power \[W]: eq (10) in rotor mode, aerodynamic in axial-induction mode.
    pub power: f64,
    /// Aerodynamic (rotor) power \[W].
    pub aero_power: f64,
    /// Rotor speed [rad/s] (0 in axial-induction mode, which has no rotor dynamics).
    pub rotor_speed: f64,
    /// Generator speed [rad/s] (N w_r).
    pub generator_speed: f64,
    /// Tip-speed ratio (rotor mode).
    pub tip_speed_ratio: f64,
    /// Horizontal mooring force \[N].
    pub mooring_force: [f64; 2],
    /// The Cp/Ct lookup had to clamp (lambda or beta outside the table).
    pub table_clamped: bool,
}
