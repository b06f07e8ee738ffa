#!/usr/bin/env bash
# The project's documentation as HTML, in target/docs: the Rust crates' API (rustdoc, with
# the model's equations in each function's doc) and pyquadleg's Python API (pdoc, from the
# installed package's docstrings and the compiled module's). docs/model.md is the model in
# prose; the notebook examples/notebooks/tour.ipynb is the library in use.
#
#   scripts/docs.sh            then open target/docs/index.html
set -euo pipefail
cd "$(dirname "$0")/.."

out=target/docs
rm -rf "$out" && mkdir -p "$out"
RUSTDOCFLAGS="-D warnings" cargo doc --quiet --no-deps -p leg-dynamics -p leg-sim
cp -r target/doc "$out/rust"

if [ ! -x .venv/bin/python ]; then
    python3 -m venv .venv
fi
.venv/bin/python -m pip install --quiet --disable-pip-version-check ./crates/pyquadleg pdoc
.venv/bin/python -m pdoc pyquadleg --docformat markdown -o "$out/python"

cat > "$out/index.html" <<'HTML'
<!doctype html>
<meta charset="utf-8">
<title>quadleg documentation</title>
<h1>quadleg</h1>
<ul>
  <li><a href="rust/leg_dynamics/index.html">leg-dynamics</a>: the leg model and its controllers (Rust, no_std)</li>
  <li><a href="rust/leg_sim/index.html">leg-sim</a>: simulation, studies, workspaces, foot forces (Rust)</li>
  <li><a href="python/pyquadleg.html">pyquadleg</a>: the Python API</li>
</ul>
HTML
echo "documentation in $out/index.html"
