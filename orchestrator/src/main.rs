//! `orchestrator`: run co-simulation scenarios of FMI 2.0 FMUs, inspect FMUs.
#![forbid(unsafe_code)]

use anyhow::Context as _;
use clap::{Parser, Subcommand};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// A line on standard output; a closed pipe (`orchestrator optimize F | head -1`) ends the
/// program quietly instead of panicking in `println!`.
macro_rules! say {
    ($($t:tt)*) => {
        say_text(&(format!($($t)*) + "\n"))
    };
}

/// Writes `text` to standard output (see [`say!`]).
fn say_text(text: &str) {
    use std::io::Write as _;
    let mut out = std::io::stdout().lock();
    if let Err(e) = out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            std::process::exit(0);
        }
        eprintln!("orchestrator: standard output: {e}");
        std::process::exit(2);
    }
}

#[derive(Parser)]
#[command(
    name = "orchestrator",
    version,
    about = "FMI 2.0 co-simulation master for floating offshore wind farms"
)]
struct Cli {
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// Run a scenario, or a system file of another tool (an SSP 1.0 .ssp, an .ssd or a folder
    /// holding SystemStructure.ssd): writes DIR/timeseries.csv and DIR/summary.json (for a system
    /// file also DIR/scenario.toml, the scenario it was translated into, and DIR/ssp/).
    Run {
        /// The scenario file (TOML; see scenarios/*.toml), or an .ssp/.ssd.
        scenario: PathBuf,
        /// Output folder.
        #[arg(long, default_value = "out/run")]
        out: PathBuf,
        /// Worker threads (overrides run.threads; results are identical for any count).
        #[arg(long)]
        threads: Option<usize>,
        /// Only errors from the FMUs' logs.
        #[arg(long)]
        quiet: bool,
        /// For a system file: the communication step [s] (overrides its OSP baseStepSize).
        #[arg(long)]
        step: Option<f64>,
        /// For a system file: the stop time [s] (overrides its DefaultExperiment stopTime).
        #[arg(long)]
        stop_time: Option<f64>,
    },
    /// Write a scenario's system (every instance with its FMU, parameter values and
    /// connections, and the default experiment) for other co-simulation tools: an SSP 1.0
    /// archive (.ssp) or an OSP OspSystemStructure.xml (the FMUs are copied beside it).
    Export {
        /// The scenario file.
        scenario: PathBuf,
        /// ssp or osp.
        #[arg(long, value_parser = clap::builder::ValueParser::new(str::parse::<orchestrator::ssp::Format>))]
        format: orchestrator::ssp::Format,
        /// The .ssp to write (ssp), or the XML file (osp, conventionally OspSystemStructure.xml).
        #[arg(long)]
        out: PathBuf,
    },
    /// Find target positions and power targets by pattern search (the wind farm controller).
    Optimize {
        /// The optimisation file (see scenarios/optimize_s1.toml).
        file: PathBuf,
        /// Write the set-points as JSON here.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Instead of searching, evaluate the objective at the yaws that put the platforms at
        /// these sway positions [m] (one per turbine; e.g. the paper's own targets).
        #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
        at_targets: Option<Vec<f64>>,
        /// The objective's evaluation, overriding the file's `method`: steady or episodes.
        #[arg(long, value_parser = ["steady", "episodes"])]
        method: Option<String>,
    },
    /// Reproduce the paper's 1x3 case study: both scenarios, with and without repositioning,
    /// for each preset; writes the runs, figures, paper_comparison.csv and REPORT.md into DIR.
    Reproduce {
        /// Output folder.
        #[arg(long, default_value = "out/reproduce")]
        out: PathBuf,
        /// Folder with plant.fmu and controller.fmu (cargo xtask package all).
        #[arg(long, env = "FOWF_FMU_DIR", default_value = "target/fmu")]
        fmu_dir: PathBuf,
        /// Presets to run (fowfsim: stock FOWFSim-Dyn wake; paper: wake calibrated to the
        /// paper's (5, 3, 3) MW).
        #[arg(long, value_delimiter = ',', default_value = "fowfsim,paper")]
        presets: Vec<String>,
        /// Simulated time of every run [s].
        #[arg(long, default_value_t = 3600.0)]
        stop_time: f64,
        /// Seed of the Von Karman free stream.
        #[arg(long, default_value_t = 1)]
        seed: u32,
        /// The controllers' prediction models: the first is the study's (the paper's 15-state
        /// model by default), the others run the same study beside it (`<preset>-<model>/`).
        #[arg(long, value_delimiter = ',', default_value = "floating15,reduced", value_parser = clap::builder::ValueParser::new(str::parse::<turbine_control::PredictionModelKind>))]
        models: Vec<turbine_control::PredictionModelKind>,
        /// Only errors from the FMUs' logs.
        #[arg(long)]
        quiet: bool,
    },
    /// Resolve a preset and print its parameters (for `paper`: run the wake calibration against
    /// the paper's (5, 3, 3) MW and print the fit).
    Calibrate {
        /// Preset name.
        #[arg(default_value = "paper")]
        preset: String,
        /// Write the plant parameters as a TOML table here (usable as a scenario's plant
        /// `parameters`).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Write PNG figures (positions, inflow, power, control inputs) of DIR/timeseries.csv.
    Plot {
        /// A run's output folder.
        dir: PathBuf,
    },
    /// Run a base scenario over a matrix of winds, TIs, directions, seeds and master algorithms:
    /// writes sweep.csv (one row per case and turbine), a Markdown summary of the worst cases and
    /// every case's run into the output folder.
    /// Each list is an axis; missing axes keep the base's values. For job arrays: `--plan DIR`,
    /// then `--run-case DIR K` for each case (any machine), then `--collect DIR`.
    Sweep {
        /// The base scenario (with --out or --plan).
        #[arg(long)]
        base: Option<PathBuf>,
        /// Mean downwind wind speeds [m/s] (switches the plant to its Von Karman generator).
        #[arg(long, value_delimiter = ',')]
        wind: Option<Vec<f64>>,
        /// Turbulence intensities.
        #[arg(long, value_delimiter = ',')]
        ti: Option<Vec<f64>>,
        /// Mean wind directions from the x axis [deg] (cross-wind U tan(direction)).
        #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
        direction: Option<Vec<f64>>,
        /// Seeds of the Von Karman phases.
        #[arg(long, value_delimiter = ',')]
        seed: Option<Vec<u32>>,
        /// Master algorithms: gauss_seidel, jacobi.
        #[arg(long, value_delimiter = ',', value_parser = parse_algorithm)]
        algorithm: Option<Vec<orchestrator::scenario::Algorithm>>,
        /// Stop time of every case [s] (default: the base's).
        #[arg(long)]
        stop_time: Option<f64>,
        /// Cases run at once (default: the machine's cores).
        #[arg(long)]
        jobs: Option<usize>,
        /// Plan, run and collect the whole sweep into this folder.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Only write the plan and the cases' scenarios into this folder.
        #[arg(long, value_name = "DIR", conflicts_with_all = ["out", "run_case", "collect"])]
        plan: Option<PathBuf>,
        /// Run case K of the plan in DIR.
        #[arg(long, num_args = 2, value_names = ["DIR", "K"], conflicts_with_all = ["out", "collect"])]
        run_case: Option<Vec<String>>,
        /// Merge the cases of the plan in DIR into sweep.csv and the Markdown summary.
        #[arg(long, value_name = "DIR", conflicts_with = "out")]
        collect: Option<PathBuf>,
        /// Only errors from the FMUs' logs.
        #[arg(long)]
        quiet: bool,
    },
    /// The case study for any farm: the plant FMU of the layout, the wind farm controller, the
    /// static and the repositioned farm through the FMUs; writes the runs, study.csv, STUDY.md
    /// and the figures into DIR.
    Study {
        /// The farm file (a grid or a list of turbines; see docs/study.md). With --realtime the
        /// paper's 1x3 when absent.
        #[arg(long, required_unless_present = "realtime")]
        farm: Option<PathBuf>,
        /// The realtime study instead (docs/farm-controller.md §8): the wind farm controller in
        /// the loop against the static farm and the one-shot layout, as the mean wind turns by
        /// +-turn-deg and its speed goes to speed-to half way through each run, for both
        /// scenarios and every seed. Writes realtime.csv, REALTIME.md and the figures.
        #[arg(long)]
        realtime: bool,
        /// Realtime study: seeds of the turbulence (one set of runs each).
        #[arg(
            long,
            value_delimiter = ',',
            default_value = "1,2,3",
            requires = "realtime"
        )]
        seeds: Vec<u32>,
        /// Realtime study: the turn of the mean direction [deg] (runs with + and -).
        #[arg(long, default_value_t = 8.0, requires = "realtime")]
        turn_deg: f64,
        /// Realtime study: the mean speed after the speed change [m/s].
        #[arg(long, default_value_t = 11.0, requires = "realtime")]
        speed_to: f64,
        /// Realtime study: duration of the change [s].
        #[arg(long, default_value_t = 600.0, requires = "realtime")]
        change_duration: f64,
        /// Realtime study: runs at once, one thread each (default: the machine's cores; the
        /// results do not depend on it).
        #[arg(long, requires = "realtime")]
        parallel_runs: Option<usize>,
        /// Output folder.
        #[arg(long, default_value = "out/study")]
        out: PathBuf,
        /// Folder with a packaged plant.fmu (any layout) and controller.fmu.
        #[arg(long, env = "FOWF_FMU_DIR", default_value = "target/fmu")]
        fmu_dir: PathBuf,
        /// Plant preset: fowfsim (stock FOWFSim-Dyn wake) or paper (wake calibrated to the
        /// paper's 1x3).
        #[arg(long, default_value = "fowfsim")]
        preset: String,
        /// Mean downwind wind speed [m/s] (Von Karman free stream).
        #[arg(long, default_value_t = plant_model::reference::PAPER_MEAN_WIND)]
        wind_mean: f64,
        /// Turbulence intensity.
        #[arg(long, default_value_t = plant_model::reference::TURBULENCE_INTENSITY)]
        ti: f64,
        /// Von Karman length scale [m].
        #[arg(long, default_value_t = plant_model::reference::LENGTH_SCALE)]
        length_scale: f64,
        /// Seed of the Von Karman phases (the realtime study: --seeds).
        #[arg(long, default_value_t = 1, conflicts_with = "realtime")]
        seed: u32,
        /// Mean wind direction from the x axis [deg] (cross-wind U tan(direction)).
        #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
        direction_deg: f64,
        /// A wind series instead (CSV t, u, v [, du_dt, dv_dt]; replaces the Von Karman options).
        #[arg(long, conflicts_with_all = ["wind_mean", "ti", "length_scale", "seed", "direction_deg"])]
        wind_file: Option<PathBuf>,
        /// Objective: max-power (scenario 1 as power, capped at rated), max-wind (scenario 1 as
        /// the paper states it: the sum of rotor-normal winds), or demand with --demand-mw
        /// (scenario 2).
        /// (default: demand when --demand-mw is given, else max-power)
        #[arg(long, value_parser = ["max-power", "max-wind", "demand"])]
        objective: Option<String>,
        /// Farm power demand [MW] (power tracking, the paper's scenario 2).
        #[arg(long)]
        demand_mw: Option<f64>,
        /// Simulated time of each run [s] (default 3600; the realtime study 7200, the change
        /// half way).
        #[arg(long)]
        stop_time: Option<f64>,
        /// The optimiser's objective evaluation: steady or episodes (default: episodes up to 3
        /// turbines, steady above).
        #[arg(long, value_parser = clap::builder::ValueParser::new(str::parse::<orchestrator::layout_control::Method>))]
        method: Option<orchestrator::layout_control::Method>,
        /// The controllers' prediction model: floating15 (the paper's) or reduced.
        #[arg(long, default_value = "floating15", conflicts_with = "realtime", value_parser = clap::builder::ValueParser::new(str::parse::<turbine_control::PredictionModelKind>))]
        model: turbine_control::PredictionModelKind,
        /// Worker threads of each co-simulation (default: the machine's cores; the output is the
        /// same for any count; the realtime study: --parallel-runs).
        #[arg(long, conflicts_with = "realtime")]
        threads: Option<usize>,
        /// Only errors from the FMUs' logs.
        #[arg(long)]
        quiet: bool,
    },
    /// Write scenarios: `scenario new --farm FILE` writes a scenario with a [farm] section for
    /// editing.
    Scenario {
        #[command(subcommand)]
        cmd: ScenarioCmd,
    },
    /// Print an FMU's variables (every attribute, declared types resolved), capabilities and
    /// default experiment.
    Inspect {
        /// The .fmu file.
        fmu: PathBuf,
        /// JSON instead of the table.
        #[arg(long)]
        json: bool,
    },
}

