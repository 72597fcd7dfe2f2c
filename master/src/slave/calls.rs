//! The calls of a live [`Slave`]: initialization, steps, values by type and by name.

use fmi::fmi2::binding as b2;
use fmi::fmi3::binding as b3;

use super::{Api, CHUNK, Slave, int32, worse};
use crate::model::Type;
use crate::{Error, Status};

impl Slave {
    /// `fmi2SetupExperiment`; for FMI 3.0 the values are kept for
    /// [`Slave::enter_initialization_mode`] (`fmi3EnterInitializationMode` takes them).
    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Result<Status, Error> {
        if let Api::V3 { experiment, .. } = &mut self.api {
            *experiment = (tolerance, start, stop);
            return Ok(Status::Ok);
        }
        let (has_tol, tol) = (tolerance.is_some() as i32, tolerance.unwrap_or(0.0));
        let (has_stop, stop) = (stop.is_some() as i32, stop.unwrap_or(0.0));
        call_v2!(self, c => fmi2SetupExperiment(c, has_tol, tol, start, has_stop, stop))
    }

    pub fn enter_initialization_mode(&mut self) -> Result<Status, Error> {
        let (tol, start, stop) = match self.api {
            Api::V3 { experiment, .. } => experiment,
            Api::V2 { .. } => (None, 0.0, None),
        };
        call!(self, c => fmi2EnterInitializationMode(c),
            fmi3EnterInitializationMode(c, tol.is_some(), tol.unwrap_or(0.0), start,
                stop.is_some(), stop.unwrap_or(0.0)))
    }

    pub fn exit_initialization_mode(&mut self) -> Result<Status, Error> {
        call!(self, c => fmi2ExitInitializationMode(c), fmi3ExitInitializationMode(c))
    }

    pub fn terminate(&mut self) -> Result<Status, Error> {
        call!(self, c => fmi2Terminate(c), fmi3Terminate(c))
    }

    pub fn reset(&mut self) -> Result<Status, Error> {
        require!(self, fmi2Reset, fmi3Reset);
        call!(self, c => fmi2Reset(c), fmi3Reset(c))
    }

    /// `fmi2DoStep(t, h, noSetFMUStatePriorToCurrentPoint = true)`, or `fmi3DoStep` with the
    /// same arguments. An FMU that asks to end the simulation (2.0: `fmi2Discard` with
    /// `fmi2GetBooleanStatus(fmi2Terminated)` true; 3.0: `terminateSimulation`) gives an
    /// [`Error`] whose [`Error::end`] is its last successful time: a normal end of the run
    /// for the engine. An early return (never allowed: the master instantiates without it)
    /// is an error.
    #[inline(always)]
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<Status, Error> {
        self.do_step_from(t, h, true)
    }

    /// The step of [`Slave::do_step`] that the master may take back: it will set an FMU state
    /// saved before `t + h` (iterative coupling repeats the step from the state at `t`), so
    /// `noSetFMUStatePriorToCurrentPoint` is false.
    #[inline]
    pub fn do_step_retractable(&mut self, t: f64, h: f64) -> Result<Status, Error> {
        self.do_step_from(t, h, false)
    }

    #[inline(always)]
    fn do_step_from(&mut self, t: f64, h: f64, no_set_prior: bool) -> Result<Status, Error> {
        match &self.api {
            Api::V2 { hot, c, .. } => {
                let flag = (if no_set_prior {
                    b2::fmi2True
                } else {
                    b2::fmi2False
                }) as i32;
                call_hot!(
                    self,
                    b2::fmi2Status_fmi2OK,
                    Status::from_fmi2,
                    "fmi2DoStep",
                    hot.do_step,
                    *c,
                    t,
                    h,
                    flag
                )
                .map_err(|e| self.discarded(e, t))
            }
            Api::V3 { hot, c, .. } => {
                let (mut event, mut terminate, mut early, mut last) = (false, false, false, t);
                let s = call_hot!(
                    self,
                    b3::fmi3Status_fmi3OK,
                    Status::from_fmi3,
                    "fmi3DoStep",
                    hot.do_step,
                    *c,
                    t,
                    h,
                    no_set_prior,
                    &mut event,
                    &mut terminate,
                    &mut early,
                    &mut last
                )?;
                if terminate || early {
                    return Err(self.stopped(terminate, last));
                }
                Ok(s)
            }
        }
    }

