use super::*;

fn controller(p: ControllerParams) -> TurbineController {
    let init = plant_model::Controls::default();
    TurbineController::new(
        p,
        FarmParams::default(),
        Arc::new(CpCtTable::fowfsim()),
        [0.0, 0.0],
        Commands {
            pitch: init.pitch,
            generator_torque: init.generator_torque,
            yaw: init.yaw,
        },
    )
    .unwrap()
}

fn rated() -> Measurements {
    let wg = 1173.7 * std::f64::consts::TAU / 60.0;
    Measurements {
        x: 84.0,
        y: 0.0,
        vx: 0.0,
        vy: 0.0,
        rotor_speed: wg / 97.0,
        generator_speed: wg,
        wind_speed: 14.0,
        wind_direction: 0.0,
    }
}

#[test]
fn unreachable_targets_are_clipped_and_logged() {
    let mut c = controller(ControllerParams::default());
    c.step(
        0.0,
        &rated(),
        &Targets {
            x: 84.0,
            y: 400.0,
            power: 5e6,
        },
    )
    .unwrap();
    let d = c.diagnostics();
    assert!(
        d.events.iter().any(|e| e.contains("clipped")),
        "{:?}",
        d.events
    );
    assert!(d.target_y < 150.0 + 1e-9, "{}", d.target_y);
}

/// The design wind: the slow mean less one standard deviation; the mean follows a rise within
/// 30 s and a fall within 5 min; the direction's spread is its standard deviation.
#[test]
fn the_design_wind_is_the_slow_mean_less_a_standard_deviation() {
    let mut c = controller(ControllerParams::default());
    let d = c.update_design_wind(10.0, 0.0);
    assert_eq!((d.speed, d.direction, d.direction_spread), (10.0, 0.0, 0.0));
    // Alternating 9 and 11 m/s (mean 10, standard deviation 1) along +-0.05 rad.
    let mut d = d;
    for k in 0..20_000 {
        let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
        d = c.update_design_wind(10.0 + sign, 0.05 * sign);
    }
    // The asymmetric mean sits above 10 m/s (rises count ten times as fast as falls), the
    // standard deviation about it is about 1 m/s: the design wind is below the true mean.
    assert!(d.speed > 8.5 && d.speed < 10.0, "{d:?}");
    assert!((d.direction_spread - 0.05).abs() < 0.005, "{d:?}");
    // A step from 10 to 14 m/s: the mean follows within a minute.
    let mut c = controller(ControllerParams::default());
    c.update_design_wind(10.0, 0.0);
    let mut d = c.update_design_wind(14.0, 0.0);
    for _ in 0..60 {
        d = c.update_design_wind(14.0, 0.0);
    }
    let mean = c.reach_wind.unwrap()[0];
    assert!(mean > 13.4, "mean {mean} after 60 s of 14 m/s");
    // A step down from 14 to 10 m/s: after a minute the mean has fallen by under a quarter.
    for _ in 0..600 {
        c.update_design_wind(14.0, 0.0);
    }
    for _ in 0..60 {
        d = c.update_design_wind(10.0, 0.0);
    }
    let mean = c.reach_wind.unwrap()[0];
    assert!(
        mean > 13.0 && mean < 13.5,
        "mean {mean} a minute into 10 m/s"
    );
    assert!(d.speed < mean, "{d:?}");
}

/// The target used holds through small changes of the wind: a request judged again at winds
/// 0.3 m/s apart keeps its clip; judged again, it relaxes by more than 2 m, and tightens at once.
#[test]
fn the_target_used_does_not_wander_with_the_wind() {
    let mut c = controller(ControllerParams::default());
    let far = Targets {
        x: 84.0,
        y: 149.0,
        power: 5e6,
    };
    let design = |speed: f64| schedule::DesignWind {
        speed,
        direction: 0.0,
        direction_spread: 0.0,
    };
    c.reschedule(0.0, &far, 9.0, design(9.0)).unwrap();
    let first = c.reported_target.unwrap().used;
    assert!(first < 149.0, "149 m reachable at 9 m/s: {first}");
    c.reschedule(0.0, &far, 9.3, design(9.3)).unwrap();
    assert_eq!(
        c.reported_target.unwrap().used,
        first,
        "judged again within 0.5 m/s"
    );
    // Judged again (the design wind moved by 0.6 m/s).
    c.reschedule(0.0, &far, 9.6, design(9.6)).unwrap();
    let relaxed = c.reported_target.unwrap().used;
    let fresh = {
        let mut d = controller(ControllerParams::default());
        d.reschedule(0.0, &far, 9.6, design(9.6)).unwrap();
        d.reported_target.unwrap().used
    };
    // (About 6 m of reach per m/s here: 0.6 m/s relaxes by more than the 2 m step.)
    assert!(fresh - first > 2.0, "{first} -> {fresh}");
    assert_eq!(relaxed, fresh);
    // A lower design wind tightens the clip at once.
    c.reschedule(0.0, &far, 8.0, design(8.0)).unwrap();
    assert!(c.reported_target.unwrap().used < first);
}

