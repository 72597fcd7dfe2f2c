#!/usr/bin/env bash
# valgrind memcheck of one lifecycle (with misuse) of every built FMU, through the shared
# libraries `cargo xtask fmus` built and packaged: fails on any memory error or definite leak.
# Needs: valgrind; the FMUs built (`cargo xtask fmus`).
set -euo pipefail
cd "$(dirname "$0")/.."
target="${CARGO_TARGET_DIR:-target}"
# The driver is the dev-profile build that `cargo test` already made (examples are built with
# the tests): the release one would compile every dev-dependency a second time, optimized
# (150 s on the CI machine), for a driver whose own code valgrind does not need fast. The
# libraries under test are the release ones that are packaged.
cargo build --quiet --example fmi2_memcheck
valgrind --quiet --error-exitcode=1 --leak-check=full --show-leak-kinds=definite \
  --errors-for-leak-kinds=definite "$target/debug/examples/fmi2_memcheck" "$target/release"
