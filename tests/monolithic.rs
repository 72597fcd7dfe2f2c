//! The monolithic reference (`suspension::monolithic`) against independent truths: the
//! analytic base-excitation transmissibility, a fixed-step RK4 of the quarter-car equations
//! written here, energy conservation, the exact armature and maneuver responses, and the
//! errors for bad systems.

use suspension::monolithic::{RefComponent, RefConnection, RefResult, simulate};
use suspension::physics::damper::{DamperModel, DamperParams, damper_outputs, static_equilibrium};
use suspension::physics::road::{RoadKind, RoadParams, RoadProfile};

fn comp(name: &str, model: &str, parameters: &[(&str, f64)]) -> RefComponent {
    RefComponent {
        name: name.into(),
        model: model.into(),
        parameters: parameters
            .iter()
            .map(|(n, x)| (n.to_string(), *x))
            .collect(),
    }
}

fn conn(from: &str, to: &str) -> RefConnection {
    let split = |s: &str| {
        let (a, b) = s.split_once('.').unwrap();
        (a.to_string(), b.to_string())
    };
    RefConnection {
        from: split(from),
        to: split(to),
        factor: 1.0,
        offset: 0.0,
    }
}

fn rec(names: &[&str]) -> Vec<(String, String)> {
    names
        .iter()
        .map(|s| {
            let (a, b) = s.split_once('.').unwrap();
            (a.to_string(), b.to_string())
        })
        .collect()
}

fn column<'a>(r: &'a RefResult, name: &str) -> &'a [f64] {
    let k = r.columns.iter().position(|c| c == name).expect(name);
    &r.values[k]
}

/// (1) SDOF with spring and damper on TireRoad's harmonic road: the steady-state complex
/// amplitude ratio is H = (k + i c w) / (k - m w^2 + i c w).
#[test]
fn sdof_base_excitation_matches_the_analytic_transmissibility() {
    let (m, k, zeta, f, x1) = (65.0, 4000.0, 0.3, 1.5, 0.0186);
    let c = 2.0 * zeta * f64::sqrt(m * k);
    let components = [
        comp(
            "road",
            "TireRoad",
            &[("road", 2.0), ("f_exc", f), ("X_1", x1)],
        ),
        comp("body", "SdofBody", &[("m", m), ("k", k), ("c", c)]),
    ];
    let connections = [
        conn("road.x_r", "body.x_1"),
        conn("road.xdot_r", "body.xdot_1"),
        conn("road.xddot_r", "body.xddot_1"),
    ];
    // Transients decay as exp(-zeta w_n t) = exp(-2.35 t): < 1e-8 after 8 s.
    let r = simulate(
        &components,
        &connections,
        0.0,
        10.0,
        1e-3,
        1e-10,
        &rec(&["body.x", "body.z"]),
    )
    .unwrap();
    // Least-squares fit x = a sin(wt) + b cos(wt) over the last three periods.
    let w = 2.0 * std::f64::consts::PI * f;
    let (mut ss, mut sc, mut cc, mut xs, mut xc) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for (&t, &x) in r.time.iter().zip(column(&r, "body.x")) {
        if (8.0 - 1e-9..10.0 - 1e-9).contains(&t) {
            let (s, co) = (w * t).sin_cos();
            (ss, sc, cc, xs, xc) = (
                ss + s * s,
                sc + s * co,
                cc + co * co,
                xs + x * s,
                xc + x * co,
            );
        }
    }
    let det = ss * cc - sc * sc;
    let (a, b) = ((xs * cc - xc * sc) / det, (xc * ss - xs * sc) / det);
    // x = Im((a + i b) e^{iwt}), x_1 = Im(X_1 e^{iwt}).
    let (hr, hi) = (a / x1, b / x1);
    let (nr, ni, dr, di) = (k, c * w, k - m * w * w, c * w);
    let den = dr * dr + di * di;
    let (er, ei) = ((nr * dr + ni * di) / den, (ni * dr - nr * di) / den);
    let err = (hr - er).hypot(hi - ei) / er.hypot(ei);
    assert!(
        err < 1e-6,
        "H = {hr} + {hi} i, analytic {er} + {ei} i: rel. error {err:e}"
    );
    // z = x - x_1 is recorded consistently.
    let t_last = *r.time.last().unwrap();
    let z = column(&r, "body.x").last().unwrap() - x1 * (w * t_last).sin();
    assert!((column(&r, "body.z").last().unwrap() - z).abs() < 1e-12);
}

