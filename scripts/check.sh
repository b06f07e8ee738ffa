#!/usr/bin/env bash
# Every check of the project, in the order a failure is cheapest to find. CI runs this.
# Needs only the Rust toolchain (rustup), python3 and pip; installs the rest:
# rustfmt, clippy, the thumbv7em-none-eabihf target, qemu-system-arm (apt-get, if missing),
# a nightly toolchain and cargo-fuzz (for scripts/fuzz.sh), and
# in .venv Pinocchio, MuJoCo, pycapacity, maturin (through pip's build of pyquadleg), pytest and mypy.
set -euo pipefail
cd "$(dirname "$0")/.."

step() { printf '\n==> %s\n' "$*"; }

step "toolchain components and the Cortex-M4F target"
rustup component add rustfmt clippy llvm-tools >/dev/null
rustup target add thumbv7em-none-eabihf >/dev/null

step "cargo fmt --check"
cargo fmt --all -- --check

step "cargo clippy -D warnings"
cargo clippy --workspace --all-targets -- -D warnings

step "leg-dynamics for thumbv7em-none-eabihf (no_std, libm)"
cargo build -p leg-dynamics --no-default-features --features libm --target thumbv7em-none-eabihf
cargo build -p leg-dynamics --no-default-features --features libm --target thumbv7em-none-eabihf --release

step "cargo test"
# leg-dynamics on its own with every feature: alone its default features leave out serde and
# with it the serde tests. Its tests run there only, once; the workspace build beside it
# still compiles it with the features the other crates ask for.
cargo test -p leg-dynamics --all-features
cargo test --workspace --exclude leg-dynamics

step "mutation testing of what the last commit changed (at most 40 mutants in leg-dynamics, 20 in leg-sim)"
# A mutant takes about 8 s in leg-dynamics and 30-60 s in leg-sim (every test binary of
# leg-sim relinks), two at a time; a larger change is left to a run by hand
# (scripts/mutants.sh --crate leg-sim).
if git rev-parse -q --verify HEAD~1 >/dev/null; then
    MUTANTS_JOBS=2 scripts/mutants.sh --in-diff HEAD~1 --max 40 --crate leg-dynamics
    MUTANTS_JOBS=2 scripts/mutants.sh --in-diff HEAD~1 --max 20 --crate leg-sim
fi

step "examples: a firmware-style control loop, a custom leg from a scenario file"
cargo run --quiet -p leg-dynamics --example control_loop
cargo run --quiet -p leg-sim --example custom_leg

step "firmware: the controllers in f32 on an emulated Cortex-M4F (QEMU): loop, faults, counts, sizes"
command -v qemu-system-arm >/dev/null || (apt-get update -qq && apt-get install -y -qq qemu-system-arm >/dev/null)
rustup target add thumbv7em-none-eabihf >/dev/null
# The f64 reference runs use the leg-sim CLI that `cargo test` has just built (dev profile:
# the same bits as a release build, Rust neither fuses nor reorders float operations).
target_dir="$(cargo metadata --format-version 1 --no-deps | python3 -c 'import json, sys; print(json.load(sys.stdin)["target_directory"])')"
LEG_SIM="$target_dir/debug/leg-sim" examples/firmware/run.sh

step "fuzzing: a short run of every cargo-fuzz target (nightly; scripts/fuzz.sh)"
scripts/fuzz.sh 20

step "docs with warnings denied"
RUSTDOCFLAGS="-D warnings" cargo doc --workspace --no-deps

step "Pinocchio reference data is what Pinocchio computes now"
if [ ! -x .venv/bin/python ]; then
    python3 -m venv .venv
fi
.venv/bin/python -m pip install --quiet --disable-pip-version-check -r tests/pinocchio/requirements.txt
fresh="$(mktemp -d)/pinocchio_reference.json"
.venv/bin/python tests/pinocchio/generate_reference.py --out "$fresh"
.venv/bin/python tests/pinocchio/compare_reference.py tests/data/pinocchio_reference.json "$fresh"

step "pyquadleg: build with maturin, stubtest, pytest against Pinocchio and MuJoCo"
.venv/bin/python -m pip install --quiet --disable-pip-version-check "./crates/pyquadleg[test]" mypy
.venv/bin/python -m mypy.stubtest pyquadleg
(cd crates/pyquadleg && ../../.venv/bin/python -m pytest -q tests)

step "all checks passed"
