"""TunableDamper.fmu under FMPy: the chapter-3 damper forces, energies and static
equilibrium of H. Su (1990) against formulas written out here, independently of the Rust
code, plus error handling and rollback through FMPy's own FMI 2.0 bindings; the chapter-4
variants 5, 6 (defaults: Tables 4.1, 4.2) under FMPy's FMU2Slave with input derivatives.

Needs `cargo xtask fmus` first (target/fmus/TunableDamper.fmu).
"""

import pathlib
import subprocess
import sys

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Slave
from fmpy.validation import validate_fmu
from scipy.optimize import brentq

from target_paths import FMU_DIR, ROOT

FMU = FMU_DIR / "TunableDamper.fmu"

# Table 3.1 (thesis line 1336), SI.
T31 = dict(m=65.0, k=4000.0, rho=797.0, A_p=2.03e-3, A_r=1.27e-4, C_d1=0.7, C_d2=0.7,
           a_1=1.35e-5, a_2=1.35e-5, n=4, gamma=1.4, p_a=15e5, V_a=2.8e-4, p_at=101300.0,
           X_1=0.05, g=9.81, epsilon=0.3)
P = T31
# The FMU defaults are Tables 4.1/4.2; the chapter-3 checks set Table 3.1.
START31 = {k: v for k, v in T31.items() if k not in ("X_1", "epsilon", "n", "gamma", "p_at", "g", "p_a")}
C = 0.5 * P["rho"] * (P["A_p"] / (P["n"] * P["C_d1"]) ** 2 * (P["A_p"] / P["a_1"]) ** 2
                      + P["A_r"] / P["C_d2"] ** 2 * (P["A_r"] / P["a_2"]) ** 2)          # (3.26)
RATIO = (P["C_d1"] * P["n"] * P["a_1"] * P["A_r"] / (P["C_d2"] * P["a_2"] * P["A_p"])) ** 2  # (3.28)
ALPHA = P["A_p"] + RATIO * P["A_r"]                                                       # (3.29)
P12_0 = P["k"] * P["X_1"] / ALPHA                                                         # (3.36)
F_0 = ALPHA * P12_0


def static_equilibrium(p_at=P["p_at"]):
    """(3.5)-(3.7) with the gauge rod force (p_0 - p_at) A_r, solved by bracketing."""
    def residual(V):
        return (P["k"] * (P["V_a"] - V) / P["A_r"]
                + (P["p_a"] * (P["V_a"] / V) ** P["gamma"] - p_at) * P["A_r"] - P["m"] * P["g"])
    V_0 = brentq(residual, 1e-3 * P["V_a"], 10 * P["V_a"], xtol=1e-20, rtol=1e-15)
    return (P["V_a"] - V_0) / P["A_r"], P["p_a"] * (P["V_a"] / V_0) ** P["gamma"], V_0


def harmonic(Z, omega, cycles=1, n=4000):
    """Input signals z, zdot (and xdot = 0) of z = Z sin(omega t), on the output grid."""
    t = np.linspace(0.0, cycles * 2 * np.pi / omega, cycles * n + 1)
    sig = np.zeros(len(t), dtype=[("time", float), ("z", float), ("zdot", float), ("xdot", float)])
    sig["time"], sig["z"], sig["zdot"] = t, Z * np.sin(omega * t), Z * omega * np.cos(omega * t)
    return sig


def simulate(sig, model, **kw):
    """Simulate under the input signals `sig` and return the outputs aligned with them.

    FMPy holds each input over a step and records after it (its input derivatives cannot be
    used: FMPy 0.3.32 sizes their buffer for 9 inputs), so the value recorded at t_{i+1} is the
    algebraic output at the inputs of t_i. The returned arrays are shifted back one sample; the
    last sample, at the end of a full period, is the first one again."""
    t = sig["time"]
    r = simulate_fmu(str(FMU), start_values={"damper_model": model, **START31, **kw.pop("start", {})},
                     input=sig, stop_time=t[-1], output_interval=t[1] - t[0],
                     output=["f", "f_d", "f_a", "p_1", "p_2", "p_3", "p_12", "y_c", "a_e"], **kw)
    assert np.allclose(r["time"], t, rtol=0, atol=1e-9)
    return {k: np.append(r[k][1:], r[k][0]) for k in r.dtype.names if k != "time"}


def trapezoid(y, t):
    return float(np.sum(0.5 * (y[1:] + y[:-1]) * np.diff(t)))


@pytest.fixture(scope="module", autouse=True)
def built():
    assert FMU.is_file(), f"{FMU} missing: run `cargo xtask fmus`"


