//! The FMI 2.0 and 3.0 C entry points: the only `unsafe` code of the crate.
//!
//! Every function here does the same four things and nothing else:
//! 1. check the instance pointer for null and turn it into `&mut Instance`
//!    (it was made by `Box::into_raw` in an instantiate function and is
//!    freed only by the matching free function);
//! 2. turn C arrays (pointer + length given by the importer) into slices and
//!    C strings into `&str`;
//! 3. call the safe [`Instance`] method inside `catch_unwind`, so that no
//!    panic unwinds into the importer (a panic becomes `Fatal`);
//! 4. return the status as the C enum's integer.
//!
//! The safety of each dereference rests on the FMI standard's contract with
//! the importer: the instance pointer is one this library returned and has
//! not freed, arrays hold at least the number of elements passed with them,
//! and strings are NUL-terminated. Functions of interfaces the units do not
//! offer (model exchange, scheduled execution, FMU state, derivatives,
//! clocks, non-Float64 types) are exported, as the standard requires, and
//! return `Error` with a message.

use crate::instance::{Instance, Logger, Status, resources_from_uri};
use std::ffi::{CStr, CString, c_char, c_double, c_int, c_uint, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::PathBuf;

/// A C string as `&str` (`None` for null or invalid UTF-8).
///
/// # Safety
/// `p` is null or a NUL-terminated string that outlives the call.
unsafe fn text<'a>(p: *const c_char) -> Option<&'a str> {
    if p.is_null() {
        None
    } else {
        // SAFETY: non-null and NUL-terminated by the caller's contract.
        unsafe { CStr::from_ptr(p) }.to_str().ok()
    }
}

/// A C array as a slice (empty for a null pointer or zero length).
///
/// # Safety
/// `p` is null or points to at least `n` initialized elements.
unsafe fn slice<'a, T>(p: *const T, n: usize) -> &'a [T] {
    if p.is_null() || n == 0 {
        &[]
    } else {
        // SAFETY: the caller guarantees `n` elements at `p`.
        unsafe { std::slice::from_raw_parts(p, n) }
    }
}

/// A mutable C array as a slice.
///
/// # Safety
/// `p` is null or points to at least `n` writable elements.
unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> &'a mut [T] {
    if p.is_null() || n == 0 {
        &mut []
    } else {
        // SAFETY: the caller guarantees `n` writable elements at `p`.
        unsafe { std::slice::from_raw_parts_mut(p, n) }
    }
}

/// Run `f` on the instance behind `c`, catching panics.
///
/// # Safety
/// `c` is null or a pointer returned by an instantiate function of this
/// library and not yet freed.
unsafe fn with(c: *mut c_void, f: impl FnOnce(&mut Instance) -> Status) -> c_int {
    if c.is_null() {
        return Status::Error as c_int;
    }
    // SAFETY: `c` came from `Box::into_raw(Box<Instance>)` (caller's contract).
    let inst = unsafe { &mut *(c as *mut Instance) };
    match catch_unwind(AssertUnwindSafe(|| f(inst))) {
        Ok(s) => s as c_int,
        Err(_) => Status::Fatal as c_int,
    }
}

fn boxed(i: Option<Instance>) -> *mut c_void {
    i.map_or(std::ptr::null_mut(), |i| {
        Box::into_raw(Box::new(i)) as *mut c_void
    })
}

/// Free an instance.
///
/// # Safety
/// As [`with`].
unsafe fn free(c: *mut c_void) {
    if !c.is_null() {
        // SAFETY: made by `Box::into_raw` in `boxed`; freed once.
        drop(unsafe { Box::from_raw(c as *mut Instance) });
    }
}

fn c_message(s: &str) -> CString {
    CString::new(s.replace('\0', " ")).unwrap_or_default()
}

// ---------------------------------------------------------------- FMI 3.0

/// `fmi3LogMessageCallback`.
type Log3 = Option<unsafe extern "C" fn(*mut c_void, c_int, *const c_char, *const c_char)>;

/// The FMI 3.0 version string.
#[unsafe(no_mangle)]
pub extern "C" fn fmi3GetVersion() -> *const c_char {
    c"3.0".as_ptr()
}

