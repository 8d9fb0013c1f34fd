use super::*;

const XML: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="lag" guid="{8c4e810f-0000-0000-0000-000000000001}"
    variableNamingConvention="structured" numberOfEventIndicators="0">
  <ModelExchange modelIdentifier="lag_me"/>
  <CoSimulation modelIdentifier="lag" canHandleVariableCommunicationStepSize="1"
      canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="0" maxOutputDerivativeOrder="0"/>
  <UnitDefinitions>
    <Unit name="s"><BaseUnit s="1"/></Unit>
    <Unit name="W"><BaseUnit kg="1" m="2" s="-3"/><DisplayUnit name="MW" factor="1e-6"/></Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Power"><Real unit="W" min="0" max="1e7"/></SimpleType>
    <SimpleType name="Mode" description="operating mode"><Enumeration><Item name="off" value="1"/><Item name="idle" value="2"/><Item name="run" value="4" description="producing"/></Enumeration></SimpleType>
    <SimpleType name="Count"><Integer min="0"/></SimpleType>
    <SimpleType name="Flag"><Boolean/></SimpleType>
    <SimpleType name="Text"><String/></SimpleType>
  </TypeDefinitions>
  <LogCategories><Category name="logAll" description="everything"/><Category name="logStatusError"/></LogCategories>
  <DefaultExperiment startTime="0" stopTime="5" stepSize="0.01"/>
  <VendorAnnotations><Tool name="x"><Anything a="b"><Deeper/></Anything></Tool></VendorAnnotations>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="u" valueReference="0" causality="input" variability="continuous">
      <Real start="1" min="-INF" unit="s"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="y" valueReference="1" causality="output" initial="exact" description="the &quot;output&quot; &amp; more">
      <Real start="0" unit="W" displayUnit="MW"/>
      <Annotations><Tool name="t"><Note text="hi"/></Tool></Annotations>
    </ScalarVariable>
    <ScalarVariable name="k" valueReference="2" causality="parameter" variability="fixed" initial="exact"><Integer start="-3" min="-10" max="10"/></ScalarVariable>
    <ScalarVariable name="on" valueReference="3" causality="parameter" variability="tunable" initial="exact" canHandleMultipleSetPerTimeInstant="0">
      <Boolean start="1"/>
    </ScalarVariable>
    <ScalarVariable name="off" valueReference="4" causality="parameter" variability="fixed" initial="exact"><Boolean start="0"/></ScalarVariable>
    <ScalarVariable name="label" valueReference="5" causality="parameter" variability="fixed"><String start="a b"/></ScalarVariable>
    <ScalarVariable name="mode" valueReference="6" causality="parameter" variability="fixed"><Enumeration declaredType="Mode" start="2"/></ScalarVariable>
    <ScalarVariable name="internal" valueReference="7"><Annotations/><Real/><VendorExtension x="1"><Deep/></VendorExtension></ScalarVariable>
    <ScalarVariable name="flag" valueReference="8" causality="output" variability="discrete"><Boolean/></ScalarVariable>
    <ScalarVariable name="p" valueReference="9"><Real declaredType="Power" max="5e6"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs><Unknown index="2" dependencies=""/><Unknown index="9" dependencies="1 3" dependenciesKind="dependent fixed"/></Outputs>
    <InitialUnknowns><Unknown index="9"/></InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
"#;

#[test]
fn parses_a_full_document() {
    let md = parse(XML).unwrap();
    assert_eq!(md.fmi_version, "2.0");
    assert_eq!(md.model_name, "lag");
    assert_eq!(md.guid, "{8c4e810f-0000-0000-0000-000000000001}");
    assert_eq!(md.variable_naming_convention.as_deref(), Some("structured"));
    let cs = md.co_simulation.as_ref().unwrap();
    assert_eq!(cs.model_identifier, "lag");
    assert!(cs.can_handle_variable_communication_step_size);
    assert!(cs.can_not_use_memory_management_functions);
    assert!(!cs.can_get_and_set_fmu_state);
    assert!(!cs.needs_execution_tool);
    assert_eq!(md.model_identifier(), Some("lag"));
    assert_eq!(md.unit_definitions.len(), 2);
    let w = md.unit_definition("W").unwrap();
    let bu = w.base_unit.unwrap();
    assert_eq!((bu.kg, bu.m, bu.s, bu.rad), (1, 2, -3, 0));
    assert_eq!(bu.factor, 1.0);
    assert_eq!(w.display_units[0].name, "MW");
    assert_eq!(w.display_units[0].factor, 1e-6);
    assert_eq!(md.log_categories.len(), 2);
    assert_eq!(
        md.log_categories[0].description.as_deref(),
        Some("everything")
    );
    let de = md.default_experiment.unwrap();
    assert_eq!(de.stop_time, Some(5.0));
    assert_eq!(de.step_size, Some(0.01));
    assert_eq!(de.tolerance, None);
    assert_eq!(md.model_variables.len(), 10);
}

