//! `cosim`: the bundled co-simulation master.
//!
//! A tour of the crate:
//! - [`Fmu`] opens a `.fmu` of FMI 2.0 or 3.0 (with the `fmi` crate) and
//!   [`Fmu::instantiate`]s [`Slave`]s: a thin, safe owner of one Co-Simulation instance of
//!   either version that calls every FMI function through the raw binding, including
//!   `fmi2SetRealInputDerivatives` and `fmi2GetRealOutputDerivatives`, which `fmi` 0.8
//!   lacks ([`slave`] says why, and what differs between the versions).
//! - [`ModelInfo`] is what the master knows about an FMU's variables and capabilities:
//!   every FMI 3.0 type and array, each variable with its exact [`model::Type`]
//!   (`docs/master.md` lists what the master does with each, per version).
//! - [`InputTable`] is a CSV of inputs over time, linearly interpolated.
//! - [`Recorder`] collects chosen variables of any number of components at communication
//!   points into memory and writes them as CSV (`time`, then `<instance>.<name>`).
//! - One stepping engine (`engine.rs`: inputs from connections and input tables, Jacobi /
//!   Gauss-Seidel, extrapolation, multi-rate, algebraic loops, iterative coupling,
//!   recording) runs both kinds of run:
//!   - [`Simulation`] steps a list of components with an input table and a recorder;
//!     [`run_single`] is the one-FMU run behind `cosim run`;
//!   - [`System`] ([`system`]) is a coupled system read from JSON and validated;
//!     [`System::run`] ([`coupled`]) co-simulates it with fresh instances each time.
//! - [`Study`] ([`study`]) runs many simulations of a system in parallel (frequency
//!   sweeps, shock sweeps, parameter grids) and reduces each to numbers, one analysis type
//!   per file behind one trait; [`plot`] draws plain series and cells as PNG.
//! - [`logger`] captures each instance's FMU messages, so that a failure is reported with
//!   the failing component's log.

pub mod coupled;
pub mod csv_out;
mod engine;
pub mod fmu_dir;
pub mod font_path;
pub mod input;
pub mod logger;
pub mod model;
pub mod plot;
pub mod recorder;
pub mod run;
pub mod slave;
pub mod spectrum;
pub mod ssp;
pub mod study;
pub mod system;

pub use coupled::{InstancePool, RunOptions, Stats};
pub use input::InputTable;
pub use model::{FmiVersion, Kind, ModelInfo, Variable};
pub use recorder::Recorder;
pub use run::{Finished, RunConfig, Simulation, run_single};
pub use slave::{Fmu, FmuState, Slave, fmi_version};
pub use study::{Study, StudyResult};
pub use system::{System, SystemFile};

use fmi::fmi2::binding as b;
use fmi::fmi3::binding as b3;

/// An FMI status returned by a function.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    Ok,
    Warning,
    Discard,
    Error,
    Fatal,
    Pending,
}

impl Status {
    pub(crate) fn from_fmi2(s: b::fmi2Status) -> Status {
        match s {
            b::fmi2Status_fmi2OK => Status::Ok,
            b::fmi2Status_fmi2Warning => Status::Warning,
            b::fmi2Status_fmi2Discard => Status::Discard,
            b::fmi2Status_fmi2Error => Status::Error,
            b::fmi2Status_fmi2Pending => Status::Pending,
            _ => Status::Fatal,
        }
    }

    pub(crate) fn from_fmi3(s: b3::fmi3Status) -> Status {
        match s {
            b3::fmi3Status_fmi3OK => Status::Ok,
            b3::fmi3Status_fmi3Warning => Status::Warning,
            b3::fmi3Status_fmi3Discard => Status::Discard,
            b3::fmi3Status_fmi3Error => Status::Error,
            _ => Status::Fatal,
        }
    }
}

/// A failure, always naming the component (instance) it happened in.
#[derive(Debug, Clone)]
pub struct Error {
    /// Instance name (or the FMU path, before instantiation).
    pub component: String,
    /// The FMI function or master operation that failed.
    pub function: String,
    /// The FMI status, when the FMU returned one.
    pub status: Option<Status>,
    /// Simulation time, when known.
    pub time: Option<f64>,
    pub message: String,
    /// The component's captured FMU log.
    pub log: Vec<String>,
    /// Set when the FMU asked to end the simulation (not a failure): its last successful
    /// time, where the engine ends the run normally ([`Ended`]).
    pub end: Option<f64>,
}

/// A run that a component ended before the stop time by asking to terminate (FMI 2.0
/// `fmi2Terminated`, 3.0 `terminateSimulation`): which one, and the time of the last row.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Ended {
    pub component: String,
    pub time: f64,
}

impl std::fmt::Display for Ended {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "component \"{}\" ended the simulation at t = {} (the FMU asked to terminate)",
            self.component, self.time
        )
    }
}

impl Error {
    pub fn new(
        component: impl Into<String>,
        function: impl Into<String>,
        message: impl Into<String>,
    ) -> Error {
        Error {
            component: component.into(),
            function: function.into(),
            status: None,
            time: None,
            message: message.into(),
            log: Vec::new(),
            end: None,
        }
    }

    /// The same error, at simulation time `t` (kept if already set).
    pub fn at(mut self, t: f64) -> Error {
        self.time.get_or_insert(t);
        self
    }
}

impl std::fmt::Display for Error {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "component \"{}\": {}", self.component, self.function)?;
        if let Some(s) = self.status {
            write!(f, " returned {s:?}")?;
        }
        if let Some(t) = self.time {
            write!(f, " at t = {t}")?;
        }
        if !self.message.is_empty() {
            write!(f, ": {}", self.message)?;
        }
        if !self.log.is_empty() {
            write!(f, "\nFMU log of \"{}\":", self.component)?;
            for line in &self.log {
                write!(f, "\n  {line}")?;
            }
        }
        Ok(())
    }
}

impl std::error::Error for Error {}
