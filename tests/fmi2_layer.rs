//! The generic FMI 2.0 Co-Simulation layer driven in-process through
//! `suspension::fmi2::api::*::<TireRoad>` with the shared harness (`tests/support`), whose
//! logger captures messages.

mod support;

use std::f64::consts::TAU;
use std::ffi::{CStr, CString};

use proptest::prelude::*;
use support::*;
use suspension::components::TireRoad;
use suspension::components::tire_road::{TireRoadVars, vr};
use suspension::fmi2::api;
use suspension::model::VarStore;

type M = TireRoad;

fn fmu() -> Fmu {
    Fmu::of::<M>()
}

fn guid() -> CString {
    CString::new(suspension::model::guid::<M>()).unwrap()
}

/// `fmi2Instantiate` of TireRoad with the given GUID and type.
fn instantiate_with(guid: &CStr, ty: fmi2Type) -> (fmi2Component, Box<Log>) {
    instantiate(&Target::of::<M>(), guid, ty)
}

impl Fmu {
    /// Instantiated, parameters set by `params`, initialized at t = 0 (StepComplete).
    fn initialized(params: &[(u32, Param)]) -> Fmu {
        let f = fmu();
        for &(r, p) in params {
            assert_eq!(f.set(r, p), FMI2_OK, "{:?}", f.messages());
        }
        f.initialize();
        f
    }

    fn set(&self, r: u32, p: Param) -> fmi2Status {
        match p {
            Param::R(x) => self.set_real(r, x),
            Param::I(i) => self.set_integers(&[r], &[i]),
        }
    }

    /// Steps `first..first + n` of size h (step i starts at t = i h, so a split run sees
    /// the same time values as a whole one) with x_u following a ramp; the bits of f, x_r,
    /// xdot_r after each step.
    fn run(&self, first: usize, h: f64, n: usize) -> Vec<[u64; 3]> {
        (first..first + n)
            .map(|i| {
                let t = i as f64 * h;
                assert_eq!(self.set_real(vr::x_u, 1e-3 * t), FMI2_OK);
                assert_eq!(self.step(t, h), FMI2_OK, "{:?}", self.messages());
                [vr::f, vr::x_r, vr::xdot_r].map(|r| self.real(r).to_bits())
            })
            .collect()
    }
}

#[derive(Clone, Copy, Debug)]
enum Param {
    R(f64),
    I(i32),
}
use Param::{I, R};

/// Value reference of a parameter of TireRoad's blocks (rows have `vr` constants).
fn p(name: &str) -> u32 {
    TireRoadVars::vr_of(name).expect(name)
}

fn harmonic() -> Vec<(u32, Param)> {
    vec![
        (p("road"), I(2)),
        (p("X_1"), R(0.02)),
        (p("f_exc"), R(1.5)),
        (p("c_t"), R(300.0)),
    ]
}

fn random(seed: i32) -> Vec<(u32, Param)> {
    vec![
        (p("road"), I(5)),
        (p("seed"), I(seed)),
        (p("n_freq"), I(200)),
    ]
}

#[derive(Clone, Copy, Debug)]
enum S {
    Instantiated,
    Init,
    StepComplete,
    Terminated,
    Error,
}

/// A fresh instance brought to state `s`.
fn in_state(s: S) -> Fmu {
    let f = fmu();
    if matches!(s, S::Instantiated) {
        return f;
    }
    assert_eq!(f.setup(), FMI2_OK);
    assert_eq!(f.enter_init(), FMI2_OK);
    if matches!(s, S::Init) {
        return f;
    }
    assert_eq!(f.exit_init(), FMI2_OK);
    match s {
        S::Terminated => assert_eq!(f.terminate(), FMI2_OK),
        // A step that does not start at the FMU's time fails and puts it in Error.
        S::Error => assert_eq!(f.step(1.0, 0.1), FMI2_ERROR),
        _ => {}
    }
    f
}

/// A call that is legal in state `s`.
fn legal_call(f: &Fmu, s: S) -> fmi2Status {
    match s {
        S::Instantiated => f.set_real(p("k_t"), 1.0e5),
        S::StepComplete => f.step(0.0, 0.01),
        _ => f.get_real(vr::f).0,
    }
}

