//! Components: each implements [`crate::model::Model`] over the physics of [`crate::physics`].
//!
//! [`for_every_fmu!`](crate::for_every_fmu) is the one list of the FMUs of the product; it
//! generates [`FMUS`], which the packager, the tests and the generated FMU crates under
//! `fmus/` and `fmus3/` ([`FmuEntry::crate_files`]) follow.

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

/// The one list of the FMUs of the product: each component's model type and the directory
/// of its two generated FMU crates (`fmus/<dir>`, `fmus3/<dir>`). Adding a component to the
/// product is one line here, then `cargo xtask descriptions` (which writes its crates and
/// model descriptions; `tests/model_description.rs` fails while they are missing or stale).
///
/// `for_every_fmu!(callback args...)` expands to `callback! { args... ; Type: dir, ... }`,
/// the types as `$crate::components::Type` paths: [`FMUS`] and the test lists (one test per
/// FMU, the generic harnesses over every model type) are such callbacks.
#[macro_export]
macro_rules! for_every_fmu {
    ($callback:ident $($args:tt)*) => {
        $callback! {
            $($args)* ;
            $crate::components::TireRoad: tire_road,
            $crate::components::TunableDamper: tunable_damper,
            $crate::components::EmActuator: em_actuator,
            $crate::components::SdofBody: sdof_body,
            $crate::components::QuarterCarBody: quarter_car_body,
            $crate::components::PitchPlaneBody: pitch_plane_body,
            $crate::components::RollPlaneBody: roll_plane_body,
            $crate::components::HydroPneumaticSuspension: hydropneumatic_suspension,
        }
    };
}

/// One FMU of the product: its model identifier, the directory of its FMU crates, and the
/// generators of its modelDescription.xml and documentation.
pub struct FmuEntry {
    pub identifier: &'static str,
    /// Directory of its FMU crates: `fmus/<dir>` (FMI 2.0, package `fmu-<dir>` with
    /// underscores as hyphens) and `fmus3/<dir>` (FMI 3.0, package `fmu3-<dir>`).
    pub dir: &'static str,
    pub description: &'static str,
    pub model_description: fn(crate::description::Fmi) -> Result<String, String>,
    pub documentation: fn(crate::description::Fmi) -> String,
    pub guid: fn() -> String,
    /// The variable table (value reference = index).
    pub vars: fn() -> &'static [crate::model::Var],
    /// Default experiment: start, stop, step size, tolerance.
    pub default_experiment: (f64, f64, f64, f64),
}

const fn entry<M: Model>(dir: &'static str) -> FmuEntry {
    FmuEntry {
        identifier: M::INFO.identifier,
        dir,
        description: M::INFO.description,
        model_description: crate::description::model_description::<M>,
        documentation: crate::description::documentation_html::<M>,
        guid: crate::model::guid::<M>,
        vars: <M::Vars as crate::model::VarStore>::vars,
        default_experiment: M::INFO.default_experiment,
    }
}

macro_rules! fmu_entries {
    (; $($M:path: $dir:ident),* $(,)?) => {
        /// Every FMU of the product, in the order of [`for_every_fmu!`](crate::for_every_fmu).
        pub const FMUS: &[FmuEntry] = &[$(entry::<$M>(stringify!($dir))),*];
    };
}
for_every_fmu!(fmu_entries);

impl FmuEntry {
    /// Cargo package name of its FMU crate of `fmi`: `fmu-<dir>` (2.0), `fmu3-<dir>` (3.0).
    pub fn package(&self, fmi: crate::description::Fmi) -> String {
        let prefix = match fmi {
            crate::description::Fmi::V2 => "fmu-",
            crate::description::Fmi::V3 => "fmu3-",
        };
        format!("{prefix}{}", self.dir.replace('_', "-"))
    }

