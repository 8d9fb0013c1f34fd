//! Workspace tasks.
//!
//! * `cargo xtask md [--check]`: regenerate `modelDescription/*.xml` from the Rust variable
//!   tables (the paper's 1x3 farm for the plant); `--check` fails when the committed files drift.
//! * `cargo xtask package plant [--farm FILE] [--out FILE]`: build the plant cdylib in release
//!   mode for glibc 2.17 (cargo-zigbuild from the project venv) and write `target/fmu/plant.fmu`
//!   (modelDescription.xml, `binaries/linux64/plant.so`, resources with the layout, the Cp/Ct
//!   table and the reference wind, documentation).
//! * `cargo xtask package controller [--out FILE]`: `target/fmu/controller.fmu`.
//! * `cargo xtask package farm_controller [--out FILE]`: `target/fmu/farm_controller.fmu`
//!   (the paper's 1x3 layout).
//! * `cargo xtask package all`: every FMU of the workspace with its default layout.
#![forbid(unsafe_code)]

use clap::{Parser, Subcommand};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

#[derive(Parser)]
#[command(
    name = "xtask",
    about = "Generate modelDescription XML and package FMUs"
)]
struct Cli {
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// Regenerate modelDescription/*.xml (or check them with --check).
    Md {
        /// Fail if a committed file differs from the generated one.
        #[arg(long)]
        check: bool,
    },
    /// Build and package an FMU.
    Package {
        /// `plant`, `controller`, `farm_controller` or `all`.
        which: String,
        /// Farm layout file (grid or explicit list) for the plant.
        #[arg(long)]
        farm: Option<PathBuf>,
        /// Output .fmu path (default `target/fmu/<name>.fmu`).
        #[arg(long)]
        out: Option<PathBuf>,
    },
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("workspace root")
        .to_path_buf()
}

fn target_dir() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root().join("target"))
}

fn cargo() -> Command {
    Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()))
}

fn run(cmd: &mut Command) -> anyhow::Result<Vec<u8>> {
    let out = cmd
        .output()
        .map_err(|e| anyhow::anyhow!("cannot run {cmd:?}: {e}"))?;
    if !out.status.success() {
        return Err(anyhow::anyhow!(
            "{cmd:?} failed ({}):\n{}",
            out.status,
            String::from_utf8_lossy(&out.stderr)
        ));
    }
    Ok(out.stdout)
}

fn build_release(package: &str) -> anyhow::Result<()> {
    let status = cargo()
        .current_dir(root())
        .args(["build", "--release", "--quiet", "-p", package])
        .status()
        .map_err(|e| anyhow::anyhow!("cannot run cargo: {e}"))?;
    if !status.success() {
        return Err(anyhow::anyhow!("cargo build -p {package} failed"));
    }
    Ok(())
}

/// The Rust target of the packaged FMU binaries: x86-64 Linux, glibc 2.17 (manylinux2014), so
/// the FMUs load on RHEL/CentOS 7 and later, Ubuntu 14.04 and later, and HPC clusters.
const PORTABLE_TARGET: &str = "x86_64-unknown-linux-gnu.2.17";

/// What `documentation/index.html` says about the platforms.
const PLATFORMS: &str = "<p>Platforms: Linux x86-64 (binaries/linux64) with glibc 2.17 or newer: RHEL/CentOS 7 and later, Ubuntu 14.04 and later, Debian 8 and later, most HPC clusters (built with cargo-zigbuild against the manylinux2014 glibc).</p>";

