#!/usr/bin/env python3
"""Run a system file in OSP libcosim (libcosimpy) and write every output of every slave.

    python scripts/libcosim_run.py SYSTEM STOP_TIME OUT.csv [--step S]

SYSTEM is an SSP archive or .ssd (read by libcosim's SSP loader) or an OspSystemStructure.xml
(its OSP loader), for example written by `orchestrator export`. The CSV has a `time` column and
one column per output, named `instance.variable` like the orchestrator's timeseries.csv: Real,
Integer and Boolean outputs (Booleans as 0/1), one row per communication step after the
first, each value written with repr() so it reads back to the same double. libcosim's fixed-step
algorithm is Jacobi-type: every slave sees the outputs of the previous communication point.
"""

import argparse
import csv
import sys

from libcosimpy.CosimEnums import CosimVariableCausality, CosimVariableType
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimObserver import CosimObserver


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("system")
    ap.add_argument("stop_time", type=float)
    ap.add_argument("out")
    ap.add_argument("--step", type=float, help="base step [s] (SSP only; default: the file's)")
    args = ap.parse_args()
    log_output_level(CosimLogLevel.WARNING)

    if args.system.endswith(".xml"):
        execution = CosimExecution.from_osp_config_file(osp_path=args.system)
    elif args.step is not None:
        execution = CosimExecution.from_ssp_file(
            ssp_path=args.system, step_size=round(args.step * 1e9)
        )
    else:
        execution = CosimExecution.from_ssp_file(ssp_path=args.system)

    observer = CosimObserver.create_last_value()
    execution.add_observer(observer=observer)

    getters = {
        CosimVariableType.REAL.value: observer.last_real_values,
        CosimVariableType.INTEGER.value: observer.last_integer_values,
        CosimVariableType.BOOLEAN.value: observer.last_boolean_values,
    }
    columns = []  # (header, slave index, getter, value reference)
    infos = sorted(execution.slave_infos(), key=lambda s: s.index)
    for info in infos:
        name = info.name.decode()
        for v in execution.slave_variables(info.index):
            if v.causality != CosimVariableCausality.OUTPUT.value or v.type not in getters:
                continue
            columns.append((f"{name}.{v.name.decode()}", info.index, getters[v.type], v.reference))

    status = execution.status()
    t0 = status.current_time / 1e9
    step = args.step
    rows = []
    while True:
        if not execution.step():
            print(f"libcosim: step failed at t = {t0} s", file=sys.stderr)
            return 1
        t = execution.status().current_time / 1e9
        rows.append(
            [repr(t)]
            + [repr(float(getter(index, [vr])[0])) for (_, index, getter, vr) in columns]
        )
        if t >= args.stop_time - 1e-9:
            break
        if step is None:
            step = t - t0
    with open(args.out, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["time"] + [c[0] for c in columns])
        w.writerows(rows)
    print(f"libcosim: {len(infos)} slaves, {len(columns)} outputs, {len(rows)} rows -> {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
