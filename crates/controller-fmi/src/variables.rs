//! The controller FMU's variables (one instance per turbine): the one table of its interface
//! ([`fmi2_export::variables!`]).
//!
//! Start values are read from the default [`Controller`] ([`ControllerParams::default()`](turbine_control::ControllerParams), the
//! plant's [`FarmParams::default()`](plant_model::FarmParams) for the prediction model's
//! mooring, and the paper's initial condition); ranges come from the validators'
//! [`Bounds`](plant_model::Bounds). Parameters the plant FMU has too (`mooring.line_length`,
//! `platform.linear_damping`) carry the plant's names, so one scenario value sets both.

use crate::Controller;
use fmi2::table::{standard_log_categories, standard_units};
use fmi2::{DefaultExperiment, VarTable};
use plant_model::PlatformParams;
use turbine_control::{ControllerParams as P, PredictionModelKind};

/// `modelIdentifier` (binary `controller.so`).
pub const MODEL_IDENTIFIER: &str = "controller";

/// Bound of the position inputs and parameters [m].
const POSITION_LIMIT: f64 = 1e6;

/// The measured inputs (they may carry NaN: the controller holds its plan and counts).
pub const MEASUREMENTS: [u32; 8] = [
    vr::X,
    vr::Y,
    vr::VX,
    vr::VY,
    vr::ROTOR_SPEED,
    vr::GENERATOR_SPEED,
    vr::WIND_SPEED,
    vr::WIND_DIRECTION,
];

/// Every input: every output depends directly on each of them.
fn inputs() -> Vec<u32> {
    MEASUREMENTS
        .iter()
        .copied()
        .chain([vr::TARGET_X, vr::TARGET_Y, vr::POWER_TARGET])
        .collect()
}

fn line_length_bounds() -> plant_model::Bounds {
    plant_model::mooring::MooringParams::default().line_length_bounds()
}