/// After a call answered `fmi2Error` the instance is in the Error state (FMI 2.0 section
/// 4.2.4): a step is refused naming that state, and `fmi2Reset` brings it back to
/// Instantiated, where it works again.
fn assert_in_error_state(f: &Fmu, what: &str) {
    assert_eq!(f.step(0.0, 0.01), FMI2_ERROR, "{what}");
    assert!(
        f.last_error().contains("in state Error"),
        "{what}: {:?}",
        f.messages()
    );
    assert_eq!(f.reset(), FMI2_OK, "{what}");
    assert_eq!(
        legal_call(f, S::Instantiated),
        FMI2_OK,
        "{what}: {:?}",
        f.messages()
    );
}

#[test]
fn calls_in_the_wrong_state_fail_with_a_reason() {
    type Call = fn(&Fmu) -> fmi2Status;
    let cases: &[(&str, S, Call, &str)] = &[
        (
            "fmi2DoStep",
            S::Instantiated,
            |f| f.step(0.0, 0.01),
            "state",
        ),
        ("fmi2DoStep", S::Init, |f| f.step(0.0, 0.01), "state"),
        ("fmi2DoStep", S::Terminated, |f| f.step(0.0, 0.01), "state"),
        ("fmi2DoStep", S::Error, |f| f.step(0.0, 0.01), "state"),
        ("fmi2SetupExperiment", S::Init, Fmu::setup, "state"),
        ("fmi2SetupExperiment", S::StepComplete, Fmu::setup, "state"),
        (
            "fmi2EnterInitializationMode",
            S::Init,
            Fmu::enter_init,
            "state",
        ),
        (
            "fmi2EnterInitializationMode",
            S::StepComplete,
            Fmu::enter_init,
            "state",
        ),
        (
            "fmi2ExitInitializationMode",
            S::Instantiated,
            Fmu::exit_init,
            "state",
        ),
        (
            "fmi2ExitInitializationMode",
            S::StepComplete,
            Fmu::exit_init,
            "state",
        ),
        ("fmi2Terminate", S::Instantiated, Fmu::terminate, "state"),
        ("fmi2Terminate", S::Init, Fmu::terminate, "state"),
        (
            "fmi2GetReal",
            S::Instantiated,
            |f| f.get_real(vr::f).0,
            "state",
        ),
        (
            "fmi2SetReal",
            S::Terminated,
            |f| f.set_real(vr::x_u, 0.1),
            "state",
        ),
        (
            "fmi2SetReal",
            S::StepComplete,
            |f| f.set_real(p("k_t"), 1e5),
            "k_t",
        ),
        (
            "fmi2SetReal",
            S::StepComplete,
            |f| f.set_real(vr::f, 1.0),
            "f (causality Output",
        ),
        (
            "fmi2SetInteger",
            S::StepComplete,
            |f| f.set(p("road"), I(2)),
            "road",
        ),
        (
            "fmi2GetRealOutputDerivatives",
            S::Instantiated,
            |f| f.output_derivative(vr::x_r, 1).0,
            "state",
        ),
        (
            "fmi2SetRealInputDerivatives",
            S::Terminated,
            |f| f.set_input_derivative(vr::x_r_in, 1, 1.0),
            "state",
        ),
        (
            "fmi2GetRealStatus",
            S::Instantiated,
            |f| {
                let mut t = 0.0;
                unsafe { api::get_real_status::<M>(f.c, FMI2_LAST_SUCCESSFUL_TIME, &mut t) }
            },
            "state",
        ),
    ];
    for &(function, state, call, reason) in cases {
        let f = in_state(state);
        assert_eq!(call(&f), FMI2_ERROR, "{function} in {state:?} must fail");
        let msg = f.last_error();
        assert!(
            msg.contains(function) && msg.contains(reason),
            "{function} in {state:?}: log line {msg:?} should name the function and {reason:?}"
        );
        assert_in_error_state(&f, &format!("{function} in {state:?}"));
    }
}

