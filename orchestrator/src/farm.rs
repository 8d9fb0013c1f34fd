//! Scenarios for N turbines without hand work: a `[farm]` section names a farm file and the FMUs,
//! and the plant instance, one controller per turbine (neutral positions from the farm file) and
//! every connection are generated; per-turbine values come as lists or by turbine number.
//!
//! ```toml
//! [farm]
//! layout = "farm.toml"                      # grid or list, relative to this file
//! plant_fmu = "../target/fmu/plant.fmu"     # a plant FMU of this toolkit, for any layout
//! controller_fmu = "../target/fmu/controller.fmu"
//! plant_parameters = { "wind.source" = 1, "wind.mean_u" = 12.0 }   # actuation_mode = 1 unless given
//! controller_parameters = { "mooring.line_length" = 920.0 }        # on every controller
//!
//! [farm.each]                               # one value per turbine, in the farm file's order
//! target_y = [72.0, -89.0, 70.0]
//!
//! [[farm.turbine]]                          # overrides by turbine number (1-based) or numbers
//! number = [3]
//! parameters = { start_delay = 500.0 }
//! ```
//!
//! The plant FMU of the layout is made from `plant_fmu` ([`crate::farm_fmu`]) into a cache
//! folder keyed by the template's bytes and the layout. Controllers are `turbine_1` ..
//! `turbine_N` and step before the plant (the order Gauss-Seidel uses); their targets default to
//! the turbine's initial position (the static farm). Without a `[record]` section the standard
//! farm columns are recorded. [`check_neutral_positions`] refuses, before the first step, a
//! controller whose neutral position is not its plant turbine's.

use crate::scenario::{
    ConnectionSection, Expander, FmuSection, InstanceSection, RecordSection, ScenarioError,
    ScenarioFile, Value, spanned,
};
use plant_model::Layout;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use toml::Spanned;

/// The `[farm]` section of a scenario file ([`cosim::scenario::Expander`]).
#[derive(Debug, Clone, Copy, Default)]
pub struct FarmExpander;

impl Expander for FarmExpander {
    fn key(&self) -> &str {
        "farm"
    }

    fn expand(&self, file: &mut ScenarioFile) -> Result<(), ScenarioError> {
        expand(file)
    }
}

/// Reads a scenario file of the orchestrator: the engine's format with the `[farm]` section.
///
/// # Errors
/// As [`ScenarioFile::load_with`].
pub fn load_scenario(path: &Path) -> Result<ScenarioFile, ScenarioError> {
    ScenarioFile::load_with(path, &[&FarmExpander])
}

/// As [`load_scenario`], from text (`path` for messages and relative paths).
///
/// # Errors
/// As [`ScenarioFile::parse_with`].
pub fn parse_scenario(path: &Path, text: String) -> Result<ScenarioFile, ScenarioError> {
    ScenarioFile::parse_with(path, text, &[&FarmExpander])
}

/// `[farm]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FarmSection {
    /// The farm file (relative to the scenario).
    pub layout: Spanned<String>,
    /// A packaged plant FMU of this toolkit (any layout).
    pub plant_fmu: Spanned<String>,
    /// The controller FMU.
    pub controller_fmu: Spanned<String>,
    /// Parameters of the plant instance.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub plant_parameters: BTreeMap<String, Spanned<Value>>,
    /// Parameters of every controller.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub controller_parameters: BTreeMap<String, Spanned<Value>>,
    /// Controller parameters with one value per turbine.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub each: BTreeMap<String, Spanned<Vec<Value>>>,
    /// Overrides by turbine number.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub turbine: Vec<TurbineOverride>,
}

/// `[[farm.turbine]]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TurbineOverride {
    /// Turbine number(s), 1-based.
    pub number: Spanned<Numbers>,
    /// Controller parameters of these turbines.
    pub parameters: BTreeMap<String, Spanned<Value>>,
}

/// One turbine number or a list.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Numbers {
    /// One.
    One(i64),
    /// Several.
    Many(Vec<i64>),
}

