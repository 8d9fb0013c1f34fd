//! The master against FMUs of another exporter: `tests/shapes/shapes.c`, a hand-written C FMU
//! with Real, Integer, Boolean, String and Enumeration variables, a declared-type unit, and a
//! slave that ends the run with fmi2Discard and fmi2Terminated; and `sink`, the same binary
//! described with no outputs. The test compiles it with the system C compiler (`cc`, or `$CC`)
//! and packages both FMUs in a temporary folder.

mod common;

use common::{orchestrator, root};
use std::io::Write;
use std::path::{Path, PathBuf};

/// Compiles `shapes.c` and writes `shapes.fmu` and `sink.fmu` into `dir`.
fn build_fmus(dir: &Path) -> (PathBuf, PathBuf) {
    let so = dir.join("shapes.so");
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".to_string());
    let out = std::process::Command::new(&cc)
        .args([
            "-std=c99", "-Wall", "-Wextra", "-Werror", "-O2", "-shared", "-fPIC",
        ])
        .arg("-fvisibility=hidden")
        .arg("-o")
        .arg(&so)
        .arg(root().join("tests/shapes/shapes.c"))
        .output()
        .unwrap_or_else(|e| panic!("{cc} (the C compiler, or set CC): {e}"));
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let binary = std::fs::read(&so).unwrap();
    let package = |name: &str| {
        let xml = std::fs::read(root().join(format!("tests/shapes/{name}.xml"))).unwrap();
        let path = dir.join(format!("{name}.fmu"));
        let mut zip = zip::ZipWriter::new(std::fs::File::create(&path).unwrap());
        let options = zip::write::SimpleFileOptions::default();
        zip.start_file("modelDescription.xml", options).unwrap();
        zip.write_all(&xml).unwrap();
        zip.start_file(
            "binaries/linux64/shapes.so",
            options.unix_permissions(0o755),
        )
        .unwrap();
        zip.write_all(&binary).unwrap();
        zip.finish().unwrap();
        path
    };
    (package("shapes"), package("sink"))
}

/// A scenario of two `shapes` instances (`a` feeds `b`: Integer, Boolean and Real connections)
/// and a `sink` fed through `convert = "to_real"`; `a_params` and `b_params` are TOML inline
/// table bodies.
fn scenario(dir: &Path, a_params: &str, b_params: &str, extra: &str) -> PathBuf {
    let text = format!(
        r#"[run]
stop_time = 5.0
step = 1.0
algorithm = "gauss_seidel"

[[fmu]]
name = "shapes"
path = "{dir}/shapes.fmu"

[[fmu]]
name = "sink"
path = "{dir}/sink.fmu"

[[instance]]
name = "a"
fmu = "shapes"
parameters = {{ {a_params} }}

[[instance]]
name = "b"
fmu = "shapes"
parameters = {{ {b_params} }}

[[instance]]
name = "c"
fmu = "sink"

[[connection]]
from = "a.count"
to = "b.n"

[[connection]]
from = "a.odd"
to = "b.enable"

[[connection]]
from = "a.y"
to = "b.u"

[[connection]]
from = "a.count"
to = "c.u"
convert = "to_real"

[record]
variables = ["a.y", "a.count", "a.odd", "a.mode_out", "b.y", "b.count", "a.label"]
{extra}"#,
        dir = dir.display()
    );
    let path = dir.join("s.toml");
    std::fs::write(&path, text).unwrap();
    path
}

fn run(scenario: &Path, out: &Path) -> std::process::Output {
    orchestrator()
        .args(["run", "--quiet", "--out"])
        .arg(out)
        .arg(scenario)
        .output()
        .unwrap()
}

fn rows(out: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let mut r = csv::Reader::from_path(out.join("timeseries.csv")).unwrap();
    let header = r.headers().unwrap().iter().map(str::to_string).collect();
    let rows = r
        .records()
        .map(|x| x.unwrap().iter().map(str::to_string).collect())
        .collect();
    (header, rows)
}

