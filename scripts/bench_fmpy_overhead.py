#!/usr/bin/env python3
"""fmpy side of the master-overhead benchmark: the same two cross-connected controller instances,
the same set/step/get calls per step as orchestrator/benches/overhead.rs, in a Python loop with
fmpy's FMU2Slave. Prints the time per instance step and, given the floor and master times of the
Rust bench (target/bench/overhead.json), the ratio of the overheads."""
import json
import os
import sys
import time

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
fmu = os.path.join(root, "target", "fmu", "controller.fmu")
bench = json.load(open(os.path.join(root, "target", "bench", "overhead.json")))
steps, h = bench["steps"], bench["h"]
md = read_model_description(fmu)
vr = {v.name: v.valueReference for v in md.modelVariables}
unzip = extract(fmu)
slaves = []
for name in ("a", "b"):
    s = FMU2Slave(guid=md.guid, unzipDirectory=unzip, modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
    s.instantiate()
    s.setupExperiment(startTime=0.0, stopTime=steps * h)
    s.setReal([vr["sample_time"]], [10.0])
    s.enterInitializationMode()
    s.exitInitializationMode()
    slaves.append(s)
a, b = slaves
ins = [vr["x"], vr["y"], vr["vx"]]
outs = [vr["pitch"], vr["yaw"], vr["generator_torque"]]
ya, yb = [0.0] * 3, [0.0] * 3
t0 = time.perf_counter()
for k in range(steps):
    t = k * h
    ua, ub = yb, ya
    a.setReal(ins, [84.0 + ua[0], ua[1], ua[2] * 1e-9])
    b.setReal(ins, [84.0 + ub[0], ub[1], ub[2] * 1e-9])
    a.doStep(t, h)
    b.doStep(t, h)
    ya = a.getReal(outs)
    yb = b.getReal(outs)
per = (time.perf_counter() - t0) / (2 * steps)
floor, master = bench["floor_s"], bench["master_s"]
print(f"fmpy FMU2Slave loop: {per * 1e6:.3f} us per instance step; overhead over the floor {(per - floor) * 1e6:.3f} us")
ours = master - floor
RESOLUTION = 0.1e-6  # run-to-run spread of the floor loop on this VM is about this large
if ours < RESOLUTION:
    print(f"master overhead {ours * 1e6:.3f} us is below the {RESOLUTION * 1e6:.1f} us resolution: "
          f"ratio fmpy / orchestrator >= {(per - floor) / RESOLUTION:.0f}x (bar: >= 20x)")
else:
    print(f"master overhead ratio fmpy / orchestrator: {(per - floor) / ours:.1f}x (bar: >= 20x)")
