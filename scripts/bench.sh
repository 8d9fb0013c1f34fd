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
