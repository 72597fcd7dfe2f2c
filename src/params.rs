//! Parameter blocks: a physics parameter struct that is, at the same time, the variable
//! table of its parameters.
//!
//! [`params!`](crate::params) declares the struct with its metadata beside every field
//! (name = the field, i.e. the thesis symbol; unit; description citing the equation; min/max
//! where the physics has bounds) and its default written once, as any Rust expression. It
//! implements [`ParamBlock`]: the metadata list, and `get`/`set` by index, so that a
//! component's [`variables!`](crate::variables) table takes the block whole
//! (`@params tire: TireParams;`) and no field-by-field copy exists. Blocks nest: a field
//! that is itself a block flattens into the parent's list, its names followed by a suffix
//! (e.g. the compression valve's parameters with `_c`), its descriptions with their
//! placeholders `{key}` filled by that nesting (`valve = "compression"`), so that each
//! flattened parameter names its own instance.
//!
//! [`param_enum!`](crate::param_enum) declares a Rust enum whose items carry their FMI item
//! name and description (items numbered from 1, the FMI 2.0 Enumeration/Integer encoding).
//!
//! Nothing here knows FMI causality or value references: the physics uses this module, the
//! component layer ([`crate::model`]) builds the FMI table on it.

use std::sync::{Mutex, OnceLock};

/// The declared `min` of a parameter the physics requires strictly positive (a mass, an
/// area, a bulk modulus): FMI bounds are inclusive (FMI 2.0 section 2.2.7, "variable Value
/// >= min"), so `min = 0` would declare the refused 0 acceptable. 1e-60 is
/// `Modelica.Constants.small`, the bound Modelica libraries declare for such quantities
/// (`min = Modelica.Constants.small`); the layer refuses values below it at the set call,
/// and `require_positive` of the physics refuses the rest (0 and below).
pub const POSITIVE: f64 = 1e-60;

/// An enumeration type (FMI `TypeDefinitions/SimpleType/Enumeration`). Items are numbered
/// from 1 in the order given.
#[derive(Debug, PartialEq, Eq)]
pub struct EnumType {
    pub name: &'static str,
    pub description: &'static str,
    /// `(name, description)` of items 1, 2, ...
    pub items: &'static [(&'static str, &'static str)],
}

/// The base type of a variable and how it is stored.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    Real,
    Integer,
    Boolean,
    Enumeration(&'static EnumType),
}

/// A value read from or written to a variable or parameter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Value {
    Real(f64),
    Integer(i32),
    Boolean(bool),
}

impl Value {
    /// The f64 image of the value (Integer and Enumeration as their number, Boolean 0/1):
    /// how start values are stored in the variable table.
    pub fn as_f64(self) -> f64 {
        match self {
            Value::Real(x) => x,
            Value::Integer(i) => i as f64,
            Value::Boolean(b) => b as i32 as f64,
        }
    }
}

/// A type a parameter field may have: `f64` (Real), `i32` (Integer), `bool` (Boolean) or an
/// enum declared with [`param_enum!`](crate::param_enum) (Enumeration).
pub trait ParamValue: Copy {
    const KIND: Kind;
    fn to_value(self) -> Value;
    /// The field value of `v`, or why `v` is not one (without the parameter name).
    fn from_value(v: Value) -> Result<Self, String>;
}

/// The reason a value of the wrong type is refused.
#[cold]
fn wrong_type(expected: Kind, v: Value) -> String {
    format!("{v:?} is not of type {expected:?}")
}

macro_rules! plain_value {
    ($t:ty, $kind:ident) => {
        impl ParamValue for $t {
            const KIND: Kind = Kind::$kind;
            #[inline]
            fn to_value(self) -> Value {
                Value::$kind(self)
            }
            #[inline]
            fn from_value(v: Value) -> Result<Self, String> {
                match v {
                    Value::$kind(x) => Ok(x),
                    _ => Err(wrong_type(Kind::$kind, v)),
                }
            }
        }
    };
}
plain_value!(f64, Real);
plain_value!(i32, Integer);
plain_value!(bool, Boolean);

