#!/usr/bin/env bash
# Benchmarks (numbers, not pass/fail): plant hour (1x3, 10x10) and MPC step time with the OSQP
# baseline. OSQP's C build needs cmake, which the project venv provides (pip package cmake).
set -euo pipefail
source "$(dirname "$0")/env.sh"
cd "$ROOT"
ensure_venv
# FLORIS, the baseline of the wind farm controller's steady method (bench only: not in the test venv).
"$VENV/bin/pip" install --quiet --disable-pip-version-check -r scripts/requirements-bench.txt
cargo bench -p orchestrator --bench wind_farm_controller
cargo bench -p plant-model --bench plant_hour
PATH="$VENV/bin:$PATH" CMAKE_POLICY_VERSION_MINIMUM=3.5 cargo bench -p turbine-control --features osqp-baseline --bench mpc_step
cargo xtask package all
cargo bench -p orchestrator --bench overhead
"$VENV/bin/python" scripts/bench_fmpy_overhead.py
# Sweep throughput: wall time per case-hour of the 1x3 closed loop (plant + 3 MPC controllers)
# on 2 jobs, against the same cases on 1 job in the same command.
cargo build --release --quiet -p orchestrator
SWEEP_OUT="$(mktemp -d)"
for jobs in 1 2; do
    start=$(date +%s.%N)
    target/release/orchestrator sweep --base scenarios/paper_1x3_fixed_targets.toml \
        --wind 12,14 --algorithm gauss_seidel,jacobi --jobs "$jobs" --out "$SWEEP_OUT/j$jobs" --quiet > /dev/null
    end=$(date +%s.%N)
    awk -v a="$start" -v b="$end" -v j="$jobs" 'BEGIN { printf "sweep, 4 case-hours on %d job(s): %.2f s wall per case-hour\n", j, (b - a) / 4 }'
done
rm -rf "$SWEEP_OUT"
# The 10x10 closed-loop hour: the plant FMU of a 10x10 grid (made from the packaged one) with 100
# controller FMUs, Gauss-Seidel, on 1 and 2 threads (the same bytes).
FARM_DIR="$(mktemp -d)"
printf '[grid]\nrows = 10\ncolumns = 10\nspacing_x = 882.0\nspacing_y = 882.0\ninitial_offset_x = 84.0\n' > "$FARM_DIR/farm.toml"
target/release/orchestrator scenario new --farm "$FARM_DIR/farm.toml" --out "$FARM_DIR/s.toml" --fmu-dir target/fmu > /dev/null
for threads in 1 2; do
    start=$(date +%s.%N)
    target/release/orchestrator run "$FARM_DIR/s.toml" --out "$FARM_DIR/t$threads" --threads "$threads" --quiet > /dev/null
    end=$(date +%s.%N)
    awk -v a="$start" -v b="$end" -v t="$threads" 'BEGIN { printf "10x10 closed-loop hour (100 controller FMUs), %d thread(s): %.1f s wall\n", t, b - a }'
done
cmp "$FARM_DIR/t1/timeseries.csv" "$FARM_DIR/t2/timeseries.csv" && echo "  1 and 2 threads: identical time series"
rm -rf "$FARM_DIR"
