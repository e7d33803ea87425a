//! The FMI 2.0 C functions (common and Co-Simulation). Each one only turns
//! pointers into slices and strings and calls [`Instance`]; every body runs
//! inside `catch_unwind`, so a panic becomes fmi2Error and a log line.

#![allow(non_snake_case, non_camel_case_types, clippy::missing_safety_doc)]

use super::instance::{getter_name, setter_name, Instance, Status, StatusKind};
use super::snapshot::Snapshot;
use super::state_machine::Call;
use crate::scene::variables::{Kind, Value};
use libc::{c_char, c_int, c_uint, c_void, size_t};
use std::collections::{BTreeMap, BTreeSet};
use std::ffi::{CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::Mutex;

/// fmi2Component.
pub type fmi2Component = *mut c_void;
/// fmi2ComponentEnvironment.
pub type fmi2ComponentEnvironment = *mut c_void;
/// fmi2FMUstate.
pub type fmi2FMUstate = *mut c_void;
/// fmi2ValueReference.
pub type fmi2ValueReference = c_uint;
/// fmi2Real.
pub type fmi2Real = f64;
/// fmi2Integer.
pub type fmi2Integer = c_int;
/// fmi2Boolean.
pub type fmi2Boolean = c_int;
/// fmi2String.
pub type fmi2String = *const c_char;
/// fmi2Byte.
pub type fmi2Byte = c_char;
/// fmi2Status.
pub type fmi2Status = c_int;
/// fmi2Type: 0 model exchange, 1 co-simulation.
pub type fmi2Type = c_int;
/// fmi2StatusKind.
pub type fmi2StatusKind = c_int;

/// fmi2CallbackLogger: `logger(env, instanceName, status, category, format, ...)`.
pub type fmi2CallbackLogger = unsafe extern "C" fn(
    fmi2ComponentEnvironment,
    fmi2String,
    fmi2Status,
    fmi2String,
    fmi2String,
    ...
);

/// fmi2CallbackFunctions.
#[repr(C)]
#[derive(Clone, Copy)]
pub struct fmi2CallbackFunctions {
    /// Message sink of the environment.
    pub logger: Option<fmi2CallbackLogger>,
    /// calloc-like allocator (not used: the unit allocates with Rust's allocator).
    pub allocateMemory: Option<unsafe extern "C" fn(size_t, size_t) -> *mut c_void>,
    /// Its free.
    pub freeMemory: Option<unsafe extern "C" fn(*mut c_void)>,
    /// Asynchronous step notification (not used: steps are synchronous).
    pub stepFinished: Option<unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2Status)>,
    /// Passed back to the logger.
    pub componentEnvironment: fmi2ComponentEnvironment,
}

const ERROR: fmi2Status = Status::Error as fmi2Status;
const TRUE: fmi2Boolean = 1;

static TYPES_PLATFORM: &[u8] = b"default\0";
static VERSION: &[u8] = b"2.0\0";

/// What a component pointer points at.
struct Component {
    instance: Instance,
    /// The strings last returned by fmi2GetString (valid until the next call).
    strings: Vec<CString>,
    /// The FMU states this instance handed out and has not freed, by the
    /// address an fmi2FMUstate carries; freed with the instance.
    states: BTreeMap<usize, Box<Snapshot>>,
    /// The last serialised state, by the address of its snapshot.
    serialized: Option<(usize, Vec<u8>)>,
}

/// The components that fmi2Instantiate returned and fmi2FreeInstance has not
/// freed, by address. A call on any other pointer (freed already, or never
/// one of this unit's) returns fmi2Error without touching it: a second
/// fmi2FreeInstance, or a call after it, cannot reach freed memory.
static LIVE: Mutex<BTreeSet<usize>> = Mutex::new(BTreeSet::new());

fn live() -> std::sync::MutexGuard<'static, BTreeSet<usize>> {
    // The set stays consistent if a holder panicked: it only inserts and removes.
    LIVE.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}

/// The environment's logger with what it needs, copied at instantiation.
struct Logger {
    logger: fmi2CallbackLogger,
    environment: fmi2ComponentEnvironment,
    name: CString,
}