    /// An `fmi2DoStep` that returned `fmi2Discard`: when the FMU says it has terminated
    /// (`fmi2Terminated`), the error carries its end time (`fmi2LastSuccessfulTime`, else
    /// the step's start `t`, the last point it is known to have reached).
    #[cold]
    fn discarded(&self, mut e: Error, t: f64) -> Error {
        let Api::V2 { binding, c, .. } = &self.api else {
            return e;
        };
        if e.status != Some(Status::Discard) || binding.fmi2GetBooleanStatus.is_err() {
            return e;
        }
        let mut terminated = 0;
        // SAFETY: the instance is live; the kind is one of the standard's and the result a
        // live local.
        let s = unsafe {
            binding.fmi2GetBooleanStatus(*c, b2::fmi2StatusKind_fmi2Terminated, &mut terminated)
        };
        if Status::from_fmi2(s) != Status::Ok || terminated == 0 {
            return e;
        }
        let mut last = t;
        if binding.fmi2GetRealStatus.is_ok() {
            let mut x = t;
            // SAFETY: as above.
            let s = unsafe {
                binding.fmi2GetRealStatus(*c, b2::fmi2StatusKind_fmi2LastSuccessfulTime, &mut x)
            };
            if Status::from_fmi2(s) == Status::Ok && x.is_finite() {
                last = x;
            }
        }
        e.end = Some(last);
        e.message = format!(
            "the FMU ended the simulation (fmi2Terminated) at t = {last}, its last successful time"
        );
        e
    }

    #[cold]
    fn stopped(&self, terminate: bool, last: f64) -> Error {
        let mut e = Error::new(
            &self.name,
            "fmi3DoStep",
            if terminate {
                format!(
                    "the FMU ended the simulation (terminateSimulation) at t = {last}, its last successful time"
                )
            } else {
                format!("the FMU returned early at {last} (early return was not allowed)")
            },
        );
        if terminate {
            e.end = Some(last);
        }
        e.log = self.log();
        e
    }

    /// Inlined into the stepping loop and the recorder: out of line (with the version match
    /// that FMI 3.0 added) this call and its two siblings cost 135 instructions more per step
    /// of `cosim run TireRoad.fmu --input` than the 2.0-only slave did.
    #[inline(always)]
    pub fn get_real(&self, vrs: &[u32], values: &mut [f64]) -> Result<Status, Error> {
        if vrs.len() != values.len() {
            return Err(self.lengths(
                self.pick("fmi2GetReal", "fmi3GetFloat64"),
                vrs.len(),
                values.len(),
            ));
        }
        let (p, n, v) = (vrs.as_ptr(), vrs.len(), values.as_mut_ptr());
        match &self.api {
            Api::V2 { hot, c, .. } => call_hot!(
                self,
                b2::fmi2Status_fmi2OK,
                Status::from_fmi2,
                "fmi2GetReal",
                hot.get_real,
                *c,
                p,
                n,
                v
            ),
            Api::V3 { hot, c, .. } if !self.mixed_real => call_hot!(
                self,
                b3::fmi3Status_fmi3OK,
                Status::from_fmi3,
                "fmi3GetFloat64",
                hot.get_float64,
                *c,
                p,
                n,
                v,
                n
            ),
            Api::V3 { .. } => self.get_real_mixed(vrs, values),
        }
    }

    /// [`Slave::get_real`] of a 3.0 FMU with Float32 variables: runs of one type each.
    #[inline(never)]
    fn get_real_mixed(&self, vrs: &[u32], values: &mut [f64]) -> Result<Status, Error> {
        self.typed_runs(vrs, Type::Float64, |slave, ty, vrs, at| {
            slave.get3(ty, vrs, &mut values[at..at + vrs.len()])
        })
    }