def test_fmpy_validation_and_fmutool_check():
    assert validate_fmu(str(FMU)) == []
    md = read_model_description(str(FMU))
    assert md.coSimulation.modelIdentifier == "TunableDamper"
    # Enumerations are Integer variables with min/max (libcosim ignores Enumerations).
    (var,) = [v for v in md.modelVariables if v.name == "damper_model"]
    assert (var.type, var.min, var.max) == ("Integer", "1", "6")
    for item in ["1 = fixed_orifice", "2 = ideal_pressure_limited", "3 = on_off_I", "4 = on_off_II",
                 "5 = higher_order_tunable", "6 = higher_order_fixed_orifice"]:
        assert item in var.description
    fmutool = pathlib.Path(sys.executable).parent / "fmutool"
    out = subprocess.run([str(fmutool), "-input", str(FMU), "-check"], capture_output=True, text=True)
    assert out.returncode == 0, out.stdout + out.stderr
    assert "No semantic error" in out.stdout + out.stderr


@pytest.mark.parametrize("model,omega", [(1, 4.0), (1, 20.0), (2, 4.0), (2, 20.0)])
def test_forces_and_energy_per_cycle_under_harmonic_motion(model, omega):
    Z = 0.05
    sig = harmonic(Z, omega)
    r = simulate(sig, model)
    t, z, zdot = sig["time"], sig["z"], sig["zdot"]
    X_st, p_0, V_0 = static_equilibrium()
    fixed = C * np.abs(zdot) * zdot                                        # (3.23)
    expected = fixed if model == 1 else np.clip(fixed, -F_0, F_0)          # (3.31)
    assert np.allclose(r["f_d"], expected, rtol=1e-9, atol=1e-9)
    gas = (p_0 - p_0 * (V_0 / (V_0 + P["A_r"] * z)) ** P["gamma"]) * P["A_r"]  # (3.24)
    assert np.allclose(r["f_a"], gas, rtol=1e-9, atol=1e-9)
    assert np.allclose(r["f"], r["f_d"] + r["f_a"], rtol=1e-12, atol=1e-9)
    moving = np.abs(r["p_12"]) > 1.0
    assert np.allclose((r["p_3"] - r["p_2"])[moving] / r["p_12"][moving], RATIO, rtol=1e-7)  # (3.28)
    assert np.all(r["y_c"] == 0) and np.all(r["a_e"] == 0)
    # Energy dissipated per cycle from the FMU's f_d trace.
    E_d = trapezoid(r["f_d"] * zdot, t)
    if C * (Z * omega) ** 2 <= F_0 or model == 1:
        closed = 8 / 3 * C * omega ** 2 * Z ** 3                           # (5.16)
    else:
        cos0 = np.sqrt(1 - F_0 / (C * (Z * omega) ** 2))                    # (5.21)
        closed = 4 * (C * Z ** 3 * omega ** 2 * (2 / 3 - cos0 + cos0 ** 3 / 3) + F_0 * Z * cos0)  # (5.20)
    assert E_d == pytest.approx(closed, rel=1e-5)
    # (5.22), corrected prefactor 4/(pi omega Z^2): continuous at the onset of limiting.
    c_eq = E_d / (np.pi * omega * Z ** 2)
    if model == 1:
        assert c_eq == pytest.approx(8 * C * omega * Z / (3 * np.pi), rel=1e-5)  # (5.17)
    # Energy processed by the gas spring, (5.26)-(5.27), gamma != 1.
    E_k = trapezoid(np.abs(r["f_a"] * zdot), t)
    rr, s = P["A_r"] * Z / V_0, 1 - P["gamma"]
    closed_k = -2 * p_0 * V_0 * (((1 + rr) ** s - 1) / s + ((1 - rr) ** s - 1) / s)
    assert E_k == pytest.approx(closed_k, rel=1e-5)


@pytest.mark.parametrize("model", [1, 2, 3, 4])
def test_rest_gives_zero_force_and_static_equilibrium_3_5_to_3_7(model):
    for p_at in [101300.0, 0.0]:
        sig = harmonic(0.0, 1.0, n=10)
        fmu_res = simulate_fmu(str(FMU), start_values={"damper_model": model, "p_at": p_at, **START31},
                               input=sig, stop_time=sig["time"][-1], output_interval=0.1,
                               output=["f", "f_d", "f_a", "X_st", "p_0", "V_0"])
        assert np.all(fmu_res["f"] == 0) and np.all(fmu_res["f_d"] == 0) and np.all(fmu_res["f_a"] == 0)
        X_st, p_0, V_0 = (fmu_res[k][0] for k in ("X_st", "p_0", "V_0"))
        assert P["k"] * X_st + (p_0 - p_at) * P["A_r"] == pytest.approx(P["m"] * P["g"], rel=1e-12)
        assert p_0 == pytest.approx(P["p_a"] * (P["V_a"] / V_0) ** P["gamma"], rel=1e-12)
        assert X_st == pytest.approx((P["V_a"] - V_0) / P["A_r"], rel=1e-12)
        assert (X_st, p_0, V_0) == pytest.approx(static_equilibrium(p_at), rel=1e-10)


