"""Speed comparison: TunableDamper variant 5 (the Rust FMU, its stiff Rosenbrock integrator
inside fmi2DoStep at the default settings) against the same equations in SciPy's
solve_ivp(Radau), at equal accuracy.

Run: `cargo xtask fmus` and `cargo build --release -p cosim`, then
`.venv/bin/python benches/damper_scipy.py` (FMPy, NumPy, SciPy; about 110 s of SciPy CPU with
the FMU's inputs, about 7 minutes more for the smooth reference). `--check [T]` only compares
the two models over the first T seconds (default 1) with the same inputs at rtol 1e-10,
`--conserve-mass` both with the mass balance of the compliant chambers.

Case: z = 0.05 sin(2 pi 5 t), 10 s in 1 ms communication steps with input derivatives, Tables
4.1/4.2 (the FMU defaults). The SciPy model is an independent transcription of the equations of
src/physics/relief_damper/ (model.rs, params.rs) with the element laws of
src/physics/elements.rs and the static balance and tuning rule of src/physics/damper/, so the
agreement also cross-checks the Rust implementation. The inputs, the errors, the equal-accuracy
choice and the times: benches/scipy_common.py.
"""

import sys

import numpy as np
from scipy.optimize import brentq

import scipy_common as sc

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
PERIOD = 200                                       # steps of one input cycle (0.2 s)
CONSERVE_MASS = False                              # the FMU's conserve_mass (default false)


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


def inputs(t):
    """The FMU's inputs at t and their derivatives (the sinusoid's slope and curvature)."""
    s, c = np.sin(W * t), np.cos(W * t)
    return ("z", "zdot"), (0.05 * s, 0.05 * W * c), (0.05 * W * c, -0.05 * W * W * s)


def rhs(t, y):
    """The smooth problem: the exact sinusoid."""
    return rhs_inputs(y, (0.05 * np.sin(W * t), 0.05 * W * np.cos(W * t)))


def rhs_inputs(y, u):
    """Right-hand side at the inputs u = (z, zdot): model.rs `ReliefDamperModel::evaluate`."""
    z, zdot = u
    p_1, p_2, V_cy, y_c, v_c, y_e, v_e = y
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
    # Mass balance (conserve_mass): the flows into chamber II carry the density of chamber I
    # (r_12) and of the gas-side liquid at p_0 (r_32), rho(p) = rho_0 exp(p / beta).
    r_12, r_32 = (np.exp((p_1 - p_2) / beta), np.exp((p_0 - p_2) / beta)) if CONSERVE_MASS else (1.0, 1.0)
    N_2 = r_12 * (Q_or + Q_v) + r_32 * Q_cy - (A_p + A_r) * zdot + a_r * v_c - a_r * v_e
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
Y0 = [p_0, p_0, 0.0, 0.0, 0.0, 0.0, 0.0]
OUTPUTS = ["f", "p_1", "p_2", "y_c", "y_e"]
STATE_OF_OUTPUT = [0, 1, 3, 5]                     # the state of each output after f


def forces(Y):
    return np.array([force(y) for y in Y])


IDENT, VARIANT_NAME, VARIANT, BASELINE = "TunableDamper", "damper_model", 5, 1   # 1: algebraic


def displacement(t):
    return 0.05 * np.sin(W * t)


if __name__ == "__main__":
    sc.main(sys.modules[__name__])