#[test]
fn bad_arguments_fail_with_a_reason() {
    type Call = fn(&Fmu) -> fmi2Status;
    let cases: &[(S, Call, &str)] = &[
        (
            S::StepComplete,
            |f| f.get_real(999).0,
            "unknown value reference 999",
        ),
        (
            S::StepComplete,
            |f| unsafe { api::get_real::<M>(f.c, std::ptr::null(), 2, std::ptr::null_mut()) },
            "null array",
        ),
        (
            S::StepComplete,
            |f| unsafe { api::get_integer::<M>(f.c, &vr::f, 1, &mut 0) },
            "f has type Real",
        ),
        (
            S::Instantiated,
            |f| f.set(p("road"), I(7)),
            "road = 7 rejected",
        ),
        (
            S::Instantiated,
            |f| f.set(p("k_t"), I(7)),
            "k_t has type Real",
        ),
        (
            S::StepComplete,
            |f| f.step(0.0, -0.1),
            "communicationStepSize",
        ),
        (
            S::StepComplete,
            |f| f.step(0.5, 0.1),
            "differs from the FMU time",
        ),
        (
            S::StepComplete,
            |f| f.output_derivative(p("k_t"), 1).0,
            "k_t is not a Real output",
        ),
        (
            S::StepComplete,
            |f| f.set_input_derivative(vr::f, 1, 1.0),
            "f is not a Real input",
        ),
        (
            S::StepComplete,
            |f| f.set_input_derivative(vr::x_r_in, 2, 1.0),
            "order 2",
        ),
        (
            S::StepComplete,
            |f| f.set_input_derivative(vr::x_r_in, 1, f64::INFINITY),
            "not finite",
        ),
        // fmi2EnterEventMode is Model Exchange: the export macro routes it to `unsupported`.
        (
            S::StepComplete,
            |f| unsafe { api::unsupported::<M>(f.c, "fmi2EnterEventMode") },
            "not supported",
        ),
    ];
    for &(state, call, reason) in cases {
        let f = in_state(state);
        assert_eq!(call(&f), FMI2_ERROR, "{reason}");
        let msg = f.last_error();
        assert!(msg.contains(reason), "{reason}: {msg}");
        // Values stay readable for diagnosis in the Error state.
        assert_eq!(f.get_real(vr::x_u).0, FMI2_OK, "{reason}");
        assert_in_error_state(&f, reason);
    }
}

/// A set call with several values is all or nothing: a value rejected after an accepted one
/// (an Enumeration item out of range, a non-finite Real) leaves every variable as it was.
#[test]
fn a_rejected_multi_value_set_changes_nothing() {
    let f = in_state(S::Init);
    let mut road = 0;
    unsafe { api::get_integer::<M>(f.c, &p("road"), 1, &mut road) };
    let (vrs, bad) = ([p("road"), p("road")], [4, 9]);
    assert_eq!(
        unsafe { api::set_integer::<M>(f.c, vrs.as_ptr(), 2, bad.as_ptr()) },
        FMI2_ERROR
    );
    assert!(
        f.last_error().contains("road = 9 rejected"),
        "{}",
        f.last_error()
    );
    let mut after = 0;
    unsafe { api::get_integer::<M>(f.c, &p("road"), 1, &mut after) };
    assert_eq!(
        after, road,
        "the first, valid value must not have been stored"
    );
    // The refusal left the instance in the Error state; a new one for the Real case.
    let f = in_state(S::Init);
    let (k_t, c_t) = (f.real(p("k_t")), f.real(p("c_t")));
    let (vrs, bad) = ([p("k_t"), p("c_t")], [1.0e5, f64::NAN]);
    assert_eq!(
        unsafe { api::set_real::<M>(f.c, vrs.as_ptr(), 2, bad.as_ptr()) },
        FMI2_ERROR
    );
    assert!(
        f.last_error().contains("c_t = NaN rejected"),
        "{}",
        f.last_error()
    );
    assert_eq!((f.real(p("k_t")), f.real(p("c_t"))), (k_t, c_t));
}

#[test]
fn free_null_is_a_no_op_and_bad_instantiations_return_null_with_a_log_line() {
    unsafe { api::free_instance::<M>(std::ptr::null_mut()) };
    assert_eq!(
        unsafe { api::do_step::<M>(std::ptr::null_mut(), 0.0, 0.1, 0) },
        FMI2_ERROR
    );

    let (c, log) = instantiate_with(
        c"{00000000-0000-0000-0000-000000000000}",
        FMI2_CO_SIMULATION,
    );
    assert!(c.is_null());
    let msgs = log.0.lock().unwrap().clone();
    assert!(
        msgs.iter()
            .any(|(s, m)| *s == FMI2_ERROR && m.contains("GUID")),
        "{msgs:?}"
    );

    let (c, log) = instantiate_with(&guid(), FMI2_MODEL_EXCHANGE);
    assert!(c.is_null());
    let msgs = log.0.lock().unwrap().clone();
    assert!(
        msgs.iter()
            .any(|(s, m)| *s == FMI2_ERROR && m.contains("Co-Simulation only")),
        "{msgs:?}"
    );
}