    /// Integer and Enumeration values (FMI 3.0: `fmi3GetInt32`, and `fmi3GetInt64` for the
    /// Enumerations, whose values must fit an `i32`, as in 2.0).
    #[inline]
    pub fn get_integer(&self, vrs: &[u32], values: &mut [i32]) -> Result<Status, Error> {
        if vrs.len() != values.len() {
            return Err(self.lengths(
                self.pick("fmi2GetInteger", "fmi3GetInt32"),
                vrs.len(),
                values.len(),
            ));
        }
        if self.mixed_int {
            return self.typed_runs(vrs, Type::Int32, |slave, ty, vrs, at| {
                let values = &mut values[at..at + vrs.len()];
                slave.get_int3(ty, vrs, values)
            });
        }
        let (p, n, v) = (vrs.as_ptr(), vrs.len(), values.as_mut_ptr());
        call!(self, c => fmi2GetInteger(c, p, n, v), fmi3GetInt32(c, p, n, v, n))
    }

    /// Booleans as `fmi2Boolean` (C int, non-zero = true); FMI 3.0 `bool`s are converted.
    /// (Inlined like [`Slave::get_real`]; the 3.0 conversion is out of line.)
    #[inline(always)]
    pub fn get_boolean(&self, vrs: &[u32], values: &mut [i32]) -> Result<Status, Error> {
        if vrs.len() != values.len() {
            return Err(self.lengths(
                self.pick("fmi2GetBoolean", "fmi3GetBoolean"),
                vrs.len(),
                values.len(),
            ));
        }
        match &self.api {
            Api::V2 { .. } => {
                let (p, n, v) = (vrs.as_ptr(), vrs.len(), values.as_mut_ptr());
                call_v2!(self, c => fmi2GetBoolean(c, p, n, v))
            }
            Api::V3 { .. } => self.get_boolean3(vrs, values),
        }
    }

    #[inline(never)]
    fn get_boolean3(&self, vrs: &[u32], values: &mut [i32]) -> Result<Status, Error> {
        let mut status = Status::Ok;
        for (vrs, values) in vrs.chunks(CHUNK).zip(values.chunks_mut(CHUNK)) {
            let mut buf = [false; CHUNK];
            let (p, n, v) = (vrs.as_ptr(), vrs.len(), buf.as_mut_ptr());
            let s = call_v3!(self, c => fmi3GetBoolean(c, p, n, v, n))?;
            for (x, b) in values.iter_mut().zip(buf) {
                *x = b as i32;
            }
            status = worse(status, s);
        }
        Ok(status)
    }

    /// (Inlined like [`Slave::get_real`].)
    #[inline(always)]
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<Status, Error> {
        if vrs.len() != values.len() {
            return Err(self.lengths(
                self.pick("fmi2SetReal", "fmi3SetFloat64"),
                vrs.len(),
                values.len(),
            ));
        }
        let (p, n, v) = (vrs.as_ptr(), vrs.len(), values.as_ptr());
        match &self.api {
            Api::V2 { hot, c, .. } => call_hot!(
                self,
                b2::fmi2Status_fmi2OK,
                Status::from_fmi2,
                "fmi2SetReal",
                hot.set_real,
                *c,
                p,
                n,
                v
            ),
            Api::V3 { hot, c, .. } if !self.mixed_real => call_hot!(
                self,
                b3::fmi3Status_fmi3OK,
                Status::from_fmi3,
                "fmi3SetFloat64",
                hot.set_float64,
                *c,
                p,
                n,
                v,
                n
            ),
            Api::V3 { .. } => self.set_real_mixed(vrs, values),
        }
    }

    /// [`Slave::set_real`] of a 3.0 FMU with Float32 variables: runs of one type each.
    #[inline(never)]
    fn set_real_mixed(&self, vrs: &[u32], values: &[f64]) -> Result<Status, Error> {
        self.typed_runs(vrs, Type::Float64, |slave, ty, vrs, at| {
            slave.set3(ty, vrs, &values[at..at + vrs.len()])
        })
    }

