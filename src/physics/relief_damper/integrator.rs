//! [`HigherOrderDamper`]: the model with its stiff integrator, advanced by communication
//! steps ([`Stepped`]: inputs over the step, undo on error, save and restore).

use super::super::damper::DamperOutputs;
use super::super::error::PResult;
use super::super::stiff::{Stepped, StiffOptions};
use super::*;

/// The higher-order damper with its stiff integrator, advanced by communication steps with
/// `z(t') = z + dz/dt (t' - t)`, `zdot(t') = zdot + dzdot/dt (t' - t)` over each
/// ([`Stepped::advance`]).
pub type HigherOrderDamper = Stepped<ReliefDamperModel, N_STATES>;

impl HigherOrderDamper {
    /// At static equilibrium at time `t_0`, integrated with relative tolerance `rtol` by
    /// [`DEFAULT_METHOD`].
    pub fn new(params: ReliefDamperParams, t_0: f64, rtol: f64) -> PResult<Self> {
        let model = ReliefDamperModel::new(params)?;
        let y_0 = model.equilibrium_state();
        let options = StiffOptions {
            method: DEFAULT_METHOD,
            atol_cap: ATOL_CAP,
            ..StiffOptions::new(rtol, model.nominal_scales())
        };
        Stepped::start(model, t_0, &y_0, DamperInputs::default(), options)
    }

    /// Relative tolerance of the integrator.
    pub fn rtol(&self) -> f64 {
        self.options().rtol
    }

    /// Outputs at the current time.
    pub fn outputs(&self) -> DamperOutputs {
        self.model().outputs(self.y())
    }
}
