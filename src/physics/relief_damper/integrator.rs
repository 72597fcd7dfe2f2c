//! [`HigherOrderDamper`]: the model with its stiff integrator, advanced by communication
//! steps, with save and restore.

use super::super::error::{PResult, PhysicsError, require_positive};
use super::super::stiff::{
    FixedStiffIntegrator, IntegratorState, StiffOptions, StiffStats, StiffSystem,
};
use super::*;
use serde::{Deserialize, Serialize};

/// Saved state of a [`HigherOrderDamper`] (serializable, restores bit-exactly).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HigherOrderDamperState {
    /// Integrator state (time, states, step size, start derivative).
    pub integrator: IntegratorState,
    /// Inputs of the last interval.
    pub inputs: DamperInputs,
}

/// The higher-order damper with its stiff integrator, advanced by communication steps.
#[derive(Clone)]
pub struct HigherOrderDamper {
    integrator: FixedStiffIntegrator<ReliefDamperModel, N_STATES>,
}

impl HigherOrderDamper {
    /// At static equilibrium at time `t_0`, integrated with relative tolerance `rtol`.
    pub fn new(params: ReliefDamperParams, t_0: f64, rtol: f64) -> PResult<Self> {
        let model = ReliefDamperModel::new(params)?;
        let y_0 = model.equilibrium_state();
        let options = StiffOptions {
            method: DEFAULT_METHOD,
            ..StiffOptions::new(rtol, model.nominal_scales())
        };
        let mut integrator = FixedStiffIntegrator::new(model, t_0, &y_0, options)?;
        integrator.system_mut().set_inputs(DamperInputs {
            t_0,
            ..Default::default()
        })?;
        Ok(HigherOrderDamper { integrator })
    }

    /// Advance from `t` (must be the current time) by `h`, with `z(t') = z_0 + z_der (t'-t)`
    /// and `zdot(t') = zdot_0 + zdot_der (t'-t)` over the step. Transactional: on error the
    /// damper is unchanged (same state, same inputs), so the caller can continue or retry.
    pub fn advance(
        &mut self,
        t: f64,
        h: f64,
        z_0: f64,
        z_der: f64,
        zdot_0: f64,
        zdot_der: f64,
    ) -> PResult<()> {
        let now = self.integrator.t();
        // A master computes communication points as t_0 + k h, the integrator sums its
        // intervals: the two differ by rounding (~1e-11 s after 1e5 steps). Within 1e-9
        // (the FMI layer's tolerance for currentCommunicationPoint) the integrator adopts
        // the master's time; beyond, the call is an error.
        if !((t - now).abs() <= 1e-9 * now.abs().max(h.abs()).max(1.0)) {
            return Err(PhysicsError(format!(
                "t = {t} s: the damper is at t = {now} s"
            )));
        }
        let clock = now;
        self.integrator.sync_time(t);
        let now = t;
        require_positive("h (communication step)", h)?;
        let before = *self.integrator.system().inputs();
        self.integrator.system_mut().set_inputs(DamperInputs {
            t_0: now,
            z: z_0,
            z_der,
            zdot: zdot_0,
            zdot_der,
        })?;
        let result = self
            .integrator
            .system()
            .check_state(now, self.integrator.y())
            .and_then(|()| self.integrator.advance(now + h));
        if result.is_err() {
            // Transactional: the integrator keeps its state on error; put the inputs and
            // the clock back.
            self.integrator.system_mut().inputs = before;
            self.integrator.sync_time(clock);
        }
        result
    }

    /// Relative tolerance of the integrator.
    pub fn rtol(&self) -> f64 {
        self.integrator.options().rtol
    }

    /// Outputs at the current time.
    pub fn outputs(&self) -> ReliefDamperOutputs {
        self.integrator.system().outputs(self.integrator.y())
    }

    /// Current time (s).
    pub fn t(&self) -> f64 {
        self.integrator.t()
    }

    /// Current state vector (see the state indices).
    pub fn y(&self) -> &[f64] {
        self.integrator.y()
    }

    /// The model (parameters, equilibrium, inputs).
    pub fn model(&self) -> &ReliefDamperModel {
        self.integrator.system()
    }

    /// Accepted internal steps so far.
    pub fn n_steps(&self) -> u64 {
        self.integrator.stats().steps
    }

    /// Work counts of the integrator so far (steps, right-hand sides, Jacobians, LUs).
    pub fn stats(&self) -> StiffStats {
        self.integrator.stats()
    }

    /// Snapshot for FMI get/set FMU state.
    pub fn save(&self) -> HigherOrderDamperState {
        HigherOrderDamperState {
            integrator: self.integrator.state(),
            inputs: *self.integrator.system().inputs(),
        }
    }

    /// Restore a snapshot from [`Self::save`] (same parameters).
    pub fn restore(&mut self, state: &HigherOrderDamperState) -> PResult<()> {
        self.integrator.system_mut().set_inputs(state.inputs)?;
        self.integrator.set_state(&state.integrator)
    }
}