#[test]
fn every_type_moves_through_its_own_functions() {
    let tmp = tempfile::tempdir().unwrap();
    build_fmus(tmp.path());
    let s = scenario(
        tmp.path(),
        r#"mode = "fast", tag = "x", gain = 2.0, u = 1.5"#,
        "",
        "",
    );
    let out = tmp.path().join("out");
    let o = run(&s, &out);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (header, rows) = rows(&out);
    // The unit of a.y comes from its declared type; a.odd is read with fmi2GetBoolean (the C
    // FMU's fmi2GetInteger refuses it), a.mode_out shows the enumeration set by name.
    assert_eq!(
        header,
        [
            "time [s]",
            "a.y [m/s]",
            "a.count",
            "a.odd",
            "a.mode_out",
            "b.y [m/s]",
            "b.count",
            "a.label"
        ]
    );
    let col = |k: usize| rows.iter().map(|r| r[k].clone()).collect::<Vec<_>>();
    assert_eq!(col(1), ["3", "3", "3", "3", "3", "3"]);
    assert_eq!(col(2), ["0", "1", "2", "3", "4", "5"]);
    assert_eq!(col(3), ["0", "1", "0", "1", "0", "1"]);
    assert_eq!(col(4), ["2", "2", "2", "2", "2", "2"]);
    // Gauss-Seidel: b sees a's outputs of the same tick, b.y = u + 100 n + 1000 enable.
    assert_eq!(col(5)[1..], ["1103", "203", "1303", "403", "1503"]);
    // The String output through fmi2GetString, always quoted in the file.
    assert_eq!(col(7), ["x:0", "x:1", "x:2", "x:3", "x:4", "x:5"]);
    let raw = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    assert!(raw.lines().nth(2).unwrap().ends_with(",\"x:1\""), "{raw}");
}

#[test]
fn a_slave_that_asks_to_terminate_ends_the_run_cleanly() {
    let tmp = tempfile::tempdir().unwrap();
    build_fmus(tmp.path());
    let s = scenario(tmp.path(), "", "stop_at = 2.5", "");
    let out = tmp.path().join("out");
    let o = orchestrator()
        .args(["run", "--out"])
        .arg(&out)
        .arg(&s)
        .output()
        .unwrap();
    let said = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(
        said.contains("ended at t = 2.5 s by instance 'b'") && said.contains("stop_at = 2.5"),
        "{said}"
    );
    let (_, rows) = rows(&out);
    let times: Vec<&str> = rows.iter().map(|r| r[0].as_str()).collect();
    assert_eq!(times, ["0", "1", "2", "2.5"]);
}

#[test]
fn values_are_checked_against_the_foreign_fmus_description() {
    let tmp = tempfile::tempdir().unwrap();
    build_fmus(tmp.path());
    for (a, extra, expected) in [
        (
            r#"mode = "medium""#,
            "",
            "not an item of its enumeration (slow = 1, fast = 2)",
        ),
        ("mode = 3", "", "not an item"),
        ("count = 1", "", "only inputs and variables with initial"),
        ("gain = 20.0", "", "above its max 10"),
        ("u = 200.0", "", "above its max 100"),
        ("tag = 5", "", "is a String"),
        ("n = 1.5", "", "give a whole number"),
        (
            "",
            "\n[[event]]\ntime = 1.0\nset = { \"a.stop_at\" = 3.0 }\n",
            "an event can set only inputs and tunable parameters",
        ),
    ] {
        let s = scenario(tmp.path(), a, "", extra);
        let o = run(&s, &tmp.path().join("bad"));
        let e = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{a}: {e}");
        assert!(e.contains(expected) && e.contains("s.toml:"), "{a}: {e}");
    }
    // An event may set a tunable parameter of the foreign FMU.
    let s = scenario(
        tmp.path(),
        "",
        "",
        "\n[[event]]\ntime = 2.0\nset = { \"a.gain\" = 3.0, \"a.u\" = 1.0 }\n",
    );
    let out = tmp.path().join("ok");
    let o = run(&s, &out);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (_, rows) = rows(&out);
    assert_eq!(rows[3][1], "3", "a.y = gain u after the event at 2 s");
}

