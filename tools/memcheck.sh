#!/usr/bin/env bash
# valgrind memcheck of one lifecycle (with misuse) of every built FMU, through the shared
# libraries `cargo xtask fmus` built and packaged: fails on any memory error or definite leak.
# Needs: valgrind; the FMUs built (`cargo xtask fmus`).
set -euo pipefail
cd "$(dirname "$0")/.."
target="${CARGO_TARGET_DIR:-target}"
cargo build --release --quiet --example fmi2_memcheck
valgrind --quiet --error-exitcode=1 --leak-check=full --show-leak-kinds=definite \
  --errors-for-leak-kinds=definite "$target/release/examples/fmi2_memcheck" "$target/release"
