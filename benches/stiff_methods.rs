//! The stiff method choice, measured: the product's ROS34PW2 Rosenbrock
//! (`suspension::physics::stiff`) against the ESDIRK candidate with a simplified Newton that
//! reuses the Jacobian and its LU (`benches/support/esdirk.rs`), on the physics level (no FMI
//! layer, the same system objects and input sequence for both), on the benchmark runs of
//! `benches/tunable_damper.rs` and `benches/hydropneumatic.rs`: 10 s in 1 ms communication
//! steps, rtol 1e-4, with input derivatives and with the inputs held.
//!
//! `cargo bench --bench stiff_methods` prints, per run and method: time per communication
//! step, real-time factor, steps, rejected steps, right-hand sides, Jacobians, LUs and Newton
//! iterations per communication step, and the accuracy rule: peak force and
//! energy dissipated in the last cycle against a rtol 1e-10 ROS34PW2 run (and the ESDIRK at
//! rtol 1e-10 against that run, state by state, relative to each state's range).
//!
//! `cargo bench --bench stiff_methods -- --only <damper5|strut4|strut5> <deriv|held>
//! <ros [ROS2|ROS3|ROS34PW2|RODAS4 [rtol]]|esdirk|esdirk-equal|diffsol>` runs that one 10 s run
//! once (for `valgrind --tool=callgrind --toggle-collect='*measured_run*'`: instructions per
//! communication step = Ir / 10 000).
//!
//! `cargo bench --bench stiff_methods -- --work-precision [file.csv]` writes the
//! work-precision table of `docs/stiff-integrator-choice.md` (`support/work_precision.rs`);
//! `tools/plot_work_precision.py` draws it.

use std::f64::consts::PI;
use std::hint::black_box;

use suspension::physics::hydropneumatic::{HydroParams, HydroStruts, StrutInputs, SuspensionModel};
use suspension::physics::relief_damper::{DamperInputs, ReliefDamperModel, ReliefDamperParams};
use suspension::physics::stiff::{
    Driven, FixedStiffIntegrator, StiffMethod, StiffOptions, StiffSystem,
};

#[path = "support/diffsol_tr_bdf2.rs"]
mod diffsol_tr_bdf2;
#[path = "support/esdirk.rs"]
mod esdirk;
#[path = "support/table.rs"]
mod table;
#[path = "support/work_precision.rs"]
mod work_precision;
use esdirk::{Esdirk, EsdirkOptions};
use table::best_of;

const H: f64 = 1e-3;
const STEPS: usize = 10_000;

/// A benchmark run: the system, its inputs per interval, the force outputs.
trait Case: Clone {
    type Sys: StiffSystem + 'static;
    fn system(&self) -> Self::Sys;
    fn y0(&self) -> Vec<f64>;
    fn nominal(&self) -> Vec<f64>;
    /// Set the inputs of the interval starting at `t` (derivatives zero when held).
    fn set_inputs(&self, sys: &mut Self::Sys, t: f64, derivatives: bool);
    /// Forces and displacements `[(f, z)]` at the end of the interval ending at `t`.
    fn forces(&self, sys: &Self::Sys, y: &[f64], t: f64) -> [(f64, f64); 2];
    /// Communication steps per input cycle.
    fn cycle(&self) -> usize;
}

