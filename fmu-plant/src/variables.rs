//! The plant FMU's variable table: the one source of truth for its interface.
//!
//! Value references: global variables below 1000; turbine `i` (1-based, as in the layout
//! file) uses `1000 i + offset`. Names are structured (`turbine[2].yaw`), units SI with
//! display units (deg, rpm, kN, kN.m, MW).

use fmi2::table::Unit;
use fmi2::table::{standard_log_categories, standard_units};
use fmi2::{Causality as C, DefaultExperiment, VarSpec, VarTable, Variability as V};
use plant_model::Layout;

/// `modelIdentifier` (binary name `plant.so`).
pub const MODEL_IDENTIFIER: &str = "plant";

/// Global value references.
pub mod vr {
    #![allow(missing_docs)]
    pub const FARM_POWER: u32 = 1;
    pub const WIND_U: u32 = 2;
    pub const WIND_V: u32 = 3;
    pub const WIND_IN_U: u32 = 4;
    pub const WIND_IN_V: u32 = 5;
    pub const TABLE_CLAMPS: u32 = 6;
    pub const ACTUATION_MODE: u32 = 10;
    pub const WIND_SOURCE: u32 = 11;
    pub const WIND_MEAN_U: u32 = 12;
    pub const WIND_MEAN_V: u32 = 13;
    pub const WIND_TI: u32 = 14;
    pub const WIND_LENGTH_SCALE: u32 = 15;
    pub const WIND_SEED: u32 = 16;
    pub const WIND_DURATION: u32 = 17;
    pub const WIND_SAMPLE_INTERVAL: u32 = 18;
    pub const LINE_LENGTH: u32 = 20;
    pub const LINEAR_DAMPING: u32 = 21;
    pub const PLATFORM_FIXED: u32 = 22;
    pub const WAKE_EXPANSION: u32 = 30;
    pub const WAKE_REFERENCE_SPEED: u32 = 31;
    pub const WAKE_SIGMA_SLOPE: u32 = 32;
    pub const WAKE_SIGMA_INTERCEPT: u32 = 33;
    pub const WAKE_CENTRAL: u32 = 34;
    pub const WAKE_ROTOR_POINTS: u32 = 35;
    pub const WAKE_FOWFSIM_AVERAGE: u32 = 36;
    pub const WAKE_CLAMP_CT: u32 = 37;
    pub const WAKE_BOUNDARY: u32 = 38;
    pub const WAKE_STEADY_INITIAL: u32 = 39;
    pub const WAKE_FREESTREAM_ACCEL: u32 = 40;
    pub const WAKE_ADDED_MIXING: u32 = 41;
    pub const WAKE_INITIAL_DIAMETER: u32 = 42;
    pub const MAX_STEP: u32 = 50;
    pub const SNAPSHOT_TIME: u32 = 60;
    pub const SNAPSHOT_FILE: u32 = 61;
    pub const SNAPSHOT_SPACING: u32 = 62;

    /// Stride between turbines.
    pub const TURBINE: u32 = 1000;
    pub const T_AXIAL_INDUCTION: u32 = 1;
    pub const T_PITCH: u32 = 2;
    pub const T_TORQUE: u32 = 3;
    pub const T_YAW: u32 = 4;
    pub const T_INITIAL_X: u32 = 10;
    pub const T_INITIAL_Y: u32 = 11;
    pub const T_NEUTRAL_X: u32 = 12;
    pub const T_NEUTRAL_Y: u32 = 13;
    pub const T_X: u32 = 20;
    pub const T_Y: u32 = 21;
    pub const T_VX: u32 = 22;
    pub const T_VY: u32 = 23;
    pub const T_WIND_NORMAL: u32 = 24;
    pub const T_WIND_SPEED: u32 = 25;
    pub const T_ROTOR_SPEED: u32 = 26;
    pub const T_GENERATOR_SPEED: u32 = 27;
    pub const T_THRUST: u32 = 28;
    pub const T_POWER: u32 = 29;
    pub const T_CT: u32 = 30;
    pub const T_CP: u32 = 31;
    pub const T_RELATIVE_YAW: u32 = 32;
    pub const T_INFLOW_U: u32 = 33;
    pub const T_INFLOW_V: u32 = 34;
}

/// Wind sources selectable by `wind.source`.
pub mod wind_source {
    /// Constant `wind.mean_u`, `wind.mean_v`.
    pub const CONSTANT: i32 = 0;
    /// Built-in seeded Von Karman generator.
    pub const VON_KARMAN: i32 = 1;
    /// The inputs `wind_in.u`, `wind_in.v`.
    pub const INPUTS: i32 = 2;
    /// The stored 1-h reference series `resources/wind_reference.csv`.
    pub const REFERENCE_SERIES: i32 = 3;
}

