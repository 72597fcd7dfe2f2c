//! The generic FMI 3.0 Co-Simulation layer: turns any [`Model`](crate::Model) into the
//! complete FMI 3.0 C API (every function of `fmi3Functions.h`), from the same model and
//! variable table as the FMI 2.0 layer and over the same instance core
//! ([`crate::fmu_core`]): the state machine, FMU states and their serialization, panic
//! safety and logging are that core's; [`api`] only converts the FMI 3.0 arguments.
//!
//! An FMU crate contains one line, `suspension::export_fmi3!(MyModel);`.
//!
//! What an FMI 3.0 importer gets:
//! - Co-Simulation only. `fmi3InstantiateModelExchange` and
//!   `fmi3InstantiateScheduledExecution` return NULL with the reason logged; Event Mode,
//!   clocks, configuration mode, variable-dependency queries and partial derivatives return
//!   `fmi3Error` with the reason.
//! - Value references are the 1-based positions in `ModelVariables` (the FMI 2.0 value
//!   reference + 1, [`value_reference`]), so that dependencies read the same as 3.0 value
//!   references and as 2.0-style indices; the independent variable `time` is the last,
//!   [`time_value_reference`], readable with `fmi3GetFloat64` (the instance's time), never
//!   settable.
//! - Real variables are Float64, Integer ones Int32, Enumerations are read and written with
//!   `fmi3Get/SetInt64` (item numbers as in 2.0), Booleans are Boolean. Every getter and
//!   setter of another type (Float32, the 8-, 16-bit and unsigned integers, String, Binary)
//!   and a typed call on a variable of another type return `fmi3Error`, logged.
//! - Inputs are held over a step: FMI 3.0 Co-Simulation has no input derivatives, so the
//!   model runs its path with zero input rates, the same as an FMI 2.0 step without
//!   `fmi2SetRealInputDerivatives` (bit for bit: `tests/fmi3_layer.rs`).
//! - `fmi3DoStep` never has events, never returns early and never asks to terminate.
//! - Logging as section 2.3.1 asks: with `loggingOn = false` the FMU never calls
//!   `logMessage` (errors included, instantiation refusals too), and a category switched off
//!   with `fmi3SetDebugLogging` sends nothing.
//! - Any function answering `fmi3Error` leaves the instance in the Error state (FMI 3.0's
//!   Terminated after an error): values readable, FMU state restorable, `fmi3Reset`; a
//!   tolerance of 0 or below in `fmi3EnterInitializationMode` is replaced by the default
//!   with `fmi3Warning`.

pub mod api;
pub mod ffi;

pub use crate::fmu_core::{Instance, MachineState};

/// The FMI 3.0 value reference of the variable at `index` of the table (its FMI 2.0 value
/// reference): its 1-based position in `ModelVariables`, `index + 1`.
///
/// FMI 3.0 lists `dependencies` by value reference, FMI 2.0 by 1-based index into
/// `ModelVariables`. OMSimulator (3.0.0) reads a 3.0 description's dependencies the 2.0 way
/// (an open upstream pull request, OpenModelica/OMSimulator #1646, reports it) and refused
/// these FMUs ("bad dependency on variable with index 0") while references were the
/// 0-based indices. With each reference equal to its position, both readings name the same
/// variables. The layer maps a reference back with one subtraction ([`index_of`]).
#[inline(always)]
pub const fn value_reference(index: u32) -> u32 {
    index + 1
}

/// The table index of FMI 3.0 value reference `vr` (`vr - 1`); 0, which names no variable,
/// wraps to `u32::MAX`, past every table.
#[inline(always)]
pub const fn index_of(vr: u32) -> u32 {
    vr.wrapping_sub(1)
}

/// The table index of FMI 3.0's independent variable `time`: the one after the variable
/// table (`vars.len()`), the last in `ModelVariables` (the core's, [`crate::fmu_core::time_index`]).
pub use crate::fmu_core::time_index;

/// Value reference of FMI 3.0's mandatory independent variable `time`: its position,
/// `vars.len() + 1` ([`value_reference`] of [`time_index`]).
pub fn time_value_reference(vars: &[crate::model::Var]) -> u32 {
    value_reference(time_index(vars))
}

