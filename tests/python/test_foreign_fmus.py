"""The bundled master `cosim` on FMUs it did not write: the C test FMUs of `tests/c-fmus`
(built here with the system compiler against FMPy's copies of the FMI headers, see
c_fmus.py), each through `cosim info`, `cosim run` and a coupled system, against FMPy.

Truths: FMPy's own reading of the descriptions, its `simulate_fmu` (which ends a run the
FMU ends: 2.0 `fmi2Discard` with `fmi2Terminated`, 3.0 `terminateSimulation`), and for what
`simulate_fmu` does not record (String and Binary values) or cannot run (coupled systems),
the FMUs stepped by hand through FMPy's `FMU2Slave` / `FMU3Slave`.

- Foreign2 (FMI 2.0): ends itself at `t_end`; String output and parameter; units only from
  declared types.
- Foreign3 (FMI 3.0): every type but Clock (Float32, Int8 ... UInt64, Boolean, String,
  Binary, Enumeration), a fixed-size array and one sized by a structural parameter; ends
  itself at `t_end`; units only from declared types.
- Clocked3 (FMI 3.0, Scheduled Execution only): refused as "no Co-Simulation interface".
"""

import csv
import io
import json
import shutil
import subprocess

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave
from fmpy.validation import validate_fmu

import c_fmus
from target_paths import COSIM

STEP, STOP = 0.1, 1.0
INT_TYPES = ["i8", "u8", "i16", "u16", "i32", "u32", "i64", "u64"]


@pytest.fixture(scope="module")
def fmus():
    return {n: str(c_fmus.build(n)) for n in ["Foreign2", "Foreign3", "Clocked3"]}


def cosim(*args, ok=True):
    assert COSIM.exists(), f"{COSIM} not found: build the master first"
    r = subprocess.run([str(COSIM), *map(str, args)], capture_output=True, text=True)
    if ok:
        assert r.returncode == 0, f"cosim {' '.join(map(str, args))}: {r.stderr}"
    return r


def table(text):
    rows = list(csv.reader(io.StringIO(text)))
    return rows[0], rows[1:]


def column(head, rows, name):
    j = head.index(name)
    return [r[j] for r in rows]


def numbers(head, rows, name):
    return np.array([float(x) for x in column(head, rows, name)])


def close(got, want, err_msg=""):
    """Values equal but for the rounding of the step size: the master steps h exactly, FMPy's
    `simulate_fmu` steps the difference of its grid points, which wobbles by an ulp, and the
    FMUs integrate with the step they are given. (The runs by hand below step h as the
    master does, and agree bit for bit.)"""
    np.testing.assert_allclose(got, want, rtol=1e-14, atol=1e-15, err_msg=err_msg)


def text(x):
    """FMPy returns 2.0 Strings as bytes, 3.0 ones as str."""
    return x.decode() if isinstance(x, bytes) else x


def same_times(got, want):
    """The communication points: equal but for the last bit (the master computes t0 + i h,
    FMPy its own grid, and the FMU's last successful time is the start of the step it ended
    in plus h)."""
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-12)


# ------------------------------------------------------------------------- descriptions


@pytest.mark.parametrize("name", ["Foreign2", "Foreign3"])
def test_fmpy_validates_the_test_fmus(fmus, name):
    assert validate_fmu(fmus[name]) == []


def info_rows(text):
    """`cosim info`'s variable table: name -> (type, unit)."""
    lines = text.splitlines()
    start = next(i for i, l in enumerate(lines) if l.startswith("name "))
    header = lines[start]
    cols = {k: header.index(k) for k in ["type", "unit", "start"]}
    out = {}
    for l in lines[start + 1:]:
        out[l.split()[0]] = (
            l[cols["type"]:cols["unit"]].strip(),
            l[cols["unit"]:cols["start"]].strip(),
        )
    return out


@pytest.mark.parametrize("name", ["Foreign2", "Foreign3"])
def test_info_shows_units_of_declared_types_as_fmpy_reads_them(fmus, name):
    md = read_model_description(fmus[name])
    shown = info_rows(cosim("info", fmus[name]).stdout)
    units = {v.name: v.unit or (v.declaredType.unit if v.declaredType else None) for v in md.modelVariables}
    with_unit = {n: u for n, u in units.items() if u}
    assert len(with_unit) >= 3, with_unit
    for n, u in with_unit.items():
        assert shown[n][1] == u, (n, shown[n], u)


