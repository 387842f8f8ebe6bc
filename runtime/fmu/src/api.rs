//! The FMI 3.0 C API (`fmi3Functions.h`, without prefix, as a shared library exports it), by
//! hand against the standard's function types. Model Exchange is provided in full, and
//! Co-Simulation without Event Mode or intermediate updates; the functions of Scheduled
//! Execution, clocks, FMU states and variables of types other than Float64 and Boolean exist
//! because an importer may bind every symbol, and fail with a logged message (or succeed on
//! empty arrays).
//!
//! # Safety
//!
//! Every function expects what the standard requires of its caller: an `instance` returned by
//! `fmi3InstantiateModelExchange` and not yet freed, and arrays valid for the lengths passed.
//! Panics never cross the boundary: they become `fmi3Fatal`.
#![allow(non_snake_case, clippy::missing_safety_doc)]

use std::ffi::{c_char, c_void, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};

use crate::description::instantiation_token;
use crate::error::{Error, Result};
use crate::instance::{Instance, Interface, Mode};

/// `fmi3Status`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    Ok = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
}

/// `fmi3LogMessageCallback`.
type LogMessage = Option<
    unsafe extern "C" fn(
        environment: *mut c_void,
        status: Status,
        category: *const c_char,
        message: *const c_char,
    ),
>;

/// An instance with the importer's logger.
struct Handle {
    instance: Instance,
    environment: *mut c_void,
    log_message: LogMessage,
    name: String,
}

/// Sends `message` to the importer's logger (category `logStatusError`: the FMU logs errors
/// only), prefixed with the instance's name.
unsafe fn log(
    environment: *mut c_void,
    log_message: LogMessage,
    status: Status,
    name: &str,
    message: &str,
) {
    let Some(callback) = log_message else {
        return;
    };
    let text =
        CString::new(format!("{name}: {message}").replace('\0', " ")).expect("NULs were replaced");
    callback(
        environment,
        status,
        c"logStatusError".as_ptr(),
        text.as_ptr(),
    );
}

/// Runs `body` on the instance behind `instance`: errors are logged and returned as
/// `fmi3Discard` (the model's equations failed at this point: the importer may retry with a
/// smaller step) or `fmi3Error`, panics as `fmi3Fatal`.
unsafe fn with(instance: *mut c_void, body: impl FnOnce(&mut Instance) -> Result<()>) -> Status {
    let Some(handle) = instance.cast::<Handle>().as_mut() else {
        return Status::Error;
    };
    let outcome = catch_unwind(AssertUnwindSafe(|| body(&mut handle.instance)));
    let (status, message) = match outcome {
        Ok(Ok(())) => return Status::Ok,
        Ok(Err(error @ Error::Evaluation(_))) => (Status::Discard, error.to_string()),
        Ok(Err(error)) => (Status::Error, error.to_string()),
        Err(_) => (Status::Fatal, "internal error (panic)".to_owned()),
    };
    log(
        handle.environment,
        handle.log_message,
        status,
        &handle.name,
        &message,
    );
    status
}

/// The `n` elements at `pointer`; empty for `n` = 0, an error for a null non-empty array.
unsafe fn array<'a, T>(what: &'static str, pointer: *const T, n: usize) -> Result<&'a [T]> {
    if n == 0 {
        Ok(&[])
    } else if pointer.is_null() {
        Err(Error::Array {
            what,
            expected: n,
            actual: 0,
        })
    } else {
        Ok(std::slice::from_raw_parts(pointer, n))
    }
}

/// [`array`] for output arrays.
unsafe fn array_mut<'a, T>(what: &'static str, pointer: *mut T, n: usize) -> Result<&'a mut [T]> {
    if n == 0 {
        Ok(&mut [])
    } else if pointer.is_null() {
        Err(Error::Array {
            what,
            expected: n,
            actual: 0,
        })
    } else {
        Ok(std::slice::from_raw_parts_mut(pointer, n))
    }
}

