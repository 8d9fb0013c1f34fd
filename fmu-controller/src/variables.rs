//! The controller FMU's variable table (one instance per turbine).

use fmi2::table::Unit;
use fmi2::table::{standard_log_categories, standard_units};
use fmi2::{Causality as C, DefaultExperiment, VarSpec, VarTable, Variability as V};
use turbine_control::ControllerParams;

/// `modelIdentifier` (binary `controller.so`).
pub const MODEL_IDENTIFIER: &str = "controller";

/// Value references.
pub mod vr {
    #![allow(missing_docs)]
    // Measurements (inputs).
    pub const X: u32 = 1;
    pub const Y: u32 = 2;
    pub const VX: u32 = 3;
    pub const VY: u32 = 4;
    pub const ROTOR_SPEED: u32 = 5;
    pub const GENERATOR_SPEED: u32 = 6;
    pub const WIND_SPEED: u32 = 7;
    // Targets (inputs).
    pub const TARGET_X: u32 = 10;
    pub const TARGET_Y: u32 = 11;
    pub const POWER_TARGET: u32 = 12;
    // Commands (outputs).
    pub const PITCH: u32 = 20;
    pub const TORQUE: u32 = 21;
    pub const YAW: u32 = 22;
    // Diagnostics (outputs).
    pub const SOLVER_STATUS: u32 = 30;
    pub const ITERATIONS: u32 = 31;
    pub const SOLVE_TIME: u32 = 32;
    pub const FALLBACKS: u32 = 33;
    pub const SCHEDULE_INDEX: u32 = 34;
    pub const TARGET_Y_USED: u32 = 35;
    pub const POWER_TARGET_USED: u32 = 36;
    pub const SLACK: u32 = 37;
    // Parameters.
    pub const MODEL: u32 = 100;
    pub const SAMPLE_TIME: u32 = 101;
    pub const NP: u32 = 102;
    pub const NM: u32 = 103;
    pub const W_Y: u32 = 104;
    pub const W_SPEED: u32 = 105;
    pub const W_PITCH_RATE: u32 = 106;
    pub const W_YAW_RATE: u32 = 107;
    pub const W_PITCH: u32 = 108;
    pub const W_YAW: u32 = 109;
    pub const PITCH_MIN: u32 = 110;
    pub const PITCH_MAX: u32 = 111;
    pub const PITCH_RATE_MAX: u32 = 112;
    pub const YAW_MAX: u32 = 113;
    pub const YAW_RATE_MAX: u32 = 114;
    pub const YAW_EXCURSION_MAX: u32 = 115;
    pub const TORQUE_MAX: u32 = 116;
    pub const TORQUE_RATE_MAX: u32 = 117;
    pub const SPEED_MIN: u32 = 118;
    pub const SPEED_MAX: u32 = 119;
    pub const SPEED_REF: u32 = 120;
    pub const SURGE_MIN: u32 = 121;
    pub const SURGE_MAX: u32 = 122;
    pub const START_DELAY: u32 = 123;
    pub const NEUTRAL_X: u32 = 124;
    pub const NEUTRAL_Y: u32 = 125;
    pub const INITIAL_PITCH: u32 = 126;
    pub const INITIAL_TORQUE: u32 = 127;
    pub const INITIAL_YAW: u32 = 128;
    pub const LINE_LENGTH: u32 = 129;
    pub const LINEAR_DAMPING: u32 = 130;
    pub const SCHEDULE_POINTS: u32 = 131;
    pub const MAX_INVALID: u32 = 132;
}

/// The measured inputs (they may carry NaN: the controller holds its plan and counts).
pub const MEASUREMENTS: [u32; 7] = [
    vr::X,
    vr::Y,
    vr::VX,
    vr::VY,
    vr::ROTOR_SPEED,
    vr::GENERATOR_SPEED,
    vr::WIND_SPEED,
];