#[derive(Clone)]
struct Damper5;
const WD: f64 = 2.0 * PI * 5.0;
const ZD: f64 = 0.05;
impl Case for Damper5 {
    type Sys = Driven<ReliefDamperModel>;
    fn system(&self) -> Driven<ReliefDamperModel> {
        let m = ReliefDamperModel::new(ReliefDamperParams::default()).unwrap();
        Driven::new(m, 0.0, DamperInputs::default(), DamperInputs::default())
    }
    fn y0(&self) -> Vec<f64> {
        self.system().model().equilibrium_state().to_vec()
    }
    fn nominal(&self) -> Vec<f64> {
        self.system().model().nominal_scales()
    }
    fn set_inputs(&self, sys: &mut Driven<ReliefDamperModel>, t: f64, derivatives: bool) {
        let (s, c) = (WD * t).sin_cos();
        let (dz, dzdot) = if derivatives {
            (ZD * WD * c, -ZD * WD * WD * s)
        } else {
            (0.0, 0.0)
        };
        let u = DamperInputs {
            z: ZD * s,
            zdot: ZD * WD * c,
        };
        sys.set_inputs(t, u, DamperInputs { z: dz, zdot: dzdot });
    }
    fn forces(&self, sys: &Driven<ReliefDamperModel>, y: &[f64], t: f64) -> [(f64, f64); 2] {
        [(sys.model().outputs(y).f, ZD * (WD * t).sin()), (0.0, 0.0)]
    }
    fn cycle(&self) -> usize {
        200
    }
}

#[derive(Clone)]
struct Strut(SuspensionModel);
const WS: f64 = 2.0 * PI * 2.0;
const ZS: f64 = 0.02;
fn strut_inputs(t: f64) -> (StrutInputs, StrutInputs) {
    let (s, c) = (WS * t).sin_cos();
    let (z, zd, zdd) = (ZS * s, ZS * WS * c, -ZS * WS * WS * s);
    (
        StrutInputs {
            z_l: -z,
            zdot_l: -zd,
            z_r: z,
            zdot_r: zd,
        },
        StrutInputs {
            z_l: -zd,
            zdot_l: -zdd,
            z_r: zd,
            zdot_r: zdd,
        },
    )
}
impl Strut {
    fn struts(&self) -> HydroStruts {
        HydroStruts::new(HydroParams::default(), self.0).unwrap()
    }
}
impl Case for Strut {
    type Sys = Driven<HydroStruts>;
    fn system(&self) -> Driven<HydroStruts> {
        Driven::new(
            self.struts(),
            0.0,
            StrutInputs::default(),
            StrutInputs::default(),
        )
    }
    fn y0(&self) -> Vec<f64> {
        self.struts().quasi_static_state(0.0, 0.0).unwrap()
    }
    fn nominal(&self) -> Vec<f64> {
        self.struts().nominal_magnitudes()
    }
    fn set_inputs(&self, sys: &mut Driven<HydroStruts>, t: f64, derivatives: bool) {
        let (u, du) = strut_inputs(t);
        sys.set_inputs(
            t,
            u,
            if derivatives {
                du
            } else {
                StrutInputs::default()
            },
        );
    }
    fn forces(&self, sys: &Driven<HydroStruts>, y: &[f64], t: f64) -> [(f64, f64); 2] {
        let u = sys.inputs_at(t);
        let o = sys.model().outputs(y, &u).unwrap();
        let (exact, _) = strut_inputs(t);
        [(o.f_l, exact.z_l), (o.f_r, exact.z_r)]
    }
    fn cycle(&self) -> usize {
        500
    }
}

/// Each integrator, seen the same way by the run loop.
trait Integ<S> {
    fn sys_mut(&mut self) -> &mut S;
    fn sys(&self) -> &S;
    fn step_to(&mut self, t: f64);
    fn y(&self) -> &[f64];
    /// steps, rejected, RHS, Jacobians, LUs, Newton iterations (totals).
    fn counts(&self) -> [u64; 6];
}

/// The common part of [`Integ`] for an integrator type with `system`, `system_mut`,
/// `advance` and `y` methods of those names; `$counts` maps it to the six counts.
macro_rules! integ {
    ([$($g:tt)*] $t:ty, {$($w:tt)*}, $counts:expr) => {
        impl<$($g)*> Integ<S> for $t
        where
            $($w)*
        {
            fn sys_mut(&mut self) -> &mut S {
                self.system_mut()
            }
            fn sys(&self) -> &S {
                self.system()
            }
            fn step_to(&mut self, t: f64) {
                self.advance(t).unwrap()
            }
            fn y(&self) -> &[f64] {
                <$t>::y(self)
            }
            fn counts(&self) -> [u64; 6] {
                $counts(self)
            }
        }
    };
}