/// The log categories of the FMI 3.0 FMUs, `(name, description)`, in the order of
/// modelDescription.xml (the names are those of FMI 2.0).
pub fn log_categories() -> &'static [(&'static str, &'static str)] {
    use crate::fmu_core::log::LOG_CATEGORY_NAMES as N;
    const CATEGORIES: [(&str, &str); 6] = [
        (N[0], "Events and informational messages of the model"),
        (N[1], "Messages with status fmi3Warning"),
        (N[2], "Messages with status fmi3Discard"),
        (N[3], "Messages with status fmi3Error"),
        (N[4], "Messages with status fmi3Fatal"),
        (N[5], "All messages"),
    ];
    &CATEGORIES
}

/// Functions of the FMI 3.0 API these FMUs do not provide: `fmi3Error` with the reason of
/// `$why` ([`api::Unsupported`]); the arguments after the instance are ignored.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_unsupported {
    ($M:ty; $( $why:ident => { $( $name:ident ( $($a:ident : $t:ty),* ) ; )* } )*) => {
        $($(
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn $name(
                c: $crate::fmi3::ffi::fmi3Instance,
                $($a: $t),*
            ) -> $crate::fmi3::ffi::fmi3Status {
                $( let _ = $a; )*
                unsafe {
                    $crate::fmi3::api::unsupported::<$M>(
                        c,
                        stringify!($name),
                        $crate::fmi3::api::Unsupported::$why,
                    )
                }
            }
        )*)*
    };
}

