//! The four rigid bodies of the thesis as co-simulation components, over
//! [`crate::physics::bodies`]: [`SdofBody`], [`QuarterCarBody`], [`PitchPlaneBody`],
//! [`RollPlaneBody`].
//!
//! Each integrates its rigid-body states exactly over the communication step (the element
//! forces follow their input derivatives, `fmi2SetRealInputDerivatives`), takes the element
//! forces as inputs and outputs the motions the elements need. Motions are measured from static
//! equilibrium, vertical up positive; element forces are dynamic, positive in tension.
//!
//! All equations are linear without offset, so the time derivative of every output is the same
//! output map applied to the state derivative and the input rates: that is how
//! `output_derivative` is exact for every output (position -> velocity -> acceleration -> jerk).
//! The physics structs are serialized with the FMU state, cached matrix exponential included
//! (about 1-5 KB): a deserialized state is then the saved one bit for bit, including the
//! discretization a step reuses for a step size within a few ulps of the cached one.

mod pitch_plane;
mod quarter_car;
mod roll_plane;
mod sdof;

pub use pitch_plane::{PitchPlaneBody, PitchPlaneBodyVars};
pub use quarter_car::{QuarterCarBody, QuarterCarBodyVars};
pub use roll_plane::{RollPlaneBody, RollPlaneBodyVars};
pub use sdof::{SdofBody, SdofBodyVars};

use serde::{Deserialize, Serialize};

use crate::model::{Causality, Value, VarStore};

/// `$T { f: v.f + s * du(vr::f), .. }`: the inputs at `t + s` when they follow the rates `du`.
macro_rules! inputs_at {
    ($T:ident, $v:expr, $du:expr, $s:expr; $($f:ident),*) => {
        $T { $($f: $v.$f + $s * $du(vr::$f)),* }
    };
}

/// `$T { f: v.f, .. }`: the inputs now.
macro_rules! inputs_now {
    ($T:ident, $v:expr; $($f:ident),*) => {
        $T { $($f: $v.$f),* }
    };
}

/// `$T { f: du(vr::f), .. }`: the input rates over the step.
macro_rules! input_rates {
    ($T:ident, $du:expr; $($f:ident),*) => {
        $T { $($f: $du(vr::$f)),* }
    };
}

/// Copy the named output fields of the physics output struct into the variables.
macro_rules! store_outputs {
    ($v:expr, $o:expr; $($f:ident),*) => {
        $( $v.$f = $o.$f; )*
    };
}

pub(crate) use {input_rates, inputs_at, inputs_now, store_outputs};

/// The inputs at which the outputs stored in a body's variables were computed: `holds(u)`
/// means the stored outputs are those of the current state at inputs `u`.
///
/// A flag beside always-initialized inputs rather than an `Option`: the payload of `None` is
/// uninitialized memory, and the optimized derived comparison of two `Option`s reads it
/// before the discriminant (valgrind: "conditional jump depends on uninitialised value").
#[derive(Debug, Clone, Copy, Default, Serialize, Deserialize)]
pub(crate) struct OutputsAt<I> {
    valid: bool,
    inputs: I,
}

impl<I: Copy + Default + PartialEq> OutputsAt<I> {
    #[inline]
    pub(crate) fn holds(&self, inputs: &I) -> bool {
        self.valid && self.inputs == *inputs
    }
    #[inline]
    pub(crate) fn set(&mut self, inputs: I) {
        *self = OutputsAt {
            valid: true,
            inputs,
        };
    }
    #[inline]
    pub(crate) fn clear(&mut self) {
        *self = OutputsAt::default();
    }
}

/// The value of output `vr` in the variables `derivative`, into which the outputs of the state
/// derivative and input rates were stored; `None` for anything but a Real output.
fn output_value<V: VarStore>(derivative: &V, vr: u32) -> Option<f64> {
    match (V::vars().get(vr as usize)?.causality, derivative.get(vr)?) {
        (Causality::Output, Value::Real(x)) => Some(x),
        _ => None,
    }
}

/// The input-rate lookup of `Model::output_derivative`.
fn rate_of(du: &[f64]) -> impl Fn(u32) -> f64 + '_ {
    |k| du.get(k as usize).copied().unwrap_or(0.0)
}

#[cfg(test)]
pub(crate) mod test_support {
    use crate::model::{Context, Model, Value, VarStore};

    /// Set Real variable `vr` of `m`.
    pub fn set<M: Model>(m: &mut M, vr: u32, x: f64) {
        assert!(m.vars_mut().set(vr, Value::Real(x)));
    }

    /// Real variable `vr` of `m`.
    pub fn get<M: Model>(m: &M, vr: u32) -> f64 {
        match m.vars().get(vr) {
            Some(Value::Real(x)) => x,
            other => panic!("vr {vr}: {other:?}"),
        }
    }

    /// Initialize as the FMI layer does at `fmi2ExitInitializationMode`.
    pub fn init<M: Model>(m: &mut M) -> Result<(), String> {
        let mut log = |_: crate::model::Severity, _: &str| {};
        let mut ctx = Context::new(0.0, 0.0, 1e-6, &[], &mut log);
        m.initialize(&mut ctx).map_err(|e| e.0)?;
        m.update_outputs(0.0).unwrap();
        Ok(())
    }

    /// One `fmi2DoStep` as the FMI layer does it: step with the input rates `du` (by value
    /// reference), move the inputs along their rates to `t + h`, recompute the outputs.
    pub fn step<M: Model>(m: &mut M, t: f64, h: f64, du: &[f64]) -> Result<(), String> {
        let mut log = |_: crate::model::Severity, _: &str| {};
        let mut ctx = Context::new(t, h, 1e-6, du, &mut log);
        m.do_step(&mut ctx).map_err(|e| e.0)?;
        for (k, &d) in du.iter().enumerate() {
            if d != 0.0 {
                let u = get(m, k as u32);
                set(m, k as u32, u + h * d);
            }
        }
        m.update_outputs(t + h).unwrap();
        Ok(())
    }

    /// A vector of input rates for `M`, zero but for the given `(vr, rate)` pairs.
    pub fn rates<M: Model>(pairs: &[(u32, f64)]) -> Vec<f64> {
        let mut du = vec![0.0; M::Vars::vars().len()];
        for &(k, d) in pairs {
            du[k as usize] = d;
        }
        du
    }

    /// Check `output_derivative` of every Real output against a central difference of two
    /// steps of length `dt` forward and backward in time from a copy of `m` at time `t`
    /// (backward by stepping a copy from `t - dt`, given as `before`).
    pub fn check_output_derivatives<M: Model>(before: &M, t: f64, dt: f64, du: &[f64], rel: f64) {
        let mut now = before.clone();
        step(&mut now, t - dt, dt, du).unwrap();
        let mut after = now.clone();
        step(&mut after, t, dt, du).unwrap();
        for var in M::Vars::vars() {
            if var.causality != crate::model::Causality::Output {
                continue;
            }
            let exact = now.output_derivative(var.vr, 1, du).expect(var.name);
            let central = (get(&after, var.vr) - get(before, var.vr)) / (2.0 * dt);
            let scale = exact.abs().max(central.abs()).max(1e-9);
            assert!(
                (exact - central).abs() <= rel * scale,
                "{}: output_derivative {exact} vs central difference {central}",
                var.name
            );
        }
    }
}
