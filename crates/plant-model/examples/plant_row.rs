//! The paper's 1x3 row in the FOWFSim-Dyn mode (axial induction a = 0.3) under the paper's
//! turbulent 14 m/s wind, with the middle turbine yawed 20 deg: ten minutes, then each
//! turbine's position, inflow and power.
//!
//! `cargo run --release -p plant-model --example plant_row`

use plant_model::Layout;
use plant_model::aero::CpCtTable;
use plant_model::farm::{Controls, FarmModel, FarmParams};
use plant_model::wind::{VonKarmanParams, WindField};
use std::sync::Arc;

fn main() -> Result<(), plant_model::ModelError> {
    let wind = WindField::Series(Arc::new(VonKarmanParams::default().synthesise(true)?));
    let mut farm = FarmModel::new(
        &Layout::paper_1x3(),
        FarmParams::default(),
        wind,
        Arc::new(CpCtTable::fowfsim()),
    )?;
    farm.set_controls(
        1,
        Controls {
            yaw: 20f64.to_radians(),
            ..Controls::default()
        },
    )?;
    farm.initialize(0.0)?;
    let h = 4.0;
    for k in 0..150 {
        farm.step(f64::from(k) * h, h)?;
    }
    // Axial-induction mode reports the aerodynamic power, not capped at rated (as FOWFSim-Dyn);
    // rotor mode (`ActuationMode::Rotor`, with pitch and torque inputs) gives electrical power.
    println!(
        "t = {} s, aerodynamic farm power {:.2} MW",
        farm.time(),
        farm.farm_power() / 1e6
    );
    for (i, o) in farm.all_outputs().iter().enumerate() {
        println!(
            "turbine {}: x {:7.1} m, y {:6.1} m, inflow {:5.2} m/s, power {:.2} MW",
            i + 1,
            o.position[0],
            o.position[1],
            o.inflow[0].hypot(o.inflow[1]),
            o.power / 1e6
        );
    }
    Ok(())
}