/// Plant measurements connected to each controller (same names on both sides).
pub const MEASUREMENTS: [&str; 8] = [
    "x",
    "y",
    "vx",
    "vy",
    "rotor_speed",
    "generator_speed",
    "wind_speed",
    "wind_direction",
];
/// Controller commands connected to the plant.
pub const COMMANDS: [&str; 3] = ["pitch", "generator_torque", "yaw"];
/// The columns recorded when a farm scenario has no `[record]`.
pub const RECORDED: [&str; 15] = [
    "plant.farm.power",
    "plant.wind.u",
    "plant.wind.v",
    "plant.turbine[{i}].x",
    "plant.turbine[{i}].y",
    "plant.turbine[{i}].power",
    "plant.turbine[{i}].wind_speed",
    "plant.turbine[{i}].wind_normal",
    "plant.turbine[{i}].generator_speed",
    "turbine_{i}.pitch",
    "turbine_{i}.yaw",
    "turbine_{i}.generator_torque",
    "turbine_{i}.fallback_count",
    "turbine_{i}.target_y_used",
    "turbine_{i}.target_y_requested",
];

/// The connections of a farm of `n` turbines: each plant measurement to its controller
/// (`plant.turbine[i].v -> turbine_i.v`) and each command back, one entry per variable over
/// `for_each = 1..n`.
pub fn connections(n: usize) -> Vec<ConnectionSection> {
    let each: Vec<i64> = (1..=n as i64).collect();
    MEASUREMENTS
        .iter()
        .map(|v| {
            (
                format!("plant.turbine[{{i}}].{v}"),
                format!("turbine_{{i}}.{v}"),
            )
        })
        .chain(COMMANDS.iter().map(|v| {
            (
                format!("turbine_{{i}}.{v}"),
                format!("plant.turbine[{{i}}].{v}"),
            )
        }))
        .map(|(from, to)| ConnectionSection {
            from: spanned(from),
            to: spanned(to),
            for_each: each.clone(),
            convert: None,
        })
        .collect()
}

/// Name of turbine `i`'s controller (1-based).
pub fn controller_name(i: usize) -> String {
    format!("turbine_{i}")
}

/// A path of the farm section, relative to the scenario file.
fn relative(file: &ScenarioFile, p: &str) -> PathBuf {
    let p = Path::new(p);
    if p.is_absolute() {
        p.to_path_buf()
    } else {
        file.path.parent().unwrap_or(Path::new(".")).join(p)
    }
}