/// An enum declared with [`param_enum!`](crate::param_enum): items numbered from 1.
pub trait ParamEnum: Copy + Sized + 'static {
    /// Type name, description and item names.
    const TYPE: &'static EnumType;
    /// Every item, in the order of their numbers.
    const ALL: &'static [Self];
    /// The item's number (1, 2, ...).
    fn index(self) -> i32;
    /// The item numbered `i`, if any.
    fn from_index(i: i32) -> Option<Self> {
        usize::try_from(i)
            .ok()
            .and_then(|i| i.checked_sub(1))
            .and_then(|i| Self::ALL.get(i))
            .copied()
    }
    /// `1 (flat), 2 (harmonic), ...`: the valid items, for error messages.
    fn items_text() -> String {
        let items: Vec<String> = Self::TYPE
            .items
            .iter()
            .enumerate()
            .map(|(i, (n, _))| format!("{} ({n})", i + 1))
            .collect();
        items.join(", ")
    }
}

/// Metadata of one parameter of a block.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParamMeta {
    /// The thesis symbol (the field name, with the suffixes of the blocks it is nested in).
    pub name: &'static str,
    pub kind: Kind,
    /// Unit symbol (`""` for none).
    pub unit: &'static str,
    /// What the parameter means, citing the thesis equation.
    pub description: &'static str,
    /// Bounds of the physics, where it has them (written into modelDescription.xml).
    pub min: Option<f64>,
    pub max: Option<f64>,
    /// Whether the parameter may change between steps (FMI `variability="tunable"`).
    pub tunable: bool,
}

/// A parameter struct declared with [`params!`](crate::params).
pub trait ParamBlock: Default + Clone + 'static {
    /// Number of parameters, nested blocks flattened.
    const LEN: usize;
    /// Metadata of parameters `0..LEN`: the fields in declaration order, then each nested
    /// block's parameters (their names suffixed).
    fn params() -> &'static [ParamMeta];
    /// The value of parameter `i`.
    fn get(&self, i: usize) -> Option<Value>;
    /// Store `v` in parameter `i`, or say why not (the reason names the parameter).
    fn set(&mut self, i: usize, v: Value) -> Result<(), String>;
}

/// One nested block of a [`params!`](crate::params) block: its metadata list, the suffix of
/// its names, and the `(key, text)` that fill the placeholders `{key}` of its descriptions.
#[doc(hidden)]
pub type Nested = (
    fn() -> &'static [ParamMeta],
    &'static str,
    &'static [(&'static str, &'static str)],
);

/// The metadata list of a block: its own fields, then each nested block's parameters with
/// `suffix` appended to their names and the nesting's texts in their descriptions' `{key}`
/// placeholders. Built once per block type, into memory that [`free_tables`] returns.
#[doc(hidden)]
pub fn build_params(
    cell: &'static OnceLock<&'static [ParamMeta]>,
    own: &[ParamMeta],
    nested: &[Nested],
) -> &'static [ParamMeta] {
    cell.get_or_init(|| {
        let mut out = own.to_vec();
        for (params, suffix, fill) in nested {
            out.extend(params().iter().map(|m| ParamMeta {
                name: table_str(format!("{}{suffix}", m.name)),
                description: fill_placeholders(m.description, fill),
                ..*m
            }));
        }
        table_slice(out)
    })
}

/// `description` with each `{key}` of `fill` replaced by its text (itself when `fill` has
/// none of them).
fn fill_placeholders(description: &'static str, fill: &[(&str, &str)]) -> &'static str {
    let mut text = description.to_owned();
    for (key, value) in fill {
        text = text.replace(&format!("{{{key}}}"), value);
    }
    if text == description {
        description
    } else {
        table_str(text)
    }
}

/// A raw pointer to memory of the tables, for the list of [`free_tables`].
struct Owned<T: ?Sized>(*mut T);
// SAFETY: the pointee is plain data (`Var`, `ParamMeta`, `str`) owned by the list only.
unsafe impl<T: ?Sized> Send for Owned<T> {}
impl<T: ?Sized> Owned<T> {
    /// SAFETY: once, after which no reference to the pointee may be used.
    unsafe fn free(self) {
        drop(unsafe { Box::from_raw(self.0) });
    }
}

/// How to free each table built in this process (or shared library).
static TABLES: Mutex<Vec<Box<dyn FnOnce() + Send>>> = Mutex::new(Vec::new());

fn own<T: ?Sized + 'static>(raw: *mut T) {
    let owned = Owned(raw);
    TABLES
        .lock()
        .unwrap_or_else(|e| e.into_inner())
        .push(Box::new(move || unsafe { owned.free() }));
}

