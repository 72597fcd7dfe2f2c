//! # suspension
//!
//! The vehicle-suspension components of H. Su, *An Investigation of Vibration Isolation
//! Systems Using Active, Semi-active and Tunable Passive Mechanisms with Applications to
//! Vehicle Suspensions*, PhD thesis, Concordia University, 1990, as FMI 2.0 and FMI 3.0
//! Co-Simulation units.
//!
//! The crate is layered so that each layer only looks down:
//!
//! 1. [`physics`]: the thesis equations as pure functions and small structs.
//! 2. [`components`]: each component implements [`model::Model`]: its variable table
//!    (declared once with [`variables!`]) and how it steps.
//! 3. [`fmu_core`]: the generic instance core over the trait (state machine, FMU states,
//!    panic safety, logging), with two thin C-ABI skins: [`fmi2`] (FMI 2.0 Co-Simulation)
//!    and [`fmi3`] (FMI 3.0 Co-Simulation); [`description`] writes `modelDescription.xml`
//!    and the HTML documentation from the same variable table.
//! 4. `fmus/*`, `fmus3/*`: one crate per FMU and version, each a single [`export_fmi2!`] or
//!    [`export_fmi3!`] line.

pub mod components;
pub mod description;
pub mod fmi2;
pub mod fmi3;
pub mod fmu_core;
pub mod model;
pub mod monolithic;
pub mod params;
pub mod physics;
pub mod signals;

pub use model::{Context, Model, ModelError, ModelInfo};
