//! The model trait: what a component must say about itself so that one generic FMI layer
//! (see [`crate::fmi2`]) can turn it into a complete FMU.
//!
//! A component declares its variables once, with [`variables!`](crate::variables), which
//! generates a plain struct of fields (one per variable, named after the thesis symbol),
//! the value-reference constants and the static variable table. The same table drives the
//! C API (type and state checks), the generated `modelDescription.xml` and the generated
//! HTML documentation, so they cannot drift apart.
//!
//! Nothing here is specific to FMI 2.0: an FMI 3.0 layer can sit over the same trait.

use serde::{Serialize, de::DeserializeOwned};

use crate::params::{ParamBlock, ParamValue};

/// FMI causality of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    /// Set by the user before initialization (`causality="parameter"`).
    Parameter,
    /// Computed by the FMU at initialization from parameters (`calculatedParameter`).
    CalculatedParameter,
    /// Set by the master at every communication point.
    Input,
    /// Computed by the FMU.
    Output,
    /// Internal value made visible for plotting.
    Local,
}

/// FMI variability of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

/// FMI `initial` attribute.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Initial {
    Exact,
    Approx,
    Calculated,
}

pub use crate::params::{EnumType, Kind, Value};

/// One row of a component's variable table.
#[derive(Debug, Clone, Copy)]
pub struct Var {
    pub name: &'static str,
    /// Value reference; equal to the index in the table.
    pub vr: u32,
    pub kind: Kind,
    pub causality: Causality,
    pub variability: Variability,
    /// The start value (Integer, Enumeration and Boolean are stored as their f64 image).
    pub start: f64,
    /// Unit symbol (`""` for none), as in the FMI unit definitions.
    pub unit: &'static str,
    /// What the variable means, citing the thesis equation.
    pub description: &'static str,
    /// For outputs: the inputs they depend on directly at a communication point
    /// (ModelStructure `Outputs` `dependencies`). Empty: no direct feedthrough.
    pub depends: &'static [&'static str],
    /// For initial unknowns (outputs and calculated parameters): what the value after
    /// `fmi2ExitInitializationMode` is computed from besides [`Var::depends`], as names of
    /// inputs and parameters or of groups in [`VarStore::GROUPS`] (ModelStructure
    /// `InitialUnknowns` `dependencies`, resolved by [`VarStore::initial_dependencies`]).
    pub initial_depends: &'static [&'static str],
    /// Bounds of the physics, where declared (parameter blocks: [`crate::params`]).
    pub min: Option<f64>,
    pub max: Option<f64>,
}

impl Var {
    /// The FMI `initial` attribute implied by causality (FMI 2.0, Table in section 2.2.7).
    pub fn initial(&self) -> Option<Initial> {
        match self.causality {
            Causality::Parameter => Some(Initial::Exact),
            Causality::CalculatedParameter => Some(Initial::Calculated),
            Causality::Input => None,
            Causality::Output | Causality::Local => Some(Initial::Calculated),
        }
    }

    /// Whether the variable has a start value in modelDescription.xml.
    pub fn has_start(&self) -> bool {
        matches!(self.causality, Causality::Parameter | Causality::Input)
    }
}

/// A field type of [`variables!`](crate::variables) rows: a [`ParamValue`] with its start
/// value given as an f64 image in the row.
pub trait FieldValue: ParamValue {
    fn from_start(start: f64) -> Self;
}

impl FieldValue for f64 {
    fn from_start(start: f64) -> Self {
        start
    }
}

impl FieldValue for i32 {
    fn from_start(start: f64) -> Self {
        start as i32
    }
}

impl FieldValue for bool {
    fn from_start(start: f64) -> Self {
        start != 0.0
    }
}

/// Append the rows of parameter block `B` to `table`: causality parameter, value references
/// continuing the table, start values read from `B::default()`.
pub fn push_block<B: ParamBlock>(table: &mut Vec<Var>) {
    let default = B::default();
    for (i, m) in B::params().iter().enumerate() {
        let start = default.get(i).map_or(0.0, Value::as_f64);
        table.push(Var {
            name: m.name,
            vr: table.len() as u32,
            kind: m.kind,
            causality: Causality::Parameter,
            variability: if m.tunable {
                Variability::Tunable
            } else {
                Variability::Fixed
            },
            start,
            unit: m.unit,
            description: m.description,
            depends: &[],
            initial_depends: &[],
            min: m.min,
            max: m.max,
        });
    }
}