#[test]
fn inspect_shows_every_attribute_of_a_foreign_fmu() {
    let tmp = tempfile::tempdir().unwrap();
    let (shapes, sink) = build_fmus(tmp.path());
    let o = orchestrator().arg("inspect").arg(&shapes).output().unwrap();
    let t = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for want in [
        "Real (Speed)",
        "m/s",
        "Enumeration (Mode)",
        "slow=1 fast=2",
        "default experiment: start 0 s, stop 5 s, step 1 s",
        "generated by hand-written C",
    ] {
        assert!(t.contains(want), "{want}: {t}");
    }
    let o = orchestrator()
        .args(["inspect", "--json"])
        .arg(&sink)
        .output()
        .unwrap();
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(j["variables"].as_array().unwrap().len(), 2);
    assert!(
        j["variables"]
            .as_array()
            .unwrap()
            .iter()
            .all(|v| v["causality"] != "output"),
        "the sink has no outputs"
    );
}

/// An fmi2Error mid-run stops the run with exit code 3, naming the instance, the function and
/// the FMU's message, and leaves a CSV of complete rows.
#[test]
fn an_fmu_error_mid_run_leaves_a_complete_csv() {
    let tmp = tempfile::tempdir().unwrap();
    build_fmus(tmp.path());
    let s = scenario(tmp.path(), "", "fail_at = 3.0", "");
    let out = tmp.path().join("out");
    let o = run(&s, &out);
    let e = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(3), "{e}");
    assert!(
        e.contains("at t = 3 s")
            && e.contains("fmi2DoStep")
            && e.contains("'b'")
            && e.contains("failing as asked"),
        "{e}"
    );
    let text = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    assert!(text.ends_with('\n'));
    let (header, rows) = rows(&out);
    assert!(rows.iter().all(|r| r.len() == header.len()));
    let times: Vec<&str> = rows.iter().map(|r| r[0].as_str()).collect();
    assert_eq!(times, ["0", "1", "2", "3"]);
}

/// `[[input]]` files drive inputs of any type: continuous Reals interpolated, the rest held;
/// set at the start time before initialisation ends, then before every step.
#[test]
fn inputs_come_from_csv_files() {
    let tmp = tempfile::tempdir().unwrap();
    build_fmus(tmp.path());
    std::fs::write(
        tmp.path().join("in.csv"),
        "time [s],a.u [m/s],a.n,a.enable\n0,0,0,false\n2.5,2.5,2,false\n3,3,2,true\n5,5,2,true\n",
    )
    .unwrap();
    let s = scenario(tmp.path(), "", "", "\n[[input]]\nfile = \"in.csv\"\n");
    let out = tmp.path().join("out");
    let o = run(&s, &out);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (_, rows) = rows(&out);
    // a.y = u + 100 n + 1000 enable with the inputs set at the start of the step that ends at
    // the row's time (the start time's inputs at t = 0).
    let y: Vec<&str> = rows.iter().map(|r| r[1].as_str()).collect();
    assert_eq!(y, ["0", "0", "1", "2", "1203", "1204"]);

    for (csv, expected) in [
        ("time,b.n\n0,1\n", "the input is connected (from 'a.count')"),
        (
            "time,a.u [km/h]\n0,1\n",
            "unit [km/h], but 'a.u' is in [m/s]",
        ),
        ("time,a.gain\n0,1\n", "not an input"),
        ("time,a.u\n0,1\n1,x\n", "in.csv:3: column 'a.u'"),
    ] {
        std::fs::write(tmp.path().join("in.csv"), csv).unwrap();
        let o = run(&s, &tmp.path().join("bad"));
        let e = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{csv}: {e}");
        assert!(e.contains(expected), "{csv}: {e}");
    }
    std::fs::remove_file(tmp.path().join("in.csv")).unwrap();
    let o = run(&s, &tmp.path().join("bad"));
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(
        e.contains("input file") && e.contains("in.csv") && e.contains("s.toml:"),
        "{e}"
    );
}