fn deg(x: f64) -> f64 {
    x.to_radians()
}

fn param(
    name: &str,
    vr: u32,
    start: f64,
    unit: &'static str,
    lo: f64,
    hi: f64,
    desc: &str,
) -> VarSpec {
    VarSpec::real_parameter(name, vr, start, Some((unit, None)), lo, hi, desc)
}

fn output(name: &str, vr: u32, unit: Unit, desc: &str) -> VarSpec {
    VarSpec::real(name, vr, C::Output, V::Continuous)
        .describe(desc)
        .depends_on(vec![])
        .with_unit(unit)
}

fn input(name: &str, vr: u32, start: f64, unit: Unit, lo: f64, hi: f64, desc: &str) -> VarSpec {
    VarSpec::real_input(name, vr, start, unit, desc).range(Some(lo), Some(hi))
}

/// Start value of the generator-torque input: rated torque 5 MW / (0.944 * 1173.7 rpm).
pub fn rated_torque() -> f64 {
    plant_model::Controls::default().generator_torque
}

/// The variable table of a plant FMU for `layout`.
pub fn variables(layout: &Layout) -> VarTable {
    let mut v = vec![
        output(
            "farm.power",
            vr::FARM_POWER,
            Some(("W", Some("MW"))),
            "Farm power, sum of turbine powers (eq 9)",
        ),
        output(
            "wind.u",
            vr::WIND_U,
            Some(("m/s", None)),
            "Free-stream wind, downwind component",
        ),
        output(
            "wind.v",
            vr::WIND_V,
            Some(("m/s", None)),
            "Free-stream wind, lateral component",
        ),
        input(
            "wind_in.u",
            vr::WIND_IN_U,
            14.0,
            Some(("m/s", None)),
            0.0,
            80.0,
            "Free-stream U when wind.source = 2 (inputs)",
        ),
        input(
            "wind_in.v",
            vr::WIND_IN_V,
            0.0,
            Some(("m/s", None)),
            -40.0,
            40.0,
            "Free-stream V when wind.source = 2 (inputs)",
        ),
        VarSpec::integer(
            "farm.table_clamps",
            vr::TABLE_CLAMPS,
            C::Output,
            V::Discrete,
        )
        .describe("Count of Cp/Ct lookups clamped to the table range (rotor mode)")
        .depends_on(vec![]),
        VarSpec::integer_parameter(
            "actuation_mode",
            vr::ACTUATION_MODE,
            0,
            0,
            1,
            "0: axial induction and yaw (FOWFSim-Dyn, default); 1: rotor (pitch, generator torque, yaw; Cp/Ct table)",
        ),
        VarSpec::integer_parameter(
            "wind.source",
            vr::WIND_SOURCE,
            wind_source::VON_KARMAN,
            0,
            3,
            "0: constant; 1: Von Karman generator (seeded); 2: inputs wind_in.u/v; 3: stored 1-h reference series",
        ),
        param(
            "wind.mean_u",
            vr::WIND_MEAN_U,
            14.0,
            "m/s",
            1.0,
            60.0,
            "Mean downwind wind speed",
        ),
        param(
            "wind.mean_v",
            vr::WIND_MEAN_V,
            0.0,
            "m/s",
            -20.0,
            20.0,
            "Mean lateral wind speed",
        ),
        param(
            "wind.turbulence_intensity",
            vr::WIND_TI,
            0.036,
            "1",
            0.0,
            0.5,
            "Turbulence intensity sigma/U (Von Karman, isotropic)",
        ),
        param(
            "wind.length_scale",
            vr::WIND_LENGTH_SCALE,
            170.0,
            "m",
            1.0,
            1e4,
            "Longitudinal integral length scale (Von Karman)",
        ),
        VarSpec::integer_parameter(
            "wind.seed",
            vr::WIND_SEED,
            1,
            0,
            i32::MAX,
            "Seed of the Von Karman phases (ChaCha8)",
        ),
        param(
            "wind.duration",
            vr::WIND_DURATION,
            3600.0,
            "s",
            10.0,
            86_400.0,
            "Period of the synthesised series (it repeats)",
        ),
        param(
            "wind.sample_interval",
            vr::WIND_SAMPLE_INTERVAL,
            0.5,
            "s",
            0.01,
            10.0,
            "Sample interval of the synthesised series",
        ),
        param(
            "mooring.line_length",
            vr::LINE_LENGTH,
            920.0,
            "m",
            187.0,
            3000.0,
            "Unstretched mooring line length (paper 920 m, OC4 835.5 m)",
        ),
        param(
            "platform.linear_damping",
            vr::LINEAR_DAMPING,
            1.0e6,
            "N.s/m",
            0.0,
            1e10,
            "Linear surge/sway damper of FOWFSim-Dyn",
        ),
        VarSpec::boolean_parameter(
            "platform.fixed",
            vr::PLATFORM_FIXED,
            false,
            "Hold every platform at its initial position",
        ),
        param(
            "wake.expansion_constant",
            vr::WAKE_EXPANSION,
            0.08,
            "1",
            1e-4,
            1.0,
            "Diametral wake expansion constant k_D (k_t = k_D U_ref)",
        ),
        param(
            "wake.reference_speed",
            vr::WAKE_REFERENCE_SPEED,
            14.0,
            "m/s",
            1.0,
            60.0,
            "U_ref in k_t = k_D U_ref (the mean wind speed)",
        ),
        param(
            "wake.sigma_slope",
            vr::WAKE_SIGMA_SLOPE,
            0.0250176061678923,
            "1",
            0.0,
            1.0,
            "Gaussian width b = D (slope x/D + intercept)",
        ),
        param(
            "wake.sigma_intercept",
            vr::WAKE_SIGMA_INTERCEPT,
            0.396350723166689,
            "1",
            0.01,
            5.0,
            "Gaussian width intercept",
        ),
        param(
            "wake.added_mixing",
            vr::WAKE_ADDED_MIXING,
            0.0,
            "1",
            0.0,
            50.0,
            "Wake-added mixing k_m: a wake's width slope is slope (1 + k_m deficit of the shedding turbine's inflow); 0 = FOWFSim-Dyn",
        ),
        param(
            "wake.initial_diameter_factor",
            vr::WAKE_INITIAL_DIAMETER,
            1.0,
            "1",
            0.5,
            3.0,
            "Initial wake diameter / D (near-wake expansion; the momentum deficit scales with its square); 1 = FOWFSim-Dyn",
        ),
        VarSpec::boolean_parameter(
            "wake.central_differences",
            vr::WAKE_CENTRAL,
            true,
            "Central (true) or first-order upwind (false) advection stencil",
        ),
        VarSpec::integer_parameter(
            "wake.rotor_points",
            vr::WAKE_ROTOR_POINTS,
            10,
            2,
            10_000,
            "Radial quadrature points of the rotor average (10 = FOWFSim-Dyn)",
        ),
        VarSpec::boolean_parameter(
            "wake.fowfsim_rotor_average",
            vr::WAKE_FOWFSIM_AVERAGE,
            false,
            "Integrate the whole profile with the quadrature, as FOWFSim-Dyn (false: the deficit only)",
        ),
        VarSpec::boolean_parameter(
            "wake.clamp_ct",
            vr::WAKE_CLAMP_CT,
            true,
            "Clamp Ct <= 1 in the rotor boundary condition",
        ),
        VarSpec::integer_parameter(
            "wake.boundary_model",
            vr::WAKE_BOUNDARY,
            0,
            0,
            1,
            "Rotor boundary condition: 0 Jimenez (FOWFSim-Dyn default), 1 Bastankhah",
        ),
        VarSpec::boolean_parameter(
            "wake.steady_initial",
            vr::WAKE_STEADY_INITIAL,
            true,
            "Start from the analytic steady wakes (false: FOWFSim-Dyn free-stream start)",
        ),
        VarSpec::boolean_parameter(
            "wake.freestream_acceleration",
            vr::WAKE_FREESTREAM_ACCEL,
            false,
            "Include dV/dt of the free stream in the wake equation (FOWFSim-Dyn: off)",
        ),
        param(
            "snapshot.time",
            vr::SNAPSHOT_TIME,
            -1.0,
            "s",
            -1.0,
            1e7,
            "Write the farm's velocity field to snapshot.file at the first step ending at or after this time (< 0: never)",
        ),
        VarSpec::string_parameter(
            "snapshot.file",
            vr::SNAPSHOT_FILE,
            "",
            "CSV file for the velocity snapshot (x, y, u, v); empty: none",
        ),
        param(
            "snapshot.spacing",
            vr::SNAPSHOT_SPACING,
            10.0,
            "m",
            1.0,
            1000.0,
            "Grid spacing of the velocity snapshot",
        ),
        param(
            "solver.max_step",
            vr::MAX_STEP,
            0.5,
            "s",
            0.001,
            2.0,
            "Largest internal RK4 step",
        ),
    ];
    let ang = Some(("rad", Some("deg")));
    for (k, site) in layout.sites.iter().enumerate() {
        let i = k + 1;
        let b = vr::TURBINE * i as u32;
        let n = |s: &str| format!("turbine[{i}].{s}");
        let init = site.initial_position();
        v.push(input(
            &n("axial_induction"),
            b + vr::T_AXIAL_INDUCTION,
            0.3,
            None,
            0.0,
            0.5,
            "Axial induction factor (actuation_mode 0)",
        ));
        v.push(input(
            &n("pitch"),
            b + vr::T_PITCH,
            deg(-7.358),
            ang,
            deg(-30.0),
            deg(30.0),
            "Collective blade pitch, + toward feather (actuation_mode 1)",
        ));
        v.push(input(
            &n("generator_torque"),
            b + vr::T_TORQUE,
            rated_torque(),
            Some(("N.m", Some("kN.m"))),
            0.0,
            2.0e5,
            "Generator torque on the high-speed shaft (actuation_mode 1)",
        ));
        v.push(input(
            &n("yaw"),
            b + vr::T_YAW,
            0.0,
            ang,
            deg(-90.0),
            deg(90.0),
            "Nacelle yaw from +x, positive toward +y",
        ));
        v.push(param(
            &n("initial_x"),
            b + vr::T_INITIAL_X,
            init[0],
            "m",
            -1e6,
            1e6,
            "Initial platform x",
        ));
        v.push(param(
            &n("initial_y"),
            b + vr::T_INITIAL_Y,
            init[1],
            "m",
            -1e6,
            1e6,
            "Initial platform y",
        ));
        v.push(param(
            &n("neutral_x"),
            b + vr::T_NEUTRAL_X,
            site.neutral[0],
            "m",
            -1e6,
            1e6,
            "Neutral position x (centre of the anchor pattern)",
        ));
        v.push(param(
            &n("neutral_y"),
            b + vr::T_NEUTRAL_Y,
            site.neutral[1],
            "m",
            -1e6,
            1e6,
            "Neutral position y",
        ));
        v.push(output(
            &n("x"),
            b + vr::T_X,
            Some(("m", None)),
            "Platform x (surge, downwind)",
        ));
        v.push(output(
            &n("y"),
            b + vr::T_Y,
            Some(("m", None)),
            "Platform y (sway)",
        ));
        v.push(output(
            &n("vx"),
            b + vr::T_VX,
            Some(("m/s", None)),
            "Platform velocity x",
        ));
        v.push(output(
            &n("vy"),
            b + vr::T_VY,
            Some(("m/s", None)),
            "Platform velocity y",
        ));
        v.push(output(
            &n("wind_normal"),
            b + vr::T_WIND_NORMAL,
            Some(("m/s", None)),
            "Rotor-normal relative wind V_perp = |V_rel| cos(yaw - theta_rel)",
        ));
        v.push(output(
            &n("wind_speed"),
            b + vr::T_WIND_SPEED,
            Some(("m/s", None)),
            "Incident effective wind speed |V_i| (eq 4)",
        ));
        v.push(output(
            &n("rotor_speed"),
            b + vr::T_ROTOR_SPEED,
            Some(("rad/s", Some("rpm"))),
            "Rotor speed (0 in actuation_mode 0, which has no rotor dynamics)",
        ));
        v.push(output(
            &n("generator_speed"),
            b + vr::T_GENERATOR_SPEED,
            Some(("rad/s", Some("rpm"))),
            "Generator speed (gearbox 97; 0 in actuation_mode 0)",
        ));
        v.push(output(
            &n("thrust"),
            b + vr::T_THRUST,
            Some(("N", Some("kN"))),
            "Thrust magnitude (eq 6)",
        ));
        v.push(output(
            &n("power"),
            b + vr::T_POWER,
            Some(("W", Some("MW"))),
            "Power: eq 10 in actuation_mode 1; aerodynamic, uncapped, in mode 0",
        ));
        v.push(output(&n("ct"), b + vr::T_CT, None, "Thrust coefficient"));
        v.push(output(&n("cp"), b + vr::T_CP, None, "Power coefficient"));
        v.push(output(
            &n("relative_yaw"),
            b + vr::T_RELATIVE_YAW,
            ang,
            "Yaw relative to the relative wind",
        ));
        v.push(output(
            &n("inflow_u"),
            b + vr::T_INFLOW_U,
            Some(("m/s", None)),
            "Incident effective wind, x component",
        ));
        v.push(output(
            &n("inflow_v"),
            b + vr::T_INFLOW_V,
            Some(("m/s", None)),
            "Incident effective wind, y component",
        ));
    }
    let mut units = standard_units();
    units.push(fmi2::UnitDef {
        name: "1",
        base: [0; 8],
        display: vec![],
    });
    VarTable {
        model_name: "plant".into(),
        model_identifier: MODEL_IDENTIFIER.into(),
        description: format!(
            "FOWFSim-Dyn floating offshore wind farm plant ({} turbine{}): dynamic wakes, surge/sway platforms on catenary moorings, NREL 5-MW rotors",
            layout.len(),
            if layout.len() == 1 { "" } else { "s" }
        ),
        version: env!("CARGO_PKG_VERSION").into(),
        variables: v,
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

#[cfg(test)]
mod tests {
    use super::*;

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
}
