//! The master with mock slaves: the algorithms' data flow, events, errors, observers,
//! decimation.

use super::*;
use crate::scenario::ScenarioFile;
use fmi2_host::{HostError, ModelDescription, Status};
use std::path::Path;
use std::sync::{Arc, Mutex};

const MOCK_XML: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="mock" guid="mock">
  <CoSimulation modelIdentifier="mock" canHandleVariableCommunicationStepSize="true"/>
  <ModelVariables>
    <ScalarVariable name="u" valueReference="0" causality="input" variability="continuous"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="offset" valueReference="1" causality="parameter" variability="tunable" initial="exact"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="k" valueReference="2" causality="parameter" variability="fixed" initial="exact"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="fail_at" valueReference="3" causality="parameter" variability="fixed" initial="exact"><Real start="1e300"/></ScalarVariable>
    <ScalarVariable name="y" valueReference="4" causality="output" variability="continuous"><Real unit="m"/></ScalarVariable>
    <ScalarVariable name="steps" valueReference="5" causality="output" variability="discrete"><Integer/></ScalarVariable>
    <ScalarVariable name="odd" valueReference="6" causality="output" variability="discrete"><Boolean/></ScalarVariable>
    <ScalarVariable name="n_in" valueReference="7" causality="input" variability="discrete"><Integer start="0"/></ScalarVariable>
    <ScalarVariable name="b_in" valueReference="8" causality="input" variability="discrete"><Boolean start="false"/></ScalarVariable>
    <ScalarVariable name="label" valueReference="9" causality="output" variability="discrete"><String/></ScalarVariable>
    <ScalarVariable name="discard_at" valueReference="10" causality="parameter" variability="fixed" initial="exact"><Real start="1e300"/></ScalarVariable>
    <ScalarVariable name="discard_terminates" valueReference="11" causality="parameter" variability="fixed" initial="exact"><Real start="1"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure/>
</fmiModelDescription>
"#;

/// Calls seen by the mocks: (instance, t, h) of every `do_step`.
type StepLog = Arc<Mutex<Vec<(String, f64, f64)>>>;

/// `y = k * steps + u + offset + 100 n_in + 1000 b_in`, evaluated at each step with the inputs
/// last set; `odd` is whether `steps` is odd; refuses `fmi2DoStep` from `t >= fail_at`.
struct MockSlave {
    name: String,
    n_in: i32,
    b_in: bool,
    u: f64,
    offset: f64,
    k: f64,
    fail_at: f64,
    discard_at: f64,
    discard_terminates: f64,
    /// Start of the step that returned Discard.
    discarded_from: f64,
    steps: i32,
    y: f64,
    log: StepLog,
}

impl MockSlave {
    fn evaluate(&mut self) {
        self.y = self.k * f64::from(self.steps)
            + self.u
            + self.offset
            + 100.0 * f64::from(self.n_in)
            + 1000.0 * f64::from(u8::from(self.b_in));
    }
}

