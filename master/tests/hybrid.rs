//! The hybrid active isolator of ch. 2 as a coupled system (`examples/hybrid_isolator.json`:
//! TireRoad + SdofBody + EmActuator with the built-in law (2.15)) against the closed-form
//! transmissibility of the linear loop, for the gain families of Figs. 2.4-2.17, with the
//! electro-magnetic generator (tau' = 0.3) and the ideal one (tau' = 0: the acceleration
//! feedbacks then close an algebraic loop through the body, solved by the master's Newton
//! iteration). Also the static ratio (2.29) and an unstable gain set (2.22).
//! Needs the FMUs of `cargo xtask fmus` (`cosim::system::workspace_fmu_dir`).

use std::f64::consts::PI;
use std::path::PathBuf;

use cosim::{RunOptions, Study, System};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

const M: f64 = 65.0;
const K: f64 = 4000.0;
const K_A: f64 = 100.0;
const R: f64 = 1.0;

/// Normalized design of (2.17), (2.21): nu = G/k, zeta = G/(2 sqrt(m k)), mu = G/m with
/// G_i = K_a k_i / R.
#[derive(Clone, Copy, Default, Debug)]
struct Design {
    zeta: f64,
    nu_x: f64,
    zeta_x: f64,
    mu_x: f64,
    nu_z: f64,
    zeta_z: f64,
    mu_z: f64,
}

impl Design {
    fn c(&self) -> f64 {
        2.0 * self.zeta * (M * K).sqrt()
    }
    /// k_1 .. k_6 of (2.15).
    fn gains(&self) -> [f64; 6] {
        let s = 2.0 * (M * K).sqrt();
        [
            self.nu_x * K,
            self.zeta_x * s,
            self.mu_x * M,
            self.nu_z * K,
            self.zeta_z * s,
            self.mu_z * M,
        ]
        .map(|g| g * R / K_A)
    }
}

/// |X/X_1| of m s^2 X + (c s + k)(X - X_1) + K_a/(L s + R) (P_x X + P_z (X - X_1)) = 0,
/// P_x = k_1 + k_2 s + k_3 s^2, P_z = k_4 + k_5 s + k_6 s^2 (2.1, 2.7, 2.15), s = i w.
fn exact(d: &Design, l: f64, w: f64) -> f64 {
    #[derive(Clone, Copy)]
    struct C(f64, f64);
    let mul = |a: C, b: C| C(a.0 * b.0 - a.1 * b.1, a.0 * b.1 + a.1 * b.0);
    let add = |a: C, b: C| C(a.0 + b.0, a.1 + b.1);
    let div = |a: C, b: C| {
        let n = b.0 * b.0 + b.1 * b.1;
        C((a.0 * b.0 + a.1 * b.1) / n, (a.1 * b.0 - a.0 * b.1) / n)
    };
    let k = d.gains();
    let g = div(C(K_A, 0.0), C(R, l * w));
    let px = C(k[0] - k[2] * w * w, k[1] * w);
    let pz = C(k[3] - k[5] * w * w, k[4] * w);
    let passive = C(K, d.c() * w);
    let num = add(passive, mul(g, pz));
    let den = add(add(C(-M * w * w, 0.0), passive), mul(g, add(px, pz)));
    let t = div(num, den);
    t.0.hypot(t.1)
}

/// The figure's gain sets (values of the varied gain are ours: the thesis's legends are
/// lost in the OCR; the captions give the fixed ones).
fn families() -> Vec<(&'static str, Design)> {
    let z3 = Design {
        zeta: 0.3,
        ..Design::default()
    };
    let z1 = Design {
        zeta: 0.1,
        ..Design::default()
    };
    let mut v = Vec::new();
    for g in [0.5, 2.0] {
        v.push(("2.4 nu_x", Design { nu_x: g, ..z3 }));
        v.push(("2.5 zeta_x", Design { zeta_x: g, ..z3 }));
        v.push(("2.7 nu_z", Design { nu_z: g, ..z3 }));
        v.push(("2.8 zeta_z", Design { zeta_z: g, ..z3 }));
    }
    for g in [0.3, 0.6] {
        v.push(("2.6 mu_x", Design { mu_x: g, ..z3 }));
        v.push(("2.9 mu_z", Design { mu_z: g, ..z3 }));
    }
    v.push((
        "2.10",
        Design {
            zeta_x: 0.7,
            nu_z: 1.0,
            ..z1
        },
    ));
    v.push((
        "2.11",
        Design {
            zeta_x: 0.7,
            nu_z: 0.5,
            ..z1
        },
    ));
    v.push((
        "2.12",
        Design {
            zeta_x: 0.7,
            mu_x: 0.5,
            ..z1
        },
    ));
    v.push((
        "2.13",
        Design {
            zeta_x: 0.7,
            nu_z: 0.5,
            ..z1
        },
    ));
    v.push((
        "2.14",
        Design {
            nu_x: 1.0,
            zeta_x: 0.7,
            mu_x: 0.5,
            ..z1
        },
    ));
    v.push((
        "2.15",
        Design {
            nu_x: 0.5,
            zeta_x: 0.7,
            mu_x: 1.0,
            ..z1
        },
    ));
    v.push((
        "2.16",
        Design {
            nu_x: 0.5,
            zeta_x: 1.0,
            nu_z: 0.5,
            ..z1
        },
    ));
    v.push((
        "2.17",
        Design {
            nu_x: 1.0,
            zeta_x: 1.0,
            nu_z: -0.5,
            ..z1
        },
    ));
    v
}

