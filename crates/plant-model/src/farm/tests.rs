use super::*;

fn model(params: FarmParams, wind: WindField) -> FarmModel {
    let mut m = FarmModel::new(
        &Layout::paper_1x3(),
        params,
        wind,
        Arc::new(CpCtTable::fowfsim()),
    )
    .unwrap();
    m.initialize(0.0).unwrap();
    m
}

fn fixed() -> FarmParams {
    FarmParams {
        platform: PlatformParams {
            fixed: true,
            ..Default::default()
        },
        ..Default::default()
    }
}

#[test]
fn grid_sizes_match_fowfsim() {
    let m = model(
        FarmParams::default(),
        WindField::Constant { u: 14.0, v: 0.0 },
    );
    let sizes: Vec<usize> = (0..3).map(|i| m.wake_grid(i).nodes()).collect();
    assert_eq!(sizes, vec![39, 32, 25]);
    assert!((m.wake_grid(0).length() - 4528.125).abs() < 1e-9);
    assert_eq!(m.state_len(), 15 + 4 * 96);
}

#[test]
fn w6_aligned_row_steady_inflow_initial_and_dynamic() {
    for init in [WakeInit::Steady, WakeInit::Freestream] {
        let mut p = fixed();
        p.wake.initial = init;
        let mut m = model(p, WindField::Constant { u: 14.0, v: 0.0 });
        for k in 0..1800 {
            m.step(k as f64, 1.0).unwrap();
        }
        let v: Vec<f64> = m.all_outputs().iter().map(|o| o.inflow[0]).collect();
        assert!((v[0] - 14.0).abs() < 1e-12);
        // Discretised wake (W4 is 0.025 m/s below the analytic 7D value): within 0.05 m/s.
        assert!((v[1] - 11.329).abs() < 0.05, "{init:?}: V2 {}", v[1]);
        assert!((v[2] - 10.548).abs() < 0.05, "{init:?}: V3 {}", v[2]);
    }
}

#[test]
fn steady_initialisation_is_the_analytic_w6() {
    let m = model(fixed(), WindField::Constant { u: 14.0, v: 0.0 });
    let v: Vec<f64> = m.all_outputs().iter().map(|o| o.inflow[0]).collect();
    // The centred rotors' averages are exact (D17; FOWFSim-Dyn's 10-point rule: 11.334, 10.555).
    assert!((v[1] - 11.329).abs() < 5e-3, "{v:?}");
    assert!((v[2] - 10.548).abs() < 5e-3, "{v:?}");
    // The same with a 400-point rule.
    let mut fine = fixed();
    fine.wake.rotor_points = 400;
    let f = model(fine, WindField::Constant { u: 14.0, v: 0.0 });
    for (i, o) in f.all_outputs().iter().enumerate() {
        assert!(
            (o.inflow[0] - v[i]).abs() < 1e-3,
            "{i}: {} vs {}",
            o.inflow[0],
            v[i]
        );
    }
}

#[test]
fn v7_free_floating_turbine_settles_at_the_surge_equilibrium() {
    let mut m = model(
        FarmParams::default(),
        WindField::Constant { u: 14.0, v: 0.0 },
    );
    for k in 0..900 {
        m.step(4.0 * k as f64, 4.0).unwrap();
    }
    let o = m.outputs(0);
    assert!((o.position[0] - 90.92).abs() < 0.1, "x1 {}", o.position[0]);
    assert!((o.thrust[0] - 1.2574e6).abs() < 1e3);
    assert!(o.position[1].abs() < 1e-9);
}

#[test]
fn results_do_not_depend_on_the_communication_step() {
    let run = |h: f64| {
        let mut m = model(
            FarmParams::default(),
            WindField::Constant { u: 14.0, v: 0.0 },
        );
        let n = (200.0 / h).round() as usize;
        for k in 0..n {
            m.step(k as f64 * h, h).unwrap();
        }
        m.outputs(2).position[0]
    };
    // 0.5 s steps and 2 s steps (4 sub-steps of 0.5 s) follow the same RK4 path.
    assert!((run(0.5) - run(2.0)).abs() < 1e-9);
    assert!((run(0.5) - run(0.3)).abs() < 1e-3);
}

