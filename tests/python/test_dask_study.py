"""`tools/dask_study.py`: a study's shards on Dask, merged, against `cosim study` on one
machine (the truth: the same bytes), on localhost only.

- a LocalCluster of two workers gives the byte-identical CSVs and heat map, failed runs
  (a speed the TireRoad FMU rejects) included with their messages;
- a scheduler and two `dask worker` processes, one killed (SIGKILL) in the middle of a
  shard: the study completes byte-identical, and the only shards run twice are shards the
  killed worker had started;
- a worker without the cosim binary (--no-ship) fails with a message naming the file.

Reduced grids keep this to a few seconds of simulation; the full 10,000-run design map is
for `benches/design_map.py`.
"""

import json
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

from target_paths import COSIM, ROOT
DRIVER = ROOT / "tools" / "dask_study.py"
BIN = Path(sys.executable).parent

pytestmark = pytest.mark.skipif(
    not COSIM.exists(), reason=f"{COSIM} not found: build the master (cargo build --release -p cosim; tools/test.sh sets COSIM to the dev-profile build of cargo test)"
)


def write_study(d: Path, nu, speeds, radii, stop, step) -> Path:
    study = {
        "title": "reduced design map",
        "system": str(ROOT / "examples" / "quarter_car_bump.json"),
        "set": {"damper.damper_model": 2},
        "stop": stop,
        "step": step,
        "grid": [
            {"parameter": "damper.nu", "values": nu},
            {"parameter": "tire.v", "values": speeds},
            {"parameter": "tire.r", "values": radii},
        ],
        "baseline": {"set": {"damper.damper_model": 1}, "without": ["damper.nu"]},
        "analysis": {
            "type": "transient",
            "reductions": [
                {"name": "peak_xddot_s", "of": "body.xddot_s", "reduce": "peak"},
                {"name": "rms_xddot_s", "of": "body.xddot_s", "reduce": "rms"},
                {"name": "peak_z", "of": "body.z", "reduce": "peak"},
                {"name": "peak_f_t", "of": "tire.f", "reduce": "peak"},
            ],
        },
        "csv": "out.csv",
        "plots": [
            {"kind": "heatmap", "file": "map.png", "title": "RMS acceleration ratio",
             "x": "tire.v", "y": ["damper.nu"], "color": "rms_xddot_s_ratio",
             "panels": "tire.r", "best": "min"}
        ],
    }
    p = d / "study.json"
    p.write_text(json.dumps(study, indent=1))
    return p


OUTPUTS = ["out.csv", "out_baseline.csv", "map.png"]


def outputs(d: Path) -> dict:
    got = {name: (d / name).read_bytes() for name in OUTPUTS}
    for name in OUTPUTS:
        (d / name).unlink()
    return got


def local(study: Path) -> dict:
    p = subprocess.run([str(COSIM), "study", str(study), "--quiet", "--threads", "2"],
                       capture_output=True, text=True)
    assert p.returncode in (0, 1), p.stderr
    return outputs(study.parent), p.returncode


def driver(*args, **kw):
    return subprocess.run([sys.executable, str(DRIVER), "--cosim", str(COSIM), *map(str, args)],
                          capture_output=True, text=True, timeout=300, **kw)


def test_local_cluster_merges_to_the_bytes_of_the_one_machine_study(tmp_path):
    study = write_study(tmp_path, [0.5, 1.0, 2.0], [10, -2, 25], [0.05, 0.1016], 0.5, 1e-4)
    want, rc = local(study)
    assert rc == 1  # the runs at v = -2 fail
    csv = want["out.csv"].decode()
    failed = [l for l in csv.splitlines() if ",-2," in l]
    assert len(failed) == 6 and all("tire" in l and "[ERROR]" in l for l in failed), csv
    p = driver(study, "--workers", 2, "--shard-size", 4, "--dashboard-address", ":0")
    assert p.returncode == 1, p.stderr
    assert "24 runs in 6 shards" in p.stderr, p.stderr
    got = outputs(tmp_path)
    for name in OUTPUTS:
        assert got[name] == want[name], name


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_a_killed_worker_costs_only_its_shards(tmp_path):
    # 40 runs of 0.6 s at 20 us steps (~40 ms each), 4 per shard: 10 shards of ~0.15 s.
    study = write_study(tmp_path, [0.5, 1.0, 1.5, 2.0], [5, 10, 20, 30], [0.05, 0.1016],
                        0.6, 2e-5)
    want, rc = local(study)
    assert rc == 0
    port = free_port()
    addr = f"tcp://127.0.0.1:{port}"
    procs = [subprocess.Popen([str(BIN / "dask"), "scheduler", "--host", "127.0.0.1",
                               "--port", str(port), "--dashboard-address", ":0"],
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)]
    try:
        time.sleep(1.5)
        workers = [subprocess.Popen([str(BIN / "dask"), "worker", addr, "--nthreads", "1",
                                     "--no-nanny", "--no-dashboard", "--name", f"w{i}"],
                                    stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
                   for i in range(2)]
        procs += workers
        trace = tmp_path / "trace.txt"
        run = subprocess.Popen([sys.executable, str(DRIVER), "--cosim", str(COSIM), str(study), "--scheduler", addr,
                                "--shard-size", "4", "--trace", str(trace)],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        victim, survivor = workers
        # Kill the victim while it is in the middle of a shard, after it finished one.
        deadline = time.monotonic() + 120
        killed_in = None
        while time.monotonic() < deadline and killed_in is None:
            lines = trace.read_text().splitlines() if trace.exists() else []
            starts = [l.split()[1] for l in lines if l.startswith("start")
                      and l.endswith(f"pid {victim.pid}")]
            dones = [l.split()[1] for l in lines if l.startswith("done")
                     and l.endswith(f"pid {victim.pid}")]
            if dones and len(starts) > len(dones):
                victim.send_signal(signal.SIGKILL)
                killed_in = starts[-1]
            time.sleep(0.01)
        assert killed_in is not None, "the victim never started a second shard"
        out, err = run.communicate(timeout=240)
        assert run.returncode == 0, err
        got = outputs(tmp_path)
        for name in OUTPUTS:
            assert got[name] == want[name], name
        lines = trace.read_text().splitlines()
        starts = {}
        for l in lines:
            what, shard, _, pid = l.split()
            if what == "start":
                starts.setdefault(shard, []).append(int(pid))
        assert len(starts) == 10, starts
        assert victim.pid in starts[killed_in]
        for shard, pids in starts.items():
            if len(pids) > 1:  # rerun: only shards the killed worker had started
                assert victim.pid in pids, (shard, pids)
            assert pids.count(survivor.pid) <= 1, (shard, pids)
        assert sum(len(p) for p in starts.values()) < 10 + 3
    finally:
        for p in procs:
            if p.poll() is None:
                p.send_signal(signal.SIGTERM)
        for p in procs:
            try:
                p.wait(timeout=10)
            except subprocess.TimeoutExpired:
                p.kill()


def test_a_worker_without_the_binary_fails_naming_it(tmp_path):
    study = write_study(tmp_path, [1.0], [10], [0.1016], 0.1, 1e-4)
    p = driver(study, "--workers", 1, "--no-ship", "--worker-cosim", tmp_path / "nowhere" /
               "cosim", "--dashboard-address", ":0")
    assert p.returncode != 0
    assert "lacks" in p.stderr and str(tmp_path / "nowhere" / "cosim") in p.stderr, p.stderr
    assert "omit --no-ship" in p.stderr, p.stderr
