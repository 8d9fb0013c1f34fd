//! The project's own FMUs (`cargo xtask package all`) driven through `fmi2-host`: both
//! modelDescriptions as an importer reads them, the plant's run and refused inputs, independent
//! controller instances from one library, instance lifetimes, calls in the wrong state.

mod common;

use common::fmu_path;
use fmi2_host::memory_sink as collecting_sink;
use fmi2_host::{Causality, Fmu, Outcome, Status, VariableType, null_sink};

fn vr(fmu: &Fmu, name: &str) -> u32 {
    fmu.model_description()
        .variable(name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .value_reference
}

#[test]
fn model_descriptions_of_both_fmus() {
    let plant = Fmu::open(&fmu_path("plant")).unwrap();
    let md = plant.model_description();
    assert_eq!(md.fmi_version, "2.0");
    assert_eq!(md.model_identifier(), Some("plant"));
    assert!(md.guid.starts_with('{') && md.guid.ends_with('}'));
    let cs = md.co_simulation.as_ref().unwrap();
    assert!(cs.can_handle_variable_communication_step_size);
    assert!(!cs.can_be_instantiated_only_once_per_process);
    let yaw3 = md.variable("turbine[3].yaw").expect("turbine[3].yaw");
    assert_eq!(yaw3.causality, Causality::Input);
    assert!(yaw3.start_real().is_some());
    assert_eq!(yaw3.unit(), Some("rad"));
    let power = md.variable("farm.power").expect("farm.power");
    assert_eq!(power.causality, Causality::Output);
    assert_eq!(power.unit(), Some("W"));
    assert!(md.unit_definition("W").is_some());
    assert_eq!(
        md.model_structure.outputs.len(),
        md.outputs().len(),
        "one Unknown per output"
    );
    assert!(md.default_experiment.unwrap().step_size.is_some());
    assert_eq!(plant.path(), fmu_path("plant").as_path());
    assert!(plant.unpacked_dir().join("modelDescription.xml").is_file());
    assert!(plant.resource_uri().starts_with("file:///"));
    assert!(plant.resource_uri().ends_with("/resources"));

    let ctrl = Fmu::open(&fmu_path("controller")).unwrap();
    let md = ctrl.model_description();
    assert_eq!(md.model_identifier(), Some("controller"));
    let outs: Vec<&str> = md.outputs().iter().map(|v| v.name.as_str()).collect();
    for name in ["pitch", "generator_torque", "yaw"] {
        assert!(
            outs.contains(&name),
            "controller outputs {outs:?} lack {name}"
        );
    }
    let inputs: Vec<&str> = md.inputs().iter().map(|v| v.name.as_str()).collect();
    assert!(inputs.contains(&"wind_speed"), "{inputs:?}");
    assert!(!md.parameters().is_empty());
    for o in &md.model_structure.outputs {
        let v = md.variable_by_index(o.index).unwrap();
        assert_eq!(v.causality, Causality::Output);
        assert!(o.dependencies.is_some());
    }
}

#[test]
fn plant_runs_and_reports_bad_inputs() {
    let path = fmu_path("plant");
    let fmu = Fmu::open(&path).unwrap();
    let dir = fmu.unpacked_dir().to_path_buf();
    let md = fmu.model_description().clone();
    let (sink, log) = collecting_sink();
    let mut p = fmu.instantiate("plant_1", false, sink).unwrap();
    assert_eq!(p.name(), "plant_1");

    assert_eq!(
        p.set_integer(&[vr(&fmu, "wind.source")], &[0]),
        Ok(Outcome::Ok)
    );
    let mut source = [-1];
    p.get_integer(&[vr(&fmu, "wind.source")], &mut source)
        .unwrap();
    assert_eq!(source, [0]);
    // Boolean parameters answer their start values.
    let bools: Vec<_> = md
        .parameters()
        .into_iter()
        .filter(|v| v.is_boolean())
        .cloned()
        .collect();
    assert!(!bools.is_empty());
    let bool_vrs: Vec<u32> = bools.iter().map(|v| v.value_reference).collect();
    let mut got = vec![false; bool_vrs.len()];
    p.get_boolean(&bool_vrs, &mut got).unwrap();
    let want: Vec<bool> = bools.iter().map(|v| v.start_boolean().unwrap()).collect();
    assert_eq!(got, want);
    p.set_boolean(&bool_vrs, &want).unwrap();

    p.setup_experiment(None, 0.0, Some(600.0)).unwrap();
    p.enter_initialization_mode().unwrap();
    p.exit_initialization_mode().unwrap();

    let (names, outputs): (Vec<&str>, Vec<u32>) = md
        .outputs()
        .into_iter()
        .filter(|v| matches!(v.ty, VariableType::Real { .. }))
        .map(|v| (v.name.as_str(), v.value_reference))
        .unzip();
    assert!(outputs.len() > 10);
    let mut values = vec![f64::NAN; outputs.len()];
    let h = 1.0;
    for k in 0..5 {
        let out = p.do_step(k as f64 * h, h).unwrap();
        assert_eq!(out, Outcome::Ok, "step {k}");
        p.get_real(&outputs, &mut values).unwrap();
        for (v, name) in values.iter().zip(&names) {
            assert!(v.is_finite(), "{name} = {v} at step {k}");
        }
    }
    let mut x1 = [0.0];
    p.get_real(&[vr(&fmu, "turbine[1].x")], &mut x1).unwrap();
    assert!((84.0..=92.0).contains(&x1[0]), "turbine[1].x = {}", x1[0]);
    let mut power = [0.0];
    p.get_real(&[vr(&fmu, "farm.power")], &mut power).unwrap();
    assert!(power[0] > 0.0, "farm.power = {}", power[0]);

    let yaw3 = vr(&fmu, "turbine[3].yaw");
    assert_eq!(p.set_real(&[yaw3], &[0.05]), Ok(Outcome::Ok));
    p.do_step(5.0, h).unwrap();

    // NaN: the FMU rejects it and logs which variable; the Stop carries that message.
    let n_before = log.lock().unwrap().len();
    let stop = p.set_real(&[yaw3], &[f64::NAN]).unwrap_err();
    assert_eq!(stop.status, Status::Error);
    assert_eq!(stop.function, "fmi2SetReal");
    assert_eq!(stop.instance, "plant_1");
    let text = stop.to_string();
    assert!(
        text.starts_with("instance 'plant_1': fmi2SetReal returned fmi2Error: "),
        "{text}"
    );
    assert!(text.contains("turbine[3].yaw"), "{text}");
    let new: Vec<_> = log.lock().unwrap()[n_before..].to_vec();
    assert!(
        new.iter()
            .any(|r| r.status == Status::Error && r.message.contains("turbine[3].yaw")),
        "{new:?}"
    );

    // Length mismatch: rejected before the FMU sees it.
    let stop = p.set_real(&[yaw3, yaw3], &[0.0]).unwrap_err();
    assert_eq!(stop.function, "fmi2SetReal");
    assert!(
        stop.to_string().contains("2 value references but 1 values"),
        "{stop}"
    );
    let stop = p.get_real(&[yaw3], &mut []).unwrap_err();
    assert_eq!(stop.function, "fmi2GetReal");

    // A rejected set leaves the instance usable.
    p.do_step(6.0, h).unwrap();
    // Bad step size: error with the FMU's reason.
    let stop = p.do_step(7.0, -1.0).unwrap_err();
    assert_eq!(stop.function, "fmi2DoStep");
    assert!(
        stop.last_message
            .as_deref()
            .unwrap_or("")
            .contains("h = -1"),
        "{stop}"
    );

    assert_eq!(p.terminate(), Ok(Outcome::Ok));
    drop(p);
    drop(fmu);
    assert!(
        !dir.exists(),
        "unpacked folder {} not removed",
        dir.display()
    );
}

/// Controller inputs: start values, with `power_target` overridden.
fn controller_inputs(fmu: &Fmu, power_target: f64) -> (Vec<u32>, Vec<f64>) {
    let md = fmu.model_description();
    md.inputs()
        .iter()
        .map(|v| {
            let value = if v.name == "power_target" {
                power_target
            } else {
                v.start_real().unwrap()
            };
            (v.value_reference, value)
        })
        .unzip()
}

fn controller_outputs(fmu: &Fmu) -> Vec<u32> {
    fmu.model_description()
        .outputs()
        .iter()
        .filter(|v| v.is_real())
        .map(|v| v.value_reference)
        .collect()
}

#[test]
fn two_controller_instances_from_one_fmu_are_independent() {
    let fmu = Fmu::open(&fmu_path("controller")).unwrap();
    let (in_vrs, in_a) = controller_inputs(&fmu, 5.0e6);
    let (_, in_b) = controller_inputs(&fmu, 2.0e6);
    let out_vrs = controller_outputs(&fmu);
    let mut a = fmu.instantiate("turbine_1", false, null_sink()).unwrap();
    let mut b = fmu.instantiate("turbine_2", false, null_sink()).unwrap();
    for inst in [&mut a, &mut b] {
        inst.setup_experiment(None, 0.0, None).unwrap();
        inst.enter_initialization_mode().unwrap();
        inst.exit_initialization_mode().unwrap();
    }
    let steps = 8;
    let mut trace_a = Vec::new();
    let mut trace_b = Vec::new();
    let mut out = vec![0.0; out_vrs.len()];
    for k in 0..steps {
        let t = k as f64;
        a.set_real(&in_vrs, &in_a).unwrap();
        b.set_real(&in_vrs, &in_b).unwrap();
        a.do_step(t, 1.0).unwrap();
        b.do_step(t, 1.0).unwrap();
        a.get_real(&out_vrs, &mut out).unwrap();
        trace_a.push(out.clone());
        b.get_real(&out_vrs, &mut out).unwrap();
        trace_b.push(out.clone());
    }
    assert_ne!(
        trace_a, trace_b,
        "different power targets must give different commands"
    );
    drop(b);

    // A third instance, alone and on another thread, reproduces instance A exactly.
    let mut c = fmu.instantiate("turbine_3", false, null_sink()).unwrap();
    let (in_vrs2, out_vrs2, in_a2) = (in_vrs.clone(), out_vrs.clone(), in_a.clone());
    let trace_c = std::thread::spawn(move || {
        c.setup_experiment(None, 0.0, None).unwrap();
        c.enter_initialization_mode().unwrap();
        c.exit_initialization_mode().unwrap();
        let mut trace = Vec::new();
        let mut out = vec![0.0; out_vrs2.len()];
        for k in 0..steps {
            c.set_real(&in_vrs2, &in_a2).unwrap();
            c.do_step(k as f64, 1.0).unwrap();
            c.get_real(&out_vrs2, &mut out).unwrap();
            trace.push(out.clone());
        }
        c.terminate().unwrap();
        trace
    })
    .join()
    .unwrap();
    assert_eq!(trace_a, trace_c);

    // Wrong communication point: a warning, not a stop.
    let (sink, log) = collecting_sink();
    let mut w = fmu.instantiate("turbine_w", false, sink).unwrap();
    w.setup_experiment(None, 0.0, None).unwrap();
    w.enter_initialization_mode().unwrap();
    w.exit_initialization_mode().unwrap();
    assert_eq!(w.do_step(3.0, 1.0), Ok(Outcome::Warning));
    assert!(
        log.lock()
            .unwrap()
            .iter()
            .any(|r| r.status == Status::Warning),
        "the FMU logged the warning"
    );

    // Reset returns to the instantiated state; a second run gives the same result.
    a.reset().unwrap();
    a.setup_experiment(None, 0.0, None).unwrap();
    a.enter_initialization_mode().unwrap();
    a.exit_initialization_mode().unwrap();
    for k in 0..steps {
        a.set_real(&in_vrs, &in_a).unwrap();
        a.do_step(k as f64, 1.0).unwrap();
    }
    a.get_real(&out_vrs, &mut out).unwrap();
    assert_eq!(&out, trace_a.last().unwrap());
    a.terminate().unwrap();
}

#[test]
fn an_instance_outlives_its_fmu() {
    let fmu = Fmu::open(&fmu_path("controller")).unwrap();
    let dir = fmu.unpacked_dir().to_path_buf();
    let mut c = fmu.instantiate("alone", false, null_sink()).unwrap();
    drop(fmu);
    assert!(dir.is_dir(), "kept while an instance lives");
    c.setup_experiment(None, 0.0, None).unwrap();
    c.enter_initialization_mode().unwrap();
    c.exit_initialization_mode().unwrap();
    c.do_step(0.0, 1.0).unwrap();
    c.terminate().unwrap();
    drop(c);
    assert!(!dir.exists());
}

#[test]
fn calls_in_the_wrong_state_are_left_to_the_fmu() {
    let fmu = Fmu::open(&fmu_path("controller")).unwrap();
    let (sink, _log) = collecting_sink();
    let mut c = fmu.instantiate("early", false, sink).unwrap();
    let stop = c.do_step(0.0, 1.0).unwrap_err();
    assert_eq!(stop.status, Status::Error);
    assert!(
        stop.last_message
            .as_deref()
            .unwrap_or("")
            .contains("illegal call"),
        "{stop}"
    );
    // ... and the instance still works afterwards.
    c.setup_experiment(None, 0.0, None).unwrap();
    c.enter_initialization_mode().unwrap();
    c.exit_initialization_mode().unwrap();
    c.do_step(0.0, 1.0).unwrap();
}

/// The GLIBC symbol versions a shared library needs (`readelf --version-info`, binutils), as
/// (major, minor) pairs.
fn glibc_versions(so: &[u8]) -> Vec<(u32, u32)> {
    let tmp = tempfile::tempdir().unwrap();
    let path = tmp.path().join("lib.so");
    std::fs::write(&path, so).unwrap();
    let out = std::process::Command::new("readelf")
        .args(["--version-info", "--wide"])
        .arg(&path)
        .output()
        .expect("readelf (binutils) reads the binaries' symbol versions");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    let mut versions: Vec<(u32, u32)> = text
        .split_whitespace()
        .filter_map(|w| w.strip_prefix("GLIBC_"))
        .filter_map(|v| {
            let mut parts = v.split('.');
            Some((parts.next()?.parse().ok()?, parts.next()?.parse().ok()?))
        })
        .collect();
    versions.sort_unstable();
    versions.dedup();
    versions
}

/// Every packaged binary needs at most GLIBC_2.17 (manylinux2014): the FMUs load on RHEL 7+,
/// Ubuntu 14.04+ and most HPC clusters; the documentation says so.
#[test]
fn the_packaged_binaries_need_at_most_glibc_2_17() {
    for name in ["plant", "controller", "farm_controller"] {
        let file = std::fs::File::open(fmu_path(name)).unwrap();
        let mut zip = zip::ZipArchive::new(file).unwrap();
        let mut so = Vec::new();
        std::io::Read::read_to_end(
            &mut zip.by_name(&format!("binaries/linux64/{name}.so")).unwrap(),
            &mut so,
        )
        .unwrap();
        let versions = glibc_versions(&so);
        assert!(!versions.is_empty(), "{name}: no GLIBC versions found");
        let newest = *versions.last().unwrap();
        assert!(
            newest <= (2, 17),
            "{name}.so needs GLIBC_{}.{} (above 2.17): package with `cargo xtask package all` (cargo-zigbuild), not FOWF_NATIVE_FMU=1",
            newest.0,
            newest.1
        );
        let mut doc = String::new();
        std::io::Read::read_to_string(
            &mut zip.by_name("documentation/index.html").unwrap(),
            &mut doc,
        )
        .unwrap();
        assert!(doc.contains("glibc 2.17 or newer"), "{name}: {doc}");
    }
    // The check itself sees a host-glibc library (this test binary's libc needs are newer).
    let own = std::fs::read(std::env::current_exe().unwrap()).unwrap();
    assert!(glibc_versions(&own).last().is_some_and(|v| *v > (2, 17)));
}