#[test]
fn yaw_pushes_the_platform_toward_positive_y_and_deflects_the_wake_negative() {
    let mut m = model(
        FarmParams::default(),
        WindField::Constant { u: 14.0, v: 0.0 },
    );
    m.set_controls(
        0,
        Controls {
            yaw: 10f64.to_radians(),
            ..Controls::default()
        },
    )
    .unwrap();
    for k in 0..1500 {
        m.step(2.0 * k as f64, 2.0).unwrap();
    }
    let y = m.outputs(0).position[1];
    assert!((y - 75.83).abs() < 1.0, "y_eq at 10 deg: {y}");
    let wake_y = m.wake_view(0).sample(882.0).unwrap()[0];
    assert!(wake_y < -5.0, "{wake_y}");
}

#[test]
fn rotor_mode_holds_the_stall_trim_briefly() {
    let p = FarmParams {
        actuation: ActuationMode::Rotor,
        ..fixed()
    };
    let mut m = FarmModel::new(
        &Layout::grid(&crate::GridLayout {
            rows: 1,
            columns: 1,
            spacing_x: 882.0,
            spacing_y: 882.0,
            initial_offset_x: 0.0,
            initial_offset_y: 0.0,
        })
        .unwrap(),
        p,
        WindField::Constant { u: 14.0, v: 0.0 },
        Arc::new(CpCtTable::fowfsim()),
    )
    .unwrap();
    m.initialize(0.0).unwrap();
    let o = *m.outputs(0);
    assert!((o.power - 5.0e6).abs() < 2e4, "{}", o.power);
    assert!((o.ct - 0.6961).abs() < 2e-3, "{}", o.ct);
    m.step(0.0, 1.0).unwrap();
    assert!((m.outputs(0).rotor_speed - o.rotor_speed).abs() < 0.01);
}

#[test]
fn bad_inputs_are_rejected() {
    let mut m = model(
        FarmParams::default(),
        WindField::Constant { u: 14.0, v: 0.0 },
    );
    let e = m
        .set_controls(
            1,
            Controls {
                yaw: f64::NAN,
                ..Controls::default()
            },
        )
        .unwrap_err();
    assert!(e.to_string().contains("turbine 2: yaw = NaN"), "{e}");
    assert!(m.step(0.0, 0.0).is_err());
    assert!(m.step(0.0, -1.0).is_err());
    let mut p = FarmParams::default();
    p.mooring.line_length = -1.0;
    assert!(
        FarmModel::new(
            &Layout::paper_1x3(),
            p,
            WindField::Constant { u: 14.0, v: 0.0 },
            Arc::new(CpCtTable::fowfsim())
        )
        .is_err()
    );
}

#[test]
fn fused_rk4_is_classical_rk4() {
    // The stage-by-stage fold must give exactly the textbook sequence of full evaluations.
    let mut m = model(
        FarmParams::default(),
        WindField::Constant { u: 14.0, v: 0.5 },
    );
    m.set_controls(
        0,
        Controls {
            yaw: 0.2,
            ..Controls::default()
        },
    )
    .unwrap();
    m.step(0.0, 20.0).unwrap();
    let mut r = m.clone();
    let (t, dt) = (20.0, 0.5);
    rebuild_candidates(&m.ctx, &m.state, &mut m.scratch, true);
    m.rk4(t, dt);
    let s0 = r.state.clone();
    let len = s0.len();
    let mut k = vec![vec![0.0; len]; 4];
    let mut tmp = s0.clone();
    rebuild_candidates(&r.ctx, &r.state, &mut r.scratch, true);
    for (stage, (ts, a)) in [
        (t, 0.5 * dt),
        (t + 0.5 * dt, 0.5 * dt),
        (t + 0.5 * dt, dt),
        (t + dt, 0.0),
    ]
    .into_iter()
    .enumerate()
    {
        let input = if stage == 0 { s0.clone() } else { tmp.clone() };
        evaluate(
            &r.ctx,
            &r.wind,
            &r.controls,
            ts,
            &input,
            &mut k[stage],
            &mut r.scratch,
            None,
        );
        for i in 0..len {
            tmp[i] = s0[i] + a * k[stage][i];
        }
    }
    let c = dt / 6.0;
    for i in 0..len {
        assert_eq!(
            m.state[i],
            s0[i] + c * (k[0][i] + 2.0 * (k[1][i] + k[2][i]) + k[3][i]),
            "state {i}"
        );
    }
}

#[test]
fn all_finite_finds_any_bad_value() {
    for len in [0, 1, 7, 8, 9, 23] {
        let v = vec![1.5; len];
        assert!(all_finite(&v));
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            for at in 0..len {
                let mut w = v.clone();
                w[at] = bad;
                assert!(!all_finite(&w), "len {len}, {bad} at {at}");
            }
        }
    }
}

