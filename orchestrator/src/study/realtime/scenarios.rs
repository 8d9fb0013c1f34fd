//! The cases of the study (the changes of the wind, the scenarios, the farms) and the
//! `scenario.toml` of each run.

use super::RealtimeOptions;
use crate::presets::Preset;
use crate::reproduce::scenario::{RunSpec, TurbineSetup, WindSpec, scenario, scenario_text};
use crate::scenario::{ConnectionSection, FmuSection, InstanceSection, Value, spanned};
use crate::study::StudyError;
use plant_model::Layout;
use plotters::style::RGBColor;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// A change of the mean wind.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Change {
    /// The direction turns by this much \[rad] (positive toward +y).
    Turn(f64),
    /// The speed falls (or rises) to this \[m/s].
    Speed(f64),
}

impl Change {
    /// Its name in folders and tables.
    pub fn name(self) -> String {
        match self {
            Change::Turn(d) => format!("turn{:+.0}deg", d.to_degrees()),
            Change::Speed(v) => format!("speed_to_{v:.0}ms"),
        }
    }

    /// In words.
    pub fn text(self, mean: f64) -> String {
        match self {
            Change::Turn(d) => format!("turn by {:+.0} deg at {mean} m/s", d.to_degrees()),
            Change::Speed(v) => format!("speed {mean} -> {v} m/s"),
        }
    }
}

/// The scenarios of the paper.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RealtimeScenario {
    /// Scenario 1: the most wind (objective 0), rated power targets.
    MaxWind,
    /// Scenario 2: the farm demand \[W] with the least yaw (objective 2).
    Demand(f64),
}

impl RealtimeScenario {
    /// Its name in folders and tables.
    pub fn name(self) -> &'static str {
        match self {
            RealtimeScenario::MaxWind => "s1",
            RealtimeScenario::Demand(_) => "s2",
        }
    }

    fn objective(self) -> i64 {
        match self {
            RealtimeScenario::MaxWind => 0,
            RealtimeScenario::Demand(_) => 2,
        }
    }

    /// The demand \[W], in scenario 2.
    pub fn demand(self) -> Option<f64> {
        match self {
            RealtimeScenario::MaxWind => None,
            RealtimeScenario::Demand(d) => Some(d),
        }
    }
}

/// The three farms compared.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Farm {
    /// Unyawed throughout; the power targets follow the estimated wind.
    Static,
    /// The start-up layout (the paper's one-shot wind farm controller) held for the run.
    OneShot,
    /// Re-optimised as the wind changes.
    Reoptimising,
}

impl Farm {
    /// In the order they run and are tabled.
    pub const ALL: [Farm; 3] = [Farm::Static, Farm::OneShot, Farm::Reoptimising];

    /// Its name in folders and tables.
    pub fn name(self) -> &'static str {
        match self {
            Farm::Static => "static",
            Farm::OneShot => "one-shot",
            Farm::Reoptimising => "re-optimising",
        }
    }

    fn parameters(self) -> [(&'static str, bool); 2] {
        match self {
            Farm::Static => [("reposition", false), ("reoptimise", true)],
            Farm::OneShot => [("reposition", true), ("reoptimise", false)],
            Farm::Reoptimising => [("reposition", true), ("reoptimise", true)],
        }
    }

    pub(super) fn color(self) -> RGBColor {
        match self {
            Farm::Static => RGBColor(120, 120, 120),
            Farm::OneShot => RGBColor(255, 127, 14),
            Farm::Reoptimising => RGBColor(31, 119, 180),
        }
    }
}

/// The farm controller's name in the scenarios.
const FARM: &str = "farm";

pub(super) fn run_name(seed: u32, change: Change, sc: RealtimeScenario, farm: Farm) -> String {
    format!("seed{seed}_{}_{}_{}", change.name(), sc.name(), farm.name())
}