/// Builds `package`'s cdylib for glibc 2.17 with cargo-zigbuild and zig from the project venv
/// (`scripts/env.sh`'s `ensure_venv` installs both from PyPI) and returns the library
/// `lib`. `FOWF_NATIVE_FMU=1` builds against the host's glibc instead (for development; the
/// test suite refuses such binaries).
fn build_fmu_library(package: &str, lib: &str) -> anyhow::Result<PathBuf> {
    if std::env::var_os("FOWF_NATIVE_FMU").is_some_and(|v| v == "1") {
        build_release(package)?;
        return Ok(target_dir().join("release").join(lib));
    }
    let venv_bin = root().join(".venv").join("bin");
    let zigbuild = venv_bin.join("cargo-zigbuild");
    if !zigbuild.exists() {
        return Err(anyhow::anyhow!(
            "{} is missing: `source scripts/env.sh && ensure_venv` installs it (with zig) into the project venv; FOWF_NATIVE_FMU=1 builds against this machine's glibc instead",
            zigbuild.display()
        ));
    }
    // cargo-zigbuild finds zig as `python -m ziglang`: the venv's python first on PATH.
    let path = std::env::join_paths(std::iter::once(venv_bin.clone()).chain(
        std::env::split_paths(&std::env::var_os("PATH").unwrap_or_default()),
    ))?;
    let status = Command::new(&zigbuild)
        .current_dir(root())
        .env("PATH", path)
        .args([
            "zigbuild",
            "--release",
            "--quiet",
            "--target",
            PORTABLE_TARGET,
        ])
        .args(["-p", package])
        .status()
        .map_err(|e| anyhow::anyhow!("cannot run {}: {e}", zigbuild.display()))?;
    if !status.success() {
        return Err(anyhow::anyhow!(
            "cargo zigbuild --target {PORTABLE_TARGET} -p {package} failed"
        ));
    }
    Ok(target_dir()
        .join("x86_64-unknown-linux-gnu")
        .join("release")
        .join(lib))
}

fn describe_plant(farm: Option<&Path>, layout_out: Option<&Path>) -> anyhow::Result<String> {
    let exe = target_dir().join("release").join("plant-describe");
    let mut cmd = Command::new(&exe);
    if let Some(f) = farm {
        cmd.arg("--farm").arg(f);
    }
    if let Some(l) = layout_out {
        cmd.arg("--layout-out").arg(l);
    }
    String::from_utf8(run(&mut cmd)?).map_err(anyhow::Error::from)
}

fn describe_controller() -> anyhow::Result<String> {
    let exe = target_dir().join("release").join("controller-describe");
    String::from_utf8(run(&mut Command::new(&exe))?).map_err(anyhow::Error::from)
}

fn describe_farm_controller() -> anyhow::Result<String> {
    let exe = target_dir()
        .join("release")
        .join("farm-controller-describe");
    String::from_utf8(run(&mut Command::new(&exe))?).map_err(anyhow::Error::from)
}

fn md(check: bool) -> anyhow::Result<()> {
    build_release("fmu-plant")?;
    build_release("fmu-controller")?;
    build_release("fmu-farm-controller")?;
    let files = [
        ("plant.xml", describe_plant(None, None)?),
        ("controller.xml", describe_controller()?),
        ("farm_controller.xml", describe_farm_controller()?),
    ];
    let dir = root().join("modelDescription");
    std::fs::create_dir_all(&dir).map_err(anyhow::Error::from)?;
    let mut drift = Vec::new();
    for (name, xml) in files {
        let path = dir.join(name);
        let old = std::fs::read_to_string(&path).unwrap_or_default();
        if old != xml {
            if check {
                drift.push(path.display().to_string());
            } else {
                std::fs::write(&path, xml)
                    .map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
                println!("wrote {}", path.display());
            }
        } else {
            println!("{} is up to date", path.display());
        }
    }
    if !drift.is_empty() {
        return Err(anyhow::anyhow!(
            "modelDescription drift (run `cargo xtask md`): {}",
            drift.join(", ")
        ));
    }
    Ok(())
}

struct Entry {
    path: String,
    data: Vec<u8>,
    executable: bool,
}

