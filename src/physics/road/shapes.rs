//! Deterministic road profiles: the rounded step (3.38)-(3.40), the harmonic input with optional
//! sweep, the half-round bump (5.10)-(5.11), and the wheelbase delay tau = l_fr / v of (5.36).
#![allow(non_snake_case)]

use super::*;

/// Rear-wheel time delay tau = l_fr / v (5.36), l_fr the wheelbase (m), v the speed (m/s).
pub fn wheelbase_delay(l_fr: f64, v: f64) -> PResult<f64> {
    require_non_negative("l_fr", l_fr)?;
    require_positive("v", v)?;
    Ok(l_fr / v)
}

/// Rounded step (3.38) with its derivatives (3.39), (3.40); zero for t < 0.
///
/// x_1 = X_max [1 - e^(-eta omega_n t) (1 + eta omega_n t)],
/// xdot_1 = X_max omega_n eta e^(-eta omega_n t) (eta omega_n t),
/// xddot_1 = X_max omega_n^2 eta^2 e^(-eta omega_n t) (1 - eta omega_n t).
/// (3.39) and (3.40) as printed are the exact derivatives of (3.38). The acceleration
/// jumps from 0 to X_max (eta omega_n)^2 at t = 0, as in the thesis. Peak velocity
/// X_max eta omega_n / e at t = 1/(eta omega_n).
pub fn rounded_step(X_max: f64, eta: f64, omega_n: f64, t: f64) -> RoadPoint {
    if t < 0.0 {
        return RoadPoint::default();
    }
    let a = eta * omega_n;
    let at = a * t;
    let decay = (-at).exp();
    RoadPoint {
        x_r: X_max * (1.0 - decay * (1.0 + at)),
        xdot_r: X_max * a * decay * at,
        xddot_r: X_max * a * a * decay * (1.0 - at),
    }
}

/// Phase phi (rad), angular frequency dphi/dt (rad/s) and d^2 phi/dt^2 of the harmonic input.
///
/// Fixed frequency: phi = 2 pi f_exc t. Logarithmic sweep (f_end > 0, t_sweep = T > 0):
/// f(t) = f_exc k^(t/T), k = f_end/f_exc, for 0 <= t <= T; f_exc before, f_end after. The
/// phase is the integral of 2 pi f, phi = 2 pi f_exc T (k^(t/T) - 1)/ln k (written with
/// expm1 so that k -> 1 is exact), so the profile is smooth; only d^2 phi/dt^2 jumps at 0, T.
pub fn harmonic_phase(f_exc: f64, f_end: f64, t_sweep: f64, t: f64) -> (f64, f64, f64) {
    let sweep = f_end > 0.0 && t_sweep > 0.0 && f_exc > 0.0 && f_end != f_exc;
    if !sweep || t <= 0.0 {
        return (TAU * f_exc * t, TAU * f_exc, 0.0);
    }
    let ln_k = (f_end / f_exc).ln();
    let sweep_phase = |s: f64| TAU * f_exc * t_sweep * (ln_k * s).exp_m1() / ln_k;
    if t <= t_sweep {
        let f = f_exc * (ln_k * t / t_sweep).exp();
        (sweep_phase(t / t_sweep), TAU * f, TAU * f * ln_k / t_sweep)
    } else {
        (
            sweep_phase(1.0) + TAU * f_end * (t - t_sweep),
            TAU * f_end,
            0.0,
        )
    }
}

/// Harmonic input x = X_1 sin(phi(t)) with phi of [`harmonic_phase`] (fixed frequency as in
/// sections 3.7, 5.3.1 and (6.3)'s right-tire input of 6.7.2, or a sweep); defined for all t.
pub fn harmonic(X_1: f64, f_exc: f64, f_end: f64, t_sweep: f64, t: f64) -> RoadPoint {
    let (phi, omega, omega_dot) = harmonic_phase(f_exc, f_end, t_sweep, t);
    let (s, c) = phi.sin_cos();
    RoadPoint {
        x_r: X_1 * s,
        xdot_r: X_1 * omega * c,
        xddot_r: X_1 * (omega_dot * c - omega * omega * s),
    }
}

