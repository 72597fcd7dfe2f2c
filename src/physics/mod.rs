//! The physics of the thesis as plain Rust: pure functions and small structs, unit-tested
//! against the thesis equations, with no FFI in sight. The components, the FMUs, the
//! bundled master and its monolithic reference all call these same functions.

pub mod actuator;
pub mod bodies;
pub mod damper;
pub mod elements;
pub mod error;
pub mod hydropneumatic;
pub mod linearization;
pub mod relief_damper;
pub mod road;
pub mod stiff;
pub mod tire;