/// Create a co-simulation instance.
///
/// # Safety
/// FMI 3.0 contract: strings are null or NUL-terminated; `log` is null or a
/// valid callback that accepts `env`.
#[unsafe(no_mangle)]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
    instance_name: *const c_char,
    token: *const c_char,
    resource_path: *const c_char,
    _visible: bool,
    logging_on: bool,
    _event_mode_used: bool,
    _early_return_allowed: bool,
    _required_intermediate: *const c_uint,
    _n_required_intermediate: usize,
    env: *mut c_void,
    log: Log3,
    _intermediate_update: *mut c_void,
) -> *mut c_void {
    // SAFETY: strings per the FMI contract.
    let name = unsafe { text(instance_name) }.unwrap_or("mii").to_string();
    let token = unsafe { text(token) };
    let resources = unsafe { text(resource_path) }.map(PathBuf::from);
    let logger: Logger = Box::new(move |status, category, message| {
        if let Some(cb) = log {
            let cat = c_message(category);
            let msg = c_message(message);
            // SAFETY: the importer's callback, with its own environment.
            unsafe { cb(env, status as c_int, cat.as_ptr(), msg.as_ptr()) };
        }
    });
    let Some(resources) = resources else {
        logger(
            Status::Error,
            "logStatusError",
            &format!("{name}: no resource path given; the unit needs its resources folder"),
        );
        return std::ptr::null_mut();
    };
    catch_unwind(AssertUnwindSafe(|| {
        boxed(Instance::new(&name, token, &resources, logging_on, logger))
    }))
    .unwrap_or(std::ptr::null_mut())
}

/// Model exchange is not offered: returns null.
#[unsafe(no_mangle)]
pub extern "C" fn fmi3InstantiateModelExchange(
    _name: *const c_char,
    _token: *const c_char,
    _resources: *const c_char,
    _visible: bool,
    _logging_on: bool,
    _env: *mut c_void,
    _log: Log3,
) -> *mut c_void {
    std::ptr::null_mut()
}

/// Scheduled execution is not offered: returns null.
#[unsafe(no_mangle)]
#[allow(clippy::too_many_arguments)]
pub extern "C" fn fmi3InstantiateScheduledExecution(
    _name: *const c_char,
    _token: *const c_char,
    _resources: *const c_char,
    _visible: bool,
    _logging_on: bool,
    _env: *mut c_void,
    _log: Log3,
    _clock_update: *mut c_void,
    _lock: *mut c_void,
    _unlock: *mut c_void,
) -> *mut c_void {
    std::ptr::null_mut()
}

/// Free an instance.
///
/// # Safety
/// `c` is null or an instance of this library, not used afterwards.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3FreeInstance(c: *mut c_void) {
    // SAFETY: caller's contract.
    unsafe { free(c) }
}

/// Debug logging on/off (categories are ignored).
///
/// # Safety
/// `c` per the FMI contract.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetDebugLogging(
    c: *mut c_void,
    on: bool,
    _n: usize,
    _categories: *const *const c_char,
) -> c_int {
    // SAFETY: caller's contract.
    unsafe { with(c, |i| i.set_logging(on)) }
}

/// Enter initialization mode at `start` (s).
///
/// # Safety
/// `c` per the FMI contract.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3EnterInitializationMode(
    c: *mut c_void,
    _tolerance_defined: bool,
    _tolerance: c_double,
    start: c_double,
    _stop_defined: bool,
    _stop: c_double,
) -> c_int {
    // SAFETY: caller's contract.
    unsafe {
        with(c, |i| match i.setup(start) {
            Status::Ok => i.enter_initialization(),
            s => s,
        })
    }
}

/// Leave initialization mode (the unit is built).
///
/// # Safety
/// `c` per the FMI contract.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3ExitInitializationMode(c: *mut c_void) -> c_int {
    // SAFETY: caller's contract.
    unsafe { with(c, |i| i.exit_initialization()) }
}

/// Terminate.
///
/// # Safety
/// `c` per the FMI contract.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3Terminate(c: *mut c_void) -> c_int {
    // SAFETY: caller's contract.
    unsafe { with(c, |i| i.terminate()) }
}

/// Reset to the instantiated state.
///
/// # Safety
/// `c` per the FMI contract.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3Reset(c: *mut c_void) -> c_int {
    // SAFETY: caller's contract.
    unsafe { with(c, |i| i.reset()) }
}

