"""Where `cargo xtask fmus` puts what it builds, for the tests (the Python twin of
`master/src/fmu_dir.rs`): `<target>/fmus/<Id>.fmu` and `<target>/release/`, `<target>` being
`$CARGO_TARGET_DIR` when set (relative to the repository root) and `<root>/target` otherwise."""

import os
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
TARGET = ROOT / os.environ.get("CARGO_TARGET_DIR", "target")
FMU_DIR = TARGET / "fmus"
RELEASE = TARGET / "release"
COSIM = RELEASE / "cosim"