#[test]
fn two_threads_match_a_sequential_run() {
    let job = |seed: i32| Fmu::initialized(&random(seed)).run(0, 1e-3, 400);
    let sequential = (job(3), job(4));
    let (a, b) = std::thread::scope(|s| {
        let a = s.spawn(|| job(3));
        let b = s.spawn(|| job(4));
        (a.join().unwrap(), b.join().unwrap())
    });
    assert_eq!(a, sequential.0);
    assert_eq!(b, sequential.1);
    assert_ne!(a, b, "different seeds must give different roads");
}

#[test]
fn get_state_step_set_state_step_is_bit_identical() {
    for params in [harmonic(), random(9)] {
        let f = Fmu::initialized(&params);
        f.run(0, 1e-3, 10);
        let s = f.get_state();
        let first = f.run(10, 1e-3, 20);
        assert_eq!(f.set_state(s), FMI2_OK);
        let again = f.run(10, 1e-3, 20);
        assert_eq!(first, again);
        f.free_state(s);
    }
}

#[test]
fn serialize_free_deserialize_continue_is_bit_identical() {
    for params in [harmonic(), random(11)] {
        let reference = Fmu::initialized(&params).run(0, 2e-3, 30);
        let bytes = {
            let a = Fmu::initialized(&params);
            assert_eq!(a.run(0, 2e-3, 10), reference[..10]);
            let s = a.get_state();
            let bytes = a.serialize(s);
            a.free_state(s);
            bytes
        }; // instance a freed here
        let b = fmu(); // default parameters: everything must come from the bytes
        let (st, s) = b.deserialize(&bytes);
        assert_eq!(st, FMI2_OK, "{:?}", b.messages());
        assert_eq!(b.set_state(s), FMI2_OK);
        b.free_state(s);
        assert_eq!(b.run(10, 2e-3, 20), reference[10..]);
    }
}

fn valid_state_bytes() -> Vec<u8> {
    let f = Fmu::initialized(&harmonic());
    f.run(0, 1e-3, 3);
    let s = f.get_state();
    let b = f.serialize(s);
    f.free_state(s);
    b
}

#[test]
fn state_header_checks_reject_with_messages() {
    let good = valid_state_bytes();
    let f = fmu();
    let (st, s) = f.deserialize(&good);
    assert_eq!(st, FMI2_OK);
    f.free_state(s);

    let mut wrong_version = good.clone();
    wrong_version[8] ^= 0x7f;
    let mut wrong_guid = good.clone();
    wrong_guid[17] = if wrong_guid[17] == b'0' { b'1' } else { b'0' };
    let mut wrong_magic = good.clone();
    wrong_magic[0] = b'X';
    let mut flipped_body = good.clone();
    *flipped_body.last_mut().unwrap() ^= 1;
    let mut trailing = good.clone();
    trailing.push(0);
    for (bytes, reason) in [
        (&wrong_version[..], "format version"),
        (&wrong_guid[..], "GUID"),
        (&wrong_magic[..], "not a serialized state"),
        (&flipped_body[..], "checksum"),
        (&good[..good.len() - 1], "checksum"),
        (&good[..20], "truncated"),
        (&trailing[..], "checksum"),
    ] {
        let (st, s) = f.deserialize(bytes);
        assert_eq!((st, s.is_null()), (FMI2_ERROR, true), "{reason}");
        let msg = f.last_error();
        assert!(
            msg.contains("fmi2DeSerializeFMUstate") && msg.contains(reason),
            "{reason}: {msg}"
        );
    }
}

