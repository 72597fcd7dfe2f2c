//! The one error type of the physics layer.
//!
//! Physics functions never panic on bad input and never return NaN: they return a
//! `PhysicsError` whose message names the variable (thesis symbol), its value and the
//! reason, so the FMI layer can log it verbatim and return `fmi2Error`.

use std::fmt;

/// A physically impossible parameter, input or state, described for a person.
#[derive(Debug, Clone, PartialEq)]
pub struct PhysicsError(pub String);

impl PhysicsError {
    /// `PhysicsError::new(format!("k_t = {k_t} N/m: must be positive"))`
    pub fn new(msg: impl Into<String>) -> Self {
        PhysicsError(msg.into())
    }
}

impl fmt::Display for PhysicsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for PhysicsError {}

/// Result alias of the physics layer.
pub type PResult<T> = Result<T, PhysicsError>;

// The checks below run on every step of every model: the test is inlined, the message is
// built out of line (`#[cold]`), so the formatting machinery stays out of the hot paths.

/// The error `"{name} = {value}: {what}"`, built out of line.
#[cold]
#[inline(never)]
fn invalid(name: &str, value: f64, what: &str) -> PResult<()> {
    Err(PhysicsError(format!("{name} = {value}: {what}")))
}

/// `Ok(())` if `value` is finite and > 0, else an error naming `name`.
#[inline]
pub fn require_positive(name: &str, value: f64) -> PResult<()> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        invalid(name, value, "must be a finite positive number")
    }
}

/// `Ok(())` if `value` is finite and >= 0, else an error naming `name`.
#[inline]
pub fn require_non_negative(name: &str, value: f64) -> PResult<()> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        invalid(name, value, "must be a finite non-negative number")
    }
}

/// `Ok(())` if `value` is finite, else an error naming `name`.
#[inline]
pub fn require_finite(name: &str, value: f64) -> PResult<()> {
    if value.is_finite() {
        Ok(())
    } else {
        invalid(name, value, "must be finite")
    }
}
