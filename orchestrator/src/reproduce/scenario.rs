//! The scenario of one run of a study (the paper's or a user's farm), written as its
//! `scenario.toml` through `Serialize` and `toml` (so every run can be repeated with
//! `orchestrator run`).

use super::{LENGTH_SCALE, MEAN_WIND, Options, TURBULENCE_INTENSITY};
use crate::presets::Preset;
use crate::scenario::{
    Algorithm, FmuSection, InstanceSection, RecordSection, RunSection, Scenario, Value, spanned,
};
use std::collections::BTreeMap;
use std::path::Path;

/// Controller settings of one turbine in one run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TurbineSetup {
    /// Neutral position (centre of the anchor pattern) \[m].
    pub neutral: [f64; 2],
    /// Where the platform starts \[m].
    pub start: [f64; 2],
    /// Target position \[m].
    pub target: [f64; 2],
    /// Power target \[W].
    pub power: f64,
    /// Start delay \[s].
    pub delay: f64,
}

/// The free stream of a run.
#[derive(Debug, Clone, PartialEq)]
pub enum WindSpec {
    /// The plant's seeded Von Karman generator (`wind.source = 1`).
    VonKarman {
        /// Mean downwind speed U [m/s].
        mean_u: f64,
        /// Mean direction from the x axis \[rad] (cross-wind `U tan(direction)`).
        direction: f64,
        /// Turbulence intensity.
        turbulence_intensity: f64,
        /// Length scale \[m].
        length_scale: f64,
        /// Seed of the phases.
        seed: u32,
    },
    /// A CSV series read by the plant (`wind.source = 4`, `wind.file`).
    File {
        /// The series (absolute).
        path: std::path::PathBuf,
    },
}

impl WindSpec {
    /// The paper's free stream: 14 m/s along the row, TI 0.036, L = 170 m.
    pub fn paper(seed: u32) -> Self {
        WindSpec::VonKarman {
            mean_u: MEAN_WIND,
            direction: 0.0,
            turbulence_intensity: TURBULENCE_INTENSITY,
            length_scale: LENGTH_SCALE,
            seed,
        }
    }
}

/// What a run needs besides its turbines.
#[derive(Debug, Clone)]
pub struct RunSpec<'a> {
    /// Simulated time \[s].
    pub stop_time: f64,
    /// The free stream.
    pub wind: &'a WindSpec,
    /// The controllers' prediction model.
    pub model: turbine_control::PredictionModelKind,
    /// The plant's velocity snapshot: file, time \[s] and grid spacing \[m].
    pub snapshot: (&'a Path, f64, f64),
    /// Worker threads of the run.
    pub threads: usize,
}

