use super::*;
use crate::scenario::Value;
use std::path::Path;

const SSD: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<s:SystemStructureDescription xmlns:s="http://ssp-standard.org/SSP1/SystemStructureDescription"
    xmlns:c="http://ssp-standard.org/SSP1/SystemStructureCommon"
    xmlns:v="http://ssp-standard.org/SSP1/SystemStructureParameterValues"
    xmlns:o="http://opensimulationplatform.com/SSP/OSPAnnotations" version="1.0" name="two">
  <s:System name="two">
    <s:Elements>
      <s:Component name="a" source="resources/shapes.fmu" type="application/x-fmu-sharedlibrary">
        <s:Connectors><s:Connector name="count" kind="output"><c:Integer/></s:Connector></s:Connectors>
        <s:ParameterBindings>
          <s:ParameterBinding>
            <s:ParameterValues>
              <v:ParameterSet version="1.0" name="p"><v:Parameters>
                <v:Parameter name="k"><v:Real value="2.5"/></v:Parameter>
                <v:Parameter name="n0"><v:Integer value="3"/></v:Parameter>
                <v:Parameter name="flag"><v:Boolean value="true"/></v:Parameter>
                <v:Parameter name="label"><v:String value="x &amp; &quot;y&quot;"/></v:Parameter>
                <v:Parameter name="mode"><v:Enumeration value="fast"/></v:Parameter>
              </v:Parameters></v:ParameterSet>
            </s:ParameterValues>
          </s:ParameterBinding>
          <s:ParameterBinding source="extra.ssv" prefix="sub."/>
        </s:ParameterBindings>
        <s:Annotations><c:Annotation type="com.opensimulationplatform"><o:StepSizeHint value="0.5"/></c:Annotation></s:Annotations>
      </s:Component>
      <s:Component name="b" source="resources/shapes.fmu"/>
    </s:Elements>
    <s:Connections>
      <s:Connection startElement="a" startConnector="count" endElement="b" endConnector="n"/>
    </s:Connections>
  </s:System>
  <s:DefaultExperiment startTime="1" stopTime="11">
    <s:Annotations><c:Annotation type="com.opensimulationplatform">
      <o:Algorithm><o:FixedStepAlgorithm baseStepSize="0.25"/></o:Algorithm>
    </c:Annotation></s:Annotations>
  </s:DefaultExperiment>
</s:SystemStructureDescription>
"#;

const SSV: &str = r#"<ssv:ParameterSet xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" name="x">
  <ssv:Parameters>
    <ssv:Parameter name="gain"><ssv:Real value="-1e-7"/></ssv:Parameter>
  </ssv:Parameters>
</ssv:ParameterSet>"#;

fn sources(source: &str) -> Result<(String, String), SsvError> {
    match source {
        "extra.ssv" => Ok(("extra.ssv".into(), SSV.into())),
        other => Err(SsvError::new(format!("no {other}"))),
    }
}

fn parse(text: &str) -> Result<System, SspError> {
    parse_ssd(text, "t.ssd", &sources)
}

#[test]
fn any_prefix_every_parameter_type_sources_hints_and_the_experiment() {
    let s = parse(SSD).unwrap();
    assert_eq!(
        (s.name.as_str(), s.start_time, s.stop_time, s.step),
        ("two", 1.0, Some(11.0), Some(0.25))
    );
    assert_eq!(s.components.len(), 2);
    let a = &s.components[0];
    assert_eq!(
        (a.name.as_str(), a.source.as_str(), a.step_hint, a.line),
        ("a", "resources/shapes.fmu", Some(0.5), 8)
    );
    assert_eq!(a.parameters["k"], Value::Real(2.5));
    assert_eq!(a.parameters["n0"], Value::Int(3));
    assert_eq!(a.parameters["flag"], Value::Bool(true));
    assert_eq!(a.parameters["label"], Value::Str("x & \"y\"".into()));
    assert_eq!(a.parameters["mode"], Value::Str("fast".into()));
    assert_eq!(a.parameters["sub.gain"], Value::Real(-1e-7));
    assert!(s.components[1].parameters.is_empty());
    assert_eq!(s.connections.len(), 1);
    assert_eq!(s.connections[0].end_connector, "n");
}