impl Slave for MockSlave {
    fn setup_experiment(&mut self, _start: f64, _stop: Option<f64>) -> Result<(), Stop> {
        Ok(())
    }
    fn enter_initialization_mode(&mut self) -> Result<(), Stop> {
        Ok(())
    }
    fn exit_initialization_mode(&mut self) -> Result<(), Stop> {
        self.evaluate();
        Ok(())
    }
    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), Stop> {
        for (vr, v) in vrs.iter().zip(values) {
            match vr {
                0 => self.u = *v,
                1 => self.offset = *v,
                2 => self.k = *v,
                3 => self.fail_at = *v,
                10 => self.discard_at = *v,
                11 => self.discard_terminates = *v,
                _ => panic!("set_real of vr {vr}"),
            }
        }
        Ok(())
    }
    fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), Stop> {
        assert_eq!(vrs, [7], "only n_in is an Integer input");
        self.n_in = values[0];
        Ok(())
    }
    fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<(), Stop> {
        assert_eq!(vrs, [8], "only b_in is a Boolean input");
        self.b_in = values[0];
        Ok(())
    }
    fn set_string(&mut self, _: &[u32], _: &[&str]) -> Result<(), Stop> {
        unreachable!()
    }
    fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<(), Stop> {
        assert_eq!(vrs, [4]);
        out[0] = self.y;
        Ok(())
    }
    fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Result<(), Stop> {
        assert_eq!(vrs, [5], "only steps is an Integer output");
        out[0] = self.steps;
        Ok(())
    }
    fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> Result<(), Stop> {
        assert_eq!(vrs, [6], "only odd is a Boolean output");
        out[0] = self.steps % 2 == 1;
        Ok(())
    }
    fn get_string(&mut self, vrs: &[u32], out: &mut [String]) -> Result<(), Stop> {
        assert_eq!(vrs, [9], "only label is a String output");
        out[0] = format!("step \"{}\", done", self.steps);
        Ok(())
    }
    fn do_step(&mut self, t: f64, h: f64) -> Result<(), Stop> {
        self.log.lock().unwrap().push((self.name.clone(), t, h));
        if t >= self.discard_at {
            self.discarded_from = t;
            return Err(Stop {
                status: Status::Discard,
                function: "fmi2DoStep",
                instance: self.name.clone(),
                last_message: Some(format!("mock asks to stop at t = {t}")),
            });
        }
        if t >= self.fail_at {
            return Err(Stop {
                status: Status::Error,
                function: "fmi2DoStep",
                instance: self.name.clone(),
                last_message: Some(format!("mock failure at t = {t}")),
            });
        }
        self.steps += 1;
        self.evaluate();
        Ok(())
    }
    fn terminate(&mut self) -> Result<(), Stop> {
        Ok(())
    }
    fn terminated(&mut self) -> Option<f64> {
        // A quarter into the discarded step.
        (self.discard_terminates != 0.0).then_some(self.discarded_from + 0.25)
    }
}

struct MockModel {
    md: ModelDescription,
    log: StepLog,
}

impl Model for MockModel {
    fn model_description(&self) -> &ModelDescription {
        &self.md
    }
    fn instantiate(&self, name: &str, _log: LogSink) -> Result<Box<dyn Slave>, HostError> {
        Ok(Box::new(MockSlave {
            name: name.to_string(),
            n_in: 0,
            b_in: false,
            u: 0.0,
            offset: 0.0,
            k: 0.0,
            fail_at: 1e300,
            discard_at: 1e300,
            discard_terminates: 1.0,
            discarded_from: f64::NAN,
            steps: 0,
            y: 0.0,
            log: self.log.clone(),
        }))
    }
}

/// Every observation, and the finish.
#[derive(Default)]
struct Rows {
    rows: Vec<(u64, f64, Vec<f64>)>,
    texts: Vec<Vec<String>>,
    finished: Option<(f64, bool)>,
}

impl Observer for Rows {
    fn observe(&mut self, tick: u64, t: f64, bus: Bus<'_>) -> std::io::Result<()> {
        self.rows.push((tick, t, bus.values.to_vec()));
        self.texts.push(bus.texts.to_vec());
        Ok(())
    }
    fn finish(&mut self, t: f64, completed: bool) -> std::io::Result<()> {
        self.finished = Some((t, completed));
        Ok(())
    }
}

/// Two mocks, `a` (a step counter, `k = 1`) then `b` (which follows `a.y`), and `extra` lines.
fn scenario(run: &str, extra: &str) -> String {
    format!(
        r#"[run]
{run}

[[fmu]]
name = "mock"
path = "mock.fmu"

[[instance]]
name = "a"
fmu = "mock"
parameters = {{ k = 1.0 }}

[[instance]]
name = "b"
fmu = "mock"
{extra}

[[connection]]
from = "a.y"
to = "b.u"

[record]
variables = ["a.y", "b.y", "b.steps"]
"#
    )
}

struct Outcome {
    plan: Plan,
    rows: Rows,
    result: Result<Finished, RunError>,
    log: StepLog,
}

impl Outcome {
    /// The observed values of `name` at every observation.
    fn column(&self, name: &str) -> Vec<f64> {
        let s = self.plan.slot_of[name];
        self.rows.rows.iter().map(|(_, _, bus)| bus[s]).collect()
    }
}

fn simulate(text: &str) -> Outcome {
    simulate_with(text, MOCK_XML).unwrap()
}

