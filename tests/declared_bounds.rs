//! The bounds a model description declares are the values the FMU accepts: for every
//! parameter of every FMU (Real and Integer; Enumerations are checked by their items), on a
//! fresh instance per value with every other parameter at its default, a value is set in
//! Initialization Mode and the instance initialized. A value the FMU refuses (at the set
//! call or at `fmi2ExitInitializationMode`) must lie outside the declared `min`/`max`, and a
//! value outside them must be refused. Probes: each declared bound and the next value
//! outside it, and a fixed set of values across the scales (negative, zero, tiny, huge), so
//! that a refusal the description does not declare (a physics check with no `min`) shows.
//!
//! What a static bound cannot say is left to the physics and named here: relations between
//! parameters (one below another) and bounds that hold only for some variant (a speed that
//! must be positive for the moving roads). Those refusals are allowed inside the declared
//! range when the default variant refuses them and the reason names the relation
//! ([`RELATIONAL`]).

mod support;

use support::{FMI2_OK, Fmu, Target, every_fmu};
use suspension::model::{Causality, Kind, Var};

/// Values probed for every Real parameter besides its bounds.
const REAL_PROBES: [f64; 11] = [
    -1e6, -1.0, -1e-3, -1e-70, 0.0, 1e-70, 1e-3, 0.5, 1.0, 10.0, 1e6,
];
/// Values probed for every Integer parameter besides its bounds.
const INTEGER_PROBES: [i32; 7] = [-1000, -1, 0, 1, 2, 10, 1000];

/// Refusals inside the declared range that a static bound cannot express: `(FMU, parameter,
/// a fragment of the reason)`. Each is a relation between parameters (one below another, a
/// stop beyond the port it must clear, the static deflection within the strokes).
#[rustfmt::skip] // one refusal a line
const RELATIONAL: &[(&str, &str, &str)] = &[
    ("HydroPneumaticSuspension", "W_l", "static deflection outside the strokes"),
    ("HydroPneumaticSuspension", "W_r", "static deflection outside the strokes"),
    ("HydroPneumaticSuspension", "V_al", "static deflection outside the strokes"),
    ("HydroPneumaticSuspension", "V_ar", "static deflection outside the strokes"),
    ("HydroPneumaticSuspension", "l_2l", "static deflection outside the strokes"),
    ("HydroPneumaticSuspension", "l_2r", "static deflection outside the strokes"),
    ("HydroPneumaticSuspension", "A_cl", "rod area must be smaller than the piston area"),
    ("HydroPneumaticSuspension", "A_cr", "rod area must be smaller than the piston area"),
    ("HydroPneumaticSuspension", "A_rl", "rod area must be smaller than the piston area"),
    ("HydroPneumaticSuspension", "A_rr", "rod area must be smaller than the piston area"),
    ("PitchPlaneBody", "l_f", "the wheelbase must be positive"),
    ("PitchPlaneBody", "l_r", "the wheelbase must be positive"),
    ("RollPlaneBody", "l_l", "the strut track must be positive"),
    ("RollPlaneBody", "l_r", "the strut track must be positive"),
    ("RollPlaneBody", "l_wl", "the tire track must be positive"),
    ("RollPlaneBody", "l_wr", "the tire track must be positive"),
    ("TireRoad", "f_min", "f_min must be below f_max"),
    ("TireRoad", "f_max", "f_min must be below f_max"),
    ("TunableDamper", "k_r_c", "from the seat must"),
    ("TunableDamper", "k_r_e", "from the seat must"),
    ("TunableDamper", "y_max_c", "from the seat must"),
    ("TunableDamper", "y_max_e", "from the seat must"),
];

/// Set `value` on a fresh instance in Initialization Mode (with the Enumeration settings
/// `variant`) and initialize: whether the FMU accepted it, and the error it logged if not.
fn accepts(target: Target, variant: &[(u32, i32)], var: &Var, value: f64) -> (bool, String) {
    let f = Fmu::new(target);
    assert_eq!(f.setup(), FMI2_OK, "{:?}", f.messages());
    assert_eq!(f.enter_init(), FMI2_OK, "{:?}", f.messages());
    for &(r, i) in variant {
        assert_eq!(f.set_integers(&[r], &[i]), FMI2_OK, "{:?}", f.messages());
    }
    let set = match var.kind {
        Kind::Real => f.set_real(var.vr, value),
        _ => f.set_integers(&[var.vr], &[value as i32]),
    };
    if set != FMI2_OK {
        return (false, f.last_error());
    }
    if f.exit_init() != FMI2_OK {
        return (false, f.last_error());
    }
    (true, String::new())
}

