//! The plant FMU's variables: the one table of its interface ([`fmi2_export::variables!`]).
//!
//! Each entry names the variable, its value reference, type, causality, variability, unit, range
//! and description, and the [`Plant`] field it maps to. Start values are read from the default
//! [`Plant`] (the library defaults, [`FarmParams::default()`](plant_model::FarmParams) and
//! friends); ranges come from the library validators' [`Bounds`](plant_model::Bounds).
//!
//! Value references: global variables below 1000; turbine `i` (1-based, as in the layout file)
//! uses `1000 i + offset`. Names are structured (`turbine[2].yaw`), units SI with display units
//! (deg, rpm, kN, kN.m, MW).

use crate::{
    CHANGE_DURATION_BOUNDS, CHANGE_START_BOUNDS, Plant, WIND_IN_U_BOUNDS, WIND_IN_V_BOUNDS,
};
use fmi2::table::{standard_log_categories, standard_units};
use fmi2::{DefaultExperiment, VarTable};
use fmi2_export::ModelError;
use plant_model::farm::{ActuationMode, Controls, FarmParams, PlatformParams, RotorParams};
use plant_model::mean_wind;
use plant_model::wake::{
    RotorAverage, RotorBoundary, Stencil, Superposition, WakeInit, WakeParams,
};
use plant_model::wind::VonKarmanParams;

/// `modelIdentifier` (binary name `plant.so`).
pub const MODEL_IDENTIFIER: &str = "plant";

/// Bound of the per-turbine position parameters [m].
const POSITION_LIMIT: f64 = 1e6;

