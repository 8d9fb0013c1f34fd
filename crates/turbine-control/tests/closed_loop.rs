//! Closed-loop tests: the controller library against the plant model in rotor mode (one
//! turbine, no FMI), from y = 0 to y = 72 m and to y = -89 m, at constant 14 m/s and under the
//! paper's turbulence (Von Karman, TI 0.036, L = 170 m, seed 1).
//!
//! Bars (docs/validation.md §4.1): within 2 m of the target in at most 900 s and staying there (RMSE after
//! arrival <= 2 m); Table 1 saturations and rate limits at every sample, pitch <= 0, generator
//! speed within 669.3-1173.7 rpm; electrical power within 2 % of its target whenever the wind
//! allows.

use turbine_control::testbed::SingleTurbine;
use turbine_control::{ControllerParams, PredictionModelKind, Targets};

/// What one closed-loop run reports.
#[derive(Debug, Clone)]
struct Report {
    /// First time within 2 m of the target [s] (farm_metrics::arrival).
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
    let params = ControllerParams {
        model: kind,
        ..ControllerParams::default()
    };
    let ts = params.sample_time;
    // The limits the controller runs with (their values are the paper's Table 1: a unit test
    // of `ControllerParams` checks that).
    let lim = params.clone();
    let mut tb = SingleTurbine::new(params, turbulent).unwrap();
    let targets = Targets {
        x: tb.outputs().position[0],
        y: target_y,
        power: plant_model::TurbineType::nrel_5mw_oc4()
            .operation
            .rated_power,
    };
    let n = (duration / ts).round() as usize;
    let mut prev = tb.controller.commands();
    let start = tb.time();
    let (mut times, mut sway) = (Vec::with_capacity(n), Vec::with_capacity(n));
    let mut worst_margin = f64::INFINITY;
    let mut worst = String::new();
    let mut power_err: f64 = 0.0;
    let mut speeds = (f64::INFINITY, f64::NEG_INFINITY);
    let rpm = 1.0 / plant_model::reference::RPM;
    let (speed_min, speed_max) = (lim.generator_speed_min * rpm, lim.generator_speed_max * rpm);
    for k in 0..n {
        let t = tb.time();
        let o = *tb.outputs();
        times.push(t);
        sway.push(o.position[1]);
        let wg = o.generator_speed * rpm;
        speeds = (speeds.0.min(wg), speeds.1.max(wg));
        if t > 120.0 {
            let target = tb.controller.diagnostics().power_target.max(1.0);
            power_err = power_err.max((o.power - target).abs() / target);
        }
        let c = tb.step(&targets).unwrap();
        // Table 1 at every sample, and the generator speed range.
        let margins = [
            ("pitch <= pitch_max", lim.pitch_max - c.pitch),
            ("pitch >= pitch_min", c.pitch - lim.pitch_min),
            (
                "pitch rate",
                lim.pitch_rate_max * ts - (c.pitch - prev.pitch).abs(),
            ),
            ("torque >= 0", c.generator_torque),
            ("torque <= torque_max", lim.torque_max - c.generator_torque),
            (
                "torque rate",
                lim.torque_rate_max * ts - (c.generator_torque - prev.generator_torque).abs(),
            ),
            ("yaw <= yaw_max", lim.yaw_max - c.yaw.abs()),
            ("yaw rate", lim.yaw_rate_max * ts - (c.yaw - prev.yaw).abs()),
            ("speed >= generator_speed_min", (wg - speed_min) / 1000.0),
            ("speed <= generator_speed_max", (speed_max - wg) / 1000.0),
        ];
        for (name, mgn) in margins {
            // The plant starts exactly at rated speed (the upper limit, zero margin): judge
            // the speed from the first controlled sample on.
            if k == 0 && name.starts_with("speed") {
                continue;
            }
            if mgn < worst_margin {
                worst_margin = mgn;
                worst = format!("{name} at t = {t}");
            }
        }
        prev = c;
    }
    let arrival = farm_metrics::arrival(&times, &sway, target_y, farm_metrics::ARRIVAL_BAND, start);
    Report {
        time_to_target: arrival.map(|a| a.time),
        rmse_after: arrival.map_or(f64::INFINITY, |a| a.rmse),
        max_error_after: arrival.map_or(0.0, |a| a.max_error),
        worst_margin,
        worst_violation: worst,
        power_error_max: power_err,
        fallbacks: tb.controller.diagnostics().fallback_count,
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
    let p = ControllerParams::default();
    let rpm = 1.0 / plant_model::reference::RPM;
    assert!(
        r.max_speed_rpm <= p.generator_speed_max * rpm + 1e-9
            && r.min_speed_rpm >= p.generator_speed_min * rpm,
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