#[test]
fn the_translation_is_a_scenario_with_every_value_exact() {
    let mut s = parse(SSD).unwrap();
    s.base = Path::new("/x/sys").to_path_buf();
    let text = s.to_scenario(Path::new("/x"), None, None).unwrap();
    let file = crate::scenario::ScenarioFile::parse(Path::new("/x/scenario.toml"), text.clone())
        .unwrap_or_else(|e| panic!("{e}\n{text}"));
    let sc = &file.scenario;
    assert_eq!(
        (sc.run.start_time, sc.run.stop_time, sc.run.step),
        (1.0, 11.0, 0.25)
    );
    assert_eq!(sc.fmu.len(), 1);
    assert_eq!(sc.fmu[0].path.get_ref(), "sys/resources/shapes.fmu");
    assert_eq!(sc.instance[0].decimation, 2);
    let p = &sc.instance[0].parameters;
    assert_eq!(p["sub.gain"].get_ref(), &Value::Real(-1e-7));
    assert_eq!(p["label"].get_ref(), &Value::Str("x & \"y\"".into()));
    assert_eq!(sc.connection[0].from.get_ref(), "a.count");
    assert_eq!(sc.connection[0].to.get_ref(), "b.n");
    // The command line overrides the file.
    let text = s
        .to_scenario(Path::new("/x"), Some(0.5), Some(3.0))
        .unwrap();
    assert!(
        text.contains("step = 0.5") && text.contains("stop_time = 3.0"),
        "{text}"
    );
}

#[test]
fn what_the_reader_refuses_is_named_with_its_line() {
    let cases: [(&str, &str, &str); 8] = [
        (
            r#"<s:Connection startElement="a" startConnector="count" endElement="b" endConnector="n"/>"#,
            r#"<s:Connection startElement="a" startConnector="count" endElement="b" endConnector="n"><c:LinearTransformation factor="2"/></s:Connection>"#,
            "transformations are not supported",
        ),
        (
            r#"<s:Connection startElement="a" startConnector="count" endElement="b" endConnector="n"/>"#,
            r#"<s:Connection startConnector="count" endElement="b" endConnector="n"/>"#,
            "system's own connectors",
        ),
        (
            r#"<s:Component name="b" source="resources/shapes.fmu"/>"#,
            r#"<s:System name="sub"/>"#,
            "nested",
        ),
        (
            r#"<v:Real value="2.5"/>"#,
            r#"<v:Real value="NaN"/>"#,
            "not a finite number",
        ),
        (
            r#"<v:Integer value="3"/>"#,
            r#"<v:Integer value="3000000000"/>"#,
            "32 bits",
        ),
        (
            r#"<s:ParameterBinding source="extra.ssv" prefix="sub."/>"#,
            r#"<s:ParameterBinding source="missing.ssv"/>"#,
            "no missing.ssv",
        ),
        (
            r#"<s:Component name="b" source="resources/shapes.fmu"/>"#,
            r#"<s:Component name="b.c" source="resources/shapes.fmu"/>"#,
            "letters, digits",
        ),
        (
            r#"<s:Component name="b" source="resources/shapes.fmu"/>"#,
            r#"<s:Component name="b" source="x.jar" type="application/java-archive"/>"#,
            "only FMUs",
        ),
    ];
    for (from, to, says) in cases {
        let text = SSD.replacen(from, to, 1);
        assert_ne!(text, SSD, "{from}");
        let line = text.lines().position(|l| l.contains(to)).unwrap() + 1;
        let e = parse(&text).unwrap_err();
        assert!(e.message.contains(says), "{to}: {e}");
        assert_eq!(e.line, Some(line), "{to}: {e}");
        assert!(e.to_string().starts_with(&format!("t.ssd:{line}: ")), "{e}");
    }
    let e = parse("<ssd:SystemStructureDescription><ssd:System name=\"a\">").unwrap_err();
    assert!(e.message.contains("malformed XML"), "{e}");
    let e = parse("<fmiModelDescription/>").unwrap_err();
    assert!(e.message.contains("root element"), "{e}");
}

