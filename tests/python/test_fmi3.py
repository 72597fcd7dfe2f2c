"""The FMI 3.0 FMUs (`target/fmus/fmi3/*.fmu`) against independent tools and against the FMI
2.0 FMUs built from the same models.

Run from the repository root after `cargo xtask fmus`. `fmpy validate` and `fmutool -check` of
the 3.0 FMUs are in test_fmus.py, beside the 2.0 ones. Truths used here: FMPy's own reader of
both descriptions, and the FMI 2.0 FMU run in FMPy (inputs held over each step: `simulate_fmu`
sets no input derivatives on FMI 2.0, and FMI 3.0 Co-Simulation has none), which the FMI 3.0
run must reproduce bit for bit.
"""

import re
import xml.etree.ElementTree as ET
import zipfile

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi3 import FMU3Slave

from target_paths import FMU3_DIR, FMU_DIR, ROOT

BUILD_HINT = "run `cargo xtask fmus` in the repository root first"
# The identifiers of the product, from the checked-in 2.0 descriptions (one per FMU).
IDS = sorted(p.stem for p in (ROOT / "modelDescription").glob("*.xml"))


def fmu3(identifier):
    path = FMU3_DIR / f"{identifier}.fmu"
    assert path.exists(), f"{path} not found: {BUILD_HINT}"
    return str(path)


def fmu2(identifier):
    path = FMU_DIR / f"{identifier}.fmu"
    assert path.exists(), f"{path} not found: {BUILD_HINT}"
    return str(path)


# ----------------------------------------------------------------------------- validation


def test_every_fmu_has_a_3_0_build():
    assert IDS, "no modelDescription/*.xml"
    built = sorted(p.stem for p in FMU3_DIR.glob("*.fmu"))
    assert built == IDS, f"{FMU3_DIR}: {built}, expected {IDS}: {BUILD_HINT}"


@pytest.mark.parametrize("identifier", IDS)
def test_archive_layout(identifier):
    """FMI 3.0's platform tuple, the library named after the model identifier, and the
    documentation written for 3.0 (the checked-in description and the documentation's
    variable rows are checked in test_fmus.py for both versions)."""
    with zipfile.ZipFile(fmu3(identifier)) as z:
        names = z.namelist()
        md = ET.fromstring(z.read("modelDescription.xml"))
        doc = z.read("documentation/index.html").decode()
    assert f"binaries/x86_64-linux/{identifier}.so" in names, names
    assert not any(n.startswith("binaries/linux64/") for n in names), names
    assert md.get("fmiVersion") == "3.0" and md.find("CoSimulation").get("modelIdentifier") == identifier
    assert "<code>time</code>" in doc and "Inputs are held constant over a step" in doc


# ----------------------------------------------------------- the same interface as FMI 2.0

TYPES = {"Real": "Float64", "Integer": "Int32", "Boolean": "Boolean"}


def dependencies(unknowns):
    return {u.variable.name: sorted(d.name for d in (u.dependencies or [])) for u in unknowns}


@pytest.mark.parametrize("identifier", IDS)
def test_3_0_description_has_the_2_0_interface(identifier):
    """Read by FMPy from the checked-in files: every 2.0 variable is in 3.0 at the same
    position, with the same causality, variability, initial, unit, bounds and start, and as
    value reference its 1-based position (the 2.0 one + 1, so that OMSimulator's 2.0-style
    reading of 3.0 `dependencies` names the right variables); 2.0's Integer encoding of an
    enumeration (min 1, items in the description) is a 3.0 Enumeration with those items;
    `time` is the one extra variable, the last; Outputs and InitialUnknowns have the same
    dependency sets."""
    md2 = read_model_description(str(ROOT / "modelDescription" / f"{identifier}.xml"))
    md3 = read_model_description(str(ROOT / "modelDescription" / "fmi3" / f"{identifier}.xml"))
    v3 = {v.name: v for v in md3.modelVariables}
    assert set(v3) == {v.name for v in md2.modelVariables} | {"time"}
    for a in md2.modelVariables:
        b = v3[a.name]
        for attr in ("causality", "variability", "initial", "unit", "start"):
            assert getattr(a, attr) == getattr(b, attr), f"{a.name}.{attr}: {getattr(a, attr)} vs {getattr(b, attr)}"
        assert b.valueReference == a.valueReference + 1, a.name
        items = re.search(r"\[(1 = .*)\]$", a.description or "")
        if a.type == "Integer" and items and a.min == "1":
            assert b.type == "Enumeration", a.name
            names = [i.split(" = ", 1)[1] for i in items.group(1).split(", ")]
            assert [i.name for i in b.declaredType.items] == names, a.name
            assert [int(i.value) for i in b.declaredType.items] == list(range(1, len(names) + 1))
            assert a.max == str(len(names)) and a.description.startswith(b.description), a.name
        else:
            assert b.type == TYPES[a.type], a.name
            assert (a.description, a.min, a.max) == (b.description, b.min, b.max), a.name
    time = v3["time"]
    assert (time.causality, time.variability, time.type, time.unit) == ("independent", "continuous", "Float64", "s")
    assert time.valueReference == len(md2.modelVariables) + 1
    assert [v.valueReference for v in md3.modelVariables] == list(range(1, len(md3.modelVariables) + 1))
    assert md3.modelVariables[-1].name == "time"
    assert dependencies(md3.outputs) == dependencies(md2.outputs)
    assert dependencies(md3.initialUnknowns) == dependencies(md2.initialUnknowns)
    cs2 = ET.parse(ROOT / "modelDescription" / f"{identifier}.xml").find("CoSimulation").attrib
    cs3 = ET.parse(ROOT / "modelDescription" / "fmi3" / f"{identifier}.xml").find("CoSimulation").attrib
    for flag in ("canGetAndSetFMUState", "canSerializeFMUState", "canHandleVariableCommunicationStepSize"):
        assert cs3[flag] == "true", flag
    assert cs3["providesDirectionalDerivatives"] == cs2["providesDirectionalDerivative"]
    assert cs3["maxOutputDerivativeOrder"] == cs2["maxOutputDerivativeOrder"]
    for flag in ("hasEventMode", "providesIntermediateUpdate", "canReturnEarlyAfterIntermediateUpdate"):
        assert cs3[flag] == "false", flag
    assert md3.guid == md2.guid


