"""Cross-tool validation of the example systems.

Each coupled example of `examples/` runs three times, with the same FMUs, step and
algorithm (Jacobi, inputs held constant over the step):

1. the bundled Rust master, `cosim run SYSTEM.json`;
2. a small independent master written here on FMPy's `FMU2Slave`, and the same master on
   `FMU3Slave` with the FMI 3.0 builds of the FMUs;
3. DNV's libcosim (through libcosimpy), whose fixed-step algorithm is Jacobi as well, on the
   system's SSP archive (`cosim export-ssp`), connections and parameters read from it.

The three must agree within 1e-6 of each variable's range; the FMI 3.0 run of the Python
master must reproduce its FMI 2.0 run bit for bit (both hold the inputs over the step). The Python master follows the
order of the Rust master: record at t, set every input from the outputs known at t, step
every component, read the outputs. Initialization propagates outputs to inputs once per
component (enough for any acyclic chain of direct feedthrough) in initialization mode.
libcosim differs in one documented point: it records its first sample after the first
step, so the comparison with libcosim starts at t = h.
"""

import json
import subprocess

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave

from libcosim_ssp import export_ssp, run_libcosim
from target_paths import COSIM, FMU3_DIR, FMU_DIR, ROOT

# (example, overrides of component parameters, stop time)
CASES = [
    ("quarter_car_bump.json", {"damper.damper_model": 1}, 0.6),
    ("quarter_car_bump.json", {"damper.damper_model": 2}, 0.6),
    ("sdof_damper.json", {"damper.damper_model": 1}, 2.0),
    ("sdof_damper.json", {"damper.damper_model": 2}, 2.0),
    ("sdof_damper.json", {"damper.damper_model": 3}, 2.0),
    ("sdof_damper.json", {"damper.damper_model": 4}, 2.0),
    ("sdof_base_excited.json", {}, 3.0),
]


def jacobi_system(example, overrides, stop, tmp_path):
    """The example with Jacobi, order-0 extrapolation, `stop`, every step recorded."""
    sys_ = json.loads((ROOT / "examples" / example).read_text())
    for name, value in overrides.items():
        inst, var = name.split(".", 1)
        comp = next(c for c in sys_["components"] if c["name"] == inst)
        comp.setdefault("parameters", {})[var] = value
    sys_["experiment"].update(algorithm="jacobi", extrapolation=0, stop=stop)
    sys_["experiment"].pop("order", None)
    rec = sys_["recording"]
    rec.pop("interval", None)
    rec.pop("decimation", None)
    rec["csv"] = "out.csv"
    path = tmp_path / "system.json"
    path.write_text(json.dumps(sys_))
    return sys_, path


