//! The command line: every command of `orchestrator`, its options and their help (clap).

use clap::{Parser, Subcommand};
use std::path::PathBuf;

#[derive(Parser)]
#[command(
    name = "orchestrator",
    version,
    about = "FMI 2.0 co-simulation master for floating offshore wind farms"
)]
pub(crate) struct Cli {
    #[command(subcommand)]
    pub(crate) cmd: Cmd,
}

#[derive(Subcommand)]
pub(crate) enum Cmd {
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
pub(crate) enum ScenarioCmd {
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

fn parse_algorithm(s: &str) -> Result<orchestrator::scenario::Algorithm, String> {
    match s {
        "gauss_seidel" => Ok(orchestrator::scenario::Algorithm::GaussSeidel),
        "jacobi" => Ok(orchestrator::scenario::Algorithm::Jacobi),
        other => Err(format!("'{other}' is not gauss_seidel or jacobi")),
    }
}
