//! The crate map that ARCHITECTURE.md draws, kept true: reads `cargo metadata` and fails when a
//! crate breaks a layer rule or when ARCHITECTURE.md does not describe a workspace crate.

use serde_json::Value;
use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// Each workspace package: its dependencies on workspace packages (normal, dev and build) and
/// whether its library is a cdylib.
struct Workspace {
    deps: BTreeMap<String, BTreeSet<String>>,
    cdylibs: BTreeSet<String>,
}

fn workspace() -> Workspace {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let out = std::process::Command::new(env!("CARGO"))
        .args([
            "metadata",
            "--format-version",
            "1",
            "--no-deps",
            "--offline",
        ])
        .current_dir(&root)
        .output()
        .expect("cargo metadata runs");
    assert!(
        out.status.success(),
        "cargo metadata: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let meta: Value = serde_json::from_slice(&out.stdout).expect("cargo metadata prints JSON");
    let packages = meta["packages"].as_array().expect("packages");
    let names: BTreeSet<String> = packages
        .iter()
        .map(|p| p["name"].as_str().unwrap().to_string())
        .collect();
    let mut deps = BTreeMap::new();
    let mut cdylibs = BTreeSet::new();
    for p in packages {
        let name = p["name"].as_str().unwrap().to_string();
        let on: BTreeSet<String> = p["dependencies"]
            .as_array()
            .unwrap()
            .iter()
            .map(|d| d["name"].as_str().unwrap().to_string())
            .filter(|d| names.contains(d))
            .collect();
        let is_cdylib = p["targets"].as_array().unwrap().iter().any(|t| {
            t["crate_types"]
                .as_array()
                .unwrap()
                .iter()
                .any(|c| c == "cdylib")
        });
        if is_cdylib {
            cdylibs.insert(name.clone());
        }
        deps.insert(name, on);
    }
    Workspace { deps, cdylibs }
}

/// Every package that `name` reaches through its dependencies (not itself).
fn reach(ws: &Workspace, name: &str) -> BTreeSet<String> {
    let mut seen = BTreeSet::new();
    let mut todo = vec![name.to_string()];
    while let Some(n) = todo.pop() {
        for d in ws.deps.get(&n).into_iter().flatten() {
            if seen.insert(d.clone()) {
                todo.push(d.clone());
            }
        }
    }
    seen
}

const FMI: [&str; 10] = [
    "fmi2",
    "fmi2-export",
    "fmi2-host",
    "fmi2-sequence",
    "cosim",
    "plant-fmi",
    "controller-fmi",
    "farm-controller-fmi",
    "fmu-plant",
    "fmu-controller",
];
const PHYSICS_AND_CONTROL: [&str; 4] = [
    "plant-model",
    "turbine-control",
    "layout-control",
    "farm-metrics",
];

#[test]
fn physics_and_control_crates_know_nothing_of_fmi() {
    let ws = workspace();
    for c in PHYSICS_AND_CONTROL {
        let fmi: Vec<_> = reach(&ws, c)
            .into_iter()
            .filter(|d| FMI.contains(&d.as_str()) || d.starts_with("fmu-"))
            .collect();
        assert!(fmi.is_empty(), "{c} depends on FMI crates {fmi:?}");
    }
    // The farm controller needs the plant model, not the turbine controller (and its solver).
    assert!(
        !reach(&ws, "layout-control").contains("turbine-control"),
        "layout-control depends on turbine-control"
    );
}

#[test]
fn no_crate_links_an_fmu_cdylib() {
    let ws = workspace();
    assert_eq!(
        ws.cdylibs,
        ["fmu-controller", "fmu-farm-controller", "fmu-plant"]
            .into_iter()
            .map(String::from)
            .collect::<BTreeSet<_>>(),
        "the FMU cdylibs"
    );
    for (name, deps) in &ws.deps {
        let linked: Vec<_> = deps.intersection(&ws.cdylibs).collect();
        assert!(
            linked.is_empty(),
            "{name} depends on the FMU crate(s) {linked:?} (depend on its <name>-fmi crate)"
        );
    }
}

#[test]
fn the_cli_sits_on_the_engine_and_the_engine_knows_no_farm() {
    let ws = workspace();
    assert!(ws.deps["orchestrator"].contains("cosim"));
    let engine = reach(&ws, "cosim");
    for upper in [
        "orchestrator",
        "plant-model",
        "turbine-control",
        "layout-control",
        "plant-fmi",
        "controller-fmi",
        "farm-controller-fmi",
    ] {
        assert!(!engine.contains(upper), "cosim depends on {upper}");
    }
    for c in ["fuzz-targets", "fmi2-sequence"] {
        assert!(
            !reach(&ws, c).contains("orchestrator"),
            "{c} depends on the CLI crate"
        );
    }
}

#[test]
fn architecture_md_describes_every_crate() {
    let ws = workspace();
    let text =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../ARCHITECTURE.md"))
            .expect("ARCHITECTURE.md");
    for name in ws.deps.keys() {
        assert!(
            text.contains(&format!("`{name}`")),
            "ARCHITECTURE.md does not name the crate `{name}` in its dependency table"
        );
    }
}