integ!(
    [S: StiffSystem, const N: usize] FixedStiffIntegrator<S, N>,
    {nalgebra::Const<N>: nalgebra::DimMin<nalgebra::Const<N>, Output = nalgebra::Const<N>>},
    |i: &FixedStiffIntegrator<S, N>| {
        let s = i.stats();
        [s.steps, s.rejected, s.rhs, s.jacobians, s.lus, 0]
    }
);
integ!(
    [S: StiffSystem, const N: usize] Esdirk<S, N>,
    {nalgebra::Const<N>: nalgebra::DimMin<nalgebra::Const<N>, Output = nalgebra::Const<N>>},
    |i: &Esdirk<S, N>| {
        let s = i.stats();
        [s.steps, s.rejected, s.rhs, s.jacobians, s.lus, s.newton]
    }
);
integ!(
    [S: StiffSystem + 'static] diffsol_tr_bdf2::StiffIntegrator<S>,
    {S: 'static},
    |i: &diffsol_tr_bdf2::StiffIntegrator<S>| [i.state().n_steps, 0, 0, 0, 0, 0]
);

/// The result of one 10 s run.
struct Run {
    forces: Vec<[(f64, f64); 2]>,
    states: Vec<Vec<f64>>,
    counts: [u64; 6],
}

#[inline(never)]
fn measured_run<C: Case, I: Integ<C::Sys>>(
    case: &C,
    integ: &mut I,
    derivatives: bool,
    keep: bool,
) -> Run {
    let mut forces = Vec::with_capacity(STEPS);
    let mut states = Vec::new();
    for k in 0..STEPS {
        let t = k as f64 * H;
        case.set_inputs(integ.sys_mut(), t, derivatives);
        integ.step_to(t + H);
        forces.push(case.forces(integ.sys(), integ.y(), t + H));
        if keep {
            states.push(integ.y().to_vec());
        }
    }
    Run {
        forces,
        states,
        counts: integ.counts(),
    }
}

#[derive(Clone, Copy, Debug)]
enum Method {
    /// The product's Rosenbrock integrator with one of its tableaus.
    Ros(StiffMethod),
    /// The integrator before the fixed-size integrator (diffsol TR-BDF2 rebuilt per interval): steps only.
    Diffsol,
    Esdirk(EsdirkOptions),
}

/// The product's default, ROS34PW2.
const ROS: Method = Method::Ros(StiffMethod::Ros34Pw2);

/// The tableau of a name of [`StiffMethod::name`].
fn method_named(name: &str) -> StiffMethod {
    StiffMethod::ALL
        .into_iter()
        .find(|m| m.name() == name)
        .unwrap_or_else(|| panic!("method {name}: one of ROS2, ROS3, ROS34PW2, RODAS4"))
}

fn run_n<C: Case, const N: usize>(
    case: &C,
    m: Method,
    rtol: f64,
    derivatives: bool,
    keep: bool,
) -> Run
where
    nalgebra::Const<N>: nalgebra::DimMin<nalgebra::Const<N>, Output = nalgebra::Const<N>>,
{
    let (sys, y0, nom) = (case.system(), case.y0(), case.nominal());
    match m {
        Method::Ros(method) => {
            let opts = StiffOptions {
                method,
                ..StiffOptions::new(rtol, nom)
            };
            let mut i = FixedStiffIntegrator::<C::Sys, N>::new(sys, 0.0, &y0, opts).unwrap();
            measured_run(case, &mut i, derivatives, keep)
        }
        Method::Diffsol => {
            let o = diffsol_tr_bdf2::StiffOptions::new(rtol, nom);
            let mut i = diffsol_tr_bdf2::StiffIntegrator::new(sys, 0.0, &y0, o).unwrap();
            measured_run(case, &mut i, derivatives, keep)
        }
        Method::Esdirk(o) => {
            let o = EsdirkOptions { rtol, ..o };
            let mut i = Esdirk::<C::Sys, N>::new(sys, 0.0, &y0, &nom, o).unwrap();
            measured_run(case, &mut i, derivatives, keep)
        }
    }
}

#[derive(Clone, Copy, PartialEq)]
enum Which {
    Damper5,
    Strut4,
    Strut5,
}

fn run(w: Which, m: Method, rtol: f64, derivatives: bool, keep: bool) -> Run {
    match w {
        Which::Damper5 => run_n::<_, 7>(&Damper5, m, rtol, derivatives, keep),
        Which::Strut4 => run_n::<_, 10>(
            &Strut(SuspensionModel::TunableHigherOrder),
            m,
            rtol,
            derivatives,
            keep,
        ),
        Which::Strut5 => run_n::<_, 6>(
            &Strut(SuspensionModel::InterconnectedCompliant),
            m,
            rtol,
            derivatives,
            keep,
        ),
    }
}

fn cycle(w: Which) -> usize {
    match w {
        Which::Damper5 => Damper5.cycle(),
        _ => 500,
    }
}

/// Peak |f| over the run and the energy `sum of f dz` (trapezoidal) of the last cycle.
fn peak_and_energy(r: &Run, cycle: usize) -> (f64, f64) {
    let p = r
        .forces
        .iter()
        .fold(0.0f64, |m, f| m.max(f[0].0.abs()).max(f[1].0.abs()));
    let n = r.forces.len();
    let mut e = 0.0;
    for k in n - cycle..n {
        for s in 0..2 {
            let (a, b) = (r.forces[k - 1][s], r.forces[k][s]);
            e += 0.5 * (a.0 + b.0) * (b.1 - a.1);
        }
    }
    (p, e)
}

/// Largest deviation of `a` from `b` over the run, per state, relative to the state's range
/// in `b`; the worst state.
fn state_deviation(a: &Run, b: &Run) -> f64 {
    let n = b.states[0].len();
    (0..n)
        .map(|i| {
            let (lo, hi) = b
                .states
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), y| {
                    (l.min(y[i]), h.max(y[i]))
                });
            let dev = a
                .states
                .iter()
                .zip(&b.states)
                .map(|(x, y)| (x[i] - y[i]).abs())
                .fold(0.0, f64::max);
            dev / (hi - lo)
        })
        .fold(0.0, f64::max)
}