    /// Integer and Enumeration values (FMI 3.0: `fmi3SetInt32`, and `fmi3SetInt64` for the
    /// Enumerations).
    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<Status, Error> {
        if vrs.len() != values.len() {
            return Err(self.lengths(
                self.pick("fmi2SetInteger", "fmi3SetInt32"),
                vrs.len(),
                values.len(),
            ));
        }
        if self.mixed_int {
            return self.typed_runs(vrs, Type::Int32, |slave, ty, vrs, at| {
                slave.set_int3(ty, vrs, &values[at..at + vrs.len()])
            });
        }
        let (p, n, v) = (vrs.as_ptr(), vrs.len(), values.as_ptr());
        call!(self, c => fmi2SetInteger(c, p, n, v), fmi3SetInt32(c, p, n, v, n))
    }

    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<Status, Error> {
        if vrs.len() != values.len() {
            return Err(self.lengths(
                self.pick("fmi2SetBoolean", "fmi3SetBoolean"),
                vrs.len(),
                values.len(),
            ));
        }
        let raw: Vec<i32> = match self.api {
            Api::V2 { .. } => values.iter().map(|&v| v as i32).collect(),
            Api::V3 { .. } => Vec::new(),
        };
        let (p, n) = (vrs.as_ptr(), vrs.len());
        call!(self, c => fmi2SetBoolean(c, p, n, raw.as_ptr()),
            fmi3SetBoolean(c, p, n, values.as_ptr(), n))
    }

    /// Split `vrs` (of an FMI 3.0 instance) into runs of one type (at most [`CHUNK`] each;
    /// `default` for a value reference the description does not have) and call
    /// `f(self, type, run, offset)`. The split of a list is planned once per slave: the
    /// master asks for the same lists at every step (the linked and the recorded integers),
    /// so the runs of the first [`super::RUN_PLANS`] lists are kept ([`super::RunPlan`]) and
    /// a later call only compares the list (no type lookup per value).
    pub(super) fn typed_runs(
        &self,
        vrs: &[u32],
        default: Type,
        mut f: impl FnMut(&Slave, Type, &[u32], usize) -> Result<Status, Error>,
    ) -> Result<Status, Error> {
        let mut status = Status::Ok;
        if let Ok(mut plans) = self.run_plans.try_borrow_mut() {
            let k = match plans
                .iter()
                .position(|p| p.default == default && p.vrs == vrs)
            {
                Some(k) => Some(k),
                None if plans.len() < super::RUN_PLANS => {
                    let runs = self.split_runs(vrs, default);
                    plans.push(super::RunPlan {
                        vrs: vrs.to_vec(),
                        default,
                        runs,
                    });
                    Some(plans.len() - 1)
                }
                None => None,
            };
            if let Some(k) = k {
                for &(t, i, j) in &plans[k].runs {
                    status = worse(status, f(self, t, &vrs[i..j], i)?);
                }
                return Ok(status);
            }
        }
        for (t, i, j) in self.split_runs_iter(vrs, default) {
            status = worse(status, f(self, t, &vrs[i..j], i)?);
        }
        Ok(status)
    }

    /// The runs of [`Slave::typed_runs`]: `(type, start, end)`.
    fn split_runs(&self, vrs: &[u32], default: Type) -> Vec<(Type, usize, usize)> {
        self.split_runs_iter(vrs, default).collect()
    }