/// The scenario of one run: the study's plant and turbine controllers of
/// [`crate::reproduce::scenario`], with the farm controller in the loop before them.
#[allow(clippy::too_many_arguments)]
pub(super) fn run_scenario_text(
    opts: &RealtimeOptions,
    preset: &Preset,
    layout: &Layout,
    fmus: &[PathBuf; 3],
    seed: u32,
    change: Change,
    sc: RealtimeScenario,
    farm: Farm,
    dir: &Path,
) -> Result<String, StudyError> {
    let n = layout.len();
    let wind = WindSpec::VonKarman {
        mean_u: opts.mean_wind,
        direction: 0.0,
        turbulence_intensity: opts.turbulence_intensity,
        length_scale: opts.length_scale,
        seed,
    };
    let before = opts.change_start() - 100.0;
    let spec = RunSpec {
        stop_time: opts.stop_time,
        wind: &wind,
        model: turbine_control::PredictionModelKind::Floating15,
        snapshot: (
            &dir.join("field_{t}.csv"),
            before,
            crate::study::snapshot_spacing(layout),
        ),
        threads: 1,
    };
    let setups: Vec<TurbineSetup> = layout
        .sites
        .iter()
        .map(|s| TurbineSetup {
            neutral: s.neutral,
            start: s.initial_position(),
            target: s.initial_position(),
            power: crate::reproduce::rated(),
            delay: 0.0,
        })
        .collect();
    let mut s = scenario(preset, &fmus[0], &fmus[1], &setups, &spec);
    let real = |v: f64| spanned(Value::Real(v));
    // The targets come from the farm controller.
    for inst in &mut s.instance {
        for v in ["target_x", "target_y", "power_target"] {
            inst.parameters.remove(v);
        }
    }
    let plant = s
        .instance
        .iter_mut()
        .find(|i| i.name.get_ref() == "plant")
        .expect("the study scenario has a plant");
    let (speed, direction) = match change {
        Change::Turn(d) => (opts.mean_wind, d),
        Change::Speed(v) => (v, 0.0),
    };
    for (k, v) in [
        ("wind.mean_source", spanned(Value::Int(1))),
        ("wind.change.start", real(opts.change_start())),
        ("wind.change.duration", real(opts.change_duration)),
        ("wind.change.speed", real(speed)),
        ("wind.change.direction", real(direction)),
        ("snapshot.every", real(opts.stop_time - 1.0 - before)),
    ] {
        plant.parameters.insert(k.to_string(), v);
    }
    let mut parameters =
        BTreeMap::from([("objective".to_string(), spanned(Value::Int(sc.objective())))]);
    if let RealtimeScenario::Demand(d) = sc {
        parameters.insert("demand".into(), real(d));
    }
    for (k, v) in farm.parameters() {
        parameters.insert(k.into(), spanned(Value::Bool(v)));
    }
    parameters.insert(
        "mooring.line_length".into(),
        real(preset.params.mooring.line_length),
    );
    // First in the Gauss-Seidel order: the controllers and the plant see its targets at t.
    s.instance.insert(
        0,
        InstanceSection {
            name: spanned(FARM.into()),
            fmu: spanned("farm_controller".into()),
            decimation: 1,
            parameters,
        },
    );
    s.fmu.push(FmuSection {
        name: spanned("farm_controller".into()),
        path: spanned(fmus[2].display().to_string()),
    });
    let each: Vec<i64> = (1..=n as i64).collect();
    let connect = |from: String, to: String| ConnectionSection {
        from: spanned(from),
        to: spanned(to),
        for_each: each.clone(),
        convert: None,
    };
    for v in ["x", "y", "wind_speed", "wind_direction"] {
        s.connection.push(connect(
            format!("plant.turbine[{{i}}].{v}"),
            format!("{FARM}.turbine[{{i}}].{v}"),
        ));
    }
    for v in ["target_x", "target_y", "power_target"] {
        s.connection.push(connect(
            format!("{FARM}.turbine[{{i}}].{v}"),
            format!("turbine_{{i}}.{v}"),
        ));
    }
    if let Some(rec) = s.record.as_mut() {
        for v in [
            "plant.wind.mean_speed",
            "plant.wind.mean_direction",
            "farm.reoptimisations",
            "farm.layout_choice",
            "farm.predicted_gain",
            "farm.estimate.speed",
            "farm.estimate.direction",
            "farm.turbine[{i}].target_x",
            "farm.turbine[{i}].target_y",
            "farm.turbine[{i}].power_target",
            "farm.turbine[{i}].model_correction",
        ] {
            rec.variables.push(spanned(v.to_string()));
        }
    }
    let header = format!(
        "Written by `orchestrator study --realtime`: {n} turbines, {} farm, scenario {}, {} \
         from t = {} s over {} s,\nVon Karman wind ({} m/s, TI {}, L = {} m, seed {seed}).",
        farm.name(),
        sc.name(),
        change.text(opts.mean_wind),
        opts.change_start(),
        opts.change_duration,
        opts.mean_wind,
        opts.turbulence_intensity,
        opts.length_scale,
    );
    scenario_text(&s, &header).map_err(|e| StudyError::Io {
        path: dir.join("scenario.toml"),
        source: std::io::Error::other(e.to_string()),
    })
}
