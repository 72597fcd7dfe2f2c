//! The `ModelStructure` of every FMU checked numerically through the C API (in-process, the
//! shared harness `tests/support`: the functions the exported symbols call), so that the declarations
//! in the variable tables cannot drift from the code:
//!
//! - `InitialUnknowns`: on a fresh instance per perturbation, every known (input and
//!   parameter) is perturbed in turn before `fmi2ExitInitializationMode`; an initial unknown
//!   (output or calculated parameter) that changes must list the known among its
//!   `dependencies` (soundness), and every listed dependency must change its unknown at one
//!   test point at least (exactness).
//! - `Outputs`: after one step, every input is perturbed in turn at the communication point;
//!   the same two checks against the direct-feedthrough `dependencies`.
//!
//! Test points: every combination of the values of the Enumeration and Boolean parameters
//! (the variants), at a start time off zero so that time-dependent initial values (a road
//! profile, a maneuver) are generic, plus a few points per FMU that reach a branch the
//! defaults do not (named in [`extra_points`]). Values are compared bit for bit: a known that
//! does not enter a computation cannot change its result at all.

mod support;

use std::collections::{BTreeMap, BTreeSet};

use support::{FMI2_OK, Fmu, fmi2Boolean};
use suspension::model::{Causality, Kind, Model, Var, VarStore};

/// Start time of every test point (off zero, see the module documentation).
const T0: f64 = 0.0123;
/// Communication step before the `Outputs` check.
const H: f64 = 1e-3;

/// A variable value, compared bit for bit.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Val {
    Real(u64),
    Int(i32),
    Bool(bool),
}

impl Val {
    fn of(var: &Var, x: f64) -> Val {
        match var.kind {
            Kind::Real => Val::Real(x.to_bits()),
            Kind::Integer | Kind::Enumeration(_) => Val::Int(x as i32),
            Kind::Boolean => Val::Bool(x != 0.0),
        }
    }
}

/// One instance of `M` through the shared C-API harness.
struct Inst<M: Model> {
    fmu: Fmu,
    _m: std::marker::PhantomData<M>,
}

impl<M: Model> Inst<M> {
    fn new() -> Inst<M> {
        Inst {
            fmu: Fmu::of::<M>(),
            _m: std::marker::PhantomData,
        }
    }

    fn set(&self, var: &Var, v: Val) -> bool {
        let r = [var.vr];
        let status = match v {
            Val::Real(b) => self.fmu.set_reals(&r, &[f64::from_bits(b)]),
            Val::Int(i) => self.fmu.set_integers(&r, &[i]),
            Val::Bool(b) => self.fmu.set_booleans(&r, &[b as fmi2Boolean]),
        };
        status == FMI2_OK
    }

    fn get(&self, var: &Var) -> Option<Val> {
        let r = [var.vr];
        match var.kind {
            Kind::Real => {
                let (s, x) = self.fmu.get_reals(&r);
                (s == FMI2_OK).then_some(Val::Real(x[0].to_bits()))
            }
            Kind::Integer | Kind::Enumeration(_) => {
                let (s, x) = self.fmu.get_integers(&r);
                (s == FMI2_OK).then_some(Val::Int(x[0]))
            }
            Kind::Boolean => {
                let (s, x) = self.fmu.get_booleans(&r);
                (s == FMI2_OK).then_some(Val::Bool(x[0] != 0))
            }
        }
    }

    /// A fresh instance with every known set to `knowns` (by value reference), initialized
    /// at [`T0`]; `None` when a call fails (impossible parameters).
    fn initialized(knowns: &BTreeMap<u32, Val>) -> Option<Inst<M>> {
        let inst = Inst::<M>::new();
        for (&r, &v) in knowns {
            if !inst.set(&M::Vars::vars()[r as usize], v) {
                return None;
            }
        }
        let ok = inst.fmu.setup_at(T0, None) == FMI2_OK
            && inst.fmu.enter_init() == FMI2_OK
            && inst.fmu.exit_init() == FMI2_OK;
        ok.then_some(inst)
    }

    /// The values of `vars`; `None` when a read fails.
    fn values(&self, vars: &[&Var]) -> Option<Vec<Val>> {
        vars.iter().map(|v| self.get(v)).collect()
    }
}

fn is_initial_unknown(v: &Var) -> bool {
    matches!(
        v.causality,
        Causality::Output | Causality::CalculatedParameter
    )
}

