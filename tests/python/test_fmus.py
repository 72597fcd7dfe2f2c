"""Integration tests of the built FMUs (`target/fmus/*.fmu`) with independent tools.

Run from the repository root after `cargo xtask fmus`:

    /tmp/venv/bin/python -m pytest tests/python -q

Truths used: the thesis formulas re-implemented here in numpy (not the Rust code), FMPy's
and fmutool's validators, libcosim (a C++ co-simulation library), `nm`, and the Welch PSD
of scipy for the random road.
"""

import html
import math
import re
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

import numpy as np
import pytest
from scipy.signal import welch

from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Slave
from fmpy.validation import validate_fmu

from target_paths import COSIM, FMU3_DIR, FMU_DIR, RELEASE, ROOT

FMUS = sorted(FMU_DIR.glob("*.fmu"))
# The FMI 3.0 builds (tests/python/test_fmi3.py checks that every FMU has one).
FMUS3 = sorted(FMU3_DIR.glob("*.fmu"))
TIRE_ROAD = FMU_DIR / "TireRoad.fmu"
TIRE_ROAD_SO = RELEASE / "libTireRoad.so"
BUILD_HINT = "run `cargo xtask fmus` in the repository root first"

# Every function of the FMI 2.0 C API (fmi2Functions.h): 44 for an FMU that declares both
# interfaces' functions, as ours do (the Model Exchange ones return fmi2Error).
FMI2_FUNCTIONS = """
fmi2GetTypesPlatform fmi2GetVersion fmi2SetDebugLogging fmi2Instantiate fmi2FreeInstance
fmi2SetupExperiment fmi2EnterInitializationMode fmi2ExitInitializationMode fmi2Terminate
fmi2Reset fmi2GetReal fmi2GetInteger fmi2GetBoolean fmi2GetString fmi2SetReal
fmi2SetInteger fmi2SetBoolean fmi2SetString fmi2GetFMUstate fmi2SetFMUstate
fmi2FreeFMUstate fmi2SerializedFMUstateSize fmi2SerializeFMUstate fmi2DeSerializeFMUstate
fmi2GetDirectionalDerivative fmi2EnterEventMode fmi2NewDiscreteStates
fmi2EnterContinuousTimeMode fmi2CompletedIntegratorStep fmi2SetTime
fmi2SetContinuousStates fmi2GetDerivatives fmi2GetEventIndicators
fmi2GetContinuousStates fmi2GetNominalsOfContinuousStates fmi2SetRealInputDerivatives
fmi2GetRealOutputDerivatives fmi2DoStep fmi2CancelStep fmi2GetStatus fmi2GetRealStatus
fmi2GetIntegerStatus fmi2GetBooleanStatus fmi2GetStringStatus
""".split()

# TireRoad defaults (the variable table in src/components/tire_road.rs, from the thesis).
K_T = 160000.0
MU_0 = 1.0 / (2.0 * math.pi)


def fmu_params(with_fmi3=False):
    """The built FMUs as test parameters (with the FMI 3.0 ones, `fmi3-<Id>`, if `with_fmi3`);
    one failing entry when there are none."""
    if FMUS:
        fmi3 = [pytest.param(p, id=f"fmi3-{p.stem}") for p in FMUS3] if with_fmi3 else []
        return [pytest.param(p, id=p.stem) for p in FMUS] + fmi3
    return [pytest.param(None, id="no-fmus-built")]


def fmi_version(fmu):
    return "3.0" if Path(fmu).parent == FMU3_DIR else "2.0"


def require(path):
    assert path is not None and Path(path).exists(), f"{path or FMU_DIR / '*.fmu'} not found: {BUILD_HINT}"
    return str(path)


@pytest.fixture(scope="module")
def tire_road():
    return require(TIRE_ROAD)


def simulate(fmu, start_values, stop, h, output=("x_r", "xdot_r", "xddot_r", "f"), **kw):
    return simulate_fmu(
        fmu,
        fmi_type="CoSimulation",
        start_values=start_values,
        stop_time=stop,
        output_interval=h,
        output=list(output),
        **kw,
    )


# ----------------------------------------------------------------------------- validation


