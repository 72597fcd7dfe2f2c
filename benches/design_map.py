"""The 10,000-run design map (examples/studies/design_map_quarter_car.json: the quarter car
of Table 5.1 with the ideal tunable damper, 25 nu x 20 speeds x 20 bump radii, plus the 400
fixed-orifice baseline runs, 2 s each at 0.1 ms) with its normal outputs (CSV, baseline
CSV, four heat maps). Target: at most 60 s on the 2-core machine.

Prints the wall time and runs per second of

- `cosim study STUDY --threads 2` (the measured target),
- the same study on a Dask LocalCluster of 2 single-threaded workers (`tools/dask_study.py`,
  unless --no-dask), i.e. the overhead of distribution,

against the named baseline: a run-by-run loop of `cosim run` (one process per run, one at
a time, each writing its CSV), timed on a sample of --sample runs spread over the grid and
extrapolated to all runs. Needs `cargo xtask fmus`, `cargo build --release -p cosim` and
the venv of tools/test.sh:

    .venv/bin/python benches/design_map.py [--sample 40] [--no-dask]
"""

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
COSIM = ROOT / "target" / "release" / "cosim"
STUDY = ROOT / "examples" / "studies" / "design_map_quarter_car.json"


def timed(cmd) -> float:
    t0 = time.perf_counter()
    p = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    dt = time.perf_counter() - t0
    if p.returncode not in (0, 1):  # 1: some runs failed (they are rows of the CSV)
        sys.exit(f"{' '.join(map(str, cmd))} failed: {p.stderr}")
    return dt


def grid_runs(study: dict):
    """The (set pairs) of every grid run, and of every baseline run, as `cosim run` takes them."""
    def values(v):
        if isinstance(v, list):
            return v
        n, a, b = v["n"], v["from"], v["to"]
        return [a + (i / (n - 1) if n > 1 else 0.0) * (b - a) for i in range(n)]

    axes = [(a["parameter"], values(a["values"])) for a in study["grid"]]
    base = [f"{k}={v}" for k, v in study["set"].items()]
    runs = [base]
    for name, vals in axes:
        runs = [r + [f"{name}={v!r}"] for r in runs for v in vals]
    return runs


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--sample", type=int, default=40, help="cosim run calls timed")
    ap.add_argument("--no-dask", action="store_true")
    args = ap.parse_args()
    study = json.loads(STUDY.read_text())
    n_runs = json.loads(subprocess.run([str(COSIM), "study", str(STUDY), "--manifest"],
                                       capture_output=True, text=True, check=True).stdout)["runs"]

    t_study = timed([str(COSIM), "study", str(STUDY), "--threads", "2", "--quiet"])
    t_dask = None
    if not args.no_dask:
        t_dask = timed([sys.executable, str(ROOT / "tools" / "dask_study.py"), str(STUDY),
                        "--workers", "2", "--quiet", "--dashboard-address", ":0"])

    runs = grid_runs(study)
    system = ROOT / "examples" / "quarter_car_bump.json"
    stride = max(1, len(runs) // args.sample)
    sample = runs[::stride][: args.sample]
    with tempfile.TemporaryDirectory() as d:
        t0 = time.perf_counter()
        for i, sets in enumerate(sample):
            cmd = [str(COSIM), "run", str(system), "--stop", str(study["stop"]),
                   "--step", str(study["step"]), "--out", f"{d}/run.csv"]
            for s in sets:
                cmd += ["--set", s]
            timed(cmd)
        t_run = (time.perf_counter() - t0) / len(sample)
    t_loop = t_run * n_runs

    print(f"design map: {n_runs} runs (grid + baseline) of 2 s at 0.1 ms, outputs written")
    print(f"  cosim run loop      {t_loop:8.1f} s  (baseline: {t_run * 1e3:.1f} ms per run "
          f"x {n_runs}, from {len(sample)} timed)")
    print(f"  cosim study -t 2    {t_study:8.1f} s  {n_runs / t_study:7.0f} runs/s  "
          f"{t_loop / t_study:6.1f} x faster than the loop  (target <= 60 s)")
    if t_dask is not None:
        print(f"  Dask LocalCluster 2 {t_dask:8.1f} s  {n_runs / t_dask:7.0f} runs/s  "
              f"{t_loop / t_dask:6.1f} x faster than the loop, {t_dask / t_study:.2f} x the "
              "local study")


if __name__ == "__main__":
    main()