/// The sway reference's correction integrates near the target only, is clamped, holds while
/// the turbine holds its start, and restarts with a new request.
#[test]
fn the_sway_correction_integrates_near_the_target_and_restarts_with_a_new_request() {
    let mut c = controller(ControllerParams::default());
    c.target_y = 50.0;
    // 10 m short: outside the 5-m band, nothing integrates.
    assert_eq!(c.update_sway_bias(40.0, false), 0.0);
    // 3 m short: 3 m per integral time, per sample.
    let b = c.update_sway_bias(47.0, false);
    assert!((b - 3.0 / SWAY_BIAS_TIME).abs() < 1e-12, "{b}");
    // Holding the start position: held.
    assert_eq!(c.update_sway_bias(47.0, true), b);
    // Clamped at 5 m.
    for _ in 0..100_000 {
        c.update_sway_bias(47.0, false);
    }
    assert_eq!(c.update_sway_bias(47.0, false), 5.0);
    // A new request restarts it.
    c.target_y = -20.0;
    let b = c.update_sway_bias(-19.0, false);
    assert!((b + 1.0 / SWAY_BIAS_TIME).abs() < 1e-12, "{b}");
}

#[test]
fn impossible_power_is_limited_to_the_available_power() {
    let mut c = controller(ControllerParams::default());
    let mut m = rated();
    m.wind_speed = 9.0;
    c.step(
        0.0,
        &m,
        &Targets {
            x: 84.0,
            y: 0.0,
            power: 5e6,
        },
    )
    .unwrap();
    let d = c.diagnostics();
    assert!(
        d.power_target < 5e6 && d.events.iter().any(|e| e.contains("available")),
        "{:?}",
        d.events
    );
}

#[test]
fn an_unsolved_qp_falls_back_and_is_counted() {
    let mut c = controller(ControllerParams {
        max_iterations: 5,
        // Clarabel on every sample: the shortcut could solve what 5 iterations cannot.
        qp_shortcut: false,
        ..ControllerParams::default()
    });
    let t = Targets {
        x: 84.0,
        y: 60.0,
        power: 5e6,
    };
    for k in 0..20 {
        let cmd = c.step(k as f64, &rated(), &t).unwrap();
        assert!(cmd.pitch.is_finite() && cmd.yaw.is_finite() && cmd.generator_torque.is_finite());
        assert!(cmd.pitch <= 0.0);
    }
    assert!(
        c.diagnostics().fallback_count > 0,
        "5 iterations never solve this QP"
    );
}

#[test]
fn unusable_measurements_follow_the_plan_then_park_and_recover() {
    let mut c = controller(ControllerParams::default());
    let t = Targets {
        x: 84.0,
        y: 0.0,
        power: 5e6,
    };
    c.step(0.0, &rated(), &t).unwrap();
    for bad in [
        Measurements {
            y: f64::NAN,
            ..rated()
        },
        Measurements {
            wind_speed: -1.0,
            ..rated()
        },
        Measurements {
            generator_speed: -5.0,
            ..rated()
        },
    ] {
        assert!(bad.invalid_field().is_some(), "{bad:?}");
    }
    let bad = Measurements {
        y: f64::NAN,
        ..rated()
    };
    let mut events = Vec::new();
    for k in 1..=3 {
        let cmd = c.step(k as f64, &bad, &t).unwrap();
        assert!(cmd.pitch.is_finite());
        assert_eq!(c.diagnostics().solver_status, Status::InvalidInput);
        assert_eq!(c.diagnostics().operating_state, OperatingState::Operating);
        events.extend(c.diagnostics().events.clone());
    }
    // Past max_invalid_samples: parked (pitch toward stall, torque toward 0 at their rates),
    // never an error, and said once.
    let before = c.last;
    for k in 4..=40 {
        let cmd = c.step(k as f64, &bad, &t).unwrap();
        assert_eq!(c.diagnostics().operating_state, OperatingState::SensorFault);
        assert!(cmd.generator_torque <= before.generator_torque);
        events.extend(c.diagnostics().events.clone());
    }
    assert_eq!(c.diagnostics().invalid_samples, 40);
    assert_eq!(events.len(), 2, "{events:?}");
    assert!(events[0].contains("measurement y unusable"), "{events:?}");
    assert!(events[1].contains("parking"), "{events:?}");
    assert!(c.last.generator_torque < 0.5 * before.generator_torque);
    // The measurement returns: a fresh schedule, operating again.
    let cmd = c.step(41.0, &rated(), &t).unwrap();
    assert!(cmd.pitch.is_finite());
    assert_eq!(c.diagnostics().operating_state, OperatingState::Operating);
    assert!(
        c.diagnostics()
            .events
            .iter()
            .any(|e| e.contains("usable again")),
        "{:?}",
        c.diagnostics().events
    );
}

