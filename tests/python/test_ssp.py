"""The example systems as SSP 1.0 archives (`cosim export-ssp`) in other masters.

Every example of `examples/` is exported once (module fixture) and:

1. its `SystemStructure.ssd` validates against FMPy's bundled SSP 1.0 schema;
2. libcosim (libcosimpy) runs the archive as it is (`CosimExecution.from_ssp_file`: its
   step from the `osp:FixedStepAlgorithm` annotation, the parameters from the SSD) and
   agrees with `cosim run` of the same system with libcosim's master (Jacobi, inputs held:
   `experiment.algorithm` "jacobi", `extrapolation` 0) within 1e-9 of each variable's
   largest magnitude at every recorded point. Sample times: libcosim's time-series
   observer has no sample at the start; its sample k is at t = k h, which is row k of
   cosim's CSV (row 0 is t = 0), so the comparison starts at t = h. The hybrid isolator
   has an algebraic loop (the actuator force feeds the body's acceleration back through
   the actuator): libcosim breaks it with the step delay of its Jacobi master, which cosim
   only runs with the loop solved, so that archive is only run, not compared;
3. FMPy's `simulate_ssp` runs the archive with what a user passes it: the start, stop and
   step (it ignores `DefaultExperiment`) and the SSD's parameter bindings, read with
   `fmpy.ssp.ssd.read_ssd` and converted to numbers (it applies none itself), as
   `tools/fmpy_ssp.py` passes them. Its master
   is Jacobi with every connected input 0 in the first step, and its row at t holds the
   values after the step from t, i.e. at t + h. Where the start outputs are 0 (the quarter
   car, the roll plane) that is cosim's Jacobi run shifted by one row, to round-off
   (1e-9 of each variable's largest magnitude); for the other systems the first step
   differs and only the run is checked (finite values at every row).

OMSimulator cannot be installed from PyPI or Debian: its test runs when `OMSimulator` is on
the PATH and is skipped with the reason otherwise.

Each run is `STEPS` communication steps: the identity of the algorithms shows from the
first steps, and the suite stays fast.
"""

import importlib.util
import json
import shutil
import subprocess

import numpy as np
import pytest
from fmpy.ssp.ssd import read_ssd

from libcosim_ssp import export_ssp, run_libcosim
from target_paths import COSIM, ROOT

# What a user passes FMPy: tools/fmpy_ssp.py's parameter set of the archive's bindings.
_spec = importlib.util.spec_from_file_location("fmpy_ssp", ROOT / "tools" / "fmpy_ssp.py")
fmpy_ssp = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(fmpy_ssp)

EXAMPLES = sorted(p.stem for p in (ROOT / "examples").glob("*.json"))
STEPS = 200
# Exported, but with an algebraic loop that only cosim solves (see above).
LOOPED = {"hybrid_isolator"}
# Systems whose connected outputs are 0 at the start, so FMPy's zero first inputs agree.
ZERO_START = {"quarter_car_bump", "roll_plane"}


def system(name):
    return json.loads((ROOT / "examples" / f"{name}.json").read_text())


@pytest.fixture(scope="module")
def archives(tmp_path_factory):
    d = tmp_path_factory.mktemp("ssp")
    out = {}
    for name in EXAMPLES:
        out[name] = export_ssp(ROOT / "examples" / f"{name}.json", d / f"{name}.ssp")
    return out


