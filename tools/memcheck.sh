#!/usr/bin/env bash
# valgrind memcheck of one lifecycle (with misuse) of every built FMU, through the shared
# libraries `cargo xtask fmus` built and packaged: fails on any memory error or definite leak.
# Needs: valgrind; the FMUs built (`cargo xtask fmus`).
set -euo pipefail
cd "$(dirname "$0")/.."
target="${CARGO_TARGET_DIR:-target}"
# The driver is the one `cargo test --workspace` builds (examples are built with the tests;
# this asks cargo for its path, which builds nothing after tools/test.sh). The release build
# would compile every dev-dependency a second time, optimized (150 s on the CI machine), and a
# plain `cargo build --example` a third time (another profile and feature set), for a driver
# whose own speed valgrind does not need. The libraries under test are the packaged release ones.
driver=$(cargo test --workspace --no-run --quiet --message-format=json | python3 -c '
import json, sys
for line in sys.stdin:
    m = json.loads(line)
    if m.get("reason") == "compiler-artifact" and m["target"]["name"] == "fmi2_memcheck" \
            and m.get("executable"):
        print(m["executable"])
')
[ -x "$driver" ] || { echo "memcheck: cargo test --no-run built no fmi2_memcheck" >&2; exit 1; }
valgrind --quiet --error-exitcode=1 --leak-check=full --show-leak-kinds=definite \
  --errors-for-leak-kinds=definite "$driver" "$target/release"
