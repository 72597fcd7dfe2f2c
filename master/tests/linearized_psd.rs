//! The `linearized_psd` and `equivalent_cycle` study types against independent truths: the
//! physics function called directly with parameters written out by hand (the mapping of a
//! system file to the parameter structs), the analytic PSD of a linear quarter car, the
//! quadrature of the nonlinear damper forces over a cycle; and the errors that name the
//! component the linearization cannot represent. Needs the FMUs of `cargo xtask fmus`.

use std::f64::consts::PI;
use std::path::PathBuf;

use cosim::Study;
use nalgebra::{Complex, Matrix2, Vector2};
use suspension::physics::bodies::QuarterCarParams;
use suspension::physics::linearization::{
    DamperSite, FrequencyGrid, LinearizationOptions, RoadInput, Vehicle, linearized_psd,
};
use suspension::physics::relief_damper::{DamperVariant, TunableDamperParams};
use suspension::physics::road::{RoadKind, RoadParams};
use suspension::physics::tire::TireParams;

/// A fresh directory with `system.json` (the quarter car of Table 5.1 on the random road,
/// its damper's parameters `damper`) and `study.json` (`analysis`, `grid`).
fn write_study(
    name: &str,
    components: &str,
    connections: &str,
    analysis: &str,
    grid: &str,
) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("cosim-lin-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(
        dir.join("system.json"),
        format!(
            r#"{{ "components": [ {components} ], "connections": [ {connections} ],
  "experiment": {{ "start": 0, "stop": 1, "step": 1e-3 }} }}"#
        ),
    )
    .unwrap();
    let p = dir.join("study.json");
    std::fs::write(
        &p,
        format!(
            r#"{{ "system": "system.json", "grid": [ {grid} ], "analysis": {analysis},
  "csv": "out.csv" }}"#
        ),
    )
    .unwrap();
    p
}

const BODY: &str =
    r#"{ "name": "body", "fmu": "QuarterCarBody", "parameters": { "m_s": 250, "c_s": 0 } }"#;
const DAMPER: &str = r#"{ "name": "damper", "fmu": "TunableDamper",
    "parameters": { "damper_model": "ideal_pressure_limited", "m": 240, "k": 16000,
      "A_p": 2.51e-3, "A_r": 3.14e-4, "a_1": 3.14e-5, "a_2": 3.14e-5, "n": 2,
      "p_a": 14e5, "V_a": 1.9e-4, "X_1": 0.0186 } }"#;
const TIRE: &str = r#"{ "name": "tire", "fmu": "TireRoad",
    "parameters": { "k_t": 160000, "road": 5, "v": 20, "n_freq": 60, "f_min": 0.5, "f_max": 25 } }"#;
const TIRE_LINKS: &str = r#"{ "from": "body.x_u", "to": "tire.x_u" },
    { "from": "body.xdot_u", "to": "tire.xdot_u" }, { "from": "tire.f", "to": "body.f_t" }"#;
const DAMPER_LINKS: &str = r#"{ "from": "body.z", "to": "damper.z" },
    { "from": "body.zdot", "to": "damper.zdot" }, { "from": "body.xdot_s", "to": "damper.xdot" },
    { "from": "damper.f", "to": "body.f_s" }"#;

fn load(p: &PathBuf) -> Result<Study, cosim::Error> {
    Study::load(p)
}