/// The scenario of one run (written next to its results by [`scenario_text`], so every run
/// can be repeated with `orchestrator run`).
pub fn scenario(
    preset: &Preset,
    plant: &Path,
    controller: &Path,
    turbines: &[TurbineSetup],
    spec: &RunSpec<'_>,
) -> Scenario {
    let model = spec.model;
    let each: Vec<i64> = (1..=turbines.len() as i64).collect();
    let real = |v: f64| spanned(Value::Real(v));
    let mut instance: Vec<InstanceSection> = turbines
        .iter()
        .enumerate()
        .map(|(i, t)| {
            let mut parameters = BTreeMap::from([
                ("neutral_x".to_string(), real(t.neutral[0])),
                ("neutral_y".to_string(), real(t.neutral[1])),
                ("start_delay".to_string(), real(t.delay)),
                ("target_x".to_string(), real(t.target[0])),
                ("target_y".to_string(), real(t.target[1])),
                ("power_target".to_string(), real(t.power)),
                (
                    "model".to_string(),
                    spanned(Value::Int(i64::from(
                        model == turbine_control::PredictionModelKind::Floating15,
                    ))),
                ),
            ]);
            // The parameters shared with the plant, from the same values as the plant's.
            for (name, v) in preset.controller_parameters() {
                parameters.insert(name.to_string(), real(v));
            }
            InstanceSection {
                name: spanned(format!("turbine_{}", i + 1)),
                fmu: spanned("controller".to_string()),
                decimation: 1,
                parameters,
            }
        })
        .collect();
    let mut plant_params: BTreeMap<String, toml::Spanned<Value>> = match spec.wind {
        WindSpec::VonKarman {
            mean_u,
            direction,
            turbulence_intensity,
            length_scale,
            seed,
        } => BTreeMap::from([
            ("wind.source".to_string(), spanned(Value::Int(1))),
            ("wind.mean_u".to_string(), real(*mean_u)),
            ("wind.mean_v".to_string(), real(mean_u * direction.tan())),
            (
                "wind.turbulence_intensity".to_string(),
                real(*turbulence_intensity),
            ),
            ("wind.length_scale".to_string(), real(*length_scale)),
            (
                "wind.seed".to_string(),
                spanned(Value::Int(i64::from(*seed))),
            ),
            (
                "wind.duration".to_string(),
                real(spec.stop_time.max(3600.0)),
            ),
        ]),
        WindSpec::File { path } => BTreeMap::from([
            ("wind.source".to_string(), spanned(Value::Int(4))),
            (
                "wind.file".to_string(),
                spanned(Value::Str(path.display().to_string())),
            ),
        ]),
    };
    plant_params.insert("actuation_mode".to_string(), spanned(Value::Int(1)));
    plant_params.insert("snapshot.time".to_string(), real(spec.snapshot.1));
    plant_params.insert(
        "snapshot.file".to_string(),
        spanned(Value::Str(spec.snapshot.0.display().to_string())),
    );
    plant_params.insert("snapshot.spacing".to_string(), real(spec.snapshot.2));
    for (k, v) in preset.plant_parameters() {
        plant_params.insert(k.to_string(), real(v));
    }
    for (i, t) in turbines.iter().enumerate() {
        plant_params.insert(format!("turbine[{}].initial_x", i + 1), real(t.start[0]));
        plant_params.insert(format!("turbine[{}].initial_y", i + 1), real(t.start[1]));
    }
    instance.push(InstanceSection {
        name: spanned("plant".to_string()),
        fmu: spanned("plant".to_string()),
        decimation: 1,
        parameters: plant_params,
    });
    let connection = crate::farm::connections(turbines.len());
    let variables = [
        "plant.farm.power",
        "plant.wind.u",
        "plant.turbine[{i}].x",
        "plant.turbine[{i}].y",
        "plant.turbine[{i}].power",
        "plant.turbine[{i}].wind_speed",
        "plant.turbine[{i}].wind_normal",
        "plant.turbine[{i}].generator_speed",
        "turbine_{i}.pitch",
        "turbine_{i}.yaw",
        "turbine_{i}.generator_torque",
        "turbine_{i}.fallback_count",
        "turbine_{i}.target_y_used",
        "turbine_{i}.target_y_requested",
    ];
    let fmu = |name: &str, path: &Path| FmuSection {
        name: spanned(name.to_string()),
        path: spanned(path.display().to_string()),
    };
    Scenario {
        run: RunSection {
            start_time: 0.0,
            stop_time: spec.stop_time,
            step: 1.0,
            algorithm: Algorithm::GaussSeidel,
            threads: spec.threads,
            round_events: false,
        },
        fmu: vec![fmu("plant", plant), fmu("controller", controller)],
        instance,
        connection,
        event: Vec::new(),
        input: Vec::new(),
        record: Some(RecordSection {
            interval: Some(1.0),
            variables: variables.iter().map(|v| spanned(v.to_string())).collect(),
            for_each: each.clone(),
        }),
    }
}

/// The text of a run's `scenario.toml`: `header` (comment lines saying where it comes from),
/// then the scenario.
pub fn scenario_text(scenario: &Scenario, header: &str) -> Result<String, toml::ser::Error> {
    let mut text = String::new();
    for line in header.lines() {
        text.push_str("# ");
        text.push_str(line);
        text.push('\n');
    }
    text.push('\n');
    text.push_str(&toml::to_string(scenario)?);
    Ok(text)
}

