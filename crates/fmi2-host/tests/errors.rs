//! `Fmu::open` / `Fmu::instantiate` failures: each names the file and the reason.

mod common;

use common::{Scratch, collecting_sink, copy_with_edited_xml, fmu_path, read_entry, write_zip};
use fmi2_host::{Fmu, HostError};

fn open_err(path: &std::path::Path) -> HostError {
    Fmu::open(path).expect_err("open must fail")
}

#[test]
fn missing_file() {
    let p = std::path::Path::new("/nonexistent/dir/none.fmu");
    let e = open_err(p);
    assert!(matches!(e, HostError::NotFound { .. }), "{e:?}");
    let msg = e.to_string();
    assert!(
        msg.contains("/nonexistent/dir/none.fmu") && msg.contains("does not exist"),
        "{msg}"
    );
}

#[test]
fn a_directory_is_not_readable_as_fmu() {
    let e = open_err(&std::env::temp_dir());
    assert!(matches!(e, HostError::Read { .. }), "{e:?}");
}

#[test]
fn not_a_zip() {
    let s = Scratch::new("notzip.fmu");
    std::fs::write(&s.0, b"this is not a zip archive at all, just text\n").unwrap();
    let e = open_err(&s.0);
    assert!(matches!(e, HostError::NotZip { .. }), "{e:?}");
    let msg = e.to_string();
    assert!(
        msg.contains(&*s.0.to_string_lossy()) && msg.contains("not a zip"),
        "{msg}"
    );
}

#[test]
fn zip_without_model_description() {
    let s = Scratch::new("noxml.fmu");
    write_zip(&s.0, &[("documentation/index.html", b"<html/>")]);
    let e = open_err(&s.0);
    assert!(matches!(e, HostError::NoModelDescription { .. }), "{e:?}");
    assert!(e.to_string().contains("modelDescription.xml"), "{e}");
    assert!(e.to_string().contains(&*s.0.to_string_lossy()), "{e}");
}

#[test]
fn fmi_3_model_description() {
    let s = Scratch::new("fmi3.fmu");
    let xml = br#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="m" instantiationToken="{x}">
  <CoSimulation modelIdentifier="m"/>
  <ModelVariables><Float64 name="x" valueReference="1"/></ModelVariables>
</fmiModelDescription>"#;
    write_zip(&s.0, &[("modelDescription.xml", xml)]);
    let e = open_err(&s.0);
    assert!(
        matches!(e, HostError::FmiVersion { found: Some(ref v), .. } if v == "3.0"),
        "{e:?}"
    );
    let msg = e.to_string();
    assert!(
        msg.contains("fmiVersion=\"3.0\"") && msg.contains("2.0"),
        "{msg}"
    );
}

#[test]
fn malformed_xml_has_line_and_column() {
    let s = Scratch::new("badxml.fmu");
    let xml = b"<fmiModelDescription fmiVersion=\"2.0\" modelName=\"m\" guid=\"g\">\n<ModelVariables>\n</Oops>\n</fmiModelDescription>";
    write_zip(&s.0, &[("modelDescription.xml", xml)]);
    let e = open_err(&s.0);
    match &e {
        HostError::Xml {
            line: Some(3),
            column: Some(_),
            ..
        } => {}
        other => panic!("{other:?}"),
    }
    assert!(e.to_string().contains("line 3"), "{e}");
}

#[test]
fn model_exchange_only() {
    let s = Scratch::new("me.fmu");
    let xml = br#"<fmiModelDescription fmiVersion="2.0" modelName="m" guid="g"><ModelExchange modelIdentifier="m"/><ModelVariables/><ModelStructure/></fmiModelDescription>"#;
    write_zip(&s.0, &[("modelDescription.xml", xml)]);
    let e = open_err(&s.0);
    assert!(matches!(e, HostError::NoCoSimulation { .. }), "{e:?}");
    assert!(e.to_string().contains("<CoSimulation>"), "{e}");
}

#[test]
fn binary_missing() {
    let s = Scratch::new("nobin.fmu");
    let xml = read_entry(&fmu_path("plant"), "modelDescription.xml");
    write_zip(
        &s.0,
        &[
            ("modelDescription.xml", xml.as_bytes()),
            ("binaries/win64/plant.dll", b"MZ"),
        ],
    );
    let e = open_err(&s.0);
    assert!(matches!(e, HostError::MissingBinary { .. }), "{e:?}");
    let msg = e.to_string();
    assert!(msg.contains("binaries/linux64/plant.so"), "{msg}");
    assert!(msg.contains("win64"), "{msg}");
}

