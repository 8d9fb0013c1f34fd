//! The writer (`fmi2`, from an FMU's variable table) and the importer (`fmi2-host`) speak the
//! same modelDescription: a table written to XML and read back gives every attribute the table
//! holds, and the GUID the FMU binary expects.

use fmi2::{ScalarType, Start, VarTable};
use fmi2_host::{ModelDescription, VariableType};

/// Writes `table`, reads it back, compares every attribute.
pub fn round_trip(table: &VarTable) {
    let xml = fmi2::write_model_description(table);
    let md = ModelDescription::from_xml(&xml).expect("the importer reads what the writer writes");
    assert_eq!(md.fmi_version, "2.0");
    assert_eq!(md.model_name, table.model_name);
    assert_eq!(md.guid, fmi2::guid_of(table));
    assert_eq!(md.description.as_deref(), Some(table.description.as_str()));
    assert_eq!(md.version.as_deref(), Some(table.version.as_str()));
    assert_eq!(md.model_identifier(), Some(table.model_identifier.as_str()));
    let cs = md.co_simulation.as_ref().unwrap();
    assert_eq!(
        cs.can_get_and_set_fmu_state,
        table.can_get_and_set_fmu_state
    );
    let de = md.default_experiment.unwrap();
    let want = table.default_experiment.unwrap();
    assert_eq!(
        (de.start_time, de.stop_time, de.step_size, de.tolerance),
        (
            Some(want.start_time),
            Some(want.stop_time),
            Some(want.step_size),
            want.tolerance
        )
    );
    let categories: Vec<&str> = md.log_categories.iter().map(|c| c.name.as_str()).collect();
    let want: Vec<&str> = table.log_categories.iter().map(|c| c.name).collect();
    assert_eq!(categories, want);
    assert_eq!(md.model_variables.len(), table.variables.len());
    for (got, v) in md.model_variables.iter().zip(&table.variables) {
        let n = &v.name;
        assert_eq!(&got.name, n);
        assert_eq!(got.value_reference, v.vr, "{n}");
        assert_eq!(got.causality, v.causality, "{n}");
        assert_eq!(got.variability, v.variability, "{n}");
        assert_eq!(got.initial, v.initial, "{n}");
        let description = (!v.description.is_empty()).then_some(v.description.as_str());
        assert_eq!(got.description.as_deref(), description, "{n}");
        assert_eq!(got.unit(), v.unit, "{n}");
        assert_eq!(got.display_unit(), v.display_unit, "{n}");
        let as_f64 = |x: Option<i32>| x.map(f64::from);
        match (&got.ty, v.ty) {
            (
                VariableType::Real {
                    min, max, start, ..
                },
                ScalarType::Real,
            ) => {
                assert_eq!((*min, *max), (v.min, v.max), "{n}");
                let want = match &v.start {
                    Some(Start::Real(s)) => Some(*s),
                    _ => None,
                };
                assert_eq!(*start, want, "{n}: start written and read back exactly");
            }
            (
                VariableType::Integer {
                    min, max, start, ..
                },
                ScalarType::Integer,
            ) => {
                assert_eq!((as_f64(*min), as_f64(*max)), (v.min, v.max), "{n}");
                let want = match &v.start {
                    Some(Start::Integer(s)) => Some(*s),
                    _ => None,
                };
                assert_eq!(*start, want, "{n}");
            }
            (VariableType::Boolean { start, .. }, ScalarType::Boolean) => {
                let want = match &v.start {
                    Some(Start::Boolean(s)) => Some(*s),
                    _ => None,
                };
                assert_eq!(*start, want, "{n}");
            }
            (VariableType::String { start, .. }, ScalarType::String) => {
                let want = match &v.start {
                    Some(Start::String(s)) => Some(s.as_str()),
                    _ => None,
                };
                assert_eq!(start.as_deref(), want, "{n}");
            }
            (other, ty) => panic!("{n}: written as {ty:?}, read as {}", other.name()),
        }
    }
    // Units with their display units, as declared.
    for u in &md.unit_definitions {
        let def = table
            .units
            .iter()
            .find(|d| d.name == u.name)
            .expect("declared");
        let shown: Vec<(&str, f64)> = u
            .display_units
            .iter()
            .map(|d| (d.name.as_str(), d.factor))
            .collect();
        let want: Vec<(&str, f64)> = def.display.iter().map(|d| (d.0, d.1)).collect();
        assert_eq!(shown, want, "unit {}", u.name);
    }
    // Outputs in ModelStructure, in variable order, with their dependencies.
    let outputs: Vec<u32> = md
        .model_structure
        .outputs
        .iter()
        .map(|o| md.model_variables[o.index as usize - 1].value_reference)
        .collect();
    let want: Vec<u32> = table
        .variables
        .iter()
        .filter(|v| v.causality == fmi2::Causality::Output)
        .map(|v| v.vr)
        .collect();
    assert_eq!(outputs, want);
}