fn inside(var: &Var, x: f64) -> bool {
    var.min.is_none_or(|m| x >= m) && var.max.is_none_or(|m| x <= m)
}

/// The probes of one parameter: its bounds, the next representable value outside each, and
/// the fixed values.
fn probes(var: &Var) -> Vec<f64> {
    let mut out: Vec<f64> = match var.kind {
        Kind::Real => REAL_PROBES.to_vec(),
        _ => INTEGER_PROBES.iter().map(|&i| f64::from(i)).collect(),
    };
    let step_out = |x: f64, down: bool| match var.kind {
        Kind::Real if down => x.next_down(),
        Kind::Real => x.next_up(),
        _ if down => x - 1.0,
        _ => x + 1.0,
    };
    if let Some(m) = var.min {
        out.extend([m, step_out(m, true)]);
    }
    if let Some(m) = var.max {
        out.extend([m, step_out(m, false)]);
    }
    // Integers outside i32 are not values of the variable.
    out.retain(|x| {
        var.kind == Kind::Real || (f64::from(i32::MIN)..=f64::from(i32::MAX)).contains(x)
    });
    out
}

#[test]
fn every_refused_parameter_value_lies_outside_the_declared_bounds() {
    let mut wrong = Vec::new();
    let mut probed = 0;
    for target in every_fmu() {
        for variant in variants(target) {
            for var in target.vars {
                let settable = var.causality == Causality::Parameter
                    && matches!(var.kind, Kind::Real | Kind::Integer);
                if !settable {
                    continue;
                }
                probe(target, &variant, var, &mut probed, &mut wrong);
            }
        }
    }
    assert!(probed > 500, "{probed} probes");
    assert!(
        wrong.is_empty(),
        "{} of {probed} probes:\n{}",
        wrong.len(),
        wrong.join("\n")
    );
}

/// The variants probed: the defaults, then each item of each Enumeration parameter (a
/// model, a road, a control law) with the others at their defaults, since a physics check
/// may apply to some variants only (the relief valves of the chapter-4 damper).
fn variants(target: Target) -> Vec<Vec<(u32, i32)>> {
    let mut out = vec![vec![]];
    for var in target.vars {
        if let (Causality::Parameter, Kind::Enumeration(e)) = (var.causality, var.kind) {
            for item in 1..=e.items.len() as i32 {
                if f64::from(item) != var.start {
                    out.push(vec![(var.vr, item)]);
                }
            }
        }
    }
    out
}

fn probe(
    target: Target,
    variant: &[(u32, i32)],
    var: &Var,
    probed: &mut usize,
    wrong: &mut Vec<String>,
) {
    {
        {
            for x in probes(var) {
                *probed += 1;
                let (ok, why) = accepts(target, variant, var, x);
                let expected = inside(var, x);
                if ok == expected {
                    continue;
                }
                let relational = RELATIONAL.iter().any(|(id, name, reason)| {
                    *id == target.identifier && *name == var.name && why.contains(reason)
                });
                if !ok && relational {
                    continue;
                }
                wrong.push(format!(
                    "{}.{} = {x:e} (variant {variant:?}, declared [{:?}, {:?}]): {}{}",
                    target.identifier,
                    var.name,
                    var.min,
                    var.max,
                    if ok {
                        "accepted outside the bounds"
                    } else {
                        "refused inside the bounds: "
                    },
                    why
                ));
            }
        }
    }
}

/// Every start value lies within its declared bounds (what `fmpy validate` also checks).
#[test]
fn start_values_lie_within_the_declared_bounds() {
    for target in every_fmu() {
        for var in target.vars {
            assert!(
                inside(var, var.start),
                "{}.{}: start {} outside [{:?}, {:?}]",
                target.identifier,
                var.name,
                var.start,
                var.min,
                var.max
            );
        }
    }
}