/// As [`simulate`], with the models described by `xml`; errors of the plan are returned.
fn simulate_with(text: &str, xml: &str) -> Result<Outcome, PlanError> {
    let file = ScenarioFile::parse(Path::new("mock.toml"), text.to_string()).unwrap();
    let log: StepLog = Arc::default();
    let md = ModelDescription::from_xml(xml).unwrap();
    let model_log = log.clone();
    let plan = Plan::resolve_with(file, move |name, path| {
        assert_eq!((name, path), ("mock", Path::new("mock.fmu")));
        Ok(Box::new(MockModel {
            md: md.clone(),
            log: model_log.clone(),
        }) as Box<dyn Model>)
    })?;
    let mut rows = Rows::default();
    let result = run(&plan, fmi2_host::null_sink(), &mut [&mut rows]);
    Ok(Outcome {
        plan,
        rows,
        result,
        log,
    })
}

#[test]
fn a_stop_time_between_ticks_ends_with_a_shorter_last_step() {
    let o = simulate(&scenario("stop_time = 1.0\nstep = 0.3", ""));
    assert!(o.result.is_ok());
    let times: Vec<f64> = o.rows.rows.iter().map(|r| r.1).collect();
    assert_eq!(times.len(), 5);
    assert_eq!(*times.last().unwrap(), 1.0, "{times:?}");
    assert_eq!(o.rows.finished, Some((1.0, true)));
    let log = o.log.lock().unwrap();
    let (t, h) = log
        .iter()
        .filter(|(n, _, _)| n == "a")
        .map(|(_, t, h)| (*t, *h))
        .next_back()
        .unwrap();
    assert!(
        (t - 0.9).abs() < 1e-12 && (h - 0.1).abs() < 1e-12,
        "last step {t} + {h}"
    );
}

#[test]
fn a_fixed_step_fmu_refuses_a_stop_time_between_ticks_and_any_run_is_one_step_or_more() {
    let fixed = MOCK_XML.replace(" canHandleVariableCommunicationStepSize=\"true\"", "");
    let e = simulate_with(&scenario("stop_time = 1.0\nstep = 0.3", ""), &fixed)
        .err()
        .unwrap()
        .to_string();
    assert!(
        e.contains("cannot take a variable communication step")
            && e.contains("instance 'a'")
            && e.contains("use stop_time = 0.9 or 1.2 s"),
        "{e}"
    );
    // A whole number of steps is fine for it, and a decimated instance ending on its grid too.
    assert!(simulate_with(&scenario("stop_time = 1.2\nstep = 0.3", ""), &fixed).is_ok());
    let e = simulate_with(
        &scenario("stop_time = 10.0\nstep = 1.0", "decimation = 3"),
        &fixed,
    )
    .err()
    .unwrap()
    .to_string();
    assert!(e.contains("instance 'b'") && e.contains("its 3 s"), "{e}");
    let e = simulate_with(&scenario("stop_time = 0.5\nstep = 1.0", ""), MOCK_XML)
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("shorter than one step"), "{e}");
}

#[test]
fn jacobi_reads_the_previous_outputs_and_gauss_seidel_the_current_ones() {
    let jacobi = simulate(&scenario(
        "stop_time = 5.0\nstep = 1.0\nalgorithm = \"jacobi\"",
        "",
    ));
    let gs = simulate(&scenario(
        "stop_time = 5.0\nstep = 1.0\nalgorithm = \"gauss_seidel\"",
        "",
    ));
    assert!(jacobi.result.is_ok() && gs.result.is_ok());
    // a counts its steps; b.y is the a.y it was given before its step.
    assert_eq!(jacobi.column("a.y"), [0.0, 1.0, 2.0, 3.0, 4.0, 5.0]);
    assert_eq!(gs.column("a.y"), [0.0, 1.0, 2.0, 3.0, 4.0, 5.0]);
    assert_eq!(jacobi.column("b.y"), [0.0, 0.0, 1.0, 2.0, 3.0, 4.0]);
    assert_eq!(gs.column("b.y"), [0.0, 1.0, 2.0, 3.0, 4.0, 5.0]);
    assert_eq!(gs.column("b.steps"), [0.0, 1.0, 2.0, 3.0, 4.0, 5.0]);
}