def test_info_shows_every_3_0_type_and_the_array_sizes(fmus):
    md = read_model_description(fmus["Foreign3"])
    shown = info_rows(cosim("info", fmus["Foreign3"]).stdout)
    for v in md.modelVariables:
        ty = shown[v.name][0]
        assert ty.startswith(v.type), (v.name, ty, v.type)
    assert shown["v"][0] == "Float64[3]" and shown["w"][0] == "Int32[2]", shown


def test_scheduled_execution_only_is_refused_as_having_no_co_simulation(fmus):
    md = read_model_description(fmus["Clocked3"])
    assert md.coSimulation is None and md.scheduledExecution is not None
    for cmd in ["info", "run"]:
        r = cosim(cmd, fmus["Clocked3"], ok=False)
        assert r.returncode == 1
        assert "no Co-Simulation interface" in r.stderr and "Scheduled Execution" in r.stderr, r.stderr
        assert "Clock" not in r.stderr.replace("Clocked3", ""), r.stderr


def test_model_exchange_only_is_refused_as_having_no_co_simulation(fmus, tmp_path):
    """Foreign2's description with Model Exchange instead of Co-Simulation (the archive is
    rewritten; no library is loaded before the refusal)."""
    import zipfile

    with zipfile.ZipFile(fmus["Foreign2"]) as z:
        md = z.read("modelDescription.xml").decode()
    md = md.replace('<CoSimulation modelIdentifier="Foreign2" canHandleVariableCommunicationStepSize="true"/>',
                    '<ModelExchange modelIdentifier="Foreign2"/>')
    assert "<ModelExchange" in md
    me = tmp_path / "Foreign2me.fmu"
    with zipfile.ZipFile(me, "w") as z:
        z.writestr("modelDescription.xml", md)
    assert read_model_description(str(me)).coSimulation is None
    r = cosim("run", me, ok=False)
    assert r.returncode == 1 and "no Co-Simulation interface" in r.stderr and "Model Exchange" in r.stderr, r.stderr


# ------------------------------------------------------------------- one FMU: cosim run


SETTERS = {"Real": "setReal", "Float64": "setFloat64", "String": "setString"}


def slave(path, version, name, start_values, unzipdir):
    """An FMPy slave of the FMU unzipped in `unzipdir`, instantiated as `name`, its start
    values set, in initialization mode; and the value references by name."""
    md = read_model_description(path)
    var = {v.name: v for v in md.modelVariables}
    cls = FMU2Slave if version == 2 else FMU3Slave
    fmu = cls(guid=md.guid, unzipDirectory=unzipdir, modelIdentifier=md.coSimulation.modelIdentifier,
              instanceName=name)
    fmu.instantiate()
    for k, value in start_values.items():
        getattr(fmu, SETTERS[var[k].type])([var[k].valueReference], [value])
    if version == 2:
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
    else:
        fmu.enterInitializationMode(startTime=0.0)
    return fmu, {k: v.valueReference for k, v in var.items()}


def by_hand(path, version, start_values, steps, read):
    """Step the FMU through FMPy's slave class as `simulate_fmu` does (start values, then
    initialization, then fixed steps until the FMU ends the run): `read(fmu, vrs)` at each
    communication point."""
    unzipdir = extract(path)
    fmu, vr = slave(path, version, "probe", start_values, unzipdir)
    fmu.exitInitializationMode()
    out, t = [(0.0, read(fmu, vr))], 0.0
    for i in range(steps):
        if version == 2:
            from fmpy.fmi2 import fmi2Terminated, fmi2LastSuccessfulTime
            from fmpy.fmi1 import FMICallException
            try:
                fmu.doStep(currentCommunicationPoint=t, communicationStepSize=STEP)
                t = (i + 1) * STEP
                ended = False
            except FMICallException:
                assert fmu.getBooleanStatus(fmi2Terminated)
                t, ended = fmu.getRealStatus(fmi2LastSuccessfulTime), True
        else:
            _, ended, _, last = fmu.doStep(currentCommunicationPoint=t, communicationStepSize=STEP)
            t = (i + 1) * STEP
        out.append((t, read(fmu, vr)))
        if ended:
            break
    fmu.terminate()
    fmu.freeInstance()
    shutil.rmtree(unzipdir, ignore_errors=True)
    return out