/// The header of a reproduction run's `scenario.toml`.
pub fn reproduce_header(preset: &Preset, opts: &Options) -> String {
    format!(
        "Written by `orchestrator reproduce` (preset '{}'): the paper's 1x3 farm, rotor mode,\n\
         Von Karman wind ({MEAN_WIND} m/s, TI {TURBULENCE_INTENSITY}, L = {LENGTH_SCALE} m, seed {}), one\n\
         controller FMU per turbine.",
        preset.name, opts.seed
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reproduce::DELAY_T3;
    use crate::reproduce::SNAPSHOT_SPACING;
    use plant_model::reference::INITIAL_SURGE_OFFSET;
    use std::path::PathBuf;

    #[test]
    fn a_written_scenario_reads_back_as_the_same_scenario() {
        written_scenario_round_trip(plant_model::reference::LINE_LENGTH);
    }

    #[test]
    fn a_changed_line_length_reaches_the_plant_and_every_controller() {
        let back = written_scenario_round_trip(880.0);
        for inst in &back.instance {
            assert_eq!(
                inst.parameters["mooring.line_length"].get_ref(),
                &Value::Real(880.0),
                "{}",
                inst.name.get_ref()
            );
        }
    }

    /// Writes the scenario of a `fowfsim` preset with this line length, reads it back, checks
    /// it is the same and that the shared parameters are set alike on every instance.
    fn written_scenario_round_trip(line_length: f64) -> crate::scenario::Scenario {
        let preset = Preset::resolve("fowfsim", line_length).unwrap();
        let opts = Options {
            out: PathBuf::from("out"),
            fmu_dir: PathBuf::from("fmu"),
            presets: vec!["fowfsim".into()],
            stop_time: 3600.0,
            seed: 7,
            models: vec![turbine_control::PredictionModelKind::Floating15],
        };
        let turbines: Vec<TurbineSetup> = (0..3)
            .map(|i| TurbineSetup {
                neutral: [882.0 * i as f64, 0.0],
                start: [882.0 * i as f64 + INITIAL_SURGE_OFFSET, 0.0],
                target: [
                    882.0 * i as f64 + INITIAL_SURGE_OFFSET,
                    0.1 + 72.123_456_789_012_34 * i as f64,
                ],
                power: 4.987_654_321e6,
                delay: if i == 2 { DELAY_T3 } else { 0.0 },
            })
            .collect();
        let wind = WindSpec::paper(opts.seed);
        let spec = RunSpec {
            stop_time: opts.stop_time,
            wind: &wind,
            model: turbine_control::PredictionModelKind::Floating15,
            snapshot: (Path::new("/out/field.csv"), 3500.0, SNAPSHOT_SPACING),
            threads: 1,
        };
        let sc = scenario(
            &preset,
            Path::new("/fmu/plant.fmu"),
            Path::new("/fmu/controller \"x\".fmu"),
            &turbines,
            &spec,
        );
        let text = scenario_text(&sc, &reproduce_header(&preset, &opts)).unwrap();
        assert!(text.starts_with("# Written by `orchestrator reproduce` (preset 'fowfsim')"));
        let back = crate::farm::parse_scenario(Path::new("s.toml"), text).unwrap();
        assert_eq!(back.scenario, sc);
        // Exact numbers: the same bits as the set-points.
        let t2 = &back.scenario.instance[1].parameters["target_y"];
        assert_eq!(t2.get_ref(), &Value::Real(0.1 + 72.123_456_789_012_34));
        assert_eq!(back.scenario.instance[3].name.get_ref(), "plant");
        // Every shared parameter is set on the plant and on each controller, from one value.
        let plant = &back.scenario.instance[3].parameters;
        for name in crate::presets::SHARED_PARAMETERS {
            let v = plant[name].get_ref();
            for c in &back.scenario.instance[..3] {
                assert_eq!(c.parameters[name].get_ref(), v);
            }
        }
        back.scenario
    }
}