/// Replaces the `[farm]` section of `file` by what it stands for (FMUs, instances, connections,
/// recording). Nothing happens without a `[farm]` section.
///
/// # Errors
/// An unreadable or invalid farm file or plant FMU, per-turbine lists of the wrong length,
/// turbine numbers out of range, names that clash with the file's own, with the file and line.
pub fn expand(file: &mut ScenarioFile) -> Result<(), ScenarioError> {
    let Some(farm) = file.section::<FarmSection>(FarmExpander.key())? else {
        return Ok(());
    };
    let at = |s: &Spanned<String>, m: String| file.error_at(s.span().start, m);
    let layout_path = relative(file, farm.layout.get_ref());
    let text = std::fs::read_to_string(&layout_path).map_err(|e| {
        at(
            &farm.layout,
            format!("farm.layout: cannot read {}: {e}", layout_path.display()),
        )
    })?;
    let layout = Layout::from_toml(&text)
        .map_err(|e| at(&farm.layout, format!("{}: {e}", layout_path.display())))?;
    let n = layout.len();
    let template = relative(file, farm.plant_fmu.get_ref());
    let plant = cached_plant_fmu(&template, &layout)
        .map_err(|e| at(&farm.plant_fmu, format!("farm.plant_fmu: {e}")))?;
    let controller = relative(file, farm.controller_fmu.get_ref());
    let s = &mut file.scenario;
    for name in ["plant", "controller"] {
        if s.fmu.iter().any(|f| f.name.get_ref() == name) {
            return Err(file.error(format!(
                "[[fmu]] '{name}' clashes with the one [farm] makes"
            )));
        }
    }
    let taken = |name: &str| s.instance.iter().any(|i| i.name.get_ref() == name);
    if taken("plant") || (1..=n).any(|i| taken(&controller_name(i))) {
        return Err(file.error(
            "[[instance]] names 'plant' and 'turbine_1' .. 'turbine_N' are made by [farm]",
        ));
    }
    let mut fmus = vec![
        FmuSection {
            name: spanned("plant".into()),
            path: spanned(plant.display().to_string()),
        },
        FmuSection {
            name: spanned("controller".into()),
            path: spanned(controller.display().to_string()),
        },
    ];
    fmus.append(&mut s.fmu);
    s.fmu = fmus;
    let mut per_turbine: Vec<BTreeMap<String, Spanned<Value>>> = layout
        .sites
        .iter()
        .map(|site| {
            let start = site.initial_position();
            BTreeMap::from([
                ("neutral_x".into(), spanned(Value::Real(site.neutral[0]))),
                ("neutral_y".into(), spanned(Value::Real(site.neutral[1]))),
                ("target_x".into(), spanned(Value::Real(start[0]))),
                ("target_y".into(), spanned(Value::Real(start[1]))),
            ])
        })
        .collect();
    for p in &mut per_turbine {
        for (k, v) in &farm.controller_parameters {
            p.insert(k.clone(), v.clone());
        }
    }
    for (k, list) in &farm.each {
        if list.get_ref().len() != n {
            return Err(file.error_at(
                list.span().start,
                format!(
                    "farm.each.{k}: {} values for the {n} turbines of {}",
                    list.get_ref().len(),
                    layout_path.display()
                ),
            ));
        }
        for (p, v) in per_turbine.iter_mut().zip(list.get_ref()) {
            p.insert(k.clone(), Spanned::new(list.span(), v.clone()));
        }
    }
    for o in &farm.turbine {
        let numbers = match o.number.get_ref() {
            Numbers::One(k) => vec![*k],
            Numbers::Many(v) => v.clone(),
        };
        for k in numbers {
            if k < 1 || k as usize > n {
                return Err(file.error_at(
                    o.number.span().start,
                    format!("farm.turbine.number = {k} outside [1, {n}]"),
                ));
            }
            for (name, v) in &o.parameters {
                per_turbine[k as usize - 1].insert(name.clone(), v.clone());
            }
        }
    }
    let mut instances: Vec<InstanceSection> = per_turbine
        .into_iter()
        .enumerate()
        .map(|(i, parameters)| InstanceSection {
            name: spanned(controller_name(i + 1)),
            fmu: spanned("controller".into()),
            decimation: 1,
            parameters,
        })
        .collect();
    let mut plant_parameters = BTreeMap::from([("actuation_mode".into(), spanned(Value::Int(1)))]);
    plant_parameters.extend(farm.plant_parameters.clone());
    instances.push(InstanceSection {
        name: spanned("plant".into()),
        fmu: spanned("plant".into()),
        decimation: 1,
        parameters: plant_parameters,
    });
    instances.append(&mut s.instance);
    s.instance = instances;
    let each: Vec<i64> = (1..=n as i64).collect();
    let mut connections = connections(n);
    connections.append(&mut s.connection);
    s.connection = connections;
    if s.record.is_none() {
        s.record = Some(RecordSection {
            interval: None,
            variables: RECORDED.iter().map(|v| spanned(v.to_string())).collect(),
            for_each: each,
        });
    }
    Ok(())
}

/// The plant FMU of `layout` made from `template`, in the cache (made once per template and
/// layout).
///
/// # Errors
/// As [`crate::farm_fmu::plant_fmu_for`].
pub fn cached_plant_fmu(
    template: &Path,
    layout: &Layout,
) -> Result<PathBuf, crate::farm_fmu::FarmFmuError> {
    let bytes = std::fs::read(template).map_err(|source| crate::farm_fmu::FarmFmuError::Io {
        path: template.to_path_buf(),
        source,
    })?;
    let key = fnv1a(&[&bytes, layout.to_toml().as_bytes()]);
    let dir = cache_dir();
    let path = dir.join(format!("plant-{}t-{key:016x}.fmu", layout.len()));
    if !path.is_file() {
        // A unique partial name, so concurrent makers do not collide; the rename is atomic.
        let partial = dir.join(format!(
            "plant-{key:016x}-{}-{:?}.fmu",
            std::process::id(),
            std::thread::current().id()
        ));
        crate::farm_fmu::plant_fmu_for(template, layout, &partial)?;
        std::fs::rename(&partial, &path).map_err(|source| crate::farm_fmu::FarmFmuError::Io {
            path: path.clone(),
            source,
        })?;
    }
    Ok(path)
}

