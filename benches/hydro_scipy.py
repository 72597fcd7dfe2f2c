"""Speed comparison: HydroPneumaticSuspension variant 4 (tunable interconnected struts of
higher order; the Rust FMU, its stiff Rosenbrock integrator inside fmi2DoStep at the default
settings) against the same equations in SciPy's solve_ivp(Radau), at equal accuracy.

Run: `cargo xtask fmus` and `cargo build --release -p cosim`, then
`.venv/bin/python benches/hydro_scipy.py` (FMPy, NumPy, SciPy; about 46 s of SciPy CPU with the
FMU's inputs, about 2 minutes more for the smooth reference). `--check [T]` only compares the
two models over the first T seconds (default 1) with the same inputs at rtol 1e-10,
`--conserve-mass` both with the mass balance.

Case: z_l = -z_r = 0.02 sin(2 pi 2 t), 10 s in 1 ms communication steps with input
derivatives, the FMU defaults (Tables 6.1-6.4, R_r and L_r of Table 4.2). The SciPy model is an
independent transcription of thesis (6.86)-(6.132) with the readings and regularizations of
src/physics/hydropneumatic/ (compliant.rs, laws.rs, params.rs, statics.rs) and the element laws
of src/physics/elements.rs. The inputs, the errors, the equal-accuracy choice and the times:
benches/scipy_common.py. The force compared is f_r.
"""
import sys

import numpy as np

import scipy_common as sc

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
    """The FMU's inputs at t and their derivatives."""
    s, c = np.sin(w * t), np.cos(w * t)
    z, zd, zdd = 0.02 * s, 0.02 * w * c, -0.02 * w * w * s
    return ("z_l", "zdot_l", "z_r", "zdot_r"), (-z, -zd, z, zd), (-zd, -zdd, zd, zdd)


def rhs(t, y):
    """The smooth problem: the exact sinusoids."""
    return rhs_inputs(y, inputs(t)[1])


def rhs_inputs(y, u):
    """Right-hand side at the inputs u = (z_l, zdot_l, z_r, zdot_r): compliant.rs
    `HydroStruts::evaluate_compliant`."""
    z, zd = (u[0], u[2]), (u[1], u[3])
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
        # Mass balance (conserve_mass): the orifice flows reach the incompressible liquid of
        # III at the density ratio q_3 = rho(p_2) / rho(p_0), rho(p) = rho_0 exp(p / beta).
        q_3 = np.exp((p2 - p_0) / beta) if CONSERVE_MASS else 1.0
        dy[s, 2] = q_3 * (Q23 - 2 * a_r * v) + 2 * a_r * v          # (6.121), (6.122)
        dy[s, 3], dy[s, 4] = v, (a_r * p23 - c_r * v - k_r * ys - F) / m_r   # (6.129)-(6.132)
    for s in range(2):
        V1, V2, Q23 = side[s]
        # Mass balance: the pipe inflow into I_s at r_1 = rho(p_2o) / rho(p_1s).
        r_1 = np.exp((y[1 - s][1] - y[s][0]) / beta) if CONSERVE_MASS else 1.0
        dy[s, 0] = beta / V1 * (r_1 * Qp[1 - s] + A_a * zd[s])     # (6.115)
        dy[s, 1] = -beta / V2 * (Q23 + Qp[s] + A_c * zd[s])        # (6.117)
    return dy.ravel()


def force_r(y):
    """f_r, tension positive: minus (6.126) with the static push removed (laws.rs)."""
    return -((y[6] - p_0) * A_c - (y[5] - p_0) * A_a)


def forces(Y):
    return force_r(Y.T)


PERIOD = 500                                       # steps of one input cycle (0.5 s)
CONSERVE_MASS = False                              # the FMU's conserve_mass (default false)
NOMINAL = np.array([1e6, 1e6, 1e-4, 1e-2, 1.0] * 2)   # HydroStruts::nominal_magnitudes
Y0 = np.array([p_0, p_0, 0, 0, 0] * 2, float)
OUTPUTS = ["f_r", "p_1r", "p_2r", "p_1l", "p_2l"]
STATE_OF_OUTPUT = [5, 6, 0, 1]                     # the state of each output after f_r


IDENT, VARIANT_NAME, VARIANT, BASELINE = "HydroPneumaticSuspension", "suspension_model", 4, 2   # 2: kinematic


def displacement(t):
    return 0.02 * np.sin(w * t)                    # z_r, the deflection f_r works against


if __name__ == "__main__":
    sc.main(sys.modules[__name__])