/// The generated variable struct of a component.
pub trait VarStore: Clone + Default + Send + Serialize + DeserializeOwned + 'static {
    /// The variable table, indexed by value reference: the component's own rows in
    /// declaration order, then the rows of each parameter block (`@params`). Built once, on
    /// first use (start values of blocks are read from their `Default`).
    fn vars() -> &'static [Var];
    /// The parameter blocks (`@params name: Type;`): field name, first value reference and
    /// number of parameters. In [`Var::initial_depends`] and groups, a block's field name
    /// stands for all its parameters.
    const BLOCKS: &'static [(&'static str, u32, u32)] = &[];
    /// Named groups of parameters for [`Var::initial_depends`] (`@groups { NAME = a, b; }`
    /// in [`variables!`](crate::variables)): parameters that enter an initial value
    /// together, e.g. every parameter of the road profile.
    const GROUPS: &'static [(&'static str, &'static [&'static str])] = &[];

    /// The value references an initial unknown depends on at initialization (FMI 2.0
    /// `InitialUnknowns`): its direct-feedthrough inputs and [`Var::initial_depends`] with
    /// the groups expanded, sorted, without duplicates. An error names an entry that is
    /// neither a variable nor a group (or both), or a variable that is not a known at
    /// initialization (an input or a parameter with `initial="exact"`).
    fn initial_dependencies(v: &Var) -> Result<Vec<u32>, String> {
        let find = |name: &str| Self::vars().iter().find(|w| w.name == name);
        let mut out = Vec::new();
        let push = |name: &str, out: &mut Vec<u32>| -> Result<(), String> {
            if let Some(&(_, first, len)) = Self::BLOCKS.iter().find(|(b, _, _)| *b == name) {
                if find(name).is_some() {
                    return Err(format!("{}: {name} is both a block and a variable", v.name));
                }
                out.extend(first..first + len);
                return Ok(());
            }
            let w = find(name)
                .ok_or_else(|| format!("{}: {name} is neither a variable nor a group", v.name))?;
            let known = w.causality == Causality::Input
                || matches!(w.initial(), Some(Initial::Exact | Initial::Approx));
            if !known {
                return Err(format!(
                    "{}: {name} is not known at initialization (not an input or parameter)",
                    v.name
                ));
            }
            out.push(w.vr);
            Ok(())
        };
        for d in v.depends {
            push(d, &mut out)?;
        }
        for d in v.initial_depends {
            match (Self::GROUPS.iter().find(|(g, _)| g == d), find(d)) {
                (Some(_), Some(_)) => {
                    return Err(format!("{}: {d} is both a group and a variable", v.name));
                }
                (Some((_, members)), None) => {
                    for m in *members {
                        push(m, &mut out)?;
                    }
                }
                (None, _) => push(d, &mut out)?,
            }
        }
        out.sort_unstable();
        out.dedup();
        Ok(out)
    }
    /// The value reference of the variable `name` (rows and parameter blocks alike).
    fn vr_of(name: &str) -> Option<u32> {
        Self::vars().iter().find(|v| v.name == name).map(|v| v.vr)
    }
    fn get(&self, vr: u32) -> Option<Value>;
    /// Store `v`; `false` if `vr` is unknown or `v` has the wrong type.
    fn set(&mut self, vr: u32, v: Value) -> bool;
    /// Move every Real input along its derivative: `u += h * du[vr]` (`du` indexed by value
    /// reference, one entry per variable). Straight-line code generated per model, so the
    /// FMI layer's step does not look each input up by its value reference.
    fn advance_inputs(&mut self, du: &[f64], h: f64);
    /// Append the value of every Real output, in the order of [`Self::vars`] (straight-line
    /// code generated per model: the FMI layer records them after every step).
    fn push_real_outputs(&self, out: &mut Vec<f64>);
    /// Overwrite `out` with the values [`Self::push_real_outputs`] appends, when it has
    /// exactly their number (`false`, nothing written, otherwise): the per-step recording
    /// without a length check per value.
    fn write_real_outputs(&self, out: &mut [f64]) -> bool;
    /// The value of Real variable `vr` (`None`: unknown or not Real). A load at the field's
    /// offset from a table generated per model, without the [`Value`] round trip of
    /// [`Self::get`]: `fmi2GetReal`'s per-value path.
    fn real(&self, vr: u32) -> Option<f64>;
    /// As [`Self::real`] for the rows only (`None` also for a parameter of a block): one
    /// load from the offset table and no call, for the getters' per-step path, which
    /// leaves the blocks to the general path.
    fn real_row(&self, vr: u32) -> Option<f64>;
    /// Number of Real outputs ([`Self::write_real_outputs`] writes them).
    const REAL_OUTPUTS: usize;
    /// The Real input `vr`, to overwrite (`None`: unknown, or not a Real input): the
    /// per-value path of `fmi2SetReal` for inputs, which every state that allows setting
    /// accepts (FMI 2.0, Table 3).
    fn real_input_mut(&mut self, vr: u32) -> Option<&mut f64>;
    /// Whether every Real input moved along its derivative over a step of `h`,
    /// `u + h * du[vr]`, stays finite: the test before a step with input derivatives, in
    /// straight-line code without a branch per input. Conservative: `true` only when every
    /// moved input is finite; `false` also for a `du` shorter than the inputs' value
    /// references and for an input that is not finite itself, whatever its derivative (the
    /// layer holds none; after `false` it checks each input exactly, passing those with
    /// `du = 0`, which are not moved).
    fn inputs_finite_after(&self, du: &[f64], h: f64) -> bool;
}