fn write_zip(out: &Path, entries: &[Entry]) -> anyhow::Result<()> {
    if let Some(dir) = out.parent() {
        std::fs::create_dir_all(dir).map_err(|e| anyhow::anyhow!("{}: {e}", dir.display()))?;
    }
    let tmp = out.with_extension("fmu.partial");
    let file =
        std::fs::File::create(&tmp).map_err(|e| anyhow::anyhow!("{}: {e}", tmp.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    for e in entries {
        let opts = zip::write::SimpleFileOptions::default()
            .compression_method(zip::CompressionMethod::Deflated)
            .unix_permissions(if e.executable { 0o755 } else { 0o644 });
        zip.start_file(e.path.as_str(), opts)
            .map_err(anyhow::Error::from)?;
        zip.write_all(&e.data).map_err(anyhow::Error::from)?;
    }
    zip.finish().map_err(anyhow::Error::from)?;
    std::fs::rename(&tmp, out).map_err(|e| anyhow::anyhow!("{}: {e}", out.display()))?;
    Ok(())
}

/// Zips `entries` into `out`, or `target/fmu/<name>.fmu` by default, and returns the path.
fn write_fmu(name: &str, out: Option<&Path>, entries: &[Entry]) -> anyhow::Result<PathBuf> {
    let out = out
        .map(Path::to_path_buf)
        .unwrap_or_else(|| target_dir().join("fmu").join(format!("{name}.fmu")));
    write_zip(&out, entries)?;
    Ok(out)
}

fn documentation(title: &str, body: &str) -> Vec<u8> {
    format!(
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>{title}</title></head>\n<body>\n<h1>{title}</h1>\n{body}\n{PLATFORMS}\n</body></html>\n"
    )
    .into_bytes()
}

fn package_plant(farm: Option<&Path>, out: Option<&Path>) -> anyhow::Result<PathBuf> {
    build_release("fmu-plant")?;
    let tmp_layout = target_dir().join("fmu").join("plant-farm.toml");
    std::fs::create_dir_all(tmp_layout.parent().expect("dir")).map_err(anyhow::Error::from)?;
    let xml = describe_plant(farm, Some(&tmp_layout))?;
    let so = build_fmu_library("fmu-plant", "libfmu_plant.so")?;
    let data = root().join("crates").join("plant-model").join("data");
    let read = |p: &Path| std::fs::read(p).map_err(|e| anyhow::anyhow!("{}: {e}", p.display()));
    let n_turbines = xml.matches(".axial_induction\"").count();
    let entries = vec![
        Entry {
            path: "modelDescription.xml".into(),
            data: xml.into_bytes(),
            executable: false,
        },
        Entry {
            path: "binaries/linux64/plant.so".into(),
            data: read(&so)?,
            executable: true,
        },
        Entry {
            path: "resources/farm.toml".into(),
            data: read(&tmp_layout)?,
            executable: false,
        },
        Entry {
            path: "resources/cp_ct.csv".into(),
            data: read(&data.join("nrel5mw_cp_ct_fowfsim_paraval.csv"))?,
            executable: false,
        },
        Entry {
            path: "resources/cp_ct_rosco.csv".into(),
            data: read(&data.join("nrel5mw_cp_ct_cq.csv"))?,
            executable: false,
        },
        Entry {
            path: "resources/wind_reference.csv".into(),
            data: read(&data.join("vonkarman_u14_ti036_L170_seed1.csv"))?,
            executable: false,
        },
        Entry {
            path: "documentation/index.html".into(),
            data: documentation(
                "plant: FOWFSim-Dyn floating wind farm",
                &format!(
                    "<p>FMI 2.0 Co-Simulation FMU of a floating offshore wind farm with {n_turbines} NREL 5-MW turbines on OC4 semi-submersibles \
(FOWFSim-Dyn: dynamic 1-D wakes with Gaussian profiles and kinetic-energy-deficit superposition, surge/sway platforms under thrust, drag, \
a linear damper and quasi-static catenary mooring).</p>\n\
<p>Inputs per turbine: <code>turbine[i].axial_induction</code>, <code>pitch</code>, <code>generator_torque</code>, <code>yaw</code> (SI: rad, N m). \
Outputs: positions, velocities, incident and rotor-normal wind, rotor and generator speed, thrust, power; <code>farm.power</code>, <code>wind.u</code>, <code>wind.v</code>.</p>\n\
<p>Parameters: <code>actuation_mode</code> (0 axial induction, 1 rotor), <code>wind.source</code> (0 constant, 1 Von Karman, 2 inputs, 3 stored reference series), \
wind, mooring, platform and wake options. The layout is <code>resources/farm.toml</code>.</p>\n\
<p>Try: <code>fmpy simulate plant.fmu --output-file out.csv</code> (one hour of the farm under turbulent wind).</p>"
                ),
            ),
            executable: false,
        },
    ];
    write_fmu("plant", out, &entries)
}

/// Packages a resource-free FMU: its modelDescription (from `describe`), the portable binary of
/// `package` and a documentation page with `title` and the HTML `body`.
fn package_plain(
    name: &str,
    package: &str,
    describe: fn() -> anyhow::Result<String>,
    (title, body): (&str, &str),
    out: Option<&Path>,
) -> anyhow::Result<PathBuf> {
    build_release(package)?;
    let xml = describe()?;
    let lib = format!("lib{}.so", package.replace('-', "_"));
    let so = build_fmu_library(package, &lib)?;
    let data = std::fs::read(&so).map_err(|e| anyhow::anyhow!("{}: {e}", so.display()))?;
    let entries = vec![
        Entry {
            path: "modelDescription.xml".into(),
            data: xml.into_bytes(),
            executable: false,
        },
        Entry {
            path: format!("binaries/linux64/{name}.so"),
            data,
            executable: true,
        },
        Entry {
            path: "documentation/index.html".into(),
            data: documentation(title, body),
            executable: false,
        },
    ];
    write_fmu(name, out, &entries)
}

fn package_controller(out: Option<&Path>) -> anyhow::Result<PathBuf> {
    package_plain(
        "controller",
        "fmu-controller",
        describe_controller,
        (
            "controller: floating wind turbine MPC",
            "<p>FMI 2.0 Co-Simulation FMU of one floating wind turbine's controller (instantiate it once per turbine): \
a constant-power regulator (generator torque, eq 12 of Jard &amp; Snaiki) and a gain-scheduled model predictive controller \
(Clarabel QP, move blocking, Table 1 limits) that moves the platform to <code>target_y</code> with collective pitch and nacelle yaw.</p>\n\
<p>Inputs: measured <code>x, y, vx, vy, rotor_speed, generator_speed, wind_speed</code> and the targets \
<code>target_x, target_y, power_target</code>. Outputs (discrete, updated at the sample instants): <code>pitch, generator_torque, yaw</code> \
and diagnostics (<code>solver_status, solve_iterations, fallback_count</code>; <code>solve_time</code> is a local variable).</p>\n\
<p>Parameters: <code>model</code> (0 reduced 5-state, 1 15-state), <code>sample_time</code>, horizons, weights, limits, \
<code>start_delay</code>, <code>neutral_x/neutral_y</code>.</p>",
        ),
        out,
    )
}

fn package_farm_controller(out: Option<&Path>) -> anyhow::Result<PathBuf> {
    package_plain(
        "farm_controller",
        "fmu-farm-controller",
        describe_farm_controller,
        (
            "farm_controller: the wind farm controller in the loop",
            "<p>FMI 2.0 Co-Simulation FMU of the wind farm controller, one instance per farm (the paper's 1x3 layout; <code>turbine[i].neutral_x/y</code> move its sites). It estimates the free-stream speed and direction from what the turbines measure (inputs <code>turbine[i].x, y, wind_speed, wind_direction</code>), re-optimises the target layout by pattern search when the 10-min mean has moved by more than <code>trigger.direction</code> or <code>trigger.speed</code> (at most once per <code>trigger.min_interval</code>), and moves the targets in stages that keep <code>min_spacing</code> between platforms.</p>\n\
<p>Outputs (discrete): <code>turbine[i].target_x, target_y, power_target</code> for the turbine controllers, the estimate and counters. Parameters: <code>objective</code> (0 sum of rotor-normal winds, 1 power, 2 <code>demand</code>), <code>method</code> (0 steady, 1 episodes), <code>reoptimise</code>, the trigger, the search budget, <code>mooring.line_length</code>.</p>",
        ),
        out,
    )
}

fn main() {
    let cli = Cli::parse();
    let result = match cli.cmd {
        Cmd::Md { check } => md(check),
        Cmd::Package { which, farm, out } => match which.as_str() {
            "plant" => package_plant(farm.as_deref(), out.as_deref())
                .map(|p| println!("wrote {}", p.display())),
            "controller" => {
                package_controller(out.as_deref()).map(|p| println!("wrote {}", p.display()))
            }
            "farm_controller" => {
                package_farm_controller(out.as_deref()).map(|p| println!("wrote {}", p.display()))
            }
            "all" => package_plant(None, None)
                .map(|p| println!("wrote {}", p.display()))
                .and_then(|()| package_controller(None).map(|p| println!("wrote {}", p.display())))
                .and_then(|()| {
                    package_farm_controller(None).map(|p| println!("wrote {}", p.display()))
                }),
            other => Err(anyhow::anyhow!(
                "unknown FMU '{other}' (expected plant, controller, farm_controller or all)"
            )),
        },
    };
    if let Err(e) = result {
        eprintln!("xtask: {e}");
        std::process::exit(1);
    }
}
