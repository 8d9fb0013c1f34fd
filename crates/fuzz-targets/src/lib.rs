//! The fuzz targets' bodies: what reads untrusted input, driven by arbitrary bytes.
//!
//! `fuzz/` (cargo-fuzz, nightly) calls each function from a libFuzzer target; the stable test
//! suite replays the seeds and every input that ever crashed (`fuzz/regressions/<target>/`)
//! through the same functions ([`replay`]). Every function must return, whatever the bytes:
//! a panic, an abort, a hang or a memory error is a finding.
//!
//! - [`model_description`]: `modelDescription.xml` parsing and everything `inspect` derives.
//! - [`archive`]: an `.fmu` archive held in memory, checked as `Fmu::open` checks it.
//! - [`scenario`]: scenario TOML parsing and resolution against the two FMUs' descriptions.
//! - [`farm_file`]: farm (layout) files.
//! - [`ssp`]: SSP system descriptions (`.ssd`) and parameter sets (`.ssv`), and the scenario
//!   translated from them, which must be valid TOML.
//! - [`fmi_sequence`] (crate `fmi2-sequence`, apart so that a fuzzer links one FMU only): a
//!   sequence of FMI 2.0 calls with arbitrary arguments on an FMU's exported C functions (the
//!   plant and the controller; linked in for the fuzzer, loaded from the packaged binary for the
//!   replay).

pub use fmi2_sequence::{CONTROLLER_MD, Described, PLANT_MD, assert_instantiates, fmi_sequence};

use cosim::master::{Model, Plan, Slave};
use std::path::Path;

/// A fuzz target's body: any bytes in, no panic out.
pub type Target = fn(&[u8]);

/// The fuzz targets by name (the folder names under `fuzz/seeds` and `fuzz/regressions`), except
/// the two FMI sequence targets, which need an FMU's functions.
pub const PARSER_TARGETS: &[(&str, Target)] = &[
    ("model_description", model_description),
    ("archive", archive),
    ("scenario", scenario),
    ("farm_file", farm_file),
    ("ssp", ssp),
];

/// Parses a model description and derives what `inspect` shows from it.
pub fn model_description(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(md) = fmi2_host::md::parse(text) {
        let i = cosim::inspect::Inspection::of(Path::new("fuzz.fmu"), &md);
        let _ = i.table();
        for v in &md.model_variables {
            let _ = (md.unit_of(v), md.range_of(v), md.items_of(v));
        }
    }
}

/// Checks an in-memory `.fmu`.
pub fn archive(data: &[u8]) {
    let _ = fmi2_host::check_fmu_bytes(data, Path::new("fuzz.fmu"));
}

/// A model that has a description and no binary: resolution needs only the description.
struct DescriptionOnly(fmi2_host::ModelDescription);

impl Model for DescriptionOnly {
    fn model_description(&self) -> &fmi2_host::ModelDescription {
        &self.0
    }
    fn instantiate(
        &self,
        _name: &str,
        _log: fmi2_host::LogSink,
    ) -> Result<Box<dyn Slave>, fmi2_host::HostError> {
        Err(fmi2_host::HostError::NotFound {
            path: "fuzz.fmu".into(),
        })
    }
}

/// Parses a scenario and resolves it against the plant's description (for an `[[fmu]]` whose
/// path contains "plant") or the controller's.
pub fn scenario(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(file) = cosim::scenario::ScenarioFile::parse(
        Path::new("/nonexistent-fuzz-dir/fuzz.toml"),
        text.to_string(),
    ) else {
        return;
    };
    let plan = Plan::resolve_with(file, |_name: &str, path: &Path| {
        let xml = if path.to_string_lossy().contains("plant") {
            PLANT_MD
        } else {
            CONTROLLER_MD
        };
        let md = fmi2_host::md::parse(xml).expect("the committed descriptions parse");
        Ok(Box::new(DescriptionOnly(md)) as Box<dyn Model>)
    });
    if let Ok(plan) = plan {
        for k in 0..plan.ticks.min(3) {
            let _ = plan.time(k);
        }
    }
}

/// Parses a farm file.
pub fn farm_file(data: &[u8]) {
    if let Ok(text) = std::str::from_utf8(data) {
        let _ = plant_model::Layout::from_toml(text);
    }
}

/// Parses an SSD (its parameter sources are unreadable) and an SSV, and translates the system:
/// the translation must be valid TOML.
pub fn ssp(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let _ = cosim::ssp::parse_parameter_set(text, "fuzz.ssv");
    let no_sources = |source: &str| {
        Err(cosim::ssp::SsvError::new(format!(
            "no parameter source '{source}' when fuzzing"
        )))
    };
    let Ok(system) = cosim::ssp::parse_ssd(text, "fuzz.ssd", &no_sources) else {
        return;
    };
    if let Ok(toml_text) = system.to_scenario(Path::new("/nonexistent-fuzz-out"), None, None) {
        if let Err(e) = toml_text.parse::<toml::Table>() {
            panic!("the translated scenario is not valid TOML: {e}\n{toml_text}");
        }
        let _ = cosim::scenario::ScenarioFile::parse(
            Path::new("/nonexistent-fuzz-out/scenario.toml"),
            toml_text,
        );
    }
}

/// Runs every file of `dir` (if it exists) through `target`; returns how many.
///
/// # Panics
/// If a file cannot be read (or the target panics, which is the point).
pub fn replay(dir: &Path, target: impl Fn(&[u8])) -> usize {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return 0;
    };
    let mut paths: Vec<_> = entries.filter_map(|e| e.ok().map(|e| e.path())).collect();
    paths.sort();
    let mut n = 0;
    for p in paths.iter().filter(|p| p.is_file()) {
        let data = std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
        target(&data);
        n += 1;
    }
    n
}