/// Static facts about a component, for modelDescription.xml and the documentation.
#[derive(Debug, Clone, Copy)]
pub struct ModelInfo {
    /// `modelIdentifier`, also the name of the shared library and of the `.fmu`.
    pub identifier: &'static str,
    pub description: &'static str,
    pub version: &'static str,
    /// The model's equations and notes, as an HTML fragment for `documentation/index.html`.
    pub documentation_html: &'static str,
    /// Default experiment: start, stop, step size, tolerance.
    pub default_experiment: (f64, f64, f64, f64),
}

/// Severity of a log message, mapped to the FMI status and category by the FMI layer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Severity {
    Info,
    Warning,
    Error,
}

/// What the FMI layer offers a model while it initializes or steps.
pub struct Context<'a> {
    /// Time at the start of the step (or the start time at initialization).
    pub t: f64,
    /// Communication step size (0 at initialization).
    pub h: f64,
    /// Relative tolerance for internal solvers (from `fmi2SetupExperiment`, else the
    /// model's default experiment tolerance).
    pub tolerance: f64,
    /// First time-derivatives of the real inputs over this step, indexed by value
    /// reference (zero where none was given): an input follows `u(t + s) = u + s * du`.
    pub input_derivatives: &'a [f64],
    pub(crate) log: &'a mut dyn FnMut(Severity, &str),
}

impl<'a> Context<'a> {
    /// A context for tests and for in-process use (the master's monolithic reference):
    /// messages go to `log`.
    pub fn new(
        t: f64,
        h: f64,
        tolerance: f64,
        input_derivatives: &'a [f64],
        log: &'a mut dyn FnMut(Severity, &str),
    ) -> Self {
        Context {
            t,
            h,
            tolerance,
            input_derivatives,
            log,
        }
    }

    /// The derivative of input `vr` over this step.
    pub fn du(&self, vr: u32) -> f64 {
        self.input_derivatives
            .get(vr as usize)
            .copied()
            .unwrap_or(0.0)
    }

    pub fn warn(&mut self, msg: &str) {
        (self.log)(Severity::Warning, msg)
    }

    pub fn info(&mut self, msg: &str) {
        (self.log)(Severity::Info, msg)
    }
}

/// An error that stops initialization or a step; its message is logged by the FMI layer.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelError(pub String);

impl From<crate::physics::error::PhysicsError> for ModelError {
    fn from(e: crate::physics::error::PhysicsError) -> Self {
        ModelError(e.0)
    }
}

impl std::fmt::Display for ModelError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

/// A co-simulation component.
///
/// The FMI layer owns one value of the implementing type per instance. It writes parameters
/// and inputs into [`Model::vars_mut`], calls [`Model::initialize`] once at the end of
/// initialization, [`Model::update_outputs`] whenever outputs are read after inputs changed,
/// and [`Model::do_step`] for each communication step. A failed step must leave the model
/// unchanged, so a master can roll back.
pub trait Model: Clone + Send + Serialize + DeserializeOwned + 'static {
    type Vars: VarStore;
    const INFO: ModelInfo;
    /// True when [`Model::output_derivative`] answers the first derivative of every Real
    /// output once initialized. The layer then keeps no copy of the outputs for backward
    /// differences (a copy of every output per step: ~40 % of a small body's doStep).
    const EXACT_OUTPUT_DERIVATIVES: bool = false;

    /// A model with every variable at its start value.
    fn new() -> Self;
    fn vars(&self) -> &Self::Vars;
    fn vars_mut(&mut self) -> &mut Self::Vars;

    /// Check the parameters (returning an error that names the variable and the reason),
    /// compute calculated parameters and the initial state. Called at
    /// `fmi2ExitInitializationMode`.
    fn initialize(&mut self, ctx: &mut Context) -> Result<(), ModelError>;

    /// Compute every output from the state, the current inputs and time `t`; an error
    /// when the inputs are outside the model's domain (the layer answers `fmi2Error`).
    fn update_outputs(&mut self, t: f64) -> Result<(), ModelError>;

    /// Advance the state from `ctx.t` to `ctx.t + ctx.h`, inputs following
    /// `ctx.input_derivatives`. Outputs are recomputed afterwards by the layer.
    ///
    /// Transactional: on `Err` the model must be exactly as before the call (the layer
    /// does not copy it, to keep a step cheap), so that the FMU stays at its last good
    /// point and a master can continue or roll back.
    fn do_step(&mut self, ctx: &mut Context) -> Result<(), ModelError>;

    /// The `order`-th time derivative of output `vr` at the current time, if the model
    /// knows it exactly; `input_derivatives` are the current input slopes by value
    /// reference. `None` lets the layer answer with a backward difference over the last
    /// step (order 1 only).
    fn output_derivative(&self, _vr: u32, _order: u32, _input_derivatives: &[f64]) -> Option<f64> {
        None
    }
}