def run_cosim(path):
    r = subprocess.run([str(COSIM), "run", str(path)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    data = np.genfromtxt(path.parent / "out.csv", delimiter=",", names=True, deletechars="")
    return {name: data[name] for name in data.dtype.names}


class Component:
    """One FMU of the system on FMPy's FMU2Slave or FMU3Slave (by the version of the file)."""

    def __init__(self, spec, tmp_path, fmu_dir):
        fmu = fmu_dir / f"{spec['fmu']}.fmu"
        self.md = read_model_description(fmu)
        self.vars = {v.name: v for v in self.md.modelVariables}
        self.fmi3 = self.md.fmiVersion.startswith("3.")
        # The name suffix of the getter and setter of each variable type.
        self.access = {"Real": "Real", "Integer": "Integer", "Boolean": "Boolean", "Float64": "Float64"}
        self.access.update({"Int32": "Int32", "Enumeration": "Int64" if self.fmi3 else "Integer"})
        unzipped = extract(fmu, unzipdir=tmp_path / spec["name"])
        self.slave = (FMU3Slave if self.fmi3 else FMU2Slave)(
            guid=self.md.guid,
            unzipDirectory=unzipped,
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName=spec["name"],
        )
        self.slave.instantiate()
        for name, value in spec.get("parameters", {}).items():
            self.set(name, value)

    def set(self, name, value):
        v = self.vars[name]
        kind = {"Boolean": bool, "Real": float, "Float64": float}.get(v.type, int)
        getattr(self.slave, "set" + self.access[v.type])([v.valueReference], [kind(value)])

    def get(self, name):
        v = self.vars[name]
        return float(getattr(self.slave, "get" + self.access[v.type])([v.valueReference])[0])

    def enter_initialization(self, t0, stop):
        if self.fmi3:
            self.slave.enterInitializationMode(startTime=t0, stopTime=stop)
        else:
            self.slave.setupExperiment(startTime=t0, stopTime=stop)
            self.slave.enterInitializationMode()


def run_fmpy_jacobi(sys_, tmp_path, fmu_dir=FMU_DIR):
    comps = {c["name"]: Component(c, tmp_path / "fmpy", fmu_dir) for c in sys_["components"]}
    exp = sys_["experiment"]
    t0, stop, h = exp.get("start", 0.0), exp["stop"], exp["step"]
    links = [(c["from"].split(".", 1), c["to"].split(".", 1)) for c in sys_["connections"]]

    def propagate():
        values = [comps[a].get(va) for (a, va), _ in links]
        for ((_, _), (b, vb)), x in zip(links, values):
            comps[b].set(vb, x)

    for c in comps.values():
        c.enter_initialization(t0, stop)
    for _ in comps:
        propagate()
    for c in comps.values():
        c.slave.exitInitializationMode()
    names = sys_["recording"]["variables"]
    steps = int(np.ceil((stop - t0) / h - 1e-9))
    out = {n: [] for n in names}
    times = []
    for i in range(steps + 1):
        t = t0 + i * h if i < steps else stop
        times.append(t)
        for n in names:
            inst, var = n.split(".", 1)
            out[n].append(comps[inst].get(var))
        if i == steps:
            break
        propagate()
        for c in comps.values():
            c.slave.doStep(currentCommunicationPoint=t, communicationStepSize=h)
    for c in comps.values():
        c.slave.terminate()
        c.slave.freeInstance()
    res = {n: np.array(v) for n, v in out.items()}
    res["time"] = np.array(times)
    return res


def assert_agree(a, b, names, what, skip_first=0):
    for n in names:
        x, y = a[n][skip_first:], b[n]
        m = min(len(x), len(y))
        assert m > 10, f"{what}: {n} has {len(x)} and {len(y)} samples"
        x, y = x[:m], y[:m]
        scale = max(np.max(np.abs(x)), 1e-12)
        err = np.max(np.abs(x - y))
        assert err <= 1e-6 * scale, f"{what}: {n} differs by {err:.3e} (range {scale:.3e})"


@pytest.mark.parametrize("example,overrides,stop", CASES, ids=[f"{c[0]}-{c[1]}" for c in CASES])
def test_rust_master_fmpy_master_and_libcosim_agree(example, overrides, stop, tmp_path):
    sys_, path = jacobi_system(example, overrides, stop, tmp_path)
    names = sys_["recording"]["variables"]
    rust = run_cosim(path)
    py = run_fmpy_jacobi(sys_, tmp_path)
    np.testing.assert_allclose(rust["time"], py["time"], rtol=0, atol=1e-12)
    assert_agree(rust, py, names, "cosim vs FMPy master")
    py3 = run_fmpy_jacobi(sys_, tmp_path / "fmi3", FMU3_DIR)
    for n in ["time", *names]:
        assert np.array_equal(py3[n].view(np.uint64), py[n].view(np.uint64)), f"FMI 3.0 vs 2.0 in FMPy: {n}"
    # libcosim runs the system's SSP archive as it is (connections and parameters from the
    # archive); its first observed sample is at t = h (after the first step).
    exp = sys_["experiment"]
    steps = int(round(exp["stop"] / exp["step"]))
    lc = run_libcosim(export_ssp(path, tmp_path / "system.ssp"), names, exp["step"], steps)
    np.testing.assert_allclose(lc["time"][:5], rust["time"][1:6], rtol=0, atol=1e-9)
    assert_agree(rust, lc, names, "cosim vs libcosim", skip_first=1)


def dependency_graph(sys_, structure, declared=True):
    """The graph a master orders a system by: connections (output -> input) and, inside each
    FMU, input -> output for every dependency that `structure` ("outputs" for a
    communication point, "initialUnknowns" for initialization) declares. An absent
    `dependencies` attribute means "depends on every input" (FMI 2.0); `declared=False`
    reads every list as absent (the InitialUnknowns before the fixed-size integrator)."""
    edges = {}
    for c in sys_["components"]:
        md = read_model_description(str(FMU_DIR / f"{c['fmu']}.fmu"))
        inputs = [v.name for v in md.modelVariables if v.causality == "input"]
        for u in getattr(md, structure):
            if u.variable.causality != "output":
                continue
            if u.dependencies is None or not declared:
                deps = inputs
            else:
                deps = [d.name for d in u.dependencies if d.causality == "input"]
            for d in deps:
                edges.setdefault((c["name"], d), set()).add((c["name"], u.variable.name))
    for conn in sys_["connections"]:
        a, b = conn["from"].split(".", 1), conn["to"].split(".", 1)
        edges.setdefault(tuple(a), set()).add(tuple(b))
    return edges


def nodes_on_cycles(edges):
    """Every node on a cycle (Tarjan's strongly connected components of size > 1, or a
    self-loop)."""
    index, low, stack, on_stack, result = {}, {}, [], set(), set()
    counter = [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on_stack.add(v)
        for w in edges.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            scc = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                scc.append(w)
                if w == v:
                    break
            if len(scc) > 1 or v in edges.get(v, ()):
                result.update(scc)

    for v in list(edges):
        if v not in index:
            visit(v)
    return result


EXAMPLES = sorted(p.name for p in (ROOT / "examples").glob("*.json"))


@pytest.mark.parametrize("example", EXAMPLES)
def test_initialization_graph_has_no_loop_the_simulation_graph_lacks(example):
    """OMSimulator reported `Alg. loop (size 7/22)` at initialization of the quarter car
    while `<InitialUnknowns>` had no dependencies (docs/omsimulator.md): the loops of the
    initialization graph must be those of the simulation graph, and the quarter car has
    none. Read without the dependencies, the same graph shows the old loop through all
    three FMUs, so this check can fail."""
    sys_ = json.loads((ROOT / "examples" / example).read_text())
    init = nodes_on_cycles(dependency_graph(sys_, "initialUnknowns"))
    sim = nodes_on_cycles(dependency_graph(sys_, "outputs"))
    assert init == sim, f"{example}: initialization loop through {sorted(init - sim)}"
    if example == "quarter_car_bump.json":
        assert not init
        old = nodes_on_cycles(dependency_graph(sys_, "initialUnknowns", declared=False))
        assert {comp for comp, _ in old} == {"body", "damper", "tire"}
