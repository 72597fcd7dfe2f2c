"""Speed comparison: TunableDamper variant 5 (Rust FMU, ROS34PW2 Rosenbrock inside
fmi2DoStep) against the same equations in SciPy's solve_ivp(Radau), at equal accuracy.

Run: `cargo xtask fmus`, then `python benches/damper_scipy.py` (FMPy, NumPy, SciPy).

Case: z = 0.05 sin(2 pi 5 t), 10 s simulated, Tables 4.1/4.2 (the FMU defaults).
* Reference: the SciPy model below at rtol 1e-7 (peak force within ~4e-6 of rtol 1e-6 and
  1e-4, so well converged; a tighter reference costs minutes).  Runtime: ~3-5 minutes.
* Rust: the FMU through FMPy's FMU2Slave, 1 ms communication steps with input derivatives,
  default tolerance (1e-4). Its accuracy is the error of the peak force against the
  reference. Its time is the FMPy loop time with variant 5 minus the same loop with variant
  1, whose doStep is algebraic (< 0.2 us): what remains is the time spent inside the
  variant-5 doStep (the Python/ctypes overhead of the loop cancels).
* Times are CPU seconds of this process (`time.process_time`, the FMU runs in it), so that a
  loaded machine does not distort the ratio.
* SciPy: one solve_ivp(Radau) call over the 10 s (the smooth input: no restarts, the most
  favourable setting for SciPy), finite-difference Jacobian, tolerance chosen from a ladder as
  the loosest whose peak-force error is not larger than the Rust error.
Prints the times and the ratio SciPy / Rust. The SciPy model is an independent transcription
of the equations of src/physics/relief_damper.rs, so the peak-force agreement also
cross-checks the Rust implementation.
"""

import os
import pathlib
import time

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

ROOT = pathlib.Path(__file__).resolve().parents[1]
FMU = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target")) / "fmus" / "TunableDamper.fmu"

# Tables 4.1, 4.2 (SI), plus the documented non-thesis defaults of the FMU.
m, k, rho, A_p, A_r, C_d1, C_d2 = 365.0, 18730.0, 797.0, 2.5e-3, 3.14e-4, 0.7, 0.7
a_1, a_2, n, gamma, p_at, p_a, V_a, l, X_1, g = 3.14e-6, 6.28e-6, 4, 1.4, 101300.0, 15e5, 3.0e-4, 0.4, 0.05, 9.81
m_r, k_r, c_r, a_r, R_r, L_r, C_dr = 0.056, 2000.0, 8.5, 2.0e-4, 0.0025, 0.02, 0.7
beta, V_ro = 6.9e8, 5e-6
u_t = 10 * 2e-5 / np.sqrt(4 * a_1 / np.pi)          # Re_t = 10, nu_k = 2e-5 m^2/s: 0.10 m/s
k_stop = 1e6
c_stop = 2 * np.sqrt(k_stop * m_r)
RAMP = 1e-6

V_0 = brentq(lambda V: k * (V_a - V) / A_r + (p_a * (V_a / V) ** gamma - p_at) * A_r - m * g,
             1e-3 * V_a, V_a, xtol=1e-20, rtol=1e-15)                        # (3.5)-(3.7)
X_st, p_0 = (V_a - V_0) / A_r, p_a * (V_a / V_0) ** gamma
ratio = (C_d1 * n * a_1 * A_r / (C_d2 * a_2 * A_p)) ** 2                       # (3.28)
p_12_0 = k * X_1 / (A_p + ratio * A_r)                                          # (3.36)
Y_0 = p_12_0 * a_r / k_r                                                        # (4.15)
y_max = Y_0 + 0.033

W = 2 * np.pi * 5.0
T_END, H = 10.0, 1e-3


def port_area(s):
    """(4.31)-(4.40)."""
    if s <= 0:
        return 0.0
    if s <= R_r:
        x1 = R_r - s
        x2 = np.sqrt(max(R_r * R_r - x1 * x1, 0.0))
        return np.arctan2(x2, x1) * R_r * R_r - x1 * x2
    if s <= L_r + R_r:
        return 0.5 * np.pi * R_r * R_r + 2 * R_r * (s - R_r)
    if s <= L_r + 2 * R_r:
        x3 = s - (L_r + R_r)
        x4 = np.sqrt(max(R_r * R_r - x3 * x3, 0.0))
        return np.pi * R_r * R_r - (np.arctan2(x4, x3) * R_r * R_r - x3 * x4) + 2 * R_r * L_r
    return np.pi * R_r * R_r + 2 * R_r * L_r


def jet(dp):
    """Jet velocity of dp = rho/2 u (|u| + u_t)."""
    q = abs(dp) / rho
    return np.sign(dp) * 4 * q / (u_t + np.sqrt(u_t * u_t + 8 * q))


def contact(d, ddot):
    if d <= 0:
        return 0.0
    return max(k_stop * d + c_stop * ddot * d / (d + RAMP), 0.0)


