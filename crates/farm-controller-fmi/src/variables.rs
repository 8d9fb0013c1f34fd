//! The farm controller FMU's variables: the one table of its interface
//! ([`fmi2_export::variables!`]).
//!
//! Start values are read from the default [`FarmController`] (the library defaults of
//! [`RealtimeSettings`](layout_control::realtime::RealtimeSettings) and
//! [`PatternSearch`](layout_control::PatternSearch), the plant's mooring); turbine `i`
//! (1-based) uses value references `1000 i + offset` and names `turbine[i].x`, as the plant
//! does. `mooring.line_length` carries the plant's name, so one scenario value sets both.

use crate::FarmController;
use fmi2::table::{standard_log_categories, standard_units};
use fmi2::{DefaultExperiment, VarTable};

/// `modelIdentifier` (binary `farm_controller.so`).
pub const MODEL_IDENTIFIER: &str = "farm_controller";

/// Bound of the position inputs and parameters [m].
const POSITION_LIMIT: f64 = 1e6;

fn line_length_bounds() -> plant_model::Bounds {
    plant_model::mooring::MooringParams::default().line_length_bounds()
}

fmi2_export::variables! {
    model: FarmController;
    globals {
        ESTIMATE_SPEED = 1, "estimate.speed", Real, Output, Discrete,
            [unit("m/s", None), describe("Free-stream speed estimated from the unwaked turbines, mean over trigger.window")],
            get(|m| m.estimate()[0]);
        ESTIMATE_DIRECTION = 2, "estimate.direction", Real, Output, Discrete,
            [unit("rad", Some("deg")), describe("Free-stream direction from the x axis toward +y, estimated from the unwaked turbines' nacelle directions, mean over trigger.window")],
            get(|m| m.estimate()[1]);
        REOPTIMISATIONS = 3, "reoptimisations", Integer, Output, Discrete,
            [describe("Optimisations so far, the start-up one included")],
            get(|m| i32::try_from(m.reoptimisations).unwrap_or(i32::MAX));
        LAST_TIME = 4, "last_optimisation_time", Real, Output, Discrete,
            [unit("s", None), describe("Time of the last optimisation")],
            get(|m| m.last.as_ref().map_or(m.start_time, |r| r.time));
        STAGES_PENDING = 5, "transition.stages_pending", Integer, Output, Discrete,
            [describe("Transition stages not started yet: platforms wait while others move, to keep min_spacing")],
            get(|m| i32::try_from(m.stages_pending()).unwrap_or(i32::MAX));
        REFUSED = 6, "refused_layouts", Integer, Output, Discrete,
            [describe("Optimised layouts refused because no order of moves keeps min_spacing (the old targets kept)")],
            get(|m| i32::try_from(m.refused).unwrap_or(i32::MAX));
        EPISODES = 7, "episodes", Integer, Output, Discrete,
            [describe("Objective evaluations (episodes) of all optimisations")],
            get(|m| i32::try_from(m.episodes).unwrap_or(i32::MAX));
        OBJECTIVE_VALUE = 8, "objective_value", Real, Output, Discrete,
            [describe("The last optimisation's objective: sum of rotor-normal winds [m/s], power [MW], or the demand's cost")],
            get(|m| m.last.as_ref().map_or(0.0, |r| r.cost));
        PREDICTED_GAIN = 9, "predicted_gain", Real, Output, Discrete,
            [unit("1", None), describe("The last optimisation's predicted power of the chosen layout over the unyawed one, as a share of the unyawed farm's (expected over the measured speed spread)")],
            get(|m| m.last.as_ref().map_or(0.0, |r| r.predicted_gain));
        LAYOUT_CHOICE = 28, "layout_choice", Integer, Output, Discrete,
            [describe("The last optimisation's layout: 0 the search's, 1 the one held (no other predicts min_gain more), 2 unyawed (no yawed layout predicts min_gain more, the demand met unyawed, or reposition = false); -1 before the first")],
            get(|m| m.last.as_ref().map_or(-1, |r| r.choice.code()));
        OBJECTIVE = 10, "objective", Integer, Parameter, Fixed,
            [limits(0.0, 2.0),
             describe("0: maximise the sum of rotor-normal winds (the paper's scenario 1); 1: maximise the power the turbine controllers can deliver; 2: meet demand with the least yaw (scenario 2)")],
            field(|m| m.objective);
        DEMAND = 11, "demand", Real, Parameter, Fixed,
            [unit("W", Some("MW")), limits(0.0, 1e11), describe("Farm power demand of objective 2")],
            field(|m| m.demand);
        METHOD = 12, "method", Integer, Parameter, Fixed,
            [limits(0.0, 1.0),
             describe("Objective evaluation: 0 the steady state (default, milliseconds per evaluation); 1 the paper's 2000-s episodes")],
            field(|m| m.method);
        REGULATED = 27, "regulated_episodes", Boolean, Parameter, Fixed,
            [describe("Evaluate layouts with each rotor's thrust as its power regulator sets it (the induction of the steady operating point at each wind, capped at rated power) instead of a = 0.3")],
            field(|m| m.regulated);
        REOPTIMISE = 13, "reoptimise", Boolean, Parameter, Fixed,
            [describe("Re-optimise when the trigger fires (false: the start-up optimisation only, the one-shot layout)")],
            field(|m| m.settings.reoptimise);
        REPOSITION = 29, "reposition", Boolean, Parameter, Fixed,
            [describe("Move the platforms (false: the static farm, unyawed, with the power targets dispatched for the estimated wind)")],
            field(|m| m.settings.reposition);
        MIN_GAIN = 30, "min_gain", Real, Parameter, Fixed,
            [unit("1", None), limits(0.0, 1.0),
             describe("Least predicted gain of a yawed layout over the unyawed one, as a share of the farm's power: below it the unyawed layout is kept (the steady model's error in the closed loop)")],
            field(|m| m.settings.min_gain);
        CALIBRATE = 31, "calibrate", Boolean, Parameter, Fixed,
            [describe("Correct the model by the measured rotor winds: after a window with every platform at its target, each rotor's predicted winds are scaled by its measured mean incident speed over the model's (in [0.8, 1.2]) in the layouts' scores, the demand's check and the dispatch")],
            field(|m| m.settings.calibrate);
        WINDOW = 14, "trigger.window", Real, Parameter, Fixed,
            [unit("s", None), limits(1.0, 86_400.0), describe("Averaging window of the estimate the trigger compares (the 10-min mean)")],
            field(|m| m.settings.window);
        DIRECTION_TRIGGER = 15, "trigger.direction", Real, Parameter, Fixed,
            [unit("rad", Some("deg")), limits(0.0, 0.5),
             describe("Re-optimise when the mean direction moved by more than this since the last optimisation")],
            field(|m| m.settings.direction_trigger);
        SPEED_TRIGGER = 16, "trigger.speed", Real, Parameter, Fixed,
            [unit("m/s", None), limits(0.0, 20.0),
             describe("Re-optimise when the mean speed moved by more than this")],
            field(|m| m.settings.speed_trigger);
        MIN_INTERVAL = 17, "trigger.min_interval", Real, Parameter, Fixed,
            [unit("s", None), limits(0.0, 86_400.0), describe("Least time between two optimisations")],
            field(|m| m.settings.min_interval);
        OPTIMISE_WINDOW = 18, "optimise_window", Real, Parameter, Fixed,
            [unit("s", None), limits(0.0, 86_400.0),
             describe("The wind a re-optimisation is made for: the mean estimate over this last span (at most trigger.window)")],
            field(|m| m.settings.optimise_window);
        FREE_SHARE = 19, "free_share", Real, Parameter, Fixed,
            [unit("1", None), limits(0.5, 1.0),
             describe("Turbines within this share of the fastest incident speed count as unwaked in the estimate")],
            field(|m| m.settings.free_share);
        MIN_SPACING = 20, "min_spacing", Real, Parameter, Fixed,
            [unit("m", None), limits(0.0, 1e4),
             describe("Least distance between platforms during a transition: moves that would come closer wait for each other")],
            field(|m| m.settings.min_spacing);
        ARRIVAL = 21, "arrival_tolerance", Real, Parameter, Fixed,
            [unit("m", None), limits(0.01, 1e3),
             describe("A moving platform has arrived within this distance of its target (the next stage starts)")],
            field(|m| m.settings.arrival_tolerance);
        SAMPLE_TIME = 22, "sample_time", Real, Parameter, Fixed,
            [unit("s", None), limits(0.01, 3600.0), describe("Sample time of the estimate and the trigger")],
            field(|m| m.sample_time);
        MAX_EPISODES = 23, "search.max_episodes", Integer, Parameter, Fixed,
            [limits(1.0, 100_000.0), describe("Episode budget of one optimisation")],
            field(|m| m.search.max_episodes);
        YAW_BOUND = 24, "search.yaw_bound", Real, Parameter, Fixed,
            [unit("rad", Some("deg")), limits(0.01, 1.5), describe("Yaw bound of the search")],
            field(|m| m.search.bound);
        COMPLETE_POLL = 25, "search.complete_poll", Boolean, Parameter, Fixed,
            [describe("Complete polls (MATLAB's default) or opportunistic sweeps (faster for many turbines)")],
            field(|m| m.search.complete_poll);
        LINE_LENGTH = 26, "mooring.line_length", Real, Parameter, Fixed,
            [unit("m", None), limits(line_length_bounds().min, line_length_bounds().max),
             describe("Mooring line length of the farm model the targets come from (the plant's parameter of the same name)")],
            field(|m| m.params.mooring.line_length);
    }
    indexed(stride = 1000, count = |m| m.neutral.len(), prefix = "turbine[{}].") {
        T_X = 1, "x", Real, Input, Continuous,
            [unit("m", None), limits(-POSITION_LIMIT, POSITION_LIMIT), describe("Measured platform x")],
            field(|m, i| m.measured[i].position[0]);
        T_Y = 2, "y", Real, Input, Continuous,
            [unit("m", None), limits(-POSITION_LIMIT, POSITION_LIMIT), describe("Measured platform y")],
            field(|m, i| m.measured[i].position[1]);
        T_WIND_SPEED = 3, "wind_speed", Real, Input, Continuous,
            [unit("m/s", None), limits(0.0, plant_model::wind::MAX_WIND_SPEED), describe("Incident wind speed at the rotor")],
            field(|m, i| m.measured[i].wind_speed);
        T_WIND_DIRECTION = 4, "wind_direction", Real, Input, Continuous,
            [unit("rad", Some("deg")), limits(-std::f64::consts::PI, std::f64::consts::PI),
             describe("Nacelle wind direction from the x axis toward +y")],
            field(|m, i| m.measured[i].wind_direction);
        T_NEUTRAL_X = 10, "neutral_x", Real, Parameter, Fixed,
            [unit("m", None), limits(-POSITION_LIMIT, POSITION_LIMIT),
             describe("Neutral position x (centre of the anchor pattern) in the farm model")],
            field(|m, i| m.neutral[i][0]);
        T_NEUTRAL_Y = 11, "neutral_y", Real, Parameter, Fixed,
            [unit("m", None), limits(-POSITION_LIMIT, POSITION_LIMIT), describe("Neutral position y")],
            field(|m, i| m.neutral[i][1]);
        T_TARGET_X = 20, "target_x", Real, Output, Discrete,
            [unit("m", None), describe("Target platform x for the turbine controller")],
            get(|m, i| m.target(i)[0]);
        T_TARGET_Y = 21, "target_y", Real, Output, Discrete,
            [unit("m", None), describe("Target platform y")],
            get(|m, i| m.target(i)[1]);
        T_POWER_TARGET = 22, "power_target", Real, Output, Discrete,
            [unit("W", Some("MW")), describe("Power target for the turbine controller: its capacity (objectives 0, 1) or its share of the demand (2)")],
            get(|m, i| m.power_target(i));
        T_CORRECTION = 24, "model_correction", Real, Output, Discrete,
            [unit("1", None), describe("The model correction of this rotor's winds now (1: none yet); renewed at each optimisation and once per trigger.window with the platforms at their targets")],
            get(|m, i| m.correction(i));
        T_YAW_PLAN = 23, "yaw_plan", Real, Output, Discrete,
            [unit("rad", Some("deg")), describe("The yaw the optimised layout was found with (the turbine controller chooses its own)")],
            get(|m, i| m.yaw_plan(i));
    }
}