fn set_of(d: &Design) -> String {
    let k = d.gains();
    let c = d.c();
    format!(
        r#""body.c": {c}, "actuator.c_plant": {c}, "actuator.k_1": {}, "actuator.k_2": {},
           "actuator.k_3": {}, "actuator.k_4": {}, "actuator.k_5": {}, "actuator.k_6": {}"#,
        k[0], k[1], k[2], k[3], k[4], k[5]
    )
}

#[test]
fn gain_families_of_figs_2_4_to_2_17_match_the_closed_form_within_2_percent() {
    let w_n = (K / M).sqrt();
    let f_n = w_n / (2.0 * PI);
    let dir = std::env::temp_dir().join(format!("cosim-hybrid-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut worst = (0.0f64, String::new());
    for (name, d) in families() {
        let p = dir.join("study.json");
        std::fs::write(
            &p,
            format!(
                r#"{{
  "system": "{}",
  "set": {{ {} }},
  "step": 4e-3,
  "grid": [ {{ "parameter": "actuator.L", "values": [0, {}] }} ],
  "analysis": {{ "type": "frequency", "parameter": "road.f_exc",
    "frequencies": {{ "from": {}, "to": {}, "n": 5, "log": true }},
    "ratios": [ {{ "name": "T", "of": "body.x", "over": "road.x_r" }} ],
    "settle": {{ "min_periods": 16, "tolerance": 1e-4 }}, "steps_per_period": 200 }},
  "csv": "out.csv"
}}"#,
                root().join("examples/hybrid_isolator.json").display(),
                set_of(&d),
                0.3 * R / w_n,
                0.1 * f_n,
                10.0 * f_n
            ),
        )
        .unwrap();
        let study = Study::load(&p).unwrap_or_else(|e| panic!("{name}: {e}"));
        let r = study.run(None, true).unwrap();
        for (run, t) in r.runs.iter().zip(r.column("T").unwrap()) {
            assert!(run.error.is_none(), "{name}: {:?}", run.error);
            let l: f64 = run.values[0].parse().unwrap();
            let f: f64 = run.values[1].parse().unwrap();
            let e = exact(&d, l, 2.0 * PI * f);
            let err = (t / e - 1.0).abs();
            if err > worst.0 {
                worst = (err, format!("{name} L = {l} f = {f}: {t} vs {e}"));
            }
            assert!(
                err < 0.02,
                "Fig. {name}, L = {l}, f = {f} Hz: {t} vs closed form {e}"
            );
        }
    }
    eprintln!("largest relative difference: {:.2e} ({})", worst.0, worst.1);
}

fn final_x(d: &Design, l: f64) -> (f64, f64) {
    let sys = System::load(root().join("examples/hybrid_isolator.json")).unwrap();
    let k = d.gains();
    let mut set: Vec<(String, String)> = vec![
        ("road.road".into(), "3".into()),
        ("road.X_max".into(), "0.01".into()),
        ("road.eta".into(), "5".into()),
        ("actuator.L".into(), l.to_string()),
        ("body.c".into(), d.c().to_string()),
    ];
    for (i, g) in k.iter().enumerate() {
        set.push((format!("actuator.k_{}", i + 1), g.to_string()));
    }
    let (rec, res) = sys.run(&RunOptions {
        set,
        stop: Some(15.0),
        ..RunOptions::default()
    });
    res.unwrap_or_else(|e| panic!("{e}"));
    let x = rec.unwrap().column("body.x").unwrap();
    let peak = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    (*x.last().unwrap(), peak)
}

#[test]
fn static_ratio_2_29_and_an_unstable_design_2_22() {
    // (2.29): X/X_1 at w = 0 is (1 + nu_z) / (1 + nu_x + nu_z).
    let d = Design {
        zeta: 0.3,
        nu_x: 1.0,
        zeta_x: 0.5,
        nu_z: 0.5,
        ..Design::default()
    };
    for l in [0.0, 0.3 * R / (K / M).sqrt()] {
        let (x, _) = final_x(&d, l);
        let expected = 0.01 * 1.5 / 2.5;
        assert!(
            (x / expected - 1.0).abs() < 1e-4,
            "L = {l}: {x} vs {expected}"
        );
    }
    // nu_x + nu_z < -1 violates the first condition of (2.22): the response grows.
    let unstable = Design {
        zeta: 0.3,
        nu_x: -1.5,
        ..Design::default()
    };
    let (x, peak) = final_x(&unstable, 0.0);
    assert!(
        peak > 100.0 * 0.01 && x.abs() > 100.0 * 0.01,
        "x {x} peak {peak}"
    );
}
