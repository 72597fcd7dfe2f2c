"""The four body FMUs through FMPy's simulate_fmu, against analytic solutions (SdofBody base
step, QuarterCarBody Newton's law at t = 0) and bad parameters. Needs `cargo xtask fmus`."""

import numpy as np
import pytest
from fmpy import simulate_fmu

from target_paths import FMU_DIR as FMUS


def fmu(name):
    path = FMUS / f"{name}.fmu"
    if not path.exists():
        pytest.skip(f"{path} not built (run cargo xtask fmus)")
    return str(path)


def test_sdof_base_step_is_the_analytic_free_vibration():
    # Base step x_1 = X held from t = 0, no damping: x(t) = X (1 - cos(omega_n t)).
    X, m, k = 0.02, 65.0, 4000.0
    r = simulate_fmu(fmu("SdofBody"), start_values={"x_1": X}, stop_time=2.0,
                     step_size=1e-3, output_interval=1e-3, output=["x", "z", "zdot"])
    omega_n = np.sqrt(k / m)
    t = r["time"]
    np.testing.assert_allclose(r["x"], X * (1 - np.cos(omega_n * t)), rtol=0, atol=1e-12)
    np.testing.assert_allclose(r["z"], -X * np.cos(omega_n * t), rtol=0, atol=1e-12)


def test_quarter_car_newton_at_t0():
    r = simulate_fmu(fmu("QuarterCarBody"), start_values={"f_s": 120.0, "f_t": -300.0},
                     stop_time=0.01, step_size=1e-3, output=["xddot_s", "xddot_u", "x_s"])
    assert r["xddot_s"][0] == pytest.approx(-120.0 / 240.0, rel=1e-14)
    assert r["xddot_u"][0] == pytest.approx(420.0 / 36.0, rel=1e-14)
    assert r["x_s"][0] == 0.0


# Outside a declared bound (a mass below its min): refused by the set call; a relation
# between parameters (the strut track): refused at initialization.
@pytest.mark.parametrize("name, start, named, function", [
    ("SdofBody", {"m": -65.0}, "m = -65", "fmi2SetReal"),
    ("QuarterCarBody", {"m_u": 0.0}, "m_u = 0", "fmi2SetReal"),
    ("PitchPlaneBody", {"I_s": -1.0}, "I_s = -1", "fmi2SetReal"),
    ("RollPlaneBody", {"l_l": -0.6}, "l_l + l_r", "fmi2ExitInitializationMode"),
])
def test_bad_parameter_is_an_error_naming_it(name, start, named, function, capsys):
    # FMPy's default logger prints to stdout; a custom `logger=` is unsafe with FMPy 0.3.32,
    # whose native logger proxy keeps a global callback that outlives it.
    with pytest.raises(Exception, match=function):
        simulate_fmu(fmu(name), start_values=start, stop_time=0.1, step_size=1e-3)
    out = capsys.readouterr().out
    assert any(named in m for m in out.splitlines() if m.startswith("[ERROR]")), out


def test_roll_plane_pure_moment_no_bounce():
    r = simulate_fmu(fmu("RollPlaneBody"), start_values={"f_l": 200.0, "f_r": -200.0},
                     stop_time=1.0, step_size=1e-3, output=["x_s", "x_u", "phi_s"])
    assert np.all(r["x_s"] == 0.0) and np.all(r["x_u"] == 0.0)
    assert r["phi_s"][-1] > 1e-3