/// The variable table of a farm controller FMU for `layout`.
pub fn variables(layout: &plant_model::Layout) -> VarTable {
    let mut units = standard_units();
    units.push(fmi2::UnitDef {
        name: "1",
        base: [0; 8],
        display: vec![],
    });
    let n = layout.len();
    VarTable {
        model_name: "farm_controller".into(),
        model_identifier: MODEL_IDENTIFIER.into(),
        description: format!(
            "Wind farm controller in the loop ({n} turbine{}): free-stream estimate, re-optimisation trigger, pattern search for the target layout, staged transitions",
            if n == 1 { "" } else { "s" }
        ),
        version: env!("CARGO_PKG_VERSION").into(),
        variables: FarmController::new(layout).variable_specs(),
        units,
        log_categories: standard_log_categories(),
        default_experiment: Some(DefaultExperiment {
            start_time: 0.0,
            stop_time: 3600.0,
            step_size: 1.0,
            tolerance: None,
        }),
        can_get_and_set_fmu_state: true,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_variable_answers_its_getter_and_parameters_their_setter() {
        for layout in [
            plant_model::Layout::paper_1x3(),
            plant_model::Layout::grid(&plant_model::GridLayout {
                rows: 2,
                columns: 2,
                spacing_x: 882.0,
                spacing_y: 882.0,
                initial_offset_x: 0.0,
                initial_offset_y: 0.0,
            })
            .unwrap(),
        ] {
            let t = variables(&layout);
            t.check().unwrap_or_else(|p| panic!("{p:#?}"));
            let mut c = FarmController::new(&layout);
            fmi2_export::check_table_access(&mut c, &t).unwrap_or_else(|f| panic!("{f:#?}"));
            let n = layout.len();
            assert!(t.by_name(&format!("turbine[{n}].target_y")).is_some());
        }
    }

    #[test]
    fn shared_parameters_have_the_plant_names_and_defaults() {
        let t = variables(&plant_model::Layout::paper_1x3());
        let start = |n: &str| t.by_name(n).unwrap().start_as_f64().unwrap();
        let plant = plant_model::FarmParams::default();
        assert_eq!(start("mooring.line_length"), plant.mooring.line_length);
        assert_eq!(start("trigger.direction"), 2f64.to_radians());
        assert_eq!(start("trigger.window"), 600.0);
    }
}
