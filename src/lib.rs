//! # suspension
//!
//! The vehicle-suspension components of H. Su, *An Investigation of Vibration Isolation
//! Systems Using Active, Semi-active and Tunable Passive Mechanisms with Applications to
//! Vehicle Suspensions*, PhD thesis, Concordia University, 1990, as FMI 2.0 Co-Simulation
//! units.
//!
//! The crate is layered so that each layer only looks down:
//!
//! 1. [`physics`]: the thesis equations as pure functions and small structs.
//! 2. [`components`]: each component implements [`model::Model`]: its variable table
//!    (declared once with [`variables!`]) and how it steps.
//! 3. [`fmi2`]: one generic FMI 2.0 Co-Simulation layer over the trait;
//!    [`description`] writes `modelDescription.xml` and the HTML documentation from the
//!    same variable table.
//! 4. `fmus/*`: one crate per FMU, each a single [`export_fmi2!`] line.

pub mod components;
pub mod description;
pub mod fmi2;
pub mod model;
pub mod params;
pub mod monolithic;
pub mod physics;

pub use model::{Context, Model, ModelError, ModelInfo};