@pytest.mark.parametrize("fmu", fmu_params(with_fmi3=True))
def test_fmpy_validate_finds_no_problem(fmu):
    problems = validate_fmu(require(fmu))
    assert problems == [], "\n".join(problems)


@pytest.mark.parametrize("fmu", fmu_params(with_fmi3=True))
def test_fmutool_check_finds_no_error(fmu):
    exe = shutil.which("fmutool") or str(Path(sys.executable).with_name("fmutool"))
    run = subprocess.run([exe, "-input", require(fmu), "-check"], capture_output=True, text=True, timeout=120)
    out = run.stdout + run.stderr
    assert run.returncode == 0, out
    assert not re.search(r"^\s*(ERROR|CRITICAL)\b", out, re.MULTILINE), out
    counts = [int(n) for n in re.findall(r"(\d+)\s+(?:semantic\s+)?error\(s\)", out)]
    assert all(n == 0 for n in counts), out
    assert f"compliant with FMI-{fmi_version(fmu)}" in out and "No semantic error" in out, out


@pytest.mark.parametrize("fmu", fmu_params(with_fmi3=True))
def test_checked_in_model_description_is_the_packaged_one(fmu):
    path = Path(require(fmu))
    with zipfile.ZipFile(path) as z:
        packaged = z.read("modelDescription.xml")
    checked = ROOT / "modelDescription" / ("fmi3" if fmi_version(fmu) == "3.0" else "")
    checked_in = (checked / f"{path.stem}.xml").read_bytes()
    assert packaged == checked_in, f"{path.name}: rebuild with `cargo xtask fmus` and commit {checked}"


@pytest.mark.parametrize("fmu", fmu_params(with_fmi3=True))
def test_documentation_lists_every_variable(fmu):
    with zipfile.ZipFile(require(fmu)) as z:
        md = ET.fromstring(z.read("modelDescription.xml"))
        doc = z.read("documentation/index.html").decode()
    # <ScalarVariable> (2.0) or <Float64>, <Int32>, ... (3.0), `time` included.
    variables = list(md.find("ModelVariables"))
    assert variables
    assert md.get("fmiVersion") == fmi_version(fmu)
    assert f"FMI {fmi_version(fmu)} Co-Simulation FMU" in doc
    for sv in variables:
        name, causality = sv.get("name"), sv.get("causality", "local")
        row = re.search(rf"<tr><td><code>{re.escape(html.escape(name))}</code></td><td>([^<]*)</td>(.*?)</tr>", doc)
        assert row, f"documentation/index.html has no row for {name}"
        assert row.group(1) == causality, f"{name}: causality {row.group(1)} in the documentation, {causality} in the XML"
        assert sv.get("description") in html.unescape(row.group(2)), f"{name}: description missing"


def test_shared_library_exports_exactly_the_fmi2_functions():
    so = require(TIRE_ROAD_SO)
    nm = subprocess.run(["nm", "-D", "--defined-only", so], capture_output=True, text=True, check=True)
    names = {line.split()[-1] for line in nm.stdout.splitlines() if line.strip()}
    assert names == set(FMI2_FUNCTIONS), (
        f"missing: {sorted(set(FMI2_FUNCTIONS) - names)}; extra: {sorted(names - set(FMI2_FUNCTIONS))}"
    )
    assert len(FMI2_FUNCTIONS) == 44


# ----------------------------------------------------------------- road profiles vs formulas

def input_signal(fmu, t, **columns):
    """An FMPy input table with every input of `fmu` (FMPy's input derivatives need all of
    them; their names from its model description), zero where not given."""
    inputs = [v.name for v in read_model_description(fmu).modelVariables if v.causality == "input"]
    assert set(columns) <= set(inputs), f"{sorted(columns)}: not all inputs of {inputs}"
    return np.array(
        list(zip(t, *(columns.get(n, np.zeros_like(t)) for n in inputs))),
        dtype=[("time", float)] + [(n, float) for n in inputs],
    )