/// The study's spectra and RMS columns are the physics function's, called with the
/// parameters of the system file written out by hand (FMU defaults elsewhere), for every
/// value of a grid axis that the study sets.
#[test]
fn linearized_psd_is_the_physics_result_for_the_system_parameters() {
    let p = write_study(
        "physics",
        &[BODY, DAMPER, TIRE].join(","),
        &format!("{DAMPER_LINKS}, {TIRE_LINKS}"),
        r#"{ "type": "linearized_psd", "variables": ["body.xddot_s", "damper.f", "tire.x_r"],
             "bands": [[0.5, 1.5], [1.5, 10.0]],
             "options": { "tol": 1e-10, "band_octaves": 2 } }"#,
        r#"{ "parameter": "damper.nu", "values": [0.8, 1.2] }"#,
    );
    let s = load(&p).unwrap_or_else(|e| panic!("{e}"));
    let r = s.run(Some(1), true).unwrap();
    assert_eq!(r.failures(), 0, "{:?}", r.runs[0].error);
    for (run, nu) in r.runs.iter().zip([0.8, 1.2]) {
        let mut damper = TunableDamperParams {
            damper_model: DamperVariant::IdealPressureLimited,
            ..Default::default()
        };
        let d = &mut damper.damper;
        (d.m, d.k, d.A_p, d.A_r, d.a_1, d.a_2, d.n) =
            (240.0, 16000.0, 2.51e-3, 3.14e-4, 3.14e-5, 3.14e-5, 2);
        (d.p_a, d.V_a, d.X_1, d.nu) = (14e5, 1.9e-4, 0.0186, nu);
        let road = RoadParams {
            road: RoadKind::Random,
            v: 20.0,
            n_freq: 60,
            f_min: 0.5,
            f_max: 25.0,
            ..Default::default()
        };
        let vehicle = Vehicle::QuarterCar {
            body: QuarterCarParams {
                m_s: 250.0,
                ..Default::default()
            },
            damper: DamperSite::from_tunable(&damper).unwrap(),
            tire: TireParams {
                k_t: 160000.0,
                ..Default::default()
            },
        };
        let grid = FrequencyGrid::of_random_road(&road).unwrap();
        let options = LinearizationOptions {
            tol: 1e-10,
            band_octaves: 2.0,
            ..Default::default()
        };
        let want = linearized_psd(
            &vehicle,
            &RoadInput::from_road_params(&road, None).unwrap(),
            &grid,
            &options,
        )
        .unwrap();
        let (f, cols) = run.histories.as_ref().unwrap();
        assert_eq!(f, &grid.f);
        assert_eq!(&cols[0], want.psd("xddot_s").unwrap());
        assert_eq!(&cols[1], want.psd("f_s").unwrap());
        assert_eq!(cols[2], want.road_psd);
        let rms = r.column("body.xddot_s rms 1.5-10 Hz").unwrap();
        let k = if nu == 0.8 { 0 } else { 1 };
        assert_eq!(rms[k], want.band_rms("xddot_s", 1.5, 10.0).unwrap());
        // The convergence columns report the physics' own record (here nu = 0.8 has one
        // frequency that does not converge with the 2-octave band).
        let unconverged = want.converged.iter().filter(|c| !**c).count() as f64;
        assert_eq!(r.column("unconverged").unwrap()[k], unconverged);
        let max_iter = *want.iterations.iter().max().unwrap() as f64;
        assert_eq!(r.column("max_iterations").unwrap()[k], max_iter);
        let converged: Vec<f64> = want.converged.iter().map(|&c| c as i32 as f64).collect();
        assert_eq!(cols[3], converged);
    }
    // The grid value reaches the physics: the preset pressure changes the response.
    let (a, b) = (
        &r.runs[0].histories.as_ref().unwrap().1[0],
        &r.runs[1].histories.as_ref().unwrap().1[0],
    );
    assert!(
        a.iter().zip(b).any(|(x, y)| (x / y - 1.0).abs() > 1e-3),
        "nu = 0.8 and 1.2 give the same PSD"
    );
}

/// Without a damper the quarter car is linear (the body's `k_s`, `c_s` only): the
/// linearized PSD is `|H|^2 s(f)` of the 2-DOF transfer function of (5.1), (5.2), written
/// out here.
#[test]
fn a_linear_quarter_car_gives_the_analytic_psd() {
    let body = r#"{ "name": "body", "fmu": "QuarterCarBody", "parameters": { "c_s": 1200 } }"#;
    let p = write_study(
        "linear",
        &[body, TIRE].join(","),
        TIRE_LINKS,
        r#"{ "type": "linearized_psd", "variables": ["body.xddot_s", "body.z"],
             "frequencies": { "from": 0.5, "to": 25.0, "n": 40 } }"#,
        "",
    );
    let s = load(&p).unwrap_or_else(|e| panic!("{e}"));
    let r = s.run(Some(1), true).unwrap();
    assert_eq!(r.failures(), 0, "{:?}", r.runs[0].error);
    let (f, cols) = r.runs[0].histories.as_ref().unwrap();
    let (m_s, m_u, k_s, c_s, k_t) = (240.0, 36.0, 16000.0, 1200.0, 160000.0);
    let mu_0 = 1.0 / (2.0 * PI);
    let road = |f: f64| {
        let mu = f / 20.0;
        252.8e-6 * (mu / mu_0).powf(if mu <= mu_0 { -2.1 } else { -1.4 }) / 20.0
    };
    for (i, &f) in f.iter().enumerate() {
        let w = 2.0 * PI * f;
        let s = Complex::new(k_s, w * c_s);
        let a = Matrix2::new(
            Complex::from(k_s - m_s * w * w) + Complex::new(0.0, w * c_s),
            -s,
            -s,
            s + Complex::from(k_t - m_u * w * w),
        );
        let x = a
            .lu()
            .solve(&Vector2::new(Complex::from(0.0), Complex::from(k_t)))
            .unwrap();
        let acc = (x[0] * w * w).norm_sqr() * road(f);
        let z = (x[0] - x[1]).norm_sqr() * road(f);
        for (got, want, what) in [(cols[0][i], acc, "xddot_s"), (cols[1][i], z, "z")] {
            assert!(
                (got / want - 1.0).abs() < 1e-9,
                "{what} at {f} Hz: {got:e} against {want:e}"
            );
        }
    }
}

