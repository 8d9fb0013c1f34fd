//! Closed-loop tests: the controller library against the plant model in rotor mode (one
//! turbine, no FMI), from y = 0 to y = 72 m and to y = -89 m, at constant 14 m/s and under the
//! paper's turbulence (Von Karman, TI 0.036, L = 170 m, seed 1).
//!
//! Bars (issue 3): within 2 m of the target in at most 900 s and staying there (RMSE after
//! arrival <= 2 m); Table 1 saturations and rate limits at every sample, pitch <= 0, generator
//! speed within 669.3-1173.7 rpm; electrical power within 2 % of its target whenever the wind
//! allows.

use plant_model::aero::CpCtTable;
use plant_model::farm::{ActuationMode, Controls, FarmModel, FarmParams};
use plant_model::wind::{VonKarmanParams, WindField};
use plant_model::{GridLayout, Layout};
use std::sync::Arc;
use turbine_control::{
    Commands, ControllerParams, Measurements, PredictionModelKind, Targets, TurbineController,
};

/// What one closed-loop run reports.
#[derive(Debug, Clone)]
struct Report {
    /// First time within 2 m of the target [s].
    time_to_target: Option<f64>,
    /// RMSE of the sway after arrival [m].
    rmse_after: f64,
    /// Largest sway error after arrival [m].
    max_error_after: f64,
    /// Smallest margin to any Table 1 / speed limit (negative: violated), SI.
    worst_margin: f64,
    /// Which limit had the smallest margin, and when.
    worst_violation: String,
    /// Largest relative electrical power error after 120 s.
    power_error_max: f64,
    /// QPs not solved.
    fallbacks: u64,
    /// Largest generator speed seen [rpm].
    max_speed_rpm: f64,
    /// Smallest generator speed seen [rpm].
    min_speed_rpm: f64,
}