def test_flat_road_and_tire_force(tire_road):
    t = np.arange(0, 1.0001, 0.01)
    x_u = 0.01 * np.sin(2 * t)
    r = simulate(tire_road, {"road": 1, "k_t": 2.0e5}, 1.0, 0.01, input=input_signal(tire_road, t, x_u=x_u))
    assert np.all(r["x_r"] == 0) and np.all(r["xdot_r"] == 0)
    # f = k_t (x_u - x_r) (5.2); FMPy holds each input over the step that follows it.
    np.testing.assert_allclose(r["f"][1:], 2.0e5 * x_u[: len(r) - 1], rtol=0, atol=1e-9)


@pytest.mark.parametrize("delay", [0.0, 0.13])
def test_harmonic_road(tire_road, delay):
    X_1, f = 0.0186, 1.7
    r = simulate(tire_road, {"road": 2, "X_1": X_1, "f_exc": f, "delay": delay}, 3.0, 1e-3)
    w, s = 2 * math.pi * f, r["time"] - delay
    np.testing.assert_allclose(r["x_r"], X_1 * np.sin(w * s), rtol=0, atol=1e-14)
    np.testing.assert_allclose(r["xdot_r"], X_1 * w * np.cos(w * s), rtol=0, atol=1e-12)
    np.testing.assert_allclose(r["xddot_r"], -X_1 * w * w * np.sin(w * s), rtol=0, atol=1e-10)
    np.testing.assert_allclose(r["f"], -K_T * X_1 * np.sin(w * s), rtol=0, atol=1e-9)


def test_harmonic_log_sweep(tire_road):
    X_1, f0, f1, T = 0.01, 0.5, 4.0, 5.0
    r = simulate(tire_road, {"road": 2, "X_1": X_1, "f_exc": f0, "f_end": f1, "t_sweep": T}, 7.0, 1e-3)
    t = r["time"]
    # Instantaneous frequency f0 (f1/f0)^(t/T) integrated in closed form, then held at f1.
    k = f1 / f0
    phase = np.where(
        t <= T,
        2 * np.pi * f0 * T * (np.power(k, t / T) - 1) / np.log(k),
        2 * np.pi * f0 * T * (k - 1) / np.log(k) + 2 * np.pi * f1 * (t - T),
    )
    freq = np.where(t <= T, f0 * np.power(k, np.minimum(t, T) / T), f1)
    np.testing.assert_allclose(r["x_r"], X_1 * np.sin(phase), rtol=0, atol=1e-12)
    np.testing.assert_allclose(r["xdot_r"], X_1 * 2 * np.pi * freq * np.cos(phase), rtol=0, atol=1e-10)
    # The sweep really happened: zero crossings get denser.
    crossings = t[1:][np.diff(np.sign(r["x_r"])) != 0]
    assert np.diff(crossings)[-1] < 0.2 * np.diff(crossings)[0]


@pytest.mark.parametrize("delay", [0.0, 0.05])
def test_rounded_step_3_38(tire_road, delay):
    X_max, eta, omega_n = 0.025, 10.0, math.sqrt(4000.0 / 65.0)
    r = simulate(tire_road, {"road": 3, "delay": delay}, 0.2, 1e-3)
    s = r["time"] - delay
    a = eta * omega_n * np.maximum(s, 0)
    # (3.38), (3.39): x_1 = X_max (1 - e^(-eta w t)(1 + eta w t)), xdot_1 = X_max w eta e^(..) eta w t
    x = np.where(s >= 0, X_max * (1 - np.exp(-a) * (1 + a)), 0.0)
    v = np.where(s >= 0, X_max * omega_n * eta * np.exp(-a) * a, 0.0)
    np.testing.assert_allclose(r["x_r"], x, rtol=0, atol=1e-15)
    np.testing.assert_allclose(r["xdot_r"], v, rtol=0, atol=1e-13)
    assert np.all(r["x_r"][s < 0] == 0)


