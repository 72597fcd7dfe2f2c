#!/usr/bin/env python3
"""Run a `cosim study` on a Dask cluster: shards of its runs on the workers, one merge.

    tools/dask_study.py examples/studies/design_map_quarter_car.json            # LocalCluster
    tools/dask_study.py STUDY.json --scheduler tcp://HOST:8786                   # a cluster

The study's runs (grid runs, then baseline runs, in input order) are cut into contiguous
shards of about --shard-size runs. Each shard is one Dask task that runs the bundled
master on a worker, `cosim study STUDY --shard K/N --threads 1`, and returns that shard's
rows (JSON lines: the raw reductions, failed runs with their messages). The driver then
writes the same results CSV and plots as `cosim study STUDY` on one machine, with
`cosim study STUDY --merge SHARDS...`: the numbers travel as exact text, so the merged CSV
is byte-identical (tests/python/test_dask_study.py checks it, also with a worker killed
half-way: Dask reruns the shards that were on it, and only those).

What a worker needs: by default nothing but Python with `distributed`: the driver ships
the `cosim` binary (Linux x86-64, as built here), the study and system files and the FMUs
to every worker, present and future, as a Dask worker plugin (unpacked once per worker
into its local directory). With --no-ship the workers must have them at the paths the
driver has (a shared file system or the same checkout: `cargo build --release -p cosim`,
`cargo xtask fmus`); a worker that lacks one fails with a message naming it.

The Dask dashboard works as usual (LocalCluster: http://localhost:8787/status); on a
terminal the driver also shows a progress bar over shards (one line per shard otherwise,
unless --quiet).
"""

from __future__ import annotations

import argparse
import hashlib
import json
import math
import os
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import distributed
from distributed.diagnostics.plugin import WorkerPlugin

ROOT = Path(__file__).resolve().parent.parent
DEFAULT_COSIM = ROOT / "target" / "release" / "cosim"
BUNDLE_PREFIX = "cosim-study-"


def manifest(cosim: Path, study: Path) -> dict:
    """`cosim study STUDY --manifest`: run count and the files a worker needs."""
    p = subprocess.run(
        [str(cosim), "study", str(study), "--manifest"], capture_output=True, text=True
    )
    if p.returncode != 0:
        sys.exit(f"error: {cosim} study {study} --manifest: {p.stderr.strip()}")
    return json.loads(p.stdout)


def bundle(cosim: Path, m: dict) -> dict[str, bytes]:
    """The files of a shipped study, by relative path: the binary, the study and system
    files rewritten to point at each other and at `fmus/`, and the FMUs."""
    system = json.loads(Path(m["system"]).read_text())
    files: dict[str, bytes] = {"cosim": cosim.read_bytes()}
    names: dict[str, str] = {}
    for comp, path in zip(system["components"], m["fmus"]):
        if path not in names:
            name = f"fmus/{len(names)}_{Path(path).name}"
            names[path] = name
            files[name] = Path(path).read_bytes()
        comp["fmu"] = names[path]
    study = json.loads(Path(m["study"]).read_text())
    study["system"] = "system.json"
    files["system.json"] = json.dumps(system).encode()
    files["study.json"] = json.dumps(study).encode()
    return files


def digest(files: dict[str, bytes]) -> str:
    h = hashlib.sha256()
    for name in sorted(files):
        h.update(name.encode() + b"\0" + hashlib.sha256(files[name]).digest())
    return h.hexdigest()[:16]


class ShipStudy(WorkerPlugin):
    """Unpacks a study bundle into each worker's local directory (also on workers that
    join later: Dask runs a registered plugin's `setup` on every worker)."""

    def __init__(self, files: dict[str, bytes], key: str):
        self.files = files
        self.key = key
        self.name = BUNDLE_PREFIX + key

    def setup(self, worker):
        d = Path(worker.local_directory) / (BUNDLE_PREFIX + self.key)
        if (d / ".complete").exists():
            return
        for name, data in self.files.items():
            p = d / name
            p.parent.mkdir(parents=True, exist_ok=True)
            p.write_bytes(data)
        (d / "cosim").chmod(0o755)
        (d / ".complete").write_text("")


def trace(path: str | None, line: str) -> None:
    if path:
        with open(path, "a") as f:
            f.write(line + "\n")


def run_shard(
    k: int,
    n: int,
    key: str | None,
    cosim: str,
    study: str,
    needs: list[str],
    trace_file: str | None,
) -> str:
    """One shard on a worker: the JSON-lines rows of `cosim study --shard k/n`."""
    worker = distributed.get_worker()
    where = f"worker {worker.address} on {socket.gethostname()}"
    if key is not None:
        d = Path(worker.local_directory) / (BUNDLE_PREFIX + key)
        if not (d / ".complete").exists():
            raise RuntimeError(f"{where}: the shipped study bundle is missing from {d}")
        cosim, study = str(d / "cosim"), str(d / "study.json")
    else:
        missing = [p for p in [cosim, study, *needs] if not os.path.exists(p)]
        if missing:
            raise RuntimeError(
                f"{where} lacks {', '.join(missing)}: with --no-ship every worker needs the "
                "cosim binary, the study and system files and the FMUs at these paths "
                "(cargo build --release -p cosim; cargo xtask fmus), or let the driver "
                "ship them (omit --no-ship)"
            )
    trace(trace_file, f"start {k}/{n} pid {os.getpid()}")
    try:
        p = subprocess.run(
            [cosim, "study", study, "--shard", f"{k}/{n}", "--threads", "1", "--quiet"],
            capture_output=True,
            text=True,
        )
    except OSError as e:
        raise RuntimeError(f"{where}: cannot run {cosim}: {e}") from None
    if p.returncode != 0:
        raise RuntimeError(
            f"{where}: shard {k}/{n}: cosim exited with {p.returncode}: {p.stderr.strip()}"
        )
    trace(trace_file, f"done {k}/{n} pid {os.getpid()}")
    return p.stdout