#[test]
fn culling_changes_no_number() {
    // A 3x3 grid whose rows are 3D apart: the candidate lists keep every pair that the
    // truncation test can accept, so a scan over all wakes gives the same inflow.
    let l = Layout::grid(&crate::GridLayout {
        rows: 3,
        columns: 3,
        spacing_x: 882.0,
        spacing_y: 378.0,
        initial_offset_x: 84.0,
        initial_offset_y: 0.0,
    })
    .unwrap();
    let mut m = FarmModel::new(
        &l,
        FarmParams::default(),
        WindField::Constant { u: 14.0, v: 0.5 },
        Arc::new(CpCtTable::fowfsim()),
    )
    .unwrap();
    m.initialize(0.0).unwrap();
    for k in 0..100 {
        m.step(k as f64, 1.0).unwrap();
    }
    let w = m.freestream();
    for i in 0..9 {
        let o = m.outputs(i);
        let full = super::inflow::inflow(
            &m.ctx,
            &m.state,
            &m.scratch.boundary,
            &m.scratch.source_deficit,
            None,
            o.position,
            63.0,
            i,
            &w,
        );
        assert!((full[0] - o.inflow[0]).abs() < 1e-12 && (full[1] - o.inflow[1]).abs() < 1e-12);
    }
}

#[test]
fn superposition_rules_order_the_third_turbine_inflow() {
    // Two wakes reach turbine 3 of the aligned row: for positive deficits the linear sum is at
    // least the root sum of squares, which is at least the largest single deficit; turbine 2
    // sees one wake only, so every rule gives it the same inflow.
    let speeds: Vec<(f64, f64)> = [
        crate::wake::Superposition::Linear,
        crate::wake::Superposition::RootSumSquare,
        crate::wake::Superposition::Maximum,
    ]
    .into_iter()
    .map(|rule| {
        let mut p = fixed();
        p.wake.superposition = rule;
        let m = model(p, WindField::Constant { u: 14.0, v: 0.0 });
        let speed = |i: usize| m.outputs(i).inflow[0].hypot(m.outputs(i).inflow[1]);
        (speed(1), speed(2))
    })
    .collect();
    let (lin, rss, max) = (speeds[0], speeds[1], speeds[2]);
    assert!(
        (lin.0 - rss.0).abs() < 1e-9 && (max.0 - rss.0).abs() < 1e-9,
        "{speeds:?}"
    );
    assert!(lin.1 < rss.1 - 0.05 && rss.1 < max.1 - 0.05, "{speeds:?}");
}

/// The steady state of a lone free-floating turbine is the axial-induction equilibrium of
/// `trim.rs` (thrust against mooring), for several yaws.
#[test]
fn the_steady_state_of_one_turbine_is_its_mooring_equilibrium() {
    let layout = Layout {
        sites: vec![crate::Site {
            neutral: [0.0, 0.0],
            initial: Some([84.0, 0.0]),
        }],
    };
    for yaw_deg in [0.0f64, 10.0, 20.0, -30.0] {
        let yaw = yaw_deg.to_radians();
        let p = FarmParams {
            actuation: ActuationMode::AxialInduction,
            ..FarmParams::default()
        };
        let mut m = FarmModel::new(
            &layout,
            p.clone(),
            WindField::Constant { u: 14.0, v: 0.0 },
            Arc::new(CpCtTable::fowfsim()),
        )
        .unwrap();
        m.solve_steady(0.0, 1e-6, |_, _| Controls {
            axial_induction: 0.3,
            yaw,
            ..Controls::default()
        })
        .unwrap();
        let (_, _, offset) = crate::trim::amode_equilibrium(&p, 14.0, 0.3, yaw).unwrap();
        let got = m.outputs(0).position;
        assert!(
            (got[0] - offset[0]).hypot(got[1] - offset[1]) < 1e-4,
            "yaw {yaw_deg}: {got:?} vs {offset:?}"
        );
    }
}

