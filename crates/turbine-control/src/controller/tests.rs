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
fn non_finite_measurements_hold_then_fail() {
    let mut c = controller(ControllerParams::default());
    let t = Targets {
        x: 84.0,
        y: 0.0,
        power: 5e6,
    };
    c.step(0.0, &rated(), &t).unwrap();
    let bad = Measurements {
        y: f64::NAN,
        ..rated()
    };
    for k in 1..=3 {
        let cmd = c.step(k as f64, &bad, &t).unwrap();
        assert!(cmd.pitch.is_finite());
        assert_eq!(c.diagnostics().solver_status, Status::InvalidInput);
    }
    let e = c.step(4.0, &bad, &t).unwrap_err();
    assert!(
        e.to_string()
            .contains("measurement y not finite for 4 consecutive samples"),
        "{e}"
    );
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
