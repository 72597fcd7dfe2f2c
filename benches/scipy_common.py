"""What benches/damper_scipy.py and benches/hydro_scipy.py share: the FMU run through FMPy,
the Rust time per run, SciPy's Radau on the FMU's own inputs, the error measures and the
equal-accuracy choice.

The input each side sees. An FMU driven with input derivatives (order 1) sees, over each
communication interval [t_k, t_k + H], the inputs `u_k + u'_k (t - t_k)`: the sinusoid's
value and slope at t_k, not the sinusoid. Over 1 ms this differs from it by `u'' H^2 / 2`
at the interval's end, 5e-4 of the damper's amplitude at 5 Hz, 8e-5 of the strut's at 2 Hz,
and that moves the solution by 2.6e-4 (damper peak force) and 2.8e-4 (strut force) of its peak:
the whole of the difference once taken for a drift of the transcriptions. Two comparisons
follow from it:

* `same inputs`: SciPy integrates each interval with the FMU's inputs (solve_ivp restarted at
  every communication point, as an FMU is); the reference of both is the FMU at rtol 1e-10,
  which the SciPy model at rtol 1e-10 reproduces to the agreement printed by `--check`.
* `smooth`: SciPy's best case, one solve_ivp call over the whole run with the exact sinusoid;
  its errors are against its own solution of that problem at rtol 1e-10.

Errors: peak force and energy of the last input cycle (the accuracy rule, 1e-3), and the largest
force deviation over the run relative to the peak (trajectory). Equal accuracy: the loosest
SciPy tolerance of the ladder whose peak and energy errors are both no larger than the FMU's at
its default settings. Times are CPU seconds (a loaded machine does not distort the ratio as
much as wall time): SciPy's of this process; the FMU's in its fmi2DoStep, from `cosim run` of
the FMU alone (`rust_cpu_seconds`; instruction counts: docs/stiff-integrator-choice.md).
"""

import argparse
import os
import pathlib
import resource
import subprocess
import time

import numpy as np
from scipy.integrate import solve_ivp

ROOT = pathlib.Path(__file__).resolve().parents[1]
TARGET = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
H, STEPS = 1e-3, 10_000
GRID = np.arange(1, STEPS + 1) * H
LADDER = [1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8]


def fmu_run(ident, variant_name, variant, inputs, outputs, tolerance=None, n=STEPS, booleans=None):
    """The FMU `ident` (target/fmus) at `variant` (and the Boolean parameters `booleans`),
    driven with input derivatives over `n` communication steps of H:
    `inputs(t) -> (names, values, derivatives)`; returns the `outputs` after every step (rows)."""
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave
    fmu_path = str(TARGET / "fmus" / f"{ident}.fmu")
    md = read_model_description(fmu_path)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=extract(fmu_path),
                    modelIdentifier=md.coSimulation.modelIdentifier, instanceName="bench")
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0, tolerance=tolerance)
    fmu.enterInitializationMode()
    fmu.setInteger([vr[variant_name]], [variant])
    for name, value in (booleans or {}).items():
        fmu.setBoolean([vr[name]], [value])
    fmu.exitInitializationMode()
    names, _, _ = inputs(0.0)
    u = [vr[k] for k in names]
    out = [vr[k] for k in outputs]
    rows = []
    for i in range(n):
        t = i * H
        _, x, dx = inputs(t)
        fmu.setReal(u, list(x))
        fmu.setRealInputDerivatives(u, [1] * len(u), list(dx))
        fmu.doStep(t, H)
        rows.append(fmu.getReal(out))
    fmu.terminate()
    fmu.freeInstance()
    return np.array(rows)