# ------------------------------------------------- simulation: bit for bit with FMI 2.0

# Amplitudes of the piecewise-constant test inputs, by unit: small motions and forces the
# models take in their linear range and without a failed step.
AMPLITUDE = {"m": 0.005, "m/s": 0.05, "m/s2": 0.5, "N": 200.0, "V": 1.0}


def held_inputs(md, t):
    """A value per input and communication point (held over the step that follows it):
    sinusoids of distinct frequencies sampled at the points."""
    inputs = [v for v in md.modelVariables if v.causality == "input"]
    cols = [AMPLITUDE[v.unit] * np.sin((3.0 + 1.7 * k) * t + k) for k, v in enumerate(inputs)]
    return np.array(list(zip(t, *cols)), dtype=[("time", float)] + [(v.name, float) for v in inputs])


def simulate_both(identifier, stop, h, **kw):
    runs = []
    for path in (fmu2(identifier), fmu3(identifier)):
        runs.append(
            simulate_fmu(path, fmi_type="CoSimulation", stop_time=stop, output_interval=h, step_size=h, **kw)
        )
    return runs


def assert_bitwise_equal(r2, r3, what):
    assert r2.dtype.names == r3.dtype.names, f"{what}: columns {r2.dtype.names} vs {r3.dtype.names}"
    assert len(r2) == len(r3) and len(r2) > 10, f"{what}: {len(r2)} vs {len(r3)} samples"
    for name in r2.dtype.names:
        a, b = np.asarray(r2[name]), np.asarray(r3[name])
        if a.dtype.kind == "f":
            assert np.all(np.isfinite(a)), f"{what}: {name} not finite"
            a, b = a.view(np.uint64), b.view(np.uint64)
        differ = np.flatnonzero(a != b)
        assert differ.size == 0, f"{what}: {name} differs first at sample {differ[0] if differ.size else None}"


@pytest.mark.parametrize("identifier", IDS)
def test_3_0_agrees_with_2_0_bit_for_bit_under_held_inputs(identifier):
    """FMPy simulates each 3.0 FMU (every output recorded) with piecewise-constant inputs on
    every input, and the 2.0 FMU under the same inputs: the same bits at every point."""
    h, stop = 1e-3, 0.3
    md = read_model_description(fmu3(identifier))
    t = np.arange(0.0, stop + h / 2, h)
    signal = held_inputs(md, t)
    r2, r3 = simulate_both(identifier, stop, h, input=signal)
    assert_bitwise_equal(r2, r3, identifier)
    outputs = [v.name for v in md.modelVariables if v.causality == "output" and v.type == "Float64"]
    moving = [n for n in outputs if np.ptp(r3[n]) > 0]
    assert moving, f"{identifier}: no output responds to the inputs"


def test_enumeration_start_value_selects_the_same_variant():
    """TireRoad's road (3.0 Enumeration, set with fmi3SetInt64 by FMPy; 2.0 Integer) = harmonic:
    both runs follow the same non-zero road, bit for bit."""
    r2, r3 = simulate_both("TireRoad", 0.5, 1e-3, start_values={"road": 2, "X_1": 0.01, "f_exc": 2.0})
    assert_bitwise_equal(r2, r3, "TireRoad road=2")
    assert np.max(np.abs(r3["x_r"])) > 0.009


def test_time_variable_reads_the_instance_time(tmp_path):
    path = fmu3("TireRoad")
    md = read_model_description(path)
    vrs = {v.name: v.valueReference for v in md.modelVariables}
    fmu = FMU3Slave(
        guid=md.guid,
        unzipDirectory=extract(path, unzipdir=str(tmp_path / "u")),
        modelIdentifier=md.coSimulation.modelIdentifier,
        instanceName="time",
    )
    fmu.instantiate()
    fmu.enterInitializationMode(startTime=0.25)
    fmu.exitInitializationMode()
    assert fmu.getFloat64([vrs["time"]]) == [0.25]
    t, h = 0.25, 0.01
    for _ in range(3):
        fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        t += h
        assert fmu.getFloat64([vrs["time"]]) == [t]
    fmu.terminate()
    fmu.freeInstance()
