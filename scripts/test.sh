#!/usr/bin/env bash
# The whole test suite: formatting, lints, unit/property/golden/integration tests, the committed
# modelDescription files, packaging, and fmpy checks of every FMU. Exits non-zero on any failure.
set -euo pipefail
source "$(dirname "$0")/env.sh"
cd "$ROOT"
# Property tests explore a fixed, recorded sequence of cases (no flaky CI); change the seed to
# explore new ones locally.
export PROPTEST_RNG_SEED="${PROPTEST_RNG_SEED:-20261213}"

echo "== cargo fmt --check"
cargo fmt --all --check
echo "== cargo clippy (all targets, -D warnings)"
cargo clippy --workspace --all-targets --quiet -- -D warnings
echo "== package FMUs (the importer and end-to-end tests load them)"
cargo xtask package all
ensure_venv
echo "== build a third-party FMU with pythonfmu (importer test of another exporter)"
"$VENV/bin/pythonfmu" build -f scripts/thirdparty/Gain.py -d target/fmu > /dev/null
echo "== modelDescription drift"
cargo xtask md --check
echo "== cargo test (release)"
cargo test --workspace --release
echo "== fmpy checks"
"$VENV/bin/python" scripts/check_fmu.py target/fmu/plant.fmu --profile plant
"$VENV/bin/python" scripts/check_fmu.py target/fmu/controller.fmu --profile controller
echo "== all tests passed"
