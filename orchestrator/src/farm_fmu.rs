//! The plant FMU, or the farm controller FMU, of any farm layout, made without cargo or the
//! source tree: a packaged FMU (the template, any layout) is copied entry by entry, with
//! `resources/farm.toml` replaced by the layout and `modelDescription.xml` by the one generated
//! for it from the FMU's variable table ([`plant_fmi::variables`],
//! [`farm_controller_fmi::variables`]: the same tables the binaries serve, one source of truth).
//! The binaries read their layout from `resources/farm.toml` at instantiation, so no rebuild is
//! needed.
//!
//! The template must come from the same FMU as this orchestrator: its own modelDescription must
//! be the one the table generates for its own layout, else the variable table of its binary may
//! differ from the one written in, and it is refused.

use plant_model::Layout;
use std::io::{Read, Write};
use std::path::{Path, PathBuf};

/// Why a plant FMU for a layout cannot be made.
#[derive(Debug, thiserror::Error)]
pub enum FarmFmuError {
    /// Reading the template or writing the FMU.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// Why.
        #[source]
        source: std::io::Error,
    },
    /// A template that is not a zip archive, or lacks an entry.
    #[error("{}: {message}", path.display())]
    Template {
        /// The template.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// A layout the plant refuses.
    #[error("farm layout: {0}")]
    Layout(String),
}

/// Rotor diameter of the plant's turbines \[m]: the closest two neutral positions may be.
pub fn min_spacing() -> f64 {
    plant_model::TurbineType::nrel_5mw_oc4().rotor.diameter
}

/// The FMUs whose interface follows the layout.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LayoutFmu {
    /// The farm plant (`plant.so`).
    Plant,
    /// The wind farm controller in the loop (`farm_controller.so`).
    FarmController,
}

impl LayoutFmu {
    fn binary(self) -> &'static str {
        match self {
            LayoutFmu::Plant => "binaries/linux64/plant.so",
            LayoutFmu::FarmController => "binaries/linux64/farm_controller.so",
        }
    }

    fn table(self, layout: &Layout) -> fmi2::VarTable {
        match self {
            LayoutFmu::Plant => plant_fmi::variables::variables(layout),
            LayoutFmu::FarmController => farm_controller_fmi::variables::variables(layout),
        }
    }

    fn package_command(self) -> &'static str {
        match self {
            LayoutFmu::Plant => "cargo xtask package plant",
            LayoutFmu::FarmController => "cargo xtask package farm_controller",
        }
    }
}

/// Writes to `out` the plant FMU of `layout`, made from the packaged plant FMU `template`.
///
/// # Errors
/// An unreadable or foreign template, a layout with turbines closer than one rotor diameter, an
/// unwritable `out` (a partly written file is removed).
pub fn plant_fmu_for(template: &Path, layout: &Layout, out: &Path) -> Result<(), FarmFmuError> {
    fmu_for(LayoutFmu::Plant, template, layout, out)
}