// SAFETY: the environment's logger and its pointer are handed to the unit for
// the instance's lifetime; FMI lets an instance be used from any one thread at a time.
unsafe impl Send for Logger {}

impl Logger {
    fn send(&self, status: Status, category: &str, message: &str) {
        let category = CString::new(category).unwrap_or_default();
        let message = CString::new(message.replace('\0', "\\0")).unwrap_or_default();
        // SAFETY: the logger was given by the environment for this instance;
        // the format is "%s", so a % in the message arrives unchanged.
        unsafe {
            (self.logger)(
                self.environment,
                self.name.as_ptr(),
                status as fmi2Status,
                category.as_ptr(),
                c"%s".as_ptr(),
                message.as_ptr(),
            )
        }
    }
}

/// The text of a C string (None for NULL).
unsafe fn text(p: fmi2String) -> Option<String> {
    if p.is_null() {
        None
    } else {
        // SAFETY: the caller passes a NUL-terminated string.
        Some(unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
    }
}

/// A slice from a pointer and a length (empty for length 0, None for NULL with a length).
unsafe fn slice<'a, T>(p: *const T, n: size_t) -> Option<&'a [T]> {
    if n == 0 {
        Some(&[])
    } else if p.is_null() {
        None
    } else {
        // SAFETY: the caller passes n valid elements.
        Some(unsafe { std::slice::from_raw_parts(p, n) })
    }
}

unsafe fn slice_mut<'a, T>(p: *mut T, n: size_t) -> Option<&'a mut [T]> {
    if n == 0 {
        Some(&mut [])
    } else if p.is_null() {
        None
    } else {
        // SAFETY: the caller passes n writable elements.
        Some(unsafe { std::slice::from_raw_parts_mut(p, n) })
    }
}

fn panic_text(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        s.to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "panic".into()
    }
}

/// Runs `body` on the component behind `c`, catching panics.
unsafe fn with(
    c: fmi2Component,
    function: &str,
    body: impl FnOnce(&mut Component) -> Status,
) -> fmi2Status {
    if c.is_null() || !live().contains(&(c as usize)) {
        return ERROR;
    }
    // SAFETY: a live component is one that fmi2Instantiate returned and
    // fmi2FreeInstance has not freed; the environment calls it from one thread at a time.
    let component = unsafe { &mut *(c as *mut Component) };
    match catch_unwind(AssertUnwindSafe(|| body(component))) {
        Ok(status) => status as fmi2Status,
        Err(payload) => {
            let message = panic_text(payload.as_ref());
            let _ = catch_unwind(AssertUnwindSafe(|| {
                component.instance.panicked(function, &message)
            }));
            ERROR
        }
    }
}

/// Logs an fmi2FMUstate that is not a live state of this instance and returns fmi2Error.
fn not_a_state(instance: &Instance, function: &str) -> Status {
    instance.error(&format!(
        "{function}: FMUstate is not a live state of this instance (NULL, freed, or another instance's)"
    ))
}

/// Logs a NULL argument and returns fmi2Error.
fn null(instance: &Instance, function: &str, what: &str) -> Status {
    instance.error(&format!("{function}: {what} is NULL"))
}

#[no_mangle]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    TYPES_PLATFORM.as_ptr() as *const c_char
}