#[test]
fn zero_inputs_before_the_first_exchange_hold_the_start_commands() {
    let mut c = controller(ControllerParams::default());
    let t = Targets {
        x: 84.0,
        y: 0.0,
        power: 5e6,
    };
    let zeros = Measurements {
        x: 0.0,
        y: 0.0,
        vx: 0.0,
        vy: 0.0,
        rotor_speed: 0.0,
        generator_speed: 0.0,
        wind_speed: 0.0,
        wind_direction: 0.0,
    };
    let start = c.last;
    assert_eq!(c.step(0.0, &zeros, &t).unwrap(), start);
    assert_eq!(c.diagnostics().operating_state, OperatingState::Holding);
    c.step(1.0, &rated(), &t).unwrap();
    assert_eq!(c.diagnostics().operating_state, OperatingState::Operating);
}

/// No wind is an error: from calm to below cut-in the turbine parks (no error), and it starts
/// up when the wind returns, with Table 1 rates throughout (closed loop with the plant).
#[test]
fn a_calm_parks_the_turbine_and_the_wind_starts_it_again() {
    use crate::testbed::SingleTurbine;
    use plant_model::wind::WindField;
    let params = ControllerParams::default();
    let (pitch_rate, torque_rate) = (params.pitch_rate_max, params.torque_rate_max);
    for calm in [0.0, 2.0, 3.06] {
        let mut loop_ = SingleTurbine::new(params.clone(), false).unwrap();
        let target = Targets {
            x: 84.0,
            y: 0.0,
            power: 5e6,
        };
        let mut last = loop_.controller.last;
        let mut states = Vec::new();
        for k in 0..900 {
            let u = if (60..600).contains(&k) { calm } else { 14.0 };
            loop_.plant.set_wind(WindField::Constant { u, v: 0.0 });
            let c = loop_.step(&target).unwrap();
            assert!(
                (c.pitch - last.pitch).abs() <= pitch_rate * 1.0 + 1e-9,
                "{calm}: {k}"
            );
            assert!(
                (c.generator_torque - last.generator_torque).abs() <= torque_rate * 1.0 + 1e-6,
                "{calm}: {k}"
            );
            assert!(loop_.outputs().rotor_speed >= 0.0);
            last = c;
            states.push(loop_.controller.diagnostics().operating_state);
        }
        assert!(
            states[300..600]
                .iter()
                .all(|s| *s == OperatingState::Parked),
            "{calm}"
        );
        assert_eq!(states[899], OperatingState::Operating, "{calm}");
        assert!(
            loop_.outputs().power > 4.0e6,
            "{calm}: {}",
            loop_.outputs().power
        );
    }
}

#[test]
fn the_start_delay_holds_the_start_position() {
    let mut c = controller(ControllerParams {
        start_delay: 500.0,
        ..ControllerParams::default()
    });
    let t = Targets {
        x: 84.0,
        y: 70.0,
        power: 5e6,
    };
    c.step(0.0, &rated(), &t).unwrap();
    assert!(c.diagnostics().target_y.abs() < 1e-9);
    c.step(500.0, &rated(), &t).unwrap();
    assert!((c.diagnostics().target_y - 70.0).abs() < 1e-9);
}