/// Where made plant FMUs are kept: `$FOWF_CACHE`, else `$XDG_CACHE_HOME/fowf`, else
/// `~/.cache/fowf`, else the temporary folder.
pub fn cache_dir() -> PathBuf {
    let base = std::env::var_os("FOWF_CACHE")
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("XDG_CACHE_HOME").map(|d| PathBuf::from(d).join("fowf")))
        .or_else(|| std::env::var_os("HOME").map(|d| PathBuf::from(d).join(".cache").join("fowf")))
        .unwrap_or_else(|| std::env::temp_dir().join("fowf"));
    let dir = base.join("plants");
    if std::fs::create_dir_all(&dir).is_ok() {
        dir
    } else {
        let t = std::env::temp_dir().join("fowf-plants");
        let _ = std::fs::create_dir_all(&t);
        t
    }
}

/// FNV-1a (64 bit) over the parts.
fn fnv1a(parts: &[&[u8]]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for p in parts {
        for b in *p {
            h ^= u64::from(*b);
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
        h ^= 0xff;
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    h
}

/// Refuses a controller whose neutral position differs from that of the plant turbine it is
/// connected to (`<plant>.turbine[k].x -> <controller>.x`): such a controller steers its
/// platform to a target measured from the wrong anchor pattern and strands it.
///
/// # Errors
/// The controller, both positions and the plant's turbine, with the scenario file.
pub fn check_neutral_positions(plan: &crate::master::Plan) -> Result<(), ScenarioError> {
    let file = &plan.file;
    let value = |instance: &str, var: &str| -> Option<f64> {
        let ii = plan.instances.iter().position(|i| i.name == instance)?;
        let inst = file
            .scenario
            .instance
            .iter()
            .find(|i| i.name.get_ref() == instance)?;
        if let Some(v) = inst.parameters.get(var) {
            return Some(v.get_ref().as_f64());
        }
        plan.model_description(ii).variable(var)?.start_real()
    };
    for c in &file.scenario.connection {
        for (from, to) in crate::scenario::expand(c.from.get_ref(), &c.for_each)
            .into_iter()
            .zip(crate::scenario::expand(c.to.get_ref(), &c.for_each))
        {
            let (Some((pi, pv)), Some((ci, cv))) = (
                crate::scenario::split_name(&from),
                crate::scenario::split_name(&to),
            ) else {
                continue;
            };
            let Some(k) = pv
                .strip_prefix("turbine[")
                .and_then(|r| r.strip_suffix("].x"))
            else {
                continue;
            };
            if cv != "x" {
                continue;
            }
            for axis in ["x", "y"] {
                let plant = value(pi, &format!("turbine[{k}].neutral_{axis}"));
                let ctrl = value(ci, &format!("neutral_{axis}"));
                if let (Some(p), Some(q)) = (plant, ctrl)
                    && (p - q).abs() > 1e-6
                {
                    // The line of the controller's value when the file gives it.
                    let given = file
                        .scenario
                        .instance
                        .iter()
                        .find(|i| i.name.get_ref() == ci)
                        .and_then(|i| i.parameters.get(&format!("neutral_{axis}")))
                        .map(|v| v.span().start)
                        .filter(|s| *s > 0);
                    return Err(file.error_at(
                        given.unwrap_or(c.from.span().start),
                        format!(
                            "controller '{ci}' has neutral_{axis} = {q} m, but the plant turbine it measures ({pi}.turbine[{k}]) has neutral_{axis} = {p} m: \
                             the controller would steer its platform from the wrong anchor pattern (set neutral_{axis} = {p}; a [farm] section takes it from the farm file)"
                        ),
                    ));
                }
            }
        }
    }
    Ok(())
}

/// Writes to `out` a scenario for the farm file `farm` with a `[farm]` section (FMUs in
/// `fmu_dir`): the paper's wind and run settings, every per-turbine setting listed, comments
/// saying what each does. Returns the number of turbines.
///
/// # Errors
/// An unreadable or invalid farm file, an unwritable `out`.
pub fn write_new_scenario(farm: &Path, out: &Path, fmu_dir: &Path) -> anyhow::Result<usize> {
    use anyhow::Context as _;
    let text = std::fs::read_to_string(farm).with_context(|| farm.display().to_string())?;
    let layout = Layout::from_toml(&text).with_context(|| farm.display().to_string())?;
    layout
        .validate(crate::farm_fmu::min_spacing())
        .with_context(|| farm.display().to_string())?;
    let abs = |p: &Path| std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf());
    let q = |p: &Path| toml::Value::String(abs(p).display().to_string()).to_string();
    let list = |f: &dyn Fn(&plant_model::Site) -> f64| -> String {
        let v: Vec<String> = layout.sites.iter().map(|s| format!("{:?}", f(s))).collect();
        format!("[{}]", v.join(", "))
    };
    let n = layout.len();
    let s = format!(
        r#"# A co-simulation of the {n}-turbine farm of {farm_name}: the plant FMU, one controller FMU
# per turbine and every connection are generated from the [farm] section (the plant FMU of this
# layout is made from `plant_fmu`). Edit the targets below, then:
#   orchestrator run {this} --out out/run
# Written by `orchestrator scenario new --farm`.

[run]
start_time = 0.0          # s
stop_time = 3600.0        # s
step = 1.0                # s: communication step = controller sample time
# Controllers first, then the plant (they are generated in this order): each controller samples
# the plant at t and the plant applies its commands over [t, t + h]; the controllers step in
# parallel on `threads` workers (the output is the same for any count).
algorithm = "gauss_seidel"
threads = 2

[farm]
layout = {layout}
plant_fmu = {plant}
controller_fmu = {controller}
# Rotor mode and the paper's Von Karman free stream ({wind} m/s, TI {ti}, L = {length} m, seed 1).
plant_parameters = {{ "wind.source" = 1, "wind.mean_u" = {wind:?}, "wind.mean_v" = 0.0, "wind.turbulence_intensity" = {ti:?}, "wind.length_scale" = {length:?}, "wind.seed" = 1, "mooring.line_length" = {line:?} }}
# On every controller (the parameters shared with the plant must match the plant's).
controller_parameters = {{ "mooring.line_length" = {line:?}, power_target = {rated:e} }}

# One value per turbine, in the farm file's order. The targets are positions [m]; a target at
# the start position holds the platform there (the static farm).
[farm.each]
target_x = {tx}
target_y = {ty}
start_delay = {delay}

# Overrides of single turbines by number, for example:
# [[farm.turbine]]
# number = [2]
# parameters = {{ start_delay = 500.0, power_target = 4.0e6 }}
"#,
        farm_name = farm.display(),
        this = out.display(),
        layout = q(farm),
        plant = q(&fmu_dir.join("plant.fmu")),
        controller = q(&fmu_dir.join("controller.fmu")),
        tx = list(&|s| s.initial_position()[0]),
        ty = list(&|s| s.initial_position()[1]),
        delay = list(&|_| 0.0),
        wind = plant_model::reference::PAPER_MEAN_WIND,
        ti = plant_model::reference::TURBULENCE_INTENSITY,
        length = plant_model::reference::LENGTH_SCALE,
        line = plant_model::reference::LINE_LENGTH,
        rated = plant_model::TurbineType::nrel_5mw_oc4()
            .operation
            .rated_power,
    );
    if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).with_context(|| dir.display().to_string())?;
    }
    std::fs::write(out, s).with_context(|| out.display().to_string())?;
    Ok(n)
}
