//! Reading and writing variables: the checks of every get and set call (the variable
//! exists, may be set in this state, takes this value), the per-step paths of the Real
//! getters and setters, input derivatives and output derivatives.

use super::*;

impl<M: Model> Instance<M> {
    pub(crate) fn var(&self, vr: u32, function: &str) -> CallResult<&'static crate::model::Var> {
        self.vars
            .get(vr as usize)
            .ok_or_else(|| format!("{function}: unknown value reference {vr}"))
    }

    pub(crate) fn get(&mut self, vr: u32, function: &str) -> CallResult<Value> {
        self.var(vr, function)?;
        self.ensure_outputs()?;
        self.model
            .vars()
            .get(vr)
            .ok_or_else(|| format!("{function}: unknown value reference {vr}"))
    }

    /// The per-step path of `fmi2GetReal` and `fmi3GetFloat64`: the Real variables at table
    /// indices `vrs[k] - offset` (the version's numbering: 0 in FMI 2.0, 1 in FMI 3.0) into
    /// `out`, when the outputs are up to date and every value is a finite Real; `false`
    /// otherwise, and the caller answers by the general path ([`Self::get_reals`]), which
    /// updates the outputs or names the reason. One pass, one test at the end: the
    /// finiteness of every value is accumulated without a branch per value, as the sum of
    /// `x * 0` (zero for every finite `x`, NaN once one is infinite or NaN).
    #[inline(always)]
    pub(crate) fn try_get_reals(&self, vrs: &[u32], out: &mut [f64], offset: u32) -> bool {
        if self.outputs_dirty {
            return false;
        }
        let vars = self.model.vars();
        let mut poison = 0.0;
        for (&r, o) in vrs.iter().zip(out.iter_mut()) {
            let Some(x) = vars.real_row(r.wrapping_sub(offset)) else {
                return false;
            };
            poison += x * 0.0;
            *o = x;
        }
        poison == 0.0
    }

    /// The per-step path of `fmi2SetReal` and `fmi3SetFloat64` (value references numbered as
    /// in [`Self::try_get_reals`]): when every value is a finite number for a Real input, which
    /// [`Self::check_set`] accepts in every state the mask lets through (FMI 2.0, Table 3),
    /// store them all and return `true`; otherwise change nothing and return `false`, and the
    /// caller answers by the general path ([`Self::set_reals`]: parameters, the reasons).
    #[inline(always)]
    pub(crate) fn try_set_reals(&mut self, vrs: &[u32], vals: &[f64], offset: u32) -> bool {
        if vrs.is_empty() {
            return true; // nothing to set (the callers have returned already: folded away)
        }
        let vars = self.model.vars_mut();
        let mut ok = vrs.len() == vals.len();
        for (&r, &x) in vrs.iter().zip(vals) {
            ok &= x.is_finite() & vars.real_input_mut(r.wrapping_sub(offset)).is_some();
        }
        if !ok {
            return false;
        }
        // `store` of an input, in place. A new value starts a new extrapolation: its
        // derivative is cleared, unless every derivative is +0.0 already (inputs held).
        if self.input_der_bits {
            // A slice borrowed apart from the model: its address stays in a register (the
            // vector's, a field beside the inputs, was reloaded after every store).
            let der = self.input_der.as_mut_slice();
            for (&r, &x) in vrs.iter().zip(vals) {
                let i = r.wrapping_sub(offset);
                if let Some(u) = vars.real_input_mut(i) {
                    *u = x;
                }
                if let Some(d) = der.get_mut(i as usize) {
                    *d = 0.0;
                }
            }
        } else {
            for (&r, &x) in vrs.iter().zip(vals) {
                if let Some(u) = vars.real_input_mut(r.wrapping_sub(offset)) {
                    *u = x;
                }
            }
        }
        self.outputs_dirty = true;
        true
    }

    /// `fmi2GetReal`, `fmi3GetFloat64`: the Real variables `vrs` into `out` (as long).
    /// `time`: the value reference of the independent variable, if the version has one.
    /// Out of line: the per-step path is [`Self::try_get_reals`].
    #[inline(never)]
    pub(crate) fn get_reals(
        &mut self,
        vrs: &[u32],
        out: &mut [f64],
        f: &str,
        time: Option<u32>,
    ) -> CallResult<()> {
        // The outputs are brought up to date once, where the per-value path below would
        // first do it (after checking the first value reference; later calls are no-ops).
        if let Some(&first) = vrs.first() {
            if Some(first) != time {
                self.var(first, f)?;
            }
            self.ensure_outputs()?;
        }
        for (&r, o) in vrs.iter().zip(out.iter_mut()) {
            if let Some(x) = self.model.vars().real(r)
                && x.is_finite()
            {
                *o = x;
                continue;
            }
            if Some(r) == time {
                *o = self.time;
                continue;
            }
            // Not a finite Real: the reason, by the general path.
            match self.get(r, f)? {
                Value::Real(x) if x.is_finite() => *o = x,
                Value::Real(x) => {
                    let name = self.var(r, f)?.name;
                    return Err(format!("{f}: {name} = {x} is not finite (model failure)"));
                }
                _ => {
                    let v = self.var(r, f)?;
                    return Err(format!("{f}: {} has type {:?}", v.name, v.kind));
                }
            }
        }
        Ok(())
    }

    /// `fmi2SetReal`, `fmi3SetFloat64`: every value checked first (a rejected call changes
    /// nothing), with a short path for the per-step case: a finite value of a Real input,
    /// which [`Self::check_set`] accepts in every state the mask lets through (FMI 2.0,
    /// Table 3). `time` as in [`Self::get_reals`]: it cannot be set. Out of line: the
    /// per-step path is [`Self::try_set_reals`].
    #[inline(never)]
    pub(crate) fn set_reals(
        &mut self,
        vrs: &[u32],
        vals: &[f64],
        f: &str,
        time: Option<u32>,
    ) -> CallResult<()> {
        for (&r, &x) in vrs.iter().zip(vals) {
            if !(x.is_finite() && self.model.vars_mut().real_input_mut(r).is_some()) {
                if Some(r) == time {
                    return Err(Self::time_not_settable(r, f));
                }
                self.check_set(r, Value::Real(x), f)?;
            }
        }
        for (&r, &x) in vrs.iter().zip(vals) {
            if let Some(u) = self.model.vars_mut().real_input_mut(r) {
                // `store` of an input, in place.
                *u = x;
                self.input_der[r as usize] = 0.0;
                self.outputs_dirty = true;
            } else {
                let var = self.var(r, f)?;
                self.store(var, Value::Real(x), f)?;
            }
        }
        Ok(())
    }

    #[cold]
    pub(crate) fn time_not_settable(r: u32, f: &str) -> String {
        format!("{f}: time (value reference {r}) is the independent variable; it cannot be set")
    }

    /// Everything a set function must reject, checked without changing anything: the
    /// variable exists, may be set in this state (FMI 2.0, section 4.2.4 and Table 3), and
    /// takes this value (type, finite Real, Enumeration item). Returns the variable for
    /// [`Self::store`].
    pub(crate) fn check_set(
        &self,
        vr: u32,
        value: Value,
        function: &str,
    ) -> CallResult<&'static crate::model::Var> {
        let var = self.var(vr, function)?;
        let settable = match (var.causality, self.state) {
            (
                Causality::Parameter,
                MachineState::Instantiated | MachineState::InitializationMode,
            ) => true,
            (Causality::Parameter, MachineState::StepComplete) => {
                var.variability == Variability::Tunable
            }
            (Causality::Input, _) => true,
            _ => false,
        };
        let valid = match (var.kind, value) {
            (Kind::Real, Value::Real(x)) => x.is_finite() && Self::within_bounds(var, x),
            (Kind::Enumeration(e), Value::Integer(i)) => i >= 1 && i as usize <= e.items.len(),
            (Kind::Integer, Value::Integer(i)) => Self::within_bounds(var, f64::from(i)),
            (Kind::Boolean, Value::Boolean(_)) => true,
            _ => false,
        };
        if settable && valid {
            Ok(var)
        } else {
            Err(self.set_error(var, value, settable, function))
        }
    }

    /// A parameter's value lies within the `min`/`max` its model description declares (the
    /// bounds of the physics, FMI 2.0 section 2.2.7: inclusive). The layer refuses a value
    /// outside them at the set call, so that what a master's GUI and a checker read from the
    /// model description is what the FMU accepts; the physics' own checks at initialization
    /// (relations between parameters, the bounds again for the physics used on its own)
    /// then name the reason of what remains. Inputs carry no bounds.
    fn within_bounds(var: &crate::model::Var, x: f64) -> bool {
        var.causality != Causality::Parameter
            || (var.min.is_none_or(|m| x >= m) && var.max.is_none_or(|m| x <= m))
    }

    /// The reason [`Self::check_set`] refused (out of line: the per-step path never builds it).
    #[cold]
    #[inline(never)]
    fn set_error(
        &self,
        var: &crate::model::Var,
        value: Value,
        settable: bool,
        function: &str,
    ) -> String {
        if !settable {
            return format!(
                "{function}: variable {} (causality {:?}, variability {:?}) cannot be set in state {}",
                var.name,
                var.causality,
                var.variability,
                self.state_name(self.state)
            );
        }
        let range = || {
            let lo = var.min.map_or("-inf".to_string(), |m| format!("{m}"));
            let hi = var.max.map_or("inf".to_string(), |m| format!("{m}"));
            format!("[{lo}, {hi}]")
        };
        match (var.kind, value) {
            (Kind::Real, Value::Real(x)) if x.is_finite() => format!(
                "{function}: {} = {x} {} rejected: outside the declared range {} (min and max of the model description)",
                var.name,
                var.unit,
                range()
            ),
            (Kind::Integer, Value::Integer(i)) => format!(
                "{function}: {} = {i} rejected: outside the declared range {} (min and max of the model description)",
                var.name,
                range()
            ),
            (Kind::Real, Value::Real(x)) => {
                format!(
                    "{function}: {} = {x} rejected: not a finite number",
                    var.name
                )
            }
            (Kind::Enumeration(e), Value::Integer(i)) => format!(
                "{function}: {} = {i} rejected: {} has items 1..={}",
                var.name,
                e.name,
                e.items.len()
            ),
            _ => format!("{function}: {} has type {:?}", var.name, var.kind),
        }
    }

    /// Store a value [`Self::check_set`] accepted for `var`.
    pub(crate) fn store(
        &mut self,
        var: &crate::model::Var,
        value: Value,
        function: &str,
    ) -> CallResult<()> {
        if !self.model.vars_mut().set(var.vr, value) {
            return Err(format!("{function}: could not store {}", var.name));
        }
        // A new input value starts a new extrapolation: its derivative must be given anew.
        if var.causality == Causality::Input {
            self.input_der[var.vr as usize] = 0.0;
        }
        self.outputs_dirty = true;
        Ok(())
    }

    /// Everything `fmi2SetRealInputDerivatives` must reject, checked without changing
    /// anything (the call is all or nothing, like the set calls): a Real input, order 1,
    /// a finite value.
    pub(crate) fn check_input_derivative(&self, vr: u32, order: i32, value: f64) -> CallResult<()> {
        let f = "fmi2SetRealInputDerivatives";
        let var = self.var(vr, f)?;
        if var.causality != Causality::Input || var.kind != Kind::Real {
            return Err(format!("{f}: {} is not a Real input", var.name));
        }
        if order != 1 {
            return Err(format!(
                "{f}: order {order} for {} not supported (inputs are extrapolated to first order)",
                var.name
            ));
        }
        if !value.is_finite() {
            return Err(format!(
                "{f}: derivative of {} = {value} rejected: not finite",
                var.name
            ));
        }
        Ok(())
    }

    /// Whether [`Self::check_input_derivative`] accepts every one of `vrs`, `orders`,
    /// `values` (order 1, finite, of a Real input): one pass without a branch per value.
    #[inline(always)]
    pub(crate) fn input_derivatives_accepted(
        &mut self,
        vrs: &[u32],
        orders: &[i32],
        values: &[f64],
    ) -> bool {
        let mut ok = true;
        for ((&r, &o), &x) in vrs.iter().zip(orders).zip(values) {
            let input = self.model.vars_mut().real_input_mut(r).is_some();
            ok &= (o == 1) & x.is_finite() & input;
        }
        ok
    }

    /// The reason [`Self::check_input_derivative`] refuses one of `vrs`, `orders`, `values`
    /// (out of line: the per-step path tests all of them in one pass first).
    #[cold]
    #[inline(never)]
    pub(crate) fn check_input_derivatives(
        &self,
        vrs: &[u32],
        orders: &[i32],
        values: &[f64],
    ) -> CallResult<()> {
        for ((&r, &o), &x) in vrs.iter().zip(orders).zip(values) {
            self.check_input_derivative(r, o, x)?;
        }
        Ok(())
    }

    /// Store the derivatives `values` of the inputs `vrs` that [`Self::check_input_derivative`]
    /// accepted (whether any is non-zero is noted once for the call).
    #[inline(always)]
    pub(crate) fn store_input_derivatives(&mut self, vrs: &[u32], values: &[f64]) {
        // The bits of every value or-ed together: some value is non-zero exactly when the
        // or without the sign bit is (one `or` per value instead of a comparison).
        let mut bits = 0u64;
        for (&r, &x) in vrs.iter().zip(values) {
            if let Some(d) = self.input_der.get_mut(r as usize) {
                *d = x;
            }
            bits |= x.to_bits();
        }
        self.input_der_active |= bits & !(1 << 63) != 0;
        self.input_der_bits |= bits != 0;
    }

    /// `fmi2GetRealOutputDerivatives`, `fmi3GetOutputDerivatives`: the derivative of order
    /// `order` of the Real output `vr`. The getters' finiteness rule holds here too: a
    /// derivative that is not finite (an infinite output differenced, an exact derivative
    /// that overflowed) is refused with the reason, never returned.
    pub(crate) fn output_derivative(&mut self, vr: u32, order: i32, f: &str) -> CallResult<f64> {
        let d = self.output_derivative_value(vr, order, f)?;
        if d.is_finite() {
            Ok(d)
        } else {
            let name = self.var(vr, f)?.name;
            Err(format!(
                "{f}: derivative of {name} = {d} is not finite (model failure)"
            ))
        }
    }

    fn output_derivative_value(&mut self, vr: u32, order: i32, f: &str) -> CallResult<f64> {
        let var = self.var(vr, f)?;
        if var.kind != Kind::Real || var.causality != Causality::Output {
            return Err(format!("{f}: {} is not a Real output", var.name));
        }
        if order < 1 {
            return Err(format!("{f}: order {order} is not positive"));
        }
        self.ensure_outputs()?;
        if let Some(d) = self
            .model
            .output_derivative(vr, order as u32, &self.input_der)
        {
            return Ok(d);
        }
        if order > 1 {
            return Err(format!(
                "{f}: order {order} of {} not available (maximum 1)",
                var.name
            ));
        }
        if M::EXACT_OUTPUT_DERIVATIVES {
            // The model knows every first derivative; it has none now (non-finite inputs).
            return Err(format!(
                "{f}: derivative of {} cannot be evaluated at the current inputs",
                var.name
            ));
        }
        // Backward difference over the last step.
        let now = match self.model.vars().get(vr) {
            Some(Value::Real(x)) => x,
            _ => return Ok(0.0),
        };
        let pos = self.real_outputs.iter().position(|&r| r == vr);
        match pos.and_then(|p| self.recorded_outputs().1.get(p)) {
            Some(before) if self.last_h > 0.0 => Ok((now - before) / self.last_h),
            _ => Ok(0.0),
        }
    }
}
