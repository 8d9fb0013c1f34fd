//! One floating turbine of the plant model driven by the turbine controller (power regulator
//! and MPC on Clarabel) to a sway target 40 m off its neutral position, in the paper's
//! turbulent 14 m/s wind, without FMI: the time to reach the 2 m band and the generator speed.
//!
//! `cargo run --release -p turbine-control --example move_platform`

use turbine_control::testbed::SingleTurbine;
use turbine_control::{ControlError, ControllerParams, Targets};

fn main() -> Result<(), ControlError> {
    let mut ct = SingleTurbine::new(ControllerParams::default(), true)?;
    let targets = Targets {
        x: ct.outputs().position[0],
        y: 40.0,
        power: plant_model::TurbineType::nrel_5mw_oc4()
            .operation
            .rated_power,
    };
    let mut arrived = None;
    let rpm = plant_model::reference::RPM;
    let (mut speed_min, mut speed_max) = (f64::INFINITY, 0.0f64);
    while ct.time() < 900.0 {
        ct.step(&targets)?;
        let o = ct.outputs();
        speed_min = speed_min.min(o.generator_speed / rpm);
        speed_max = speed_max.max(o.generator_speed / rpm);
        if arrived.is_none() && (o.position[1] - targets.y).abs() <= 2.0 {
            arrived = Some(ct.time());
        }
    }
    let o = ct.outputs();
    match arrived {
        Some(t) => println!("within 2 m of y = {} m after {t} s", targets.y),
        None => println!("not within 2 m of y = {} m after 900 s", targets.y),
    }
    println!(
        "at 900 s: y {:.2} m, power {:.2} MW, generator speed {speed_min:.1}..{speed_max:.1} rpm",
        o.position[1],
        o.power / 1e6
    );
    Ok(())
}