#[test]
fn parallel_jacobi_gives_the_same_rows() {
    let one = simulate(&scenario("stop_time = 8.0\nstep = 0.5\nthreads = 1", ""));
    let two = simulate(&scenario("stop_time = 8.0\nstep = 0.5\nthreads = 2", ""));
    assert_eq!(one.rows.rows, two.rows.rows);
}

#[test]
fn events_fire_before_the_step_of_their_tick() {
    let o = simulate(&format!(
        "{}\n[[event]]\ntime = 3.0\nset = {{ \"a.offset\" = 100.0 }}\n",
        scenario(
            "stop_time = 6.0\nstep = 1.0\nalgorithm = \"gauss_seidel\"",
            ""
        )
    ));
    assert!(o.result.is_ok());
    assert_eq!(o.plan.events[0].0, 3);
    // Observed after the tick's step: the step from t = 3 s (tick 4's row) sees the offset.
    assert_eq!(o.column("a.y"), [0.0, 1.0, 2.0, 3.0, 104.0, 105.0, 106.0]);
}

#[test]
fn a_slave_error_stops_the_run_naming_the_instance() {
    let o = simulate(&scenario(
        "stop_time = 10.0\nstep = 1.0\nalgorithm = \"gauss_seidel\"",
        "parameters = { fail_at = 4.0 }",
    ));
    let e = o.result.unwrap_err();
    assert!(matches!(e, RunError::Fmu { t, .. } if t == 4.0), "{e}");
    let message = e.to_string();
    assert!(
        message.contains("at t = 4 s")
            && message.contains("instance 'b'")
            && message.contains("fmi2DoStep")
            && message.contains("mock failure"),
        "{message}"
    );
    // Rows up to the last completed tick, then the observers are finished.
    let ticks: Vec<u64> = o.rows.rows.iter().map(|r| r.0).collect();
    assert_eq!(ticks, [0, 1, 2, 3, 4]);
    assert_eq!(o.rows.finished, Some((4.0, false)));
    // a stepped at t = 4 s (before b in file order); nothing stepped after the failure.
    let log = o.log.lock().unwrap();
    assert_eq!(log.last().unwrap(), &("b".to_string(), 4.0, 1.0));
}

#[test]
fn observers_see_every_row_at_its_time() {
    let o = simulate(&scenario(
        "start_time = 0.5\nstop_time = 3.0\nstep = 0.25",
        "",
    ));
    assert_eq!(o.result.as_ref().unwrap().ticks, 10);
    let seen: Vec<(u64, f64)> = o.rows.rows.iter().map(|r| (r.0, r.1)).collect();
    let want: Vec<(u64, f64)> = (0..=10).map(|k| (k, 0.5 + k as f64 * 0.25)).collect();
    assert_eq!(seen, want);
    assert_eq!(o.rows.finished, Some((3.0, true)));
    assert_eq!(o.plan.record.len(), 3);
    assert_eq!(o.plan.record[0].0, "a.y [m]");
}

#[test]
fn a_decimated_slave_steps_every_n_ticks_and_ends_at_the_stop_time() {
    let o = simulate(&scenario(
        "stop_time = 10.0\nstep = 1.0\nalgorithm = \"gauss_seidel\"",
        "decimation = 3",
    ));
    assert!(o.result.is_ok());
    let log = o.log.lock().unwrap();
    let b: Vec<(f64, f64)> = log
        .iter()
        .filter(|(n, _, _)| n == "b")
        .map(|(_, t, h)| (*t, *h))
        .collect();
    assert_eq!(b, [(0.0, 3.0), (3.0, 3.0), (6.0, 3.0), (9.0, 1.0)]);
    assert_eq!(log.iter().filter(|(n, _, _)| n == "a").count(), 10);
    // b's outputs reach the bus when they are valid, at the end of each macro step (3, 6, 9
    // and the stop time), and hold in between.
    assert_eq!(
        o.column("b.steps"),
        [0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 2.0, 2.0, 2.0, 3.0, 4.0]
    );
}

