//! Master overhead per instance step: two controller FMU instances cross-connected (three Real
//! signals each way), 0.001 s steps for 20 s (40,000 instance steps; the controllers sample every
//! 10 s, so a step is almost only FMI traffic). Three timings in one process:
//!
//! * floor: the same set/step/get calls straight through `fmi2-host` in a tight loop;
//! * orchestrator: `run_scenario` on the equivalent scenario (bus, scheduling, observers);
//! * the difference is the master's own overhead per instance step.
//!
//! `scripts/bench.sh` then runs `scripts/bench_fmpy_overhead.py` on the same FMU and reports the
//! ratio of fmpy's overhead (fmpy time minus the floor) to ours. Also times the closed-loop 1x3
//! hour of `scenarios/paper_1x3_fixed_targets.toml` through the FMUs.

use std::path::Path;
use std::time::Instant;

const STEPS: u64 = 50_000;
const REPEATS: usize = 3;
const H: f64 = 0.001;

fn floor_run(fmu_path: &Path, quiet: &fmi2_host::LogSink) -> f64 {
    let fmu = fmi2_host::Fmu::open(fmu_path).unwrap();
    let md = fmu.model_description();
    let vr = |n: &str| md.variable(n).unwrap().value_reference;
    let ins = [vr("x"), vr("y"), vr("vx")];
    let outs = [vr("pitch"), vr("yaw"), vr("generator_torque")];
    let ts = vr("sample_time");
    let mut a = fmu.instantiate("a", false, quiet.clone()).unwrap();
    let mut b = fmu.instantiate("b", false, quiet.clone()).unwrap();
    for i in [&mut a, &mut b] {
        i.setup_experiment(None, 0.0, Some(STEPS as f64 * H))
            .unwrap();
        i.set_real(&[ts], &[10.0]).unwrap();
        i.enter_initialization_mode().unwrap();
        i.exit_initialization_mode().unwrap();
    }
    let (mut ya, mut yb) = ([0.0; 3], [0.0; 3]);
    let t0 = Instant::now();
    for k in 0..STEPS {
        let t = k as f64 * H;
        let (ua, ub) = (yb, ya);
        a.set_real(&ins, &[84.0 + ua[0], ua[1], ua[2] * 1e-9])
            .unwrap();
        b.set_real(&ins, &[84.0 + ub[0], ub[1], ub[2] * 1e-9])
            .unwrap();
        a.do_step(t, H).unwrap();
        b.do_step(t, H).unwrap();
        a.get_real(&outs, &mut ya).unwrap();
        b.get_real(&outs, &mut yb).unwrap();
    }
    t0.elapsed().as_secs_f64() / (2 * STEPS) as f64
}

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf();
    let fmu_path = root.join("target/fmu/controller.fmu");
    assert!(fmu_path.exists(), "run `cargo xtask package all` first");
    let quiet: fmi2_host::LogSink = std::sync::Arc::new(|_r: &fmi2_host::LogRecord| {});
    // Orchestrator.
    let text = format!(
        r#"
[run]
stop_time = {stop}
step = {H}

[[fmu]]
name = "controller"
path = "{fmu}"

[[instance]]
name = "a"
fmu = "controller"
parameters = {{ sample_time = 10.0 }}

[[instance]]
name = "b"
fmu = "controller"
parameters = {{ sample_time = 10.0 }}

[[connection]]
from = "a.pitch"
to = "b.x"
[[connection]]
from = "a.yaw"
to = "b.y"
[[connection]]
from = "a.generator_torque"
to = "b.vx"
[[connection]]
from = "b.pitch"
to = "a.x"
[[connection]]
from = "b.yaw"
to = "a.y"
[[connection]]
from = "b.generator_torque"
to = "a.vx"

[record]
interval = {stop}
variables = ["a.pitch"]
"#,
        stop = STEPS as f64 * H,
        fmu = fmu_path.display()
    );
    let dir = root.join("target/bench");
    std::fs::create_dir_all(&dir).unwrap();
    let sc = dir.join("overhead.toml");
    std::fs::write(&sc, text).unwrap();
    // Alternate the two measurements and keep the fastest of each (the VM is shared and noisy).
    let mut floor = f64::INFINITY;
    let mut master = f64::INFINITY;
    for _ in 0..REPEATS {
        floor = floor.min(floor_run(&fmu_path, &quiet));
        let r = orchestrator::run_scenario(&sc, &dir.join("overhead-out"), None, quiet.clone())
            .unwrap();
        // The stepping loop only (loading and initialisation excluded, as in the floor loop).
        master = master.min(r.loop_time / (2 * r.ticks) as f64);
    }
    println!(
        "per instance step: direct fmi2-host calls (floor) {:.3} us, orchestrator {:.3} us, master overhead {:.3} us",
        floor * 1e6,
        master * 1e6,
        (master - floor) * 1e6
    );
    std::fs::write(
        dir.join("overhead.json"),
        format!(
            "{{\"floor_s\": {floor:e}, \"master_s\": {master:e}, \"steps\": {STEPS}, \"h\": {H}}}\n"
        ),
    )
    .unwrap();
    // The closed-loop 1x3 hour through the FMUs.
    let t0 = Instant::now();
    let r = orchestrator::run_scenario(
        &root.join("scenarios/paper_1x3_fixed_targets.toml"),
        &dir.join("fixed-out"),
        Some(1),
        quiet,
    )
    .unwrap();
    let wall = t0.elapsed().as_secs_f64();
    println!(
        "closed-loop 1x3 hour (plant + 3 MPC FMUs, 1 thread): {wall:.2} s, real-time factor {:.0}",
        r.simulated / wall
    );
}