def rust_cpu_seconds(ident, variant_name, variant, baseline, inputs, runs=10):
    """CPU seconds spent in the `variant`'s fmi2DoStep over the 10 s run at the default
    settings: `cosim run` of the FMU alone on the input table of `inputs` (1 ms rows,
    `--interpolate-inputs`: the slopes to the next row as input derivatives), minus the same run
    of the `baseline` variant, whose step is algebraic (the master, the table and the CSV
    cancel). Each the best of `runs`."""
    import tempfile
    cosim = TARGET / "release" / "cosim"
    names, _, _ = inputs(0.0)
    t = np.arange(STEPS + 1) * H
    with tempfile.TemporaryDirectory() as d:
        table = pathlib.Path(d) / "inputs.csv"
        rows = np.array([inputs(x)[1] for x in t])
        np.savetxt(table, np.c_[t, rows], delimiter=",", header=",".join(("time",) + tuple(names)),
                   comments="", fmt="%.17g")

        def best(v):
            cmd = [str(cosim), "run", str(TARGET / "fmus" / f"{ident}.fmu"), "--set", f"{variant_name}={v}",
                   "--input", str(table), "--interpolate-inputs", "--stop", str(STEPS * H), "--step", str(H),
                   "--record", names[0], "--out", str(pathlib.Path(d) / "out.csv")]
            result = float("inf")
            for _ in range(runs):
                before = resource.getrusage(resource.RUSAGE_CHILDREN)
                subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
                after = resource.getrusage(resource.RUSAGE_CHILDREN)
                result = min(result, after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime)
            return result
        total, base = best(variant), best(baseline)
    print(f"  cosim run, {ident} variant {variant}: {total * 1e3:.1f} ms CPU, variant {baseline}: {base * 1e3:.1f} ms")
    return max(total - base, 1e-9)


def radau_smooth(rhs, y0, atol_scale, rtol, n=STEPS):
    """One solve_ivp(Radau) over the run with the smooth inputs of `rhs(t, y)`; states at the
    grid (columns), CPU seconds, right-hand sides."""
    c0 = time.process_time()
    sol = solve_ivp(rhs, (0.0, n * H), y0, method="Radau", t_eval=GRID[:n], rtol=rtol, atol=rtol * atol_scale)
    assert sol.success, sol.message
    return sol.y.T, time.process_time() - c0, sol.nfev


def radau_same_inputs(rhs_inputs, inputs, y0, atol_scale, rtol, n=STEPS):
    """solve_ivp(Radau) restarted at every communication point with the FMU's inputs:
    `rhs_inputs(y, x)` with `x` the input vector, `inputs(t) -> (names, x, dx)`."""
    y, rows, nfev = np.asarray(y0, float), [], 0
    c0 = time.process_time()
    for i in range(n):
        t0 = i * H
        _, x0, dx0 = inputs(t0)
        x0, dx0 = np.asarray(x0), np.asarray(dx0)
        sol = solve_ivp(lambda t, yy: rhs_inputs(yy, x0 + dx0 * (t - t0)), (t0, t0 + H), y,
                        method="Radau", rtol=rtol, atol=rtol * atol_scale)
        assert sol.success, sol.message
        y = sol.y[:, -1]
        rows.append(y)
        nfev += sol.nfev
    return np.array(rows), time.process_time() - c0, nfev


def errors(f, f_ref, z, period):
    """(peak, energy of the last cycle, trajectory) errors of the force `f` against `f_ref`
    on the grid; `z` is the displacement the force works against, `period` in steps."""
    peak_ref = np.max(np.abs(f_ref))
    e = lambda g: np.trapezoid(g[-period - 1:], z[-period - 1:])
    return (abs(np.max(np.abs(f)) - peak_ref) / peak_ref,
            abs(e(f) - e(f_ref)) / abs(e(f_ref)),
            np.max(np.abs(f - f_ref)) / peak_ref)


def fmt(err):
    return f"peak {err[0]:.1e}, energy {err[1]:.1e}, trajectory {err[2]:.1e}"


def ladder(label, run, f_of, f_ref, z, period, target, t_rust):
    """Runs `run(rtol) -> (states, cpu, nfev)` down the ladder until the peak and energy errors
    are both within `target`; prints each rung and returns (rtol, cpu, errors) or None."""
    for rtol in LADDER:
        Y, cpu, nfev = run(rtol)
        err = errors(f_of(Y), f_ref, z, period)
        print(f"  SciPy Radau ({label}) rtol {rtol:.0e}: {cpu:8.2f} s CPU, {nfev:8d} rhs, {fmt(err)}")
        if err[0] <= target[0] and err[1] <= target[1]:
            print(f"  equal accuracy ({label}): SciPy rtol {rtol:.0e}, {cpu:.2f} s against the FMU's "
                  f"{t_rust * 1e3:.1f} ms: SciPy / Rust = {cpu / t_rust:.0f}")
            return rtol, cpu, err
    print(f"  ({label}) no tolerance of the ladder reached the FMU's accuracy")
    return None


