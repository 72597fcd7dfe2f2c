#!/usr/bin/env bash
# The whole test suite: builds every FMU, runs the Rust tests of every crate, then the
# cross-tool checks in Python (FMPy, libcosim, fmutool) against the built .fmu files.
# Needs: a Rust toolchain, libclang (for the fmi crate's bindgen), python3 with venv; for the
# FMUs' Windows, Linux aarch64 and macOS libraries and their checks, what tools/cross-setup.sh
# installs (without it those platforms are left out, and the summary says which and why).
set -euo pipefail
cd "$(dirname "$0")/.."

# The Python packages install while cargo compiles (pip is network and one core).
if [ ! -x .venv/bin/python ]; then
  python3 -m venv .venv
fi
.venv/bin/python -m pip install --quiet --disable-pip-version-check -r tests/python/requirements.txt &
pip=$!

# The FMUs in release mode (what is shipped and what FMPy, libcosim and fmutool check); the
# master cosim is the dev-profile one the Rust tests build, which the Python tests run too
# (COSIM): compiling it optimized as well would double its dependencies' build for tests
# that do not need its speed. `cargo xtask demo` builds the optimized master.
cargo xtask fmus
# cargo-nextest, where installed, runs the tests of all binaries side by side (cargo test runs
# one binary after another, leaving a core idle behind each long test); doctests it does not
# run, so they run after it. Without nextest, cargo test runs everything. The order of the slow
# tests is in .config/nextest.toml.
if cargo nextest --version >/dev/null 2>&1; then
  cargo nextest run --workspace --cargo-quiet --no-fail-fast --status-level fail --final-status-level slow
  cargo test --workspace --doc --quiet
else
  cargo test --workspace --quiet
fi
wait "$pip"
COSIM="${CARGO_TARGET_DIR:-target}/debug/cosim" .venv/bin/python -m pytest tests/python -q -rs
