#!/usr/bin/env bash
# The main job: build and package the plant FMU, then run it (through fmpy, an outside FMI
# importer) over the paper's 1x3 floating farm for one hour of Von Karman wind (14 m/s, TI 0.036,
# L = 170 m, seed 1) and print per-turbine mean power, positions and inflow.
set -euo pipefail
source "$(dirname "$0")/env.sh"
cd "$ROOT"
OUT="${1:-out/plant-hour}"
mkdir -p "$OUT"
cargo xtask package plant
ensure_venv
"$VENV/bin/fmpy" simulate target/fmu/plant.fmu --output-file "$OUT/plant_hour.csv"
"$VENV/bin/python" scripts/plant_summary.py "$OUT/plant_hour.csv" | tee "$OUT/summary.txt"