def test_2_0_fmu_that_ends_itself_ends_the_run_normally_as_in_fmpy(fmus):
    path = fmus["Foreign2"]
    r = cosim("run", path, "--set", "t_end=0.55", "--set", "prefix=a, \"b\"", "--stop", STOP, "--step", STEP)
    assert 'component "Foreign2" ended the simulation at t = 0.6' in r.stderr, r.stderr
    head, rows = table(r.stdout)
    ref = simulate_fmu(path, start_values={"t_end": 0.55}, stop_time=STOP, output_interval=STEP,
                       output=["y", "n", "done"])
    assert len(rows) == len(ref) == 7
    same_times(numbers(head, rows, "time"), ref["time"])
    close(numbers(head, rows, "Foreign2.y"), ref["y"])
    np.testing.assert_array_equal(numbers(head, rows, "Foreign2.n"), ref["n"])
    np.testing.assert_array_equal(numbers(head, rows, "Foreign2.done"), ref["done"].astype(float))
    # The String output, as FMPy reads it with fmi2GetString at each point.
    labels = by_hand(path, 2, {"t_end": 0.55, "prefix": 'a, "b"'}, 10,
                     lambda f, vr: text(f.getString([vr["label"]])[0]))
    assert column(head, rows, "Foreign2.label") == [l for _, l in labels]
    assert labels[-1][1] == 'a, "b" 6, "t=0.6"'


def test_3_0_fmu_that_ends_itself_ends_the_run_normally_as_in_fmpy(fmus):
    path = fmus["Foreign3"]
    r = cosim("run", path, "--set", "t_end=0.55", "--stop", STOP, "--step", STEP)
    assert 'component "Foreign3" ended the simulation at t = 0.6' in r.stderr, r.stderr
    head, rows = table(r.stdout)
    ref = simulate_fmu(path, start_values={"t_end": 0.55}, stop_time=STOP, output_interval=STEP)
    assert len(rows) == len(ref) == 7
    same_times(numbers(head, rows, "time"), ref["time"])
    close(numbers(head, rows, "Foreign3.y_f64"), ref["y_f64"])


def test_every_3_0_type_and_the_arrays_are_set_and_recorded_as_fmpy_reads_them(fmus):
    path = fmus["Foreign3"]
    sets = {"u_f32": 0.1, "u_i8": -100, "u_u8": 250, "u_i16": 32000, "u_u16": 7, "u_i32": 2**31 - 20,
            "u_u32": 2**32 - 20, "u_i64": -(2**53) + 5, "u_u64": 2**53 - 20, "u_bool": 1,
            "u_f64": 0.5}
    args = [a for k, v in sets.items() for a in ("--set", f"{k}={v}")]
    r = cosim("run", path, *args, "--set", "gains=[0.5, -1, 7]", "--stop", STOP, "--step", STEP)
    head, rows = table(r.stdout)
    start = dict(sets, u_bool=True, gains=[0.5, -1.0, 7.0])
    ref = simulate_fmu(path, start_values=start, stop_time=STOP, output_interval=STEP)
    assert len(rows) == len(ref) == 11
    for name in ["y_f32", "y_f64", "y_bool", "mode"] + [f"y_{t}" for t in INT_TYPES]:
        got = column(head, rows, f"Foreign3.{name}")
        want = ref[name]
        if name.startswith("y_i") or name.startswith("y_u"):
            # Exact integers, also beyond 32 bits: compare the text with Python's ints.
            assert got == [str(int(x)) for x in want], name
        else:
            close(np.array(got, dtype=float), want.astype(float), err_msg=name)
    for k in range(3):
        close(numbers(head, rows, f"Foreign3.v[{k + 1}]"), ref["v"][:, k])
    for k in range(2):
        np.testing.assert_array_equal(numbers(head, rows, f"Foreign3.w[{k + 1}]"), ref["w"][:, k])
    # String and Binary (hex), as FMPy reads them point by point.
    got = by_hand(path, 3, {}, 10, lambda f, vr: (text(f.getString([vr["label"]])[0]),
                                                   f.getBinary([vr["y_bin"]])[0].hex()))
    assert column(head, rows, "Foreign3.label") == [x[0] for _, x in got]
    assert column(head, rows, "Foreign3.y_bin") == [x[1] for _, x in got]


@pytest.mark.parametrize("setting, named", [
    ("u_u8=256", "u_u8"), ("u_i8=1.5", "u_i8"), ("u_u64=-1", "u_u64"),
    ("u_i64=9007199254740993", "u_i64"), ("gains=1 2", "gains"), ("u_bin=0g", "u_bin"),
])
def test_values_outside_a_type_are_refused_naming_the_variable(fmus, setting, named):
    r = cosim("run", fmus["Foreign3"], "--set", setting, ok=False)
    assert r.returncode == 1 and named in r.stderr, r.stderr


# ---------------------------------------------------------------------- coupled systems


