//! Helpers shared by the integration tests.
#![allow(dead_code)]

use std::io::Write;
use std::path::{Path, PathBuf};

/// `target/fmu/<name>.fmu` of the workspace; panics (fails the test) if it is missing.
pub fn fmu_path(name: &str) -> PathBuf {
    let p = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../target/fmu")
        .join(format!("{name}.fmu"));
    assert!(
        p.is_file(),
        "{} not found: run `cargo xtask package all` in the workspace root first",
        p.display()
    );
    p
}

pub use fmi2_host::memory_sink as collecting_sink;

/// A scratch file path unique to this test process and `tag`, removed on drop.
pub struct Scratch(pub PathBuf);

impl Scratch {
    pub fn new(tag: &str) -> Scratch {
        let nanos = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .unwrap()
            .as_nanos();
        Scratch(std::env::temp_dir().join(format!(
            "fmi2-host-test-{}-{tag}-{nanos}",
            std::process::id()
        )))
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.0);
    }
}

/// Writes a zip with the given (name, content) entries.
pub fn write_zip(path: &Path, entries: &[(&str, &[u8])]) {
    let mut w = zip::ZipWriter::new(std::fs::File::create(path).unwrap());
    for (name, data) in entries {
        w.start_file(*name, zip::write::SimpleFileOptions::default())
            .unwrap();
        w.write_all(data).unwrap();
    }
    w.finish().unwrap();
}

/// Reads one entry of a zip as text.
pub fn read_entry(path: &Path, name: &str) -> String {
    let mut a = zip::ZipArchive::new(std::fs::File::open(path).unwrap()).unwrap();
    let mut s = String::new();
    std::io::Read::read_to_string(&mut a.by_name(name).unwrap(), &mut s).unwrap();
    s
}

/// Copies the zip at `src` to `dst`, replacing `modelDescription.xml` by `edit(original)`.
pub fn copy_with_edited_xml(src: &Path, dst: &Path, edit: impl FnOnce(&str) -> String) {
    let xml = edit(&read_entry(src, "modelDescription.xml"));
    let mut a = zip::ZipArchive::new(std::fs::File::open(src).unwrap()).unwrap();
    let mut w = zip::ZipWriter::new(std::fs::File::create(dst).unwrap());
    for i in 0..a.len() {
        let f = a.by_index_raw(i).unwrap();
        if f.name() == "modelDescription.xml" {
            drop(f);
            w.start_file(
                "modelDescription.xml",
                zip::write::SimpleFileOptions::default(),
            )
            .unwrap();
            w.write_all(xml.as_bytes()).unwrap();
        } else {
            w.raw_copy_file(f).unwrap();
        }
    }
    w.finish().unwrap();
}
