#!/usr/bin/env python3
"""Run an SSP 1.0 archive (e.g. from `cosim export-ssp`) in FMPy's `simulate_ssp`, passing
what FMPy does not take from the archive itself: the start, stop and step (from
`ssd:DefaultExperiment` and its `osp:FixedStepAlgorithm` annotation, unless given) and the
components' parameter bindings, as numbers (FMPy applies none of the archive's bindings by
itself, and compares a Boolean's text with 0.0). Writes every connector as CSV.

FMPy's master is Jacobi with every connected input 0 in the first step, and its row at t
holds the values after the step from t (docs/ssp.md).

Usage: fmpy_ssp.py SYSTEM.ssp [--start T0] [--stop T] [--step H] [--out FILE.csv]
"""

import argparse
import sys
import xml.etree.ElementTree as ET
import zipfile

NS = {
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "osp": "http://opensimulationplatform.com/SSP/OSPAnnotations",
}


def parameter_set(ssd):
    """The parameter bindings of the components of `ssd` (`fmpy.ssp.ssd.read_ssd`) as the
    `parameter_set` of `simulate_ssp`: names `component.variable`, numbers for values."""
    from fmpy.ssp.ssd import Parameter, ParameterSet

    convert = {"Real": float, "Integer": int, "Boolean": lambda v: 1.0 if v in ("true", "1") else 0.0}
    params = []
    for c in ssd.system.elements:
        for b in c.parameterBindings:
            for s in b.parameterValues:
                for p in s.parameters:
                    value = convert[p.type](p.value)
                    params.append(Parameter(name=f"{c.name}.{p.name}", type=p.type, value=value))
    return ParameterSet(parameters=params)


def experiment(path):
    """(start, stop, step) of the archive's `ssd:DefaultExperiment` (step: libcosim's
    `osp:FixedStepAlgorithm baseStepSize`), None where absent."""
    with zipfile.ZipFile(path) as z:
        root = ET.fromstring(z.read("SystemStructure.ssd"))
    de = root.find("ssd:DefaultExperiment", NS)
    if de is None:
        return None, None, None
    fixed = de.find(".//osp:FixedStepAlgorithm", NS)
    num = lambda e, k: float(e.get(k)) if e is not None and e.get(k) is not None else None
    return num(de, "startTime"), num(de, "stopTime"), num(fixed, "baseStepSize")


def main(argv):
    from fmpy.ssp.simulation import simulate_ssp
    from fmpy.ssp.ssd import read_ssd

    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("ssp")
    ap.add_argument("--start", type=float)
    ap.add_argument("--stop", type=float)
    ap.add_argument("--step", type=float)
    ap.add_argument("--out", default="-")
    a = ap.parse_args(argv)
    t0, t1, h = experiment(a.ssp)
    t0 = a.start if a.start is not None else (t0 or 0.0)
    t1 = a.stop if a.stop is not None else t1
    h = a.step if a.step is not None else h
    if t1 is None or h is None:
        sys.exit(f"{a.ssp}: no stop time or step in the archive: give --stop and --step")
    res = simulate_ssp(a.ssp, start_time=t0, stop_time=t1, step_size=h, parameter_set=parameter_set(read_ssd(a.ssp)))
    out = sys.stdout if a.out == "-" else open(a.out, "w")
    out.write(",".join(res.dtype.names) + "\n")
    for row in res:
        out.write(",".join(repr(float(x)) for x in row) + "\n")
    if out is not sys.stdout:
        out.close()


if __name__ == "__main__":
    main(sys.argv[1:])