def test_on_off_schemes_3_25_and_3_27():
    Z, omega = 0.05, 9.0
    sig = harmonic(Z, omega)
    z, zdot = sig["z"], sig["zdot"]
    sig["xdot"] = 0.3 * np.sin(omega * sig["time"] + 1.0)  # an absolute velocity, periodic like z
    full = C * np.abs(zdot) * zdot
    r1 = simulate(sig, 3)
    assert np.allclose(r1["f_d"], np.where(z * zdot > 0, P["epsilon"] * full, full), rtol=1e-9, atol=1e-9)
    r2 = simulate(sig, 4)
    assert np.allclose(r2["f_d"], np.where(sig["xdot"] * zdot < 0, P["epsilon"] * full, full),
                       rtol=1e-9, atol=1e-9)


# Messages are read from FMPy's default logger on stdout: a custom `logger=` is unsafe with
# FMPy 0.3.32, whose native logger proxy keeps one global callback that outlives it.
def slave(model, start=None, tolerance=None):
    """An initialized FMU2Slave of variant `model` and its value references."""
    from fmpy import extract
    md = read_model_description(str(FMU))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=extract(str(FMU)),
                    modelIdentifier=md.coSimulation.modelIdentifier, instanceName="d")
    fmu.instantiate()
    fmu.setupExperiment(tolerance=tolerance, startTime=0.0)
    fmu.enterInitializationMode()
    fmu.setInteger([vr["damper_model"]], [model])
    for k, v in (start or {}).items():
        fmu.setReal([vr[k]], [v])
    fmu.exitInitializationMode()
    return fmu, vr


def drive(fmu, vr, Z, w, cycles, n):
    """z = Z sin(w t) with input derivatives; (z, zdot, f) at the step ends of the last cycle."""
    h = 2 * np.pi / w / n
    u = [vr["z"], vr["zdot"]]
    zs, zds, fs = [], [], []
    for i in range(cycles * n):
        t = i * h
        s, c = np.sin(w * t), np.cos(w * t)
        fmu.setReal(u, [Z * s, Z * w * c])
        fmu.setRealInputDerivatives(u, [1, 1], [Z * w * c, -Z * w * w * s])
        fmu.doStep(t, h)
        if i >= (cycles - 1) * n:
            zs.append(Z * np.sin(w * (t + h)))
            zds.append(Z * w * np.cos(w * (t + h)))
            fs.append(fmu.getReal([vr["f"]])[0])
    return np.array(zs), np.array(zds), np.array(fs)


# Table 4.1 system.
W_N = np.sqrt(18730.0 / 365.0)


def test_higher_order_at_rest_and_closed_valves_approach_the_fixed_orifice():
    # Variant 6 with a 100 x stiffer fluid against the fixed-orifice law (3.22)-(3.24) for
    # Table 4.1, written out here: f = C |zdot| zdot + (p_0 - p_3) A_r.
    rho, A_p, A_r, C_d, a_1, a_2, n = 797.0, 2.5e-3, 3.14e-4, 0.7, 3.14e-6, 6.28e-6, 4
    C = 0.5 * rho * (A_p / (n * C_d) ** 2 * (A_p / a_1) ** 2 + A_r / C_d ** 2 * (A_r / a_2) ** 2)
    fmu, vr = slave(6, {"beta_e1": 6.9e10, "beta_e2": 6.9e10}, tolerance=1e-5)
    p_0, V_0 = fmu.getReal([vr["p_0"], vr["V_0"]])
    assert fmu.getReal([vr["f"], vr["p_1"]]) == [0.0, p_0]
    w, Z = 0.5 * W_N, 0.05
    z, zdot, f = drive(fmu, vr, Z, w, 2, 200)
    ideal = C * np.abs(zdot) * zdot + (p_0 - p_0 * (V_0 / (V_0 + A_r * z)) ** 1.4) * A_r
    assert np.max(np.abs(f - ideal)) < 0.01 * np.max(np.abs(ideal))
    fmu.terminate()
    fmu.freeInstance()