def fmu(m, tolerance=None, n=STEPS):
    """The FMU of the case `m` (a model script) with its inputs, at `tolerance`."""
    booleans = {"conserve_mass": True} if m.CONSERVE_MASS else {}
    return fmu_run(m.IDENT, m.VARIANT_NAME, m.VARIANT, m.inputs, m.OUTPUTS, tolerance, n, booleans)


def check(m, T):
    """The FMU and the SciPy model of `m` with the same inputs at rtol 1e-10 over T seconds."""
    n = int(round(T / H))
    ref = fmu(m, 1e-10, n)
    Y, cpu, _ = radau_same_inputs(m.rhs_inputs, m.inputs, m.Y0, m.NOMINAL, 1e-10, n)
    peak = np.max(np.abs(ref[:, 0]))
    print(f"agreement over {T} s, rtol 1e-10 both, the FMU's inputs (conserve_mass = {m.CONSERVE_MASS}): "
          f"{m.OUTPUTS[0]} {np.max(np.abs(m.forces(Y) - ref[:, 0])) / peak:.1e} of its peak; "
          + ", ".join(f"{m.OUTPUTS[j]} {np.max(np.abs(Y[:, i] - ref[:, j])) / np.ptp(ref[:, j]):.1e}"
                      for j, i in enumerate(m.STATE_OF_OUTPUT, start=1))
          + f" of its range ({cpu:.0f} s)")
    f_smooth = m.forces(radau_smooth(m.rhs, m.Y0, m.NOMINAL, 1e-10, n)[0])
    print(f"  the same with the exact sinusoid instead: {m.OUTPUTS[0]} "
          f"{np.max(np.abs(f_smooth - ref[:, 0])) / peak:.1e}, peak {abs(np.max(np.abs(f_smooth)) - peak) / peak:.1e}")


def main(m):
    """The command line of a model script `m`: `--check [T]`, `--conserve-mass`, else the
    comparison at equal accuracy."""
    ap = argparse.ArgumentParser(description=m.__doc__.split("\n")[0])
    ap.add_argument("--check", type=float, nargs="?", const=1.0, help="only the agreement over T s")
    ap.add_argument("--conserve-mass", action="store_true", help="both with the mass balance")
    args = ap.parse_args()
    m.CONSERVE_MASS = args.conserve_mass
    if args.check:
        return check(m, args.check)
    z = m.displacement(GRID)
    ref = fmu(m, 1e-10)[:, 0]
    err_rust = errors(fmu(m)[:, 0], ref, z, m.PERIOD)
    t_rust = rust_cpu_seconds(m.IDENT, m.VARIANT_NAME, m.VARIANT, m.BASELINE, m.inputs)
    print(f"FMU, variant {m.VARIANT}, default settings: {t_rust * 1e3:.1f} ms CPU for 10,000 steps "
          f"({t_rust / STEPS * 1e6:.2f} us per step, {STEPS * H / t_rust:.0f} x real time); "
          f"against the FMU at rtol 1e-10: {fmt(err_rust)}")
    print("same inputs (the FMU's, restarted every 1 ms), against the FMU at rtol 1e-10:")
    ladder("same inputs", lambda r: radau_same_inputs(m.rhs_inputs, m.inputs, m.Y0, m.NOMINAL, r),
           m.forces, ref, z, m.PERIOD, err_rust, t_rust)
    Y, cpu, _ = radau_smooth(m.rhs, m.Y0, m.NOMINAL, 1e-10)
    print(f"smooth (one call, the exact sinusoid), against SciPy at rtol 1e-10 ({cpu:.0f} s CPU):")
    ladder("smooth", lambda r: radau_smooth(m.rhs, m.Y0, m.NOMINAL, r), m.forces, m.forces(Y), z, m.PERIOD,
           err_rust, t_rust)