fn run(target_y: f64, turbulent: bool, kind: PredictionModelKind, duration: f64) -> Report {
    let table = Arc::new(CpCtTable::fowfsim());
    let layout = Layout::grid(&GridLayout {
        rows: 1,
        columns: 1,
        spacing_x: 882.0,
        spacing_y: 882.0,
        initial_offset_x: 84.0,
        initial_offset_y: 0.0,
    })
    .unwrap();
    let plant_params = FarmParams {
        actuation: ActuationMode::Rotor,
        ..FarmParams::default()
    };
    let wind = if turbulent {
        WindField::Series(Arc::new(
            VonKarmanParams::default().synthesise(true).unwrap(),
        ))
    } else {
        WindField::Constant { u: 14.0, v: 0.0 }
    };
    let mut plant = FarmModel::new(&layout, plant_params.clone(), wind, table.clone()).unwrap();
    let init = Controls::default();
    plant.set_controls(0, init).unwrap();
    plant.initialize(0.0).unwrap();
    let params = ControllerParams {
        model: kind,
        ..ControllerParams::default()
    };
    let ts = params.sample_time;
    let initial = Commands {
        pitch: init.pitch,
        generator_torque: init.generator_torque,
        yaw: init.yaw,
    };
    let mut ctl =
        TurbineController::new(params.clone(), plant_params, table, [0.0, 0.0], initial).unwrap();
    let targets = Targets {
        x: 84.0,
        y: target_y,
        power: 5.0e6,
    };
    let n = (duration / ts).round() as usize;
    let mut prev = initial;
    let mut arrived: Option<f64> = None;
    let mut errs_after = Vec::new();
    let mut worst_margin = f64::INFINITY;
    let mut worst = String::new();
    let mut power_err: f64 = 0.0;
    let mut speeds = (f64::INFINITY, f64::NEG_INFINITY);
    let rpm = 60.0 / std::f64::consts::TAU;
    for k in 0..n {
        let t = k as f64 * ts;
        let o = *plant.outputs(0);
        let m = Measurements {
            x: o.position[0],
            y: o.position[1],
            vx: o.velocity[0],
            vy: o.velocity[1],
            rotor_speed: o.rotor_speed,
            generator_speed: o.generator_speed,
            wind_speed: o.inflow[0].hypot(o.inflow[1]),
        };
        let err = (o.position[1] - target_y).abs();
        if arrived.is_none() && err <= 2.0 {
            arrived = Some(t);
        }
        if arrived.is_some() {
            errs_after.push(err);
        }
        let wg = o.generator_speed * rpm;
        speeds = (speeds.0.min(wg), speeds.1.max(wg));
        let c = ctl.step(t, &m, &targets).unwrap();
        // Table 1 at every sample, and the generator speed range.
        let margins = [
            ("pitch <= 0 deg", -c.pitch),
            ("pitch >= -30 deg", c.pitch - (-30f64).to_radians()),
            (
                "pitch rate",
                8f64.to_radians() * ts - (c.pitch - prev.pitch).abs(),
            ),
            ("torque >= 0", c.generator_torque),
            ("torque <= 47.4029 kN m", 47_402.91 - c.generator_torque),
            (
                "torque rate",
                15_000.0 * ts - (c.generator_torque - prev.generator_torque).abs(),
            ),
            ("yaw <= 60 deg", 60f64.to_radians() - c.yaw.abs()),
            (
                "yaw rate",
                0.3f64.to_radians() * ts - (c.yaw - prev.yaw).abs(),
            ),
            ("speed >= 669.3 rpm", (wg - 669.3) / 1000.0),
            ("speed <= 1173.7 rpm", (1173.7 - wg) / 1000.0),
        ];
        for (name, mgn) in margins {
            // The plant starts exactly at rated speed (1173.7 rpm, zero margin): judge the
            // speed from the first controlled sample on.
            if k == 0 && name.starts_with("speed") {
                continue;
            }
            if mgn < worst_margin {
                worst_margin = mgn;
                worst = format!("{name} at t = {t}");
            }
        }
        if t > 120.0 {
            power_err = power_err.max(
                (o.power - ctl.diagnostics().power_target).abs()
                    / ctl.diagnostics().power_target.max(1.0),
            );
        }
        plant
            .set_controls(
                0,
                Controls {
                    axial_induction: 0.3,
                    pitch: c.pitch,
                    generator_torque: c.generator_torque,
                    yaw: c.yaw,
                },
            )
            .unwrap();
        plant.step(t, ts).unwrap();
        prev = c;
    }
    let rmse = if errs_after.is_empty() {
        f64::INFINITY
    } else {
        (errs_after.iter().map(|e| e * e).sum::<f64>() / errs_after.len() as f64).sqrt()
    };
    Report {
        time_to_target: arrived,
        rmse_after: rmse,
        max_error_after: errs_after.iter().cloned().fold(0.0, f64::max),
        worst_margin,
        worst_violation: worst,
        power_error_max: power_err,
        fallbacks: ctl.diagnostics().fallback_count,
        max_speed_rpm: speeds.1,
        min_speed_rpm: speeds.0,
    }
}

fn check(target: f64, turbulent: bool, kind: PredictionModelKind) {
    let r = run(target, turbulent, kind, 1800.0);
    println!(
        "{kind:?} target {target} m, turbulent {turbulent}: time to target {:?} s, RMSE after {:.3} m, worst margin {:.4} ({}), power error {:.2} %, speed {:.1}..{:.1} rpm, fallbacks {}",
        r.time_to_target,
        r.rmse_after,
        r.worst_margin,
        r.worst_violation,
        100.0 * r.power_error_max,
        r.min_speed_rpm,
        r.max_speed_rpm,
        r.fallbacks
    );
    let t = r.time_to_target.expect("reaches the target");
    assert!(t <= 900.0, "time to target {t} s > 900 s");
    assert!(r.rmse_after <= 2.0, "RMSE after arrival {} m", r.rmse_after);
    assert!(
        r.max_error_after <= 2.0,
        "left the 2 m band after arrival: {} m",
        r.max_error_after
    );
    assert!(
        r.max_speed_rpm <= 1173.7 + 1e-9 && r.min_speed_rpm >= 669.3,
        "speed {}..{} rpm",
        r.min_speed_rpm,
        r.max_speed_rpm
    );
    assert!(
        r.worst_margin >= -1e-9,
        "constraint violated: {} ({})",
        r.worst_violation,
        r.worst_margin
    );
    assert!(
        r.power_error_max <= 0.02,
        "power error {}",
        r.power_error_max
    );
    assert_eq!(r.fallbacks, 0);
}