/// `items` as a `'static` slice: the variable and parameter tables, built once per type at
/// run time (their start values come from `Default`, their names may carry a suffix).
#[doc(hidden)]
pub fn table_slice<T: 'static>(items: Vec<T>) -> &'static [T] {
    let raw = Box::into_raw(items.into_boxed_slice());
    own(raw);
    // SAFETY: freed only by `free_tables`, when the library is unloaded.
    unsafe { &*raw }
}

/// `s` as a `'static` str, freed with the tables.
fn table_str(s: String) -> &'static str {
    let raw = Box::into_raw(s.into_boxed_str());
    own(raw);
    // SAFETY: as in `table_slice`.
    unsafe { &*raw }
}

/// Free every table. The unload hook of an FMU's shared library calls it
/// (`__free_tables_at_unload!`, each platform's form, emitted by
/// [`export_fmi2!`](crate::export_fmi2) and [`export_fmi3!`](crate::export_fmi3)), so that a
/// master which loads and unloads an FMU again and again does not lose the tables' memory
/// each time (valgrind memcheck of `tools/memcheck.sh` counts them as definitely lost
/// otherwise; the load-unload cycles of `tests/cross/fmu_driver.c` measure it on Linux and
/// Windows).
///
/// # Safety
/// Nothing may use a table afterwards: only for the library's unloading.
#[doc(hidden)]
pub unsafe fn free_tables() {
    let list = std::mem::take(&mut *TABLES.lock().unwrap_or_else(|e| e.into_inner()));
    for free in list {
        free();
    }
}

/// The error of [`ParamBlock::set`] for an index past the block.
#[cold]
#[doc(hidden)]
pub fn no_such_param(block: &str, i: usize) -> String {
    format!("{block} has no parameter number {i}")
}