fmi2_export::variables! {
    model: Plant;
    globals {
        FARM_POWER = 1, "farm.power", Real, Output, Continuous,
            [unit("W", Some("MW")), depends_on(vec![]),
             describe("Farm power, sum of turbine powers (eq 9)")],
            get(|m| m.model.as_ref().map_or(0.0, |f| f.farm_power()));
        WIND_U = 2, "wind.u", Real, Output, Continuous,
            [unit("m/s", None), depends_on(vec![]), describe("Free-stream wind, downwind component")],
            get(|m| m.model.as_ref().map_or(0.0, |f| f.freestream().u));
        WIND_V = 3, "wind.v", Real, Output, Continuous,
            [unit("m/s", None), depends_on(vec![]), describe("Free-stream wind, lateral component")],
            get(|m| m.model.as_ref().map_or(0.0, |f| f.freestream().v));
        WIND_IN_U = 4, "wind_in.u", Real, Input, Continuous,
            [unit("m/s", None), limits(WIND_IN_U_BOUNDS.min, WIND_IN_U_BOUNDS.max),
             describe("Free-stream U when wind.source = 2 (inputs)")],
            field(|m| m.wind_in[0]);
        WIND_IN_V = 5, "wind_in.v", Real, Input, Continuous,
            [unit("m/s", None), limits(WIND_IN_V_BOUNDS.min, WIND_IN_V_BOUNDS.max),
             describe("Free-stream V when wind.source = 2 (inputs)")],
            field(|m| m.wind_in[1]);
        WIND_MEAN_IN_SPEED = 7, "wind_mean_in.speed", Real, Input, Continuous,
            [unit("m/s", None), limits(mean_wind::SPEED.min, mean_wind::SPEED.max),
             describe("Mean wind speed when wind.mean_source = 2 (inputs), held over the step; the turbulence of wind.source rides on it")],
            field(|m| m.mean_in[0]);
        WIND_MEAN_IN_DIRECTION = 8, "wind_mean_in.direction", Real, Input, Continuous,
            [unit("rad", Some("deg")), limits(-mean_wind::DIRECTION_MAX, mean_wind::DIRECTION_MAX),
             describe("Mean wind direction from the x axis, toward +y, when wind.mean_source = 2 (inputs); a warning beyond 15 deg, where the 1-D wakes along x err by more than 3.5 %")],
            field(|m| m.mean_in[1]);
        WIND_MEAN_SPEED = 9, "wind.mean_speed", Real, Output, Continuous,
            [unit("m/s", None), depends_on(vec![]),
             describe("Mean wind speed now (the schedule or inputs of wind.mean_source, else the source's mean), without turbulence")],
            get(|m| m.mean_wind_now()[0]);
        WIND_MEAN_DIRECTION = 70, "wind.mean_direction", Real, Output, Continuous,
            [unit("rad", Some("deg")), depends_on(vec![]),
             describe("Mean wind direction now, from the x axis toward +y, without turbulence")],
            get(|m| m.mean_wind_now()[1]);
        WIND_MEAN_SOURCE = 71, "wind.mean_source", Integer, Parameter, Fixed,
            [limits(0.0, 2.0),
             describe("Changing mean wind, with the turbulence of wind.source on top: 0: none (the source's mean); 1: one change by the wind.change parameters; 2: the inputs wind_mean_in.speed/direction")],
            field(|m| m.mean_source);
        WIND_CHANGE_START = 72, "wind.change.start", Real, Parameter, Fixed,
            [unit("s", None), limits(CHANGE_START_BOUNDS.min, CHANGE_START_BOUNDS.max),
             describe("Start of the mean wind's change (wind.mean_source = 1)")],
            field(|m| m.change.start);
        WIND_CHANGE_DURATION = 73, "wind.change.duration", Real, Parameter, Fixed,
            [unit("s", None), limits(CHANGE_DURATION_BOUNDS.min, CHANGE_DURATION_BOUNDS.max),
             describe("Duration of the change, a linear ramp in speed and direction (0: a step)")],
            field(|m| m.change.duration);
        WIND_CHANGE_SPEED = 74, "wind.change.speed", Real, Parameter, Fixed,
            [unit("m/s", None), limits(mean_wind::SPEED.min, mean_wind::SPEED.max),
             describe("Mean wind speed after the change")],
            field(|m| m.change.speed);
        WIND_CHANGE_DIRECTION = 75, "wind.change.direction", Real, Parameter, Fixed,
            [unit("rad", Some("deg")), limits(-mean_wind::DIRECTION_MAX, mean_wind::DIRECTION_MAX),
             describe("Mean wind direction after the change, from the x axis toward +y")],
            field(|m| m.change.direction);
        TABLE_CLAMPS = 6, "farm.table_clamps", Integer, Output, Discrete,
            [depends_on(vec![]),
             describe("Count of Cp/Ct lookups clamped to the table range (rotor mode)")],
            get(|m| i32::try_from(m.last_clamps).unwrap_or(i32::MAX));
        ACTUATION_MODE = 10, "actuation_mode", Integer, Parameter, Fixed,
            [limits(0.0, 1.0),
             describe("0: axial induction and yaw (FOWFSim-Dyn, default); 1: rotor (pitch, generator torque, yaw; Cp/Ct table)")],
            access(|m| i32::from(m.params.actuation == ActuationMode::Rotor),
                   |m, v| { m.params.actuation = if v == 1 { ActuationMode::Rotor } else { ActuationMode::AxialInduction }; Ok(()) });
        WIND_SOURCE = 11, "wind.source", Integer, Parameter, Fixed,
            [limits(0.0, 4.0),
             describe("0: constant; 1: Von Karman generator (seeded); 2: inputs wind_in.u/v; 3: stored 1-h reference series; 4: the series in wind.file")],
            field(|m| m.wind_source);
        WIND_MEAN_U = 12, "wind.mean_u", Real, Parameter, Fixed,
            [unit("m/s", None), limits(VonKarmanParams::MEAN_U.min, VonKarmanParams::MEAN_U.max),
             describe("Mean downwind wind speed")],
            field(|m| m.wind.mean_u);
        WIND_MEAN_V = 13, "wind.mean_v", Real, Parameter, Fixed,
            [unit("m/s", None), limits(VonKarmanParams::MEAN_V.min, VonKarmanParams::MEAN_V.max),
             describe("Mean lateral wind speed")],
            field(|m| m.wind.mean_v);
        WIND_TI = 14, "wind.turbulence_intensity", Real, Parameter, Fixed,
            [unit("1", None),
             limits(VonKarmanParams::TURBULENCE_INTENSITY.min, VonKarmanParams::TURBULENCE_INTENSITY.max),
             describe("Turbulence intensity sigma/U (Von Karman, isotropic)")],
            field(|m| m.wind.turbulence_intensity);
        WIND_LENGTH_SCALE = 15, "wind.length_scale", Real, Parameter, Fixed,
            [unit("m", None), limits(VonKarmanParams::LENGTH_SCALE.min, VonKarmanParams::LENGTH_SCALE.max),
             describe("Longitudinal integral length scale (Von Karman)")],
            field(|m| m.wind.length_scale);
        WIND_SEED = 16, "wind.seed", Integer, Parameter, Fixed,
            [limits(0.0, f64::from(i32::MAX)), describe("Seed of the Von Karman phases (ChaCha8)")],
            field(|m| m.wind.seed);
        WIND_DURATION = 17, "wind.duration", Real, Parameter, Fixed,
            [unit("s", None), limits(VonKarmanParams::DURATION.min, VonKarmanParams::DURATION.max),
             describe("Period of the synthesised series (it repeats)")],
            field(|m| m.wind.duration);
        WIND_SAMPLE_INTERVAL = 18, "wind.sample_interval", Real, Parameter, Fixed,
            [unit("s", None),
             limits(VonKarmanParams::SAMPLE_INTERVAL.min, VonKarmanParams::SAMPLE_INTERVAL.max),
             describe("Sample interval of the synthesised series")],
            field(|m| m.wind.dt);
        WIND_FILE = 19, "wind.file", String, Parameter, Fixed,
            [describe("CSV wind series for wind.source = 4: columns t, u, v [, du_dt, dv_dt] in s, m/s, m/s^2, uniform from t = 0 (periodic)")],
            field(|m| m.wind_file);
        LINE_LENGTH = 20, "mooring.line_length", Real, Parameter, Fixed,
            [unit("m", None),
             limits(line_length_bounds().min, line_length_bounds().max),
             describe("Unstretched mooring line length (paper 920 m, OC4 835.5 m)")],
            field(|m| m.params.mooring.line_length);
        LINEAR_DAMPING = 21, "platform.linear_damping", Real, Parameter, Fixed,
            [unit("N.s/m", None),
             limits(PlatformParams::LINEAR_DAMPING.min, PlatformParams::LINEAR_DAMPING.max),
             describe("Linear surge/sway damper of FOWFSim-Dyn")],
            field(|m| m.params.platform.linear_damping);
        INITIAL_ROTOR_SPEED = 23, "rotor.initial_rotor_speed", Real, Parameter, Fixed,
            [unit("rad/s", Some("rpm")),
             limits(RotorParams::INITIAL_ROTOR_SPEED.min, RotorParams::INITIAL_ROTOR_SPEED.max),
             describe("Rotor speed of every turbine at the start time (paper: rated, 12.1 rpm)")],
            field(|m| m.params.rotor.initial_rotor_speed);
        PLATFORM_FIXED = 22, "platform.fixed", Boolean, Parameter, Fixed,
            [describe("Hold every platform at its initial position")],
            field(|m| m.params.platform.fixed);
        WAKE_EXPANSION = 30, "wake.expansion_constant", Real, Parameter, Fixed,
            [unit("1", None),
             limits(WakeParams::EXPANSION_CONSTANT.min, WakeParams::EXPANSION_CONSTANT.max),
             describe("Diametral wake expansion constant k_D (k_t = k_D U_ref)")],
            field(|m| m.params.wake.expansion_constant);
        WAKE_REFERENCE_SPEED = 31, "wake.reference_speed", Real, Parameter, Fixed,
            [unit("m/s", None),
             limits(WakeParams::REFERENCE_SPEED.min, WakeParams::REFERENCE_SPEED.max),
             describe("U_ref in k_t = k_D U_ref (the mean wind speed)")],
            field(|m| m.params.wake.reference_speed);
        WAKE_SIGMA_SLOPE = 32, "wake.sigma_slope", Real, Parameter, Fixed,
            [unit("1", None), limits(WakeParams::SIGMA_SLOPE.min, WakeParams::SIGMA_SLOPE.max),
             describe("Gaussian width b = D (slope x/D + intercept)")],
            field(|m| m.params.wake.sigma_slope);
        WAKE_SIGMA_INTERCEPT = 33, "wake.sigma_intercept", Real, Parameter, Fixed,
            [unit("1", None),
             limits(WakeParams::SIGMA_INTERCEPT.min, WakeParams::SIGMA_INTERCEPT.max),
             describe("Gaussian width intercept")],
            field(|m| m.params.wake.sigma_intercept);
        WAKE_CENTRAL = 34, "wake.central_differences", Boolean, Parameter, Fixed,
            [describe("Central (true) or first-order upwind (false) advection stencil")],
            access(|m| m.params.wake.stencil == Stencil::Central,
                   |m, v| { m.params.wake.stencil = if v { Stencil::Central } else { Stencil::Upwind }; Ok(()) });
        WAKE_ROTOR_POINTS = 35, "wake.rotor_points", Integer, Parameter, Fixed,
            [limits(WakeParams::ROTOR_POINTS.min, WakeParams::ROTOR_POINTS.max),
             describe("Radial quadrature points of the rotor average (10 = FOWFSim-Dyn)")],
            field(|m| m.params.wake.rotor_points);
        WAKE_FOWFSIM_AVERAGE = 36, "wake.fowfsim_rotor_average", Boolean, Parameter, Fixed,
            [describe("Integrate the whole profile with the quadrature, as FOWFSim-Dyn (false: the deficit only)")],
            access(|m| m.params.wake.rotor_average == RotorAverage::FowfsimFullProfile,
                   |m, v| { m.params.wake.rotor_average = if v { RotorAverage::FowfsimFullProfile } else { RotorAverage::DeficitOnly }; Ok(()) });
        WAKE_CLAMP_CT = 37, "wake.clamp_ct", Boolean, Parameter, Fixed,
            [describe("Clamp Ct <= 1 in the rotor boundary condition")],
            field(|m| m.params.wake.clamp_ct);
        WAKE_BOUNDARY = 38, "wake.boundary_model", Integer, Parameter, Fixed,
            [limits(0.0, 1.0),
             describe("Rotor boundary condition: 0 Jimenez (FOWFSim-Dyn default), 1 Bastankhah")],
            access(|m| i32::from(m.params.wake.boundary == RotorBoundary::Bastankhah),
                   |m, v| { m.params.wake.boundary = if v == 1 { RotorBoundary::Bastankhah } else { RotorBoundary::Jimenez }; Ok(()) });
        WAKE_STEADY_INITIAL = 39, "wake.steady_initial", Boolean, Parameter, Fixed,
            [describe("Start from the analytic steady wakes (false: FOWFSim-Dyn free-stream start)")],
            access(|m| m.params.wake.initial == WakeInit::Steady,
                   |m, v| { m.params.wake.initial = if v { WakeInit::Steady } else { WakeInit::Freestream }; Ok(()) });
        WAKE_FREESTREAM_ACCEL = 40, "wake.freestream_acceleration", Boolean, Parameter, Fixed,
            [describe("Include dV/dt of the free stream in the wake equation (FOWFSim-Dyn: off)")],
            field(|m| m.params.wake.freestream_acceleration);
        WAKE_ADDED_MIXING = 41, "wake.added_mixing", Real, Parameter, Fixed,
            [unit("1", None), limits(WakeParams::ADDED_MIXING.min, WakeParams::ADDED_MIXING.max),
             describe("Wake-added mixing k_m: a wake's width slope is slope (1 + k_m deficit of the shedding turbine's inflow); 0 = FOWFSim-Dyn")],
            field(|m| m.params.wake.added_mixing);
        WAKE_INITIAL_DIAMETER = 42, "wake.initial_diameter_factor", Real, Parameter, Fixed,
            [unit("1", None),
             limits(WakeParams::INITIAL_DIAMETER_FACTOR.min, WakeParams::INITIAL_DIAMETER_FACTOR.max),
             describe("Initial wake diameter / D (near-wake expansion; the momentum deficit scales with its square); 1 = FOWFSim-Dyn")],
            field(|m| m.params.wake.initial_diameter_factor);
        WAKE_SUPERPOSITION = 43, "wake.superposition", Integer, Parameter, Fixed,
            [limits(0.0, 2.0),
             describe("Combination of the wakes at a rotor: 0 root sum of squares (eq 4, FOWFSim-Dyn), 1 linear sum, 2 largest deficit")],
            access(|m| m.params.wake.superposition.code(),
                   |m, v| { m.params.wake.superposition = Superposition::from_code(v).ok_or_else(|| ModelError::error(format!("wake.superposition = {v} outside [0, 2]")))?; Ok(()) });
        MAX_STEP = 50, "solver.max_step", Real, Parameter, Fixed,
            [unit("s", None), limits(FarmParams::MAX_STEP.min, FarmParams::MAX_STEP.max),
             describe("Largest internal RK4 step")],
            field(|m| m.params.max_step);
        SNAPSHOT_TIME = 60, "snapshot.time", Real, Parameter, Fixed,
            [unit("s", None), limits(-1.0, 1e7),
             describe("Write the farm's velocity field to snapshot.file at the first step ending at or after this time (< 0: never; see snapshot.every)")],
            field(|m| m.snapshot.time);
        SNAPSHOT_FILE = 61, "snapshot.file", String, Parameter, Fixed,
            [describe("CSV file for the velocity snapshot (x, y, u, v); empty: none")],
            field(|m| m.snapshot.file);
        SNAPSHOT_SPACING = 62, "snapshot.spacing", Real, Parameter, Fixed,
            [unit("m", None), limits(1.0, 1000.0), describe("Grid spacing of the velocity snapshot")],
            field(|m| m.snapshot.spacing);
        SNAPSHOT_EVERY = 63, "snapshot.every", Real, Parameter, Fixed,
            [unit("s", None), limits(0.0, 1e7),
             describe("Repeat the snapshot every this many seconds after snapshot.time (0: once); '{t}' in snapshot.file becomes each snapshot's time in whole seconds")],
            field(|m| m.snapshot.every);
    }
    indexed(stride = 1000, count = |m| m.controls.len(), prefix = "turbine[{}].") {
        T_AXIAL_INDUCTION = 1, "axial_induction", Real, Input, Continuous,
            [limits(Controls::AXIAL_INDUCTION.min, Controls::AXIAL_INDUCTION.max),
             describe("Axial induction factor (actuation_mode 0)")],
            field(|m, i| m.controls[i].axial_induction);
        T_PITCH = 2, "pitch", Real, Input, Continuous,
            [unit("rad", Some("deg")), limits(Controls::PITCH.min, Controls::PITCH.max),
             describe("Collective blade pitch, + toward feather (actuation_mode 1)")],
            field(|m, i| m.controls[i].pitch);
        T_TORQUE = 3, "generator_torque", Real, Input, Continuous,
            [unit("N.m", Some("kN.m")),
             limits(Controls::GENERATOR_TORQUE.min, Controls::GENERATOR_TORQUE.max),
             describe("Generator torque on the high-speed shaft (actuation_mode 1)")],
            field(|m, i| m.controls[i].generator_torque);
        T_YAW = 4, "yaw", Real, Input, Continuous,
            [unit("rad", Some("deg")), limits(Controls::YAW.min, Controls::YAW.max),
             describe("Nacelle yaw from +x, positive toward +y")],
            field(|m, i| m.controls[i].yaw);
        T_INITIAL_X = 10, "initial_x", Real, Parameter, Fixed,
            [unit("m", None), limits(-POSITION_LIMIT, POSITION_LIMIT), describe("Initial platform x")],
            field(|m, i| m.sites[i].initial[0]);
        T_INITIAL_Y = 11, "initial_y", Real, Parameter, Fixed,
            [unit("m", None), limits(-POSITION_LIMIT, POSITION_LIMIT), describe("Initial platform y")],
            field(|m, i| m.sites[i].initial[1]);
        T_NEUTRAL_X = 12, "neutral_x", Real, Parameter, Fixed,
            [unit("m", None), limits(-POSITION_LIMIT, POSITION_LIMIT),
             describe("Neutral position x (centre of the anchor pattern)")],
            field(|m, i| m.sites[i].neutral[0]);
        T_NEUTRAL_Y = 13, "neutral_y", Real, Parameter, Fixed,
            [unit("m", None), limits(-POSITION_LIMIT, POSITION_LIMIT), describe("Neutral position y")],
            field(|m, i| m.sites[i].neutral[1]);
        T_X = 20, "x", Real, Output, Continuous,
            [unit("m", None), depends_on(vec![]), describe("Platform x (surge, downwind)")],
            get(|m, i| m.output(i).position[0]);
        T_Y = 21, "y", Real, Output, Continuous,
            [unit("m", None), depends_on(vec![]), describe("Platform y (sway)")],
            get(|m, i| m.output(i).position[1]);
        T_VX = 22, "vx", Real, Output, Continuous,
            [unit("m/s", None), depends_on(vec![]), describe("Platform velocity x")],
            get(|m, i| m.output(i).velocity[0]);
        T_VY = 23, "vy", Real, Output, Continuous,
            [unit("m/s", None), depends_on(vec![]), describe("Platform velocity y")],
            get(|m, i| m.output(i).velocity[1]);
        T_WIND_NORMAL = 24, "wind_normal", Real, Output, Continuous,
            [unit("m/s", None), depends_on(vec![]),
             describe("Rotor-normal relative wind V_perp = |V_rel| cos(yaw - theta_rel)")],
            get(|m, i| m.output(i).wind_normal);
        T_WIND_SPEED = 25, "wind_speed", Real, Output, Continuous,
            [unit("m/s", None), depends_on(vec![]), describe("Incident effective wind speed |V_i| (eq 4)")],
            get(|m, i| { let o = m.output(i); o.inflow[0].hypot(o.inflow[1]) });
        T_ROTOR_SPEED = 26, "rotor_speed", Real, Output, Continuous,
            [unit("rad/s", Some("rpm")), depends_on(vec![]),
             describe("Rotor speed (0 in actuation_mode 0, which has no rotor dynamics)")],
            get(|m, i| m.output(i).rotor_speed);
        T_GENERATOR_SPEED = 27, "generator_speed", Real, Output, Continuous,
            [unit("rad/s", Some("rpm")), depends_on(vec![]),
             describe("Generator speed (gearbox 97; 0 in actuation_mode 0)")],
            get(|m, i| m.output(i).generator_speed);
        T_THRUST = 28, "thrust", Real, Output, Continuous,
            [unit("N", Some("kN")), depends_on(vec![]), describe("Thrust magnitude (eq 6)")],
            get(|m, i| { let o = m.output(i); o.thrust[0].hypot(o.thrust[1]) });
        T_POWER = 29, "power", Real, Output, Continuous,
            [unit("W", Some("MW")), depends_on(vec![]),
             describe("Power: eq 10 in actuation_mode 1; aerodynamic, uncapped, in mode 0")],
            get(|m, i| m.output(i).power);
        T_CT = 30, "ct", Real, Output, Continuous,
            [depends_on(vec![]), describe("Thrust coefficient")],
            get(|m, i| m.output(i).ct);
        T_CP = 31, "cp", Real, Output, Continuous,
            [depends_on(vec![]), describe("Power coefficient")],
            get(|m, i| m.output(i).cp);
        T_RELATIVE_YAW = 32, "relative_yaw", Real, Output, Continuous,
            [unit("rad", Some("deg")), depends_on(vec![]), describe("Yaw relative to the relative wind")],
            get(|m, i| m.output(i).relative_yaw);
        T_INFLOW_U = 33, "inflow_u", Real, Output, Continuous,
            [unit("m/s", None), depends_on(vec![]), describe("Incident effective wind, x component")],
            get(|m, i| m.output(i).inflow[0]);
        T_INFLOW_V = 34, "inflow_v", Real, Output, Continuous,
            [unit("m/s", None), depends_on(vec![]), describe("Incident effective wind, y component")],
            get(|m, i| m.output(i).inflow[1]);
        T_TIP_SPEED_RATIO = 35, "tip_speed_ratio", Real, Output, Continuous,
            [unit("1", None), depends_on(vec![]), describe("Tip-speed ratio lambda = w_r R / V_perp (rotor mode)")],
            get(|m, i| m.output(i).tip_speed_ratio);
        T_WIND_DIRECTION = 36, "wind_direction", Real, Output, Continuous,
            [unit("rad", Some("deg")), depends_on(vec![]),
             describe("Direction of the incident effective wind from the x axis, atan2(V_y, V_x) (a nacelle vane's reading plus the yaw)")],
            get(|m, i| { let o = m.output(i); o.inflow[1].atan2(o.inflow[0]) });
    }
}