/// Deserialize `bytes`; if accepted, the state must be usable without crashing.
fn deserialize_checked(bytes: &[u8]) -> fmi2Status {
    let f = fmu();
    let (st, s) = f.deserialize(bytes);
    if st == FMI2_OK {
        let _ = f.set_state(s);
        let _ = f.get_real(vr::f);
        f.free_state(s);
    } else {
        assert!(s.is_null());
    }
    st
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    #[test]
    fn random_bytes_are_rejected(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        prop_assert_eq!(deserialize_checked(&bytes), FMI2_ERROR);
    }

    #[test]
    fn truncated_states_are_rejected(cut in any::<prop::sample::Index>()) {
        let good = valid_state_bytes();
        let n = cut.index(good.len()); // 0..len-1: always shorter
        prop_assert_eq!(deserialize_checked(&good[..n]), FMI2_ERROR);
    }

    #[test]
    fn bit_flipped_states_are_rejected(flips in proptest::collection::vec((any::<prop::sample::Index>(), 0u8..8), 1..4)) {
        let good = valid_state_bytes();
        let mut bytes = good.clone();
        for (i, bit) in &flips {
            bytes[i.index(good.len())] ^= 1 << bit;
        }
        let expected = if bytes == good { FMI2_OK } else { FMI2_ERROR };
        prop_assert_eq!(deserialize_checked(&bytes), expected);
    }

    /// A valid header and checksum around a random body: postcard itself must cope.
    #[test]
    fn random_bodies_with_a_valid_checksum_never_crash(body in proptest::collection::vec(any::<u8>(), 0..400)) {
        let good = valid_state_bytes();
        let glen = u32::from_le_bytes(good[12..16].try_into().unwrap()) as usize;
        let mut bytes = good[..16 + glen].to_vec();
        let sum = body.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, b| (h ^ *b as u64).wrapping_mul(0x0100_0000_01b3));
        bytes.extend_from_slice(&sum.to_le_bytes());
        bytes.extend_from_slice(&body);
        let st = deserialize_checked(&bytes);
        prop_assert!(st == FMI2_OK || st == FMI2_ERROR);
    }
}

#[test]
fn bad_inputs_fail_and_name_the_variable() {
    let f = in_state(S::StepComplete);
    assert_eq!(f.set_real(vr::x_u, f64::NAN), FMI2_ERROR);
    let msg = f.last_error();
    assert!(
        msg.contains("x_u") && msg.contains("not a finite number"),
        "{msg}"
    );
    // The Error state (FMI 2.0 section 4.2.4); an FMU state saved before the refusal
    // continues as if the call had not been made.
    assert_eq!(f.step(0.0, 0.01), FMI2_ERROR);
    let g = in_state(S::StepComplete);
    let s = g.get_state();
    assert_eq!(g.set_real(vr::x_u, f64::NAN), FMI2_ERROR);
    assert_eq!(g.set_state(s), FMI2_OK);
    assert_eq!(g.step(0.0, 0.01), FMI2_OK, "{:?}", g.messages());
    g.free_state(s);

    // Outside the declared bounds: refused at the set call, naming the variable and range.
    let f = fmu();
    assert_eq!(f.set(p("k_t"), R(-1.0)), FMI2_ERROR);
    let msg = f.last_error();
    assert!(
        msg.contains("k_t = -1") && msg.contains("declared range [0, inf]"),
        "{msg}"
    );

    let f = fmu();
    assert_eq!(f.set(p("v"), R(0.0)), FMI2_ERROR);
    assert!(f.last_error().contains("v = 0"), "{}", f.last_error());

    // What a static bound cannot say (one frequency below another): refused at
    // initialization with the reason.
    let cases: &[(&[(u32, Param)], &str, &str)] = &[
        (
            &[
                (p("road"), I(5)),
                (p("f_min"), R(10.0)),
                (p("f_max"), R(5.0)),
            ],
            "f_min = 10",
            "below f_max",
        ),
        (
            &[
                (p("road"), I(5)),
                (p("f_min"), R(5.0)),
                (p("f_max"), R(5.0)),
            ],
            "f_min = 5",
            "below f_max",
        ),
    ];
    for &(params, name, reason) in cases {
        let f = fmu();
        for &(r, p) in params {
            assert_eq!(f.set(r, p), FMI2_OK);
        }
        assert_eq!(f.setup(), FMI2_OK);
        assert_eq!(f.enter_init(), FMI2_OK);
        assert_eq!(f.exit_init(), FMI2_ERROR, "{name}");
        let msg = f.last_error();
        assert!(msg.contains(name) && msg.contains(reason), "{name}: {msg}");
        assert!(
            f.get_real(vr::f).0 == FMI2_ERROR,
            "outputs must not be served from bad parameters"
        );
    }
}

