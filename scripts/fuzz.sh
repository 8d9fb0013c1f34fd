#!/usr/bin/env bash
# Fuzzing of everything that reads untrusted input, with libFuzzer (cargo-fuzz, nightly
# toolchain): the modelDescription parser, the FMU archive reader, the scenario and farm-file
# parsers, the SSP reader, and FMI 2.0 call sequences with arbitrary arguments on the three FMUs'
# exported C functions. The targets are in fuzz/fuzz_targets/, their bodies in
# crates/fuzz-targets and crates/fmi2-sequence.
#
# Usage: bash scripts/fuzz.sh [--smoke | RUNS] [TARGET...]
#   RUNS     executions per target (default 1000000); the count each target ran is printed.
#   --smoke  a short run of every target (the test command's: 2000 executions each, one build
#            without AddressSanitizer).
# Corpora grow in fuzz/corpus/<target>/ (not committed), seeded from fuzz/seeds/<target>/ and
# fuzz/regressions/<target>/. A crash, hang (20 s), leak or out-of-memory (2 GiB) stops with the
# input in fuzz/artifacts/<target>/ and a non-zero exit: minimise it, fix the code, and add the
# input to fuzz/regressions/<target>/, which the stable test suite replays
# (crates/fuzz-targets/tests/replay.rs).
#
# The parsers run under AddressSanitizer. The FMI sequences run without it (-s none): a plant
# or controller step costs 5-20x more under ASan, and their code has no `unsafe` beyond the
# FMI boundary of crates/fmi2-export, which the parsers' ASan runs do not cover but the
# sequences' 1e6 runs exercise without it; `FUZZ_FMI_SANITIZER=address` turns it on.
set -euo pipefail
source "$(dirname "$0")/env.sh"
cd "$ROOT"

RUNS=1000000
SMOKE=0
if [ "${1:-}" = "--smoke" ]; then SMOKE=1; RUNS=2000; shift; fi
if [[ "${1:-}" =~ ^[0-9]+$ ]]; then RUNS="$1"; shift; fi
TARGETS=("$@")
if [ ${#TARGETS[@]} -eq 0 ]; then
    TARGETS=(model_description archive scenario farm_file ssp fmi_plant fmi_controller fmi_farm_controller)
fi

if ! rustup toolchain list | grep -q '^nightly'; then
    echo "fuzz.sh: the nightly toolchain is missing (rustup toolchain install nightly); libFuzzer needs it" >&2
    exit 1
fi
export PATH="$VENV/cargo/bin:$PATH"
if ! command -v cargo-fuzz > /dev/null; then
    echo "== installing cargo-fuzz 0.13.2 into $VENV/cargo"
    cargo install cargo-fuzz --version 0.13.2 --locked --quiet --root "$VENV/cargo"
fi

cd fuzz
for t in "${TARGETS[@]}"; do
    if [ "$SMOKE" = 1 ]; then
        san=none
    elif [[ "$t" == fmi_* ]]; then
        san="${FUZZ_FMI_SANITIZER:-none}"
    else
        san=address
    fi
    cargo +nightly fuzz build -O -s "$san" "$t" 2>&1 | grep -v '^\s*\(Compiling\|Finished\)' || true
    bin="target/x86_64-unknown-linux-gnu/release/$t"
    [ -x "$bin" ] || { echo "fuzz.sh: $t did not build" >&2; exit 1; }
    mkdir -p "corpus/$t" "artifacts/$t"
    dirs=("corpus/$t" "seeds/$t")
    [ -d "regressions/$t" ] && dirs+=("regressions/$t")
    log="artifacts/$t/last-run.log"
    start=$(date +%s)
    if ! "$bin" -runs="$RUNS" -timeout=20 -rss_limit_mb=2048 -max_len=65536 \
        -print_final_stats=1 -artifact_prefix="artifacts/$t/" "${dirs[@]}" > "$log" 2>&1; then
        tail -40 "$log" >&2
        echo "fuzz.sh: $t FAILED; the input is in fuzz/artifacts/$t/ (log: fuzz/$log)" >&2
        exit 1
    fi
    runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
    cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 || true)
    echo "fuzz $t (sanitizer $san): $runs executions in $(( $(date +%s) - start )) s, no crash, hang or leak ($cov)"
done