#[test]
fn variables_types_defaults_and_annotations() {
    let md = parse(XML).unwrap();
    let u = md.variable("u").unwrap();
    assert_eq!(u.causality, Causality::Input);
    assert_eq!(u.start_real(), Some(1.0));
    assert_eq!(u.unit(), Some("s"));
    match &u.ty {
        VariableType::Real { min, .. } => assert_eq!(*min, Some(f64::NEG_INFINITY)),
        other => panic!("{other:?}"),
    }
    let y = md.variable("y").unwrap();
    assert_eq!(
        y.variability,
        Variability::Continuous,
        "default variability"
    );
    assert_eq!(y.initial, Some(Initial::Exact));
    assert_eq!(y.unit(), Some("W"));
    assert_eq!(y.display_unit(), Some("MW"));
    assert_eq!(y.description.as_deref(), Some("the \"output\" & more"));
    let k = md.variable("k").unwrap();
    assert_eq!(k.start_integer(), Some(-3));
    assert!(k.is_integer());
    assert_eq!(k.ty.name(), "Integer");
    let on = md.variable("on").unwrap();
    assert_eq!(on.start_boolean(), Some(true), "1 is true");
    assert_eq!(on.can_handle_multiple_set_per_time_instant, Some(false));
    assert_eq!(md.variable("off").unwrap().start_boolean(), Some(false));
    assert_eq!(md.variable("label").unwrap().start_string(), Some("a b"));
    let mode = md.variable("mode").unwrap();
    assert_eq!(mode.start_integer(), Some(2));
    assert!(matches!(mode.ty, VariableType::Enumeration { .. }));
    let internal = md.variable("internal").unwrap();
    assert_eq!(internal.causality, Causality::Local, "default causality");
    assert!(internal.is_real());
    assert_eq!(internal.start_real(), None);
    assert!(md.variable("nope").is_none());
    assert_eq!(md.variable_by_index(2).unwrap().name, "y");
    assert!(md.variable_by_index(0).is_none());
    assert!(md.variable_by_index(11).is_none());
}

#[test]
fn declared_types_give_units_ranges_and_items() {
    let md = parse(XML).unwrap();
    assert_eq!(md.type_definitions.len(), 5);
    let p = md.variable("p").unwrap();
    // The unit comes from the type; the variable's own max overrides the type's.
    assert_eq!(p.unit(), None);
    assert_eq!(md.unit_of(p), Some("W"));
    assert_eq!(md.range_of(p), (Some(0.0), Some(5e6)));
    let mode = md.variable("mode").unwrap();
    let items: Vec<(&str, i32)> = md
        .items_of(mode)
        .iter()
        .map(|i| (i.name.as_str(), i.value))
        .collect();
    assert_eq!(items, [("off", 1), ("idle", 2), ("run", 4)]);
    assert_eq!(md.range_of(mode), (Some(1.0), Some(4.0)));
    assert_eq!(
        md.simple_type("Mode").unwrap().description.as_deref(),
        Some("operating mode")
    );
    let k = md.variable("k").unwrap();
    assert_eq!(md.range_of(k), (Some(-10.0), Some(10.0)));
    assert!(md.items_of(k).is_empty());
    // Own unit wins; a Real without either has none.
    assert_eq!(md.unit_of(md.variable("y").unwrap()), Some("W"));
    assert_eq!(md.unit_of(md.variable("internal").unwrap()), None);
}