#[test]
fn input_derivatives_extrapolate_the_external_road() {
    let f = Fmu::initialized(&[(p("road"), I(6))]);
    let (x0, v0, dx, dv, h) = (0.01, -0.2, 0.5, 3.0, 0.01);
    assert_eq!(f.set_real(vr::x_r_in, x0), FMI2_OK);
    assert_eq!(f.set_real(vr::xdot_r_in, v0), FMI2_OK);
    assert_eq!(f.set_input_derivative(vr::x_r_in, 1, dx), FMI2_OK);
    assert_eq!(f.set_input_derivative(vr::xdot_r_in, 1, dv), FMI2_OK);
    assert_eq!(f.step(0.0, h), FMI2_OK);
    assert!((f.real(vr::x_r) - (x0 + h * dx)).abs() < 1e-15);
    assert!((f.real(vr::xdot_r) - (v0 + h * dv)).abs() < 1e-15);
    assert!((f.real(vr::xddot_r) - dv).abs() < 1e-15);
    // f = k_t (x_u - x_r) + c_t (xdot_u - xdot_r), x_u = xdot_u = 0, c_t = 0 by default.
    assert!((f.real(vr::f) + 160_000.0 * (x0 + h * dx)).abs() < 1e-9);
    // A new input value cancels the old slope.
    assert_eq!(f.set_real(vr::x_r_in, x0), FMI2_OK);
    assert_eq!(f.step(h, h), FMI2_OK);
    assert_eq!(f.real(vr::x_r), x0);
}

/// The bits of `d/dt x_r`, which the external road answers from the derivative of `x_r_in`.
fn road_slope_bits(f: &Fmu) -> u64 {
    let (s, d) = f.output_derivative(vr::x_r, 1);
    assert_eq!(s, FMI2_OK, "{:?}", f.messages());
    d.to_bits()
}

#[test]
fn a_set_input_clears_its_derivative_bit_for_bit_after_a_restore_and_for_minus_zero() {
    let f = Fmu::initialized(&[(p("road"), I(6))]);
    // -0.0 is kept as given and cleared to +0.0 by a new value of the input.
    assert_eq!(f.set_input_derivative(vr::x_r_in, 1, -0.0), FMI2_OK);
    assert_eq!(road_slope_bits(&f), (-0.0f64).to_bits());
    assert_eq!(f.set_real(vr::x_r_in, 0.01), FMI2_OK);
    assert_eq!(road_slope_bits(&f), 0.0f64.to_bits());
    // A derivative restored with a state (in memory and deserialized) is cleared the same.
    assert_eq!(f.set_input_derivative(vr::x_r_in, 1, 2.0), FMI2_OK);
    let saved = f.get_state();
    let bytes = f.serialize(saved);
    assert_eq!(f.reset(), FMI2_OK);
    f.initialize();
    assert_eq!(road_slope_bits(&f), 0.0f64.to_bits());
    assert_eq!(f.set_state(saved), FMI2_OK);
    assert_eq!(road_slope_bits(&f), 2.0f64.to_bits());
    assert_eq!(f.set_real(vr::x_r_in, 0.01), FMI2_OK);
    assert_eq!(road_slope_bits(&f), 0.0f64.to_bits());
    let (s, copy) = f.deserialize(&bytes);
    assert_eq!(s, FMI2_OK);
    assert_eq!(f.set_state(copy), FMI2_OK);
    assert_eq!(road_slope_bits(&f), 2.0f64.to_bits());
    assert_eq!(f.set_real(vr::x_r_in, 0.01), FMI2_OK);
    assert_eq!(road_slope_bits(&f), 0.0f64.to_bits());
    f.free_state(saved);
    f.free_state(copy);
}

#[test]
fn output_derivatives_of_the_harmonic_road_are_exact() {
    let f = Fmu::initialized(&harmonic());
    let (x1, w, h) = (0.02, TAU * 1.5, 0.01);
    for i in 0..50 {
        let t = (i + 1) as f64 * h;
        assert_eq!(f.step(i as f64 * h, h), FMI2_OK);
        let (s, dx) = f.output_derivative(vr::x_r, 1);
        assert_eq!(s, FMI2_OK);
        assert_eq!(dx, f.real(vr::xdot_r));
        assert!((dx - x1 * w * (w * t).cos()).abs() < 1e-12, "t = {t}");
        let (s, ddx) = f.output_derivative(vr::xdot_r, 1);
        assert_eq!(s, FMI2_OK);
        assert!((ddx + x1 * w * w * (w * t).sin()).abs() < 1e-11, "t = {t}");
    }
    // Order 2 is not available: refused (and the instance then in the Error state).
    assert_eq!(f.output_derivative(vr::x_r, 2).0, FMI2_ERROR);
}
