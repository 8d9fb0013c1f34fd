//! The engine's public API in one run: a two-FMU system (the plant FMU and the turbine
//! controller FMU, three controller instances) built in code, with no scenario file, and an
//! observer of our own that records the farm power every 10 s.
//!
//! `cargo run --release -p cosim --example two_fmus [PLANT.fmu CONTROLLER.fmu]` (default: the
//! packaged FMUs under `target/fmu/`, made by `cargo xtask package all`).
#![forbid(unsafe_code)]

use cosim::master::{Bus, Execution, Observer, Plan};
use cosim::scenario::{
    Algorithm, ConnectionSection, FmuSection, InstanceSection, RunSection, Scenario, ScenarioFile,
    Value, spanned,
};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Records one bus slot every `every` seconds.
struct EveryTenSeconds {
    slot: usize,
    every: f64,
    rows: Vec<(f64, f64)>,
}

impl Observer for EveryTenSeconds {
    fn observe(&mut self, _tick: u64, t: f64, bus: Bus<'_>) -> std::io::Result<()> {
        let k = t / self.every;
        if (k - k.round()).abs() < 1e-9 {
            self.rows.push((t, bus.values[self.slot]));
        }
        Ok(())
    }

    fn finish(&mut self, _t: f64, _completed: bool) -> std::io::Result<()> {
        Ok(())
    }
}

fn parameters(values: &[(&str, Value)]) -> BTreeMap<String, toml::Spanned<Value>> {
    values
        .iter()
        .map(|(k, v)| (k.to_string(), spanned(v.clone())))
        .collect()
}

fn connection(from: &str, to: &str) -> ConnectionSection {
    ConnectionSection {
        from: spanned(from.into()),
        to: spanned(to.into()),
        for_each: vec![1, 2, 3],
        convert: None,
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let mut args = std::env::args().skip(1);
    let plant = args
        .next()
        .map_or_else(|| root.join("target/fmu/plant.fmu"), PathBuf::from);
    let controller = args
        .next()
        .map_or_else(|| root.join("target/fmu/controller.fmu"), PathBuf::from);
    let fmu = |name: &str, path: &Path| FmuSection {
        name: spanned(name.into()),
        path: spanned(path.display().to_string()),
    };
    // The paper's 1x3 row (882 m apart), each platform asked to move 40 m across the wind.
    let mut instance: Vec<InstanceSection> = [0.0, 882.0, 1764.0]
        .iter()
        .enumerate()
        .map(|(i, x)| InstanceSection {
            name: spanned(format!("turbine_{}", i + 1)),
            fmu: spanned("controller".into()),
            decimation: 1,
            parameters: parameters(&[
                ("neutral_x", Value::Real(*x)),
                ("target_x", Value::Real(*x)),
                ("target_y", Value::Real(if i == 1 { -40.0 } else { 40.0 })),
                ("mooring.line_length", Value::Real(920.0)),
            ]),
        })
        .collect();
    instance.push(InstanceSection {
        name: spanned("plant".into()),
        fmu: spanned("plant".into()),
        decimation: 1,
        parameters: parameters(&[
            ("actuation_mode", Value::Int(1)),
            ("wind.source", Value::Int(3)),
            ("mooring.line_length", Value::Real(920.0)),
        ]),
    });
    let mut connection_list: Vec<ConnectionSection> = [
        "x",
        "y",
        "vx",
        "vy",
        "rotor_speed",
        "generator_speed",
        "wind_speed",
        "wind_direction",
    ]
    .iter()
    .map(|v| {
        connection(
            &format!("plant.turbine[{{i}}].{v}"),
            &format!("turbine_{{i}}.{v}"),
        )
    })
    .collect();
    for v in ["pitch", "generator_torque", "yaw"] {
        connection_list.push(connection(
            &format!("turbine_{{i}}.{v}"),
            &format!("plant.turbine[{{i}}].{v}"),
        ));
    }
    let scenario = Scenario {
        run: RunSection {
            start_time: 0.0,
            stop_time: 300.0,
            step: 1.0,
            // Controllers first: the plant applies the commands computed from its state at t.
            algorithm: Algorithm::GaussSeidel,
            threads: 1,
            round_events: false,
        },
        fmu: vec![fmu("plant", &plant), fmu("controller", &controller)],
        instance,
        connection: connection_list,
        event: Vec::new(),
        input: Vec::new(),
        record: None,
    };
    let file = ScenarioFile::from_scenario(&root.join("two_fmus (in code)"), scenario)?;
    let mut plan = Plan::resolve(file)?;
    let slot = plan
        .read("plant.farm.power")
        .ok_or("the plant FMU has no output farm.power")?;
    let mut power = EveryTenSeconds {
        slot,
        every: 10.0,
        rows: Vec::new(),
    };
    let finished = Execution::new(&plan, fmi2_host::null_sink())?
        .observer(&mut power)
        .run()?;
    println!(
        "{} steps to t = {} s; farm power every 10 s:",
        finished.ticks, finished.end_time
    );
    for (t, p) in &power.rows {
        println!("  t = {t:5.0} s  {:6.3} MW", p / 1e6);
    }
    Ok(())
}