/// Declare a parameter block.
///
/// ```ignore
/// params! {
///     /// Tire parameters (5.2, 5.5, 6.3).
///     pub struct TireParams {
///         k_t: f64 = 160_000.0, "N/m", "Tire stiffness (Table 5.1)", min = 0.0;
///         lift_off: bool = false, "", "When true the tire cannot pull";
///         road: RoadKind = RoadKind::Flat, "", "Road input under the tire";
///     }
///     // Optional: blocks nested under a name suffix (after the fields), each optionally
///     // filling the placeholders `{key}` of the nested block's descriptions.
///     nested {
///         valve_c: ValveParams = ValveParams::default(), "_c" { valve = "compression" };
///     }
/// }
/// ```
/// Each field: `name: type = default, "unit", "description" [, min = x] [, max = x]
/// [, tunable = true];` with type `f64`, `i32`, `bool` or a [`param_enum!`](crate::param_enum)
/// enum. The description becomes the field's doc comment, the defaults the `Default`
/// impl. A description of a block meant to be nested may hold placeholders `{key}`; every
/// nesting must fill them (`components::tests` checks that no description of an FMU keeps
/// one). The struct derives `Debug, Clone, PartialEq, Serialize, Deserialize`; add more
/// with attributes before `pub struct`.
#[macro_export]
macro_rules! params {
    (
        $(#[$smeta:meta])*
        pub struct $Struct:ident {
            $( $(#[$fmeta:meta])*
               $name:ident : $ty:ty = $default:expr , $unit:literal , $desc:literal
               $(, min = $min:expr)? $(, max = $max:expr)? $(, tunable = $tunable:literal)? ; )*
        }
        $( nested {
            $( $(#[$nmeta:meta])* $nname:ident : $nty:ty = $ndefault:expr , $suffix:literal
               $( { $( $key:ident = $fill:literal ),* $(,)? } )? ; )*
        } )?
    ) => {
        $(#[$smeta])*
        #[allow(non_snake_case)]
        #[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
        pub struct $Struct {
            $( #[doc = $desc] $(#[$fmeta])* pub $name: $ty, )*
            $($( $(#[$nmeta])* pub $nname: $nty, )*)?
        }

        impl Default for $Struct {
            fn default() -> Self {
                $Struct {
                    $( $name: $default, )*
                    $($( $nname: $ndefault, )*)?
                }
            }
        }

        impl $crate::params::ParamBlock for $Struct {
            const LEN: usize = 0 $( + $crate::params!(@one $name) )*
                $($( + <$nty as $crate::params::ParamBlock>::LEN )*)?;

            fn params() -> &'static [$crate::params::ParamMeta] {
                static CELL: std::sync::OnceLock<&'static [$crate::params::ParamMeta]> =
                    std::sync::OnceLock::new();
                $crate::params::build_params(
                    &CELL,
                    &[$( $crate::params::ParamMeta {
                        name: stringify!($name),
                        kind: <$ty as $crate::params::ParamValue>::KIND,
                        unit: $unit,
                        description: $desc,
                        min: $crate::params!(@opt $($min)?),
                        max: $crate::params!(@opt $($max)?),
                        tunable: $crate::params!(@tunable $($tunable)?),
                    }, )*],
                    &[$($( (
                        <$nty as $crate::params::ParamBlock>::params,
                        $suffix,
                        &[$($( (stringify!($key), $fill), )*)?],
                    ), )*)?],
                )
            }

            #[allow(unused_mut, unused_variables, unused_assignments)]
            fn get(&self, i: usize) -> Option<$crate::params::Value> {
                let mut k = 0usize;
                $(
                    if i == k {
                        return Some($crate::params::ParamValue::to_value(self.$name));
                    }
                    k += 1;
                )*
                $($(
                    if i < k + <$nty as $crate::params::ParamBlock>::LEN {
                        return $crate::params::ParamBlock::get(&self.$nname, i - k);
                    }
                    k += <$nty as $crate::params::ParamBlock>::LEN;
                )*)?
                None
            }

            #[allow(unused_mut, unused_variables, unused_assignments)]
            fn set(&mut self, i: usize, v: $crate::params::Value) -> Result<(), String> {
                let mut k = 0usize;
                $(
                    if i == k {
                        self.$name = <$ty as $crate::params::ParamValue>::from_value(v)
                            .map_err(|e| format!("{}: {e}", stringify!($name)))?;
                        return Ok(());
                    }
                    k += 1;
                )*
                $($(
                    if i < k + <$nty as $crate::params::ParamBlock>::LEN {
                        return $crate::params::ParamBlock::set(&mut self.$nname, i - k, v)
                            .map_err(|e| format!("{e} (block {})", stringify!($nname)));
                    }
                    k += <$nty as $crate::params::ParamBlock>::LEN;
                )*)?
                Err($crate::params::no_such_param(stringify!($Struct), i))
            }
        }
    };
    (@one $x:ident) => { 1 };
    (@opt) => { None };
    (@opt $x:expr) => { Some(($x) as f64) };
    (@tunable) => { false };
    (@tunable $t:literal) => { $t };
}

/// Declare an enumeration parameter type: a Rust enum whose items carry their FMI item name
/// and description, numbered from 1 in declaration order.
///
/// ```ignore
/// param_enum! {
///     /// Which profile the road produces.
///     pub enum RoadKind: "RoadKind", "Road input under the tire" {
///         /// x_r = 0.
///         Flat = "flat", "No excitation";
///         /// (3.38).
///         RoundedStep = "rounded_step", "Rounded step (3.38)";
///     }
/// }
/// ```
/// Implements [`ParamEnum`] (`index`, `from_index`, the [`EnumType`]) and [`ParamValue`]
/// (stored as its number; `set` refuses a number without an item, naming the valid ones).
#[macro_export]
macro_rules! param_enum {
    (
        $(#[$emeta:meta])*
        pub enum $Enum:ident : $tname:literal , $tdesc:literal {
            $( $(#[$imeta:meta])* $item:ident = $iname:literal , $idesc:literal ; )*
        }
    ) => {
        $(#[$emeta])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
        pub enum $Enum {
            $( $(#[$imeta])* #[doc = concat!("Item \"", $iname, "\": ", $idesc, ".")] $item, )*
        }

        impl $crate::params::ParamEnum for $Enum {
            const TYPE: &'static $crate::params::EnumType = &$crate::params::EnumType {
                name: $tname,
                description: $tdesc,
                items: &[$( ($iname, $idesc), )*],
            };
            const ALL: &'static [Self] = &[$( $Enum::$item, )*];
            #[inline]
            fn index(self) -> i32 {
                self as i32 + 1
            }
        }

        impl $crate::params::ParamValue for $Enum {
            const KIND: $crate::params::Kind =
                $crate::params::Kind::Enumeration(<$Enum as $crate::params::ParamEnum>::TYPE);
            #[inline]
            fn to_value(self) -> $crate::params::Value {
                $crate::params::Value::Integer($crate::params::ParamEnum::index(self))
            }
            fn from_value(v: $crate::params::Value) -> Result<Self, String> {
                use $crate::params::ParamEnum;
                match v {
                    $crate::params::Value::Integer(i) => Self::from_index(i).ok_or_else(|| {
                        format!("= {i}: must be {}", Self::items_text())
                    }),
                    _ => Err(format!("{v:?} is not an item of {}", $tname)),
                }
            }
        }
    };
}

#[cfg(test)]
mod tests {
    use super::*;

    crate::param_enum! {
        /// A test enum.
        pub enum Shape: "Shape", "A shape" {
            Round = "round", "Circle";
            Square = "square", "Four sides";
        }
    }

    crate::params! {
        /// Inner block.
        pub struct Inner {
            a: f64 = 2.0_f64.sqrt(), "m", "Length a of the {side} part {eq}", min = 0.0;
            n: i32 = 3, "", "Count";
        }
    }

    crate::params! {
        /// Outer block.
        pub struct Outer {
            x: f64 = -1.5, "N", "Force x", min = -2.0, max = 2.0, tunable = true;
            on: bool = true, "", "Switch";
            shape: Shape = Shape::Square, "", "Shape used";
        }
        nested {
            left: Inner = Inner::default(), "_l" { side = "left", eq = "(1.1)" };
            right: Inner = Inner { n: 7, ..Inner::default() }, "_r" { eq = "(1.2)", side = "right", };
        }
    }

    #[test]
    fn metadata_flattens_nested_blocks_under_their_suffix() {
        let names: Vec<&str> = Outer::params().iter().map(|m| m.name).collect();
        assert_eq!(names, ["x", "on", "shape", "a_l", "n_l", "a_r", "n_r"]);
        assert_eq!(Outer::LEN, 7);
        let x = &Outer::params()[0];
        assert_eq!(
            (x.min, x.max, x.tunable, x.unit),
            (Some(-2.0), Some(2.0), true, "N")
        );
        assert_eq!(Outer::params()[3].min, Some(0.0));
        assert_eq!(Outer::params()[2].kind, Kind::Enumeration(Shape::TYPE));
        // Each nesting fills the placeholders of the nested descriptions with its own texts.
        let descriptions: Vec<&str> = Outer::params().iter().map(|m| m.description).collect();
        assert_eq!(
            descriptions[3..],
            [
                "Length a of the left part (1.1)",
                "Count",
                "Length a of the right part (1.2)",
                "Count"
            ]
        );
        assert_eq!(
            Inner::params()[0].description,
            "Length a of the {side} part {eq}"
        );
        // Built once: the same list (and leaked names) on every call.
        assert!(std::ptr::eq(Outer::params(), Outer::params()));
    }

    #[test]
    fn get_and_set_by_index_reach_every_field() {
        let mut p = Outer::default();
        let expect = [
            Value::Real(-1.5),
            Value::Boolean(true),
            Value::Integer(2),
            Value::Real(2.0_f64.sqrt()),
            Value::Integer(3),
            Value::Real(2.0_f64.sqrt()),
            Value::Integer(7),
        ];
        for (i, e) in expect.iter().enumerate() {
            assert_eq!(p.get(i), Some(*e), "{i}");
        }
        assert_eq!(p.get(7), None);
        p.set(6, Value::Integer(9)).unwrap();
        p.set(3, Value::Real(0.25)).unwrap();
        p.set(2, Value::Integer(1)).unwrap();
        assert_eq!((p.right.n, p.left.a, p.shape), (9, 0.25, Shape::Round));
        assert_eq!(p.left.n, 3);
        // Refusals name the parameter (and, for an enum, the valid items).
        assert_eq!(
            p.set(2, Value::Integer(3)).unwrap_err(),
            "shape: = 3: must be 1 (round), 2 (square)"
        );
        assert!(p.set(0, Value::Integer(1)).unwrap_err().starts_with("x: "));
        assert!(p.set(4, Value::Real(1.0)).unwrap_err().starts_with("n: "));
        assert!(p.set(7, Value::Real(1.0)).is_err());
    }

    #[test]
    fn enum_items_are_numbered_from_one() {
        assert_eq!(Shape::Round.index(), 1);
        assert_eq!(Shape::from_index(2), Some(Shape::Square));
        for bad in [0, 3, -1, i32::MIN, i32::MAX] {
            assert_eq!(Shape::from_index(bad), None);
        }
        assert_eq!(Shape::TYPE.items[1], ("square", "Four sides"));
    }
}