fmi2_export::variables! {
    model: Controller;
    globals {
        X = 1, "x", Real, Input, Continuous,
            [unit("m", None), describe("Measured platform x")], field(|m| m.measured.x);
        Y = 2, "y", Real, Input, Continuous,
            [unit("m", None), describe("Measured platform y")], field(|m| m.measured.y);
        VX = 3, "vx", Real, Input, Continuous,
            [unit("m/s", None), describe("Measured platform velocity x")], field(|m| m.measured.vx);
        VY = 4, "vy", Real, Input, Continuous,
            [unit("m/s", None), describe("Measured platform velocity y")], field(|m| m.measured.vy);
        ROTOR_SPEED = 5, "rotor_speed", Real, Input, Continuous,
            [unit("rad/s", Some("rpm")), describe("Measured rotor speed")],
            field(|m| m.measured.rotor_speed);
        GENERATOR_SPEED = 6, "generator_speed", Real, Input, Continuous,
            [unit("rad/s", Some("rpm")), describe("Measured generator speed")],
            field(|m| m.measured.generator_speed);
        WIND_SPEED = 7, "wind_speed", Real, Input, Continuous,
            [unit("m/s", None),
             describe("Incident wind speed at the rotor (plant turbine[i].wind_speed)")],
            field(|m| m.measured.wind_speed);
        WIND_DIRECTION = 8, "wind_direction", Real, Input, Continuous,
            [unit("rad", Some("deg")),
             describe("Direction of the incident wind from the x axis (plant turbine[i].wind_direction; 0 if not connected)")],
            field(|m| m.measured.wind_direction);
        TARGET_X = 10, "target_x", Real, Input, Continuous,
            [unit("m", None), describe("Target x (constrained, not tracked)")],
            field(|m| m.targets.x);
        TARGET_Y = 11, "target_y", Real, Input, Continuous,
            [unit("m", None), describe("Target y")], field(|m| m.targets.y);
        POWER_TARGET = 12, "power_target", Real, Input, Continuous,
            [unit("W", Some("MW")), describe("Electrical power target")],
            field(|m| m.targets.power);
        PITCH = 20, "pitch", Real, Output, Discrete,
            [unit("rad", Some("deg")), depends_on(inputs()), describe("Collective pitch command")],
            get(|m| m.commands.pitch);
        TORQUE = 21, "generator_torque", Real, Output, Discrete,
            [unit("N.m", Some("kN.m")), depends_on(inputs()),
             describe("Generator torque command (HSS, eq 12)")],
            get(|m| m.commands.generator_torque);
        YAW = 22, "yaw", Real, Output, Discrete,
            [unit("rad", Some("deg")), depends_on(inputs()), describe("Nacelle yaw command")],
            get(|m| m.commands.yaw);
        SOLVER_STATUS = 30, "solver_status", Integer, Output, Discrete,
            [depends_on(inputs()),
             describe("0 solved, 1 almost solved, 2 fallback, 3 holding, 4 invalid measurement, 5 cut out, 6 parked")],
            get(|m| m.diagnostics().map_or(turbine_control::controller::Status::Hold, |d| d.solver_status).code());
        ITERATIONS = 31, "solve_iterations", Integer, Output, Discrete,
            [depends_on(inputs()), describe("Interior-point iterations of the last QP (0: solved by the qp_shortcut, no Clarabel call)")],
            get(|m| m.diagnostics().map_or(0, |d| i32::try_from(d.iterations).unwrap_or(i32::MAX)));
        // Wall time is not reproducible, so it is a local (readable) variable, not an output:
        // outputs must be deterministic for masters that compare runs.
        SOLVE_TIME = 32, "solve_time", Real, Local, Discrete,
            [unit("s", None),
             describe("Wall time of estimator + QP at the last sample (local: not reproducible)")],
            get(|m| m.diagnostics().map_or(0.0, |d| d.solve_time));
        FALLBACKS = 33, "fallback_count", Integer, Output, Discrete,
            [depends_on(inputs()), describe("QPs not solved so far")],
            get(|m| m.diagnostics().map_or(0, |d| i32::try_from(d.fallback_count).unwrap_or(i32::MAX)));
        GUARD_SAMPLES = 38, "guard_samples", Integer, Output, Discrete,
            [depends_on(inputs()), describe("Samples so far at which the speed guard moved the pitch away from the MPC's")],
            get(|m| m.diagnostics().map_or(0, |d| i32::try_from(d.guard_samples).unwrap_or(i32::MAX)));
        CUT_OUT = 39, "cut_out", Integer, Output, Discrete,
            [depends_on(inputs()), describe("1 while cut out (mean wind above cut_out_speed until below cut_in_speed), else 0")],
            get(|m| m.diagnostics().map_or(0, |d| i32::from(d.cut_out)));
        OPERATING_STATE = 41, "operating_state", Integer, Output, Discrete,
            [depends_on(inputs()),
             describe("0 operating, 1 holding (start delay, or no measurement yet), 2 parked (below idle_wind_speed, or no operating point yet), 3 cut out, 4 sensor fault (parked), 5 start-up (spinning up into the generator-speed range)")],
            get(|m| m.diagnostics().map_or(1, |d| d.operating_state.code()));
        INVALID_SAMPLES = 42, "invalid_samples", Integer, Output, Discrete,
            [depends_on(inputs()), describe("Samples so far with an unusable measurement (not finite or outside its physical range)")],
            get(|m| m.diagnostics().map_or(0, |d| i32::try_from(d.invalid_samples).unwrap_or(i32::MAX)));
        SCHEDULE_INDEX = 34, "schedule_index", Integer, Output, Discrete,
            [depends_on(inputs()), describe("Active linearisation point (0 = start position)")],
            get(|m| m.diagnostics().map_or(0, |d| i32::try_from(d.schedule_index).unwrap_or(i32::MAX)));
        TARGET_Y_USED = 35, "target_y_used", Real, Output, Discrete,
            [unit("m", None), depends_on(inputs()),
             describe("Target y used: the request clipped to the range reachable in the design wind (a lull may hold a closer point meanwhile)")],
            get(|m| m.diagnostics().map(|d| d.target_y).filter(|y| y.is_finite()).unwrap_or(m.targets.y));
        TARGET_Y_REQUESTED = 139, "target_y_requested", Real, Output, Discrete,
            [unit("m", None), depends_on(inputs()),
             describe("Target y the controller works toward before clipping (the target_y input; the start position before start_delay)")],
            get(|m| m.diagnostics().map(|d| d.target_y_requested).filter(|y| y.is_finite()).unwrap_or(m.targets.y));
        POWER_TARGET_USED = 36, "power_target_used", Real, Output, Discrete,
            [unit("W", Some("MW")), depends_on(inputs()),
             describe("Power target after limiting to the available power")],
            get(|m| m.diagnostics().map(|d| d.power_target).filter(|p| *p > 0.0).unwrap_or(m.targets.power));
        SLACK = 37, "slack", Real, Output, Discrete,
            [depends_on(inputs()), describe("Soft-constraint slack of the last QP")],
            get(|m| m.diagnostics().map_or(0.0, |d| d.slack));
        MODEL = 100, "model", Integer, Parameter, Fixed,
            [limits(0.0, 1.0),
             describe("Prediction model: 0 reduced 5-state (plant-consistent), 1 15-state floating turbine")],
            access(|m| i32::from(m.params.model == PredictionModelKind::Floating15),
                   |m, v| { m.params.model = if v == 1 { PredictionModelKind::Floating15 } else { PredictionModelKind::Reduced }; Ok(()) });
        SAMPLE_TIME = 101, "sample_time", Real, Parameter, Fixed,
            [unit("s", None), limits(P::SAMPLE_TIME.min, P::SAMPLE_TIME.max),
             describe("Controller sample time T_s")],
            field(|m| m.params.sample_time);
        NP = 102, "prediction_horizon", Integer, Parameter, Fixed,
            [limits(P::PREDICTION_HORIZON.min, P::PREDICTION_HORIZON.max),
             describe("Prediction horizon N_p [samples]")],
            field(|m| m.params.prediction_horizon);
        NM = 103, "control_horizon", Integer, Parameter, Fixed,
            [limits(P::CONTROL_HORIZON.min, P::CONTROL_HORIZON.max),
             describe("Control horizon N_m [blocks, move blocking]")],
            field(|m| m.params.control_horizon);
        W_Y = 104, "weight_y", Real, Parameter, Fixed,
            [limits(P::WEIGHT_Y.min, P::WEIGHT_Y.max), describe("Q: sway weight [1/m]")],
            field(|m| m.params.weight_y);
        W_SPEED = 105, "weight_generator_speed", Real, Parameter, Fixed,
            [limits(P::WEIGHT_GENERATOR_SPEED.min, P::WEIGHT_GENERATOR_SPEED.max),
             describe("Q: generator-speed weight [1/(rad/s)]")],
            field(|m| m.params.weight_generator_speed);
        W_PITCH_RATE = 106, "weight_pitch_rate", Real, Parameter, Fixed,
            [limits(P::WEIGHT_PITCH_RATE.min, P::WEIGHT_PITCH_RATE.max),
             describe("R: pitch-rate weight [1/(rad/s)]")],
            field(|m| m.params.weight_pitch_rate);
        W_YAW_RATE = 107, "weight_yaw_rate", Real, Parameter, Fixed,
            [limits(P::WEIGHT_YAW_RATE.min, P::WEIGHT_YAW_RATE.max),
             describe("R: yaw-rate weight [1/(rad/s)]")],
            field(|m| m.params.weight_yaw_rate);
        W_PITCH = 108, "weight_pitch", Real, Parameter, Fixed,
            [limits(P::WEIGHT_PITCH.min, P::WEIGHT_PITCH.max), describe("S: pitch deviation weight [1/rad]")],
            field(|m| m.params.weight_pitch);
        W_YAW = 109, "weight_yaw", Real, Parameter, Fixed,
            [limits(P::WEIGHT_YAW.min, P::WEIGHT_YAW.max), describe("S: yaw deviation weight [1/rad]")],
            field(|m| m.params.weight_yaw);
        PITCH_MIN = 110, "pitch_min", Real, Parameter, Fixed,
            [unit("rad", Some("deg")), limits(P::PITCH_MIN.min, P::PITCH_MIN.max),
             describe("Pitch lower limit (Table 1: -30 deg)")],
            field(|m| m.params.pitch_min);
        PITCH_MAX = 111, "pitch_max", Real, Parameter, Fixed,
            [unit("rad", Some("deg")), limits(P::PITCH_MAX.min, P::PITCH_MAX.max),
             describe("Pitch upper limit (Table 1: 0 deg, stall side only)")],
            field(|m| m.params.pitch_max);
        PITCH_RATE_MAX = 112, "pitch_rate_max", Real, Parameter, Fixed,
            [unit("rad/s", Some("deg/s")), limits(P::PITCH_RATE_MAX.min, P::PITCH_RATE_MAX.max),
             describe("Pitch rate limit (8 deg/s)")],
            field(|m| m.params.pitch_rate_max);
        YAW_MAX = 113, "yaw_max", Real, Parameter, Fixed,
            [unit("rad", Some("deg")), limits(P::YAW_MAX.min, P::YAW_MAX.max), describe("Yaw limit (60 deg)")],
            field(|m| m.params.yaw_max);
        YAW_RATE_MAX = 114, "yaw_rate_max", Real, Parameter, Fixed,
            [unit("rad/s", Some("deg/s")), limits(P::YAW_RATE_MAX.min, P::YAW_RATE_MAX.max),
             describe("Yaw rate limit (0.3 deg/s)")],
            field(|m| m.params.yaw_rate_max);
        YAW_EXCURSION_MAX = 115, "yaw_excursion_max", Real, Parameter, Fixed,
            [unit("rad", Some("deg")), limits(P::YAW_EXCURSION_MAX.min, P::YAW_EXCURSION_MAX.max),
             describe("Largest planned yaw beyond the target trim yaw")],
            field(|m| m.params.yaw_excursion_max);
        TORQUE_MAX = 116, "torque_max", Real, Parameter, Fixed,
            [unit("N.m", Some("kN.m")), limits(P::TORQUE_MAX.min, P::TORQUE_MAX.max),
             describe("Generator torque limit (47.402 kN m)")],
            field(|m| m.params.torque_max);
        TORQUE_RATE_MAX = 117, "torque_rate_max", Real, Parameter, Fixed,
            [unit("N.m/s", Some("kN.m/s")), limits(P::TORQUE_RATE_MAX.min, P::TORQUE_RATE_MAX.max),
             describe("Generator torque rate limit (15 kN m/s)")],
            field(|m| m.params.torque_rate_max);
        SPEED_MIN = 118, "generator_speed_min", Real, Parameter, Fixed,
            [unit("rad/s", Some("rpm")), limits(P::GENERATOR_SPEED_MIN.min, P::GENERATOR_SPEED_MIN.max),
             describe("Generator speed lower limit (669.3 rpm)")],
            field(|m| m.params.generator_speed_min);
        SPEED_MAX = 119, "generator_speed_max", Real, Parameter, Fixed,
            [unit("rad/s", Some("rpm")), limits(P::GENERATOR_SPEED_MAX.min, P::GENERATOR_SPEED_MAX.max),
             describe("Generator speed upper limit (1173.7 rpm)")],
            field(|m| m.params.generator_speed_max);
        SPEED_REF = 120, "generator_speed_ref", Real, Parameter, Fixed,
            [unit("rad/s", Some("rpm")), limits(P::GENERATOR_SPEED_REF.min, P::GENERATOR_SPEED_REF.max),
             describe("Generator speed reference (1130 rpm)")],
            field(|m| m.params.generator_speed_ref);
        SURGE_MIN = 121, "surge_min", Real, Parameter, Fixed,
            [unit("m", None), limits(P::SURGE_MIN.min, P::SURGE_MIN.max),
             describe("Surge offset lower limit from neutral")],
            field(|m| m.params.surge_min);
        SURGE_MAX = 122, "surge_max", Real, Parameter, Fixed,
            [unit("m", None), limits(P::SURGE_MAX.min, P::SURGE_MAX.max),
             describe("Surge offset upper limit from neutral")],
            field(|m| m.params.surge_max);
        START_DELAY = 123, "start_delay", Real, Parameter, Fixed,
            [unit("s", None), limits(P::START_DELAY.min, P::START_DELAY.max),
             describe("Hold the start position until this time (paper: 500 s for turbine 3)")],
            field(|m| m.params.start_delay);
        NEUTRAL_X = 124, "neutral_x", Real, Parameter, Fixed,
            [unit("m", None), limits(-POSITION_LIMIT, POSITION_LIMIT),
             describe("Neutral position x of this turbine (anchor-pattern centre)")],
            field(|m| m.neutral[0]);
        NEUTRAL_Y = 125, "neutral_y", Real, Parameter, Fixed,
            [unit("m", None), limits(-POSITION_LIMIT, POSITION_LIMIT), describe("Neutral position y")],
            field(|m| m.neutral[1]);
        INITIAL_PITCH = 126, "initial_pitch", Real, Parameter, Fixed,
            [unit("rad", Some("deg")), limits(-std::f64::consts::FRAC_PI_2, 1.0),
             describe("Pitch output before the first sample")],
            field(|m| m.initial.pitch);
        INITIAL_TORQUE = 127, "initial_generator_torque", Real, Parameter, Fixed,
            [unit("N.m", Some("kN.m")), limits(0.0, 1e6), describe("Torque output before the first sample")],
            field(|m| m.initial.generator_torque);
        INITIAL_YAW = 128, "initial_yaw", Real, Parameter, Fixed,
            [unit("rad", Some("deg")), limits(-std::f64::consts::FRAC_PI_2, std::f64::consts::FRAC_PI_2),
             describe("Yaw output before the first sample")],
            field(|m| m.initial.yaw);
        LINE_LENGTH = 129, "mooring.line_length", Real, Parameter, Fixed,
            [unit("m", None), limits(line_length_bounds().min, line_length_bounds().max),
             describe("Mooring line length of the prediction model (the plant's parameter of the same name)")],
            field(|m| m.plant.mooring.line_length);
        LINEAR_DAMPING = 130, "platform.linear_damping", Real, Parameter, Fixed,
            [unit("N.s/m", None), limits(PlatformParams::LINEAR_DAMPING.min, PlatformParams::LINEAR_DAMPING.max),
             describe("Linear damper of the prediction model (the plant's parameter of the same name)")],
            field(|m| m.plant.platform.linear_damping);
        SCHEDULE_POINTS = 131, "schedule_points", Integer, Parameter, Fixed,
            [limits(P::SCHEDULE_POINTS.min, P::SCHEDULE_POINTS.max),
             describe("Linearisation points from the start to the target position")],
            field(|m| m.params.schedule_points);
        RATED_POWER = 133, "rated_power", Real, Parameter, Fixed,
            [unit("W", Some("MW")), limits(P::RATED_POWER.min, P::RATED_POWER.max),
             describe("Rated electrical power: a power target above it is clipped to it and reported")],
            field(|m| m.params.rated_power);
        COMMAND_DELAY = 134, "command_delay", Integer, Parameter, Fixed,
            [limits(P::COMMAND_DELAY.min, P::COMMAND_DELAY.max),
             describe("Samples between a command and its effect on the plant: 0 under a controllers-first Gauss-Seidel master, 1 under a Jacobi master (compensated in the estimator, the MPC's initial state and the torque law)")],
            field(|m| m.params.command_delay);
        SPEED_GUARD = 135, "speed_guard", Boolean, Parameter, Fixed,
            [describe("Speed guard: the pitch moves, within its rate limit, when the rotor speed predicted over the coming interval(s) would leave the band the MPC plans in")],
            field(|m| m.params.speed_guard);
        CUT_OUT_SPEED = 136, "cut_out_speed", Real, Parameter, Fixed,
            [unit("m/s", None), limits(P::CUT_OUT_SPEED.min, P::CUT_OUT_SPEED.max),
             describe("Cut-out above this mean wind over cut_out_window: no repositioning, rotor slowed (pitch to pitch_min, torque to 0 at their rate limits)")],
            field(|m| m.params.cut_out_speed);
        CUT_IN_SPEED = 137, "cut_in_speed", Real, Parameter, Fixed,
            [unit("m/s", None), limits(P::CUT_IN_SPEED.min, P::CUT_IN_SPEED.max),
             describe("Resume normal operation when the mean wind over cut_out_window falls below this")],
            field(|m| m.params.cut_in_speed);
        CUT_OUT_WINDOW = 138, "cut_out_window", Real, Parameter, Fixed,
            [unit("s", None), limits(P::CUT_OUT_WINDOW.min, P::CUT_OUT_WINDOW.max),
             describe("Averaging window of the cut-out decision (the 10-min mean)")],
            field(|m| m.params.cut_out_window);
        MAX_INVALID = 132, "max_invalid_samples", Integer, Parameter, Fixed,
            [limits(P::MAX_INVALID_SAMPLES.min, P::MAX_INVALID_SAMPLES.max),
             describe("Consecutive unusable measurements during which the last plan is followed; then the turbine parks until they return")],
            field(|m| m.params.max_invalid_samples);
        IDLE_WIND = 141, "idle_wind_speed", Real, Parameter, Fixed,
            [unit("m/s", None), limits(P::IDLE_WIND_SPEED.min, P::IDLE_WIND_SPEED.max),
             describe("Park below this low-passed wind (the turbine's cut-in): rotor idling on the stalled pitch, no torque")],
            field(|m| m.params.idle_wind_speed);
        START_WIND = 142, "start_wind_speed", Real, Parameter, Fixed,
            [unit("m/s", None), limits(P::START_WIND_SPEED.min, P::START_WIND_SPEED.max),
             describe("A parked turbine starts up above this low-passed wind (hysteresis above idle_wind_speed)")],
            field(|m| m.params.start_wind_speed);
        QP_SHORTCUT = 140, "qp_shortcut", Boolean, Parameter, Fixed,
            [describe("Before Clarabel, solve the QP with the last solution's binding rows as equalities (then with the slack's bound alone); a candidate meeting the KKT conditions is the exact QP minimiser and Clarabel is not called (solve_iterations 0); false: Clarabel every sample")],
            field(|m| m.params.qp_shortcut);
    }
}

