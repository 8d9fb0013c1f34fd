#!/usr/bin/env python3
"""fmpy-based checks of this project's FMUs, as an outside importer sees them.

Usage:  python scripts/check_fmu.py FMU [--profile generic|plant|controller|farm_controller] [--stop T]

Generic checks (any FMI 2.0 CS FMU):
  * `fmpy validate` reports no problem;
  * `fmpy simulate FMU --output-file ...` (the real command line, no other argument) runs the
    DefaultExperiment to its stop time with finite outputs;
  * two instances from one loaded library agree step by step, and fmi2Reset + a re-run
    reproduces the first run;
  * an illegal call sequence (fmi2DoStep before initialisation) and a NaN input are refused with
    fmi2Error and a log message naming the problem, and the instance keeps working afterwards.
Plant profile (the FOWFSim-Dyn farm, paper 1x3 layout):
  * W6: aligned steady inflows 14.000 / 11.329 / 10.548 m/s (axial-induction mode, constant
    14 m/s, platforms fixed) within 0.05 m/s, through `fmpy simulate --start-values`;
  * V7: free-floating turbine 1 settles at a surge offset of 90.92 m (thrust 1.2574 MN) within 0.1 m;
  * a parameter out of range (negative mooring line length) fails at exitInitializationMode with a
    message naming the parameter and its limit.

Farm controller profile (the wind farm controller in the loop, paper 1x3 layout), through
`fmpy.simulate_fmu` with an input signal for the turbines' measurements:
  * noise of +-1.5 deg and +-0.6 m/s below the trigger makes no re-optimisation;
  * a direction step of 8 deg re-optimises within 5 min and moves the row's targets toward +y.

Prints one line per check and a final 'N passed, M failed' line; exits non-zero on any failure.
"""
import argparse
import csv
import math
import os
import shutil
import subprocess
import sys
import tempfile

import fmpy
from fmpy import read_model_description, extract
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave

RESULTS = []


def check(name, ok, detail=""):
    RESULTS.append(ok)
    print(("PASS " if ok else "FAIL ") + name + (": " + detail if detail else ""), flush=True)
    return ok


def fmpy_cli():
    exe = shutil.which("fmpy", path=os.path.dirname(sys.executable)) or shutil.which("fmpy")
    return [exe] if exe else [sys.executable, "-m", "fmpy.command_line"]


def read_result(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header = [h.strip().strip('"') for h in rows[0]]
    data = [[float(x) for x in r] for r in rows[1:] if r]
    return header, data


def run_cli(fmu, extra, out):
    cmd = fmpy_cli() + ["simulate", fmu, "--output-file", out] + extra
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=900)
    return p


def generic_checks(fmu, md, stop):
    from fmpy.validation import validate_fmu
    problems = validate_fmu(fmu)
    check("fmpy validate", len(problems) == 0, "; ".join(problems[:5]))

    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "out.csv")
        p = run_cli(fmu, [], out)
        ok = p.returncode == 0 and os.path.exists(out)
        detail = p.stderr.strip().splitlines()[-1] if p.stderr.strip() else ""
        if ok:
            header, data = read_result(out)
            t_end = data[-1][0]
            finite = all(math.isfinite(v) for row in data for v in row)
            de = md.defaultExperiment
            ok = finite and abs(t_end - float(de.stopTime)) < 1e-6 * max(1.0, float(de.stopTime))
            detail = f"{len(data)} rows to t = {t_end}, {len(header) - 1} columns, finite = {finite}"
        check("fmpy simulate (CLI, DefaultExperiment)", ok, detail)

    unzipdir = extract(fmu)
    try:
        two_instances_and_reset(md, unzipdir, stop)
        illegal_calls(md, unzipdir)
    finally:
        shutil.rmtree(unzipdir, ignore_errors=True)


def make_slave(md, unzipdir, name, log):
    def logger(env, instance, status, category, message):
        log.append((status, category.decode() if category else "", message.decode(errors="replace")))
    from fmpy.fmi2 import fmi2CallbackLoggerTYPE, fmi2CallbackFunctions, fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE, fmi2StepFinishedTYPE
    from fmpy import calloc, free
    s = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir, modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
    cb = fmi2CallbackFunctions()
    cb.logger = fmi2CallbackLoggerTYPE(lambda env, inst, status, cat, msg: logger(env, inst, status, cat, msg))
    cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
    cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
    cb.stepFinished = fmi2StepFinishedTYPE()
    cb.componentEnvironment = None
    s._keep_callbacks = cb
    s.instantiate(callbacks=cb)
    return s


