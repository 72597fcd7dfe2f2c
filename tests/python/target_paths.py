"""Where `cargo xtask fmus` puts what it builds, for the tests (the Python twin of
`master/src/fmu_dir.rs`): `<target>/fmus/<Id>.fmu` (FMI 2.0), `<target>/fmus/fmi3/<Id>.fmu`
(FMI 3.0) and `<target>/release/`, `<target>` being `$CARGO_TARGET_DIR` when set (relative to
the repository root) and `<root>/target` otherwise.

The master `cosim` the tests run is `$COSIM` when set (relative to the repository root), else
`<target>/release/cosim`: `tools/test.sh` sets it to the dev-profile build that `cargo test`
makes, so that the suite does not compile the master and its dependencies a second time."""

import os
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
TARGET = ROOT / os.environ.get("CARGO_TARGET_DIR", "target")
FMU_DIR = TARGET / "fmus"
FMU3_DIR = FMU_DIR / "fmi3"
RELEASE = TARGET / "release"
COSIM = ROOT / os.environ["COSIM"] if os.environ.get("COSIM") else RELEASE / "cosim"