#[test]
fn a_missing_step_or_a_hint_off_the_grid_is_refused() {
    let s = parse(&SSD.replace(r#"<o:FixedStepAlgorithm baseStepSize="0.25"/>"#, "")).unwrap();
    let e = s.to_scenario(Path::new("/x"), None, None).unwrap_err();
    assert!(e.message.contains("--step"), "{e}");
    assert!(s.to_scenario(Path::new("/x"), Some(0.5), None).is_ok());
    let e = s.to_scenario(Path::new("/x"), Some(0.3), None).unwrap_err();
    assert!(
        e.message.contains("whole multiple") && e.line == Some(8),
        "{e}"
    );
    let s = parse(&SSD.replace(r#" stopTime="11""#, "")).unwrap();
    let e = s.to_scenario(Path::new("/x"), None, None).unwrap_err();
    assert!(e.message.contains("--stop-time"), "{e}");
}

#[test]
fn reals_are_written_to_read_back_exactly() {
    let mut x = 0x1234_5678_9abc_def0_u64;
    let mut values = vec![
        0.0,
        -0.0,
        1.0,
        0.1,
        1e-7,
        -3.5e300,
        5e-324,
        1e16,
        9.999_999e15,
        f64::MAX,
    ];
    for _ in 0..2000 {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        let v = f64::from_bits(x);
        if v.is_finite() {
            values.push(v);
        }
    }
    for v in values {
        let t = real_text(v);
        assert_eq!(
            t.parse::<f64>().unwrap().to_bits(),
            v.to_bits(),
            "{v:e} -> {t}"
        );
        assert!(t.len() < 26, "{t}");
    }
}

#[test]
fn review_findings_stay_fixed() {
    // Values of the system itself would be dropped or land on the wrong component.
    let text = SSD.replacen(
        "    <s:Elements>",
        "    <s:ParameterBindings><s:ParameterBinding source=\"extra.ssv\"/></s:ParameterBindings>\n    <s:Elements>",
        1,
    );
    let e = parse(&text).unwrap_err();
    assert!(
        e.message.contains("of the system itself") && e.line == Some(7),
        "{e}"
    );
    // Names the master cannot hold are refused at their SSD line.
    let e = parse(&SSD.replace("name=\"b\" source", "name=\"Engine 1\" source")).unwrap_err();
    assert!(e.message.contains("letters, digits"), "{e}");
    // A name with a line break cannot inject TOML; a percent-escaped source is decoded.
    let mut s = parse(&SSD.replace(
        "version=\"1.0\" name=\"two\"",
        "version=\"1.0\" name=\"two&#10;[[fmu]]\"",
    ))
    .unwrap();
    s.components[0]
        .parameters
        .insert("we\"ird\nkey".into(), Value::Str("a\u{1}b".into()));
    s.components[0].source = "resources/my%20shapes.fmu".into();
    s.base = Path::new("/x/sys").to_path_buf();
    let text = s.to_scenario(Path::new("/x"), None, None).unwrap();
    let table: toml::Table = text.parse().unwrap_or_else(|e| panic!("{e}\n{text}"));
    // Two sources (no injected third [[fmu]]).
    assert_eq!(table["fmu"].as_array().unwrap().len(), 2, "{text}");
    assert!(text.contains("sys/resources/my shapes.fmu"), "{text}");
    let p = &table["instance"].as_array().unwrap()[0]["parameters"];
    assert_eq!(p["we\"ird\nkey"].as_str(), Some("a\u{1}b"));
    // Overrides must be finite, the step positive, the stop after the start.
    for (step, stop) in [
        (Some(f64::NAN), None),
        (Some(0.0), None),
        (None, Some(f64::INFINITY)),
        (None, Some(0.5)),
    ] {
        assert!(
            s.to_scenario(Path::new("/x"), step, stop).is_err(),
            "{step:?} {stop:?}"
        );
    }
}

#[test]
fn an_existing_folder_is_not_emptied_unless_an_unpack_made_it() {
    let tmp = tempfile::tempdir().unwrap();
    let ssp = tmp.path().join("x.ssp");
    let mut zip = zip::ZipWriter::new(std::fs::File::create(&ssp).unwrap());
    zip.start_file(
        "SystemStructure.ssd",
        zip::write::SimpleFileOptions::default(),
    )
    .unwrap();
    std::io::Write::write_all(&mut zip, SSD.as_bytes()).unwrap();
    zip.finish().unwrap();
    let mine = tmp.path().join("ssp");
    std::fs::create_dir_all(&mine).unwrap();
    std::fs::write(mine.join("keep.txt"), "user data").unwrap();
    let e = read(&ssp, &mine).unwrap_err();
    assert!(
        e.message.contains("was not unpacked by orchestrator"),
        "{e}"
    );
    assert!(mine.join("keep.txt").exists());
    let fresh = tmp.path().join("fresh");
    // Twice: the second run may empty what the first unpacked. (The SSD names an .ssv that the
    // archive lacks, so reading stops there, after unpacking.)
    for _ in 0..2 {
        let e = read(&ssp, &fresh).unwrap_err();
        assert!(e.message.contains("extra.ssv"), "{e}");
    }
}

#[test]
fn attributes_keep_tabs_and_line_breaks() {
    assert_eq!(
        super::write::attr_for_tests("a\tb\nc\r\"<&"),
        "a&#9;b&#10;c&#13;&quot;&lt;&amp;"
    );
}

#[test]
fn the_translation_parses_back_to_the_scenario_it_was_built_from() {
    let mut s = parse(SSD).unwrap();
    s.base = Path::new("/x/sys").to_path_buf();
    let mut odd = s.clone();
    odd.name = "two\n[[fmu]]".into();
    let p = &mut odd.components[0].parameters;
    p.insert(
        "we\"ird\nkey".into(),
        Value::Str("a\u{1}b\n[[instance]]\n'''\"\"\"".into()),
    );
    p.insert("tiny".into(), Value::Real(5e-324));
    p.insert("huge".into(), Value::Real(-f64::MAX));
    p.insert("zero".into(), Value::Real(-0.0));
    p.insert("big".into(), Value::Int(i64::MIN));
    odd.components[1].source = "resources/my%20sh\"apes\\.fmu".into();
    for system in [s, odd] {
        let text = system.to_scenario(Path::new("/x"), None, None).unwrap();
        assert!(
            text.starts_with("# Translated by `orchestrator run` from t.ssd (SSP system 'two"),
            "{text}"
        );
        let path = Path::new("/x/scenario.toml");
        let file = crate::scenario::ScenarioFile::parse(path, text.clone())
            .unwrap_or_else(|e| panic!("{e}\n{text}"));
        let built = system.translation(Path::new("/x"), None, None).unwrap();
        assert_eq!(file.scenario, built.scenario, "{text}");
        // Reals read back to the same bits (`==` would let -0.0 be 0.0).
        for (a, b) in file.scenario.instance.iter().zip(&built.scenario.instance) {
            for (k, v) in &a.parameters {
                if let (Value::Real(x), Value::Real(y)) = (v.get_ref(), b.parameters[k].get_ref()) {
                    assert_eq!(x.to_bits(), y.to_bits(), "{k}");
                }
            }
        }
        assert!(text.contains("[[instance]]  # line 8\n"), "{text}");
        assert!(text.contains("[[connection]]  # line 29\n"), "{text}");
    }
}