/// Read Float64 variables.
///
/// # Safety
/// `vrs` holds `n_vrs` references, `values` room for `n_values` floats.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetFloat64(
    c: *mut c_void,
    vrs: *const c_uint,
    n_vrs: usize,
    values: *mut c_double,
    n_values: usize,
) -> c_int {
    // SAFETY: caller's contract on the arrays and the instance.
    unsafe {
        let vrs = slice(vrs, n_vrs);
        let values = slice_mut(values, n_values);
        with(c, |i| i.get(vrs, values))
    }
}

/// Set Float64 variables.
///
/// # Safety
/// `vrs` holds `n_vrs` references, `values` `n_values` floats.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetFloat64(
    c: *mut c_void,
    vrs: *const c_uint,
    n_vrs: usize,
    values: *const c_double,
    n_values: usize,
) -> c_int {
    // SAFETY: caller's contract on the arrays and the instance.
    unsafe {
        let vrs = slice(vrs, n_vrs);
        let values = slice(values, n_values);
        with(c, |i| i.set(vrs, values))
    }
}

/// One communication step from `t` over `h`.
///
/// # Safety
/// `c` per the FMI contract; the out-pointers are null or writable.
#[unsafe(no_mangle)]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn fmi3DoStep(
    c: *mut c_void,
    t: c_double,
    h: c_double,
    _no_set_state_prior: bool,
    event_handling_needed: *mut bool,
    terminate_simulation: *mut bool,
    early_return: *mut bool,
    last_successful_time: *mut c_double,
) -> c_int {
    // SAFETY: caller's contract; each out-pointer is checked for null.
    unsafe {
        let s = with(c, |i| i.do_step(t, h));
        for p in [event_handling_needed, terminate_simulation, early_return] {
            if !p.is_null() {
                *p = false;
            }
        }
        if !last_successful_time.is_null() {
            *last_successful_time = if s == Status::Ok as c_int { t + h } else { t };
        }
        s
    }
}

/// Step mode is entered by leaving initialization mode (no event mode).
///
/// # Safety
/// `c` per the FMI contract.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3EnterStepMode(c: *mut c_void) -> c_int {
    // SAFETY: caller's contract.
    unsafe { with(c, |_| Status::Ok) }
}

/// Exported stubs: each logs that it is not supported and returns `Error`.
macro_rules! unsupported {
    ($( $name:ident ( $($arg:ident : $ty:ty),* ) ; )*) => {
        $(
            #[doc = concat!("`", stringify!($name), "`: not supported (returns `Error`).")]
            ///
            /// # Safety
            /// `c` per the FMI contract.
            #[unsafe(no_mangle)]
            #[allow(clippy::too_many_arguments)]
            pub unsafe extern "C" fn $name(c: *mut c_void, $($arg: $ty),*) -> c_int {
                $( let _ = $arg; )*
                // SAFETY: caller's contract.
                unsafe { with(c, |i| i.unsupported(stringify!($name))) }
            }
        )*
    };
}

type Ptr = *mut c_void;
type CPtr = *const c_void;
type Vrs = *const c_uint;