def test_half_round_bump_5_11_outside_the_fillet(tire_road):
    rad, u_0, v, r_f = 0.1016, -0.2524, 5.0, 0.01
    r = simulate(tire_road, {"road": 4, "v": v}, 0.12, 2e-4)
    u = u_0 + v * r["time"]
    u_c = math.sqrt(rad**2 + 2 * rad * r_f)  # fillet meets the ground
    u_t = rad * u_c / (rad + r_f)  # fillet meets the bump
    on_bump, on_ground = np.abs(u) <= u_t, np.abs(u) >= u_c
    assert on_bump.sum() > 100 and on_ground.sum() > 100
    # (5.10), (5.11): x = sqrt(r^2 - u^2), u = u_0 + v t.
    h = np.sqrt(rad**2 - u[on_bump] ** 2)
    np.testing.assert_allclose(r["x_r"][on_bump], h, rtol=0, atol=1e-14)
    np.testing.assert_allclose(r["xdot_r"][on_bump], -v * u[on_bump] / h, rtol=1e-12, atol=1e-12)
    assert np.all(r["x_r"][on_ground] == 0)
    # In the fillet the profile stays between ground and the bump's circle, continuous.
    fillet = ~on_bump & ~on_ground
    circle = np.sqrt(np.maximum(rad**2 - u[fillet] ** 2, 0))
    assert np.all(r["x_r"][fillet] >= 0) and np.all(r["x_r"][fillet] <= np.maximum(circle, r_f))


def spatial_psd(mu, S_0=252.8e-6, w_1=2.1, w_2=1.4):
    """(5.33), one-sided, m^3/cycle."""
    return S_0 * (mu / MU_0) ** np.where(mu <= MU_0, -w_1, -w_2)


def test_random_road_psd_5_33_5_34(tire_road):
    v, f_min, f_max, fs, T = 20.0, 0.5, 25.0, 200.0, 400.0
    r = simulate(tire_road, {"road": 5, "n_freq": 200, "seed": 3}, T, 1.0 / fs, output=("x_r",))
    x = r["x_r"]
    assert len(x) >= T * fs
    freqs, pxx = welch(x, fs=fs, nperseg=int(20 * fs), scaling="density")  # one-sided
    edges = [f_min * 2**k for k in range(int(math.log2(f_max / f_min)) + 1)] + [f_max]
    for lo, hi in zip(edges[:-1], edges[1:]):
        # (5.34): temporal PSD s(mu = f/v)/v, integrated numerically on a fine grid.
        grid = np.geomspace(lo, hi, 4001)
        expected = np.trapezoid(spatial_psd(grid / v) / v, grid)
        band = (freqs >= lo) & (freqs < hi)
        measured = np.sum(pxx[band]) * (freqs[1] - freqs[0])
        assert abs(measured / expected - 1) < 0.2, f"band {lo:.2f}-{hi:.2f} Hz: {measured:.3e} vs {expected:.3e}"
    grid = np.geomspace(f_min, f_max, 20001)
    total = np.trapezoid(spatial_psd(grid / v) / v, grid)
    assert abs(np.var(x) / total - 1) < 0.05
    # Outside [f_min, f_max] there is (almost) nothing.
    assert np.sum(pxx[freqs > 2 * f_max]) * (freqs[1] - freqs[0]) < 1e-3 * total


def test_random_road_delay_and_seed(tire_road):
    base = {"road": 5, "n_freq": 50, "seed": 5}
    a = simulate(tire_road, base, 2.0, 1e-2, output=("x_r",))["x_r"]
    b = simulate(tire_road, {**base, "delay": 0.3}, 2.0, 1e-2, output=("x_r",))["x_r"]
    c = simulate(tire_road, {**base, "seed": 6}, 2.0, 1e-2, output=("x_r",))["x_r"]
    np.testing.assert_allclose(b[30:], a[:-30], rtol=0, atol=1e-15)
    assert np.max(np.abs(c - a)) > 1e-3


def test_external_road_zero_order_hold(tire_road):
    h = 0.01
    t = np.arange(0, 2 + h / 2, h)
    x_in = 0.01 * np.sin(3 * t)
    r = simulate(tire_road, {"road": 6}, 2.0, h, input=input_signal(tire_road, t, x_r_in=x_in))
    # FMPy sets the input at the start of each step; the output after it is that value.
    np.testing.assert_array_equal(r["x_r"][1:], x_in[: len(r) - 1])
    np.testing.assert_allclose(r["f"], -K_T * r["x_r"], rtol=0, atol=1e-12)


