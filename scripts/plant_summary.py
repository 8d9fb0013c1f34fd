#!/usr/bin/env python3
"""Summarise a plant FMU result CSV: per-turbine mean power, mean and final position, mean inflow."""
import csv
import sys


def main(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header = [h.strip().strip('"') for h in rows[0]]
    data = [[float(x) for x in r] for r in rows[1:] if r]
    col = {h: i for i, h in enumerate(header)}
    n = sum(1 for h in header if h.endswith(".x") and h.startswith("turbine["))
    t = [r[0] for r in data]
    duration = t[-1] - t[0]

    def mean(name):
        c = col[name]
        # Trapezoidal time average (the output interval may not be uniform).
        s = sum(0.5 * (data[k][c] + data[k + 1][c]) * (t[k + 1] - t[k]) for k in range(len(data) - 1))
        return s / duration

    print(f"{path}: {n} turbines, t = {t[0]:.0f} .. {t[-1]:.0f} s")
    print(f"{'turbine':>7} {'mean P [MW]':>12} {'mean x [m]':>11} {'mean y [m]':>11} {'final x [m]':>12} {'final y [m]':>12} {'mean |V_i| [m/s]':>17} {'mean V_perp [m/s]':>18}")
    for i in range(1, n + 1):
        p = f"turbine[{i}]"
        print(f"{i:>7} {mean(p + '.power') / 1e6:>12.3f} {mean(p + '.x'):>11.2f} {mean(p + '.y'):>11.2f} "
              f"{data[-1][col[p + '.x']]:>12.2f} {data[-1][col[p + '.y']]:>12.2f} {mean(p + '.wind_speed'):>17.3f} {mean(p + '.wind_normal'):>18.3f}")
    print(f"farm: mean power {mean('farm.power') / 1e6:.3f} MW, energy {mean('farm.power') * duration / 3.6e9:.3f} MWh; "
          f"mean free stream {mean('wind.u'):.3f} m/s")
    print("(axial-induction mode, a = 0.3: the power is FOWFSim-Dyn's aerodynamic power, not capped at rated)")


if __name__ == "__main__":
    main(sys.argv[1])