unsupported! {
    fmi3EnterEventMode();
    fmi3GetFloat32(a: Vrs, b: usize, d: Ptr, e: usize);
    fmi3GetInt8(a: Vrs, b: usize, d: Ptr, e: usize);
    fmi3GetUInt8(a: Vrs, b: usize, d: Ptr, e: usize);
    fmi3GetInt16(a: Vrs, b: usize, d: Ptr, e: usize);
    fmi3GetUInt16(a: Vrs, b: usize, d: Ptr, e: usize);
    fmi3GetInt32(a: Vrs, b: usize, d: Ptr, e: usize);
    fmi3GetUInt32(a: Vrs, b: usize, d: Ptr, e: usize);
    fmi3GetInt64(a: Vrs, b: usize, d: Ptr, e: usize);
    fmi3GetUInt64(a: Vrs, b: usize, d: Ptr, e: usize);
    fmi3GetBoolean(a: Vrs, b: usize, d: Ptr, e: usize);
    fmi3GetString(a: Vrs, b: usize, d: Ptr, e: usize);
    fmi3GetBinary(a: Vrs, b: usize, s: Ptr, d: Ptr, e: usize);
    fmi3GetClock(a: Vrs, b: usize, d: Ptr);
    fmi3SetFloat32(a: Vrs, b: usize, d: CPtr, e: usize);
    fmi3SetInt8(a: Vrs, b: usize, d: CPtr, e: usize);
    fmi3SetUInt8(a: Vrs, b: usize, d: CPtr, e: usize);
    fmi3SetInt16(a: Vrs, b: usize, d: CPtr, e: usize);
    fmi3SetUInt16(a: Vrs, b: usize, d: CPtr, e: usize);
    fmi3SetInt32(a: Vrs, b: usize, d: CPtr, e: usize);
    fmi3SetUInt32(a: Vrs, b: usize, d: CPtr, e: usize);
    fmi3SetInt64(a: Vrs, b: usize, d: CPtr, e: usize);
    fmi3SetUInt64(a: Vrs, b: usize, d: CPtr, e: usize);
    fmi3SetBoolean(a: Vrs, b: usize, d: CPtr, e: usize);
    fmi3SetString(a: Vrs, b: usize, d: CPtr, e: usize);
    fmi3SetBinary(a: Vrs, b: usize, s: CPtr, d: CPtr, e: usize);
    fmi3SetClock(a: Vrs, b: usize, d: CPtr);
    fmi3GetNumberOfVariableDependencies(a: c_uint, b: Ptr);
    fmi3GetVariableDependencies(a: c_uint, b: Ptr, d: Ptr, e: Ptr, f: Ptr, g: usize);
    fmi3GetFMUState(a: Ptr);
    fmi3SetFMUState(a: Ptr);
    fmi3FreeFMUState(a: Ptr);
    fmi3SerializedFMUStateSize(a: Ptr, b: Ptr);
    fmi3SerializeFMUState(a: Ptr, b: Ptr, d: usize);
    fmi3DeserializeFMUState(a: CPtr, b: usize, d: Ptr);
    fmi3GetDirectionalDerivative(a: Vrs, b: usize, d: Vrs, e: usize, f: CPtr, g: usize, h: Ptr, k: usize);
    fmi3GetAdjointDerivative(a: Vrs, b: usize, d: Vrs, e: usize, f: CPtr, g: usize, h: Ptr, k: usize);
    fmi3EnterConfigurationMode();
    fmi3ExitConfigurationMode();
    fmi3GetIntervalDecimal(a: Vrs, b: usize, d: Ptr, e: Ptr);
    fmi3GetIntervalFraction(a: Vrs, b: usize, d: Ptr, e: Ptr, f: Ptr);
    fmi3GetShiftDecimal(a: Vrs, b: usize, d: Ptr);
    fmi3GetShiftFraction(a: Vrs, b: usize, d: Ptr, e: Ptr);
    fmi3SetIntervalDecimal(a: Vrs, b: usize, d: CPtr);
    fmi3SetIntervalFraction(a: Vrs, b: usize, d: CPtr, e: CPtr);
    fmi3SetShiftDecimal(a: Vrs, b: usize, d: CPtr);
    fmi3SetShiftFraction(a: Vrs, b: usize, d: CPtr, e: CPtr);
    fmi3EvaluateDiscreteStates();
    fmi3UpdateDiscreteStates(a: Ptr, b: Ptr, d: Ptr, e: Ptr, f: Ptr, g: Ptr);
    fmi3EnterContinuousTimeMode();
    fmi3CompletedIntegratorStep(a: bool, b: Ptr, d: Ptr);
    fmi3SetTime(a: c_double);
    fmi3SetContinuousStates(a: CPtr, b: usize);
    fmi3GetContinuousStateDerivatives(a: Ptr, b: usize);
    fmi3GetEventIndicators(a: Ptr, b: usize);
    fmi3GetContinuousStates(a: Ptr, b: usize);
    fmi3GetNominalsOfContinuousStates(a: Ptr, b: usize);
    fmi3GetNumberOfEventIndicators(a: Ptr);
    fmi3GetNumberOfContinuousStates(a: Ptr);
    fmi3GetOutputDerivatives(a: Vrs, b: usize, d: CPtr, e: Ptr, f: usize);
    fmi3ActivateModelPartition(a: c_uint, b: c_double);
}

// ---------------------------------------------------------------- FMI 2.0

/// `fmi2CallbackLogger` (variadic: the message is a printf format).
type Log2 = Option<
    unsafe extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char, ...),