/// The table. Start values are the library defaults and the stall-side trim at 14 m/s.
pub fn variables() -> VarTable {
    let p = ControllerParams::default();
    let ang = Some(("rad", Some("deg")));
    let rate = Some(("rad/s", Some("deg/s")));
    let speed = Some(("rad/s", Some("rpm")));
    let meas = |name: &str, vr: u32, start: f64, unit: Unit, desc: &str| {
        VarSpec::real_input(name, vr, start, unit, desc)
    };
    // Every output depends directly on every input (measurements and targets).
    let inputs: Vec<u32> = MEASUREMENTS
        .iter()
        .copied()
        .chain([vr::TARGET_X, vr::TARGET_Y, vr::POWER_TARGET])
        .collect();
    let out = |name: &str, vr: u32, unit: Unit, desc: &str| {
        VarSpec::real(name, vr, C::Output, V::Discrete)
            .describe(desc)
            .depends_on(inputs.clone())
            .with_unit(unit)
    };
    let iout = |name: &str, vr: u32, desc: &str| {
        VarSpec::integer(name, vr, C::Output, V::Discrete)
            .describe(desc)
            .depends_on(inputs.clone())
    };
    let rated_speed = 1173.7 * std::f64::consts::TAU / 60.0;
    let init = plant_model::Controls::default();
    let variables = vec![
        meas("x", vr::X, 84.0, Some(("m", None)), "Measured platform x"),
        meas("y", vr::Y, 0.0, Some(("m", None)), "Measured platform y"),
        meas(
            "vx",
            vr::VX,
            0.0,
            Some(("m/s", None)),
            "Measured platform velocity x",
        ),
        meas(
            "vy",
            vr::VY,
            0.0,
            Some(("m/s", None)),
            "Measured platform velocity y",
        ),
        meas(
            "rotor_speed",
            vr::ROTOR_SPEED,
            rated_speed / 97.0,
            speed,
            "Measured rotor speed",
        ),
        meas(
            "generator_speed",
            vr::GENERATOR_SPEED,
            rated_speed,
            speed,
            "Measured generator speed",
        ),
        meas(
            "wind_speed",
            vr::WIND_SPEED,
            14.0,
            Some(("m/s", None)),
            "Incident wind speed at the rotor (plant turbine[i].wind_speed)",
        ),
        meas(
            "target_x",
            vr::TARGET_X,
            84.0,
            Some(("m", None)),
            "Target x (constrained, not tracked)",
        ),
        meas("target_y", vr::TARGET_Y, 0.0, Some(("m", None)), "Target y"),
        meas(
            "power_target",
            vr::POWER_TARGET,
            5.0e6,
            Some(("W", Some("MW"))),
            "Electrical power target",
        ),
        out("pitch", vr::PITCH, ang, "Collective pitch command"),
        out(
            "generator_torque",
            vr::TORQUE,
            Some(("N.m", Some("kN.m"))),
            "Generator torque command (HSS, eq 12)",
        ),
        out("yaw", vr::YAW, ang, "Nacelle yaw command"),
        iout(
            "solver_status",
            vr::SOLVER_STATUS,
            "0 solved, 1 almost solved, 2 fallback, 3 holding, 4 invalid measurement",
        ),
        iout(
            "solve_iterations",
            vr::ITERATIONS,
            "Interior-point iterations of the last QP",
        ),
        // Wall time is not reproducible, so it is a local (readable) variable, not an output:
        // outputs must be deterministic for masters that compare runs.
        VarSpec::real("solve_time", vr::SOLVE_TIME, C::Local, V::Discrete)
            .unit("s", None)
            .describe("Wall time of estimator + QP at the last sample (local: not reproducible)"),
        iout("fallback_count", vr::FALLBACKS, "QPs not solved so far"),
        iout(
            "schedule_index",
            vr::SCHEDULE_INDEX,
            "Active linearisation point (0 = start position)",
        ),
        out(
            "target_y_used",
            vr::TARGET_Y_USED,
            Some(("m", None)),
            "Target y after clipping to the reachable range",
        ),
        out(
            "power_target_used",
            vr::POWER_TARGET_USED,
            Some(("W", Some("MW"))),
            "Power target after limiting to the available power",
        ),
        out(
            "slack",
            vr::SLACK,
            None,
            "Soft-constraint slack of the last QP",
        ),
        VarSpec::integer_parameter(
            "model",
            vr::MODEL,
            0,
            0,
            1,
            "Prediction model: 0 reduced 5-state (plant-consistent), 1 15-state floating turbine",
        ),
        VarSpec::real_parameter(
            "sample_time",
            vr::SAMPLE_TIME,
            p.sample_time,
            Some(("s", None)),
            0.05,
            10.0,
            "Controller sample time T_s",
        ),
        VarSpec::integer_parameter(
            "prediction_horizon",
            vr::NP,
            p.prediction_horizon as i32,
            2,
            2000,
            "Prediction horizon N_p [samples]",
        ),
        VarSpec::integer_parameter(
            "control_horizon",
            vr::NM,
            p.control_horizon as i32,
            1,
            2000,
            "Control horizon N_m [blocks, move blocking]",
        ),
        VarSpec::real_parameter(
            "weight_y",
            vr::W_Y,
            p.weight_y,
            None,
            0.0,
            1e8,
            "Q: sway weight [1/m]",
        ),
        VarSpec::real_parameter(
            "weight_generator_speed",
            vr::W_SPEED,
            p.weight_generator_speed,
            None,
            0.0,
            1e8,
            "Q: generator-speed weight [1/(rad/s)]",
        ),
        VarSpec::real_parameter(
            "weight_pitch_rate",
            vr::W_PITCH_RATE,
            p.weight_pitch_rate,
            None,
            0.0,
            1e8,
            "R: pitch-rate weight [1/(rad/s)]",
        ),
        VarSpec::real_parameter(
            "weight_yaw_rate",
            vr::W_YAW_RATE,
            p.weight_yaw_rate,
            None,
            0.0,
            1e8,
            "R: yaw-rate weight [1/(rad/s)]",
        ),
        VarSpec::real_parameter(
            "weight_pitch",
            vr::W_PITCH,
            p.weight_pitch,
            None,
            0.0,
            1e8,
            "S: pitch deviation weight [1/rad]",
        ),
        VarSpec::real_parameter(
            "weight_yaw",
            vr::W_YAW,
            p.weight_yaw,
            None,
            0.0,
            1e8,
            "S: yaw deviation weight [1/rad]",
        ),
        VarSpec::real_parameter(
            "pitch_min",
            vr::PITCH_MIN,
            p.pitch_min,
            ang,
            -std::f64::consts::FRAC_PI_2,
            0.0,
            "Pitch lower limit (Table 1: -30 deg)",
        ),
        VarSpec::real_parameter(
            "pitch_max",
            vr::PITCH_MAX,
            p.pitch_max,
            ang,
            -std::f64::consts::FRAC_PI_2,
            1.0,
            "Pitch upper limit (Table 1: 0 deg, stall side only)",
        ),
        VarSpec::real_parameter(
            "pitch_rate_max",
            vr::PITCH_RATE_MAX,
            p.pitch_rate_max,
            rate,
            0.0,
            1.0,
            "Pitch rate limit (8 deg/s)",
        ),
        VarSpec::real_parameter(
            "yaw_max",
            vr::YAW_MAX,
            p.yaw_max,
            ang,
            0.0,
            std::f64::consts::FRAC_PI_2,
            "Yaw limit (60 deg)",
        ),
        VarSpec::real_parameter(
            "yaw_rate_max",
            vr::YAW_RATE_MAX,
            p.yaw_rate_max,
            rate,
            0.0,
            0.2,
            "Yaw rate limit (0.3 deg/s)",
        ),
        VarSpec::real_parameter(
            "yaw_excursion_max",
            vr::YAW_EXCURSION_MAX,
            p.yaw_excursion_max,
            ang,
            0.0,
            std::f64::consts::FRAC_PI_2,
            "Largest planned yaw beyond the target trim yaw",
        ),
        VarSpec::real_parameter(
            "torque_max",
            vr::TORQUE_MAX,
            p.torque_max,
            Some(("N.m", Some("kN.m"))),
            0.0,
            1e6,
            "Generator torque limit (47.402 kN m)",
        ),
        VarSpec::real_parameter(
            "torque_rate_max",
            vr::TORQUE_RATE_MAX,
            p.torque_rate_max,
            Some(("N.m/s", Some("kN.m/s"))),
            0.0,
            1e7,
            "Generator torque rate limit (15 kN m/s)",
        ),
        VarSpec::real_parameter(
            "generator_speed_min",
            vr::SPEED_MIN,
            p.generator_speed_min,
            speed,
            0.0,
            1000.0,
            "Generator speed lower limit (669.3 rpm)",
        ),
        VarSpec::real_parameter(
            "generator_speed_max",
            vr::SPEED_MAX,
            p.generator_speed_max,
            speed,
            0.0,
            1000.0,
            "Generator speed upper limit (1173.7 rpm)",
        ),
        VarSpec::real_parameter(
            "generator_speed_ref",
            vr::SPEED_REF,
            p.generator_speed_ref,
            speed,
            0.0,
            1000.0,
            "Generator speed reference (1130 rpm)",
        ),
        VarSpec::real_parameter(
            "surge_min",
            vr::SURGE_MIN,
            p.surge_min,
            Some(("m", None)),
            -500.0,
            500.0,
            "Surge offset lower limit from neutral",
        ),
        VarSpec::real_parameter(
            "surge_max",
            vr::SURGE_MAX,
            p.surge_max,
            Some(("m", None)),
            -500.0,
            500.0,
            "Surge offset upper limit from neutral",
        ),
        VarSpec::real_parameter(
            "start_delay",
            vr::START_DELAY,
            0.0,
            Some(("s", None)),
            0.0,
            1e6,
            "Hold the start position until this time (paper: 500 s for turbine 3)",
        ),
        VarSpec::real_parameter(
            "neutral_x",
            vr::NEUTRAL_X,
            0.0,
            Some(("m", None)),
            -1e6,
            1e6,
            "Neutral position x of this turbine (anchor-pattern centre)",
        ),
        VarSpec::real_parameter(
            "neutral_y",
            vr::NEUTRAL_Y,
            0.0,
            Some(("m", None)),
            -1e6,
            1e6,
            "Neutral position y",
        ),
        VarSpec::real_parameter(
            "initial_pitch",
            vr::INITIAL_PITCH,
            init.pitch,
            ang,
            -std::f64::consts::FRAC_PI_2,
            1.0,
            "Pitch output before the first sample",
        ),
        VarSpec::real_parameter(
            "initial_generator_torque",
            vr::INITIAL_TORQUE,
            init.generator_torque,
            Some(("N.m", Some("kN.m"))),
            0.0,
            1e6,
            "Torque output before the first sample",
        ),
        VarSpec::real_parameter(
            "initial_yaw",
            vr::INITIAL_YAW,
            0.0,
            ang,
            -std::f64::consts::FRAC_PI_2,
            std::f64::consts::FRAC_PI_2,
            "Yaw output before the first sample",
        ),
        VarSpec::real_parameter(
            "mooring_line_length",
            vr::LINE_LENGTH,
            920.0,
            Some(("m", None)),
            187.0,
            3000.0,
            "Mooring line length of the prediction model",
        ),
        VarSpec::real_parameter(
            "platform_linear_damping",
            vr::LINEAR_DAMPING,
            1.0e6,
            Some(("N.s/m", None)),
            0.0,
            1e10,
            "Linear damper of the prediction model",
        ),
        VarSpec::integer_parameter(
            "schedule_points",
            vr::SCHEDULE_POINTS,
            p.schedule_points as i32,
            2,
            20,
            "Linearisation points from the start to the target position",
        ),
        VarSpec::integer_parameter(
            "max_invalid_samples",
            vr::MAX_INVALID,
            p.max_invalid_samples as i32,
            0,
            1000,
            "Consecutive non-finite measurements tolerated before fmi2Error",
        ),
    ];
    VarTable {
        model_name: "controller".into(),
        model_identifier: MODEL_IDENTIFIER.into(),
        description: "Floating wind turbine controller: constant-power regulator (eq 12) and gain-scheduled MPC on Clarabel moving the platform with pitch and yaw (eq 17, Table 1)".into(),
        version: env!("CARGO_PKG_VERSION").into(),
        variables,
        units: standard_units(),
        log_categories: standard_log_categories(),
        default_experiment: Some(DefaultExperiment { start_time: 0.0, stop_time: 600.0, step_size: 1.0, tolerance: None }),
        can_get_and_set_fmu_state: false,
    }
}
