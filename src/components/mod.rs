//! Components: each implements [`crate::model::Model`] over the physics of [`crate::physics`].
//!
//! [`FMUS`] lists every FMU of the product; the packager and the tests iterate over it.

pub mod bodies;
pub mod em_actuator;
pub mod hydropneumatic;
pub mod tire_road;
pub mod tunable_damper;

pub use bodies::{PitchPlaneBody, QuarterCarBody, RollPlaneBody, SdofBody};
pub use em_actuator::EmActuator;
pub use hydropneumatic::HydroPneumaticSuspension;
pub use tire_road::TireRoad;
pub use tunable_damper::TunableDamper;

use crate::model::Model;

/// One FMU of the product: its model identifier, the crate under `fmus/` that exports it,
/// and the generators of its modelDescription.xml and documentation.
pub struct FmuEntry {
    pub identifier: &'static str,
    /// Cargo package name of the FMU crate.
    pub package: &'static str,
    pub model_description: fn(crate::description::Fmi) -> Result<String, String>,
    pub documentation: fn(crate::description::Fmi) -> String,
    pub guid: fn() -> String,
    /// The variable table (value reference = index).
    pub vars: fn() -> &'static [crate::model::Var],
    /// Default experiment: start, stop, step size, tolerance.
    pub default_experiment: (f64, f64, f64, f64),
}

const fn entry<M: Model>(package: &'static str) -> FmuEntry {
    FmuEntry {
        identifier: M::INFO.identifier,
        package,
        model_description: crate::description::model_description::<M>,
        documentation: crate::description::documentation_html::<M>,
        guid: crate::model::guid::<M>,
        vars: <M::Vars as crate::model::VarStore>::vars,
        default_experiment: M::INFO.default_experiment,
    }
}

/// Every FMU of the product.
pub const FMUS: &[FmuEntry] = &[
    entry::<TireRoad>("fmu-tire-road"),
    entry::<TunableDamper>("fmu-tunable-damper"),
    entry::<EmActuator>("fmu-em-actuator"),
    entry::<SdofBody>("fmu-sdof-body"),
    entry::<QuarterCarBody>("fmu-quarter-car-body"),
    entry::<PitchPlaneBody>("fmu-pitch-plane-body"),
    entry::<RollPlaneBody>("fmu-roll-plane-body"),
    entry::<HydroPneumaticSuspension>("fmu-hydropneumatic-suspension"),
];

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Causality, Kind, Value, VarStore};

    /// The generated straight-line accessors the FMI layer steps with (`advance_inputs`,
    /// `push_real_outputs`) against the generic by-value-reference `get`/`set`, for every FMU.
    fn generated_accessors_agree<M: Model>() {
        let vars = M::Vars::vars();
        let mut v = M::new().vars().clone();
        // Distinct values in every Real variable, distinct rates for every variable.
        for var in vars.iter().filter(|var| var.kind == Kind::Real) {
            assert!(v.set(var.vr, Value::Real(1.0 + var.vr as f64)));
        }
        let du: Vec<f64> = (0..vars.len()).map(|k| 0.5 + k as f64).collect();
        let h = 1e-3;
        let mut advanced = v.clone();
        advanced.advance_inputs(&du, h);
        for var in vars {
            let expected = match (var.causality, var.kind, v.get(var.vr)) {
                (Causality::Input, Kind::Real, Some(Value::Real(x))) => {
                    Value::Real(x + h * du[var.vr as usize])
                }
                (_, _, x) => x.unwrap(),
            };
            assert_eq!(advanced.get(var.vr), Some(expected), "{}", var.name);
        }
        let mut outputs = Vec::new();
        v.push_real_outputs(&mut outputs);
        let by_vr: Vec<f64> = vars
            .iter()
            .filter(|var| var.causality == Causality::Output && var.kind == Kind::Real)
            .map(|var| match v.get(var.vr) {
                Some(Value::Real(x)) => x,
                other => panic!("{}: {other:?}", var.name),
            })
            .collect();
        assert_eq!(outputs, by_vr, "{}", M::INFO.identifier);
        let mut written = vec![f64::NAN; by_vr.len()];
        assert!(v.write_real_outputs(&mut written));
        assert_eq!(written, by_vr, "{}", M::INFO.identifier);
        let mut wrong = vec![7.0; by_vr.len() + 1];
        assert!(!v.write_real_outputs(&mut wrong));
        assert!(
            wrong.iter().all(|&x| x == 7.0),
            "nothing written on a length mismatch"
        );
        // The by-reference accessors of the FMI layer's short paths, against `get`.
        let mut w = v.clone();
        for var in vars {
            let real = match v.get(var.vr) {
                Some(Value::Real(x)) => Some(x),
                _ => None,
            };
            assert_eq!(v.real(var.vr), real, "{}", var.name);
            let input = var.causality == Causality::Input && var.kind == Kind::Real;
            match w.real_input_mut(var.vr) {
                Some(u) => {
                    assert!(input, "{} is not a Real input", var.name);
                    *u = -3.0;
                    assert_eq!(w.get(var.vr), Some(Value::Real(-3.0)), "{}", var.name);
                }
                None => assert!(!input, "{} is a Real input", var.name),
            }
        }
        let n = vars.len() as u32;
        assert_eq!(v.real(n), None);
        assert!(w.real_input_mut(n).is_none());
        // The finiteness check before a step agrees with moving the inputs.
        assert!(v.inputs_finite_after(&du, h));
        let huge: Vec<f64> = vars.iter().map(|_| f64::MAX).collect();
        let any_input = vars
            .iter()
            .any(|var| var.causality == Causality::Input && var.kind == Kind::Real);
        assert_eq!(v.inputs_finite_after(&huge, 1e300), !any_input);
        assert!(v.inputs_finite_after(&vec![0.0; vars.len()], f64::MAX));
    }

    #[test]
    fn generated_accessors_agree_with_get_and_set() {
        generated_accessors_agree::<TireRoad>();
        generated_accessors_agree::<TunableDamper>();
        generated_accessors_agree::<EmActuator>();
        generated_accessors_agree::<SdofBody>();
        generated_accessors_agree::<QuarterCarBody>();
        generated_accessors_agree::<PitchPlaneBody>();
        generated_accessors_agree::<RollPlaneBody>();
        generated_accessors_agree::<HydroPneumaticSuspension>();
    }
}