/// The line-length range of the default mooring geometry.
fn line_length_bounds() -> plant_model::Bounds {
    plant_model::mooring::MooringParams::default().line_length_bounds()
}

/// The variable table of a plant FMU, with start values from `plant` (a default instance).
pub fn table(plant: &Plant) -> VarTable {
    let mut units = standard_units();
    units.push(fmi2::UnitDef {
        name: "1",
        base: [0; 8],
        display: vec![],
    });
    let n = plant.controls.len();
    VarTable {
        model_name: "plant".into(),
        model_identifier: MODEL_IDENTIFIER.into(),
        description: format!(
            "FOWFSim-Dyn floating offshore wind farm plant ({n} turbine{}): dynamic wakes, surge/sway platforms on catenary moorings, NREL 5-MW rotors",
            if n == 1 { "" } else { "s" }
        ),
        version: env!("CARGO_PKG_VERSION").into(),
        variables: plant.variable_specs(),
        units,
        log_categories: standard_log_categories(),
        default_experiment: Some(DefaultExperiment {
            start_time: 0.0,
            stop_time: 3600.0,
            step_size: 4.0,
            tolerance: None,
        }),
        can_get_and_set_fmu_state: true,
    }
}

/// The variable table of a plant FMU for `layout` (no resources: built-in tables).
pub fn variables(layout: &plant_model::Layout) -> VarTable {
    table(&Plant::new(layout))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wind_source;
    use plant_model::Layout;

    #[test]
    fn the_table_is_consistent_for_several_layouts() {
        for l in [
            Layout::paper_1x3(),
            Layout::grid(&plant_model::GridLayout {
                rows: 10,
                columns: 10,
                spacing_x: 882.0,
                spacing_y: 882.0,
                initial_offset_x: 0.0,
                initial_offset_y: 0.0,
            })
            .unwrap(),
        ] {
            let t = variables(&l);
            t.check().unwrap_or_else(|p| panic!("{p:#?}"));
            let de = t.default_experiment.unwrap();
            assert!(
                (de.stop_time - de.start_time) / de.step_size <= 1000.0,
                "fmpy's 1000-step rule"
            );
        }
    }

    /// Through the `CoSimModel` methods the runtime calls, so a type the adapter does not
    /// forward to the table fails here, not at run time.
    #[test]
    fn every_variable_answers_its_getter_and_parameters_their_setter() {
        let mut p = Plant::new(&Layout::paper_1x3());
        let t = table(&p);
        fmi2_export::check_table_access(&mut p, &t).unwrap_or_else(|f| panic!("{f:#?}"));
        // A value reference of no variable is refused by name of its type.
        assert!(p.var_get_real(999).is_err());
        assert!(p.var_get_real(vr::WIND_SOURCE).is_err());
    }

    #[test]
    fn start_values_are_the_library_defaults() {
        let t = variables(&Layout::paper_1x3());
        let start = |n: &str| t.by_name(n).unwrap().start_as_f64().unwrap();
        let d = FarmParams::default();
        assert_eq!(start("mooring.line_length"), d.mooring.line_length);
        assert_eq!(
            start("mooring.line_length"),
            plant_model::reference::LINE_LENGTH
        );
        assert_eq!(start("solver.max_step"), d.max_step());
        assert_eq!(start("wind.mean_u"), VonKarmanParams::default().mean_u);
        assert_eq!(
            start("turbine[1].generator_torque"),
            plant_model::TurbineType::nrel_5mw_oc4().rated_generator_torque()
        );
        assert_eq!(start("wind.source"), f64::from(wind_source::VON_KARMAN));
    }
}
