//! What the end-to-end tests share: the workspace paths, the packaged FMUs, the orchestrator
//! binary and the project's Python venv.
#![allow(dead_code)] // each test file uses its own part

pub mod md;

use std::path::{Path, PathBuf};
use std::process::Command;

/// The workspace root.
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("tests/ sits in the workspace")
        .to_path_buf()
}

/// `target/fmu/<name>.fmu`; fails the test if it is missing.
pub fn fmu_path(name: &str) -> PathBuf {
    let p = root().join("target/fmu").join(format!("{name}.fmu"));
    assert!(
        p.exists(),
        "{} is missing: run `cargo xtask package all` first (scripts/test.sh does)",
        p.display()
    );
    p
}

/// Fails the test unless both packaged FMUs exist.
pub fn require_fmus() {
    fmu_path("plant");
    fmu_path("controller");
}

/// The packaged FMUs' folder with a trailing slash, for scenarios written outside the tree.
pub fn fmu_dir() -> String {
    format!("{}/", root().join("target/fmu").display())
}

/// The `orchestrator` binary of the same profile as this test (cargo builds it with the
/// workspace's tests: `cargo test --workspace`), run from the workspace root.
pub fn orchestrator() -> Command {
    let exe = std::env::current_exe().expect("test executable");
    // target/<profile>/deps/<test> -> target/<profile>/orchestrator
    let bin = exe
        .parent()
        .and_then(Path::parent)
        .expect("target/<profile>/deps")
        .join(format!("orchestrator{}", std::env::consts::EXE_SUFFIX));
    assert!(
        bin.exists(),
        "{} is missing: build it with `cargo build -p orchestrator` in this profile (`cargo test --workspace` does)",
        bin.display()
    );
    let mut c = Command::new(bin);
    c.current_dir(root());
    c
}

/// The project venv's Python (`scripts/env.sh` creates it with the pinned fmpy).
pub fn venv_python() -> PathBuf {
    let p = root().join(".venv/bin/python");
    assert!(
        p.exists(),
        "{} is missing: `bash scripts/test.sh` sets up the venv (scripts/requirements.txt)",
        p.display()
    );
    p
}
