#!/usr/bin/env bash
# The whole test suite: formatting, lints, rustdoc, unit/property/golden/integration tests, the
# committed modelDescription files, packaging, the examples, a short run of every fuzz target;
# the end-to-end tests in tests/ include the fmpy checks of both FMUs and the libcosim runs of
# the exported system files. Exits non-zero on any failure.
#
# Usage: bash scripts/test.sh [--fast]
#   --fast (or FAST=1): skip the slow tier, the tests marked #[ignore = "slow tier: ..."] (the
#   full-hour studies). The README's test command and CI run everything.
set -euo pipefail
source "$(dirname "$0")/env.sh"
cd "$ROOT"
FAST="${FAST:-0}"
if [ "${1:-}" = "--fast" ]; then FAST=1; fi
# Property tests explore a fixed, recorded sequence of cases (no flaky CI); change the seed to
# explore new ones locally.
export PROPTEST_RNG_SEED="${PROPTEST_RNG_SEED:-20261213}"

echo "== cargo fmt --check"
cargo fmt --all --check
echo "== cargo clippy (all targets, -D warnings)"
cargo clippy --workspace --all-targets --quiet -- -D warnings
echo "== cargo doc (-D warnings)"
RUSTDOCFLAGS="-D warnings" cargo doc --workspace --no-deps --quiet
ensure_venv
echo "== package FMUs for glibc 2.17 (the importer and end-to-end tests load them)"
cargo xtask package all
echo "== build a third-party FMU with pythonfmu (importer test of another exporter)"
"$VENV/bin/pythonfmu" build -f scripts/thirdparty/Gain.py -d target/fmu > /dev/null
echo "== modelDescription drift"
cargo xtask md --check
if [ "$FAST" = 1 ]; then
    echo "== cargo test (release; --fast: the slow tier is skipped)"
    cargo test --workspace --release --lib --bins --tests --examples
else
    echo "== cargo test (release, slow tier included)"
    cargo test --workspace --release --lib --bins --tests --examples -- --include-ignored
fi
echo "== fuzz smoke (libFuzzer on the nightly toolchain: 2000 executions of each target)"
bash scripts/fuzz.sh --smoke
echo "== doc tests"
cargo test --workspace --release --doc
echo "== examples"
cargo run --release --quiet -p plant-model --example plant_row
cargo run --release --quiet -p turbine-control --example move_platform
cargo run --release --quiet -p layout-control --example optimize_row
cargo run --release --quiet -p fmi2-host --example step_fmu -- target/fmu/plant.fmu > /dev/null
cargo run --release --quiet -p cosim --example two_fmus > /dev/null
echo "== all tests passed"