fn variants() -> Vec<(String, Method)> {
    let d = EsdirkOptions::new(1e-4);
    if let Ok(spec) = std::env::var("ESDIRK_GRID") {
        // Exploration: "theta_jac,kappa,lu_band,equal,extrapolate;..."
        let mut v = vec![("ROS34PW2".to_string(), ROS)];
        for item in spec.split(';') {
            let x: Vec<f64> = item.split(',').map(|s| s.parse().unwrap()).collect();
            let o = EsdirkOptions {
                theta_jac: x[0],
                kappa: x[1],
                lu_band: x[2],
                equal_steps: x[3] != 0.0,
                extrapolate: x[4] != 0.0,
                ..d
            };
            v.push((format!("E {item}"), Method::Esdirk(o)));
        }
        return v;
    }
    vec![
        ("ROS34PW2".into(), ROS),
        ("ESDIRK3(2)4L".into(), Method::Esdirk(d)),
        (
            "ESDIRK, J every step".into(),
            Method::Esdirk(EsdirkOptions {
                theta_jac: -1.0,
                ..d
            }),
        ),
        (
            "ESDIRK, equal steps".into(),
            Method::Esdirk(EsdirkOptions {
                equal_steps: true,
                ..d
            }),
        ),
        ("diffsol TR-BDF2 (before)".into(), Method::Diffsol),
    ]
}

fn reps() -> usize {
    std::env::var("REPS").map_or(3, |r| r.parse().unwrap())
}

