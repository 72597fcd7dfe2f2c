"""The test FMUs written in C (`tests/c-fmus/<Name>/`: `<Name>.c` and `modelDescription.xml`),
built with the system C compiler (`cc`, or `$CC`) against the FMI headers that FMPy ships
(`fmpy/c-code`: the standard's own `fmi2Functions.h` and `fmi3Functions.h`, found through the
installed package, so nothing is vendored) and zipped as every FMU: `modelDescription.xml` and
`binaries/<platform>/<Name>.so`. They exercise the master on FMUs it did not write.

A directory without a `.c` file (Clocked3, Scheduled Execution only) is packaged as its
description alone: the master must refuse it before loading any library.
"""

import os
import shutil
import subprocess
import zipfile
from pathlib import Path

import fmpy

from target_paths import ROOT, TARGET

SOURCES = ROOT / "tests" / "c-fmus"
OUT = TARGET / "c-fmus"
HEADERS = Path(os.path.dirname(fmpy.__file__)) / "c-code"


def build(name):
    """Build `tests/c-fmus/<name>` into `<target>/c-fmus/<name>.fmu` (rebuilt when a source is
    newer than it) and return its path."""
    src = SOURCES / name
    md = src / "modelDescription.xml"
    version = "3.0" if 'fmiVersion="3.0"' in md.read_text() else "2.0"
    fmu = OUT / f"{name}.fmu"
    inputs = sorted(src.iterdir())
    if fmu.exists() and all(p.stat().st_mtime <= fmu.stat().st_mtime for p in inputs):
        return fmu
    OUT.mkdir(parents=True, exist_ok=True)
    platform = "x86_64-linux" if version == "3.0" else "linux64"
    c_files = [p for p in inputs if p.suffix == ".c"]
    lib = OUT / f"{name}.so"
    if c_files:
        cc = os.environ.get("CC") or shutil.which("cc") or "gcc"
        subprocess.run(
            [cc, "-std=c99", "-O1", "-Wall", "-Wno-unused-parameter", "-Werror", "-shared", "-fPIC",
             f"-I{HEADERS}", *map(str, c_files), "-o", str(lib)],
            check=True,
        )
    tmp = fmu.with_suffix(".tmp")
    with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as z:
        z.write(md, "modelDescription.xml")
        if c_files:
            z.write(lib, f"binaries/{platform}/{name}.so")
    tmp.replace(fmu)
    return fmu