/// Deterministic GUID of a model: a 128-bit FNV-1a hash of its identifier, version and
/// variable table, formatted as `{8-4-4-4-12}`. The FMU computes it at instantiation and
/// the packager writes it into modelDescription.xml, so a stale binary is detected.
pub fn guid<M: Model>() -> String {
    let mut text = format!("{}|{}|", M::INFO.identifier, M::INFO.version);
    for v in M::Vars::vars() {
        text.push_str(&format!(
            "{}:{}:{:?}:{:?}:{:?}:{:e}:{}:{:?}:{:?};",
            v.vr,
            v.name,
            v.kind,
            v.causality,
            v.variability,
            v.start,
            v.unit,
            v.depends,
            M::Vars::initial_dependencies(v)
        ));
        // Bounds enter only where declared (the GUIDs of tables without any stay as they were).
        if v.min.is_some() || v.max.is_some() {
            text.push_str(&format!("{:?}:{:?};", v.min, v.max));
        }
    }
    let h1 = fnv1a64(text.as_bytes(), FNV1A64_OFFSET_BASIS);
    let h2 = fnv1a64(text.as_bytes(), 0x8422_2325_cbf2_9ce4);
    format!(
        "{{{:08x}-{:04x}-{:04x}-{:04x}-{:012x}}}",
        h1 >> 32,
        (h1 >> 16) & 0xffff,
        h1 & 0xffff,
        h2 >> 48,
        h2 & 0xffff_ffff_ffff
    )
}

/// Offset basis of the 64-bit FNV-1a hash.
pub(crate) const FNV1A64_OFFSET_BASIS: u64 = 0xcbf2_9ce4_8422_2325;

/// 64-bit FNV-1a hash of `bytes` from the offset `basis` (the GUID of [`guid`] and the
/// checksum of serialized FMU states). Hand-written: six lines, where a crate would add a
/// dependency for a non-cryptographic hash whose exact value is part of the state format.
pub(crate) fn fnv1a64(bytes: &[u8], basis: u64) -> u64 {
    bytes
        .iter()
        .fold(basis, |h, b| (h ^ *b as u64).wrapping_mul(0x0100_0000_01b3))
}