/// A generic input value: of the size of the variable's unit, distinct for every input so
/// that no difference of two inputs vanishes.
fn input_value(v: &Var) -> f64 {
    let scale = match v.unit {
        "m" => 0.01,
        "m/s" => 0.1,
        "m/s2" => 1.0,
        "N" => 100.0,
        _ => 0.5,
    };
    scale * (1.0 + 0.137 * v.vr as f64)
}

/// Values to try for a perturbed known of value `x` (the first that initializes is used).
fn perturbations(var: &Var, x: Val) -> Vec<Val> {
    match x {
        Val::Real(b) => {
            let x = f64::from_bits(b);
            let d = if x == 0.0 { 1e-3 } else { 1e-3 * x.abs() };
            vec![Val::Real((x + d).to_bits()), Val::Real((x - d).to_bits())]
        }
        Val::Int(i) => match var.kind {
            Kind::Enumeration(e) => (1..=e.items.len() as i32)
                .filter(|&k| k != i)
                .map(Val::Int)
                .collect(),
            _ => vec![Val::Int(i + 1), Val::Int(i - 1)],
        },
        Val::Bool(b) => vec![Val::Bool(!b)],
    }
}

/// A test point: the knowns by value reference.
type Point = BTreeMap<u32, Val>;

/// The default point: parameters at their start values, inputs at [`input_value`].
fn default_point<M: Model>() -> Point {
    M::Vars::vars()
        .iter()
        .filter_map(|v| match v.causality {
            Causality::Input => Some((v.vr, Val::of(v, input_value(v)))),
            Causality::Parameter => Some((v.vr, Val::of(v, v.start))),
            _ => None,
        })
        .collect()
}

/// Every combination of the Enumeration and Boolean parameter values over the default point.
fn variant_points<M: Model>() -> Vec<Point> {
    let mut points = vec![default_point::<M>()];
    for v in M::Vars::vars()
        .iter()
        .filter(|v| v.causality == Causality::Parameter)
    {
        let values: Vec<Val> = match v.kind {
            Kind::Enumeration(e) => (1..=e.items.len() as i32).map(Val::Int).collect(),
            Kind::Boolean => vec![Val::Bool(false), Val::Bool(true)],
            _ => continue,
        };
        points = points
            .iter()
            .flat_map(|p| {
                values.iter().map(move |&x| {
                    let mut q = p.clone();
                    q.insert(v.vr, x);
                    q
                })
            })
            .collect();
    }
    points
}

fn vr_of<M: Model>(name: &str) -> u32 {
    M::Vars::vars()
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("{}: no variable {name}", M::INFO.identifier))
        .vr
}

/// Points that reach branches the variant points do not, each applied to every variant
/// point: all inputs negated and ten times larger (other signs and magnitudes: switches,
/// limits), and per FMU the named settings.
fn extra_points<M: Model>() -> Vec<Point> {
    let real = |p: &Point, name: &str| match p[&vr_of::<M>(name)] {
        Val::Real(b) => f64::from_bits(b),
        other => panic!("{name}: {other:?}"),
    };
    let set = |p: &mut Point, name: &str, x: f64| {
        let r = vr_of::<M>(name);
        p.insert(r, Val::of(&M::Vars::vars()[r as usize], x));
    };
    let scale = |p: &mut Point, f: f64| {
        for v in M::Vars::vars()
            .iter()
            .filter(|v| v.causality == Causality::Input)
        {
            if let Val::Real(b) = p[&v.vr] {
                p.insert(v.vr, Val::Real((f * f64::from_bits(b)).to_bits()));
            }
        }
    };
    let mut changes: Vec<Box<dyn Fn(&mut Point)>> = vec![
        Box::new(|p: &mut Point| scale(p, -1.0)),
        Box::new(|p: &mut Point| scale(p, 10.0)),
    ];
    match M::INFO.identifier {
        "TireRoad" => {
            // Tire damping (c_t = 0 by default hides the velocities); the tire lifted off;
            // a logarithmic sweep under way at T0; the bump's contact point in the fillet
            // of radius r_f at T0 (u_0 + v T0 = -r).
            changes.push(Box::new(|p: &mut Point| set(p, "c_t", 200.0)));
            changes.push(Box::new(|p: &mut Point| set(p, "x_u", 0.05)));
            changes.push(Box::new(|p: &mut Point| {
                set(p, "f_end", 5.0);
                set(p, "t_sweep", 1.0);
            }));
            changes.push(Box::new(|p: &mut Point| {
                let u_0 = -real(p, "r") - real(p, "v") * T0;
                set(p, "u_0", u_0);
            }));
        }
        "TunableDamper" => {
            // On the switching lines of the on-off schemes (3.25: z zdot = 0; 3.27: xdot zdot
            // = 0), where z and xdot decide the force.
            changes.push(Box::new(|p: &mut Point| {
                set(p, "z", 0.0);
                set(p, "xdot", 0.0);
            }));
        }
        "EmActuator" => {
            // The ideal generator (L = 0: force algebraic in the inputs) with every gain and
            // the counter-emf on, then also held at its current limit (v = R i_a + e).
            let ideal = move |p: &mut Point| {
                set(p, "L", 0.0);
                set(p, "K_e", 0.5);
                set(p, "k_3", 0.1);
                set(p, "k_5", 1.0);
                set(p, "k_6", 0.1);
            };
            changes.push(Box::new(ideal));
            changes.push(Box::new(move |p: &mut Point| {
                ideal(p);
                set(p, "i_max", 1e-3);
            }));
        }
        "SdofBody" => changes.push(Box::new(|p: &mut Point| set(p, "c", 100.0))),
        "QuarterCarBody" => changes.push(Box::new(|p: &mut Point| set(p, "c_s", 100.0))),
        _ => {}
    }
    let mut out = Vec::new();
    for change in &changes {
        for mut p in variant_points::<M>() {
            change(&mut p);
            out.push(p);
        }
    }
    out
}