#[test]
fn a_power_target_above_rated_is_clipped_to_rated_and_reported_once() {
    let mut c = controller(ControllerParams::default());
    let m = rated();
    let target = |p: f64| Targets {
        x: m.x,
        y: 0.0,
        power: p,
    };
    c.step(0.0, &m, &target(20.0e6)).unwrap();
    let d = c.diagnostics();
    assert!(d.power_target <= 5.0e6 + 1e-6, "{}", d.power_target);
    let msg = d
        .events
        .iter()
        .find(|e| e.contains("above the rated"))
        .expect("reported");
    assert!(
        msg.contains("20.000 MW") && msg.contains("clipped to 5.000 MW"),
        "{msg}"
    );
    // The same request is not reported again; a new one is.
    c.step(1.0, &m, &target(20.0e6)).unwrap();
    assert!(
        !c.diagnostics()
            .events
            .iter()
            .any(|e| e.contains("above the rated"))
    );
    c.step(2.0, &m, &target(8.0e6)).unwrap();
    assert!(
        c.diagnostics()
            .events
            .iter()
            .any(|e| e.contains("8.000 MW above the rated"))
    );
    // At or below rated nothing is said.
    c.step(3.0, &m, &target(5.0e6)).unwrap();
    assert!(
        !c.diagnostics()
            .events
            .iter()
            .any(|e| e.contains("above the rated"))
    );
}

mod envelope {
    //! The regulator's guarantees in winds the controller was not tuned on: a gust step, a lull
    //! below rated, a storm (closed loop with the plant's turbine, no FMI).
    use crate::controller::{Status, Targets};
    use crate::params::ControllerParams;
    use crate::testbed::SingleTurbine;
    use plant_model::reference::RPM;
    const GENERATOR_SPEED_MIN_RPM: f64 = 669.3;
    const GENERATOR_SPEED_MAX_RPM: f64 = 1173.7;
    use plant_model::wind::WindField;

    const HOLD: Targets = Targets {
        x: 84.0,
        y: 0.0,
        power: 5.0e6,
    };

    fn constant(u: f64) -> WindField {
        WindField::Constant { u, v: 0.0 }
    }

    /// Worst generator speed [rpm] (lowest, highest) and highest power [W] over `samples`.
    fn run(tb: &mut SingleTurbine, samples: usize, targets: &Targets) -> (f64, f64, f64) {
        let (mut lo, mut hi, mut p) = (f64::INFINITY, 0.0f64, 0.0f64);
        for _ in 0..samples {
            tb.step(targets).unwrap();
            let o = tb.outputs();
            lo = lo.min(o.generator_speed / RPM);
            hi = hi.max(o.generator_speed / RPM);
            p = p.max(o.power);
        }
        (lo, hi, p)
    }

    /// A 12 -> 16 m/s gust at rated (over 8 s): the speed guard pitches the rotor before the
    /// generator overspeeds; without it the same gust takes the rotor over the limit.
    #[test]
    fn the_speed_guard_holds_a_gust_inside_the_range_and_rated_power() {
        let outcome = |guard: bool| {
            let params = ControllerParams {
                speed_guard: guard,
                ..ControllerParams::default()
            };
            let mut tb = SingleTurbine::with_wind(params, constant(12.0)).unwrap();
            run(&mut tb, 300, &HOLD);
            // 12 -> 16 m/s over 8 s, then held.
            let mut r = (f64::INFINITY, 0.0f64, 0.0f64);
            for k in 1..=128 {
                tb.plant
                    .set_wind(constant(12.0 + 0.5 * f64::from(k.min(8))));
                let s = run(&mut tb, 1, &HOLD);
                r = (r.0.min(s.0), r.1.max(s.1), r.2.max(s.2));
            }
            (r, tb.controller.diagnostics().guard_samples)
        };
        let ((lo, hi, p), moved) = outcome(true);
        assert!(
            lo >= GENERATOR_SPEED_MIN_RPM && hi <= GENERATOR_SPEED_MAX_RPM,
            "guarded: {lo:.1}..{hi:.1} rpm"
        );
        assert!(p <= 5.0e6, "guarded: peak power {p} W");
        assert!(moved > 0, "the guard never acted");
        let ((_, hi_unguarded, _), _) = outcome(false);
        assert!(
            hi_unguarded > hi,
            "unguarded {hi_unguarded:.1} rpm vs guarded {hi:.1} rpm"
        );
    }

    /// Below rated the demand follows the wind every sample, without waiting for a new
    /// schedule (0.5 m/s is under the 0.75 m/s rescheduling threshold).
    #[test]
    fn below_rated_the_demand_follows_the_wind_between_schedules() {
        let mut tb = SingleTurbine::with_wind(ControllerParams::default(), constant(10.0)).unwrap();
        run(&mut tb, 400, &HOLD);
        let before = tb.controller.diagnostics().power_target;
        tb.plant.set_wind(constant(10.5));
        run(&mut tb, 200, &HOLD);
        let after = tb.controller.diagnostics().power_target;
        assert!(
            after > 1.05 * before,
            "demand {before:.0} W at 10 m/s, {after:.0} W at 10.5 m/s"
        );
        assert!(after < 5.0e6);
    }