/// Getters and setters of the types no variable of these FMUs has (`api::get_none`,
/// `api::set_none`).
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_no_such_type {
    ($M:ty; $( $get:ident, $set:ident: $T:ty, $type_name:literal; )*) => {
        $(
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn $get(
                c: $crate::fmi3::ffi::fmi3Instance,
                vr: *const $crate::fmi3::ffi::fmi3ValueReference,
                n: usize,
                _v: *mut $T,
                _nv: usize,
            ) -> $crate::fmi3::ffi::fmi3Status {
                unsafe { $crate::fmi3::api::get_none::<$M>(c, stringify!($get), vr, n, $type_name) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn $set(
                c: $crate::fmi3::ffi::fmi3Instance,
                vr: *const $crate::fmi3::ffi::fmi3ValueReference,
                n: usize,
                _v: *const $T,
                _nv: usize,
            ) -> $crate::fmi3::ffi::fmi3Status {
                unsafe { $crate::fmi3::api::set_none::<$M>(c, stringify!($set), vr, n, $type_name) }
            }
        )*
    };
}

/// Emit the complete set of FMI 3.0 functions for model type `$model`.
///
/// Use it once, in the `cdylib` crate of the FMI 3.0 FMU (`fmus3/<name>`).
#[macro_export]
macro_rules! export_fmi3 {
    ($model:ty) => {
        const _: () = {
            use $crate::fmi3::api;
            use $crate::fmi3::api::Unsupported;
            use $crate::fmi3::ffi::*;
            type M = $model;

            $crate::__free_tables_at_unload!();

            #[unsafe(no_mangle)]
            pub extern "C" fn fmi3GetVersion() -> *const std::ffi::c_char {
                api::version()
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetDebugLogging(
                c: fmi3Instance,
                on: fmi3Boolean,
                n: usize,
                cats: *const fmi3String,
            ) -> fmi3Status {
                unsafe { api::set_debug_logging::<M>(c, on, n, cats) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3InstantiateModelExchange(
                name: fmi3String,
                _token: fmi3String,
                _res: fmi3String,
                _visible: fmi3Boolean,
                logging_on: fmi3Boolean,
                env: fmi3InstanceEnvironment,
                log: fmi3LogMessageCallback,
            ) -> fmi3Instance {
                let f = "fmi3InstantiateModelExchange";
                let why = Unsupported::ModelExchange;
                unsafe { api::refuse_instantiation::<M>(name, logging_on, env, log, f, why) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
                name: fmi3String,
                token: fmi3String,
                res: fmi3String,
                visible: fmi3Boolean,
                logging_on: fmi3Boolean,
                event_mode_used: fmi3Boolean,
                early_return_allowed: fmi3Boolean,
                required: *const fmi3ValueReference,
                n_required: usize,
                env: fmi3InstanceEnvironment,
                log: fmi3LogMessageCallback,
                intermediate: fmi3IntermediateUpdateCallback,
            ) -> fmi3Instance {
                unsafe {
                    api::instantiate_co_simulation::<M>(
                        name,
                        token,
                        res,
                        visible,
                        logging_on,
                        event_mode_used,
                        early_return_allowed,
                        required,
                        n_required,
                        env,
                        log,
                        intermediate,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
                name: fmi3String,
                _token: fmi3String,
                _res: fmi3String,
                _visible: fmi3Boolean,
                logging_on: fmi3Boolean,
                env: fmi3InstanceEnvironment,
                log: fmi3LogMessageCallback,
                _clock_update: fmi3ClockUpdateCallback,
                _lock: fmi3LockPreemptionCallback,
                _unlock: fmi3UnlockPreemptionCallback,
            ) -> fmi3Instance {
                let f = "fmi3InstantiateScheduledExecution";
                let why = Unsupported::ScheduledExecution;
                unsafe { api::refuse_instantiation::<M>(name, logging_on, env, log, f, why) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3FreeInstance(c: fmi3Instance) {
                unsafe { api::free_instance::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3EnterInitializationMode(
                c: fmi3Instance,
                tol_defined: fmi3Boolean,
                tol: fmi3Float64,
                start: fmi3Float64,
                stop_defined: fmi3Boolean,
                stop: fmi3Float64,
            ) -> fmi3Status {
                unsafe {
                    api::enter_initialization_mode::<M>(
                        c,
                        tol_defined,
                        tol,
                        start,
                        stop_defined,
                        stop,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3ExitInitializationMode(c: fmi3Instance) -> fmi3Status {
                unsafe { api::exit_initialization_mode::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3Terminate(c: fmi3Instance) -> fmi3Status {
                unsafe { api::terminate::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3Reset(c: fmi3Instance) -> fmi3Status {
                unsafe { api::reset::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetFloat64(
                c: fmi3Instance,
                vr: *const fmi3ValueReference,
                n: usize,
                v: *mut fmi3Float64,
                nv: usize,
            ) -> fmi3Status {
                unsafe { api::get_float64::<M>(c, vr, n, v, nv) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetInt32(
                c: fmi3Instance,
                vr: *const fmi3ValueReference,
                n: usize,
                v: *mut fmi3Int32,
                nv: usize,
            ) -> fmi3Status {
                unsafe { api::get_int32::<M>(c, vr, n, v, nv) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetInt64(
                c: fmi3Instance,
                vr: *const fmi3ValueReference,
                n: usize,
                v: *mut fmi3Int64,
                nv: usize,
            ) -> fmi3Status {
                unsafe { api::get_int64::<M>(c, vr, n, v, nv) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetBoolean(
                c: fmi3Instance,
                vr: *const fmi3ValueReference,
                n: usize,
                v: *mut fmi3Boolean,
                nv: usize,
            ) -> fmi3Status {
                unsafe { api::get_boolean::<M>(c, vr, n, v, nv) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetFloat64(
                c: fmi3Instance,
                vr: *const fmi3ValueReference,
                n: usize,
                v: *const fmi3Float64,
                nv: usize,
            ) -> fmi3Status {
                unsafe { api::set_float64::<M>(c, vr, n, v, nv) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetInt32(
                c: fmi3Instance,
                vr: *const fmi3ValueReference,
                n: usize,
                v: *const fmi3Int32,
                nv: usize,
            ) -> fmi3Status {
                unsafe { api::set_int32::<M>(c, vr, n, v, nv) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetInt64(
                c: fmi3Instance,
                vr: *const fmi3ValueReference,
                n: usize,
                v: *const fmi3Int64,
                nv: usize,
            ) -> fmi3Status {
                unsafe { api::set_int64::<M>(c, vr, n, v, nv) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetBoolean(
                c: fmi3Instance,
                vr: *const fmi3ValueReference,
                n: usize,
                v: *const fmi3Boolean,
                nv: usize,
            ) -> fmi3Status {
                unsafe { api::set_boolean::<M>(c, vr, n, v, nv) }
            }
            $crate::__fmi3_no_such_type! { M;
                fmi3GetFloat32, fmi3SetFloat32: fmi3Float32, "Float32";
                fmi3GetInt8, fmi3SetInt8: fmi3Int8, "Int8";
                fmi3GetUInt8, fmi3SetUInt8: fmi3UInt8, "UInt8";
                fmi3GetInt16, fmi3SetInt16: fmi3Int16, "Int16";
                fmi3GetUInt16, fmi3SetUInt16: fmi3UInt16, "UInt16";
                fmi3GetUInt32, fmi3SetUInt32: fmi3UInt32, "UInt32";
                fmi3GetUInt64, fmi3SetUInt64: fmi3UInt64, "UInt64";
                fmi3GetString, fmi3SetString: fmi3String, "String";
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetBinary(
                c: fmi3Instance,
                vr: *const fmi3ValueReference,
                n: usize,
                _sizes: *mut usize,
                _v: *mut fmi3Binary,
                _nv: usize,
            ) -> fmi3Status {
                unsafe { api::get_none::<M>(c, "fmi3GetBinary", vr, n, "Binary") }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetBinary(
                c: fmi3Instance,
                vr: *const fmi3ValueReference,
                n: usize,
                _sizes: *const usize,
                _v: *const fmi3Binary,
                _nv: usize,
            ) -> fmi3Status {
                unsafe { api::set_none::<M>(c, "fmi3SetBinary", vr, n, "Binary") }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetFMUState(
                c: fmi3Instance,
                s: *mut fmi3FMUState,
            ) -> fmi3Status {
                unsafe { api::get_fmu_state::<M>(c, s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetFMUState(
                c: fmi3Instance,
                s: fmi3FMUState,
            ) -> fmi3Status {
                unsafe { api::set_fmu_state::<M>(c, s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3FreeFMUState(
                c: fmi3Instance,
                s: *mut fmi3FMUState,
            ) -> fmi3Status {
                unsafe { api::free_fmu_state::<M>(c, s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
                c: fmi3Instance,
                s: fmi3FMUState,
                size: *mut usize,
            ) -> fmi3Status {
                unsafe { api::serialized_fmu_state_size::<M>(c, s, size) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SerializeFMUState(
                c: fmi3Instance,
                s: fmi3FMUState,
                bytes: *mut fmi3Byte,
                size: usize,
            ) -> fmi3Status {
                unsafe { api::serialize_fmu_state::<M>(c, s, bytes, size) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3DeserializeFMUState(
                c: fmi3Instance,
                bytes: *const fmi3Byte,
                size: usize,
                s: *mut fmi3FMUState,
            ) -> fmi3Status {
                unsafe { api::deserialize_fmu_state::<M>(c, bytes, size, s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetOutputDerivatives(
                c: fmi3Instance,
                vr: *const fmi3ValueReference,
                n: usize,
                order: *const fmi3Int32,
                v: *mut fmi3Float64,
                nv: usize,
            ) -> fmi3Status {
                unsafe { api::get_output_derivatives::<M>(c, vr, n, order, v, nv) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3EnterStepMode(c: fmi3Instance) -> fmi3Status {
                unsafe { api::enter_step_mode::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3DoStep(
                c: fmi3Instance,
                t: fmi3Float64,
                h: fmi3Float64,
                no_prior: fmi3Boolean,
                event: *mut fmi3Boolean,
                terminate: *mut fmi3Boolean,
                early: *mut fmi3Boolean,
                last: *mut fmi3Float64,
            ) -> fmi3Status {
                unsafe { api::do_step::<M>(c, t, h, no_prior, event, terminate, early, last) }
            }
            $crate::__fmi3_unsupported! { M;
                EventMode => {
                    fmi3EnterEventMode();
                    fmi3EvaluateDiscreteStates();
                    fmi3UpdateDiscreteStates(
                        update: *mut fmi3Boolean,
                        terminate: *mut fmi3Boolean,
                        nominals: *mut fmi3Boolean,
                        values: *mut fmi3Boolean,
                        next_defined: *mut fmi3Boolean,
                        next: *mut fmi3Float64
                    );
                }
                Clocks => {
                    fmi3GetClock(vr: *const fmi3ValueReference, n: usize, v: *mut fmi3Clock);
                    fmi3SetClock(vr: *const fmi3ValueReference, n: usize, v: *const fmi3Clock);
                    fmi3GetIntervalDecimal(
                        vr: *const fmi3ValueReference,
                        n: usize,
                        intervals: *mut fmi3Float64,
                        qualifiers: *mut fmi3IntervalQualifier
                    );
                    fmi3GetIntervalFraction(
                        vr: *const fmi3ValueReference,
                        n: usize,
                        counters: *mut fmi3UInt64,
                        resolutions: *mut fmi3UInt64,
                        qualifiers: *mut fmi3IntervalQualifier
                    );
                    fmi3GetShiftDecimal(
                        vr: *const fmi3ValueReference,
                        n: usize,
                        shifts: *mut fmi3Float64
                    );
                    fmi3GetShiftFraction(
                        vr: *const fmi3ValueReference,
                        n: usize,
                        counters: *mut fmi3UInt64,
                        resolutions: *mut fmi3UInt64
                    );
                    fmi3SetIntervalDecimal(
                        vr: *const fmi3ValueReference,
                        n: usize,
                        intervals: *const fmi3Float64
                    );
                    fmi3SetIntervalFraction(
                        vr: *const fmi3ValueReference,
                        n: usize,
                        counters: *const fmi3UInt64,
                        resolutions: *const fmi3UInt64
                    );
                    fmi3SetShiftDecimal(
                        vr: *const fmi3ValueReference,
                        n: usize,
                        shifts: *const fmi3Float64
                    );
                    fmi3SetShiftFraction(
                        vr: *const fmi3ValueReference,
                        n: usize,
                        counters: *const fmi3UInt64,
                        resolutions: *const fmi3UInt64
                    );
                }
                Configuration => {
                    fmi3EnterConfigurationMode();
                    fmi3ExitConfigurationMode();
                }
                Dependencies => {
                    fmi3GetNumberOfVariableDependencies(vr: fmi3ValueReference, n: *mut usize);
                    fmi3GetVariableDependencies(
                        dependent: fmi3ValueReference,
                        element_of_dependent: *mut usize,
                        independents: *mut fmi3ValueReference,
                        element_of_independents: *mut usize,
                        kinds: *mut fmi3DependencyKind,
                        n: usize
                    );
                }
                Derivatives => {
                    fmi3GetDirectionalDerivative(
                        unknowns: *const fmi3ValueReference,
                        n_unknowns: usize,
                        knowns: *const fmi3ValueReference,
                        n_knowns: usize,
                        seed: *const fmi3Float64,
                        n_seed: usize,
                        sensitivity: *mut fmi3Float64,
                        n_sensitivity: usize
                    );
                    fmi3GetAdjointDerivative(
                        unknowns: *const fmi3ValueReference,
                        n_unknowns: usize,
                        knowns: *const fmi3ValueReference,
                        n_knowns: usize,
                        seed: *const fmi3Float64,
                        n_seed: usize,
                        sensitivity: *mut fmi3Float64,
                        n_sensitivity: usize
                    );
                }
                ModelExchange => {
                    fmi3EnterContinuousTimeMode();
                    fmi3CompletedIntegratorStep(
                        no_prior: fmi3Boolean,
                        enter_event_mode: *mut fmi3Boolean,
                        terminate: *mut fmi3Boolean
                    );
                    fmi3SetTime(t: fmi3Float64);
                    fmi3SetContinuousStates(x: *const fmi3Float64, n: usize);
                    fmi3GetContinuousStateDerivatives(dx: *mut fmi3Float64, n: usize);
                    fmi3GetEventIndicators(z: *mut fmi3Float64, n: usize);
                    fmi3GetContinuousStates(x: *mut fmi3Float64, n: usize);
                    fmi3GetNominalsOfContinuousStates(x: *mut fmi3Float64, n: usize);
                    fmi3GetNumberOfEventIndicators(n: *mut usize);
                    fmi3GetNumberOfContinuousStates(n: *mut usize);
                }
                ScheduledExecution => {
                    fmi3ActivateModelPartition(clock: fmi3ValueReference, t: fmi3Float64);
                }
            }
        };
    };
}