/// String outputs connect to String inputs (fmi2GetString, then fmi2SetString before the step),
/// under both algorithms: Gauss-Seidel hands `b` the label `a` wrote in the same tick, Jacobi
/// the one of the previous communication point; the initial value reaches `b` before the first
/// step.
#[test]
fn strings_connect_to_strings_under_both_algorithms() {
    let tmp = tempfile::tempdir().unwrap();
    build_fmus(tmp.path());
    for (algorithm, expected) in [
        ("gauss_seidel", ["", "x:1@0", "x:2@1", "x:3@2"]),
        ("jacobi", ["", "x:0@0", "x:1@1", "x:2@2"]),
    ] {
        let text = format!(
            "[run]\nstop_time = 3.0\nstep = 1.0\nalgorithm = \"{algorithm}\"\n\n[[fmu]]\nname = \"shapes\"\npath = \"{dir}/shapes.fmu\"\n\n[[instance]]\nname = \"a\"\nfmu = \"shapes\"\nparameters = {{ tag = \"x\" }}\n\n[[instance]]\nname = \"b\"\nfmu = \"shapes\"\n\n[[connection]]\nfrom = \"a.label\"\nto = \"b.note\"\n\n[record]\nvariables = [\"a.label\", \"b.echo\"]\n",
            dir = tmp.path().display()
        );
        let s = tmp.path().join(format!("{algorithm}.toml"));
        std::fs::write(&s, text).unwrap();
        let out = tmp.path().join(algorithm);
        let o = run(&s, &out);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let (header, rows) = rows(&out);
        assert_eq!(header, ["time [s]", "a.label", "b.echo"]);
        let echo: Vec<&str> = rows.iter().map(|r| r[2].as_str()).collect();
        assert_eq!(echo, expected, "{algorithm}");
    }
}