#[derive(Subcommand)]
enum ScenarioCmd {
    /// A scenario for a farm file: the plant, one controller per turbine and every connection
    /// generated from a [farm] section, with the per-turbine settings listed for editing.
    New {
        /// The farm file.
        #[arg(long)]
        farm: PathBuf,
        /// The scenario to write.
        #[arg(long, default_value = "scenario.toml")]
        out: PathBuf,
        /// Folder with plant.fmu and controller.fmu.
        #[arg(long, env = "FOWF_FMU_DIR", default_value = "target/fmu")]
        fmu_dir: PathBuf,
        /// Overwrite an existing file.
        #[arg(long)]
        force: bool,
    },
}

fn sink(quiet: bool) -> fmi2_host::LogSink {
    if quiet {
        let inner = fmi2_host::stderr_sink();
        std::sync::Arc::new(move |r: &fmi2_host::LogRecord| {
            if !matches!(r.status, fmi2_host::Status::Ok | fmi2_host::Status::Warning) {
                inner(r);
            }
        })
    } else {
        fmi2_host::stderr_sink()
    }
}

fn parse_algorithm(s: &str) -> Result<orchestrator::scenario::Algorithm, String> {
    match s {
        "gauss_seidel" => Ok(orchestrator::scenario::Algorithm::GaussSeidel),
        "jacobi" => Ok(orchestrator::scenario::Algorithm::Jacobi),
        other => Err(format!("'{other}' is not gauss_seidel or jacobi")),
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli.cmd) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("orchestrator: {}", message(&e));
            exit_code(&e)
        }
    }
}

