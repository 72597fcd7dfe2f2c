"""Instructions per FMI 3.0 call of an unzipped TireRoad FMU, through FMPy (ctypes): N calls
of one function in Step Mode ("set": fmi3SetFloat64 of the 2 inputs, "get": fmi3GetFloat64
of 4 outputs, "step": fmi3DoStep). Count the foreign calls with callgrind at two N; the
difference over the difference of N is one call (libffi's marshalling included, the same
for any build of the FMU, so two builds compare exactly):

    unzip -d /tmp/tr target/fmus/fmi3/TireRoad.fmu
    for n in 1000 3000; do valgrind --tool=callgrind --callgrind-out-file=/dev/null \
        --toggle-collect=ffi_call .venv/bin/python benches/fmi3_call_instructions.py /tmp/tr set $n \
        2>&1 | grep Collected; done

Usage: fmi3_call_instructions.py UNZIPPED_FMU set|get|step N"""
import sys
from fmpy import read_model_description
from fmpy.fmi3 import FMU3Slave
d, what, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
md = read_model_description(d)
vrs = {v.name: v.valueReference for v in md.modelVariables}
ins = [vrs[k] for k in ("x_u", "xdot_u")]
outs = [vrs[k] for k in ("f", "x_r", "xdot_r", "xddot_r")]
s = FMU3Slave(guid=md.guid, unzipDirectory=d, modelIdentifier=md.coSimulation.modelIdentifier, instanceName="t")
s.instantiate()
s.enterInitializationMode(); s.exitInitializationMode()
h = 1e-3
s.setFloat64(ins, [1e-3, 0.0]); s.doStep(0.0, h)
if what == "set":
    for k in range(n):
        s.setFloat64(ins, [1e-3 * (k % 7), 0.0])
elif what == "get":
    for k in range(n):
        s.getFloat64(outs)
else:
    for k in range(n):
        s.doStep((k + 1) * h, h)
s.terminate(); s.freeInstance()
