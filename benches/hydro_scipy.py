"""Variant 4 of HydroPneumaticSuspension (tunable interconnected struts of higher order,
thesis (6.86)-(6.132) with the readings of src/physics/hydropneumatic.rs) written out again
in NumPy and solved with SciPy's solve_ivp(Radau) under z_l = -z_r = 0.02 sin(2 pi 2 t),
10 s; compared with the Rust model at equal accuracy.

Run from the repository root: `python benches/hydro_scipy.py` (needs cargo; the Rust side
runs `cargo bench --bench hydropneumatic` with HYDRO_BENCH_OUT set, which times 10 s at 1 ms
communication steps for rtol 1e-4, 1e-6, 1e-8). Accuracy: max |f_r - f_ref| / max |f_ref| on
the 1 ms grid against a Radau solution at rtol 1e-10. SciPy is given its best case: one
solve_ivp call over the whole 10 s with the input as a smooth function of time (no restarts at
communication points) and dense output at the grid. Prints the CPU-time ratio.
"""
import json, os, pathlib, subprocess, sys, tempfile, time
import numpy as np
from scipy.integrate import solve_ivp

ROOT = pathlib.Path(__file__).resolve().parents[1]
# Tables 6.1-6.4, 4.2 (R_r, L_r) and the regularizations of the Rust model (same defaults).
W = 1460 * 9.81 / 2; rho, mu, D, L, C_d, gam, p_at = 797.0, 0.006, 0.02, 1.2, 0.7, 1.4, 101300.0
A_c, A_r, a_2, p_a, V_a = 9.5e-3, 5.0e-3, 5.1e-5, 12e5, 1.5e-3
beta, a_r, m_r, k_r, c_r, V_r01, V_r02, l_1, l_2 = 6.9e8, 5.5e-4, 0.05, 3000.0, 9.7, 5e-5, 5e-5, 0.25, 0.25
R_r, L_r, nu, X_1, p_lam = 0.0025, 0.02, 1.0, 0.0125, 1000.0
s_stop, k_stop = L_r + 2 * R_r, 100 * 3000.0
A_a = A_c - A_r
# Static equilibrium (6.30)-(6.39), symmetric axle: p_0 (A_c - A_a) = W.
p_0 = W / (A_c - A_a)
V_0 = V_a * ((p_a + p_at) / (p_0 + p_at)) ** (1 / gam)
X_st = (V_a - V_0) / (A_c - A_a)
G = np.pi * D ** 4 / (128 * mu * L)                                 # (6.42)
p_23_0 = nu * gam * (p_0 + p_at) * A_r * X_1 / V_0                 # tuning rule
Y_0 = p_23_0 * a_r / k_r                                           # (4.15)
w = 2 * np.pi * 2.0


def port(s):
    """Relief port area (4.31)-(4.40)."""
    full = np.pi * R_r ** 2 + 2 * R_r * L_r
    if s <= 0: return 0.0
    if s <= R_r:
        x1 = R_r - s; x2 = np.sqrt(max(R_r ** 2 - x1 ** 2, 0)); return np.arctan2(x2, x1) * R_r ** 2 - x1 * x2
    if s <= L_r + R_r: return 0.5 * np.pi * R_r ** 2 + 2 * R_r * (s - R_r)
    if s <= L_r + 2 * R_r:
        x3 = s - L_r - R_r; x4 = np.sqrt(max(R_r ** 2 - x3 ** 2, 0)); return full - (np.arctan2(x4, x3) * R_r ** 2 - x3 * x4)
    return full


def inputs(t):
    z, zd = 0.02 * np.sin(w * t), 0.02 * w * np.cos(w * t)
    return (-z, z), (-zd, zd)


def rhs(t, y):
    z, zd = inputs(t)
    y = y.reshape(2, 5)
    dy = np.empty((2, 5)); Qp = [0.0, 0.0]; side = []
    for s in range(2):
        p1, p2, V23, ys, v = y[s]
        p3 = (p_0 + p_at) * (V_0 / (V_0 - V23)) ** gam - p_at
        V1 = (l_1 + X_st - z[s]) * A_a + V_r01
        V2 = (l_2 - X_st + z[s]) * A_c + V_r02 + 2 * a_r * ys
        p23 = p2 - p3
        g = np.sqrt(2 / rho) * p23 / (p23 ** 2 + p_lam ** 2) ** 0.25
        Q23 = C_d * (a_2 + port(abs(ys) - Y_0)) * g + 2 * a_r * v
        Qp[s] = G * (p2 - y[1 - s][0])                              # II_s -> I_o
        ex = abs(ys) - (Y_0 + s_stop)
        F = k_stop * ex * np.sign(ys) if ex > 0 else 0.0
        side.append((V1, V2, Q23))
        dy[s, 2], dy[s, 3], dy[s, 4] = Q23, v, (a_r * p23 - c_r * v - k_r * ys - F) / m_r
    for s in range(2):
        V1, V2, Q23 = side[s]
        dy[s, 0] = beta / V1 * (Qp[1 - s] + A_a * zd[s])           # (6.115)
        dy[s, 1] = -beta / V2 * (Q23 + Qp[s] + A_c * zd[s])        # (6.117)
    return dy.ravel()


def force_r(y):
    return -((y[6] - p_0) * A_c - (y[5] - p_0) * A_a)


def radau(rtol, t_grid):
    y0 = np.array([p_0, p_0, 0, 0, 0] * 2, float)
    atol = rtol * np.array([1e6, 1e6, 1e-4, 1e-2, 1.0] * 2)         # as nominal_magnitudes
    c0 = time.process_time()
    sol = solve_ivp(rhs, (0, t_grid[-1]), y0, method="Radau", rtol=rtol, atol=atol, t_eval=t_grid)
    return time.process_time() - c0, force_r(sol.y), sol.nfev


def main():
    t = np.arange(1, 10001) * 1e-3
    with tempfile.TemporaryDirectory() as d:
        out = pathlib.Path(d) / "rust.json"
        env = dict(os.environ, HYDRO_BENCH_OUT=str(out), CARGO_BUILD_JOBS="1")
        subprocess.run(["cargo", "bench", "--bench", "hydropneumatic"], cwd=ROOT, env=env, check=True,
                       stdout=subprocess.DEVNULL)
        rust = json.loads(out.read_text())
    _, f_ref, _ = radau(1e-10, t)
    peak = np.max(np.abs(f_ref))
    err = lambda f: np.max(np.abs(np.asarray(f) - f_ref)) / peak
    print(f"reference: Radau rtol 1e-10, peak |f_r| = {peak:.1f} N")
    for key in ["1e-4", "1e-6", "1e-8"]:
        r = rust[key]
        print(f"Rust ROS34PW2 rtol {key}: {r['seconds'] * 1e3:8.2f} ms, {10 / r['seconds']:7.0f} x real time, error {err(r['f_r']):.2e}")
    e_rust = err(rust["1e-4"]["f_r"])
    for rtol in [1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8]:
        cpu, f, nfev = radau(rtol, t)
        e = err(f)
        print(f"SciPy Radau rtol {rtol:.0e}: {cpu * 1e3:8.1f} ms CPU, {nfev} rhs calls, error {e:.2e}")
        if e <= e_rust:
            print(f"equal accuracy (error <= {e_rust:.2e} of Rust at rtol 1e-4): "
                  f"SciPy/Rust time ratio = {cpu / rust['1e-4']['seconds']:.0f}")
            return
    print("SciPy did not reach the Rust accuracy")


if __name__ == "__main__":
    sys.exit(main())