/// What the linearization cannot represent is refused when the study is loaded, naming the
/// component: an on-off damper, a deterministic road, a component outside the vehicle; an
/// unknown option names the option.
#[test]
fn unsupported_systems_are_errors_naming_the_component() {
    let analysis = r#"{ "type": "linearized_psd", "variables": ["body.xddot_s"] }"#;
    let on_off = DAMPER.replace("ideal_pressure_limited", "on_off_I");
    let bump = TIRE.replace(r#""road": 5"#, r#""road": 4"#);
    let extra = r#"{ "name": "spare", "fmu": "SdofBody" }"#;
    let links = format!("{DAMPER_LINKS}, {TIRE_LINKS}");
    for (name, comps, who, what) in [
        (
            "onoff",
            [BODY, on_off.as_str(), TIRE].join(","),
            "damper",
            "",
        ),
        (
            "bump",
            [BODY, DAMPER, bump.as_str()].join(","),
            "tire",
            "random road",
        ),
        (
            "extra",
            [BODY, DAMPER, TIRE, extra].join(","),
            "spare",
            "SdofBody",
        ),
    ] {
        let p = write_study(name, &comps, &links, analysis, "");
        let e = load(&p).err().unwrap_or_else(|| panic!("{name}: loaded"));
        assert_eq!(e.component, who, "{name}: {e}");
        assert!(e.message.contains(what), "{name}: {e}");
    }
    let p = write_study(
        "option",
        &[BODY, DAMPER, TIRE].join(","),
        &links,
        r#"{ "type": "linearized_psd", "variables": ["body.xddot_s"], "options": { "phi": 1 } }"#,
        "",
    );
    let e = load(&p).err().unwrap();
    assert!(
        e.message.contains("options.phi") && e.message.contains("psi"),
        "{e}"
    );
    let p = write_study(
        "variable",
        &[BODY, DAMPER, TIRE].join(","),
        &links,
        r#"{ "type": "linearized_psd", "variables": ["damper.p_12"] }"#,
        "",
    );
    let e = load(&p).err().unwrap();
    assert!(e.message.contains("damper.p_12"), "{e}");
}

/// `equivalent_cycle`: the processed energies of the equivalent elements equal those of the
/// nonlinear forces integrated over the sampled cycle (energy similarity, 5.4.1), for the
/// fixed orifice and the pressure-limited damper; the fixed orifice's `c_eq` is (5.17)
/// with `c_2` of (5.18), (5.19) written out.
#[test]
fn equivalent_elements_process_the_energy_of_the_nonlinear_ones() {
    let p = write_study(
        "cycle",
        &[BODY, DAMPER, TIRE].join(","),
        &format!("{DAMPER_LINKS}, {TIRE_LINKS}"),
        r#"{ "type": "equivalent_cycle", "damper": "damper", "amplitude": 0.05,
             "frequency": 2.5, "samples": 4000 }"#,
        r#"{ "parameter": "damper.damper_model", "values": [1, 2] }"#,
    );
    let s = load(&p).unwrap_or_else(|e| panic!("{e}"));
    let r = s.run(Some(1), true).unwrap();
    assert_eq!(r.failures(), 0, "{:?}", r.runs[0].error);
    let col = |c: &str| r.column(c).unwrap();
    for k in 0..2 {
        for (a, b) in [("E_d", "E_d cycle"), ("E_k", "E_k cycle")] {
            let (x, y) = (col(a)[k], col(b)[k]);
            assert!((x / y - 1.0).abs() < 1e-5, "run {k}: {a} = {x}, {b} = {y}");
        }
    }
    let (rho, n, c_d, a_p, a_r, a_1, a_2): (f64, f64, f64, f64, f64, f64, f64) =
        (797.0, 2.0, 0.7, 2.51e-3, 3.14e-4, 3.14e-5, 3.14e-5);
    let alpha = a_p + (n * a_1 / a_2).powi(2) * (a_r / a_p).powi(2) * a_r;
    let c_2 = rho / (2.0 * n * n * c_d * c_d) * (a_p / a_1).powi(2) * alpha;
    let w = 2.0 * PI * 2.5;
    let want = 8.0 * c_2 * w * 0.05 / (3.0 * PI);
    assert!(
        (col("c_eq")[0] / want - 1.0).abs() < 1e-12,
        "{} vs {want}",
        col("c_eq")[0]
    );
    // The pressure limit lowers the equivalent damping; the gas spring is the same.
    assert!(col("c_eq")[1] < col("c_eq")[0]);
    assert_eq!(col("k_eq")[0], col("k_eq")[1]);
}

