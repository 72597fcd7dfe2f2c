"""HydroPneumaticSuspension.fmu under FMPy: static equilibrium and small-deflection
stiffness against the thesis formulas written out here ((6.13)-(6.16), (6.30)-(6.39), the
gas law on absolute pressure), validation, error handling.

Needs `cargo xtask fmus` first (target/fmus/HydroPneumaticSuspension.fmu). The model starts
in the settled state of its initial inputs, so start values of z_l, z_r are held deflections.
"""
import pathlib
import subprocess
import sys

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

from target_paths import FMU_DIR, ROOT

FMU = FMU_DIR / "HydroPneumaticSuspension.fmu"
W, A_c, A_r, p_a, V_a, p_at, gam = 1460 * 9.81 / 2, 9.5e-3, 5.0e-3, 12e5, 1.5e-3, 101300.0, 1.4
OUT = ["f_l", "f_r", "p_2l", "p_3l", "X_stl", "p_0l", "V_0l"]


def run(model, stop=0.05, **start):
    return simulate_fmu(str(FMU), start_values={"suspension_model": model, **start}, stop_time=stop,
                        output_interval=1e-3, output=OUT)


@pytest.fixture(scope="module", autouse=True)
def built():
    assert FMU.is_file(), f"{FMU} missing: run `cargo xtask fmus`"


def test_fmpy_validation_and_fmutool_check():
    assert validate_fmu(str(FMU)) == []
    md = read_model_description(str(FMU))
    (var,) = [v for v in md.modelVariables if v.name == "suspension_model"]
    assert (var.type, var.min, var.max) == ("Integer", "1", "5")
    fmutool = pathlib.Path(sys.executable).parent / "fmutool"
    out = subprocess.run([str(fmutool), "-input", str(FMU), "-check"], capture_output=True, text=True)
    assert out.returncode == 0 and "No semantic error" in out.stdout + out.stderr, out.stdout + out.stderr


@pytest.mark.parametrize("model", [1, 2, 3, 4, 5])
def test_zero_inputs_give_zero_forces_and_the_static_equilibrium(model):
    r = run(model)
    assert np.all(np.abs(r["f_l"]) < 1e-9) and np.all(np.abs(r["f_r"]) < 1e-9)
    if model == 1:   # (6.13)-(6.16): p_0 = W / A_c, below p_a (warned, followed)
        p_0 = W / A_c
        X = lambda V: (V_a - V) / A_c
    else:            # (6.30)-(6.39), symmetric: p_0 (A_c - (A_c - A_r)) = W
        p_0 = W / A_r
        X = lambda V: (V_a - V) / A_r
    V_0 = V_a * ((p_a + p_at) / (p_0 + p_at)) ** (1 / gam)
    assert r["p_0l"][0] == pytest.approx(p_0, rel=1e-12)
    assert r["V_0l"][0] == pytest.approx(V_0, rel=1e-12)
    assert r["X_stl"][0] == pytest.approx(X(V_0), rel=1e-9)


def stiffness(model, dir_l, dir_r, d=1e-4):
    f = [run(model, stop=0.01, z_l=s * d * dir_l, z_r=s * d * dir_r)["f_r"][-1] for s in (1, -1)]
    return (f[0] - f[1]) / (2 * d)


def test_independent_strut_stiffness_is_gamma_p_0_A_c2_over_V_0():
    p = W / A_c + p_at
    V_0 = V_a * ((p_a + p_at) / p) ** (1 / gam)
    k = gam * p * A_c ** 2 / V_0
    assert stiffness(1, 1, 1) == pytest.approx(k, rel=1e-5)
    assert stiffness(1, -1, 1) == pytest.approx(k, rel=1e-5)


@pytest.mark.parametrize("model", [2, 3, 5])
def test_interconnected_roll_stiffness_is_7_84_times_bounce(model):
    p = W / A_r + p_at
    V_0 = V_a * ((p_a + p_at) / p) ** (1 / gam)
    bounce, roll = stiffness(model, 1, 1), stiffness(model, -1, 1)
    rel = 1e-5 if model != 5 else 2e-2   # 5: fluid compliance in series with the gas
    assert bounce == pytest.approx(gam * p * A_r ** 2 / V_0, rel=rel)
    assert roll == pytest.approx(gam * p * (2 * A_c - A_r) ** 2 / V_0, rel=rel)


@pytest.mark.parametrize("name,value", [("A_cl", 0.0), ("D", 0.0), ("mu", -1.0), ("V_ar", 0.0)])
def test_bad_parameters_are_refused(name, value):
    with pytest.raises(Exception):
        run(2, **{name: value})