/// The table. Start values are the library defaults and the stall-side trim at 14 m/s.
pub fn variables() -> VarTable {
    VarTable {
        model_name: "controller".into(),
        model_identifier: MODEL_IDENTIFIER.into(),
        description: "Floating wind turbine controller: constant-power regulator (eq 12) and gain-scheduled MPC on Clarabel moving the platform with pitch and yaw (eq 17, Table 1)".into(),
        version: env!("CARGO_PKG_VERSION").into(),
        variables: Controller::new().variable_specs(),
        units: standard_units(),
        log_categories: standard_log_categories(),
        default_experiment: Some(DefaultExperiment {
            start_time: 0.0,
            stop_time: 600.0,
            step_size: 1.0,
            tolerance: None,
        }),
        can_get_and_set_fmu_state: true,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Through the `CoSimModel` methods the runtime calls, so a type the adapter does not
    /// forward to the table fails here, not at run time.
    #[test]
    fn every_variable_answers_its_getter_and_parameters_their_setter() {
        let t = variables();
        t.check().unwrap_or_else(|p| panic!("{p:#?}"));
        let mut c = Controller::new();
        fmi2_export::check_table_access(&mut c, &t).unwrap_or_else(|f| panic!("{f:#?}"));
    }

    #[test]
    fn shared_parameters_have_the_plant_names_and_defaults() {
        let t = variables();
        let plant = plant_model::FarmParams::default();
        let start = |n: &str| t.by_name(n).unwrap().start_as_f64().unwrap();
        assert_eq!(start("mooring.line_length"), plant.mooring.line_length);
        assert_eq!(
            start("platform.linear_damping"),
            plant.platform.linear_damping
        );
        let p = P::default();
        assert_eq!(start("torque_max"), p.torque_max);
        assert_eq!(start("generator_speed_max"), p.generator_speed_max);
    }
}
