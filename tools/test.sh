#!/usr/bin/env bash
# The whole test suite: builds every FMU, runs the Rust tests of every crate, then the
# cross-tool checks in Python (FMPy, libcosim, fmutool) against the built .fmu files.
# Needs: a Rust toolchain, libclang (for the fmi crate's bindgen), python3 with venv.
set -euo pipefail
cd "$(dirname "$0")/.."

# The Python packages install while cargo compiles (pip is network and one core).
if [ ! -x .venv/bin/python ]; then
  python3 -m venv .venv
fi
.venv/bin/python -m pip install --quiet --disable-pip-version-check -r tests/python/requirements.txt &
pip=$!

# Builds the master cosim too (with the FMUs, one feature resolution: a separate
# `cargo build -p cosim` would compile cosim a second time).
cargo xtask fmus
cargo test --workspace --quiet
wait "$pip"
.venv/bin/python -m pytest tests/python -q
