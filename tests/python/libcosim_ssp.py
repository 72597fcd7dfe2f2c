"""libcosim (libcosimpy) running an SSP archive as it is, for the cross-tool tests."""

import subprocess

import numpy as np

from target_paths import COSIM


def export_ssp(system, out):
    """`cosim export-ssp SYSTEM -o OUT`; returns OUT."""
    r = subprocess.run([str(COSIM), "export-ssp", str(system), "-o", str(out)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return out


def run_libcosim(path, names, h, steps):
    """libcosim's run of the archive at `path` (`CosimExecution.from_ssp_file`: its step,
    parameters and connections from the archive) for `steps` steps of `h`, the Real
    variables `names` (`instance.variable`) observed: {name: array, "time": array}. The
    time-series observer has no sample at the start: sample k is at t = k h."""
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver

    log_output_level(CosimLogLevel.WARNING)
    ex = CosimExecution.from_ssp_file(ssp_path=str(path))
    index = {s.name.decode(): s.index for s in ex.slave_infos()}
    vrs = {
        inst: {v.name.decode(): v.reference for v in ex.slave_variables(i)} for inst, i in index.items()
    }
    observer = CosimObserver.create_time_series(buffer_size=steps + 10)
    assert ex.add_observer(observer)
    for n in names:
        inst, var = n.split(".", 1)
        assert observer.start_time_series(index[inst], vrs[inst][var], CosimVariableType.REAL)
    h_ns = int(round(h * 1e9))
    assert ex.simulate_until(target_time=steps * h_ns)
    res = {}
    for n in names:
        inst, var = n.split(".", 1)
        times, _, values = observer.time_series_real_samples(
            index[inst], vrs[inst][var], from_step=1, sample_count=steps
        )
        res[n] = np.array(values)
        res["time"] = np.array(times) * 1e-9
    return res