def outputs(md):
    return [v for v in md.modelVariables if v.causality == "output" and v.type == "Real"]


def run_steps(s, vrs, n, h):
    rows = []
    for k in range(n):
        s.doStep(currentCommunicationPoint=k * h, communicationStepSize=h)
        rows.append(s.getReal(vrs))
    return rows


def two_instances_and_reset(md, unzipdir, stop):
    vrs = [v.valueReference for v in outputs(md)]
    h = float(md.defaultExperiment.stepSize) if md.defaultExperiment and md.defaultExperiment.stepSize else 1.0
    n = max(1, int(round(stop / h)))
    logs = ([], [])
    a = make_slave(md, unzipdir, "a", logs[0])
    b = make_slave(md, unzipdir, "b", logs[1])
    for s in (a, b):
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
        s.exitInitializationMode()
    ra, rb = [], []
    for k in range(n):
        a.doStep(k * h, h)
        b.doStep(k * h, h)
        ra.append(a.getReal(vrs))
        rb.append(b.getReal(vrs))
    same = ra == rb
    check("two instances from one library agree", same, f"{n} steps of {h} s, {len(vrs)} outputs")
    a.reset()
    a.setupExperiment(startTime=0.0)
    a.enterInitializationMode()
    a.exitInitializationMode()
    rr = run_steps(a, vrs, n, h)
    check("fmi2Reset then re-run reproduces the run", rr == ra)
    for s in (a, b):
        s.terminate()
        s.freeInstance()


def illegal_calls(md, unzipdir):
    log = []
    s = make_slave(md, unzipdir, "illegal", log)
    try:
        s.doStep(0.0, 1.0)
        ok = False
    except FMICallException:
        ok = any("illegal call" in m or "state" in m for _, _, m in log)
    check("fmi2DoStep before initialisation is refused with a message", ok, (log[-1][2] if log else "no log"))
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    inputs = [v for v in md.modelVariables if v.causality == "input" and v.type == "Real"]
    if inputs:
        # The last input: for the controller the first ones are measurements, which accept NaN
        # by design (dropout handling, checked by the controller profile).
        v = inputs[-1]
        log.clear()
        try:
            s.setReal([v.valueReference], [float("nan")])
            ok = False
        except FMICallException:
            ok = any(v.name in m and "NaN" in m for _, _, m in log)
        check("a NaN input is refused naming the variable", ok, (log[-1][2] if log else "no log"))
        try:
            s.doStep(0.0, 1.0)
            ok = True
        except FMICallException:
            ok = False
        check("the instance keeps working after a refused input", ok)
    s.terminate()
    s.freeInstance()


def plant_checks(fmu, md):
    names = [v.name for v in md.modelVariables]
    n = sum(1 for x in names if x.endswith(".axial_induction"))
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "w6.csv")
        p = run_cli(fmu, ["--stop-time", "1800", "--start-values", "wind.source", "0", "platform.fixed", "true"], out)
        if check("fmpy simulate --start-values (constant wind, fixed platforms)", p.returncode == 0, p.stderr.strip()[-300:]):
            header, data = read_result(out)
            if n == 3:
                v = [data[-1][header.index(f"turbine[{i}].wind_speed")] for i in (1, 2, 3)]
                ref = (14.000, 11.329, 10.548)
                ok = all(abs(a - b) <= 0.05 for a, b in zip(v, ref))
                check("W6 aligned steady inflows", ok, "got " + ", ".join(f"{x:.3f}" for x in v) + " m/s; reference 14.000, 11.329, 10.548 +- 0.05")
        out = os.path.join(tmp, "v7.csv")
        p = run_cli(fmu, ["--start-values", "wind.source", "0"], out)
        if check("fmpy simulate --start-values (constant wind, floating)", p.returncode == 0, p.stderr.strip()[-300:]):
            header, data = read_result(out)
            x1 = data[-1][header.index("turbine[1].x")]
            # Turbine 1's neutral position is x = 0.
            check("V7 surge equilibrium of turbine 1", abs(x1 - 90.92) <= 0.1, f"x1 = {x1:.3f} m; reference 90.92 +- 0.1")
    logs = []
    try:
        fmpy.simulate_fmu(fmu, stop_time=10.0, start_values={"mooring.line_length": -5.0},
                          logger=lambda *a: logs.append(a[-1].decode(errors="replace") if isinstance(a[-1], bytes) else str(a[-1])))
        ok = False
        detail = "accepted"
    except Exception as e:  # FMICallException or the min/max validation of fmpy
        text = " ".join(logs) + " " + str(e)
        ok = "mooring.line_length" in text and "-5" in text
        detail = text.strip()[-200:]
    check("negative mooring line length is refused naming the parameter", ok, detail)