#[no_mangle]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    VERSION.as_ptr() as *const c_char
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Instantiate(
    instanceName: fmi2String,
    fmuType: fmi2Type,
    fmuGUID: fmi2String,
    fmuResourceLocation: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    loggingOn: fmi2Boolean,
) -> fmi2Component {
    let result = catch_unwind(AssertUnwindSafe(|| {
        if functions.is_null() {
            return std::ptr::null_mut();
        }
        // SAFETY: a non-NULL callback struct from the environment; copied here.
        let callbacks = unsafe { *functions };
        let Some(logger) = callbacks.logger else {
            return std::ptr::null_mut();
        };
        // SAFETY: NUL-terminated strings from the environment (or NULL).
        let name = unsafe { text(instanceName) }.unwrap_or_default();
        let sink = Logger {
            logger,
            environment: callbacks.componentEnvironment,
            name: CString::new(name.clone()).unwrap_or_default(),
        };
        if fmuType != 1 {
            sink.send(
                Status::Error,
                "logStatusError",
                &format!("fmi2Instantiate: fmuType {fmuType} requested; this unit is Co-Simulation (1) only"),
            );
            return std::ptr::null_mut();
        }
        // SAFETY: as above.
        let guid = unsafe { text(fmuGUID) }.unwrap_or_default();
        // SAFETY: as above.
        let Some(location) = (unsafe { text(fmuResourceLocation) }) else {
            sink.send(
                Status::Error,
                "logStatusError",
                "fmi2Instantiate: fmuResourceLocation is NULL",
            );
            return std::ptr::null_mut();
        };
        let sink: super::logging::LogSink =
            Box::new(move |status, category, message| sink.send(status, category, message));
        match Instance::instantiate(&name, &guid, &location, sink, loggingOn == TRUE) {
            Ok(instance) => {
                let c = Box::into_raw(Box::new(Component {
                    instance,
                    strings: Vec::new(),
                    states: BTreeMap::new(),
                    serialized: None,
                }));
                live().insert(c as usize);
                c as fmi2Component
            }
            Err(_) => std::ptr::null_mut(),
        }
    }));
    result.unwrap_or(std::ptr::null_mut())
}