/// Pairs `(unknown, known)` by value reference.
type Pairs = BTreeSet<(u32, u32)>;

/// What the perturbations showed: the pairs seen to change, and the (known, point) pairs
/// no perturbation of which initialized.
#[derive(Default)]
struct Seen {
    changed: Pairs,
    untestable: Vec<String>,
}

/// Perturb every known of `point` before initialization; record which initial unknowns
/// change.
fn initial_unknowns_at<M: Model>(point: &Point, seen: &mut Seen) {
    let unknowns: Vec<&Var> = M::Vars::vars()
        .iter()
        .filter(|v| is_initial_unknown(v))
        .collect();
    let Some(base) = Inst::<M>::initialized(point).and_then(|i| i.values(&unknowns)) else {
        return;
    };
    for (&k, &x) in point {
        let var = &M::Vars::vars()[k as usize];
        let mut tested = false;
        for y in perturbations(var, x) {
            let mut p = point.clone();
            p.insert(k, y);
            let Some(vals) = Inst::<M>::initialized(&p).and_then(|i| i.values(&unknowns)) else {
                continue;
            };
            tested = true;
            for (u, (a, b)) in unknowns.iter().zip(base.iter().zip(&vals)) {
                if a != b {
                    seen.changed.insert((u.vr, k));
                }
            }
            // Both directions of a Real (a switch may turn one way only), every other value
            // of an Enumeration (another variant); one value otherwise.
            if matches!(var.kind, Kind::Integer | Kind::Boolean) {
                break;
            }
        }
        if !tested {
            seen.untestable
                .push(format!("{} at {:?}", var.name, variant_of::<M>(point)));
        }
    }
}

/// Outputs: step once from `point`, then perturb each input at the communication point.
fn outputs_at<M: Model>(point: &Point, seen: &mut Seen) {
    let outputs: Vec<&Var> = M::Vars::vars()
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .collect();
    let inputs: Vec<&Var> = M::Vars::vars()
        .iter()
        .filter(|v| v.causality == Causality::Input)
        .collect();
    // The instance after one step, with every input set (again) at the point.
    let after_step = |k: Option<(u32, Val)>| -> Option<Vec<Val>> {
        let inst = Inst::<M>::initialized(point)?;
        if inst.fmu.step(T0, H) != FMI2_OK {
            return None;
        }
        for v in &inputs {
            let x = match k {
                Some((r, y)) if r == v.vr => y,
                _ => point[&v.vr],
            };
            if !inst.set(v, x) {
                return None;
            }
        }
        inst.values(&outputs)
    };
    let Some(base) = after_step(None) else {
        return;
    };
    for v in &inputs {
        let mut tested = false;
        for y in perturbations(v, point[&v.vr]) {
            let Some(vals) = after_step(Some((v.vr, y))) else {
                continue;
            };
            tested = true;
            for (o, (a, b)) in outputs.iter().zip(base.iter().zip(&vals)) {
                if a != b {
                    seen.changed.insert((o.vr, v.vr));
                }
            }
        }
        if !tested {
            seen.untestable
                .push(format!("{} at {:?}", v.name, variant_of::<M>(point)));
        }
    }
}