def controller_checks(fmu, md, unzipdir):
    log = []
    s = make_slave(md, unzipdir, "nan", log)
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    vr = {v.name: v.valueReference for v in md.modelVariables}
    s.doStep(0.0, 1.0)
    s.setReal([vr["x"]], [float("nan")])
    failed_at = None
    states = []
    for k in range(1, 30):
        if k == 20:
            s.setReal([vr["x"]], [84.0])
        try:
            s.doStep(float(k), 1.0)
        except FMICallException:
            failed_at = k
            break
        states.append(s.getInteger([vr["operating_state"]])[0])
    warned = sum("unusable" in m for _, _, m in log)
    check("a NaN measurement follows the plan, then parks (said once each)", warned == 2 and 4 in states,
          f"{warned} warnings, states {states}")
    check("a dead sensor is no error, and the turbine recovers when it returns",
          failed_at is None and states[-1] in (0, 5) and s.getInteger([vr["invalid_samples"]])[0] == 19,
          f"error at sample {failed_at}, states {states}")
    s.freeInstance()
    # No wind is an error: calm and below cut-in park the turbine, a storm cuts it out.
    for wind, state in ((0.0, 2), (3.0, 2), (30.0, 3)):
        log = []
        s = make_slave(md, unzipdir, f"wind{wind:g}", log)
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
        s.setReal([vr["wind_speed"]], [wind])
        s.exitInitializationMode()
        try:
            for k in range(700):
                s.doStep(float(k), 1.0)
            got = s.getInteger([vr["operating_state"]])[0]
            check(f"wind_speed {wind:g} m/s for 700 s runs (operating_state {state})", got == state, f"state {got}")
        except FMICallException as e:
            check(f"wind_speed {wind:g} m/s for 700 s runs", False, str(e) + " " + (log[-1][2] if log else ""))
        s.freeInstance()
    log = []
    s = make_slave(md, unzipdir, "bad", log)
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.setInteger([vr["control_horizon"]], [500])
    try:
        s.exitInitializationMode()
        ok = False
    except FMICallException:
        ok = any("control_horizon = 500" in m for _, _, m in log)
    check("an inconsistent horizon fails at exitInitializationMode naming the parameter", ok, (log[-1][2] if log else "no log"))
    s.freeInstance()
    # Several instances from one library, one per turbine, with different targets.
    slaves = []
    for i, y in enumerate((30.0, -30.0, 0.0)):
        sl = make_slave(md, unzipdir, f"t{i}", [])
        sl.setupExperiment(startTime=0.0)
        sl.enterInitializationMode()
        sl.exitInitializationMode()
        sl.setReal([vr["target_y"]], [y])
        slaves.append(sl)
    yaws = []
    for k in range(30):
        for sl in slaves:
            sl.doStep(float(k), 1.0)
    yaws = [sl.getReal([vr["yaw"]])[0] for sl in slaves]
    check("three instances with different targets yaw apart", yaws[0] > 0.01 and yaws[1] < -0.01 and abs(yaws[2]) < 1e-3,
          "yaw = " + ", ".join(f"{math.degrees(y):.2f} deg" for y in yaws))
    for sl in slaves:
        sl.freeInstance()