/// 3 when an FMU failed mid-run (the files written so far are complete), 4 when a sweep's
/// `--collect` found cases that did not run (the table is written; the message lists them),
/// else 2 (a refused command: bad scenario, FMU or input).
fn exit_code(e: &anyhow::Error) -> ExitCode {
    if let Some(orchestrator::sweep::SweepError::Incomplete { .. }) =
        e.downcast_ref::<orchestrator::sweep::SweepError>()
    {
        return ExitCode::from(4);
    }
    match e.downcast_ref::<orchestrator::Error>() {
        Some(orchestrator::Error::Run(_)) => ExitCode::from(3),
        _ => ExitCode::from(2),
    }
}

/// The error and those of its causes that its own message does not already quote.
fn message(e: &anyhow::Error) -> String {
    let mut text = e.to_string();
    for cause in e.chain().skip(1) {
        let c = cause.to_string();
        if !text.contains(&c) {
            text.push_str(": ");
            text.push_str(&c);
        }
    }
    text
}

fn run(cmd: Cmd) -> anyhow::Result<()> {
    match cmd {
        Cmd::Reproduce {
            out,
            fmu_dir,
            presets,
            stop_time,
            seed,
            models,
            quiet,
        } => {
            let opts = orchestrator::reproduce::Options {
                out: out.clone(),
                fmu_dir,
                presets,
                stop_time,
                seed,
                models,
            };
            orchestrator::reproduce::reproduce(&opts, sink(quiet))?;
            say!(
                "wrote {}/paper_comparison.csv, {}/REPORT.md and the runs and figures of each preset",
                out.display(),
                out.display()
            );
        }
        Cmd::Run {
            scenario,
            out,
            threads,
            quiet,
            step,
            stop_time,
        } => {
            let system = orchestrator::ssp::is_system_file(&scenario);
            if !system && (step.is_some() || stop_time.is_some()) {
                anyhow::bail!(
                    "--step and --stop-time are for system files (.ssp, .ssd); a scenario gives them in [run]"
                );
            }
            let path = if system {
                let p = orchestrator::ssp::translate(&scenario, &out, step, stop_time)
                    .map_err(orchestrator::Error::from)?;
                say!("{}: translated into {}", scenario.display(), p.display());
                p
            } else {
                scenario.clone()
            };
            let r = orchestrator::run_scenario(&path, &out, threads, sink(quiet))?;
            say!(
                "{}: {} steps, {} s simulated in {:.3} s (real-time factor {:.0}); wrote {}/timeseries.csv ({} rows) and summary.json",
                scenario.display(),
                r.ticks,
                r.simulated,
                r.wall_time,
                r.simulated / r.wall_time.max(1e-9),
                out.display(),
                r.rows
            );
            if let Some((instance, message)) = &r.terminated_by {
                say!(
                    "  ended at t = {} s by instance '{instance}', which asked to terminate (fmi2Discard, fmi2Terminated): {message}",
                    r.simulated
                );
            }
        }
        Cmd::Optimize {
            file,
            out,
            at_targets: Some(y),
            method,
        } => {
            let e = orchestrator::optimize::evaluate_file_at(&file, &y, method.as_deref())?;
            say!("{}: {e}", file.display());
            if out.is_some() {
                anyhow::bail!("--out is for a search, not --at-targets");
            }
        }
        Cmd::Optimize {
            file,
            out,
            at_targets: None,
            method,
        } => optimize(&file, out.as_deref(), method.as_deref())?,
        Cmd::Calibrate { preset, out } => calibrate(&preset, out.as_deref())?,
        Cmd::Plot { dir } => {
            for f in orchestrator::plot::plot_dir(&dir)? {
                say!("wrote {}", f.display());
            }
        }
        Cmd::Export {
            scenario,
            format,
            out,
        } => {
            let file =
                orchestrator::farm::load_scenario(&scenario).map_err(orchestrator::Error::from)?;
            let plan =
                orchestrator::master::Plan::resolve(file).map_err(orchestrator::Error::from)?;
            let r = orchestrator::ssp::export(&plan, format, &out)
                .map_err(orchestrator::Error::from)?;
            for w in &r.warnings {
                eprintln!("orchestrator: warning: {w}");
            }
            say!(
                "wrote {}: {} components, {} connections, {} parameter values",
                r.path.display(),
                r.components,
                r.connections,
                r.parameters
            );
        }
        Cmd::Inspect { fmu, json } => {
            let f = fmi2_host::Fmu::open(&fmu)?;
            let i = orchestrator::inspect::Inspection::of(f.path(), f.model_description());
            if json {
                let text = serde_json::to_string_pretty(&i).expect("plain data serialises");
                say_text(&format!("{text}\n"))
            } else {
                say_text(&i.table())
            }
        }
        Cmd::Scenario {
            cmd:
                ScenarioCmd::New {
                    farm,
                    out,
                    fmu_dir,
                    force,
                },
        } => {
            if out.exists() && !force {
                anyhow::bail!("{} exists (use --force to overwrite it)", out.display());
            }
            let n = orchestrator::farm::write_new_scenario(&farm, &out, &fmu_dir)?;
            say!(
                "wrote {} ({n} turbines); run it with: orchestrator run {} --out out/run",
                out.display(),
                out.display()
            );
        }
        Cmd::Study {
            farm,
            realtime,
            seeds,
            turn_deg,
            speed_to,
            change_duration,
            parallel_runs,
            out,
            fmu_dir,
            preset,
            wind_mean,
            ti,
            length_scale,
            seed,
            direction_deg,
            wind_file,
            objective,
            demand_mw,
            stop_time,
            method,
            model,
            threads,
            quiet,
        } => {
            use orchestrator::reproduce::scenario::WindSpec;
            use orchestrator::study::{StudyObjective, StudyOptions};
            if realtime {
                use orchestrator::study::realtime::{
                    Change, RealtimeOptions, RealtimeScenario, study,
                };
                if objective.is_some() || method.is_some() || wind_file.is_some() {
                    anyhow::bail!(
                        "--realtime runs both scenarios with the farm controller's steady method in a Von Karman wind: --objective, --method and --wind-file are not for it"
                    );
                }
                if preset != "fowfsim" || direction_deg != 0.0 {
                    anyhow::bail!(
                        "--realtime uses the fowfsim preset (the farm controller's model) and a wind along x before the change: not --preset {preset} or --direction-deg {direction_deg}"
                    );
                }
                let mut opts = RealtimeOptions::standard(farm, out.clone(), fmu_dir);
                opts.mean_wind = wind_mean;
                opts.turbulence_intensity = ti;
                opts.length_scale = length_scale;
                opts.seeds = seeds;
                opts.stop_time = stop_time.unwrap_or(opts.stop_time);
                opts.change_duration = change_duration;
                opts.changes = vec![
                    Change::Turn(turn_deg.to_radians()),
                    Change::Turn(-turn_deg.to_radians()),
                    Change::Speed(speed_to),
                ];
                opts.scenarios = vec![
                    RealtimeScenario::MaxWind,
                    RealtimeScenario::Demand(
                        demand_mw.map_or(plant_model::reference::DEMAND, |mw| mw * 1e6),
                    ),
                ];
                opts.parallel_runs = parallel_runs
                    .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
                let _ = (seed, model, threads);
                let r = study(&opts, sink(quiet))?;
                say!(
                    "{} runs; {}; wrote {}/realtime.csv, {}/REALTIME.md and the figures",
                    r.rows.len(),
                    if r.shortfalls.is_empty() {
                        "the re-optimising farm made at least as much energy after the change as the static and the one-shot farm in every run".to_string()
                    } else {
                        format!(
                            "the re-optimising farm fell short in {}: {}",
                            r.shortfalls.len(),
                            r.shortfalls.join("; ")
                        )
                    },
                    out.display(),
                    out.display()
                );
                return Ok(());
            }
            let farm = farm.context("--farm FILE is needed (or --realtime)")?;
            let stop_time = stop_time.unwrap_or(3600.0);
            let objective = match (
                objective.as_deref().unwrap_or(if demand_mw.is_some() {
                    "demand"
                } else {
                    "max-power"
                }),
                demand_mw,
            ) {
                ("max-power", None) => StudyObjective::MaxPower,
                ("max-wind", None) => StudyObjective::MaxWind,
                ("demand", Some(p)) => StudyObjective::Demand(p * 1e6),
                (other @ ("max-power" | "max-wind"), Some(_)) => {
                    anyhow::bail!("--demand-mw is for --objective demand, not {other}")
                }
                ("demand", None) => anyhow::bail!("--objective demand needs --demand-mw P"),
                (other, _) => {
                    anyhow::bail!("--objective {other}: known are max-power, max-wind, demand")
                }
            };
            let wind = match wind_file {
                Some(f) => WindSpec::File {
                    path: std::path::absolute(&f).with_context(|| f.display().to_string())?,
                },
                None => WindSpec::VonKarman {
                    mean_u: wind_mean,
                    direction: direction_deg.to_radians(),
                    turbulence_intensity: ti,
                    length_scale,
                    seed,
                },
            };
            let opts = StudyOptions {
                farm,
                out: out.clone(),
                fmu_dir,
                preset,
                wind,
                objective,
                stop_time,
                method,
                model,
                threads: threads
                    .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get())),
            };
            let r = orchestrator::study::study(&opts, sink(quiet))?;
            say!(
                "{} turbine{}: {:.3} MWh static, {:.3} MWh repositioned ({:+.2} %), {} limit violations; wrote {}/study.csv, {}/STUDY.md and the runs and figures",
                r.rows.len() - 1,
                if r.rows.len() == 2 { "" } else { "s" },
                r.energy[0],
                r.energy[1],
                r.gain_pct,
                r.limit_violations,
                out.display(),
                out.display()
            );
        }
        Cmd::Sweep {
            base,
            wind,
            ti,
            direction,
            seed,
            algorithm,
            stop_time,
            jobs,
            out,
            plan,
            run_case,
            collect,
            quiet,
        } => {
            use orchestrator::sweep;
            let axes = sweep::Axes {
                wind,
                ti,
                direction_deg: direction,
                seed,
                algorithm,
            };
            let need_base = || {
                base.clone()
                    .context("--base FILE is needed to plan a sweep")
            };
            if let Some(dir) = plan {
                let p = sweep::plan(&need_base()?, &axes, stop_time, &dir)?;
                say!(
                    "wrote {} and {} case scenarios under {}",
                    dir.join("plan.json").display(),
                    p.cases.len(),
                    dir.join("cases").display()
                );
            } else if let Some(rc) = run_case {
                let dir = PathBuf::from(&rc[0]);
                let k: usize = rc[1]
                    .parse()
                    .with_context(|| format!("--run-case: '{}' is not a case number", rc[1]))?;
                sweep::run_case(&dir, k, sink(quiet))?;
            } else if let Some(dir) = collect {
                let rows = sweep::collect(&dir)?;
                say!(
                    "wrote {} ({} rows) and {}",
                    dir.join("sweep.csv").display(),
                    rows.len(),
                    dir.join(sweep::SUMMARY).display()
                );
                let cases = sweep::unfinished(&dir)?;
                if !cases.is_empty() {
                    let total = sweep::read_plan(&dir)?.cases.len();
                    return Err(sweep::SweepError::Incomplete { dir, cases, total }.into());
                }
            } else {
                let dir =
                    out.context("one of --out DIR, --plan DIR, --run-case DIR K, --collect DIR")?;
                let jobs = jobs
                    .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
                let t0 = std::time::Instant::now();
                let rows = sweep::sweep(&need_base()?, &axes, stop_time, jobs, &dir, sink(quiet))?;
                let cases = rows.iter().map(|r| r.case).max().map_or(0, |c| c + 1);
                say!(
                    "{cases} cases on {jobs} jobs in {:.1} s: wrote {} and {}",
                    t0.elapsed().as_secs_f64(),
                    dir.join("sweep.csv").display(),
                    dir.join(sweep::SUMMARY).display()
                );
            }
        }
    }
    Ok(())
}