/// Table 5.1 damper parameters (m, k are the quarter car's static load and spring).
const TABLE_5_1_DAMPER: &[(&str, f64)] = &[
    ("m", 240.0),
    ("k", 16000.0),
    ("rho", 797.0),
    ("A_p", 2.51e-3),
    ("A_r", 3.14e-4),
    ("C_d1", 0.7),
    ("C_d2", 0.7),
    ("a_1", 3.14e-5),
    ("a_2", 3.14e-5),
    ("gamma", 1.4),
    ("p_at", 101300.0),
    ("p_a", 14e5),
    ("V_a", 1.9e-4),
    ("n", 2.0),
];

fn quarter_car(damper_model: Option<f64>) -> (Vec<RefComponent>, Vec<RefConnection>) {
    let mut components = vec![
        comp("road", "TireRoad", &[("road", 4.0), ("k_t", 160000.0)]),
        comp("car", "QuarterCarBody", &[]),
    ];
    let mut connections = vec![
        conn("car.x_u", "road.x_u"),
        conn("car.xdot_u", "road.xdot_u"),
        conn("road.f", "car.f_t"),
    ];
    if let Some(model) = damper_model {
        let mut p = TABLE_5_1_DAMPER.to_vec();
        p.push(("damper_model", model));
        components.push(comp("damper", "TunableDamper", &p));
        connections.extend([
            conn("car.z", "damper.z"),
            conn("car.zdot", "damper.zdot"),
            conn("car.xdot_s", "damper.xdot"),
            conn("damper.f", "car.f_s"),
        ]);
    }
    (components, connections)
}

