#!/usr/bin/env bash
# The main job: build and package the FMUs, check the plant FMU loads and runs in an outside
# importer (fmpy), then reproduce the paper's 1x3 case study through the Rust orchestrator:
# `orchestrator reproduce` runs the wind farm controller and both scenarios with and without
# repositioning for the `fowfsim` and `paper` presets, and writes the runs, the figures,
# paper_comparison.csv and REPORT.md into OUT/reproduce. Then `orchestrator study --realtime`
# puts the wind farm controller in the loop as the wind turns and slows (54 two-hour runs:
# static, one-shot and re-optimising farm), into OUT/realtime.
set -euo pipefail
source "$(dirname "$0")/env.sh"
cd "$ROOT"
OUT="${1:-out}"
mkdir -p "$OUT/plant-hour"
# The venv first: it holds fmpy, and zig with cargo-zigbuild that build the FMU binaries for
# glibc 2.17.
ensure_venv
cargo xtask package all
cargo build --release --quiet -p orchestrator
echo "== plant FMU alone under fmpy (axial-induction mode, Von Karman wind, 1 h)"
"$VENV/bin/fmpy" simulate target/fmu/plant.fmu --output-file "$OUT/plant-hour/plant_hour.csv"
"$VENV/bin/python" scripts/plant_summary.py "$OUT/plant-hour/plant_hour.csv" | tee "$OUT/plant-hour/summary.txt"
echo "== orchestrator reproduce: the paper's case study (both presets)"
target/release/orchestrator reproduce --out "$OUT/reproduce" --quiet
"$VENV/bin/python" - "$OUT/reproduce/paper_comparison.csv" <<'PY'
import csv, sys
for r in csv.reader(open(sys.argv[1])):
    print(f"{r[0]:<22} {r[1]:>4} {r[2]:>9} {r[3]:>9} {r[4]:>13}")
PY
echo "report: $OUT/reproduce/REPORT.md; figures: $OUT/reproduce/{fowfsim,paper}/fig*.png"
echo "== orchestrator study --realtime: the farm controller in the loop on a turning and a slowing wind"
target/release/orchestrator study --realtime --out "$OUT/realtime" --quiet
echo "report: $OUT/realtime/REALTIME.md; figures: $OUT/realtime/*.png"
