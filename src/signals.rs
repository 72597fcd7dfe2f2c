//! Signal blocks: a physics input or output struct that is, at the same time, the rows of
//! its signals in a component's variable table.
//!
//! [`signals!`](crate::signals) declares the struct with its metadata beside every field, as
//! [`params!`](crate::params) does for parameters: name = the field (the thesis symbol),
//! unit, description citing the equation, and for an output the inputs it depends on
//! directly (`depends(...)`, FMI direct feedthrough) and what its value after initialization
//! is computed from besides them (`init(...)`: parameters, parameter blocks or groups of the
//! component). Every field is a Real (`f64`). The struct implements [`Signals`]: names,
//! metadata and the conversions to and from a flat vector, which the linearization of the
//! bodies uses; and the macro defines a list macro (named in the declaration) through which a
//! component's [`variables!`](crate::variables) table takes the block whole
//! (`@inputs u = body_inputs;`, `@outputs y = body_outputs;`): the rows, the value-reference
//! constants and the straight-line accessors follow from it, so no signal name is written a
//! second time.
//!
//! Nothing here knows FMI causality or value references: the physics uses this module, the
//! component layer ([`crate::model`]) builds the FMI table on it.

use std::fmt::Debug;

use serde::{Serialize, de::DeserializeOwned};

/// Metadata of one signal of a block.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SignalMeta {
    /// The thesis symbol (the field name).
    pub name: &'static str,
    /// Unit symbol (`""` for none).
    pub unit: &'static str,
    /// What the signal means, citing the thesis equation.
    pub description: &'static str,
    /// For an output: the inputs it depends on directly at an instant (direct feedthrough).
    pub depends: &'static [&'static str],
    /// For an output: what its value after initialization is computed from besides
    /// [`SignalMeta::depends`] (names of parameters, parameter blocks or groups).
    pub initial_depends: &'static [&'static str],
}

/// A signal struct declared with [`signals!`](crate::signals): Real fields in declaration
/// order.
pub trait Signals:
    Copy + Debug + Default + PartialEq + Send + Serialize + DeserializeOwned + 'static
{
    /// Number of signals.
    const LEN: usize;
    /// The field names in declaration order.
    const NAMES: &'static [&'static str];
    /// The metadata of every signal, in declaration order.
    const META: &'static [SignalMeta];
    /// The values in declaration order.
    fn values(&self) -> Vec<f64>;
    /// Whether every value is finite (straight-line code: the check of a body's inputs at
    /// every evaluation).
    fn all_finite(&self) -> bool;
    /// Overwrite every field with `other`'s, field by field (straight-line stores: a
    /// whole-struct copy of a large block is a `memcpy` call, ~15 instructions more per
    /// store of the roll plane's 22 outputs).
    fn assign(&mut self, other: &Self);
    /// The signals whose `k`-th field is `f(k)`, for `k` in declaration order.
    fn from_fn(f: impl FnMut(usize) -> f64) -> Self;
    /// The signals of the vector `x` (declaration order; `x.len() >= LEN`).
    fn from_slice(x: &[f64]) -> Self {
        Self::from_fn(|k| x[k])
    }
}