>;

/// `fmi2CallbackFunctions`.
#[repr(C)]
pub struct Callbacks2 {
    logger: Log2,
    allocate: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    free: Option<unsafe extern "C" fn(*mut c_void)>,
    step_finished: Option<unsafe extern "C" fn(*mut c_void, c_int)>,
    env: *mut c_void,
}

/// The FMI 2.0 version string.
#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

/// The FMI 2.0 types platform.
#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

/// Create an instance (co-simulation only).
///
/// # Safety
/// FMI 2.0 contract: strings are null or NUL-terminated, `functions` is
/// null or points to a callback table that outlives the instance.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Instantiate(
    instance_name: *const c_char,
    fmu_type: c_int,
    guid: *const c_char,
    resource_location: *const c_char,
    functions: *const Callbacks2,
    _visible: c_int,
    logging_on: c_int,
) -> *mut c_void {
    // SAFETY: strings and the callback table per the FMI contract.
    let name = unsafe { text(instance_name) }.unwrap_or("mii").to_string();
    let guid = unsafe { text(guid) };
    let location = unsafe { text(resource_location) }.map(str::to_string);
    let (log, env) = if functions.is_null() {
        (None, std::ptr::null_mut())
    } else {
        // SAFETY: non-null, valid per the contract.
        let f = unsafe { &*functions };
        (f.logger, f.env)
    };
    let cname = c_message(&name);
    let logger: Logger = Box::new(move |status, category, message| {
        if let Some(cb) = log {
            let cat = c_message(category);
            let msg = c_message(message);
            // SAFETY: the importer's logger; the message goes through "%s"
            // so that it is never read as a format.
            unsafe {
                cb(
                    env,
                    cname.as_ptr(),
                    status as c_int,
                    cat.as_ptr(),
                    c"%s".as_ptr(),
                    msg.as_ptr(),
                )
            };
        }
    });
    if fmu_type != 1 {
        logger(
            Status::Error,
            "logStatusError",
            &format!("{name}: only co-simulation (fmi2CoSimulation) is offered"),
        );
        return std::ptr::null_mut();
    }
    let Some(resources) = location.as_deref().and_then(resources_from_uri) else {
        logger(
            Status::Error,
            "logStatusError",
            &format!("{name}: resource location {location:?} is not a file: URI"),
        );
        return std::ptr::null_mut();
    };
    catch_unwind(AssertUnwindSafe(|| {
        boxed(Instance::new(
            &name,
            guid,
            &resources,
            logging_on != 0,
            logger,
        ))
    }))
    .unwrap_or(std::ptr::null_mut())
}

/// Free an instance.
///
/// # Safety
/// `c` is null or an instance of this library, not used afterwards.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeInstance(c: *mut c_void) {
    // SAFETY: caller's contract.
    unsafe { free(c) }
}

/// Debug logging on/off.
///
/// # Safety
/// `c` per the FMI contract.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: *mut c_void,
    on: c_int,
    _n: usize,
    _categories: *const *const c_char,
) -> c_int {
    // SAFETY: caller's contract.
    unsafe { with(c, |i| i.set_logging(on != 0)) }
}

/// Record the start time.
///
/// # Safety
/// `c` per the FMI contract.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: *mut c_void,
    _tolerance_defined: c_int,
    _tolerance: c_double,
    start: c_double,
    _stop_defined: c_int,
    _stop: c_double,
) -> c_int {
    // SAFETY: caller's contract.
    unsafe { with(c, |i| i.setup(start)) }
}

/// Enter initialization mode.
///
/// # Safety
/// `c` per the FMI contract.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: *mut c_void) -> c_int {
    // SAFETY: caller's contract.
    unsafe { with(c, |i| i.enter_initialization()) }
}

/// Leave initialization mode.
///
/// # Safety
/// `c` per the FMI contract.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: *mut c_void) -> c_int {
    // SAFETY: caller's contract.
    unsafe { with(c, |i| i.exit_initialization()) }
}

/// Terminate.
///
/// # Safety
/// `c` per the FMI contract.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Terminate(c: *mut c_void) -> c_int {
    // SAFETY: caller's contract.
    unsafe { with(c, |i| i.terminate()) }
}

