//! The instance core both FMI layers share: [`src/fmi2`](crate::fmi2) and
//! [`src/fmi3`](crate::fmi3) are thin C-ABI skins over it (argument types, function names,
//! what only one version has), and neither copies the other.
//!
//! - [`instance`]: the [`Model`](crate::Model) wrapper, the Co-Simulation state machine
//!   (one shape for both versions: [`MachineState`] and the masks of the functions), lazy
//!   outputs, output and input derivatives, FMU-state snapshots and their handles.
//! - [`state`]: the serialized form of a snapshot (format version, GUID, checksum).
//! - [`calls`]: the C-side bodies: `catch_unwind` at every entry point (a panic becomes an
//!   error status with the panic message in the log, and the instance goes to the Error
//!   state), pointer and slice checks, the registry of live instances, and the functions
//!   whose C signatures agree between the versions up to type names.
//! - [`log`]: the environment's logger in either version's form; log categories; messages
//!   are passed as data (never as a format string) with long numbers compacted.
//!
//! Statuses are the `c_int` values `fmi2Status` and `fmi3Status` share.

pub(crate) mod calls;
pub(crate) mod instance;
pub mod log;
pub(crate) mod state;

pub use instance::{Instance, MachineState};

// The skins check that their status values are these (`fmi2::api`, `fmi3::api`): the core
// names no type or constant of either version.

/// Why a call failed; logged by the caller with the right status.
pub(crate) type CallResult<T> = Result<T, String>;

/// `fmi2OK`, `fmi3OK`.
pub(crate) const OK: i32 = 0;
/// `fmi2Warning`, `fmi3Warning`.
pub(crate) const WARNING: i32 = 1;
/// `fmi2Discard`, `fmi3Discard`.
pub(crate) const DISCARD: i32 = 2;
/// `fmi2Error`, `fmi3Error`.
pub(crate) const ERROR: i32 = 3;

/// The table index of the independent variable `time` where a version makes it a variable
/// (FMI 3.0): the one after the variable table, `vars.len()`, the last in `ModelVariables`.
/// The core answers it (`Instance::time_vr`) for the getters; the skin numbers it.
pub fn time_index(vars: &[crate::model::Var]) -> u32 {
    vars.len() as u32
}

/// What the core needs to know of the FMI version an instance was created by.
pub(crate) struct Flavor {
    /// How the version names each [`MachineState`] in messages (by its index).
    pub state_names: [&'static str; 7],
    /// Whether the independent variable `time` is a variable (FMI 3.0: value reference
    /// `vars().len()`, read-only).
    pub time_variable: bool,
    /// The messages sent whatever `loggingOn` and the enabled categories say (given the
    /// status of the message). FMI 2.0: a function that returns `fmi2Warning` or `fmi2Error`
    /// has called the logger "and it is expected that this function has shown the prepared
    /// information message to the user" (section 2.1.3), so warnings and errors always go
    /// out and the master filters them; only `fmi2OK` and `fmi2Discard` messages follow the
    /// debug logging switches. FMI 3.0 (section 2.3.1): with `loggingOn == fmi3False` "any
    /// logging is disabled and the logMessage callback function is not called by the FMU",
    /// and "only messages are provided ... that have a category according to a call to
    /// fmi3SetDebugLogging": nothing goes out unless its category is enabled.
    pub always_logged: fn(i32) -> bool,
}