def test_external_road_with_input_derivatives(tire_road):
    """fmi2SetRealInputDerivatives through FMPy's FMU2Slave (simulate_fmu's own
    set_input_derivatives works only for exactly 9 inputs in FMPy 0.3.32)."""
    md = read_model_description(tire_road)
    vrs = {v.name: v.valueReference for v in md.modelVariables}
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=extract(tire_road), modelIdentifier="TireRoad", instanceName="ext")
    fmu.instantiate()
    fmu.setInteger([vrs["road"]], [6])
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    h = 0.01
    t = np.arange(0, 1 + h / 2, h)
    x, v = 0.01 * np.sin(3 * t), 0.03 * np.cos(3 * t)
    out = []
    for k in range(len(t) - 1):
        fmu.setReal([vrs["x_r_in"], vrs["xdot_r_in"]], [x[k], v[k]])
        # Slopes of the piecewise-linear signal through the samples.
        fmu.setRealInputDerivatives(
            [vrs["x_r_in"], vrs["xdot_r_in"]], [1, 1], [(x[k + 1] - x[k]) / h, (v[k + 1] - v[k]) / h]
        )
        fmu.doStep(currentCommunicationPoint=t[k], communicationStepSize=h)
        out.append(fmu.getReal([vrs["x_r"], vrs["xdot_r"], vrs["xddot_r"]]))
        # The output time derivative of x_r is the input slope (exact for the external road).
        assert fmu.getRealOutputDerivatives([vrs["x_r"]], [1])[0] == pytest.approx((x[k + 1] - x[k]) / h, abs=1e-15)
    fmu.terminate()
    fmu.freeInstance()
    out = np.array(out)
    # Linear extrapolation over one step lands on the next sample.
    np.testing.assert_allclose(out[:, 0], x[1:], rtol=0, atol=1e-15)
    np.testing.assert_allclose(out[:, 1], v[1:], rtol=0, atol=1e-15)
    np.testing.assert_allclose(out[:, 2], np.diff(v) / h, rtol=1e-12, atol=1e-12)


# --------------------------------------------------------------------- lifecycle and tools


def rss_kib():
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1])
    raise AssertionError("no VmRSS in /proc/self/status")


def test_100_load_instantiate_free_cycles_do_not_grow_memory(tire_road, tmp_path):
    md = read_model_description(tire_road)
    unzipdir = extract(tire_road, unzipdir=str(tmp_path / "unzipped"))
    vrs = {v.name: v.valueReference for v in md.modelVariables}

    def cycle():
        fmu = FMU2Slave(
            guid=md.guid,
            unzipDirectory=unzipdir,
            modelIdentifier=md.coSimulation.modelIdentifier,
            instanceName="cycle",
        )
        fmu.instantiate()
        # 5000 sinusoids: 200 kB per instance, so a leaked instance shows up in RSS.
        fmu.setInteger([vrs["road"], vrs["n_freq"]], [5, 5000])
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
        fmu.exitInitializationMode()
        for i in range(5):
            fmu.doStep(currentCommunicationPoint=i * 1e-3, communicationStepSize=1e-3)
        x = fmu.getReal([vrs["x_r"]])[0]
        fmu.terminate()
        fmu.freeInstance()  # fmi2FreeInstance and unloading the shared library
        assert math.isfinite(x)

    for _ in range(10):
        cycle()
    before = rss_kib()
    for _ in range(100):
        cycle()
    grown = rss_kib() - before
    assert grown < 3 * 1024, f"RSS grew by {grown} KiB over 100 cycles"


def cosim_execution(fmu, h_ns):
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimSlave import CosimLocalSlave

    log_output_level(CosimLogLevel.WARNING)
    execution = CosimExecution.from_step_size(step_size=h_ns)
    index = execution.add_local_slave(local_slave=CosimLocalSlave(fmu_path=fmu, instance_name="tire"))
    assert index >= 0, "libcosim could not load the FMU"
    return execution, index


def cosim_series(execution, index, vr, steps):
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimObserver import CosimObserver

    observer = CosimObserver.create_time_series()
    assert execution.add_observer(observer)
    assert observer.start_time_series(index, vr, CosimVariableType.REAL)
    return observer