#[test]
fn names_are_resolved_against_the_models_before_anything_runs() {
    let file = ScenarioFile::parse(
        Path::new("mock.toml"),
        scenario("stop_time = 1.0\nstep = 1.0", "parameters = { gain = 2.0 }"),
    )
    .unwrap();
    let md = ModelDescription::from_xml(MOCK_XML).unwrap();
    let e = Plan::resolve_with(file, |_, _| {
        Ok(Box::new(MockModel {
            md: md.clone(),
            log: Arc::default(),
        }) as Box<dyn Model>)
    })
    .unwrap_err()
    .to_string();
    assert!(
        e.starts_with("mock.toml:17: 'b.gain': instance 'b' (mock) has no variable 'gain'"),
        "{e}"
    );
}

/// Three instances, `c` independent of `a` and `b` (it reads nothing): under Gauss-Seidel `b`
/// (which reads `a`) starts a new stage, and `c` joins it.
fn three(run: &str) -> String {
    format!(
        "{}\n[[instance]]\nname = \"c\"\nfmu = \"mock\"\nparameters = {{ k = 3.0 }}\n",
        scenario(run, "")
    )
    .replace(
        "[record]\nvariables = [\"a.y\", \"b.y\", \"b.steps\"]",
        "[record]\nvariables = [\"a.y\", \"b.y\", \"b.steps\", \"c.y\"]",
    )
}