#[test]
fn reduced_to_72_constant_wind() {
    check(72.0, false, PredictionModelKind::Reduced);
}

#[test]
fn reduced_to_minus_89_constant_wind() {
    check(-89.0, false, PredictionModelKind::Reduced);
}

#[test]
fn reduced_to_72_turbulent() {
    check(72.0, true, PredictionModelKind::Reduced);
}

#[test]
fn reduced_to_minus_89_turbulent() {
    check(-89.0, true, PredictionModelKind::Reduced);
}

#[test]
fn floating15_to_72_constant_wind() {
    check(72.0, false, PredictionModelKind::Floating15);
}

#[test]
fn floating15_to_minus_89_constant_wind() {
    check(-89.0, false, PredictionModelKind::Floating15);
}

#[test]
fn floating15_to_72_turbulent() {
    check(72.0, true, PredictionModelKind::Floating15);
}

#[test]
fn floating15_to_minus_89_turbulent() {
    check(-89.0, true, PredictionModelKind::Floating15);
}

#[test]
#[ignore]
fn trace_first_900_s() {
    let table = Arc::new(CpCtTable::fowfsim());
    let layout = Layout::grid(&GridLayout {
        rows: 1,
        columns: 1,
        spacing_x: 882.0,
        spacing_y: 882.0,
        initial_offset_x: 84.0,
        initial_offset_y: 0.0,
    })
    .unwrap();
    let plant_params = FarmParams {
        actuation: ActuationMode::Rotor,
        ..FarmParams::default()
    };
    let mut plant = FarmModel::new(
        &layout,
        plant_params.clone(),
        WindField::Constant { u: 14.0, v: 0.0 },
        table.clone(),
    )
    .unwrap();
    let init = Controls::default();
    plant.initialize(0.0).unwrap();
    let params = ControllerParams::default();
    let initial = Commands {
        pitch: init.pitch,
        generator_torque: init.generator_torque,
        yaw: init.yaw,
    };
    let mut ctl = TurbineController::new(params, plant_params, table, [0.0, 0.0], initial).unwrap();
    let targets = Targets {
        x: 84.0,
        y: 72.0,
        power: 5.0e6,
    };
    for k in 0..900 {
        let t = k as f64;
        let o = *plant.outputs(0);
        let m = Measurements {
            x: o.position[0],
            y: o.position[1],
            vx: o.velocity[0],
            vy: o.velocity[1],
            rotor_speed: o.rotor_speed,
            generator_speed: o.generator_speed,
            wind_speed: o.inflow[0].hypot(o.inflow[1]),
        };
        let c = ctl.step(t, &m, &targets).unwrap();
        let d = ctl.diagnostics();
        if k % 20 == 0 || d.solver_status != 0 {
            println!(
                "t {t:5.0} x {:7.2} y {:7.2} wg {:7.1} | pitch {:7.3} yaw {:6.3} tau {:8.0} | st {} it {} slack {:.3e} sched {} {:?}",
                o.position[0],
                o.position[1],
                o.generator_speed * 60.0 / std::f64::consts::TAU,
                c.pitch.to_degrees(),
                c.yaw.to_degrees(),
                c.generator_torque,
                d.solver_status,
                d.iterations,
                d.slack,
                d.schedule_index,
                d.events
            );
        }
        plant
            .set_controls(
                0,
                Controls {
                    axial_induction: 0.3,
                    pitch: c.pitch,
                    generator_torque: c.generator_torque,
                    yaw: c.yaw,
                },
            )
            .unwrap();
        plant.step(t, 1.0).unwrap();
    }
}