/// Half-round bump (5.11) met at u(t) = u_0 + v t (5.10), with filleted edges.
///
/// The thesis profile sqrt(r^2 - u^2) has an infinite slope at u = +-r, so a point contact
/// would get an infinite velocity. Deviation: each edge is rounded by a concave circle of
/// radius r_f tangent to the ground and to the bump (what a rolling tire's envelope does,
/// with r_f much smaller than a tire radius). Its centre is at (|u| = u_c, x = r_f) with
/// u_c = sqrt(r^2 + 2 r r_f); it touches the bump at |u| = u_t = r u_c / (r + r_f) and the
/// ground at |u| = u_c. The profile equals (5.11) exactly for |u| <= u_t and |u| >= u_c;
/// in between x = r_f - sqrt(r_f^2 - (|u| - u_c)^2), which adds material in the corner
/// (height r r_f/(r + r_f) at u_t, r_f - sqrt(r_f^2 - (u_c - r)^2) at |u| = r). Slope and
/// velocity are continuous with maximum |dx/du| = u_c / r_f (11.1 for the defaults, i.e.
/// 111 m/s at v = 10 m/s: harmless for the thesis's undamped quarter-car tire, but a tire
/// damper c_t sees it; a larger r_f, of the order of the tire's envelope, softens it).
/// The acceleration jumps at u_t and u_c (curvature -1/r to +1/r_f to 0).
/// Requires r > 0, r_f > 0 (checked by [`RoadParams::validate`]).
pub fn half_round_bump(r: f64, r_f: f64, u_0: f64, v: f64, t: f64) -> RoadPoint {
    let u = u_0 + v * t;
    let abs_u = u.abs();
    let u_c = (r * r + 2.0 * r * r_f).sqrt();
    let u_t = r * u_c / (r + r_f);
    // (height, dx/du, d2x/du2) as functions of the contact coordinate u.
    let (x, dx_du, d2x_du2) = if abs_u >= u_c {
        (0.0, 0.0, 0.0)
    } else if abs_u <= u_t {
        // On the circle of (5.11): height >= r r_f/(r + r_f) > 0, so no division by zero.
        let h = (r * r - u * u).sqrt();
        (h, -u / h, -r * r / (h * h * h))
    } else {
        // On the fillet: w in [u_t - u_c, 0), root >= r_f^2/(r + r_f) > 0.
        let w = abs_u - u_c;
        let root = (r_f * r_f - w * w).sqrt();
        (
            r_f - root,
            u.signum() * w / root,
            r_f * r_f / (root * root * root),
        )
    };
    RoadPoint {
        x_r: x,
        xdot_r: dx_du * v,
        xddot_r: d2x_du2 * v * v,
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_support::*;
    use super::*;

    #[test]
    fn rounded_step_matches_closed_forms() {
        let p = RoadParams {
            road: RoadKind::RoundedStep,
            ..Default::default()
        };
        let road = RoadProfile::new(&p).unwrap();
        let a = p.eta * p.omega_n;
        assert_eq!(road.eval(-1.0), RoadPoint::default());
        assert_eq!(road.eval(0.0).x_r, 0.0);
        assert!((road.eval(50.0 / a).x_r - p.X_max).abs() < 1e-12);
        // Peak velocity X_max a / e at t = 1/a; acceleration X_max a^2 at t = 0+,
        // minimum -X_max a^2 / e^2 at t = 2/a (from differentiating (3.39)).
        let (mut v_max, mut t_vmax, mut a_min) = (0.0_f64, 0.0, 0.0_f64);
        for i in 0..=100_000 {
            let t = i as f64 * 1e-4 / a;
            let q = road.eval(t);
            if q.xdot_r > v_max {
                (v_max, t_vmax) = (q.xdot_r, t);
            }
            a_min = a_min.min(q.xddot_r);
        }
        assert!((v_max - p.X_max * a / std::f64::consts::E).abs() < 1e-9 * v_max);
        assert!((t_vmax * a - 1.0).abs() < 2e-4);
        assert!((road.eval(0.0).xddot_r - p.X_max * a * a).abs() < 1e-9);
        assert!((a_min + p.X_max * a * a * (-2.0_f64).exp()).abs() < 1e-6 * p.X_max * a * a);
        let times: Vec<f64> = (1..40).map(|i| i as f64 * 0.1 / a).collect();
        check_derivatives(&road, &times, 1e-6 / a, 1e-6);
    }

    #[test]
    fn harmonic_fixed_and_sweep() {
        let p = RoadParams {
            road: RoadKind::Harmonic,
            f_exc: 1.5,
            X_1: 0.02,
            ..Default::default()
        };
        let road = RoadProfile::new(&p).unwrap();
        let t = 0.37;
        assert!((road.eval(t).x_r - 0.02 * (TAU * 1.5 * t).sin()).abs() < 1e-15);
        check_derivatives(&road, &[0.1, 0.5, 2.3], 1e-5, 1e-6);

        // Sweep 0.5 -> 8 Hz over 20 s: f(t) = f0 (f1/f0)^(t/T) from d phi/dt (finite diff).
        let (f0, f1, tt) = (0.5, 8.0, 20.0);
        let p = RoadParams {
            f_exc: f0,
            f_end: f1,
            t_sweep: tt,
            ..p
        };
        let road = RoadProfile::new(&p).unwrap();
        for &t in &[0.5, 5.0, 10.0, 19.5, 25.0] {
            let h = 1e-5;
            let f_fd = (harmonic_phase(f0, f1, tt, t + h).0 - harmonic_phase(f0, f1, tt, t - h).0)
                / (2.0 * h)
                / TAU;
            let f_expected = if t <= tt {
                f0 * (f1 / f0).powf(t / tt)
            } else {
                f1
            };
            assert!(
                (f_fd - f_expected).abs() < 1e-6 * f_expected,
                "t={t}: {f_fd} vs {f_expected}"
            );
        }
        check_derivatives(&road, &[0.5, 7.0, 15.0, 25.0], 1e-6, 1e-5);
        // Smooth at the sweep end: displacement and velocity continuous across t = T.
        // (Changes over the 2 ns gap are bounded by the derivatives: no jump on top.)
        let (before, after) = (road.eval(tt - 1e-9), road.eval(tt + 1e-9));
        let max_acc = before.xddot_r.abs().max(after.xddot_r.abs());
        assert!((before.x_r - after.x_r).abs() <= 2.1e-9 * before.xdot_r.abs() + 1e-15);
        assert!((before.xdot_r - after.xdot_r).abs() <= 2.1e-9 * max_acc + 1e-15);
        // Cycles in the sweep = integral of f = f0 T (k - 1)/ln k = 108.2; count zero crossings.
        let expected_cycles = f0 * tt * (f1 / f0 - 1.0) / (f1 / f0).ln();
        let (n, mut crossings) = (400_000, 0);
        let mut prev = road.eval(1e-9).x_r;
        for i in 1..=n {
            let x = road.eval(tt * i as f64 / n as f64).x_r;
            if (x > 0.0) != (prev > 0.0) {
                crossings += 1;
            }
            prev = x;
        }
        assert!(
            (crossings as f64 / 2.0 - expected_cycles).abs() <= 1.0,
            "{crossings} vs {expected_cycles}"
        );
    }

    #[test]
    fn bump_geometry_and_derivatives() {
        let p = RoadParams {
            road: RoadKind::HalfRoundBump,
            v: 10.0,
            ..Default::default()
        };
        let road = RoadProfile::new(&p).unwrap();
        let (r, r_f, v, u_0) = (p.r, p.r_f, p.v, p.u_0);
        let t_of = |u: f64| (u - u_0) / v;
        assert!((road.eval(t_of(0.0)).x_r - r).abs() < 1e-15); // crest
        let u_c = (r * r + 2.0 * r * r_f).sqrt();
        let u_t = r * u_c / (r + r_f);
        for u in [-0.3, -u_c - 1e-9, u_c + 1e-9, 0.2, 5.0] {
            assert_eq!(road.eval(t_of(u)), RoadPoint::default(), "u={u}");
        }
        for u in [-0.99 * u_t, -0.5 * r, 0.03, 0.9 * u_t] {
            let q = road.eval(t_of(u));
            assert!(
                (q.x_r - (r * r - u * u).sqrt()).abs() < 1e-12,
                "circle at u={u}"
            );
            // Point on the circle x^2 + u^2 = r^2, slope -u/x: velocity = v * slope.
            assert!((q.xdot_r - v * (-u / q.x_r)).abs() < 1e-9);
        }
        // Everything finite at the thesis edge u = +-r, and in the fillet.
        for i in 0..=2000 {
            let u = -u_c + 2.0 * u_c * i as f64 / 2000.0;
            let q = road.eval(t_of(u));
            assert!(q.x_r.is_finite() && q.xdot_r.is_finite() && q.xddot_r.is_finite());
            assert!(q.xdot_r.abs() <= v * u_c / r_f * (1.0 + 1e-12));
        }
        // Continuity of height and slope at the tangent points; fillet touches the ground.
        for u in [u_t, -u_t, u_c] {
            let (a, b) = (road.eval(t_of(u) - 1e-12), road.eval(t_of(u) + 1e-12));
            assert!(
                (a.x_r - b.x_r).abs() < 1e-9 && (a.xdot_r - b.xdot_r).abs() < 1e-3 * v,
                "u={u}"
            );
        }
        assert!((road.eval(t_of(u_t)).x_r - r * r_f / (r + r_f)).abs() < 1e-12);
        // Derivatives away from the curvature jumps at u_t and u_c.
        let times: Vec<f64> = [
            -0.1,
            -0.5 * u_t,
            0.0,
            0.09,
            0.5 * (u_t + u_c),
            -0.5 * (u_t + u_c),
        ]
        .iter()
        .map(|&u| t_of(u))
        .collect();
        check_derivatives(&road, &times, 1e-8, 1e-4);
    }

    #[test]
    fn delay_shifts_profile() {
        let tau = wheelbase_delay(1.01 + 1.803, 20.0).unwrap(); // Table 5.2 wheelbase, Table 5.3 speed
        assert!((tau - 0.14065).abs() < 1e-12);
        for base in [
            random_params(),
            RoadParams {
                road: RoadKind::HalfRoundBump,
                ..Default::default()
            },
        ] {
            let front = RoadProfile::new(&base).unwrap();
            let rear = RoadProfile::new(&RoadParams { delay: tau, ..base }).unwrap();
            for t in [0.0, 0.013, 0.2, 3.7] {
                let (r, f) = (rear.eval(t + tau), front.eval(t));
                for (a, b) in [(r.x_r, f.x_r), (r.xdot_r, f.xdot_r), (r.xddot_r, f.xddot_r)] {
                    assert!(
                        (a - b).abs() <= 1e-12 * b.abs().max(1e-3),
                        "t={t}: {a} vs {b}"
                    );
                }
                if f.x_r != 0.0 {
                    assert_ne!(
                        rear.eval(t).x_r,
                        f.x_r,
                        "t={t}: the delay must change the profile"
                    );
                }
            }
        }
    }
}