#[test]
fn gauss_seidel_steps_independent_neighbours_together_with_the_same_rows() {
    let one = simulate(&three(
        "stop_time = 6.0\nstep = 1.0\nalgorithm = \"gauss_seidel\"\nthreads = 1",
    ));
    let two = simulate(&three(
        "stop_time = 6.0\nstep = 1.0\nalgorithm = \"gauss_seidel\"\nthreads = 2",
    ));
    assert_eq!(stages(&one.plan.instances), vec![0..1, 1..3]);
    assert!(one.result.is_ok() && two.result.is_ok());
    assert_eq!(one.rows.rows, two.rows.rows);
    // b still sees the a.y of the same tick (Gauss-Seidel), c counts its own steps.
    assert_eq!(two.column("b.y"), [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
    assert_eq!(two.column("c.y"), [0.0, 3.0, 6.0, 9.0, 12.0, 15.0, 18.0]);
    assert!(crate::threads_warning(&two.plan).is_none());
    // Two instances that read each other in turn cannot step together: the warning says so.
    let chain = simulate(&scenario(
        "stop_time = 2.0\nstep = 1.0\nalgorithm = \"gauss_seidel\"\nthreads = 2",
        "",
    ));
    let w = crate::threads_warning(&chain.plan).unwrap();
    assert!(
        w.contains("2 threads have nothing to do in parallel"),
        "{w}"
    );
}

/// Boolean outputs are read with `fmi2GetBoolean` (the mock's `fmi2GetInteger` refuses them);
/// Integer and Boolean outputs feed inputs of their own type through `fmi2SetInteger` and
/// `fmi2SetBoolean`, and a Real input with `convert = "to_real"`.
#[test]
fn every_type_is_read_and_set_with_its_own_function() {
    let text = r#"[run]
stop_time = 3.0
step = 1.0

[[fmu]]
name = "mock"
path = "mock.fmu"

[[instance]]
name = "a"
fmu = "mock"

[[instance]]
name = "b"
fmu = "mock"

[[connection]]
from = "a.steps"
to = "b.n_in"

[[connection]]
from = "a.odd"
to = "b.b_in"

[[connection]]
from = "a.odd"
to = "b.u"
convert = "to_real"

[record]
variables = ["a.steps", "a.odd", "b.y"]
"#;
    let o = simulate(text);
    o.result.as_ref().unwrap();
    assert_eq!(o.column("a.odd"), [0.0, 1.0, 0.0, 1.0]);
    // b.y = 100 n_in + 1000 b_in + u, with Jacobi's one-step lag: a's outputs of the tick before.
    assert_eq!(o.column("b.y"), [0.0, 0.0, 1101.0, 200.0]);
}

#[test]
fn connections_of_different_types_need_a_conversion_and_strings_none() {
    let base = |from: &str, to: &str, extra: &str| {
        format!(
            "[run]\nstop_time = 1.0\nstep = 1.0\n\n[[fmu]]\nname = \"mock\"\npath = \"mock.fmu\"\n\n[[instance]]\nname = \"a\"\nfmu = \"mock\"\n\n[[instance]]\nname = \"b\"\nfmu = \"mock\"\n\n[[connection]]\nfrom = \"{from}\"\nto = \"{to}\"\n{extra}"
        )
    };
    for (from, to, extra, expected) in [
        ("a.steps", "b.u", "", "add convert = \"to_real\""),
        ("a.y", "b.n_in", "", "Real output to Integer input"),
        (
            "a.y",
            "b.u",
            "convert = \"to_real\"\n",
            "does not apply to Real -> Real",
        ),
        (
            "a.steps",
            "b.u",
            "convert = \"to_int\"\n",
            "the only conversion is \"to_real\"",
        ),
        ("a.label", "b.u", "", "String output to Real input"),
    ] {
        let e = simulate_with(&base(from, to, extra), MOCK_XML)
            .err()
            .unwrap()
            .to_string();
        assert!(e.contains(expected), "{from} -> {to}: {e}");
        assert!(e.starts_with("mock.toml:"), "{e}");
    }
}

#[test]
fn scenario_values_are_checked_when_the_plan_is_resolved() {
    for (params, expected) in [
        ("k = \"abc\"", "is a Real, give a number"),
        ("y = 1.0", "output with initial = \"calculated\""),
        ("n_in = 2.5", "give a whole number"),
        ("b_in = 2", "is a Boolean"),
    ] {
        let text = scenario(
            "stop_time = 1.0\nstep = 1.0",
            &format!("parameters = {{ {params} }}"),
        );
        let e = simulate_with(&text, MOCK_XML).err().unwrap().to_string();
        assert!(e.contains(expected), "{params}: {e}");
        assert!(e.contains("mock.toml:"), "{e}");
    }
    // An event may set a tunable parameter, not a fixed one.
    let text = scenario("stop_time = 2.0\nstep = 1.0", "")
        + "\n[[event]]\ntime = 1.0\nset = { \"b.k\" = 2.0 }\n";
    let e = simulate_with(&text, MOCK_XML).err().unwrap().to_string();
    assert!(
        e.contains("a fixed parameter is set before initialisation"),
        "{e}"
    );
    let text = scenario("stop_time = 2.0\nstep = 1.0", "")
        + "\n[[event]]\ntime = 1.0\nset = { \"b.offset\" = 2.0 }\n";
    simulate_with(&text, MOCK_XML).unwrap().result.unwrap();
}

/// A Discard with fmi2Terminated ends the run cleanly, with a last row at the slave's last
/// successful time; without it the run fails, saying why.
#[test]
fn a_discard_ends_the_run_when_the_slave_asks_to_terminate() {
    let text = scenario(
        "stop_time = 5.0\nstep = 1.0",
        "parameters = { discard_at = 2.0 }",
    );
    let o = simulate(&text);
    let f = o.result.as_ref().unwrap();
    assert_eq!((f.ticks, f.end_time), (2, 2.25));
    let (by, message) = f.terminated_by.clone().unwrap();
    assert_eq!(by, "b");
    assert!(message.contains("mock asks to stop at t = 2"), "{message}");
    let times: Vec<f64> = o.rows.rows.iter().map(|r| r.1).collect();
    assert_eq!(times, [0.0, 1.0, 2.0, 2.25]);
    assert_eq!(o.rows.finished, Some((2.25, true)));

    let text = scenario(
        "stop_time = 5.0\nstep = 1.0",
        "parameters = { discard_at = 2.0, discard_terminates = 0.0 }",
    );
    let o = simulate(&text);
    let e = o.result.err().unwrap().to_string();
    assert!(e.contains("did not ask to terminate"), "{e}");
    assert!(e.contains("at t = 2 s"), "{e}");
    assert_eq!(o.rows.finished, Some((2.0, false)));
}

#[test]
fn events_off_the_step_grid_are_refused_or_rounded_on_request() {
    let event = "\n[[event]]\ntime = 1.4\nset = { \"b.offset\" = 2.0 }\n";
    let text = scenario("stop_time = 3.0\nstep = 1.0", "") + event;
    let e = simulate_with(&text, MOCK_XML).err().unwrap().to_string();
    assert!(
        e.contains("event time 1.4 s is not a communication point")
            && e.contains("use 1 or 2 s, or set run.round_events = true")
            && e.contains("mock.toml:"),
        "{e}"
    );
    let text = scenario("stop_time = 3.0\nstep = 1.0\nround_events = true", "") + event;
    let o = simulate_with(&text, MOCK_XML).unwrap();
    o.result.as_ref().unwrap();
    assert_eq!(o.plan.events[0].0, 1);
    assert!(
        o.plan.warnings[0].contains("applied at 1 s"),
        "{:?}",
        o.plan.warnings
    );
}

/// The t = start row sees the start-time events and the connected inputs from slaves earlier in
/// the file (initialised first).
#[test]
fn the_start_row_follows_the_initialisation_order() {
    let text = scenario("stop_time = 2.0\nstep = 1.0", "").replace(
        "parameters = { k = 1.0 }",
        "parameters = { k = 1.0, offset = 5.0 }",
    ) + "\n[[event]]\ntime = 0.0\nset = { \"b.offset\" = 7.0 }\n";
    let o = simulate(&text);
    o.result.as_ref().unwrap();
    // b.y = u + offset with u = a.y = 5 at the start, set before b leaves initialization mode.
    assert_eq!(o.column("a.y")[0], 5.0);
    assert_eq!(o.column("b.y")[0], 12.0);
}

/// String outputs are read with fmi2GetString and reach the observers on the text bus.
#[test]
fn string_outputs_are_recorded() {
    let text = scenario("stop_time = 2.0\nstep = 1.0", "").replace(
        r#"variables = ["a.y", "b.y", "b.steps"]"#,
        r#"variables = ["a.y", "a.label"]"#,
    );
    let o = simulate(&text);
    o.result.as_ref().unwrap();
    assert_eq!(o.plan.record[1], ("a.label".to_string(), Column::Text(0)));
    let labels: Vec<&str> = o.rows.texts.iter().map(|t| t[0].as_str()).collect();
    assert_eq!(
        labels,
        ["step \"0\", done", "step \"1\", done", "step \"2\", done"]
    );
}

/// In a parallel Jacobi tick, another slave's Error is reported even when a slave before it in
/// the file asked to terminate with a Discard. (Under Gauss-Seidel these two are in different
/// stages: b is never stepped after a's Discard.)
#[test]
fn a_discard_never_hides_another_slaves_error() {
    let text = scenario(
        "stop_time = 5.0\nstep = 1.0\nalgorithm = \"jacobi\"\nthreads = 2",
        "parameters = { fail_at = 2.0 }",
    )
    .replace(
        "parameters = { k = 1.0 }",
        "parameters = { k = 1.0, discard_at = 2.0 }",
    );
    let o = simulate(&text);
    let e = o.result.expect_err("the Error is reported").to_string();
    assert!(e.contains("mock failure at t = 2"), "{e}");
}

/// An event for a decimated instance between its macro steps would act only at its next step:
/// refused with the line and the time it would act, or applied with a warning under
/// `run.round_events`.
#[test]
fn an_event_between_the_macro_steps_of_a_decimated_instance_is_refused() {
    let text = |round: &str, time: f64| {
        scenario(
            &format!("stop_time = 10.0\nstep = 1.0{round}"),
            &format!(
                "decimation = 3\n\n[[event]]\ntime = {time:?}\nset = {{ \"b.offset\" = 2.0 }}"
            ),
        )
    };
    let e = simulate_with(&text("", 4.0), MOCK_XML)
        .err()
        .unwrap()
        .to_string();
    assert!(
        e.contains("mock.toml:")
            && e.contains("steps every 3 communication steps")
            && e.contains("next step at 6 s"),
        "{e}"
    );
    assert!(simulate_with(&text("", 3.0), MOCK_XML).is_ok());
    let o = simulate_with(&text("\nround_events = true", 4.0), MOCK_XML).unwrap();
    assert!(
        o.plan
            .warnings
            .iter()
            .any(|w| w.contains("next step at 6 s")),
        "{:?}",
        o.plan.warnings
    );
}