/// The variant of a point: its Enumeration and Boolean parameter values, for messages.
fn variant_of<M: Model>(point: &Point) -> String {
    let parts: Vec<String> = point
        .iter()
        .filter_map(|(&r, &x)| {
            let v = &M::Vars::vars()[r as usize];
            match (v.causality, v.kind, x) {
                (Causality::Parameter, Kind::Enumeration(_), Val::Int(i)) => {
                    Some(format!("{} = {i}", v.name))
                }
                (Causality::Parameter, Kind::Boolean, Val::Bool(b)) => {
                    Some(format!("{} = {b}", v.name))
                }
                _ => None,
            }
        })
        .collect();
    parts.join(", ")
}

fn name<M: Model>(r: u32) -> &'static str {
    M::Vars::vars()[r as usize].name
}

/// Compare what was seen with what is declared: undeclared dependencies (a known changed an
/// unknown that does not list it) and declared ones never seen. Returns the failures.
fn compare<M: Model>(what: &str, seen: &Seen, declared: &Pairs) -> Vec<String> {
    let mut failures = Vec::new();
    for &(u, k) in seen.changed.difference(declared) {
        failures.push(format!(
            "{} {what}: {} changes with {}, which is not among its dependencies",
            M::INFO.identifier,
            name::<M>(u),
            name::<M>(k)
        ));
    }
    // A Boolean changes on a switching surface only, which the perturbations of a generic
    // point do not reach: its declared dependencies are checked for soundness only.
    let boolean = |u: u32| M::Vars::vars()[u as usize].kind == Kind::Boolean;
    for &(u, k) in declared.difference(&seen.changed) {
        if boolean(u) {
            continue;
        }
        failures.push(format!(
            "{} {what}: {} declares a dependency on {} that no test point shows",
            M::INFO.identifier,
            name::<M>(u),
            name::<M>(k)
        ));
    }
    failures
}

/// The declared `InitialUnknowns` and `Outputs` pairs of `M`.
fn declared<M: Model>() -> (Pairs, Pairs) {
    let mut initial = Pairs::new();
    let mut outputs = Pairs::new();
    for v in M::Vars::vars() {
        if is_initial_unknown(v) {
            for k in M::Vars::initial_dependencies(v).unwrap() {
                initial.insert((v.vr, k));
            }
        }
        if v.causality == Causality::Output {
            for d in v.depends {
                outputs.insert((v.vr, vr_of::<M>(d)));
            }
        }
    }
    (initial, outputs)
}

/// Both checks for `M` over all its test points; panics with every failure.
fn check<M: Model>() {
    let id = M::INFO.identifier;
    let mut points = variant_points::<M>();
    points.extend(extra_points::<M>());
    let (mut initial, mut outputs) = (Seen::default(), Seen::default());
    let mut initialized = 0;
    for p in &points {
        if Inst::<M>::initialized(p).is_some() {
            initialized += 1;
        }
        initial_unknowns_at::<M>(p, &mut initial);
        outputs_at::<M>(p, &mut outputs);
    }
    assert!(initialized > 0, "{id}: no test point initializes");
    let (decl_initial, decl_outputs) = declared::<M>();
    // The observed structure, for the reader of a failure (`--nocapture`).
    for (what, seen) in [("InitialUnknowns", &initial), ("Outputs", &outputs)] {
        let mut by_unknown: BTreeMap<u32, Vec<&str>> = BTreeMap::new();
        for &(u, k) in &seen.changed {
            by_unknown.entry(u).or_default().push(name::<M>(k));
        }
        eprintln!(
            "{id} {what} seen over {} points ({initialized} initialize):",
            points.len()
        );
        for (u, ks) in by_unknown {
            eprintln!("  {}: {}", name::<M>(u), ks.join(", "));
        }
        if !seen.untestable.is_empty() {
            eprintln!("  not perturbable: {}", seen.untestable.join("; "));
        }
    }
    let mut failures = compare::<M>("InitialUnknowns", &initial, &decl_initial);
    failures.extend(compare::<M>("Outputs", &outputs, &decl_outputs));
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// One test per FMU of the one list (`suspension::for_every_fmu!`), named after its crate
/// directory.
macro_rules! checks {
    (; $($M:path: $test:ident),* $(,)?) => {
        $( #[test] fn $test() { check::<$M>(); } )*
    };
}

suspension::for_every_fmu!(checks);