#[test]
fn binary_that_is_not_a_library() {
    let s = Scratch::new("badbin.fmu");
    let xml = read_entry(&fmu_path("plant"), "modelDescription.xml");
    write_zip(
        &s.0,
        &[
            ("modelDescription.xml", xml.as_bytes()),
            ("binaries/linux64/plant.so", b"not an ELF file"),
        ],
    );
    let e = open_err(&s.0);
    assert!(matches!(e, HostError::Load { .. }), "{e:?}");
    assert!(e.to_string().contains("binaries/linux64/plant.so"), "{e}");
}

#[test]
fn unsafe_entry_names_are_refused() {
    let s = Scratch::new("slip.fmu");
    let xml = read_entry(&fmu_path("plant"), "modelDescription.xml");
    write_zip(
        &s.0,
        &[
            ("modelDescription.xml", xml.as_bytes()),
            ("binaries/linux64/plant.so", b"x"),
            ("resources/../../escape.txt", b"x"),
        ],
    );
    let e = open_err(&s.0);
    assert!(matches!(e, HostError::UnsafeEntry { .. }), "{e:?}");
    assert!(e.to_string().contains("escape.txt"), "{e}");
}

#[test]
fn guid_mismatch_fails_instantiate_with_the_fmus_message() {
    let s = Scratch::new("guid.fmu");
    let src = fmu_path("controller");
    copy_with_edited_xml(&src, &s.0, |xml| {
        let start = xml.find("guid=\"").unwrap() + 6;
        let end = start + xml[start..].find('"').unwrap();
        format!(
            "{}{{00000000-0000-0000-0000-000000000000}}{}",
            &xml[..start],
            &xml[end..]
        )
    });
    let fmu = Fmu::open(&s.0).unwrap();
    let (sink, log) = collecting_sink();
    let e = fmu.instantiate("turbine_9", false, sink).unwrap_err();
    assert!(matches!(e, HostError::Instantiate { .. }), "{e:?}");
    let msg = e.to_string();
    assert!(msg.contains("GUID"), "{msg}");
    assert!(msg.contains("turbine_9"), "{msg}");
    assert!(msg.contains(&*s.0.to_string_lossy()), "{msg}");
    assert!(
        log.lock()
            .unwrap()
            .iter()
            .any(|r| r.message.contains("GUID"))
    );
}

#[test]
fn instance_name_with_nul_is_refused() {
    let fmu = Fmu::open(&fmu_path("controller")).unwrap();
    let e = fmu
        .instantiate("a\0b", false, fmi2_host::null_sink())
        .unwrap_err();
    assert!(matches!(e, HostError::InvalidInstanceName { .. }), "{e:?}");
}

#[test]
fn library_without_fmi_functions_lists_every_missing_symbol() {
    // Any shared library without fmi2* exports will do; libm is on every glibc system.
    let candidates = [
        "/lib/x86_64-linux-gnu/libm.so.6",
        "/usr/lib/x86_64-linux-gnu/libm.so.6",
        "/lib/aarch64-linux-gnu/libm.so.6",
        "/usr/lib/aarch64-linux-gnu/libm.so.6",
        "/lib64/libm.so.6",
        "/usr/lib64/libm.so.6",
    ];
    let Some(libm) = candidates
        .iter()
        .find(|p| std::path::Path::new(p).is_file())
    else {
        eprintln!("no libm.so.6 found in {candidates:?}; skipping");
        return;
    };
    let so = std::fs::read(libm).unwrap();
    let s = Scratch::new("nosyms.fmu");
    let xml = read_entry(&fmu_path("plant"), "modelDescription.xml");
    write_zip(
        &s.0,
        &[
            ("modelDescription.xml", xml.as_bytes()),
            ("binaries/linux64/plant.so", &so),
        ],
    );
    let e = open_err(&s.0);
    match &e {
        HostError::MissingSymbols { missing, .. } => assert_eq!(missing.len(), 34),
        other => panic!("{other:?}"),
    }
    let msg = e.to_string();
    assert!(msg.contains("does not export 34 of the 34"), "{msg}");
    assert!(
        msg.contains("fmi2GetTypesPlatform") && msg.contains("fmi2GetStringStatus"),
        "{msg}"
    );
}