#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    // Taken out of the live set first: it is freed once, whatever the caller does next.
    if c.is_null() || !live().remove(&(c as usize)) {
        return;
    }
    // SAFETY: a live component from fmi2Instantiate, now no longer live;
    // dropping it frees its states and joins the instance's worker threads.
    let _ = catch_unwind(AssertUnwindSafe(|| {
        drop(unsafe { Box::from_raw(c as *mut Component) })
    }));
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: fmi2Component,
    loggingOn: fmi2Boolean,
    nCategories: size_t,
    categories: *const fmi2String,
) -> fmi2Status {
    // SAFETY: see `with`; the category array holds nCategories strings.
    unsafe {
        with(c, "fmi2SetDebugLogging", |comp| {
            let Some(list) = slice(categories, nCategories) else {
                return null(&comp.instance, "fmi2SetDebugLogging", "categories");
            };
            let names: Vec<String> = list.iter().map(|&p| text(p).unwrap_or_default()).collect();
            comp.instance.set_debug_logging(loggingOn == TRUE, &names)
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: fmi2Component,
    toleranceDefined: fmi2Boolean,
    tolerance: fmi2Real,
    startTime: fmi2Real,
    stopTimeDefined: fmi2Boolean,
    stopTime: fmi2Real,
) -> fmi2Status {
    // SAFETY: see `with`.
    unsafe {
        with(c, "fmi2SetupExperiment", |comp| {
            comp.instance.setup_experiment(
                (toleranceDefined == TRUE).then_some(tolerance),
                startTime,
                (stopTimeDefined == TRUE).then_some(stopTime),
            )
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
    // SAFETY: see `with`.
    unsafe {
        with(c, "fmi2EnterInitializationMode", |comp| {
            comp.instance.enter_initialization_mode()
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
    // SAFETY: see `with`.
    unsafe {
        with(c, "fmi2ExitInitializationMode", |comp| {
            comp.instance.exit_initialization_mode()
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
    // SAFETY: see `with`.
    unsafe { with(c, "fmi2Terminate", |comp| comp.instance.terminate()) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
    // SAFETY: see `with`.
    unsafe { with(c, "fmi2Reset", |comp| comp.instance.reset()) }
}

/// The getters: `convert` writes one value into the caller's array.
unsafe fn get<T>(
    c: fmi2Component,
    kind: Kind,
    vr: *const fmi2ValueReference,
    nvr: size_t,
    value: *mut T,
    mut convert: impl FnMut(&mut Component, &mut T, Value),
) -> fmi2Status {
    let function = getter_name(kind);
    // SAFETY: see `with`; vr and value hold nvr elements.
    unsafe {
        with(c, function, |comp| {
            let (Some(vrs), Some(out)) = (slice(vr, nvr), slice_mut(value, nvr)) else {
                return null(&comp.instance, function, "vr or value");
            };
            let mut values = Vec::with_capacity(nvr);
            let status = comp.instance.get(kind, vrs, &mut |_, v| values.push(v));
            if status == Status::Ok {
                comp.strings.clear();
                for (slot, v) in out.iter_mut().zip(values) {
                    convert(comp, slot, v);
                }
            }
            status
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: size_t,
    value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: see `get`.
    unsafe {
        get(c, Kind::Real, vr, nvr, value, |_, slot, v| {
            if let Value::Real(x) = v {
                *slot = x;
            }
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: size_t,
    value: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: see `get`.
    unsafe {
        get(c, Kind::Integer, vr, nvr, value, |_, slot, v| {
            if let Value::Integer(x) = v {
                *slot = x.clamp(fmi2Integer::MIN as i64, fmi2Integer::MAX as i64) as fmi2Integer;
            }
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: size_t,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: see `get`.
    unsafe {
        get(c, Kind::Boolean, vr, nvr, value, |_, slot, v| {
            if let Value::Boolean(x) = v {
                *slot = x as fmi2Boolean;
            }
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: size_t,
    value: *mut fmi2String,
) -> fmi2Status {
    // SAFETY: see `get`; the strings stay valid until the next fmi2GetString.
    unsafe {
        get(c, Kind::String, vr, nvr, value, |comp, slot, v| {
            if let Value::String(s) = v {
                let s = CString::new(s.replace('\0', "")).unwrap_or_default();
                *slot = s.as_ptr();
                comp.strings.push(s);
            }
        })
    }
}

/// The setters: `convert` reads one value from the caller's array, or says
/// why it cannot (a NULL or non-UTF-8 string).
unsafe fn set<T>(
    c: fmi2Component,
    kind: Kind,
    vr: *const fmi2ValueReference,
    nvr: size_t,
    value: *const T,
    convert: impl Fn(&T) -> Result<Value, &'static str>,
) -> fmi2Status {
    let function = setter_name(kind);
    // SAFETY: see `with`; vr and value hold nvr elements.
    unsafe {
        with(c, function, |comp| {
            let (Some(vrs), Some(input)) = (slice(vr, nvr), slice(value, nvr)) else {
                return null(&comp.instance, function, "vr or value");
            };
            let mut values = Vec::with_capacity(nvr);
            for (k, x) in input.iter().enumerate() {
                match convert(x) {
                    Ok(v) => values.push(v),
                    Err(why) => {
                        return comp.instance.error(&format!(
                            "{function}: the value for {} {why}",
                            comp.instance.describe(vrs[k])
                        ))
                    }
                }
            }
            comp.instance.set(kind, vrs, &values)
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: size_t,
    value: *const fmi2Real,
) -> fmi2Status {
    // SAFETY: see `set`.
    unsafe { set(c, Kind::Real, vr, nvr, value, |&x| Ok(Value::Real(x))) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: size_t,
    value: *const fmi2Integer,
) -> fmi2Status {
    // SAFETY: see `set`.
    unsafe {
        set(c, Kind::Integer, vr, nvr, value, |&x| {
            Ok(Value::Integer(x as i64))
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: size_t,
    value: *const fmi2Boolean,
) -> fmi2Status {
    // SAFETY: see `set`.
    unsafe {
        set(c, Kind::Boolean, vr, nvr, value, |&x| {
            Ok(Value::Boolean(x != 0))
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: size_t,
    value: *const fmi2String,
) -> fmi2Status {
    // SAFETY: see `set`; each string is copied before the call returns.
    unsafe {
        set(c, Kind::String, vr, nvr, value, |&p| {
            if p.is_null() {
                return Err("is NULL");
            }
            // SAFETY: a non-NULL string from the environment is NUL-terminated.
            match CStr::from_ptr(p).to_str() {
                Ok(t) => Ok(Value::String(t.to_owned())),
                Err(_) => Err("is not valid UTF-8"),
            }
        })
    }
}

/// Puts `snapshot` into the caller's state: into the one `*FMUstate` names
/// if it is a live state of this instance (FMI lets a state be overwritten),
/// else into a new one whose address goes to `*FMUstate`.
fn store(comp: &mut Component, FMUstate: &mut fmi2FMUstate, snapshot: Snapshot) {
    let key = *FMUstate as usize;
    match comp.states.get_mut(&key) {
        Some(existing) => **existing = snapshot,
        None => {
            let boxed = Box::new(snapshot);
            let key = &*boxed as *const Snapshot as usize;
            comp.states.insert(key, boxed);
            *FMUstate = key as fmi2FMUstate;
        }
    }
    if comp.serialized.as_ref().is_some_and(|(p, _)| *p == key) {
        comp.serialized = None;
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetFMUstate(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: see `with`; FMUstate points at NULL or at a state of this unit.
    unsafe {
        with(c, "fmi2GetFMUstate", |comp| {
            if FMUstate.is_null() {
                return null(&comp.instance, "fmi2GetFMUstate", "FMUstate");
            }
            let snapshot = match comp.instance.snapshot() {
                Ok(s) => s,
                Err(status) => return status,
            };
            // SAFETY: FMUstate is non-NULL and points at the caller's fmi2FMUstate.
            store(comp, &mut *FMUstate, snapshot);
            Status::Ok
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status {
    // SAFETY: see `with` and `state_of`.
    unsafe {
        with(c, "fmi2SetFMUstate", |comp| {
            match comp.states.get(&(FMUstate as usize)) {
                Some(snapshot) => comp.instance.restore(snapshot),
                None => not_a_state(&comp.instance, "fmi2SetFMUstate"),
            }
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2FreeFMUstate(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: see `with`; the state is freed once and the caller's pointer cleared.
    unsafe {
        with(c, "fmi2FreeFMUstate", |comp| {
            if FMUstate.is_null() {
                return null(&comp.instance, "fmi2FreeFMUstate", "FMUstate");
            }
            // SAFETY: FMUstate is non-NULL and points at the caller's fmi2FMUstate.
            let state = &mut *FMUstate;
            if state.is_null() {
                return Status::Ok;
            }
            let key = *state as usize;
            if comp.states.remove(&key).is_none() {
                return not_a_state(&comp.instance, "fmi2FreeFMUstate");
            }
            if comp.serialized.as_ref().is_some_and(|(p, _)| *p == key) {
                comp.serialized = None;
            }
            *state = std::ptr::null_mut();
            Status::Ok
        })
    }
}

/// The bytes of a state, serialised once and kept for the copy that follows.
fn serialized<'a>(
    comp: &'a mut Component,
    state: fmi2FMUstate,
    function: &str,
) -> Result<&'a [u8], Status> {
    let key = state as usize;
    let Some(snapshot) = comp.states.get(&key) else {
        return Err(not_a_state(&comp.instance, function));
    };
    if comp.serialized.as_ref().is_none_or(|(p, _)| *p != key) {
        let bytes = comp.instance.serialize(snapshot)?;
        comp.serialized = Some((key, bytes));
    }
    Ok(&comp.serialized.as_ref().expect("set above").1)
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    size: *mut size_t,
) -> fmi2Status {
    // SAFETY: see `with`.
    unsafe {
        with(c, "fmi2SerializedFMUstateSize", |comp| {
            if size.is_null() {
                return null(&comp.instance, "fmi2SerializedFMUstateSize", "size");
            }
            match serialized(comp, FMUstate, "fmi2SerializedFMUstateSize") {
                Ok(bytes) => {
                    *size = bytes.len();
                    Status::Ok
                }
                Err(s) => s,
            }
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    serializedState: *mut fmi2Byte,
    size: size_t,
) -> fmi2Status {
    // SAFETY: see `with`; serializedState has room for size bytes.
    unsafe {
        with(c, "fmi2SerializeFMUstate", |comp| {
            let bytes = match serialized(comp, FMUstate, "fmi2SerializeFMUstate") {
                Ok(b) => b.to_vec(),
                Err(s) => return s,
            };
            if bytes.len() > size {
                return comp.instance.error(&format!(
                    "fmi2SerializeFMUstate: the buffer of {size} bytes is smaller than the state ({} bytes)",
                    bytes.len()
                ));
            }
            let Some(out) = slice_mut(serializedState as *mut u8, bytes.len()) else {
                return null(&comp.instance, "fmi2SerializeFMUstate", "serializedState");
            };
            out.copy_from_slice(&bytes);
            Status::Ok
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: fmi2Component,
    serializedState: *const fmi2Byte,
    size: size_t,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: see `with`; serializedState holds size bytes.
    unsafe {
        with(c, "fmi2DeSerializeFMUstate", |comp| {
            let (Some(bytes), false) = (
                slice(serializedState as *const u8, size),
                FMUstate.is_null(),
            ) else {
                return null(
                    &comp.instance,
                    "fmi2DeSerializeFMUstate",
                    "serializedState or FMUstate",
                );
            };
            let snapshot = match comp.instance.deserialize(bytes) {
                Ok(s) => s,
                Err(status) => return status,
            };
            // SAFETY: FMUstate is non-NULL and points at the caller's fmi2FMUstate.
            store(comp, &mut *FMUstate, snapshot);
            Status::Ok
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: fmi2Component,
    _vUnknown_ref: *const fmi2ValueReference,
    _nUnknown: size_t,
    _vKnown_ref: *const fmi2ValueReference,
    _nKnown: size_t,
    _dvKnown: *const fmi2Real,
    _dvUnknown: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: see `with`.
    unsafe {
        with(c, "fmi2GetDirectionalDerivative", |comp| {
            comp.instance.unsupported(
                Call::GetDirectionalDerivative,
                "fmi2GetDirectionalDerivative",
                "providesDirectionalDerivative is false",
            )
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: size_t,
    _order: *const fmi2Integer,
    _value: *const fmi2Real,
) -> fmi2Status {
    // SAFETY: see `with`.
    unsafe {
        with(c, "fmi2SetRealInputDerivatives", |comp| {
            comp.instance.unsupported(
                Call::SetRealInputDerivatives,
                "fmi2SetRealInputDerivatives",
                "canInterpolateInputs is false",
            )
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: size_t,
    _order: *const fmi2Integer,
    _value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: see `with`.
    unsafe {
        with(c, "fmi2GetRealOutputDerivatives", |comp| {
            comp.instance.unsupported(
                Call::GetRealOutputDerivatives,
                "fmi2GetRealOutputDerivatives",
                "maxOutputDerivativeOrder is 0",
            )
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2DoStep(
    c: fmi2Component,
    currentCommunicationPoint: fmi2Real,
    communicationStepSize: fmi2Real,
    _noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
) -> fmi2Status {
    // SAFETY: see `with`.
    unsafe {
        with(c, "fmi2DoStep", |comp| {
            comp.instance
                .do_step(currentCommunicationPoint, communicationStepSize)
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
    // SAFETY: see `with`.
    unsafe { with(c, "fmi2CancelStep", |comp| comp.instance.cancel_step()) }
}

/// The status getters.
unsafe fn status_of<T>(
    c: fmi2Component,
    function: &str,
    kind: fmi2StatusKind,
    value: *mut T,
    convert: impl Fn(Value) -> Option<T>,
) -> fmi2Status {
    // SAFETY: see `with`; value points at one T.
    unsafe {
        with(c, function, |comp| {
            if value.is_null() {
                return null(&comp.instance, function, "value");
            }
            let kind = match kind {
                0 => StatusKind::DoStepStatus,
                1 => StatusKind::PendingStatus,
                2 => StatusKind::LastSuccessfulTime,
                3 => StatusKind::Terminated,
                other => {
                    return comp
                        .instance
                        .error(&format!("{function}: unknown status kind {other}"))
                }
            };
            match comp.instance.status(kind, function) {
                Ok(v) => match convert(v) {
                    Some(x) => {
                        *value = x;
                        Status::Ok
                    }
                    None => comp
                        .instance
                        .discard(&format!("{function}: {kind:?} is not of this type")),
                },
                Err(s) => s,
            }
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Status,
) -> fmi2Status {
    // SAFETY: see `status_of`.
    unsafe { status_of(c, "fmi2GetStatus", s, value, |_| None) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: see `status_of`.
    unsafe {
        status_of(c, "fmi2GetRealStatus", s, value, |v| match v {
            Value::Real(x) => Some(x),
            _ => None,
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: see `status_of`.
    unsafe { status_of(c, "fmi2GetIntegerStatus", s, value, |_| None) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: see `status_of`.
    unsafe {
        status_of(c, "fmi2GetBooleanStatus", s, value, |v| match v {
            Value::Boolean(x) => Some(x as fmi2Boolean),
            _ => None,
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2String,
) -> fmi2Status {
    // SAFETY: see `status_of`.
    unsafe { status_of(c, "fmi2GetStringStatus", s, value, |_| None) }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::Mutex;

    /// A logger with the fixed arguments of the "%s" call this unit makes.
    unsafe extern "C" fn record(
        environment: fmi2ComponentEnvironment,
        _name: fmi2String,
        _status: fmi2Status,
        _category: fmi2String,
        format: fmi2String,
        message: fmi2String,
    ) {
        // SAFETY: the test passes a Mutex<Vec<String>> as the environment.
        let log = unsafe { &*(environment as *const Mutex<Vec<String>>) };
        let format = unsafe { CStr::from_ptr(format) }
            .to_string_lossy()
            .into_owned();
        let message = unsafe { CStr::from_ptr(message) }
            .to_string_lossy()
            .into_owned();
        log.lock().unwrap().push(format!("{format}|{message}"));
    }

    #[test]
    fn a_panic_inside_a_call_becomes_fmi2error_and_a_log_line() {
        let dir = std::env::temp_dir().join(format!("mpldd-abi-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let text = std::fs::read_to_string("cases/falling_blob.toml").unwrap();
        std::fs::write(dir.join(super::super::instance::SCENE_FILE), &text).unwrap();
        let log = Mutex::new(Vec::<String>::new());
        let callbacks = fmi2CallbackFunctions {
            // SAFETY: on the platforms this unit supports, a variadic call whose
            // arguments are the fixed ones reaches this function unchanged.
            logger: Some(unsafe {
                std::mem::transmute::<
                    unsafe extern "C" fn(
                        fmi2ComponentEnvironment,
                        fmi2String,
                        fmi2Status,
                        fmi2String,
                        fmi2String,
                        fmi2String,
                    ),
                    fmi2CallbackLogger,
                >(record)
            }),
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: &log as *const _ as *mut c_void,
        };
        let name = CString::new("panics").unwrap();
        let guid = CString::new(crate::fmi::model_description::guid(&text)).unwrap();
        let location = CString::new(format!("file://{}", dir.display())).unwrap();
        // SAFETY: valid strings and callbacks that outlive the instance.
        let c = unsafe {
            fmi2Instantiate(
                name.as_ptr(),
                1,
                guid.as_ptr(),
                location.as_ptr(),
                &callbacks,
                0,
                0,
            )
        };
        assert!(!c.is_null());
        // SAFETY: c is the live instance just made.
        let status = unsafe { with(c, "fmi2Test", |_| panic!("boom 100%")) };
        assert_eq!(status, ERROR);
        let component = unsafe { &*(c as *const Component) };
        assert_eq!(
            component.instance.state(),
            super::super::state_machine::State::Error
        );
        let lines = log.lock().unwrap().clone();
        assert!(
            lines.iter().any(|l| l == "%s|fmi2Test: internal error: boom 100%; fmi2Reset or fmi2SetFMUstate to continue"),
            "{lines:?}"
        );
        // SAFETY: c is live; reset then free it.
        unsafe {
            assert_eq!(fmi2Reset(c), 0);
            fmi2FreeInstance(c);
        }
    }
}