def cosim_jacobi(name, tmp_path):
    """`cosim run` of the example with Jacobi and held inputs, STEPS steps, every step
    recorded: {column: array}."""
    sys_ = system(name)
    exp = sys_["experiment"]
    exp.update(algorithm="jacobi", extrapolation=0, stop=exp.get("start", 0) + STEPS * exp["step"])
    exp.pop("order", None)
    rec = sys_.setdefault("recording", {})
    rec.pop("interval", None)
    rec.pop("decimation", None)
    rec["csv"] = "out.csv"
    path = tmp_path / f"{name}.json"
    path.write_text(json.dumps(sys_))
    r = subprocess.run([str(COSIM), "run", str(path)], capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 0, r.stderr
    data = np.genfromtxt(tmp_path / "out.csv", delimiter=",", names=True, deletechars="")
    return sys_, {n: data[n] for n in data.dtype.names}


def recorded(sys_):
    return sys_["recording"]["variables"]


def assert_close(ref, other, names, what, rel=1e-9):
    for n in names:
        x, y = np.asarray(ref[n]), np.asarray(other[n])
        assert len(x) == len(y) and len(x) >= STEPS - 1, f"{what}: {n}: {len(x)} vs {len(y)} samples"
        scale = max(np.max(np.abs(x)), 1e-300)
        err = np.max(np.abs(x - y))
        assert err <= rel * scale, f"{what}: {n} differs by {err:.3e} (largest |value| {scale:.3e})"


@pytest.mark.parametrize("name", EXAMPLES)
def test_export_validates_against_the_ssp_schema(archives, name):
    ssd = read_ssd(str(archives[name]), validate=True)
    assert ssd.version == "1.0"
    comps = [c.name for c in ssd.system.elements]
    assert comps == [c["name"] for c in system(name)["components"]]


@pytest.mark.parametrize("name", EXAMPLES)
def test_libcosim_runs_the_export_as_cosim_runs_jacobi(archives, name, tmp_path):
    sys_, ref = cosim_jacobi(name, tmp_path) if name not in LOOPED else (system(name), None)
    h = sys_["experiment"]["step"]
    names = [n for n in recorded(sys_) if not n.endswith(("contact",))]
    lc = run_libcosim(archives[name], names, h, STEPS)
    assert all(np.all(np.isfinite(lc[n])) for n in names)
    if ref is None:
        return
    # libcosim's sample k is at t = k h: cosim's row k.
    shifted = {n: ref[n][1 : STEPS + 1] for n in ["time", *names]}
    np.testing.assert_allclose(lc["time"], shifted["time"], rtol=0, atol=1e-9)
    assert_close(shifted, lc, names, f"{name}: cosim vs libcosim")


@pytest.mark.parametrize("name", EXAMPLES)
def test_fmpy_simulate_ssp_runs_the_export(archives, name, tmp_path):
    from fmpy.ssp.simulation import simulate_ssp

    sys_ = system(name)
    exp = sys_["experiment"]
    h, t0 = exp["step"], exp.get("start", 0.0)
    ssd = read_ssd(str(archives[name]))
    res = simulate_ssp(
        str(archives[name]),
        start_time=t0,
        stop_time=t0 + (STEPS - 0.5) * h,
        step_size=h,
        parameter_set=fmpy_ssp.parameter_set(ssd),
    )
    assert len(res) == STEPS
    # FMPy records the connectors: the outputs among the recorded variables.
    names = [n for n in recorded(sys_) if n in res.dtype.names and res.dtype[n] == np.float64]
    assert all(np.all(np.isfinite(res[n])) for n in names)
    if name not in ZERO_START:
        return
    _, ref = cosim_jacobi(name, tmp_path)
    # FMPy's row k (t = k h) holds the values after the step, at (k + 1) h: cosim's row k + 1.
    shifted = {n: ref[n][1 : STEPS + 1] for n in names}
    assert_close(shifted, {n: res[n] for n in names}, names, f"{name}: cosim vs FMPy simulate_ssp")


def test_the_fmpy_tool_runs_an_archive_from_its_own_experiment(archives, tmp_path):
    """`tools/fmpy_ssp.py X.ssp`: start, stop and step from the archive, every connector."""
    import sys

    out = tmp_path / "fmpy.csv"
    r = subprocess.run(
        [sys.executable, str(ROOT / "tools" / "fmpy_ssp.py"), str(archives["sdof_base_excited"]),
         "--stop", "0.1", "--out", str(out)],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 0, r.stderr
    data = np.genfromtxt(out, delimiter=",", names=True, deletechars="")
    assert len(data) == 100 and "body.x" in data.dtype.names
    assert np.all(np.isfinite(data["body.x"])) and np.max(np.abs(data["road.x_r"])) > 1e-3


@pytest.mark.skipif(
    shutil.which("OMSimulator") is None,
    reason="OMSimulator is not on the PATH (it is not on PyPI or in Debian; build it from "
    "source, see docs/ssp.md)",
)
def test_omsimulator_runs_the_export(archives, tmp_path):
    """OMSimulator's fixed-step master passes outputs with direct feedthrough re-evaluated
    after the new inputs are set; the base-excited SDOF has none on its connections, so it
    agrees with cosim's Jacobi run (3e-12 when measured, checked to 1e-9)."""
    name = "sdof_base_excited"
    sys_, ref = cosim_jacobi(name, tmp_path)
    stop = STEPS * sys_["experiment"]["step"]
    out = tmp_path / "oms.csv"
    r = subprocess.run(
        ["OMSimulator", f"--stopTime={stop}", f"--resultFile={out}", str(archives[name])],
        capture_output=True,
        text=True,
        cwd=tmp_path,
    )
    assert r.returncode == 0, r.stdout + r.stderr
    data = np.genfromtxt(out, delimiter=",", names=True, deletechars="")
    t = data["time"]
    for n in ["body.x", "body.z"]:
        col = next(c for c in data.dtype.names if c.endswith("." + n))
        x = np.interp(ref["time"], t, data[col])
        scale = np.max(np.abs(ref[n]))
        assert np.max(np.abs(x - ref[n])) <= 1e-9 * scale, n