/// Reset.
///
/// # Safety
/// `c` per the FMI contract.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Reset(c: *mut c_void) -> c_int {
    // SAFETY: caller's contract.
    unsafe { with(c, |i| i.reset()) }
}

/// Read reals.
///
/// # Safety
/// `vrs` holds `n` references, `values` room for `n` floats.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetReal(
    c: *mut c_void,
    vrs: *const c_uint,
    n: usize,
    values: *mut c_double,
) -> c_int {
    // SAFETY: caller's contract.
    unsafe {
        let vrs = slice(vrs, n);
        let values = slice_mut(values, n);
        with(c, |i| i.get(vrs, values))
    }
}

/// Set reals.
///
/// # Safety
/// `vrs` holds `n` references, `values` `n` floats.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetReal(
    c: *mut c_void,
    vrs: *const c_uint,
    n: usize,
    values: *const c_double,
) -> c_int {
    // SAFETY: caller's contract.
    unsafe {
        let vrs = slice(vrs, n);
        let values = slice(values, n);
        with(c, |i| i.set(vrs, values))
    }
}

/// One communication step.
///
/// # Safety
/// `c` per the FMI contract.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2DoStep(
    c: *mut c_void,
    t: c_double,
    h: c_double,
    _no_set_state_prior: c_int,
) -> c_int {
    // SAFETY: caller's contract.
    unsafe { with(c, |i| i.do_step(t, h)) }
}

/// Get (no) integers, booleans or strings: the units have only reals; an
/// empty request succeeds.
macro_rules! empty_or_error2 {
    ($( $name:ident ( $($arg:ident : $ty:ty),* ) ; )*) => {
        $(
            #[doc = concat!("`", stringify!($name), "`: the units have only reals; succeeds for no variables.")]
            ///
            /// # Safety
            /// `c` per the FMI contract.
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn $name(c: *mut c_void, vrs: Vrs, n: usize, $($arg: $ty),*) -> c_int {
                $( let _ = $arg; )*
                let _ = vrs;
                // SAFETY: caller's contract.
                unsafe { with(c, |i| if n == 0 { Status::Ok } else { i.unsupported(stringify!($name)) }) }
            }
        )*
    };
}

empty_or_error2! {
    fmi2GetInteger(v: Ptr);
    fmi2GetBoolean(v: Ptr);
    fmi2GetString(v: Ptr);
    fmi2SetInteger(v: CPtr);
    fmi2SetBoolean(v: CPtr);
    fmi2SetString(v: CPtr);
}

unsupported! {
    fmi2GetFMUstate(a: Ptr);
    fmi2SetFMUstate(a: Ptr);
    fmi2FreeFMUstate(a: Ptr);
    fmi2SerializedFMUstateSize(a: Ptr, b: Ptr);
    fmi2SerializeFMUstate(a: Ptr, b: Ptr, d: usize);
    fmi2DeSerializeFMUstate(a: CPtr, b: usize, d: Ptr);
    fmi2GetDirectionalDerivative(a: Vrs, b: usize, d: Vrs, e: usize, f: CPtr, g: Ptr);
    fmi2EnterEventMode();
    fmi2NewDiscreteStates(a: Ptr);
    fmi2EnterContinuousTimeMode();
    fmi2CompletedIntegratorStep(a: c_int, b: Ptr, d: Ptr);
    fmi2SetTime(a: c_double);
    fmi2SetContinuousStates(a: CPtr, b: usize);
    fmi2GetDerivatives(a: Ptr, b: usize);
    fmi2GetEventIndicators(a: Ptr, b: usize);
    fmi2GetContinuousStates(a: Ptr, b: usize);
    fmi2GetNominalsOfContinuousStates(a: Ptr, b: usize);
    fmi2SetRealInputDerivatives(a: Vrs, b: usize, d: CPtr, e: CPtr);
    fmi2GetRealOutputDerivatives(a: Vrs, b: usize, d: CPtr, e: Ptr);
    fmi2CancelStep();
    fmi2GetStatus(a: c_int, b: Ptr);
    fmi2GetRealStatus(a: c_int, b: Ptr);
    fmi2GetIntegerStatus(a: c_int, b: Ptr);
    fmi2GetBooleanStatus(a: c_int, b: Ptr);
    fmi2GetStringStatus(a: c_int, b: Ptr);
}
