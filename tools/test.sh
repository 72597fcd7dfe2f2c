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

# The FMUs, the master cosim and every test target and example in one cargo invocation
# (one feature resolution: nothing is compiled twice), then the tests on that release build,
# the one the FMUs ship with (the stiff tests run optimized).
cargo xtask fmus --tests
cargo test --release --workspace --quiet
wait "$pip"
.venv/bin/python -m pytest tests/python -q