fn optimize(file: &Path, out: Option<&Path>, method: Option<&str>) -> anyhow::Result<()> {
    let sp = orchestrator::optimize::optimize_file_with(file, method)?;
    say!(
        "{}: {} by {} ({} evaluations from {} starts{}, cost {:.4}){}",
        file.display(),
        sp.objective,
        sp.method,
        sp.episodes,
        sp.starts,
        if sp.rows_tied {
            ", identical rows tied"
        } else {
            ""
        },
        sp.cost,
        if sp.budget_hit {
            "\nwarning: the search hit its evaluation budget before the mesh reached its tolerance (raise search.max_episodes)"
        } else {
            ""
        }
    );
    say!(
        "{:>7} {:>9} {:>10} {:>10} {:>11} {:>13}",
        "turbine",
        "yaw [deg]",
        "x [m]",
        "y [m]",
        "P_tar [MW]",
        "V_perp [m/s]"
    );
    for i in 0..sp.yaw_deg.len() {
        say!(
            "{:>7} {:>9.2} {:>10.2} {:>10.2} {:>11.3} {:>13.3}",
            i + 1,
            sp.yaw_deg[i],
            sp.target_x[i],
            sp.target_y[i],
            sp.power_target[i] / 1e6,
            sp.wind_normal[i]
        );
    }
    if let Some(out) = out {
        let json = serde_json::to_string_pretty(&sp)?;
        std::fs::write(out, json + "\n").with_context(|| out.display().to_string())?;
        say!("wrote {}", out.display());
    }
    Ok(())
}