/// An SSP written by another tool (its own namespace prefixes, an unpacked folder, parameters
/// inline and from an .ssv with a prefix-free binding, a step-size hint, no step annotation)
/// runs with `--step`, exactly as the equivalent scenario.
#[test]
fn a_system_file_of_another_tool_runs_like_its_scenario() {
    let tmp = tempfile::tempdir().unwrap();
    build_fmus(tmp.path());
    let sys = tmp.path().join("system");
    std::fs::create_dir_all(sys.join("resources")).unwrap();
    std::fs::copy(
        tmp.path().join("shapes.fmu"),
        sys.join("resources/shapes.fmu"),
    )
    .unwrap();
    std::fs::write(
        sys.join("b.ssv"),
        r#"<?xml version="1.0"?>
<p:ParameterSet xmlns:p="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" name="b">
  <p:Parameters>
    <p:Parameter name="gain"><p:Real value="0.5"/></p:Parameter>
    <p:Parameter name="mode"><p:Enumeration value="fast"/></p:Parameter>
  </p:Parameters>
</p:ParameterSet>
"#,
    )
    .unwrap();
    std::fs::write(
        sys.join("SystemStructure.ssd"),
        r#"<?xml version="1.0" encoding="UTF-8"?>
<s:SystemStructureDescription xmlns:s="http://ssp-standard.org/SSP1/SystemStructureDescription" xmlns:c="http://ssp-standard.org/SSP1/SystemStructureCommon" xmlns:v="http://ssp-standard.org/SSP1/SystemStructureParameterValues" xmlns:o="http://opensimulationplatform.com/SSP/OSPAnnotations" version="1.0" name="pair" generationTool="hand">
  <s:System name="pair">
    <s:Elements>
      <s:Component name="a" source="resources/shapes.fmu" implementation="CoSimulation">
        <s:Connectors>
          <s:Connector name="count" kind="output"><c:Integer/></s:Connector>
          <s:Connector name="y" kind="output"><c:Real/></s:Connector>
          <s:Connector name="label" kind="output"><c:String/></s:Connector>
        </s:Connectors>
        <s:ParameterBindings>
          <s:ParameterBinding>
            <s:ParameterValues>
              <v:ParameterSet version="1.0" name="a"><v:Parameters>
                <v:Parameter name="u"><v:Real value="1.5"/></v:Parameter>
                <v:Parameter name="tag"><v:String value="a&amp;b"/></v:Parameter>
                <v:Parameter name="enable"><v:Boolean value="true"/></v:Parameter>
              </v:Parameters></v:ParameterSet>
            </s:ParameterValues>
          </s:ParameterBinding>
        </s:ParameterBindings>
      </s:Component>
      <s:Component name="b" source="resources/shapes.fmu">
        <s:Connectors>
          <s:Connector name="n" kind="input"><c:Integer/></s:Connector>
          <s:Connector name="u" kind="input"><c:Real/></s:Connector>
          <s:Connector name="note" kind="input"><c:String/></s:Connector>
        </s:Connectors>
        <s:ParameterBindings><s:ParameterBinding source="b.ssv"/></s:ParameterBindings>
        <s:Annotations><c:Annotation type="com.opensimulationplatform"><o:StepSizeHint value="2.0"/></c:Annotation></s:Annotations>
      </s:Component>
    </s:Elements>
    <s:Connections>
      <s:Connection startElement="a" startConnector="count" endElement="b" endConnector="n"/>
      <s:Connection startElement="a" startConnector="y" endElement="b" endConnector="u"/>
      <s:Connection startElement="a" startConnector="label" endElement="b" endConnector="note"/>
    </s:Connections>
  </s:System>
  <s:DefaultExperiment startTime="0" stopTime="6"/>
</s:SystemStructureDescription>
"#,
    )
    .unwrap();
    let from_ssp = tmp.path().join("from_ssp");
    // Without a step the run is refused, naming the option.
    let o = orchestrator()
        .args(["run", "--quiet", "--out"])
        .arg(&from_ssp)
        .arg(&sys)
        .output()
        .unwrap();
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && e.contains("--step"), "{e}");
    let o = orchestrator()
        .args(["run", "--quiet", "--step", "1.0", "--out"])
        .arg(&from_ssp)
        .arg(&sys)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let translated = std::fs::read_to_string(from_ssp.join("scenario.toml")).unwrap();
    assert!(translated.contains("decimation = 2"), "{translated}");
    // The same system as a scenario.
    let text = format!(
        "[run]\nstop_time = 6.0\nstep = 1.0\n\n[[fmu]]\nname = \"shapes\"\npath = \"{dir}/system/resources/shapes.fmu\"\n\n[[instance]]\nname = \"a\"\nfmu = \"shapes\"\nparameters = {{ u = 1.5, tag = \"a&b\", enable = true }}\n\n[[instance]]\nname = \"b\"\nfmu = \"shapes\"\ndecimation = 2\nparameters = {{ gain = 0.5, mode = \"fast\" }}\n\n[[connection]]\nfrom = \"a.count\"\nto = \"b.n\"\n\n[[connection]]\nfrom = \"a.y\"\nto = \"b.u\"\n\n[[connection]]\nfrom = \"a.label\"\nto = \"b.note\"\n",
        dir = tmp.path().display()
    );
    let s = tmp.path().join("pair.toml");
    std::fs::write(&s, text).unwrap();
    let from_toml = tmp.path().join("from_toml");
    let o = run(&s, &from_toml);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (h1, r1) = rows(&from_ssp);
    let (h2, r2) = rows(&from_toml);
    assert_eq!(h1, h2);
    assert_eq!(r1, r2);
    let k = h1.iter().position(|h| h == "b.mode_out").unwrap();
    assert!(r1.iter().all(|r| r[k] == "2"), "mode = fast from the .ssv");
    // Exported back to SSP and run again: the same rows.
    let ssp = tmp.path().join("pair.ssp");
    let o = orchestrator()
        .args(["export", "--format", "ssp", "--out"])
        .arg(&ssp)
        .arg(&s)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let again = tmp.path().join("again");
    let o = orchestrator()
        .args(["run", "--quiet", "--out"])
        .arg(&again)
        .arg(&ssp)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(rows(&again), (h1, r1));
}
