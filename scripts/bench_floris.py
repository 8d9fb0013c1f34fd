"""FLORIS's Serial-Refine yaw optimisation of the paper's 1x3 row (7 D = 882 m, NREL 5-MW, 270 deg),
timed on this machine: the baseline of the wind farm controller's steady method
(orchestrator/benches/wind_farm_controller.rs calls this script and reports both in one run).

Usage: python scripts/bench_floris.py WIND_SPEED REPEATS
Prints one line: `floris_sr_seconds <median> yaw_deg <y1,y2,y3> power_gain_pct <g>`.
"""

import statistics
import sys
import time

from floris import FlorisModel
from floris.optimization.yaw_optimization.yaw_optimizer_sr import YawOptimizationSR


def main() -> None:
    wind = float(sys.argv[1]) if len(sys.argv) > 1 else 14.0
    repeats = int(sys.argv[2]) if len(sys.argv) > 2 else 5
    fmodel = FlorisModel("defaults")
    fmodel.set(
        layout_x=[0.0, 882.0, 1764.0],
        layout_y=[0.0, 0.0, 0.0],
        wind_directions=[270.0],
        wind_speeds=[wind],
        turbulence_intensities=[0.06],
    )
    fmodel.run()
    base = fmodel.get_farm_power().sum()
    times = []
    result = None
    for _ in range(repeats):
        opt = YawOptimizationSR(fmodel, minimum_yaw_angle=-30.0, maximum_yaw_angle=30.0)
        t0 = time.perf_counter()
        result = opt.optimize(print_progress=False)
        times.append(time.perf_counter() - t0)
    yaw = list(result["yaw_angles_opt"].iloc[0])
    fmodel.set(yaw_angles=[yaw])
    fmodel.run()
    gain = 100.0 * (fmodel.get_farm_power().sum() / base - 1.0)
    print(
        f"floris_sr_seconds {statistics.median(times):.6f} yaw_deg "
        + ",".join(f"{y:.2f}" for y in yaw)
        + f" power_gain_pct {gain:.3f}"
    )


if __name__ == "__main__":
    main()
