//! The struts as a model driven by their inputs ([`DrivenSystem`]), the form the stiff variants
//! 4 and 5 are advanced in by [`Stepped`](super::super::stiff::Stepped): right-hand side and
//! Jacobian in one evaluation, `df/dt` from the input derivatives, the iteration matrix as two
//! circuit blocks.

use super::*;
use crate::physics::stiff::{DrivenSystem, InputSignals, blocks};
use crate::signals::Signals;

impl InputSignals for StrutInputs {
    #[inline]
    fn along(&self, rate: &Self, s: f64) -> Self {
        let (u, r) = (self.to_array(), rate.to_array());
        Signals::from_fn(|k| u[k] + s * r[k])
    }
    fn signals(&self) -> impl IntoIterator<Item = (&'static str, f64)> {
        Self::NAMES.iter().copied().zip(self.to_array())
    }
}

/// `z_l = 0.01 m, zdot_l = 0 m/s, ...`: every input with its unit, in the FMU's order.
impl std::fmt::Display for StrutInputs {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        for (k, (m, v)) in Self::META.iter().zip(self.to_array()).enumerate() {
            let sep = if k == 0 { "" } else { ", " };
            write!(f, "{sep}{} = {v} {}", m.name, m.unit)?;
        }
        Ok(())
    }
}

impl DrivenSystem for HydroStruts {
    type Inputs = StrutInputs;
    /// The struts integrate from their own sum of intervals: their validated results (the
    /// studies' CSVs) were computed so.
    const ADOPT_CALLER_TIME: bool = false;
    #[inline]
    fn n_states(&self) -> usize {
        self.state_len()
    }
    /// Autonomous: time enters through the inputs only.
    #[inline]
    fn rhs(&self, y: &[f64], u: &StrutInputs, dy: &mut [f64]) {
        self.rhs_total_into(0.0, y, u, dy)
    }
    /// One evaluation for both (measured: one right-hand side fewer per step).
    #[inline]
    fn rhs_and_jacobian(&self, y: &[f64], u: &StrutInputs, dy: &mut [f64], jac: &mut [f64]) {
        self.rhs_and_jacobian_into(y, u, dy, jac)
    }
    /// Analytic ([`HydroStruts::input_time_derivative`]); zero with the inputs held.
    #[inline]
    fn time_derivative(
        &self,
        y: &[f64],
        u: &StrutInputs,
        du: &StrutInputs,
        f: &[f64],
        dfdt: &mut [f64],
    ) -> u64 {
        self.input_time_derivative(y, u, du, f, dfdt);
        0
    }
    /// The two circuits' blocks ([`HydroStruts::circuits`]), each an LU on the stack.
    fn factor_structured(&self, g: f64, jac: &[f64], factor: &mut [f64]) -> Option<bool> {
        if let Some(b) = self.circuits::<5>() {
            Some(blocks::factor_blocks(&b, g, jac, factor))
        } else {
            let b = self.circuits::<3>()?;
            Some(blocks::factor_blocks(&b, g, jac, factor))
        }
    }
    fn solve_structured(&self, factor: &[f64], b: &mut [f64]) -> bool {
        if let Some(c) = self.circuits::<5>() {
            blocks::solve_blocks(&c, factor, b)
        } else if let Some(c) = self.circuits::<3>() {
            blocks::solve_blocks(&c, factor, b)
        } else {
            false
        }
    }
    /// The checks of [`HydroStruts::outputs`] (collapsed gas, emptied chamber, stroke).
    fn check_state(&self, t: f64, y: &[f64], u: &StrutInputs) -> PResult<()> {
        HydroStruts::check_state(self, y, u)
            .map_err(|e| PhysicsError(format!("t = {t} s, {u}: {e}")))
    }
}