def test_energy_per_cycle_falls_with_bulk_modulus_at_high_frequency():
    # Fig. 4.8 trend (omega/omega_n = 5): loop area of f over z for beta_e, beta_e/16.
    energy = []
    for div in [1.0, 16.0]:
        fmu, vr = slave(5, {"beta_e1": 6.9e8 / div, "beta_e2": 6.9e8 / div})
        z, _, f = drive(fmu, vr, 0.05, 5 * W_N, 2, 200)
        energy.append(float(np.sum(0.5 * (f + np.roll(f, -1)) * (np.roll(z, -1) - z))))
        fmu.terminate()
        fmu.freeInstance()
    assert 0 < energy[1] < energy[0], energy


def test_higher_order_gas_collapse_fails_naming_the_cause_and_rolls_back(capsys):
    fmu, vr = slave(5, {"V_a": 2e-5, "beta_e1": 6.9e12, "beta_e2": 6.9e12})
    h, t = 1e-3, 0.0
    state = fmu.getFMUState()
    good = fmu.getReal([vr["f"]])
    with pytest.raises(Exception):
        while t < 2.0:
            fmu.freeFMUState(state)
            state, good = fmu.getFMUState(), fmu.getReal([vr["f"]])
            fmu.setReal([vr["z"], vr["zdot"]], [-0.5 * t, -0.5])
            fmu.setRealInputDerivatives([vr["z"]], [1], [-0.5])
            fmu.doStep(t, h)
            t += h
    out = capsys.readouterr().out
    assert "gas volume collapsed" in out and "V_3" in out and f"step from t = {t:g}"[:16] in out, out[-500:]
    fmu.setFMUState(state)
    assert fmu.getReal([vr["f"]]) == good
    fmu.setReal([vr["zdot"]], [0.0])
    fmu.setRealInputDerivatives([vr["z"]], [1], [0.0])
    fmu.doStep(t, h)
    fmu.freeFMUState(state)
    fmu.terminate()
    fmu.freeInstance()


def test_bad_input_and_parameters_fail_naming_the_cause(capsys):
    # The gas volume collapses at z = -V_0/A_r, about -2.09 m: a ramp to -2.5 m.
    sig = harmonic(0.0, 1.0, n=100)
    sig["z"] = -2.5 * sig["time"] / sig["time"][-1]
    with pytest.raises(Exception):
        simulate(sig, 1)
    (line,) = [m for m in capsys.readouterr().out.splitlines() if "collapsed" in m]
    first_bad = sig["time"][np.argmax(sig["z"] <= -static_equilibrium()[2] / P["A_r"])]
    # The inputs set at first_bad collapse the gas: the step starting there fails.
    t_msg = float(line.split("step from t = ")[1].split(" to ")[0])
    assert t_msg == pytest.approx(first_bad, rel=1e-12), line
    assert "inputs z = -2.1 m" in line and "V_3" in line, line
    # Outside the bounds the model description declares: refused when FMPy sets the start
    # value, naming the variable and the declared range.
    md = read_model_description(str(FMU))
    bounds = {v.name: (v.min, v.max) for v in md.modelVariables}
    for name, value in [("nu", 0.0), ("A_p", 0.0), ("V_a", -1e-4), ("a_1", 0.0)]:
        assert bounds[name][0] is not None and float(bounds[name][0]) > value, (name, bounds[name])
        with pytest.raises(Exception):
            simulate(harmonic(0.01, 5.0, n=10), 2, start={name: value})
        out = capsys.readouterr().out
        assert f"{name} = " in out and "declared range" in out, (name, out)


def test_failed_step_rolls_back_with_set_fmu_state():
    md = read_model_description(str(FMU))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    from fmpy import extract
    unzipdir = extract(str(FMU))
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir,
                    modelIdentifier=md.coSimulation.modelIdentifier, instanceName="d")
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.setInteger([vr["damper_model"]], [1])
    for k, v in START31.items():
        fmu.setReal([vr[k]], [v])
    fmu.exitInitializationMode()
    fmu.setReal([vr["z"], vr["zdot"]], [0.03, 0.2])
    fmu.doStep(0.0, 0.01)
    outs = [vr[k] for k in ("f", "f_d", "f_a", "p_3")]
    good = fmu.getReal(outs)
    state = fmu.getFMUState()
    fmu.setReal([vr["z"]], [-2.2])
    with pytest.raises(Exception):
        fmu.doStep(0.01, 0.01)
    fmu.setFMUState(state)
    assert fmu.getReal(outs) == good
    fmu.doStep(0.01, 0.01)
    fmu.setReal([vr["z"], vr["zdot"]], [0.0, 0.0])
    fmu.doStep(0.02, 0.01)
    assert fmu.getReal(outs) == [0.0, 0.0, 0.0, pytest.approx(static_equilibrium()[1], rel=1e-10)]
    fmu.freeFMUState(state)
    fmu.terminate()
    fmu.freeInstance()
