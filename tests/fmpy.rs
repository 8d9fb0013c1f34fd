//! The packaged FMUs in an outside importer: `scripts/check_fmu.py` runs `fmpy validate` and
//! `fmpy simulate` (the default experiment, finite outputs), two instances and a reset against
//! each other, an illegal call sequence and a NaN input (refused, named in the log); for the
//! plant also the aligned-row steady inflows and the surge equilibrium of the validation
//! references (docs/validation.md) and a refused out-of-range parameter.

mod common;

use common::{fmu_path, root, venv_python};

fn check(fmu: &str, profile: &str) {
    let out = std::process::Command::new(venv_python())
        .current_dir(root())
        .arg("scripts/check_fmu.py")
        .arg(fmu_path(fmu))
        .args(["--profile", profile])
        .output()
        .expect("run scripts/check_fmu.py");
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    println!("{text}");
    assert!(
        out.status.success(),
        "fmpy checks of {fmu}.fmu failed:\n{text}"
    );
}

#[test]
fn the_plant_fmu_passes_the_fmpy_checks() {
    check("plant", "plant");
}

#[test]
fn the_controller_fmu_passes_the_fmpy_checks() {
    check("controller", "controller");
}

#[test]
fn the_farm_controller_fmu_passes_the_fmpy_checks() {
    check("farm_controller", "farm_controller");
}