/// Declare a component's variables.
///
/// ```ignore
/// variables! {
///     /// Variables of the tire/road contact.
///     pub struct TireRoadVars;
///     /// Value references.
///     pub mod vr;
///     x_u: Real, input, 0.0, "m", "Wheel contact-point displacement (5.2)";
///     f: Real, output(x_u, xdot_u) init(tire), 0.0, "N", "Tire dynamic force (5.2)";
///     @params tire: TireParams;
///     @params profile: RoadParams;
/// }
/// ```
/// Rows: inputs, outputs, locals, calculated parameters and component-only settings; a
/// parameter row may end in `, min = x` (the physics' lower bound, as in a parameter block).
/// Causalities: `parameter`, `tunable`, `calculated`, `input`, `output(deps...)`,
/// `local`. Field types: `Real` -> f64, `Integer`/`Enumeration` -> i32, `Boolean` -> bool.
///
/// `@inputs name = list;` and `@outputs name = list;` take a signal block declared with
/// [`signals!`](crate::signals) whole, through its list macro `list` (in scope, or a path):
/// the struct gets a field `name` of the block's type, the table a Real input (output) row
/// per signal, with its unit, description and, for outputs, `depends` and `init` from the
/// declaration. The signals come at the block's place: after the rows written before the
/// first block, before the rows written after the blocks (rows may stand before, blocks in
/// any number after them, then the remaining rows). Each signal has its constant in the `vr`
/// module, and `vr::name::FIRST` is the block's first value reference (its signals follow in
/// declaration order).
///
/// `@params name: Type;` (after the rows) takes a [`ParamBlock`] declared with
/// [`params!`](crate::params) whole: the struct gets a field `name: Type`, the table every
/// parameter of the block (names, units, bounds, start values from `Type::default()`),
/// after the rows; get and set are delegated to the block. Value references of rows are
/// constants in the `vr` module; a block's follow from the table ([`VarStore::vr_of`]).
///
/// An output or calculated parameter may add `init(names...)` after its causality: the
/// parameters (or further inputs) its value after `fmi2ExitInitializationMode` is computed
/// from, besides its direct-feedthrough inputs; a name may be a parameter block (all its
/// parameters) or a group declared after the module line, `@groups { ROAD = road, X_1; }`.
/// Without `init(...)` the initial value depends on the feedthrough inputs only (e.g. a
/// state that starts at zero: on nothing). `tests/model_structure.rs` checks every
/// declaration numerically through the C API.
#[macro_export]
macro_rules! variables {
    // The table, item by item: `@groups` joins the header; the rows before the first signal
    // block go to the front list (their names in order, to number them); each signal block
    // (`@inputs`, `@outputs`) is read through its list macro, which calls back with its
    // fields (`@signals`); the rest (rows after the blocks, `@params`) ends in `@final`.
    (@munch [$($h:tt)*] $pn:tt $pr:tt $b:tt @groups $g:tt $($rest:tt)*) => {
        $crate::variables! { @munch [$($h)* @groups $g] $pn $pr $b $($rest)* }
    };
    (@munch $h:tt $pn:tt $pr:tt $b:tt @inputs $bname:ident = $list:path ; $($rest:tt)*) => {
        $list! { $crate::variables { @got $h $pn $pr $b input $bname ; $($rest)* } }
    };
    (@munch $h:tt $pn:tt $pr:tt $b:tt @outputs $bname:ident = $list:path ; $($rest:tt)*) => {
        $list! { $crate::variables { @got $h $pn $pr $b output $bname ; $($rest)* } }
    };
    (@signals ($BTy:ident $fields:tt) @got $h:tt $pn:tt $pr:tt [$($b:tt)*]
     $bcaus:ident $bname:ident ; $($rest:tt)*) => {
        $crate::variables! { @munch $h $pn $pr [$($b)* { $bcaus $bname $BTy $fields }] $($rest)* }
    };
    (@munch $h:tt [$($pn:ident)*] [$($pr:tt)*] []
        $name:ident : $kind:ident $(($etype:expr))? , $caus:ident $(( $($dep:ident),* ))?
        $( init( $($idep:ident),* ) )? ,
        $start:expr , $unit:literal , $desc:literal $(, min = $rmin:expr)? ; $($rest:tt)*) => {
        $crate::variables! {
            @munch $h [$($pn)* $name] [$($pr)*
                $name : $kind $(($etype))? , $caus $(( $($dep),* ))? $( init( $($idep),* ) )? ,
                $start , $unit , $desc $(, min = $rmin)? ;
            ] [] $($rest)*
        }
    };
    (@munch $h:tt $pn:tt [$($pr:tt)*] $b:tt $($rest:tt)*) => {
        $crate::variables! { @final $h $pn $b $($pr)* $($rest)* }
    };
    (
        @final
        [
            $(#[$smeta:meta])* pub struct $Struct:ident;
            $(#[$mmeta:meta])* pub mod $vrmod:ident;
            $( @groups { $( $gname:ident = $($gvar:ident),* ; )* } )?
        ]
        [ $($pn:ident)* ]
        [ $( { $bcaus:ident $bname:ident $BTy:ident {
            $( $sf:ident , $sunit:literal , $sdesc:literal ,
               [$($sdep:ident),*] , [$($sidep:ident),*] ; )*
        } } )* ]
        $( $name:ident : $kind:ident $(($etype:expr))? , $caus:ident $(( $($dep:ident),* ))?
           $( init( $($idep:ident),* ) )? ,
           $start:expr , $unit:literal , $desc:literal $(, min = $rmin:expr)? ; )*
        $( @params $pname:ident : $pty:ty ; )*
    ) => {
        $(#[$mmeta])*
        #[allow(non_upper_case_globals, dead_code)]
        pub mod $vrmod {
            #[allow(non_camel_case_types, clippy::upper_case_acronyms)]
            enum Index { $( $name, )* }
            #[allow(non_camel_case_types, clippy::upper_case_acronyms)]
            enum SignalIndex { $($( $sf, )*)* }
            /// Number of rows before the signal blocks.
            #[doc(hidden)]
            pub const __FRONT: u32 = { let front: &[&str] = &[$( stringify!($pn) ),*]; front.len() as u32 };
            /// Number of signals of the blocks.
            #[doc(hidden)]
            pub const __SIGNALS: u32 = {
                let signals: &[&str] = &[$($( stringify!($sf), )*)*];
                signals.len() as u32
            };
            // Rows before the blocks, the blocks' signals, the rows after them.
            $($( pub const $sf: u32 = __FRONT + SignalIndex::$sf as u32; )*)*
            $( pub const $name: u32 = {
                let k = Index::$name as u32;
                if k < __FRONT { k } else { k + __SIGNALS }
            }; )*
            $(
                /// The signal block's first value reference (its signals follow in order).
                #[allow(non_snake_case)]
                pub mod $bname {
                    pub const FIRST: u32 = [$( super::$sf ),*][0];
                }
            )*
            /// Number of rows (the first block's first value reference).
            #[doc(hidden)]
            pub const __ROWS: u32 = {
                let rows: &[&str] = &[$($( stringify!($sf), )*)* $( stringify!($name), )*];
                rows.len() as u32
            };
            #[doc(hidden)]
            #[allow(non_camel_case_types)]
            pub enum __Blocks { $($pname),* }
        }

        $(#[$smeta])*
        #[allow(non_snake_case)]
        #[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
        pub struct $Struct {
            $( pub $bname: $BTy, )*
            $( #[doc = $desc] pub $name: $crate::variables!(@ty $kind), )*
            $( pub $pname: $pty, )*
        }

        impl Default for $Struct {
            fn default() -> Self {
                $Struct {
                    $( $bname: <$BTy as Default>::default(), )*
                    $( $name: <$crate::variables!(@ty $kind) as $crate::model::FieldValue>::from_start(($start) as f64), )*
                    $( $pname: <$pty as Default>::default(), )*
                }
            }
        }

        impl $Struct {
            /// The byte offset of the field of every Real row and signal, by value reference
            /// (`u32::MAX`: not a Real), for the per-value paths of the getters (one load in
            /// place of a `match` over the rows, which compiled to a jump table).
            #[doc(hidden)]
            const __REAL_AT: [u32; $vrmod::__ROWS as usize] = {
                let mut at = [u32::MAX; $vrmod::__ROWS as usize];
                $($( at[$vrmod::$sf as usize] = std::mem::offset_of!($Struct, $bname.$sf) as u32; )*)*
                $( $crate::variables!(@at Real $kind, at, $vrmod::$name, std::mem::offset_of!($Struct, $name)); )*
                at
            };
            /// As `__REAL_AT`, for the Real inputs only (the setters' per-value path).
            #[doc(hidden)]
            const __INPUT_AT: [u32; $vrmod::__ROWS as usize] = {
                let mut at = [u32::MAX; $vrmod::__ROWS as usize];
                $($( $crate::variables!(@at input $bcaus, at, $vrmod::$sf, std::mem::offset_of!($Struct, $bname.$sf)); )*)*
                $( $crate::variables!(@at input $caus $kind, at, $vrmod::$name, std::mem::offset_of!($Struct, $name)); )*
                at
            };
            /// One past the last Real input's value reference (0 without inputs): the length
            /// a slice indexed by value reference needs for every input, checked once per
            /// call by the per-step paths over all inputs (`advance_inputs`,
            /// `inputs_finite_after`) instead of once per input.
            #[doc(hidden)]
            const __INPUTS_END: usize = {
                let mut n = $vrmod::__ROWS as usize;
                while n > 0 && Self::__INPUT_AT[n - 1] == u32::MAX {
                    n -= 1;
                }
                n
            };
            /// Number of parameters of each block, in order.
            #[doc(hidden)]
            const __LENS: &'static [u32] = &[$( <$pty as $crate::params::ParamBlock>::LEN as u32 ),*];
            /// First value reference of block `k`.
            #[doc(hidden)]
            #[allow(dead_code)]
            const fn __base(k: usize) -> u32 {
                let (mut b, mut j) = ($vrmod::__ROWS, 0);
                while j < k {
                    b += Self::__LENS[j];
                    j += 1;
                }
                b
            }
        }

        impl $crate::model::VarStore for $Struct {
            fn vars() -> &'static [$crate::model::Var] {
                static TABLE: std::sync::OnceLock<&'static [$crate::model::Var]> = std::sync::OnceLock::new();
                TABLE.get_or_init(|| {
                    #[allow(unused_mut)]
                    let mut table = vec![
                        $($( $crate::model::Var {
                            name: stringify!($sf),
                            vr: $vrmod::$sf,
                            kind: $crate::model::Kind::Real,
                            causality: $crate::variables!(@caus $bcaus),
                            variability: $crate::variables!(@var $bcaus Real),
                            start: 0.0,
                            unit: $sunit,
                            description: $sdesc,
                            depends: &[$(stringify!($sdep)),*],
                            initial_depends: &[$(stringify!($sidep)),*],
                            min: None,
                            max: None,
                        }, )*)*
                        $( $crate::model::Var {
                            name: stringify!($name),
                            vr: $vrmod::$name,
                            kind: $crate::variables!(@kind $kind $(($etype))?),
                            causality: $crate::variables!(@caus $caus),
                            variability: $crate::variables!(@var $caus $kind),
                            start: ($start) as f64,
                            unit: $unit,
                            description: $desc,
                            depends: &[$($(stringify!($dep)),*)?],
                            initial_depends: &[$($(stringify!($idep)),*)?],
                            min: $crate::params!(@opt $($rmin)?),
                            max: None,
                        }, )*
                    ];
                    table.sort_by_key(|v| v.vr);
                    $( $crate::model::push_block::<$pty>(&mut table); )*
                    $crate::params::table_slice(table)
                })
            }
            const BLOCKS: &'static [(&'static str, u32, u32)] = &[
                $( (stringify!($pname), $Struct::__base($vrmod::__Blocks::$pname as usize),
                    <$pty as $crate::params::ParamBlock>::LEN as u32), )*
            ];
            const GROUPS: &'static [(&'static str, &'static [&'static str])] = &[
                $($( (stringify!($gname), &[$(stringify!($gvar)),*]), )*)?
            ];

            #[inline]
            fn get(&self, vr: u32) -> Option<$crate::model::Value> {
                match vr {
                    $($( $vrmod::$sf => Some($crate::model::Value::Real(self.$bname.$sf)), )*)*
                    $( $vrmod::$name => Some($crate::params::ParamValue::to_value(self.$name)), )*
                    _ => {
                        $( {
                            const B: u32 = $Struct::__base($vrmod::__Blocks::$pname as usize);
                            if vr >= B && vr - B < <$pty as $crate::params::ParamBlock>::LEN as u32 {
                                return $crate::params::ParamBlock::get(&self.$pname, (vr - B) as usize);
                            }
                        } )*
                        None
                    }
                }
            }

            #[inline]
            fn set(&mut self, vr: u32, v: $crate::model::Value) -> bool {
                match vr {
                    $($( $vrmod::$sf => match v {
                        $crate::model::Value::Real(x) => { self.$bname.$sf = x; true }
                        _ => false,
                    }, )*)*
                    $( $vrmod::$name => match $crate::params::ParamValue::from_value(v) {
                        Ok(x) => { self.$name = x; true }
                        Err(_) => false,
                    }, )*
                    _ => {
                        $( {
                            const B: u32 = $Struct::__base($vrmod::__Blocks::$pname as usize);
                            if vr >= B && vr - B < <$pty as $crate::params::ParamBlock>::LEN as u32 {
                                return $crate::params::ParamBlock::set(&mut self.$pname, (vr - B) as usize, v).is_ok();
                            }
                        } )*
                        false
                    }
                }
            }

            #[inline]
            fn advance_inputs(&mut self, du: &[f64], h: f64) {
                // The length once: the constant indices below it then need no check.
                if let Some(du) = du.get(..$Struct::__INPUTS_END) {
                    $($( $crate::variables!(@advance $bcaus Real, self.$bname.$sf, du, $vrmod::$sf, h); )*)*
                    $( $crate::variables!(@advance $caus $kind, self.$name, du, $vrmod::$name, h); )*
                } else {
                    $($( $crate::variables!(@advance $bcaus Real, self.$bname.$sf, du, $vrmod::$sf, h); )*)*
                    $( $crate::variables!(@advance $caus $kind, self.$name, du, $vrmod::$name, h); )*
                }
            }

            #[inline]
            fn push_real_outputs(&self, out: &mut Vec<f64>) {
                // In value-reference order: rows before the blocks, the blocks, the rest.
                $( $crate::variables!(@output $caus $kind, self.$name, out, $vrmod::$name < $vrmod::__FRONT); )*
                $($( $crate::variables!(@output $bcaus Real, self.$bname.$sf, out, true); )*)*
                $( $crate::variables!(@output $caus $kind, self.$name, out, $vrmod::$name >= $vrmod::__FRONT); )*
            }

            #[inline]
            fn write_real_outputs(&self, out: &mut [f64]) -> bool {
                // The counts fold to a constant, so the stores carry no bounds checks.
                let mut n = 0usize;
                $($( $crate::variables!(@count $bcaus Real, n); let _ = stringify!($sf); )*)*
                $( $crate::variables!(@count $caus $kind, n); )*
                if n != out.len() {
                    return false;
                }
                let mut i = 0usize;
                $( $crate::variables!(@write $caus $kind, self.$name, out, i, $vrmod::$name < $vrmod::__FRONT); )*
                $($( $crate::variables!(@write $bcaus Real, self.$bname.$sf, out, i, true); )*)*
                $( $crate::variables!(@write $caus $kind, self.$name, out, i, $vrmod::$name >= $vrmod::__FRONT); )*
                let _ = i;
                true
            }

            const REAL_OUTPUTS: usize = {
                let mut n = 0usize;
                $($( $crate::variables!(@count $bcaus Real, n); let _ = stringify!($sf); )*)*
                $( $crate::variables!(@count $caus $kind, n); )*
                n
            };

            #[inline]
            fn real(&self, vr: u32) -> Option<f64> {
                // A field of the offset table ([`VarStore::real_row`]), else, past the
                // table's end, a parameter block's value.
                if (vr as usize) < $Struct::__REAL_AT.len() {
                    self.real_row(vr)
                } else {
                        $( {
                            const B: u32 = $Struct::__base($vrmod::__Blocks::$pname as usize);
                            if vr >= B && vr - B < <$pty as $crate::params::ParamBlock>::LEN as u32 {
                                return match $crate::params::ParamBlock::get(&self.$pname, (vr - B) as usize) {
                                    Some($crate::model::Value::Real(x)) => Some(x),
                                    _ => None,
                                };
                            }
                        } )*
                        None
                }
            }

            #[inline]
            fn real_row(&self, vr: u32) -> Option<f64> {
                let table: &'static [u32] = &$Struct::__REAL_AT;
                match table.get(vr as usize) {
                    // SAFETY: `at` is the `offset_of!` of an `f64` field of this struct
                    // (`__REAL_AT`, built by this macro).
                    Some(&at) if at != u32::MAX => {
                        Some(unsafe { *(self as *const Self).cast::<u8>().add(at as usize).cast::<f64>() })
                    }
                    _ => None,
                }
            }

            #[inline]
            fn real_input_mut(&mut self, vr: u32) -> Option<&mut f64> {
                let table: &'static [u32] = &$Struct::__INPUT_AT;
                match table.get(vr as usize) {
                    // SAFETY: `at` is the `offset_of!` of an `f64` field of this struct
                    // (`__INPUT_AT`, built by this macro), borrowed with `self`.
                    Some(&at) if at != u32::MAX => {
                        Some(unsafe { &mut *(self as *mut Self).cast::<u8>().add(at as usize).cast::<f64>() })
                    }
                    _ => None,
                }
            }

            #[inline]
            fn inputs_finite_after(&self, du: &[f64], h: f64) -> bool {
                // The length once, then the sum of `(u + h * du) * 0` over the inputs: zero
                // when every moved input is finite, NaN otherwise; no branch per input.
                let Some(du) = du.get(..$Struct::__INPUTS_END) else {
                    return false;
                };
                let mut poison = 0.0;
                $($( $crate::variables!(@finite $bcaus Real, self.$bname.$sf, du, $vrmod::$sf, h, poison); )*)*
                $( $crate::variables!(@finite $caus $kind, self.$name, du, $vrmod::$name, h, poison); )*
                let _ = (du, h);
                poison == 0.0
            }
        }
    };
    (
        $(#[$smeta:meta])* pub struct $Struct:ident;
        $(#[$mmeta:meta])* pub mod $vrmod:ident;
        $($rest:tt)*
    ) => {
        $crate::variables! {
            @munch [
                $(#[$smeta])* pub struct $Struct;
                $(#[$mmeta])* pub mod $vrmod;
            ] [] [] []
            $($rest)*
        }
    };
    (@count output Real, $n:ident) => { $n += 1; };
    (@count $caus:ident $kind:ident, $n:ident) => {};
    (@write output Real, $field:expr, $out:ident, $i:ident, $here:expr) => {
        if $here {
            $out[$i] = $field;
            $i += 1;
        }
    };
    (@write $caus:ident $kind:ident, $($rest:tt)*) => {};
    // The offset tables: a Real row (`@at Real kind`), a Real input (`@at input caus kind`,
    // a signal `@at input caus`).
    (@at Real Real, $at:ident, $vr:expr, $off:expr) => { $at[$vr as usize] = $off as u32; };
    (@at Real $kind:ident, $($rest:tt)*) => {};
    (@at input input Real, $at:ident, $vr:expr, $off:expr) => { $at[$vr as usize] = $off as u32; };
    (@at input input, $at:ident, $vr:expr, $off:expr) => { $at[$vr as usize] = $off as u32; };
    (@at input $caus:ident $($kind:ident)?, $($rest:tt)*) => {};
    (@finite input Real, $field:expr, $du:expr, $vr:expr, $h:expr, $poison:ident) => {
        $poison += ($field + $h * $du[$vr as usize]) * 0.0;
    };
    (@finite $caus:ident $kind:ident, $($rest:tt)*) => {};
    (@output output Real, $field:expr, $out:expr, $here:expr) => {
        if $here {
            $out.push($field);
        }
    };
    (@output $caus:ident $kind:ident, $($rest:tt)*) => {};
    (@advance input Real, $field:expr, $du:expr, $vr:expr, $h:expr) => {
        if let Some(d) = $du.get($vr as usize) {
            $field += $h * d;
        }
    };
    (@advance $caus:ident $kind:ident, $($rest:tt)*) => {};
    (@ty Real) => { f64 };
    (@ty Integer) => { i32 };
    (@ty Enumeration) => { i32 };
    (@ty Boolean) => { bool };
    (@kind Real) => { $crate::model::Kind::Real };
    (@kind Integer) => { $crate::model::Kind::Integer };
    (@kind Boolean) => { $crate::model::Kind::Boolean };
    (@kind Enumeration ($e:expr)) => { $crate::model::Kind::Enumeration($e) };
    (@caus parameter) => { $crate::model::Causality::Parameter };
    (@caus tunable) => { $crate::model::Causality::Parameter };
    (@caus calculated) => { $crate::model::Causality::CalculatedParameter };
    (@caus input) => { $crate::model::Causality::Input };
    (@caus output) => { $crate::model::Causality::Output };
    (@caus local) => { $crate::model::Causality::Local };
    (@var parameter $k:ident) => { $crate::model::Variability::Fixed };
    (@var tunable $k:ident) => { $crate::model::Variability::Tunable };
    (@var calculated $k:ident) => { $crate::model::Variability::Fixed };
    (@var input Real) => { $crate::model::Variability::Continuous };
    (@var input $k:ident) => { $crate::model::Variability::Discrete };
    (@var output Real) => { $crate::model::Variability::Continuous };
    (@var output $k:ident) => { $crate::model::Variability::Discrete };
    (@var local Real) => { $crate::model::Variability::Continuous };
    (@var local $k:ident) => { $crate::model::Variability::Discrete };
}

/// The continuous-time view of a component, for the monolithic reference
/// ([`crate::monolithic`]): the same physics as [`Model::do_step`], written as
/// `dx/dt = f(t, x, u)` so that a whole system can be assembled into one ODE.
///
/// States are read and written as a flat vector after [`Model::initialize`]; inputs are the
/// input variables in [`Model::vars`]; outputs come from [`Model::update_outputs`], which must
/// read the state written by [`Continuous::set_states`]. The defaults describe a component
/// without states (purely algebraic outputs).
pub trait Continuous: Model {
    /// Number of continuous states (after initialization).
    fn n_states(&self) -> usize {
        0
    }
    /// Copy the states into `x` (`x.len() == n_states()`).
    fn get_states(&self, _x: &mut [f64]) {}
    /// Overwrite the states from `x`.
    fn set_states(&mut self, _x: &[f64]) {}
    /// The state derivatives at time `t`, the current states and the current inputs.
    fn derivatives(&mut self, _t: f64, _dx: &mut [f64]) -> Result<(), ModelError> {
        Ok(())
    }
}