/// Fails unless each value reference has one value (every variable is a scalar).
fn same_len(n_value_references: usize, n_values: usize) -> Result<()> {
    if n_value_references == n_values {
        Ok(())
    } else {
        Err(Error::Array {
            what: "values",
            expected: n_value_references,
            actual: n_values,
        })
    }
}

/// Writes `value` through `pointer` if it is not null.
unsafe fn put<T>(pointer: *mut T, value: T) {
    if let Some(target) = pointer.as_mut() {
        *target = value;
    }
}

#[no_mangle]
pub extern "C" fn fmi3GetVersion() -> *const c_char {
    c"3.0".as_ptr()
}

/// Errors are always logged and there is nothing else to log: debug logging changes nothing.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetDebugLogging(
    instance: *mut c_void,
    _logging_on: bool,
    _n_categories: usize,
    _categories: *const *const c_char,
) -> Status {
    with(instance, |_| Ok(()))
}

#[no_mangle]
pub unsafe extern "C" fn fmi3InstantiateModelExchange(
    instance_name: *const c_char,
    token_text: *const c_char,
    _resource_path: *const c_char,
    _visible: bool,
    _logging_on: bool,
    environment: *mut c_void,
    log_message: LogMessage,
) -> *mut c_void {
    instantiate(
        instance_name,
        token_text,
        environment,
        log_message,
        Interface::ModelExchange,
    )
}

/// Co-Simulation without Event Mode: `eventModeUsed` and `earlyReturnAllowed` are ignored
/// (the model description declares neither), and no intermediate variables are provided.
#[no_mangle]
pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
    instance_name: *const c_char,
    token_text: *const c_char,
    _resource_path: *const c_char,
    _visible: bool,
    _logging_on: bool,
    _event_mode_used: bool,
    _early_return_allowed: bool,
    _required_intermediate_variables: *const u32,
    _n_required_intermediate_variables: usize,
    environment: *mut c_void,
    log_message: LogMessage,
    _intermediate_update: *mut c_void,
) -> *mut c_void {
    instantiate(
        instance_name,
        token_text,
        environment,
        log_message,
        Interface::CoSimulation,
    )
}

