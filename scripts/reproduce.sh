#!/usr/bin/env bash
# The paper's study end to end: builds and installs pyquadleg (with matplotlib) into .venv,
# runs the study and writes Figs. 5-10, the difference plot, summary.json and summary.md.
# Usage: scripts/reproduce.sh [OUT_DIR]   (default: out/study)
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-out/study}"
if [ ! -x .venv/bin/python ]; then
    python3 -m venv .venv
fi
.venv/bin/python -m pip install --quiet --disable-pip-version-check "./crates/pyquadleg[plot]"
.venv/bin/python -m pyquadleg reproduce --out "$out"
echo "figures and summaries are in $out"