/// Downstream of a settled row, the steady state is where a long dynamic run settles (the
/// wakes are transported to their steady state; the platforms come to rest).
#[test]
fn the_steady_state_is_where_the_dynamic_farm_settles() {
    let p = FarmParams {
        actuation: ActuationMode::AxialInduction,
        ..FarmParams::default()
    };
    let controls = |i: usize| Controls {
        axial_induction: 0.3,
        yaw: [0.2, -0.15, 0.1][i],
        ..Controls::default()
    };
    let mut steady = model(p.clone(), WindField::Constant { u: 14.0, v: 0.0 });
    steady.solve_steady(0.0, 1e-6, |i, _| controls(i)).unwrap();
    let mut dynamic = model(p, WindField::Constant { u: 14.0, v: 0.0 });
    for i in 0..3 {
        dynamic.set_controls(i, controls(i)).unwrap();
    }
    dynamic.initialize(0.0).unwrap();
    for k in 0..3000 {
        dynamic.step(k as f64, 1.0).unwrap();
    }
    for i in 0..3 {
        let (a, b) = (steady.outputs(i), dynamic.outputs(i));
        let d = (a.position[0] - b.position[0]).hypot(a.position[1] - b.position[1]);
        assert!(
            d < 0.5,
            "turbine {}: {:?} vs {:?}",
            i + 1,
            a.position,
            b.position
        );
        // The method of lines sits 0.025 m/s below the analytic wake at 7 D (W4).
        assert!(
            (a.wind_normal - b.wind_normal).abs() < 0.06,
            "turbine {}: {} vs {}",
            i + 1,
            a.wind_normal,
            b.wind_normal
        );
    }
}

#[test]
fn the_steady_state_keeps_fixed_platforms_and_refuses_rotor_mode() {
    let mut p = fixed();
    p.actuation = ActuationMode::AxialInduction;
    let mut m = model(p, WindField::Constant { u: 14.0, v: 0.0 });
    let before: Vec<[f64; 2]> = m.all_outputs().iter().map(|o| o.position).collect();
    m.solve_steady(0.0, 1e-6, |_, _| Controls {
        axial_induction: 0.3,
        yaw: 0.3,
        ..Controls::default()
    })
    .unwrap();
    for (o, b) in m.all_outputs().iter().zip(&before) {
        assert_eq!(o.position, *b);
    }
    // W6: fixed aligned platforms, the steady inflows.
    let mut a = model(
        FarmParams {
            actuation: ActuationMode::AxialInduction,
            ..fixed()
        },
        WindField::Constant { u: 14.0, v: 0.0 },
    );
    a.solve_steady(0.0, 1e-6, |_, _| Controls {
        axial_induction: 0.3,
        ..Controls::default()
    })
    .unwrap();
    let v: Vec<f64> = a.all_outputs().iter().map(|o| o.inflow[0]).collect();
    assert!(
        (v[1] - 11.329).abs() < 5e-3 && (v[2] - 10.548).abs() < 5e-3,
        "{v:?}"
    );
    let mut r = model(
        FarmParams {
            actuation: ActuationMode::Rotor,
            ..FarmParams::default()
        },
        WindField::Constant { u: 14.0, v: 0.0 },
    );
    let e = r
        .solve_steady(0.0, 1e-6, |_, _| Controls::default())
        .unwrap_err();
    assert!(e.to_string().contains("axial-induction mode only"), "{e}");
}

#[test]
fn a_braked_rotor_stops_and_never_turns_backwards() {
    // The rated torque on a rotor in 4 m/s stops it within a minute; it then stays at zero
    // speed (no negative speed, no power), whatever the step.
    let p = FarmParams {
        actuation: ActuationMode::Rotor,
        ..fixed()
    };
    let mut m = model(p, WindField::Constant { u: 4.0, v: 0.0 });
    for i in 0..3 {
        let c = Controls {
            pitch: 0.0,
            generator_torque: Controls::default().generator_torque,
            ..m.controls(i)
        };
        m.set_controls(i, c).unwrap();
    }
    let mut stopped_at = None;
    for k in 0..300 {
        m.step(f64::from(k), 1.0).unwrap();
        for i in 0..3 {
            let o = m.outputs(i);
            assert!(o.rotor_speed >= 0.0, "t = {k} s: {}", o.rotor_speed);
            assert!(o.power >= 0.0, "t = {k} s: {}", o.power);
        }
        if stopped_at.is_none() && (0..3).all(|i| m.outputs(i).rotor_speed == 0.0) {
            stopped_at = Some(k);
        }
    }
    let k = stopped_at.expect("the rotors stop");
    assert!(k < 120, "stopped after {k} s");
    assert!((0..3).all(|i| m.outputs(i).rotor_speed == 0.0 && m.outputs(i).power == 0.0));
}