def rhs(t, y):
    p_1, p_2, V_cy, y_c, v_c, y_e, v_e = y
    s, c = np.sin(W * t), np.cos(W * t)
    z, zdot = 0.05 * s, 0.05 * W * c
    V_3 = max(V_0 + V_cy, 1e-4 * V_0)
    p_3 = p_0 * (V_0 / V_3) ** gamma                                               # (4.43)
    p_12, p_32 = p_1 - p_2, p_3 - p_2
    u12, u32 = jet(p_12), jet(p_32)
    Q_or = n * C_d1 * a_1 * u12                                                    # (4.12)
    Q_v = C_dr * (port_area(y_c - Y_0) + port_area(y_e - Y_0)) * u12              # (4.14)
    Q_cy = C_d2 * a_2 * u32                                                        # (4.16)
    V_1 = max((X_st - z) * A_p + V_ro + a_r * y_c - a_r * y_e, 1e-12)              # (4.20)
    V_2 = max((l - X_st + z) * (A_p + A_r) + V_ro - a_r * y_c + a_r * y_e, 1e-12)  # (4.25)
    N_1 = A_p * zdot - Q_or - Q_v - a_r * v_c + a_r * v_e
    N_2 = Q_or + Q_v + Q_cy - (A_p + A_r) * zdot + a_r * v_c - a_r * v_e
    acc = []
    for sign, pos, vel in [(1.0, y_c, v_c), (-1.0, y_e, v_e)]:                    # (4.6)-(4.9)
        f = sign * a_r * p_12 - c_r * vel - k_r * pos + contact(-pos, -vel) - contact(pos - y_max, vel)
        acc.append(f / m_r)
    return [beta / V_1 * N_1, beta / V_2 * N_2, Q_cy, v_c, acc[0], v_e, acc[1]]    # (4.21), (4.26), (4.30)


def force(y):
    p_1, p_2, V_cy = y[0], y[1], y[2]
    p_3 = p_0 * (V_0 / np.maximum(V_0 + V_cy, 1e-4 * V_0)) ** gamma
    return (p_1 - p_2) * A_p + (p_3 - p_2) * A_r + (p_0 - p_3) * A_r               # (4.3)-(4.5)


NOMINAL = np.array([p_12_0, p_12_0, A_r * X_1, R_r, R_r * np.sqrt(k_r / m_r), R_r, R_r * np.sqrt(k_r / m_r)])
T_EVAL = np.arange(1, int(round(T_END / H)) + 1) * H


def scipy_run(rtol):
    y0 = [p_0, p_0, 0.0, 0.0, 0.0, 0.0, 0.0]
    t0 = time.process_time()
    sol = solve_ivp(rhs, (0.0, T_END), y0, method="Radau", t_eval=T_EVAL, rtol=rtol, atol=rtol * NOMINAL)
    elapsed = time.process_time() - t0
    assert sol.success, sol.message
    return float(np.max(np.abs(force(sol.y)))), elapsed, sol.nfev


def fmu_run(model, tolerance=None):
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave
    md = read_model_description(str(FMU))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=extract(str(FMU)),
                    modelIdentifier=md.coSimulation.modelIdentifier, instanceName="bench")
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0, tolerance=tolerance)
    fmu.enterInitializationMode()
    fmu.setInteger([vr["damper_model"]], [model])
    fmu.exitInitializationMode()
    u, f = [vr["z"], vr["zdot"]], [vr["f"]]
    steps = int(round(T_END / H))
    ts = np.arange(steps) * H
    s, c = np.sin(W * ts), np.cos(W * ts)
    peak = 0.0
    t0 = time.process_time()
    for i in range(steps):
        fmu.setReal(u, [0.05 * s[i], 0.05 * W * c[i]])
        fmu.setRealInputDerivatives(u, [1, 1], [0.05 * W * c[i], -0.05 * W * W * s[i]])
        fmu.doStep(ts[i], H)
        peak = max(peak, abs(fmu.getReal(f)[0]))
    elapsed = time.process_time() - t0
    fmu.terminate()
    fmu.freeInstance()
    return peak, elapsed


def main():
    assert FMU.is_file(), f"{FMU} missing: run `cargo xtask fmus`"
    ref, t_ref, _ = scipy_run(1e-7)
    print(f"reference (Radau rtol 1e-7): peak |f| = {ref:.4f} N ({t_ref:.1f} s)")
    tight, _ = fmu_run(5, 1e-10)
    print(f"Rust FMU, variant 5, rtol 1e-10: peak |f| = {tight:.4f} N, {abs(tight - ref) / ref:.2e} from the SciPy reference")
    peak5, t5 = fmu_run(5)
    _, t1 = fmu_run(1)
    t_rust = max(min(t5 - t1, t5), 1e-9)
    err_rust = abs(peak5 - ref) / ref
    print(f"Rust FMU, variant 5, rtol 1e-4: peak |f| = {peak5:.4f} N, error {err_rust:.2e}; "
          f"FMPy loop {t5 * 1e3:.1f} ms, minus variant-1 loop {t1 * 1e3:.1f} ms = {t_rust * 1e3:.1f} ms "
          f"in doStep ({t_rust / T_END * 1e6 / 1e3:.2f} us per step, {T_END / t_rust:.0f} x real time)")
    chosen = None
    for rtol in [1e-2, 3e-3, 1e-3, 3e-4, 1e-4, 3e-5, 1e-5, 3e-6, 1e-6, 3e-7, 1e-7]:
        peak, elapsed, nfev = scipy_run(rtol)
        err = abs(peak - ref) / ref
        print(f"  SciPy Radau rtol {rtol:.0e}: peak error {err:.2e}, {elapsed:.2f} s, {nfev} rhs evaluations")
        if err <= err_rust:
            chosen = (rtol, elapsed)
            break
    if chosen is None:
        print("no SciPy tolerance in the ladder reached the Rust accuracy")
        return
    rtol, elapsed = chosen
    print(f"equal accuracy: SciPy Radau rtol {rtol:.0e} takes {elapsed:.2f} s, Rust {t_rust * 1e3:.1f} ms: "
          f"ratio SciPy / Rust = {elapsed / t_rust:.0f}")


if __name__ == "__main__":
    main()
