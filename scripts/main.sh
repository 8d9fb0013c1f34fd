#!/usr/bin/env bash
# The main job: build and package the FMUs; run the plant FMU alone through fmpy (an outside FMI
# importer) for one hour of the paper's 1x3 farm; then co-simulate the plant with one MPC
# controller FMU per turbine through the Rust orchestrator, without repositioning and with the
# paper's scenario-1 targets (72, -89, 70) m, and plot both runs.
set -euo pipefail
source "$(dirname "$0")/env.sh"
cd "$ROOT"
OUT="${1:-out}"
mkdir -p "$OUT/plant-hour"
cargo xtask package all
cargo build --release --quiet -p orchestrator
ensure_venv
echo "== plant FMU alone under fmpy (axial-induction mode, Von Karman wind, 1 h)"
"$VENV/bin/fmpy" simulate target/fmu/plant.fmu --output-file "$OUT/plant-hour/plant_hour.csv"
"$VENV/bin/python" scripts/plant_summary.py "$OUT/plant-hour/plant_hour.csv" | tee "$OUT/plant-hour/summary.txt"
for s in paper_1x3_static paper_1x3_fixed_targets; do
    echo "== orchestrator: scenarios/$s.toml"
    target/release/orchestrator run "scenarios/$s.toml" --out "$OUT/$s" --quiet
    target/release/orchestrator plot "$OUT/$s" > /dev/null
    "$VENV/bin/python" - "$OUT/$s/summary.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
print(f"farm: mean power {d['farm_mean_power_MW']:.3f} MW, energy {d['farm_energy_MWh']:.3f} MWh")
for t in d["turbines"]:
    ttt = t["time_to_target_s"]
    rmse = t["rmse_after_arrival_m"]
    print(f"turbine {t['turbine']}: mean {t['mean_power_MW']:.3f} MW, final y {t['final_y_m']:7.2f} m (target {t['target_y_m']}), "
          f"time to target {ttt if ttt is not None else '-'} s, RMSE {rmse if rmse is None else round(rmse, 3)} m, fallbacks {t['fallbacks']}")
PY
done
echo "figures: $OUT/*/*.png"
