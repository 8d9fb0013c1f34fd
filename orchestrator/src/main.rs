//! `orchestrator`: run co-simulation scenarios of FMI 2.0 FMUs, inspect FMUs.
#![forbid(unsafe_code)]

mod cli;

use anyhow::Context as _;
use clap::Parser as _;
use cli::{Cli, Cmd, ScenarioCmd};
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