/// Declare a signal block.
///
/// ```ignore
/// signals! {
///     /// Outputs of the quarter vehicle.
///     pub struct QuarterCarOutputs, list quarter_car_outputs {
///         x_s: "m", "Sprung-mass displacement (5.1)";
///         xddot_s: "m/s2", "Sprung-mass acceleration (5.1)", depends(f_s), init(m_s);
///     }
/// }
/// ```
/// Each field: `name: "unit", "description" [, depends(inputs...)] [, init(names...)];`, an
/// `f64`. The description becomes the field's doc comment. The struct derives `Debug, Clone,
/// Copy, Default, PartialEq, Serialize, Deserialize` and implements [`Signals`]; it gets
/// `to_array` and `from_array` (the fields in declaration order). `list name` names the list
/// macro for [`variables!`](crate::variables) (`@inputs`, `@outputs`), visible in the crate
/// where the struct is (`pub(crate) use`, re-exported along with the struct).
#[macro_export]
macro_rules! signals {
    (
        $(#[$smeta:meta])*
        pub struct $Struct:ident, list $list:ident {
            $( $(#[$fmeta:meta])*
               $name:ident : $unit:literal , $desc:literal
               $(, depends( $($dep:ident),* ))? $(, init( $($idep:ident),* ))? ; )*
        }
    ) => {
        $crate::signals! { @define ($)
            $(#[$smeta])* $Struct, $list {
                $( $(#[$fmeta])* $name, $unit, $desc, [$($($dep),*)?], [$($($idep),*)?]; )*
            }
        }
    };
    (@define ($d:tt)
        $(#[$smeta:meta])* $Struct:ident, $list:ident {
            $( $(#[$fmeta:meta])* $name:ident, $unit:literal, $desc:literal,
               [$($dep:ident),*], [$($idep:ident),*]; )*
        }
    ) => {
        $(#[$smeta])*
        #[allow(non_snake_case)]
        #[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
        pub struct $Struct {
            $( #[doc = $desc] $(#[$fmeta])* pub $name: f64, )*
        }

        #[allow(dead_code)]
        impl $Struct {
            /// The fields in declaration order.
            #[inline]
            pub fn to_array(&self) -> [f64; 0 $( + $crate::signals!(@one $name) )*] {
                [$( self.$name ),*]
            }
            /// The signals of the fields in declaration order.
            #[inline]
            pub fn from_array(a: [f64; 0 $( + $crate::signals!(@one $name) )*]) -> Self {
                let [$( $name ),*] = a;
                $Struct { $( $name ),* }
            }
        }

        impl $crate::signals::Signals for $Struct {
            const LEN: usize = 0 $( + $crate::signals!(@one $name) )*;
            const NAMES: &'static [&'static str] = &[$( stringify!($name) ),*];
            const META: &'static [$crate::signals::SignalMeta] = &[$(
                $crate::signals::SignalMeta {
                    name: stringify!($name),
                    unit: $unit,
                    description: $desc,
                    depends: &[$( stringify!($dep) ),*],
                    initial_depends: &[$( stringify!($idep) ),*],
                },
            )*];
            #[inline]
            fn values(&self) -> Vec<f64> {
                self.to_array().to_vec()
            }
            #[inline]
            fn all_finite(&self) -> bool {
                true $( && self.$name.is_finite() )*
            }
            #[inline]
            fn assign(&mut self, other: &Self) {
                $( self.$name = other.$name; )*
            }
            #[inline]
            #[allow(unused_assignments, unused_mut, unused_variables)]
            fn from_fn(mut f: impl FnMut(usize) -> f64) -> Self {
                let mut k = 0usize;
                $( let $name = f(k); k += 1; )*
                $Struct { $( $name ),* }
            }
        }

        /// The signal list of the block, for `variables!` (`@inputs`, `@outputs`): calls
        /// back `$cb` with the list before the given tokens.
        #[doc(hidden)]
        #[allow(unused_macros)]
        macro_rules! $list {
            ($cb:path { $d($d args:tt)* }) => {
                $cb! { @signals ($Struct { $( $name, $unit, $desc, [$($dep),*], [$($idep),*]; )* })
                       $d($d args)* }
            };
        }
        #[allow(unused_imports)]
        pub(crate) use $list;
    };
    (@one $x:ident) => { 1 };
}

#[cfg(test)]
mod tests {
    use super::*;

    crate::signals! {
        /// A test block.
        pub struct Two, list two {
            a: "m", "Length a (1.1)";
            b: "N", "Force b", depends(u, v), init(k);
        }
    }

    crate::signals! {
        /// Inputs of the test table.
        pub struct Ins, list ins {
            u: "N", "Force u";
            v: "N", "Force v";
        }
    }

    crate::variables! {
        /// A table with rows before, between and after its signal blocks.
        pub struct TableVars;
        pub mod vr;
        w: Real, input, 0.5, "m", "A row before the blocks";
        @inputs i = ins;
        @outputs o = two;
        c: Real, output(w), 0.0, "s", "A row after the blocks";
        n: Integer, parameter, 3, "", "An Integer row after the blocks";
    }

    /// The blocks take their place in the value references, the table and the output order:
    /// rows before them, their signals in declaration order, the rows after them.
    #[test]
    fn a_table_takes_signal_blocks_whole_in_their_place() {
        use crate::model::{Causality, Value, VarStore};
        assert_eq!(
            (vr::w, vr::u, vr::v, vr::a, vr::b, vr::c, vr::n),
            (0, 1, 2, 3, 4, 5, 6)
        );
        assert_eq!((vr::i::FIRST, vr::o::FIRST), (1, 3));
        let table = TableVars::vars();
        let names: Vec<&str> = table.iter().map(|v| v.name).collect();
        assert_eq!(names, ["w", "u", "v", "a", "b", "c", "n"]);
        assert!(table.iter().enumerate().all(|(k, v)| v.vr == k as u32));
        let b = &table[vr::b as usize];
        assert_eq!(
            (b.causality, b.unit, b.description),
            (Causality::Output, "N", "Force b")
        );
        assert_eq!(
            (b.depends, b.initial_depends),
            (&["u", "v"][..], &["k"][..])
        );
        assert_eq!(table[vr::u as usize].causality, Causality::Input);
        let mut t = TableVars::default();
        assert_eq!((t.w, t.n), (0.5, 3));
        assert!(t.set(vr::v, Value::Real(2.0)) && t.set(vr::a, Value::Real(7.0)));
        assert!(!t.set(vr::u, Value::Integer(1)), "a signal is a Real");
        (t.o.b, t.c) = (8.0, 9.0);
        assert_eq!(
            (t.i.v, t.o.a, t.get(vr::b)),
            (2.0, 7.0, Some(Value::Real(8.0)))
        );
        let mut out = Vec::new();
        t.push_real_outputs(&mut out);
        assert_eq!(out, [7.0, 8.0, 9.0]);
        let mut written = [0.0; 3];
        assert!(t.write_real_outputs(&mut written));
        assert_eq!(written, [7.0, 8.0, 9.0]);
        let du = [1.0, 10.0, 100.0, 0.0, 0.0, 0.0, 0.0];
        t.advance_inputs(&du, 0.5);
        assert_eq!((t.w, t.i.u, t.i.v), (1.0, 5.0, 52.0));
        assert_eq!(t.real_input_mut(vr::a), None);
        *t.real_input_mut(vr::u).unwrap() = -1.0;
        assert_eq!(t.real(vr::u), Some(-1.0));
    }

    #[test]
    fn metadata_and_vectors_follow_the_declaration() {
        assert_eq!(Two::LEN, 2);
        assert_eq!(Two::NAMES, ["a", "b"]);
        assert_eq!(Two::META[1].depends, ["u", "v"]);
        assert_eq!(Two::META[1].initial_depends, ["k"]);
        assert!(Two::META[0].depends.is_empty());
        assert_eq!(
            (Two::META[0].unit, Two::META[0].description),
            ("m", "Length a (1.1)")
        );
        let x = Two { a: 1.5, b: -2.0 };
        assert_eq!(x.to_array(), [1.5, -2.0]);
        assert_eq!(x.values(), vec![1.5, -2.0]);
        assert_eq!(Two::from_array([1.5, -2.0]), x);
        assert_eq!(Two::from_slice(&[1.5, -2.0, 9.0]), x);
        assert_eq!(Two::from_fn(|k| k as f64), Two { a: 0.0, b: 1.0 });
        assert!(x.all_finite());
        let mut y = Two::default();
        y.assign(&x);
        assert_eq!(y, x);
        assert!(
            !Two {
                a: 1.0,
                b: f64::NAN
            }
            .all_finite()
        );
    }
}