def system(tmp_path, fmu, connections, params, record):
    s = {
        "components": [
            {"name": "a", "fmu": fmu, "parameters": params.get("a", {})},
            {"name": "b", "fmu": fmu, "parameters": params.get("b", {})},
        ],
        "connections": connections,
        "experiment": {"stop": STOP, "step": STEP, "algorithm": "jacobi"},
        "recording": {"variables": record},
    }
    p = tmp_path / "system.json"
    p.write_text(json.dumps(s))
    return p


def jacobi_by_hand(path, version, links, params, read, steps):
    """Two instances a, b stepped as `cosim` steps a Jacobi system with extrapolation 0: the
    links set once before initialization ends (b's inputs from a's initial outputs), then at
    each point b's inputs from a's outputs there, both step; `read(a, b, vr)` per point."""
    unzipdir = extract(path)
    inst = {}
    for name in "ab":
        inst[name], vr = slave(path, version, name, params.get(name, {}), unzipdir)
    a, b = inst["a"], inst["b"]

    def propagate():
        for get, set_, src, dst, factor in links:
            x = getattr(a, get)([vr[src]])
            if factor != 1:
                x = [factor * x[0]]
            getattr(b, set_)([vr[dst]], x)

    propagate()
    a.exitInitializationMode()
    b.exitInitializationMode()
    propagate()
    out, t, ended_by = [(0.0, read(a, b, vr))], 0.0, None
    for i in range(steps):
        propagate()
        for name, f in inst.items():
            if version == 2:
                from fmpy.fmi1 import FMICallException
                try:
                    f.doStep(currentCommunicationPoint=t, communicationStepSize=STEP)
                except FMICallException:
                    ended_by = ended_by or name
            else:
                _, ended, _, _ = f.doStep(currentCommunicationPoint=t, communicationStepSize=STEP)
                if ended:
                    ended_by = ended_by or name
        t = (i + 1) * STEP
        out.append((t, read(a, b, vr)))
        if ended_by:
            break
    for f in inst.values():
        f.terminate()
        f.freeInstance()
    shutil.rmtree(unzipdir, ignore_errors=True)
    return out, ended_by


def test_2_0_coupled_system_ends_when_one_component_ends_it(fmus, tmp_path):
    path = fmus["Foreign2"]
    p = system(tmp_path, path, [{"from": "a.y", "to": "b.u", "factor": 0.5}],
               {"a": {"t_end": 0.55}}, ["a.y", "b.y", "a.label", "b.n"])
    r = cosim("run", p)
    assert 'component "a" ended the simulation at t = 0.6' in r.stderr, r.stderr
    head, rows = table(r.stdout)
    ref, ended_by = jacobi_by_hand(
        path, 2, [("getReal", "setReal", "y", "u", 0.5)], {"a": {"t_end": 0.55}},
        lambda a, b, vr: (a.getReal([vr["y"]])[0], b.getReal([vr["y"]])[0],
                          text(a.getString([vr["label"]])[0]), b.getInteger([vr["n"]])[0]),
        10)
    assert ended_by == "a" and len(rows) == len(ref) == 7
    same_times(numbers(head, rows, "time"), [t for t, _ in ref])
    np.testing.assert_array_equal(numbers(head, rows, "a.y"), [x[0] for _, x in ref])
    np.testing.assert_array_equal(numbers(head, rows, "b.y"), [x[1] for _, x in ref])
    assert column(head, rows, "a.label") == [x[2] for _, x in ref]
    np.testing.assert_array_equal(numbers(head, rows, "b.n"), [x[3] for _, x in ref])


