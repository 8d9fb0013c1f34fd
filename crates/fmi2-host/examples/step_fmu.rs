//! Loads an FMI 2.0 Co-Simulation FMU, prints its interface, and steps it with its start
//! values over its default experiment (at most 100 steps), printing its Real outputs at the end.
//!
//! `cargo run --release -p fmi2-host --example step_fmu -- target/fmu/plant.fmu`

use fmi2_host::{Fmu, VariableType, stderr_sink};
use std::path::PathBuf;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path: PathBuf = std::env::args_os()
        .nth(1)
        .ok_or("usage: step_fmu FILE.fmu")?
        .into();
    let fmu = Fmu::open(&path)?;
    let md = fmu.model_description().clone();
    println!(
        "{} ({} variables: {} inputs, {} outputs, {} parameters)",
        md.model_name,
        md.model_variables.len(),
        md.inputs().len(),
        md.outputs().len(),
        md.parameters().len()
    );
    let de = md.default_experiment.unwrap_or_default();
    let (start, stop) = (de.start_time.unwrap_or(0.0), de.stop_time.unwrap_or(10.0));
    let steps = 100
        .min(((stop - start) / de.step_size.unwrap_or(1.0)).ceil() as usize)
        .max(1);
    let h = (stop - start) / steps as f64;
    let mut inst = fmu.instantiate("example", false, stderr_sink())?;
    inst.setup_experiment(None, start, Some(stop))?;
    inst.enter_initialization_mode()?;
    inst.exit_initialization_mode()?;
    for k in 0..steps {
        inst.do_step(start + k as f64 * h, h)?;
    }
    let (names, vrs): (Vec<&str>, Vec<u32>) = md
        .outputs()
        .into_iter()
        .filter(|v| matches!(v.ty, VariableType::Real { .. }))
        .map(|v| (v.name.as_str(), v.value_reference))
        .unzip();
    let mut values = vec![0.0; vrs.len()];
    inst.get_real(&vrs, &mut values)?;
    println!("after {steps} steps of {h} s:");
    for (n, v) in names.iter().zip(&values).take(20) {
        println!("  {n} = {v}");
    }
    inst.terminate()?;
    Ok(())
}