    fn split_runs_iter<'a>(
        &'a self,
        vrs: &'a [u32],
        default: Type,
    ) -> impl Iterator<Item = (Type, usize, usize)> + 'a {
        let ty = move |vr: u32| self.info.variable_of_vr(vr).map_or(default, |v| v.ty);
        let mut i = 0;
        std::iter::from_fn(move || {
            if i >= vrs.len() {
                return None;
            }
            let t = ty(vrs[i]);
            let mut j = i + 1;
            while j < vrs.len() && j - i < CHUNK && ty(vrs[j]) == t {
                j += 1;
            }
            let run = (t, i, j);
            i = j;
            Some(run)
        })
    }

    /// A run of 3.0 integers of type `ty` as `i32`, the master's integer links: a value
    /// that does not fit is an error naming the variable.
    fn get_int3(&self, ty: Type, vrs: &[u32], values: &mut [i32]) -> Result<Status, Error> {
        if ty == Type::Int32 {
            let (p, n, v) = (vrs.as_ptr(), vrs.len(), values.as_mut_ptr());
            return call_v3!(self, c => fmi3GetInt32(c, p, n, v, n));
        }
        let mut buf = [0.0; CHUNK];
        let s = self.get3(ty, vrs, &mut buf[..vrs.len()])?;
        for ((x, &b), &vr) in values.iter_mut().zip(&buf).zip(vrs) {
            *x = int32(b).ok_or_else(|| self.too_wide(ty, vr, b))?;
        }
        Ok(s)
    }

    fn set_int3(&self, ty: Type, vrs: &[u32], values: &[i32]) -> Result<Status, Error> {
        if ty == Type::Int32 {
            let (p, n, v) = (vrs.as_ptr(), vrs.len(), values.as_ptr());
            return call_v3!(self, c => fmi3SetInt32(c, p, n, v, n));
        }
        let mut buf = [0.0; CHUNK];
        for (b, &x) in buf.iter_mut().zip(values) {
            *b = x.into();
        }
        self.set3(ty, vrs, &buf[..vrs.len()])
    }

    #[cold]
    fn too_wide(&self, ty: Type, vr: u32, x: f64) -> Error {
        let name = self
            .info
            .variable_of_vr(vr)
            .map_or("?", |v| v.name.as_str());
        Error::new(
            &self.name,
            format!("fmi3Get{}", ty.as_str()),
            format!(
                "{name} = {x}: an integer link carries 32-bit values (record the variable \
                 instead: recordings hold integers exactly up to 2^53)"
            ),
        )
    }

    /// `fmi2SetRealInputDerivatives`: the `orders[i]`-th time derivative of input `vrs[i]`,
    /// used by the FMU to interpolate the input over the next step (missing in `fmi` 0.8).
    /// An error for FMI 3.0, whose Co-Simulation has no input derivatives (the engine never
    /// asks: a 3.0 FMU reports `canInterpolateInputs` false).
    /// (Inlined like [`Slave::get_real`].)
    #[inline(always)]
    pub fn set_real_input_derivatives(
        &mut self,
        vrs: &[u32],
        orders: &[i32],
        values: &[f64],
    ) -> Result<Status, Error> {
        let Api::V2 { hot, c, .. } = &self.api else {
            return Err(Error::new(
                &self.name,
                "set input derivatives",
                "FMI 3.0 Co-Simulation has no input derivatives (the inputs are held over each step)",
            ));
        };
        let Some(f) = hot.set_real_input_derivatives else {
            return Err(Error::new(
                &self.name,
                "fmi2SetRealInputDerivatives",
                "the FMU does not export this function",
            ));
        };
        for m in [values.len(), orders.len()] {
            if vrs.len() != m {
                return Err(self.lengths("fmi2SetRealInputDerivatives", vrs.len(), m));
            }
        }
        let (p, n, o, v) = (vrs.as_ptr(), vrs.len(), orders.as_ptr(), values.as_ptr());
        call_hot!(
            self,
            b2::fmi2Status_fmi2OK,
            Status::from_fmi2,
            "fmi2SetRealInputDerivatives",
            f,
            *c,
            p,
            n,
            o,
            v
        )
    }

    /// `fmi2GetRealOutputDerivatives` (missing in `fmi` 0.8) or `fmi3GetOutputDerivatives`.
    pub fn get_real_output_derivatives(
        &self,
        vrs: &[u32],
        orders: &[i32],
        values: &mut [f64],
    ) -> Result<Status, Error> {
        require!(self, fmi2GetRealOutputDerivatives, fmi3GetOutputDerivatives);
        for m in [values.len(), orders.len()] {
            if vrs.len() != m {
                let f = self.pick("fmi2GetRealOutputDerivatives", "fmi3GetOutputDerivatives");
                return Err(self.lengths(f, vrs.len(), m));
            }
        }
        let (p, n, o, v) = (
            vrs.as_ptr(),
            vrs.len(),
            orders.as_ptr(),
            values.as_mut_ptr(),
        );
        call!(self, c => fmi2GetRealOutputDerivatives(c, p, n, o, v),
            fmi3GetOutputDerivatives(c, p, n, o, v, n))
    }
}