/// The linear quarter car of [`a_linear_quarter_car_gives_the_analytic_psd`] co-simulated on the
/// same random road: the Welch estimate of its time response (`psd` study, 200 s after a 10 s
/// transient, 20 s segments) has the band RMS of the linearized (here exact) PSD within the
/// estimate's error. The road is a sum of sinusoids of fixed amplitudes and random phases, so
/// the band powers carry no chi-square scatter; what is left is the Hann window's leakage
/// across the band edges and the coupling error of the co-simulation at 1 ms (measured: at
/// most 1.6 % with Gauss-Seidel and linear extrapolation, as the ch. 5 studies run; with the
/// default Jacobi coupling and held inputs the one-step lag of the tire force undamps the
/// wheel hop, and the Welch RMS of xddot_s is 6.4 % high in 1.5-10 Hz).
#[test]
fn a_linear_quarter_car_agrees_with_the_welch_psd_of_its_time_response() {
    let body = r#"{ "name": "body", "fmu": "QuarterCarBody", "parameters": { "c_s": 1200 } }"#;
    let bands = "[[1.0, 1.5], [1.5, 10.0], [10.0, 25.0]]";
    let vars = r#"["body.xddot_s", "body.z", "body.x_u"]"#;
    // 800 sinusoids, as the studies: with 60 a band edge cuts a sinusoid's band near the
    // wheel-hop resonance, where the held value of the linearized PSD and the sinusoid's
    // whole power on one side of the edge differ by several per cent.
    let tire = TIRE.replace(r#""n_freq": 60"#, r#""n_freq": 800"#);
    let welch = write_study(
        "welch",
        &[body, tire.as_str()].join(","),
        TIRE_LINKS,
        &format!(
            r#"{{ "type": "psd", "variables": {vars}, "from": 10.0, "segment": 20.0,
                 "bands": {bands} }}"#
        ),
        "",
    );
    let text = std::fs::read_to_string(&welch).unwrap();
    std::fs::write(
        &welch,
        text.replacen('{', r#"{ "stop": 210.0, "step": 0.001,"#, 1),
    )
    .unwrap();
    let sys = welch.with_file_name("system.json");
    let text = std::fs::read_to_string(&sys).unwrap();
    std::fs::write(
        &sys,
        text.replace(
            r#""step": 1e-3"#,
            r#""step": 1e-3, "algorithm": "gauss-seidel", "extrapolation": 1"#,
        ),
    )
    .unwrap();
    let lin = write_study(
        "exact",
        &[body, tire.as_str()].join(","),
        TIRE_LINKS,
        &format!(r#"{{ "type": "linearized_psd", "variables": {vars}, "bands": {bands} }}"#),
        "",
    );
    let run = |p: &PathBuf| {
        let r = load(p)
            .unwrap_or_else(|e| panic!("{e}"))
            .run(Some(1), true)
            .unwrap();
        assert_eq!(r.failures(), 0, "{:?}", r.runs[0].error);
        r
    };
    let (w, l) = (run(&welch), run(&lin));
    for var in ["body.xddot_s", "body.z", "body.x_u"] {
        for (band, tol) in [("1-1.5", 0.03), ("1.5-10", 0.03), ("10-25", 0.03)] {
            let col = format!("{var} rms {band} Hz");
            let (got, want) = (l.column(&col).unwrap()[0], w.column(&col).unwrap()[0]);
            eprintln!(
                "{col}: linearized {got:.6e}, Welch {want:.6e}, {:+.4}",
                got / want - 1.0
            );
            assert!(
                (got / want - 1.0).abs() < tol,
                "{col}: linearized {got:e} against the Welch estimate {want:e}"
            );
        }
    }
}
