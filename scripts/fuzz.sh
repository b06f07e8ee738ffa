#!/usr/bin/env bash
# Fuzzes the project's inputs with cargo fuzz (libFuzzer, nightly, address sanitizer): scenario
# files, leg parameters with their dynamics, the controllers. Each target runs for SECONDS
# (default 20: the short run of scripts/check.sh; RELIABILITY.md's long run used 1800) and
# the executions of each are printed. A crash fails the script and leaves its input under
# fuzz/artifacts/TARGET/.
#   scripts/fuzz.sh [SECONDS] [TARGET...]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-20}"
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(scenario leg_params controllers)

rustup toolchain list | grep -q '^nightly' || rustup toolchain install nightly --profile minimal
command -v cargo-fuzz >/dev/null || cargo install --locked cargo-fuzz

total=0
for target in "${targets[@]}"; do
    corpus="fuzz/corpus/$target"
    mkdir -p "$corpus"
    seeds=()
    [ "$target" = scenario ] && seeds=(scenarios)
    log="$(mktemp)"
    # -rss_limit_mb: a run that reserves what the library's bounds should refuse fails.
    # -seed: the same inputs in the same order on every machine (FUZZ_SEED=0 for a random
    # one), so that a short run is repeatable up to its time limit.
    if ! cargo +nightly fuzz run --release "$target" "$corpus" "${seeds[@]}" -- \
        -max_total_time="$seconds" -rss_limit_mb=2048 -print_final_stats=1 \
        -seed="${FUZZ_SEED:-1}" >"$log" 2>&1; then
        # The panic's message first: the input's Debug print that follows can be long.
        grep -A3 -m1 "panicked at" "$log" || true
        tail -40 "$log"
        echo "fuzz.sh: $target failed; its input is under fuzz/artifacts/$target/" >&2
        exit 1
    fi
    runs="$(grep -o 'Done [0-9]* runs' "$log" | grep -o '[0-9]*' | tail -1)"
    echo "fuzz.sh: $target: ${runs:-0} executions in ${seconds} s, no crash"
    total=$((total + ${runs:-0}))
    rm -f "$log"
done
echo "fuzz.sh: ${total} executions in all"
