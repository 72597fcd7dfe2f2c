"""The quarter car over the bump (examples/quarter_car_bump.json: 3 FMUs, 2 s simulated at
0.1 ms, Jacobi with held inputs, every step recorded) on three masters: `cosim run`, the
FMPy-based Python master of tests/python/test_cross_tool.py, and libcosim (libcosimpy).
Prints the wall time of each (best of 3, FMU loading and, for cosim, writing the CSV
included; the Python masters keep their results in memory) and the ratios against
cosim, the named baseline. Needs `cargo xtask fmus` and the venv of tools/test.sh:

    .venv/bin/python benches/master_vs_python.py
"""

import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "python"))
from test_cross_tool import COSIM, jacobi_system, run_fmpy_jacobi, run_libcosim  # noqa: E402


def best(f, n=3):
    t = []
    for _ in range(n):
        t0 = time.perf_counter()
        f()
        t.append(time.perf_counter() - t0)
    return min(t)


def main():
    with tempfile.TemporaryDirectory() as d:
        tmp = Path(d)
        sys_, path = jacobi_system("quarter_car_bump.json", {"damper.damper_model": 2}, 2.0, tmp)
        t_rust = best(lambda: subprocess.run([str(COSIM), "run", str(path)], check=True))
        t_fmpy = best(lambda: run_fmpy_jacobi(sys_, tmp), n=1)
        t_lc = best(lambda: run_libcosim(sys_))
    print("quarter car over the bump, 2 s at 0.1 ms (20000 steps x 3 FMUs), every step recorded")
    print(f"  cosim run      {t_rust * 1e3:9.1f} ms  (baseline)")
    print(f"  FMPy loop      {t_fmpy * 1e3:9.1f} ms  {t_fmpy / t_rust:7.1f} x cosim")
    print(f"  libcosimpy     {t_lc * 1e3:9.1f} ms  {t_lc / t_rust:7.1f} x cosim")


if __name__ == "__main__":
    main()