    /// A 27 m/s storm: cut-out once the 10-min mean passes 25 m/s, with pitch and torque moving
    /// at their rate limits at most; back to normal operation once the mean falls below 20 m/s.
    #[test]
    fn a_storm_cuts_out_after_the_ten_minute_mean_and_resumes_below_20() {
        let p = ControllerParams::default();
        let mut tb = SingleTurbine::with_wind(p.clone(), constant(27.0)).unwrap();
        let mut cut_at = None;
        let mut last = tb.controller.commands();
        for k in 0..900 {
            let c = tb.step(&HOLD).unwrap();
            assert!((c.pitch - last.pitch).abs() <= p.pitch_rate_max * p.sample_time + 1e-12);
            assert!(
                (c.generator_torque - last.generator_torque).abs()
                    <= p.torque_rate_max * p.sample_time + 1e-9
            );
            last = c;
            let d = tb.controller.diagnostics();
            if d.cut_out && cut_at.is_none() {
                cut_at = Some(k);
                assert!(
                    d.events.iter().any(|e| e.contains("cut-out")),
                    "{:?}",
                    d.events
                );
            }
        }
        let cut_at = cut_at.expect("no cut-out in 900 s of 27 m/s");
        assert!((599..=601).contains(&cut_at), "cut out at sample {cut_at}");
        assert_eq!(tb.controller.diagnostics().solver_status, Status::CutOut);
        assert!(last.generator_torque == 0.0 && last.pitch == p.pitch_min);
        let slowed = tb.outputs().generator_speed / RPM;
        assert!(slowed < 0.5 * GENERATOR_SPEED_MIN_RPM, "{slowed} rpm");
        // The storm passes: 14 m/s until the mean is below 20 m/s, then normal operation.
        tb.plant.set_wind(constant(14.0));
        let mut resumed = None;
        for k in 0..1200 {
            tb.step(&HOLD).unwrap();
            let d = tb.controller.diagnostics();
            if !d.cut_out && resumed.is_none() {
                resumed = Some(k);
                assert!(
                    d.events.iter().any(|e| e.contains("resuming")),
                    "{:?}",
                    d.events
                );
            }
        }
        let resumed = resumed.expect("never resumed");
        // (27 - 20) / (27 - 14) of the window.
        assert!(
            (320..=330).contains(&resumed),
            "resumed after {resumed} samples"
        );
        let speed = tb.outputs().generator_speed / RPM;
        assert!(
            (GENERATOR_SPEED_MIN_RPM..=GENERATOR_SPEED_MAX_RPM).contains(&speed),
            "{speed} rpm after resuming"
        );
    }
}

/// A copy of the controller (an FMU state) taken mid-run continues exactly as the original: the
/// same commands and diagnostics, bit for bit, through a reschedule, with both prediction models.
#[test]
fn a_copied_controller_continues_bit_for_bit() {
    use crate::params::PredictionModelKind;
    use crate::testbed::SingleTurbine;
    // The QP shortcut off too: the copy's own Clarabel solver then solves every sample.
    for (model, qp_shortcut) in [
        (PredictionModelKind::Reduced, true),
        (PredictionModelKind::Floating15, true),
        (PredictionModelKind::Reduced, false),
    ] {
        let params = ControllerParams {
            model,
            qp_shortcut,
            ..ControllerParams::default()
        };
        let mut a = SingleTurbine::new(params, true).unwrap();
        let target = |y: f64| Targets {
            x: 84.0,
            y,
            power: 5e6,
        };
        for _ in 0..60 {
            a.step(&target(40.0)).unwrap();
        }
        let mut b = a.clone();
        let mut iterations = 0;
        for k in 0..120 {
            // A new target half way: both reschedule.
            let t = target(if k < 60 { 40.0 } else { -30.0 });
            let (ca, cb) = (a.step(&t).unwrap(), b.step(&t).unwrap());
            assert_eq!(ca, cb, "{model:?} {qp_shortcut}, sample {k}");
            let (da, db) = (a.controller.diagnostics(), b.controller.diagnostics());
            assert_eq!(
                (da.solver_status, da.iterations, da.slack.to_bits()),
                (db.solver_status, db.iterations, db.slack.to_bits()),
                "{model:?} {qp_shortcut}, sample {k}"
            );
            iterations += da.iterations;
        }
        assert_eq!(a.outputs(), b.outputs(), "{model:?}");
        if !qp_shortcut {
            assert!(iterations > 0, "Clarabel ran");
        }
    }
}