fn calibrate(preset: &str, out: Option<&Path>) -> anyhow::Result<()> {
    let p = orchestrator::presets::Preset::resolve(preset, plant_model::reference::LINE_LENGTH)?;
    say!("preset '{}':", p.name);
    if let Some(c) = &p.calibration {
        let list = |v: &[f64], scale: f64| {
            v.iter()
                .map(|x| format!("{:.3}", x * scale))
                .collect::<Vec<_>>()
                .join(", ")
        };
        say!(
            "  steady aligned static farm, stock wake:  P = ({}) MW, |V| = ({}) m/s",
            list(&c.stock.power, 1e-6),
            list(&c.stock.wind_speed, 1.0)
        );
        say!(
            "  steady aligned static farm, calibrated: P = ({}) MW, |V| = ({}) m/s",
            list(&c.farm.power, 1e-6),
            list(&c.farm.wind_speed, 1.0)
        );
        say!(
            "  rms power error {:.3} W after {} static-farm evaluations",
            c.rms_error,
            c.evaluations
        );
    }
    let mut table = String::new();
    for (k, v) in p.plant_parameters() {
        say!("  {k} = {v:?}");
        table.push_str(&format!("\"{k}\" = {v:?}\n"));
    }
    // The shared parameters go to every controller too, from the same values.
    let controllers: Vec<String> = p
        .controller_parameters()
        .iter()
        .map(|(k, v)| format!("\"{k}\" = {v:?}"))
        .collect();
    say!("  on every controller: {}", controllers.join(", "));
    table.push_str(&format!(
        "# Shared with the controllers: set on every controller instance too:\n# {}\n",
        controllers.join(", ")
    ));
    if let Some(out) = out {
        std::fs::write(out, table).with_context(|| out.display().to_string())?;
        say!("wrote {}", out.display());
    }
    Ok(())
}
