//! Tolerances and limits of the integrator ([`StiffOptions`]) and its work counts
//! ([`StiffStats`]).

use super::StiffMethod;
use crate::physics::error::{PResult, PhysicsError, require_positive};
use serde::{Deserialize, Serialize};

/// Tolerances and limits of the integrator.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StiffOptions {
    /// Relative tolerance (the FMI `tolerance`).
    pub rtol: f64,
    /// Nominal magnitude of each state: the absolute tolerance is
    /// `min(rtol, atol_cap) * nominal[i]`.
    pub nominal: Vec<f64>,
    /// Smallest admissible step size (s); below it the integration fails.
    pub h_min: f64,
    /// Largest number of internal steps (accepted and rejected) per call of `advance`.
    pub max_steps_per_advance: usize,
    /// Tableau.
    pub method: StiffMethod,
    /// Largest factor of `nominal[i]` in the absolute tolerance, so that a loose `rtol` does
    /// not also coarsen the resolution of small states: at rtol 1e-2 the damper's pressure
    /// `p_12` would otherwise be resolved to 1 % of its nominal (3.7 kPa), above the whole
    /// `p_12` amplitude of the low-frequency transmissibility runs. 1 (no cap) by default.
    pub atol_cap: f64,
}

impl StiffOptions {
    /// `rtol` with per-state nominal scales, ROS34PW2, `h_min = 1e-14 s`.
    pub fn new(rtol: f64, nominal: Vec<f64>) -> Self {
        StiffOptions {
            rtol,
            nominal,
            h_min: 1e-14,
            max_steps_per_advance: 100_000,
            method: StiffMethod::Ros34Pw2,
            atol_cap: 1.0,
        }
    }

    /// Check the options for a system of `n` states.
    pub fn validate(&self, n: usize) -> PResult<()> {
        require_positive("rtol", self.rtol)?;
        if self.rtol >= 1.0 {
            return Err(PhysicsError(format!("rtol = {}: must be < 1", self.rtol)));
        }
        if self.nominal.len() != n {
            return Err(PhysicsError(format!(
                "nominal: {} scales given for {n} states",
                self.nominal.len()
            )));
        }
        for (i, &s) in self.nominal.iter().enumerate() {
            require_positive(&format!("nominal[{i}]"), s)?;
        }
        require_positive("h_min", self.h_min)?;
        require_positive("atol_cap", self.atol_cap)?;
        if self.max_steps_per_advance == 0 {
            return Err(PhysicsError(
                "max_steps_per_advance = 0: must be >= 1".into(),
            ));
        }
        Ok(())
    }
}

/// Work counts since the start (statistics only: they never influence the integration).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct StiffStats {
    /// Accepted steps.
    pub steps: u64,
    /// Rejected steps.
    pub rejected: u64,
    /// Right-hand side evaluations (stages and time derivatives).
    pub rhs: u64,
    /// Jacobian evaluations.
    pub jacobians: u64,
    /// LU factorizations.
    pub lus: u64,
}
