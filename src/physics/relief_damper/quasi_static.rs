//! The quasi-static valve characteristic variant 5 approaches.

use super::super::damper::DamperParams;
use super::super::elements::{jet_velocity, port_opening_area};
use super::Valve;

/// Quasi-static relief-valve damper: incompressible fluid, massless spool in equilibrium
/// `y = a_r p_12 / k_r` (4.6) and (4.15) with `ydot = 0`, continuity of chamber I (4.21):
/// `A_p zdot = Q_or(p_12) + C_dr a_e(y - Y_0) u(p_12)`, solved for `p_12` by bisection: the
/// limit variant 5 approaches as the fluid stiffens and the spools get lighter (the ideal
/// limiter (3.31) plus the droop `k_r s / a_r`), for `zdot >= 0`.
pub fn quasi_static_p_12(d: &DamperParams, v: &Valve, zdot: f64) -> f64 {
    let residual = |p: f64| {
        let (u, _) = jet_velocity(d.rho, p, d.u_t);
        let (a_e, _) = port_opening_area(v.a_r * p / v.k_r - v.Y_0(), v.R_r, v.L_r);
        d.A_p * zdot - (d.n_f64() * d.C_d1 * d.a_1 + v.C_dr * a_e) * u
    };
    let (mut lo, mut hi) = (0.0, 1e8);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if residual(mid) > 0.0 {
            lo = mid
        } else {
            hi = mid
        }
    }
    0.5 * (lo + hi)
}
