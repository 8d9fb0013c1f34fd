#!/usr/bin/env bash
# Benchmarks (numbers, not pass/fail): plant hour (1x3, 10x10) and MPC step time with the OSQP
# baseline. OSQP's C build needs cmake, which the project venv provides (pip package cmake).
set -euo pipefail
source "$(dirname "$0")/env.sh"
cd "$ROOT"
ensure_venv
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