/// RK4 of (5.1), (5.2) with the tire (5.2) and the damper force law of the library, written
/// here independently of the assembler: states (x_s, x_u, xdot_s, xdot_u).
fn quarter_car_rk4(model: DamperModel, t_end: f64, dt: f64, every: usize) -> Vec<[f64; 4]> {
    let (m_s, m_u, k_s, k_t) = (240.0, 36.0, 16000.0, 160000.0);
    let p = DamperParams {
        m: 240.0,
        k: 16000.0,
        A_p: 2.51e-3,
        A_r: 3.14e-4,
        a_1: 3.14e-5,
        a_2: 3.14e-5,
        p_a: 14e5,
        V_a: 1.9e-4,
        n: 2,
        ..DamperParams::default()
    };
    let eq = static_equilibrium(&p).unwrap();
    let road = RoadProfile::new(&RoadParams {
        road: RoadKind::HalfRoundBump,
        ..RoadParams::default()
    })
    .unwrap();
    let f = |t: f64, y: [f64; 4]| {
        let [x_s, x_u, v_s, v_u] = y;
        let r = road.eval(t);
        let f_t = k_t * (x_u - r.x_r);
        let f_s = damper_outputs(model, x_s - x_u, v_s - v_u, v_s, &p, &eq)
            .unwrap()
            .f;
        let spring = k_s * (x_s - x_u) + f_s;
        [v_s, v_u, -spring / m_s, (spring - f_t) / m_u]
    };
    let (mut y, mut out) = ([0.0; 4], vec![[0.0; 4]]);
    let n = (t_end / dt).round() as usize;
    let add = |y: [f64; 4], k: [f64; 4], s: f64| std::array::from_fn(|i| y[i] + s * k[i]);
    for step in 0..n {
        let t = step as f64 * dt;
        let k1 = f(t, y);
        let k2 = f(t + dt / 2.0, add(y, k1, dt / 2.0));
        let k3 = f(t + dt / 2.0, add(y, k2, dt / 2.0));
        let k4 = f(t + dt, add(y, k3, dt));
        y = std::array::from_fn(|i| y[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
        if (step + 1) % every == 0 {
            out.push(y);
        }
    }
    out
}

/// (2a) Quarter car + Table 5.1 damper (fixed orifice and pressure-limited) + bump: the
/// assembled reference agrees with the RK4 of the same equations. (At rtol 1e-9 the largest
/// deviation is 1.3e-6 of the peak: the global error is ~10-100 rtol, see docs/coupling.md.)
#[test]
fn quarter_car_bump_matches_a_direct_rk4() {
    for (code, model) in [
        (1.0, DamperModel::FixedOrifice),
        (2.0, DamperModel::PressureLimited),
    ] {
        let (components, connections) = quarter_car(Some(code));
        let names = rec(&["car.x_s", "car.x_u", "car.xdot_s", "car.xdot_u", "damper.f"]);
        let r = simulate(&components, &connections, 0.0, 0.5, 1e-3, 1e-10, &names).unwrap();
        let truth = quarter_car_rk4(model, 0.5, 2e-6, 500);
        assert_eq!(truth.len(), r.time.len());
        for (i, name) in names.iter().take(4).enumerate() {
            let col = column(&r, &format!("{}.{}", name.0, name.1));
            let scale = truth.iter().map(|y| y[i].abs()).fold(0.0, f64::max);
            let err = col
                .iter()
                .zip(&truth)
                .map(|(a, y)| (a - y[i]).abs())
                .fold(0.0, f64::max);
            assert!(
                err < 1e-6 * scale,
                "model {code}, {}: max error {err:e} of {scale:e}",
                name.1
            );
        }
        let f = column(&r, "damper.f");
        assert!(f.iter().any(|&x| x.abs() > 100.0), "the damper works");
    }
}

/// (2b) Without damper (linear, undamped), once the bump has passed (x_r = 0 after
/// t = 0.0188 s) the energy of masses, suspension spring and tire is constant.
#[test]
fn undamped_quarter_car_conserves_energy_after_the_bump() {
    let (components, connections) = quarter_car(None);
    let names = rec(&["car.xdot_s", "car.xdot_u", "car.z", "car.x_u", "road.x_r"]);
    let r = simulate(&components, &connections, 0.0, 2.0, 1e-2, 1e-9, &names).unwrap();
    let energy: Vec<f64> = (0..r.time.len())
        .map(|k| {
            let v = |n: &str| column(&r, n)[k];
            let tire = v("car.x_u") - v("road.x_r");
            0.5 * (240.0 * v("car.xdot_s").powi(2) + 36.0 * v("car.xdot_u").powi(2))
                + 0.5 * (16000.0 * v("car.z").powi(2) + 160000.0 * tire * tire)
        })
        .collect();
    let e_ref = energy[5]; // t = 0.05, after the bump
    assert!(e_ref > 1.0, "the bump puts energy in: {e_ref} J");
    for (t, e) in r.time.iter().zip(&energy).skip(5) {
        assert!(
            (e - e_ref).abs() < 1e-6 * e_ref,
            "t = {t}: E = {e} vs {e_ref}"
        );
    }
}

/// The armature state (2.7) for L > 0: a voltage step gives i_a = v/R (1 - exp(-R t/L)).
#[test]
fn em_actuator_current_follows_the_exponential() {
    let (big_r, l, volts) = (2.0, 0.05, 12.0);
    let c = [comp(
        "act",
        "EmActuator",
        &[("R", big_r), ("L", l), ("v_in", volts)],
    )];
    let r = simulate(&c, &[], 0.0, 0.2, 1e-3, 1e-10, &rec(&["act.i_a", "act.f"])).unwrap();
    for (t, i) in r.time.iter().zip(column(&r, "act.i_a")) {
        let exact = volts / big_r * (1.0 - (-t * big_r / l).exp());
        assert!(
            (i - exact).abs() < 1e-6 * volts / big_r,
            "t = {t}: {i} vs {exact}"
        );
    }
}

/// The roll plane's built-in maneuver: a_l is the rounded step (3.38) of the closed form.
#[test]
fn roll_plane_maneuver_is_the_rounded_step() {
    use suspension::physics::bodies::RollPlaneParams;
    let p = RollPlaneParams {
        a_lat: 1.0,
        t_turn: 0.2,
        ..RollPlaneParams::default()
    };
    let c = [comp(
        "roll",
        "RollPlaneBody",
        &[("a_lat", 1.0), ("t_turn", 0.2)],
    )];
    let r = simulate(&c, &[], 0.0, 1.5, 1e-2, 1e-10, &rec(&["roll.a_l"])).unwrap();
    for (t, a) in r.time.iter().zip(column(&r, "roll.a_l")) {
        let exact = p.maneuver_lateral_acceleration(*t);
        assert!((a - exact).abs() < 1e-6, "t = {t}: {a} vs {exact}");
    }
}

/// (3) Bad systems give errors that name the culprit.
#[test]
fn bad_systems_are_named() {
    let run = |c: &[RefComponent], k: &[RefConnection], r: &[(String, String)]| {
        simulate(c, k, 0.0, 0.1, 1e-2, 1e-8, r).unwrap_err()
    };
    let body = comp("body", "SdofBody", &[]);
    let e = run(&[comp("x", "NoSuchBody", &[])], &[], &[]);
    assert!(
        e.contains("'x'") && e.contains("NoSuchBody") && e.contains("SdofBody"),
        "{e}"
    );
    let e = run(&[comp("body", "SdofBody", &[("mass", 1.0)])], &[], &[]);
    assert!(e.contains("body.mass"), "{e}");
    let e = run(&[comp("body", "SdofBody", &[("m", -1.0)])], &[], &[]);
    assert!(e.contains("'body'") && e.contains("m = -1"), "{e}");
    let e = run(
        std::slice::from_ref(&body),
        &[conn("body.x", "body.nope")],
        &[],
    );
    assert!(e.contains("body.nope"), "{e}");
    let e = run(
        std::slice::from_ref(&body),
        &[conn("body.x", "body.xdot")],
        &[],
    );
    assert!(e.contains("body.xdot") && e.contains("Input"), "{e}");
    let e = run(std::slice::from_ref(&body), &[], &rec(&["body.q"]));
    assert!(e.contains("body.q"), "{e}");
    // L = 0 with acceleration feedback: f depends on xddot, which depends on f.
    let act = comp(
        "act",
        "EmActuator",
        &[("L", 0.0), ("control_mode", 2.0), ("k_3", 1.0)],
    );
    let e = run(
        &[body, act],
        &[conn("body.xddot", "act.xddot"), conn("act.f", "body.f_1")],
        &[],
    );
    assert!(e.contains("algebraic loop"), "{e}");
    for link in [
        "act.f -> body.f_1",
        "body.f_1 -> body.xddot",
        "body.xddot -> act.xddot",
    ] {
        assert!(e.contains(link), "{e}");
    }
}

/// Several connections into one input are summed, each `factor * value + offset`.
#[test]
fn connections_into_one_input_are_summed_with_factor_and_offset() {
    let c = [
        comp("road", "TireRoad", &[("road", 2.0), ("f_exc", 2.0)]),
        comp("body", "SdofBody", &[]),
    ];
    let mut a = conn("road.x_r", "body.f_1");
    (a.factor, a.offset) = (2.0, 3.0);
    let mut b = conn("road.xdot_r", "body.f_1");
    (b.factor, b.offset) = (-0.5, 1.0);
    let r = simulate(
        &c,
        &[a, b],
        0.0,
        0.5,
        0.01,
        1e-8,
        &rec(&["body.f_1", "road.x_r", "road.xdot_r"]),
    )
    .unwrap();
    for k in 0..r.time.len() {
        let expected =
            2.0 * column(&r, "road.x_r")[k] + 3.0 - 0.5 * column(&r, "road.xdot_r")[k] + 1.0;
        assert!((column(&r, "body.f_1")[k] - expected).abs() < 1e-12);
    }
    assert!(column(&r, "road.x_r").iter().any(|x| x.abs() > 0.01));
}

/// The pitch plane (5.3)-(5.8) undamped on two TireRoads (the rear one delayed by the
/// wheelbase, 5.36): once the bump has passed both wheels, the energy is constant.
#[test]
fn undamped_pitch_plane_conserves_energy_after_the_bump() {
    let (l_f, l_r, v, k_t) = (1.01, 1.803, 20.0, 175000.0);
    let c = [
        comp("front", "TireRoad", &[("road", 4.0), ("k_t", k_t)]),
        comp(
            "rear",
            "TireRoad",
            &[("road", 4.0), ("k_t", k_t), ("delay", (l_f + l_r) / v)],
        ),
        comp("car", "PitchPlaneBody", &[]),
    ];
    let k = [
        conn("car.x_1", "front.x_u"),
        conn("car.xdot_1", "front.xdot_u"),
        conn("front.f", "car.f_t1"),
        conn("car.x_2", "rear.x_u"),
        conn("car.xdot_2", "rear.xdot_u"),
        conn("rear.f", "car.f_t2"),
    ];
    let names = [
        "car.xdot_s",
        "car.thetadot_p",
        "car.xdot_1",
        "car.xdot_2",
        "car.z_1",
        "car.z_2",
        "car.x_1",
        "car.x_2",
        "front.x_r",
        "rear.x_r",
    ];
    let r = simulate(&c, &k, 0.0, 1.0, 1e-2, 1e-10, &rec(&names)).unwrap();
    let energy = |i: usize| {
        let g = |n: &str| column(&r, n)[i];
        let (t1, t2) = (g("car.x_1") - g("front.x_r"), g("car.x_2") - g("rear.x_r"));
        0.5 * (1460.0 * g("car.xdot_s").powi(2)
            + 2460.0 * g("car.thetadot_p").powi(2)
            + 80.0 * g("car.xdot_1").powi(2)
            + 71.0 * g("car.xdot_2").powi(2)
            + 39920.0 * g("car.z_1").powi(2)
            + 35500.0 * g("car.z_2").powi(2)
            + k_t * (t1 * t1 + t2 * t2))
    };
    let first = 20; // t = 0.2 s, after the rear wheel's bump at ~0.15 s
    assert!(energy(first) > 1.0);
    for i in first..r.time.len() {
        assert!(
            (energy(i) - energy(first)).abs() < 1e-6 * energy(first),
            "t = {}",
            r.time[i]
        );
    }
}