def test_3_0_coupled_system_links_every_type_and_ends_when_one_component_ends_it(fmus, tmp_path):
    path = fmus["Foreign3"]
    names = {"i8": "Int8", "u8": "UInt8", "i16": "Int16", "u16": "UInt16", "i32": "Int32",
             "u32": "UInt32", "i64": "Int64", "u64": "UInt64"}
    conns = [{"from": f"a.y_{t}", "to": f"b.u_{t}"} for t in ["i8", "u8", "i16", "u16", "i32"]]
    conns += [
        {"from": "a.y_f64", "to": "b.u_f32", "factor": 2, "offset": 0.25},  # Float64 -> Float32
        {"from": "a.y_f32", "to": "b.u_f64"},                                # Float32 -> Float64
        {"from": "a.y_bool", "to": "b.u_bool"},
        {"from": "a.y_bin", "to": "b.u_bin"},
    ]
    record = ["b.y_f32", "b.y_f64", "b.y_bool", "b.y_bin", "a.label"] + [f"b.y_{t}" for t in
                                                                          ["i8", "u8", "i16", "u16", "i32"]]
    p = system(tmp_path, path, conns, {"b": {"t_end": 0.75}}, record)
    r = cosim("run", p)
    assert 'component "b" ended the simulation at t = 0.8' in r.stderr, r.stderr
    head, rows = table(r.stdout)
    links = [(f"get{names[t]}", f"set{names[t]}", f"y_{t}", f"u_{t}", 1) for t in ["i8", "u8", "i16", "u16", "i32"]]
    links += [("getFloat64", "setFloat32", "y_f64", "u_f32", 2), ("getFloat32", "setFloat64", "y_f32", "u_f64", 1),
              ("getBoolean", "setBoolean", "y_bool", "u_bool", 1)]

    def read(a, b, vr):
        row = {"b.y_f32": b.getFloat32([vr["y_f32"]])[0], "b.y_f64": b.getFloat64([vr["y_f64"]])[0],
               "b.y_bool": float(b.getBoolean([vr["y_bool"]])[0]),
               "b.y_bin": b.getBinary([vr["y_bin"]])[0].hex(), "a.label": text(a.getString([vr["label"]])[0])}
        for t in ["i8", "u8", "i16", "u16", "i32"]:
            row[f"b.y_{t}"] = getattr(b, f"get{names[t]}")([vr[f"y_{t}"]])[0]
        return row

    # The offset of the Float64 -> Float32 link, which jacobi_by_hand's table has no column for.
    orig3 = FMU3Slave.setFloat32

    def set_f32(self, vrs, values):
        return orig3(self, vrs, [v + 0.25 for v in values])

    FMU3Slave.setFloat32 = set_f32
    try:
        links.append(("getBinary", "setBinary", "y_bin", "u_bin", 1))
        ref, ended_by = jacobi_by_hand(path, 3, links, {"b": {"t_end": 0.75}}, read, 10)
    finally:
        FMU3Slave.setFloat32 = orig3
    assert ended_by == "b" and len(rows) == len(ref) == 9
    same_times(numbers(head, rows, "time"), [t for t, _ in ref])
    for name in record:
        want = [x[name] for _, x in ref]
        got = column(head, rows, name)
        if isinstance(want[0], str):
            assert got == want, name
        else:
            np.testing.assert_array_equal(np.array(got, dtype=float), np.array(want, dtype=float), err_msg=name)


@pytest.mark.parametrize("conn, message", [
    ({"from": "a.y_i8", "to": "b.u_i16"}, "type mismatch: a.y_i8 is Int8, b.u_i16 is Int16"),
    ({"from": "a.v", "to": "b.u_f64"}, "arrays cannot be connected"),
    ({"from": "a.y_bin", "to": "b.u_bin", "factor": 2}, "factor and offset need numbers"),
])
def test_connections_the_master_cannot_make_are_refused_naming_them(fmus, tmp_path, conn, message):
    p = system(tmp_path, fmus["Foreign3"], [conn], {}, ["a.y_f64"])
    r = cosim("run", p, ok=False)
    assert r.returncode == 1 and message in r.stderr, r.stderr


# ----------------------------------------------------------------------------- studies


def test_a_study_records_the_end_time_of_each_run(fmus, tmp_path):
    """A transient study over t_end: the run that the FMU ends early gets its end time and
    component in the results CSV, the one that reaches the stop time empty cells; its
    reductions are those of the shorter recording (FMPy's `simulate_fmu` of the same run)."""
    path = fmus["Foreign2"]
    sys_file = system(tmp_path, path, [{"from": "a.y", "to": "b.u"}], {}, ["a.y", "b.y"])
    study = {
        "system": str(sys_file),
        "grid": [{"parameter": "a.t_end", "values": [0.55, 10.0]}],
        "analysis": {"type": "transient", "reductions": [
            {"name": "final_y", "of": "a.y", "reduce": "final"}]},
        "csv": "out.csv",
    }
    p = tmp_path / "study.json"
    p.write_text(json.dumps(study))
    cosim("study", p, "--quiet")
    head, rows = table((tmp_path / "out.csv").read_text())
    assert head == ["a.t_end", "final_y", "end_time", "ended_by", "error"], head
    ended, full = rows
    assert ended[2:] == ["6e-1", "a", ""] and full[2:] == ["", "", ""], rows
    for row, t_end in [(ended, 0.55), (full, 10.0)]:
        ref = simulate_fmu(path, start_values={"t_end": t_end}, stop_time=STOP, output_interval=STEP,
                           output=["y"])
        close([float(row[1])], [ref["y"][-1]])