def test_libcosim_loads_and_runs_tire_road(tire_road):
    vrs = {v.name: v.valueReference for v in read_model_description(tire_road).modelVariables}
    h_ns, steps, k_t, x_u = 1_000_000, 200, 2.0e5, 0.01
    execution, index = cosim_execution(tire_road, h_ns)
    names = {v.name.decode() for v in execution.slave_variables(index)}
    assert {"x_u", "f", "x_r", "k_t"} <= names
    assert execution.real_initial_value(index, vrs["k_t"], k_t)
    assert execution.real_initial_value(index, vrs["x_u"], x_u)
    observer = cosim_series(execution, index, vrs["f"], steps)
    assert execution.simulate_until(target_time=steps * h_ns)
    times, _, f = observer.time_series_real_samples(index, vrs["f"], from_step=1, sample_count=steps)
    assert len(f) >= steps - 1 and times[-1] == steps * h_ns
    np.testing.assert_allclose(f, k_t * x_u, rtol=1e-15)  # (5.2) on the flat road


def test_libcosim_harmonic_road_matches_the_formula(tire_road):
    vrs = {v.name: v.valueReference for v in read_model_description(tire_road).modelVariables}
    X_1, f, h_ns, steps = 0.02, 2.0, 1_000_000, 500
    execution, index = cosim_execution(tire_road, h_ns)
    assert execution.integer_initial_value(index, vrs["road"], 2), "libcosim cannot set road"
    assert execution.real_initial_value(index, vrs["X_1"], X_1)
    assert execution.real_initial_value(index, vrs["f_exc"], f)
    observer = cosim_series(execution, index, vrs["x_r"], steps)
    assert execution.simulate_until(target_time=steps * h_ns)
    times, _, x_r = observer.time_series_real_samples(index, vrs["x_r"], from_step=1, sample_count=steps)
    assert len(x_r) >= steps - 1
    t = np.array(times) * 1e-9
    np.testing.assert_allclose(x_r, X_1 * np.sin(2 * np.pi * f * t), rtol=0, atol=1e-12)


def test_cosim_master_matches_fmpy_on_a_bump_run(tire_road, tmp_path):
    assert COSIM.exists(), (
        f"{COSIM} not found: build the bundled master with `cargo build --release -p cosim` (tools/test.sh sets COSIM to the dev-profile build of cargo test) "
        "(its `run` subcommand is the contract this test checks)"
    )
    params = {"road": 4, "v": 5.0, "c_t": 200.0}
    stop, h, record = 0.1, 1e-4, ["x_r", "xdot_r", "f"]
    out = tmp_path / "out.csv"
    cmd = [str(COSIM), "run", tire_road]
    for k, v in params.items():
        cmd += ["--set", f"{k}={v}"]
    cmd += ["--stop", str(stop), "--step", str(h), "--out", str(out), "--record", ",".join(record)]
    run = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stdout + run.stderr
    csv = np.genfromtxt(out, delimiter=",", names=True, deletechars="")
    ref = simulate(tire_road, params, stop, h, output=record)
    cols = csv.dtype.names
    for name in record:
        assert f"TireRoad.{name}" in cols, f"column TireRoad.{name} missing in {cols}"
    # Compare at the communication points both recorded.
    key = lambda t: np.round(np.asarray(t) / h).astype(np.int64)
    common, i, j = np.intersect1d(key(csv["time"]), key(ref["time"]), return_indices=True)
    assert len(common) >= 0.99 * round(stop / h), f"only {len(common)} common time points"
    # cosim computes communication times as t0 + i h, FMPy accumulates them: on the bump's
    # fillet (|xddot_r| ~ v^2 / r_f = 2500 m/s2) a 1e-16 s difference in t shows at 1e-12.
    np.testing.assert_allclose(csv["time"][i], ref["time"][j], rtol=0, atol=1e-15)
    for name in record:
        np.testing.assert_allclose(csv[f"TireRoad.{name}"][i], ref[name][j], rtol=1e-9, atol=1e-12)