class Progress:
    """A bar over shards on a terminal, one line per shard otherwise."""

    def __init__(self, total: int, quiet: bool):
        self.total, self.done, self.quiet = total, 0, quiet
        self.tty = sys.stderr.isatty()
        self.t0 = time.monotonic()

    def step(self, label: str) -> None:
        self.done += 1
        if self.quiet:
            return
        dt = time.monotonic() - self.t0
        if self.tty:
            w = 40
            fill = w * self.done // self.total
            eta = dt / self.done * (self.total - self.done)
            sys.stderr.write(
                f"\r[{'=' * fill}{' ' * (w - fill)}] {self.done}/{self.total} shards, "
                f"{dt:.0f} s, eta {eta:.0f} s"
            )
            if self.done == self.total:
                sys.stderr.write("\n")
        else:
            sys.stderr.write(f"shard {label} done ({self.done}/{self.total}, {dt:.1f} s)\n")
        sys.stderr.flush()


def client_for(args) -> distributed.Client:
    if args.scheduler:
        return distributed.Client(args.scheduler)
    cluster = distributed.LocalCluster(
        n_workers=args.workers,
        threads_per_worker=1,
        processes=True,
        dashboard_address=args.dashboard_address,
    )
    return distributed.Client(cluster)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("study", type=Path)
    ap.add_argument("--scheduler", help="tcp://HOST:PORT (default: a LocalCluster)")
    ap.add_argument("--workers", type=int, default=os.cpu_count() or 1,
                    help="LocalCluster worker processes (default: one per core)")
    ap.add_argument("--dashboard-address", default=":8787", help="LocalCluster dashboard")
    ap.add_argument("--shard-size", type=int, default=200,
                    help="runs per shard (default 200; docs/study-format.md says why)")
    ap.add_argument("--cosim", type=Path, default=DEFAULT_COSIM,
                    help="the cosim binary (default: target/release/cosim)")
    ap.add_argument("--no-ship", action="store_true",
                    help="do not upload the binary, study and FMUs: workers have them")
    ap.add_argument("--worker-cosim", help="with --no-ship: the binary's path on workers")
    ap.add_argument("--keep", type=Path, help="keep the shard files in this directory")
    ap.add_argument("--trace", help="append 'start/done K/N pid P' per shard (workers)")
    ap.add_argument("-q", "--quiet", action="store_true", help="no progress output")
    args = ap.parse_args(argv)

    cosim = args.cosim.resolve()
    if not cosim.exists():
        sys.exit(f"error: {cosim}: no such file (cargo build --release -p cosim)")
    m = manifest(cosim, args.study)
    runs = m["runs"]
    n = max(1, math.ceil(runs / max(1, args.shard_size)))
    client = client_for(args)
    try:
        if args.no_ship:
            key = None
            worker_cosim = args.worker_cosim or str(cosim)
        else:
            files = bundle(cosim, m)
            key = digest(files)
            client.register_plugin(ShipStudy(files, key))
            worker_cosim = ""
        needs = [m["system"], *m["fmus"]]
        futures = [
            client.submit(run_shard, k, n, key, worker_cosim, m["study"], needs,
                          args.trace, key=f"cosim-shard-{k}-of-{n}-{key or 'local'}",
                          pure=False)
            for k in range(1, n + 1)
        ]
        out = args.keep or Path(tempfile.mkdtemp(prefix="cosim-shards-"))
        out.mkdir(parents=True, exist_ok=True)
        progress = Progress(n, args.quiet)
        paths = []
        t0 = time.monotonic()
        shard_of = {f.key: k for k, f in enumerate(futures, start=1)}
        for fut in distributed.as_completed(futures):
            k = shard_of[fut.key]
            try:
                text = fut.result()
            except Exception as e:  # a worker's message, or Dask's KilledWorker
                for f in futures:
                    f.cancel()
                sys.stderr.write("\n")
                sys.exit(f"error: shard {k}/{n}: {e}")
            p = out / f"shard_{k:05d}_of_{n}.jsonl"
            p.write_text(text)
            paths.append(p)
            fut.release()
            progress.step(f"{k}/{n}")
        elapsed = time.monotonic() - t0
    finally:
        cluster = None if args.scheduler else client.cluster
        client.close()
        if cluster is not None:
            cluster.close()
    if not args.quiet:
        sys.stderr.write(f"{runs} runs in {n} shards: {elapsed:.1f} s, "
                         f"{runs / elapsed:.0f} runs/s\n")
    merged = subprocess.run([str(cosim), "study", str(args.study), "--merge",
                             *map(str, sorted(paths))])
    return merged.returncode


if __name__ == "__main__":
    sys.exit(main())