def farm_controller_checks(fmu, md):
    import numpy as np
    names = {v.name for v in md.modelVariables}
    n = sum(1 for x in names if x.endswith(".wind_direction"))
    fields = [("time", np.float64)]
    for i in range(1, n + 1):
        fields += [(f"turbine[{i}].{q}", np.float64) for q in ("x", "y", "wind_speed", "wind_direction")]
    start = {v.name: float(v.start) for v in md.modelVariables if v.start is not None and v.type == "Real"}
    def signal(stop, wind):
        rows = []
        for k in range(int(stop) + 1):
            speed, direction = wind(float(k))
            row = [float(k)]
            for i in range(1, n + 1):
                # The platforms stand at their neutral positions; turbine 1 is the unwaked one.
                row += [start[f"turbine[{i}].neutral_x"], start[f"turbine[{i}].neutral_y"],
                        speed * (1.0 if i == 1 else 0.85), direction]
            rows.append(tuple(row))
        return np.array(rows, dtype=fields)
    out = ["reoptimisations", "last_optimisation_time", "estimate.direction", "layout_choice"] + [f"turbine[{i}].target_y" for i in range(1, n + 1)]
    # Below rated (10 m/s), where moving out of the wakes pays.
    def noise(t):
        x = (int(t) * 7919 % 200) / 100.0 - 1.0
        return 10.0 + 0.6 * x, math.radians(1.5 * x)
    r = fmpy.simulate_fmu(fmu, stop_time=1200.0, step_size=4.0, input=signal(1200, noise), output=out)
    count = int(r["reoptimisations"][-1])
    check("noise below the trigger: no re-optimisation", count == 1, f"{count} optimisation(s) in 1200 s")
    step = lambda t: (10.0, 0.0) if t < 600.0 else (10.0, math.radians(8.0))
    r = fmpy.simulate_fmu(fmu, stop_time=1200.0, step_size=4.0, input=signal(1200, step), output=out)
    count = int(r["reoptimisations"][-1])
    t_last = float(r["last_optimisation_time"][-1])
    k = max(j for j, t in enumerate(r["time"]) if t < 600.0)
    before = [float(r[f"turbine[{i}].target_y"][k]) for i in range(1, n + 1)]
    after = [float(r[f"turbine[{i}].target_y"][-1]) for i in range(1, n + 1)]
    check("a direction step of 8 deg re-optimises within 5 min", count >= 2 and 600.0 < t_last <= 900.0,
          f"{count} optimisations, the last at {t_last:.0f} s")
    check("the targets move toward +y with the turn", sum(after) > sum(before),
          "target_y " + ", ".join(f"{a:.1f}" for a in before) + " -> " + ", ".join(f"{a:.1f}" for a in after) + " m")
    # At 14 m/s the turned wakes mostly miss the rotors, all at rated: back to the unyawed layout.
    step = lambda t: (14.0, 0.0) if t < 600.0 else (14.0, math.radians(8.0))
    r = fmpy.simulate_fmu(fmu, stop_time=1200.0, step_size=4.0, input=signal(1200, step), output=out)
    after = [float(r[f"turbine[{i}].target_y"][-1]) for i in range(1, n + 1)]
    choice = int(r["layout_choice"][-1])
    check("at rated wind after the turn the targets return to the unyawed layout",
          choice == 2 and all(abs(a) < 1.0 for a in after),
          f"layout_choice {choice}, target_y " + ", ".join(f"{a:.1f}" for a in after) + " m")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("fmu")
    ap.add_argument("--profile", default="generic", choices=["generic", "plant", "controller", "farm_controller"])
    ap.add_argument("--stop", type=float, default=200.0, help="duration of the two-instance run [s]")
    args = ap.parse_args()
    fmu = os.path.abspath(args.fmu)
    if not os.path.exists(fmu):
        print(f"FAIL {fmu}: no such file")
        print("0 passed, 1 failed")
        return 1
    md = read_model_description(fmu)
    print(f"checking {fmu}: {md.modelName}, fmpy {fmpy.__version__}")
    generic_checks(fmu, md, args.stop)
    if args.profile == "plant":
        plant_checks(fmu, md)
    if args.profile == "farm_controller":
        farm_controller_checks(fmu, md)
    if args.profile == "controller":
        unzipdir = extract(fmu)
        try:
            controller_checks(fmu, md, unzipdir)
        finally:
            shutil.rmtree(unzipdir, ignore_errors=True)
    passed = sum(RESULTS)
    failed = len(RESULTS) - passed
    print(f"fmpy: {passed} passed, {failed} failed")
    return 0 if failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