    /// The files of its generated FMU crate of `fmi`, paths relative to the workspace root:
    /// `Cargo.toml` (a `cdylib` named `<Id>` for 2.0, `<Id>_fmi3` for 3.0, so that both
    /// versions' libraries sit side by side in one target directory; the packager names
    /// them `<Id>` inside the `.fmu`) and `src/lib.rs`, one `export_fmi2!` or `export_fmi3!`.
    /// `cargo xtask descriptions` writes them; `tests/model_description.rs` compares.
    pub fn crate_files(&self, fmi: crate::description::Fmi) -> [(String, String); 2] {
        use crate::description::Fmi;
        let id = self.identifier;
        let (root, version, lib, export, lib_note) = match fmi {
            Fmi::V2 => (
                "fmus",
                "FMI 2.0",
                id.to_owned(),
                "export_fmi2",
                "the crate (library) name is the FMI model identifier",
            ),
            Fmi::V3 => (
                "fmus3",
                "FMI 3.0",
                format!("{id}_fmi3"),
                "export_fmi3",
                "library `<Id>_fmi3`, packaged as `binaries/<platform>/<Id>.<ext>`",
            ),
        };
        let description = format!("{id} {version} FMU: {}", self.description)
            .replace('\\', "\\\\")
            .replace('"', "\\\"");
        let manifest = format!(
            "# Generated from `suspension::for_every_fmu!` by `cargo xtask descriptions`: do not\n\
             # edit (tests/model_description.rs fails while this file differs from the generated one).\n\
             [package]\n\
             name = \"{package}\"\n\
             description = \"{description}\"\n\
             version.workspace = true\n\
             edition.workspace = true\n\
             license.workspace = true\n\
             \n\
             [lib]\n\
             name = \"{lib}\"\n\
             crate-type = [\"cdylib\"]\n\
             # No unit tests or doctests here (the crate is one macro call): none to build or run.\n\
             test = false\n\
             doctest = false\n\
             \n\
             [dependencies]\n\
             suspension.workspace = true\n",
            package = self.package(fmi),
        );
        let lib_rs = format!(
            "//! The {id} {version} FMU: see `suspension::components::{id}`. Generated from\n\
             //! `suspension::for_every_fmu!` by `cargo xtask descriptions`: do not edit.\n\
             #![allow(non_snake_case)] // {lib_note}\n\
             suspension::{export}!(suspension::components::{id});\n"
        );
        let dir = format!("{root}/{}", self.dir);
        [
            (format!("{dir}/Cargo.toml"), manifest),
            (format!("{dir}/src/lib.rs"), lib_rs),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Causality, Kind, Value, VarStore};

    /// Every nesting of a parameter block fills the placeholders `{key}` of the nested
    /// block's descriptions (`params!`), so no variable of an FMU keeps one.
    #[test]
    fn no_description_keeps_a_placeholder() {
        for fmu in FMUS {
            for var in (fmu.vars)() {
                assert!(
                    !var.description.contains(['{', '}']),
                    "{}.{}: {}",
                    fmu.identifier,
                    var.name,
                    var.description
                );
            }
        }
    }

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
        // Rates shorter than the inputs' references move only the inputs they cover.
        let mut part = v.clone();
        part.advance_inputs(&du[..1], h);
        for var in vars {
            let expected = match (var.vr, var.causality, var.kind, v.get(var.vr)) {
                (0, Causality::Input, Kind::Real, Some(Value::Real(x))) => {
                    Value::Real(x + h * du[0])
                }
                (_, _, _, x) => x.unwrap(),
            };
            assert_eq!(part.get(var.vr), Some(expected), "{}", var.name);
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
            let in_block = M::Vars::BLOCKS
                .iter()
                .any(|&(_, first, len)| (first..first + len).contains(&var.vr));
            let row = if in_block { None } else { real };
            assert_eq!(v.real_row(var.vr), row, "{}", var.name);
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
        assert_eq!(v.real_row(n), None);
        assert!(w.real_input_mut(n).is_none());
        // The finiteness check before a step agrees with moving the inputs.
        assert!(v.inputs_finite_after(&du, h));
        let huge: Vec<f64> = vars.iter().map(|_| f64::MAX).collect();
        let any_input = vars
            .iter()
            .any(|var| var.causality == Causality::Input && var.kind == Kind::Real);
        assert_eq!(v.inputs_finite_after(&huge, 1e300), !any_input);
        assert!(v.inputs_finite_after(&vec![0.0; vars.len()], f64::MAX));
        // Conservative: rates that miss an input answer `false` (the layer's exact check
        // follows); one infinite rate is enough.
        assert_eq!(v.inputs_finite_after(&[], h), !any_input);
        for var in vars
            .iter()
            .filter(|var| var.causality == Causality::Input && var.kind == Kind::Real)
        {
            let mut inf = vec![0.0; vars.len()];
            inf[var.vr as usize] = f64::INFINITY;
            assert!(!v.inputs_finite_after(&inf, h), "{}", var.name);
        }
    }

    macro_rules! accessors_agree_for {
        (; $($M:path: $dir:ident),* $(,)?) => {
            $( generated_accessors_agree::<$M>(); )*
        };
    }

    #[test]
    fn generated_accessors_agree_with_get_and_set() {
        for_every_fmu!(accessors_agree_for);
    }
}
