#!/usr/bin/env bash
# valgrind memcheck of one lifecycle (with misuse) of every built FMU, through the shared
# libraries `cargo xtask fmus` built and packaged: fails on any memory error or definite leak.
# Needs: valgrind; the FMUs built (`cargo xtask fmus`).
set -euo pipefail
cd "$(dirname "$0")/.."
target="${CARGO_TARGET_DIR:-target}"
# The workspace's feature resolution with dev-dependencies, as `cargo xtask fmus --tests`
# (tools/test.sh) builds it: after it, nothing is compiled again.
cargo build --release --quiet --workspace --exclude xtask --example fmi2_memcheck
valgrind --quiet --error-exitcode=1 --leak-check=full --show-leak-kinds=definite \
  --errors-for-leak-kinds=definite "$target/release/examples/fmi2_memcheck" "$target/release"