fn table(which: &[Which]) {
    let cols = [
        "us/step", "x real", "steps", "rej", "RHS", "Jac", "LU", "Newton", "peak dev", "E dev",
    ];
    let cols: Vec<String> = cols.iter().map(|c| format!("{c:>8}")).collect();
    println!("{:<30} {}", "run / method", cols.join(" "));
    for &w in which {
        for derivatives in [true, false] {
            let how = if derivatives { "deriv" } else { "held" };
            let reference = run(w, ROS, 1e-10, derivatives, true);
            let (p_ref, e_ref) = peak_and_energy(&reference, cycle(w));
            let name = match w {
                Which::Damper5 => "damper v5",
                Which::Strut4 => "strut v4",
                Which::Strut5 => "strut v5",
            };
            println!(
                "{name}, {how}: rtol 1e-10 reference peak {p_ref:.3} N, energy/cycle {e_ref:.4} J"
            );
            if std::env::var_os("ESDIRK_GRID").is_none() {
                let tight = run(
                    w,
                    Method::Esdirk(EsdirkOptions::new(1e-10)),
                    1e-10,
                    derivatives,
                    true,
                );
                println!(
                    "  ESDIRK at rtol 1e-10 vs the reference: states within {:.1e} of range; {:?} per comm. step",
                    state_deviation(&tight, &reference),
                    tight.counts.map(|c| c as f64 / STEPS as f64)
                );
            }
            for (label, m) in variants() {
                let (secs, r) = best_of(reps(), || run(w, m, 1e-4, derivatives, false));
                let (p, e) = peak_and_energy(&r, cycle(w));
                let c = r.counts.map(|c| c as f64 / STEPS as f64);
                println!(
                    "{:<30} {:>8.3} {:>8.0} {:>8.2} {:>8.2} {:>8.2} {:>8.2} {:>8.2} {:>8.2} {:>8.1e} {:>8.1e}",
                    format!("  {label}"),
                    secs / STEPS as f64 * 1e6,
                    10.0 / secs,
                    c[0],
                    c[1],
                    c[2],
                    c[3],
                    c[4],
                    c[5],
                    (p - p_ref).abs() / p_ref,
                    (e - e_ref).abs() / e_ref.abs()
                );
            }
        }
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if let Some(i) = args.iter().position(|a| a == "--only") {
        let w = match args[i + 1].as_str() {
            "damper5" => Which::Damper5,
            "strut4" => Which::Strut4,
            "strut5" => Which::Strut5,
            x => panic!("--only {x}: damper5, strut4 or strut5"),
        };
        let derivatives = args[i + 2] == "deriv";
        let m = match args[i + 3].as_str() {
            "ros" => args
                .get(i + 4)
                .map_or(ROS, |name| Method::Ros(method_named(name))),
            "diffsol" => Method::Diffsol,
            "esdirk-equal" => Method::Esdirk(EsdirkOptions {
                equal_steps: true,
                ..EsdirkOptions::new(1e-4)
            }),
            _ => Method::Esdirk(EsdirkOptions::new(1e-4)),
        };
        let rtol = args.get(i + 5).map_or(1e-4, |r| r.parse().unwrap());
        let r = black_box(run(w, m, rtol, derivatives, false));
        println!(
            "{:?} per comm. step",
            r.counts.map(|c| c as f64 / STEPS as f64)
        );
        return;
    }
    if let Some(i) = args.iter().position(|a| a == "--work-precision") {
        work_precision::write(args.get(i + 1).map_or("docs/work-precision.csv", |s| s));
        return;
    }
    let mut which = vec![];
    for (flag, w) in [
        ("damper5", Which::Damper5),
        ("strut4", Which::Strut4),
        ("strut5", Which::Strut5),
    ] {
        if args.iter().any(|a| a == flag) {
            which.push(w);
        }
    }
    if which.is_empty() {
        which = vec![Which::Damper5, Which::Strut4, Which::Strut5];
    }
    table(&which);
}
