#!/usr/bin/env bash
# The firmware check: builds the Cortex-M4F images, runs them under QEMU and checks what they
# print (check.py). Needs qemu-system-arm, the thumbv7em-none-eabihf target and python3.
# LEG_SIM=path/to/leg-sim uses that build of the CLI for the f64 reference runs; without it
# check.py builds one with `cargo build --release -p leg-sim`.
set -euo pipefail
cd "$(dirname "$0")"
if ! command -v qemu-system-arm >/dev/null; then
    echo "run.sh: qemu-system-arm is missing (Debian: apt-get install qemu-system-arm)" >&2
    exit 1
fi
if ! rustup target list --installed | grep -qx thumbv7em-none-eabihf; then
    echo "run.sh: the target is missing (rustup target add thumbv7em-none-eabihf)" >&2
    exit 1
fi
exec python3 check.py "$@"