/// An instance of the model whose instantiation token is `token_text`, or null (logged).
unsafe fn instantiate(
    instance_name: *const c_char,
    token_text: *const c_char,
    environment: *mut c_void,
    log_message: LogMessage,
    interface: Interface,
) -> *mut c_void {
    let text = |pointer: *const c_char| {
        (!pointer.is_null()).then(|| CStr::from_ptr(pointer).to_string_lossy().into_owned())
    };
    let name = text(instance_name).unwrap_or_default();
    let token = text(token_text).unwrap_or_default();
    let found = catch_unwind(|| {
        occupant_generated::MODELS
            .iter()
            .copied()
            .find(|m| instantiation_token(m.info()) == token)
            .map(|m| Instance::new(m, interface))
    });
    match found {
        Ok(Some(instance)) => Box::into_raw(Box::new(Handle {
            instance,
            environment,
            log_message,
            name,
        }))
        .cast(),
        Ok(None) => {
            let known: Vec<String> = occupant_generated::MODELS
                .iter()
                .map(|m| instantiation_token(m.info()))
                .collect();
            log(
                environment,
                log_message,
                Status::Error,
                &name,
                &format!(
                    "instantiation token {token} matches no model of this library (it holds {}): \
                     the model description and the binary come from different generated code",
                    known.join(", ")
                ),
            );
            std::ptr::null_mut()
        }
        Err(_) => std::ptr::null_mut(),
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
    instance_name: *const c_char,
    _instantiation_token: *const c_char,
    _resource_path: *const c_char,
    _visible: bool,
    _logging_on: bool,
    environment: *mut c_void,
    log_message: LogMessage,
    _clock_update: *mut c_void,
    _lock_preemption: *mut c_void,
    _unlock_preemption: *mut c_void,
) -> *mut c_void {
    let name = if instance_name.is_null() {
        String::new()
    } else {
        CStr::from_ptr(instance_name).to_string_lossy().into_owned()
    };
    let message = Error::Unsupported {
        function: "fmi3InstantiateScheduledExecution",
    }
    .to_string();
    log(environment, log_message, Status::Error, &name, &message);
    std::ptr::null_mut()
}

#[no_mangle]
pub unsafe extern "C" fn fmi3FreeInstance(instance: *mut c_void) {
    if !instance.is_null() {
        drop(Box::from_raw(instance.cast::<Handle>()));
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3EnterInitializationMode(
    instance: *mut c_void,
    tolerance_defined: bool,
    tolerance: f64,
    start_time: f64,
    _stop_time_defined: bool,
    _stop_time: f64,
) -> Status {
    with(instance, |i| {
        i.transition(
            "fmi3EnterInitializationMode",
            &[Mode::Instantiated],
            Mode::Initialization,
        )?;
        i.set_time(start_time);
        if tolerance_defined && tolerance > 0.0 {
            i.set_tolerance(tolerance);
        }
        Ok(())
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3ExitInitializationMode(instance: *mut c_void) -> Status {
    with(instance, |i| {
        // Model Exchange continues in Event Mode, Co-Simulation (without Event Mode) in Step Mode.
        let next = match i.interface() {
            Interface::ModelExchange => Mode::Event,
            Interface::CoSimulation => Mode::Step,
        };
        i.require("fmi3ExitInitializationMode", &[Mode::Initialization])?;
        // The initial state (with start_settled, the settled one) before leaving.
        i.end_initialization()?;
        i.transition("fmi3ExitInitializationMode", &[Mode::Initialization], next)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3EnterEventMode(instance: *mut c_void) -> Status {
    with(instance, |i| {
        i.transition(
            "fmi3EnterEventMode",
            &[Mode::Event, Mode::ContinuousTime],
            Mode::Event,
        )
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3Terminate(instance: *mut c_void) -> Status {
    with(instance, |i| {
        i.transition(
            "fmi3Terminate",
            &[Mode::Event, Mode::ContinuousTime, Mode::Step],
            Mode::Terminated,
        )
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3Reset(instance: *mut c_void) -> Status {
    with(instance, |i| {
        i.reset();
        Ok(())
    })
}

/// The getter and the setter of a variable type the FMU has variables of: each value
/// reference's value by the instance's `$read`, each set to its value by `$write`.
macro_rules! variables_of_type {
    ($($get:ident, $set:ident, $ty:ty, $read:path, $write:path;)*) => {$(
        #[no_mangle]
        pub unsafe extern "C" fn $get(
            instance: *mut c_void,
            value_references: *const u32,
            n_value_references: usize,
            values: *mut $ty,
            n_values: usize,
        ) -> Status {
            with(instance, |i| {
                same_len(n_value_references, n_values)?;
                let vrs = array("value references", value_references, n_value_references)?;
                let values = array_mut("values", values, n_values)?;
                for (value, &vr) in values.iter_mut().zip(vrs) {
                    *value = $read(i, vr)?;
                }
                Ok(())
            })
        }

        #[no_mangle]
        pub unsafe extern "C" fn $set(
            instance: *mut c_void,
            value_references: *const u32,
            n_value_references: usize,
            values: *const $ty,
            n_values: usize,
        ) -> Status {
            with(instance, |i| {
                same_len(n_value_references, n_values)?;
                let vrs = array("value references", value_references, n_value_references)?;
                let values = array("values", values, n_values)?;
                for (&value, &vr) in values.iter().zip(vrs) {
                    $write(i, vr, value)?;
                }
                Ok(())
            })
        }
    )*};
}

// Every variable is a Float64 but the Boolean `start_settled`.
variables_of_type! {
    fmi3GetFloat64, fmi3SetFloat64, f64, Instance::get, Instance::set;
    fmi3GetBoolean, fmi3SetBoolean, bool, Instance::get_boolean, Instance::set_boolean;
}

/// A getter and a setter of a variable type the FMU has no variables of: they succeed on no
/// value references and fail on any.
macro_rules! no_variables_of_type {
    ($($get:ident, $set:ident, $ty:ty;)*) => {$(
        #[no_mangle]
        pub unsafe extern "C" fn $get(
            instance: *mut c_void,
            value_references: *const u32,
            n_value_references: usize,
            _values: *mut $ty,
            _n_values: usize,
        ) -> Status {
            no_such_variables(instance, value_references, n_value_references)
        }

        #[no_mangle]
        pub unsafe extern "C" fn $set(
            instance: *mut c_void,
            value_references: *const u32,
            n_value_references: usize,
            _values: *const $ty,
            _n_values: usize,
        ) -> Status {
            no_such_variables(instance, value_references, n_value_references)
        }
    )*};
}

no_variables_of_type! {
    fmi3GetFloat32, fmi3SetFloat32, f32;
    fmi3GetInt8, fmi3SetInt8, i8;
    fmi3GetUInt8, fmi3SetUInt8, u8;
    fmi3GetInt16, fmi3SetInt16, i16;
    fmi3GetUInt16, fmi3SetUInt16, u16;
    fmi3GetInt32, fmi3SetInt32, i32;
    fmi3GetUInt32, fmi3SetUInt32, u32;
    fmi3GetInt64, fmi3SetInt64, i64;
    fmi3GetUInt64, fmi3SetUInt64, u64;
    fmi3GetString, fmi3SetString, *const c_char;
}

/// Every variable but the Boolean `start_settled` is a Float64: any value reference passed to
/// another type's accessor is refused as unknown to that type.
unsafe fn no_such_variables(
    instance: *mut c_void,
    value_references: *const u32,
    n: usize,
) -> Status {
    with(instance, |i| {
        let vrs = array("value references", value_references, n)?;
        match vrs.first() {
            None => Ok(()),
            Some(&vr) => Err(Error::UnknownValueReference {
                model: i.layout().info().name,
                vr,
            }),
        }
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetBinary(
    instance: *mut c_void,
    value_references: *const u32,
    n_value_references: usize,
    _value_sizes: *mut usize,
    _values: *mut *const u8,
    _n_values: usize,
) -> Status {
    no_such_variables(instance, value_references, n_value_references)
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetBinary(
    instance: *mut c_void,
    value_references: *const u32,
    n_value_references: usize,
    _value_sizes: *const usize,
    _values: *const *const u8,
    _n_values: usize,
) -> Status {
    no_such_variables(instance, value_references, n_value_references)
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetClock(
    instance: *mut c_void,
    value_references: *const u32,
    n_value_references: usize,
    _values: *mut bool,
) -> Status {
    no_such_variables(instance, value_references, n_value_references)
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetClock(
    instance: *mut c_void,
    value_references: *const u32,
    n_value_references: usize,
    _values: *const bool,
) -> Status {
    no_such_variables(instance, value_references, n_value_references)
}

/// Functions this FMU does not provide: each logs that and returns `fmi3Error`.
macro_rules! unsupported {
    ($($name:ident($($arg:ident: $ty:ty),*);)*) => {$(
        #[no_mangle]
        pub unsafe extern "C" fn $name(instance: *mut c_void, $($arg: $ty),*) -> Status {
            $(let _ = $arg;)*
            with(instance, |_| Err(Error::Unsupported { function: stringify!($name) }))
        }
    )*};
}

unsupported! {
    fmi3GetNumberOfVariableDependencies(value_reference: u32, n_dependencies: *mut usize);
    fmi3GetVariableDependencies(
        dependent: u32,
        element_indices_of_dependent: *mut usize,
        independents: *mut u32,
        element_indices_of_independents: *mut usize,
        dependency_kinds: *mut i32,
        n_dependencies: usize
    );
    fmi3GetFMUState(state: *mut *mut c_void);
    fmi3SetFMUState(state: *mut c_void);
    fmi3FreeFMUState(state: *mut *mut c_void);
    fmi3SerializedFMUStateSize(state: *mut c_void, size: *mut usize);
    fmi3SerializeFMUState(state: *mut c_void, serialized: *mut u8, size: usize);
    fmi3DeserializeFMUState(serialized: *const u8, size: usize, state: *mut *mut c_void);
    fmi3EnterConfigurationMode();
    fmi3ExitConfigurationMode();
    fmi3GetIntervalDecimal(
        value_references: *const u32,
        n_value_references: usize,
        intervals: *mut f64,
        qualifiers: *mut i32
    );
    fmi3GetIntervalFraction(
        value_references: *const u32,
        n_value_references: usize,
        counters: *mut u64,
        resolutions: *mut u64,
        qualifiers: *mut i32
    );
    fmi3GetShiftDecimal(value_references: *const u32, n_value_references: usize, shifts: *mut f64);
    fmi3GetShiftFraction(
        value_references: *const u32,
        n_value_references: usize,
        counters: *mut u64,
        resolutions: *mut u64
    );
    fmi3SetIntervalDecimal(value_references: *const u32, n_value_references: usize, intervals: *const f64);
    fmi3SetIntervalFraction(
        value_references: *const u32,
        n_value_references: usize,
        counters: *const u64,
        resolutions: *const u64
    );
    fmi3SetShiftDecimal(value_references: *const u32, n_value_references: usize, shifts: *const f64);
    fmi3SetShiftFraction(
        value_references: *const u32,
        n_value_references: usize,
        counters: *const u64,
        resolutions: *const u64
    );
    fmi3GetOutputDerivatives(
        value_references: *const u32,
        n_value_references: usize,
        orders: *const i32,
        values: *mut f64,
        n_values: usize
    );
    fmi3ActivateModelPartition(clock_reference: u32, activation_time: f64);
}

/// Without Event Mode a Co-Simulation instance is in Step Mode from the end of its
/// initialization on: entering it again is allowed and changes nothing.
#[no_mangle]
pub unsafe extern "C" fn fmi3EnterStepMode(instance: *mut c_void) -> Status {
    with(instance, |i| {
        i.transition("fmi3EnterStepMode", &[Mode::Step], Mode::Step)
    })
}

/// One communication step of a Co-Simulation instance; never an early return or an event.
/// A failed step leaves the instance at `current_communication_point` and returns
/// `fmi3Discard` with that as the last successful time.
#[no_mangle]
pub unsafe extern "C" fn fmi3DoStep(
    instance: *mut c_void,
    current_communication_point: f64,
    communication_step_size: f64,
    _no_set_fmu_state_prior_to_current_point: bool,
    event_handling_needed: *mut bool,
    terminate_simulation: *mut bool,
    early_return: *mut bool,
    last_successful_time: *mut f64,
) -> Status {
    put(event_handling_needed, false);
    put(terminate_simulation, false);
    put(early_return, false);
    put(last_successful_time, current_communication_point);
    with(instance, |i| {
        i.require("fmi3DoStep", &[Mode::Step])?;
        i.do_step(current_communication_point, communication_step_size)?;
        put(
            last_successful_time,
            current_communication_point + communication_step_size,
        );
        Ok(())
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetDirectionalDerivative(
    instance: *mut c_void,
    unknowns: *const u32,
    n_unknowns: usize,
    knowns: *const u32,
    n_knowns: usize,
    seed: *const f64,
    n_seed: usize,
    sensitivity: *mut f64,
    n_sensitivity: usize,
) -> Status {
    with(instance, |i| {
        i.directional_derivative(
            array("unknowns", unknowns, n_unknowns)?,
            array("knowns", knowns, n_knowns)?,
            array("seed", seed, n_seed)?,
            array_mut("sensitivity", sensitivity, n_sensitivity)?,
        )
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetAdjointDerivative(
    instance: *mut c_void,
    unknowns: *const u32,
    n_unknowns: usize,
    knowns: *const u32,
    n_knowns: usize,
    seed: *const f64,
    n_seed: usize,
    sensitivity: *mut f64,
    n_sensitivity: usize,
) -> Status {
    with(instance, |i| {
        i.adjoint_derivative(
            array("unknowns", unknowns, n_unknowns)?,
            array("knowns", knowns, n_knowns)?,
            array("seed", seed, n_seed)?,
            array_mut("sensitivity", sensitivity, n_sensitivity)?,
        )
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3EvaluateDiscreteStates(instance: *mut c_void) -> Status {
    with(instance, |_| Ok(()))
}

/// The model has no discrete states, events or time events: nothing to update.
#[no_mangle]
pub unsafe extern "C" fn fmi3UpdateDiscreteStates(
    instance: *mut c_void,
    discrete_states_need_update: *mut bool,
    terminate_simulation: *mut bool,
    nominals_of_continuous_states_changed: *mut bool,
    values_of_continuous_states_changed: *mut bool,
    next_event_time_defined: *mut bool,
    next_event_time: *mut f64,
) -> Status {
    with(instance, |i| {
        i.require("fmi3UpdateDiscreteStates", &[Mode::Event])?;
        for flag in [
            discrete_states_need_update,
            terminate_simulation,
            nominals_of_continuous_states_changed,
            values_of_continuous_states_changed,
            next_event_time_defined,
        ] {
            put(flag, false);
        }
        put(next_event_time, 0.0);
        Ok(())
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3EnterContinuousTimeMode(instance: *mut c_void) -> Status {
    with(instance, |i| {
        i.transition(
            "fmi3EnterContinuousTimeMode",
            &[Mode::Event],
            Mode::ContinuousTime,
        )
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3CompletedIntegratorStep(
    instance: *mut c_void,
    _no_set_fmu_state_prior_to_current_point: bool,
    enter_event_mode: *mut bool,
    terminate_simulation: *mut bool,
) -> Status {
    with(instance, |i| {
        i.require("fmi3CompletedIntegratorStep", &[Mode::ContinuousTime])?;
        put(enter_event_mode, false);
        put(terminate_simulation, false);
        Ok(())
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetTime(instance: *mut c_void, time: f64) -> Status {
    with(instance, |i| {
        i.require("fmi3SetTime", &[Mode::Event, Mode::ContinuousTime])?;
        i.set_time(time);
        Ok(())
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetContinuousStates(
    instance: *mut c_void,
    continuous_states: *const f64,
    n_continuous_states: usize,
) -> Status {
    with(instance, |i| {
        i.require(
            "fmi3SetContinuousStates",
            &[Mode::Event, Mode::ContinuousTime],
        )?;
        i.set_states(array(
            "continuous states",
            continuous_states,
            n_continuous_states,
        )?)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetContinuousStateDerivatives(
    instance: *mut c_void,
    derivatives: *mut f64,
    n_continuous_states: usize,
) -> Status {
    with(instance, |i| {
        i.derivatives(array_mut(
            "continuous state derivatives",
            derivatives,
            n_continuous_states,
        )?)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetEventIndicators(
    instance: *mut c_void,
    _event_indicators: *mut f64,
    n_event_indicators: usize,
) -> Status {
    with(instance, |_| same_len(0, n_event_indicators))
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetContinuousStates(
    instance: *mut c_void,
    continuous_states: *mut f64,
    n_continuous_states: usize,
) -> Status {
    with(instance, |i| {
        let out = array_mut("continuous states", continuous_states, n_continuous_states)?;
        let states = i.states()?;
        same_len(states.len(), out.len())?;
        out.copy_from_slice(states);
        Ok(())
    })
}

/// Nominal magnitude 1 (m, rad, m/s, rad/s) for every state.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetNominalsOfContinuousStates(
    instance: *mut c_void,
    nominals: *mut f64,
    n_continuous_states: usize,
) -> Status {
    with(instance, |i| {
        let out = array_mut("nominals", nominals, n_continuous_states)?;
        same_len(i.layout().nx(), out.len())?;
        out.fill(1.0);
        Ok(())
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetNumberOfEventIndicators(
    instance: *mut c_void,
    n_event_indicators: *mut usize,
) -> Status {
    with(instance, |_| {
        put(n_event_indicators, 0);
        Ok(())
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetNumberOfContinuousStates(
    instance: *mut c_void,
    n_continuous_states: *mut usize,
) -> Status {
    with(instance, |i| {
        put(n_continuous_states, i.layout().nx());
        Ok(())
    })
}