/// Writes to `out` the FMU `kind` of `layout`, made from the packaged FMU `template` of that
/// kind.
///
/// # Errors
/// As [`plant_fmu_for`]; a template of another kind is refused.
pub fn fmu_for(
    kind: LayoutFmu,
    template: &Path,
    layout: &Layout,
    out: &Path,
) -> Result<(), FarmFmuError> {
    layout
        .validate(min_spacing())
        .map_err(|e| FarmFmuError::Layout(e.to_string()))?;
    // The binary re-reads the canonical file, so the description is made from exactly that.
    let canonical = layout.to_toml();
    let layout = Layout::from_toml(&canonical).map_err(|e| FarmFmuError::Layout(e.to_string()))?;
    let bad = |message: String| FarmFmuError::Template {
        path: template.to_path_buf(),
        message,
    };
    let file = std::fs::File::open(template).map_err(|source| FarmFmuError::Io {
        path: template.to_path_buf(),
        source,
    })?;
    let mut zip =
        zip::ZipArchive::new(file).map_err(|e| bad(format!("not an FMU archive: {e}")))?;
    let mut entries: Vec<(String, Vec<u8>, Option<u32>)> = Vec::with_capacity(zip.len());
    for k in 0..zip.len() {
        let mut e = zip
            .by_index(k)
            .map_err(|e| bad(format!("entry {k}: {e}")))?;
        if e.is_dir() {
            continue;
        }
        let mut data = Vec::with_capacity(e.size().min(1 << 28) as usize);
        e.read_to_end(&mut data)
            .map_err(|err| bad(format!("{}: {err}", e.name())))?;
        entries.push((e.name().to_string(), data, e.unix_mode()));
    }
    let entry = |name: &str| {
        entries
            .iter()
            .find(|(n, _, _)| n == name)
            .map(|(_, d, _)| d)
    };
    let xml = entry("modelDescription.xml").ok_or_else(|| bad("no modelDescription.xml".into()))?;
    if entry(kind.binary()).is_none() {
        return Err(bad(format!(
            "no {}: not a {kind:?} FMU of this toolkit",
            kind.binary()
        )));
    }
    let own_layout = match entry("resources/farm.toml") {
        Some(t) => Layout::from_toml(&String::from_utf8_lossy(t))
            .map_err(|e| bad(format!("resources/farm.toml: {e}")))?,
        None => Layout::paper_1x3(),
    };
    let own_xml = fmi2::write_model_description(&kind.table(&own_layout));
    if xml.as_slice() != own_xml.as_bytes() {
        return Err(bad(format!(
            "its modelDescription.xml is not the one this orchestrator's {kind:?} table gives for its layout: \
             the template comes from another version (package it again: {})",
            kind.package_command()
        )));
    }
    let table = kind.table(&layout);
    let new_xml = fmi2::write_model_description(&table);
    let mut replaced = false;
    for (name, data, _) in &mut entries {
        match name.as_str() {
            "modelDescription.xml" => *data = new_xml.clone().into_bytes(),
            "resources/farm.toml" => {
                *data = canonical.clone().into_bytes();
                replaced = true;
            }
            _ => {}
        }
    }
    if !replaced {
        entries.push((
            "resources/farm.toml".into(),
            canonical.into_bytes(),
            Some(0o644),
        ));
    }
    write_zip(out, &entries)
}

fn write_zip(out: &Path, entries: &[(String, Vec<u8>, Option<u32>)]) -> Result<(), FarmFmuError> {
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| FarmFmuError::Io { path, source }
    };
    if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(io(dir))?;
    }
    let tmp = out.with_extension("fmu.partial");
    let result = (|| -> Result<(), FarmFmuError> {
        let file = std::fs::File::create(&tmp).map_err(io(&tmp))?;
        let mut zip = zip::ZipWriter::new(file);
        let zerr = |e: zip::result::ZipError| FarmFmuError::Io {
            path: tmp.clone(),
            source: std::io::Error::other(e.to_string()),
        };
        for (name, data, mode) in entries {
            let opts = zip::write::SimpleFileOptions::default()
                .compression_method(zip::CompressionMethod::Deflated)
                .unix_permissions(mode.unwrap_or(0o644) & 0o777);
            zip.start_file(name.as_str(), opts).map_err(zerr)?;
            zip.write_all(data).map_err(io(&tmp))?;
        }
        zip.finish().map_err(zerr)?;
        std::fs::rename(&tmp, out).map_err(io(out))
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_foreign_or_missing_template_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        let e = plant_fmu_for(
            &dir.path().join("none.fmu"),
            &Layout::paper_1x3(),
            &dir.path().join("out.fmu"),
        )
        .unwrap_err();
        assert!(e.to_string().contains("none.fmu"), "{e}");
        let junk = dir.path().join("junk.fmu");
        std::fs::write(&junk, b"not a zip").unwrap();
        let e =
            plant_fmu_for(&junk, &Layout::paper_1x3(), &dir.path().join("out.fmu")).unwrap_err();
        assert!(e.to_string().contains("not an FMU archive"), "{e}");
        assert!(!dir.path().join("out.fmu").exists());
    }
}