#[test]
fn causality_helpers_and_model_structure() {
    let md = parse(XML).unwrap();
    let names = |v: Vec<&ScalarVariable>| v.iter().map(|v| v.name.clone()).collect::<Vec<_>>();
    assert_eq!(names(md.inputs()), ["u"]);
    assert_eq!(names(md.outputs()), ["y", "flag"]);
    assert_eq!(names(md.parameters()), ["k", "on", "off", "label", "mode"]);
    let ms = &md.model_structure;
    assert_eq!(ms.outputs.len(), 2);
    assert_eq!(ms.outputs[0].index, 2);
    assert_eq!(ms.outputs[0].dependencies, Some(vec![]));
    assert_eq!(ms.outputs[1].dependencies, Some(vec![1, 3]));
    assert_eq!(
        ms.outputs[1].dependencies_kind,
        Some(vec!["dependent".to_string(), "fixed".to_string()])
    );
    assert_eq!(ms.initial_unknowns.len(), 1);
    assert_eq!(ms.initial_unknowns[0].dependencies, None);
    assert!(ms.derivatives.is_empty());
}

#[test]
fn minimal_document_defaults() {
    let md = parse(
            r#"<fmiModelDescription fmiVersion="2.0" modelName="m" guid="g"><ModelVariables/><ModelStructure/></fmiModelDescription>"#,
        )
        .unwrap();
    assert!(md.co_simulation.is_none());
    assert!(md.model_variables.is_empty());
    assert!(md.default_experiment.is_none());
    assert!(md.unit_definitions.is_empty());
    assert_eq!(md.model_structure, ModelStructure::default());
    let md = parse(r#"<fmiModelDescription fmiVersion="2.0" modelName="m" guid="g"/>"#).unwrap();
    assert!(md.model_variables.is_empty());
}

#[test]
fn rejects_other_versions() {
    let e =
        parse(r#"<fmiModelDescription fmiVersion="3.0" modelName="m" instantiationToken="t"/>"#)
            .unwrap_err();
    assert_eq!(
        e,
        ParseError::FmiVersion {
            found: Some("3.0".into())
        }
    );
    assert!(e.to_string().contains("\"3.0\""), "{e}");
    let e = parse(r#"<fmiModelDescription modelName="m" guid="g"/>"#).unwrap_err();
    assert_eq!(e, ParseError::FmiVersion { found: None });
    let e = parse(r#"<html/>"#).unwrap_err();
    assert!(matches!(e, ParseError::NotModelDescription { ref root } if root == "html"));
}

#[test]
fn syntax_errors_have_a_position() {
    let xml = "<fmiModelDescription fmiVersion=\"2.0\" modelName=\"m\" guid=\"g\">\n  <ModelVariables>\n  </ModelVariablez>\n</fmiModelDescription>";
    let e = parse(xml).unwrap_err();
    match &e {
        ParseError::Xml {
            line: Some(3),
            column: Some(_),
            ..
        } => {}
        other => panic!("{other:?}"),
    }
    assert!(e.to_string().contains("line 3"), "{e}");
    let e = parse("").unwrap_err();
    assert!(matches!(e, ParseError::Xml { .. }), "{e:?}");
}

#[test]
fn structure_errors_are_reported() {
    // missing guid
    let e = parse(r#"<fmiModelDescription fmiVersion="2.0" modelName="m"/>"#).unwrap_err();
    assert!(e.to_string().contains("guid"), "{e}");
    // a variable without type element
    let e = parse(
            r#"<fmiModelDescription fmiVersion="2.0" modelName="m" guid="g"><ModelVariables><ScalarVariable name="v" valueReference="1"/></ModelVariables></fmiModelDescription>"#,
        )
        .unwrap_err();
    assert!(e.to_string().contains("no type element"), "{e}");
    // a bad boolean
    let e = parse(
            r#"<fmiModelDescription fmiVersion="2.0" modelName="m" guid="g"><ModelVariables><ScalarVariable name="v" valueReference="1"><Boolean start="yes"/></ScalarVariable></ModelVariables></fmiModelDescription>"#,
        )
        .unwrap_err();
    assert!(e.to_string().contains("yes"), "{e}");
}

#[test]
fn line_column_counts_characters() {
    assert_eq!(line_column("abc", 0), (1, 1));
    assert_eq!(line_column("ab\ncd", 4), (2, 2));
    assert_eq!(line_column("é\nxé", 6), (2, 3));
    assert_eq!(line_column("é\nxé", 5), (2, 2), "inside a character");
    assert_eq!(line_column("ab", 99), (1, 3));
}
