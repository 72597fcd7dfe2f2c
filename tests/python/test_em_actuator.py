"""EmActuator FMU through FMPy: the armature equation (2.7) of the thesis against its closed
form, and bad parameters. Needs `cargo xtask fmus` first (target/fmus/EmActuator.fmu)."""


import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Slave
from target_paths import FMU_DIR

FMU = FMU_DIR / "EmActuator.fmu"
R, L = 2.0, 0.05


@pytest.fixture(scope="module")
def fmu():
    assert FMU.is_file(), f"{FMU} missing: run `cargo xtask fmus` first"
    return str(FMU)


STATUS = {"[OK]": 0, "[WARNING]": 1, "[DISCARD]": 2, "[ERROR]": 3, "[FATAL]": 4}


def messages(out):
    """(status, text) of the lines FMPy's default logger printed. A custom `logger=` is unsafe
    with FMPy 0.3.32: its native logger proxy keeps a global callback that outlives it."""
    log = []
    for line in out.splitlines():
        tag, _, text = line.partition(" ")
        if tag in STATUS:
            log.append((STATUS[tag], text))
    return log


def test_voltage_step_matches_the_exponential(fmu):
    volts, t_step = 12.0, 0.1
    signal = np.array(
        [(0.0, 0.0), (t_step, 0.0), (t_step, volts), (0.5, volts)],
        dtype=[("time", np.float64), ("v_in", np.float64)],
    )
    result = simulate_fmu(
        fmu,
        stop_time=0.5,
        output_interval=1e-3,
        start_values={"R": R, "L": L, "K_a": 50.0},
        input=signal,
        output=["i_a", "f", "v"],
    )
    t = result["time"]
    exact = np.where(t < t_step - 1e-12, 0.0, volts / R * -np.expm1(-(t - t_step) * R / L))
    assert np.max(np.abs(result["i_a"] - exact)) < 1e-9 * volts / R
    np.testing.assert_allclose(result["f"], 50.0 * result["i_a"], rtol=1e-15)
    assert result["v"][-1] == volts


def test_ramp_with_input_derivatives_is_exact(fmu, tmp_path):
    # v_in = a t; L di/dt + R i = a t gives i = (a/R)(t - tau (1 - exp(-t/tau))), tau = L/R.
    # Driven through FMU2Slave: simulate_fmu(set_input_derivatives=True) of FMPy 0.3.32 sizes
    # its derivative buffer for 9 inputs and fails for any other number.
    a, tau = 30.0, L / R
    md = read_model_description(fmu)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    unzipdir = extract(fmu, unzipdir=tmp_path)
    for h in (1e-3, 0.05):
        slave = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir, modelIdentifier="EmActuator",
                          instanceName="ramp")
        slave.instantiate()
        slave.setupExperiment(startTime=0.0)
        slave.setReal([vr["R"], vr["L"]], [R, L])
        slave.enterInitializationMode()
        slave.exitInitializationMode()
        t, worst = 0.0, 0.0
        for _ in range(round(0.5 / h)):
            slave.setReal([vr["v_in"]], [a * t])
            slave.setRealInputDerivatives([vr["v_in"]], [1], [a])
            slave.doStep(currentCommunicationPoint=t, communicationStepSize=h)
            t += h
            i_a = slave.getReal([vr["i_a"]])[0]
            worst = max(worst, abs(i_a - a / R * (t + tau * np.expm1(-t / tau))))
        slave.terminate()
        slave.freeInstance()
        assert worst < 1e-11 * a / R, (h, worst)


def test_bad_resistance_is_an_error_naming_it(fmu, capsys):
    with pytest.raises(Exception):
        simulate_fmu(fmu, stop_time=0.1, start_values={"R": 0.0})
    log = messages(capsys.readouterr().out)
    assert any(status == 3 and "R = 0" in text for status, text in log), log


def test_unstable_design_warns_at_initialization(fmu, capsys):
    # nu_x + nu_z = (k_1 + k_4) K_a / (R k) = -1.2 < -1 violates (2.22) on the 65 kg, 4000 N/m plant.
    simulate_fmu(
        fmu,
        stop_time=0.01,
        start_values={"control_mode": 2, "k_4": -68.0, "m_plant": 65.0, "k_plant": 4000.0},
        debug_logging=True,
    )
    log = messages(capsys.readouterr().out)
    assert any(status == 1 and "Routh-Hurwitz" in text for status, text in log), log
