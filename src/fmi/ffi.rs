//! The C boundary: every exported fmi2 function checks its pointers, runs the safe
//! [`Instance`] method inside one panic boundary ([`boundary`]) and forwards the messages to
//! the importer's logger. Nothing here knows any physics.

use super::instance::{Category, FmiError, FmiResult, Instance, Interface, Phase};
use super::types::*;
use crate::model::params::{VarKind, GUID};
use std::collections::BTreeSet;
use std::ffi::{c_char, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::Mutex;

const COMPONENT_MAGIC: u64 = 0x4859_4452_4f57_4156; // "HYDROWAV"
const STATE_MAGIC: u64 = 0x4859_4457_5354_4154;
/// Larger arrays than this are certainly a caller's mistake (the FMU has ~80 variables).
const MAX_ARRAY: usize = 1 << 20;

/// The importer's logger: FMI 2.0's variadic one or FMI 3.0's, with the environment to pass.
#[derive(Clone, Copy)]
pub(super) enum Logger {
    Fmi2(fmi2CallbackLogger, fmi2ComponentEnvironment),
    Fmi3(super::types3::fmi3LogMessageCallback, *mut std::ffi::c_void),
}

pub(super) struct Component {
    magic: u64,
    /// Set when a call panicked: the instance may be half-updated, so only fmi2FreeInstance
    /// is allowed from then on.
    poisoned: bool,
    instance: Instance,
    logger: Logger,
}

/// A new component for the importer, as the pointer it keeps.
pub(super) fn new_component(instance: Instance, logger: Logger) -> *mut std::ffi::c_void {
    Box::into_raw(Box::new(Component {
        magic: COMPONENT_MAGIC,
        poisoned: false,
        instance,
        logger,
    })) as *mut std::ffi::c_void
}

/// # Safety
/// `c` is null or a pointer this library returned and the importer has not freed.
pub(super) unsafe fn free_component(c: *mut std::ffi::c_void) {
    if c.is_null() {
        return;
    }
    let comp = c as *mut Component;
    if (*comp).magic != COMPONENT_MAGIC {
        return;
    }
    (*comp).magic = 0;
    let _ = catch_unwind(AssertUnwindSafe(|| drop(Box::from_raw(comp))));
}

struct StateBox {
    magic: u64,
    bytes: Vec<u8>,
}

/// Every FMU state this library handed out and has not freed. A pointer is looked up here
/// before it is ever dereferenced, so a host's stray or freed pointer is refused, not followed.
static LIVE_STATES: Mutex<BTreeSet<usize>> = Mutex::new(BTreeSet::new());

fn live_states() -> std::sync::MutexGuard<'static, BTreeSet<usize>> {
    // A panic while holding the lock cannot leave the set inconsistent (single insert/remove).
    LIVE_STATES.lock().unwrap_or_else(|e| e.into_inner())
}

/// A new FMU state, registered.
fn new_state(bytes: Vec<u8>) -> fmi2FMUstate {
    let p = Box::into_raw(Box::new(StateBox {
        magic: STATE_MAGIC,
        bytes,
    }));
    live_states().insert(p as usize);
    p as fmi2FMUstate
}

fn status_of(cat: Category) -> fmi2Status {
    match cat {
        Category::Error => FMI2_ERROR,
        Category::Fatal => FMI2_FATAL,
        Category::Warning => FMI2_WARNING,
        _ => FMI2_OK,
    }
}

fn c_string(s: &str) -> CString {
    CString::new(s.replace('\0', " ")).unwrap_or_default()
}

pub(super) fn emit(logger: Logger, name: &str, cat: Category, msg: &str) {
    emit_as(logger, name, status_of(cat), cat, msg)
}

/// One message to the importer's logger, under `cat` with the given status.
fn emit_as(logger: Logger, name: &str, status: fmi2Status, cat: Category, msg: &str) {
    let (name_c, category, text) = (c_string(name), c_string(cat.name()), c_string(msg));
    match logger {
        Logger::Fmi2(Some(log), env) => {
            // SAFETY: the importer gave this logger in fmi2Instantiate; "%s" keeps the message
            // from being read as a format string.
            unsafe {
                log(
                    env,
                    name_c.as_ptr(),
                    status,
                    category.as_ptr(),
                    c"%s".as_ptr(),
                    text.as_ptr(),
                );
            }
        }
        Logger::Fmi3(Some(log), env) => {
            // SAFETY: the importer gave this callback when it instantiated.
            unsafe { log(env, status, category.as_ptr(), text.as_ptr()) };
        }
        _ => {}
    }
}

fn flush_log(comp: &mut Component) {
    // Most calls log nothing: keep the buffer then (taking it would free it).
    if comp.instance.pending_log.is_empty() {
        return;
    }
    for (cat, msg) in std::mem::take(&mut comp.instance.pending_log) {
        emit(comp.logger, &comp.instance.name, cat, &msg);
    }
}

fn panic_message(p: &Box<dyn std::any::Any + Send>) -> String {
    p.downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into())
}

/// Checks the component pointer, runs `f` behind the panic boundary, logs and maps the result.
pub(super) fn boundary(
    c: *mut std::ffi::c_void,
    function: &'static str,
    f: impl FnOnce(&mut Instance) -> FmiResult<()>,
) -> fmi2Status {
    if c.is_null() {
        return FMI2_ERROR;
    }
    // SAFETY: a non-null component is one this library returned from fmi2Instantiate and the
    // importer has not freed (the standard's contract); the magic catches some misuse.
    let comp = unsafe { &mut *(c as *mut Component) };
    if comp.magic != COMPONENT_MAGIC {
        return FMI2_ERROR;
    }
    if comp.poisoned {
        comp.instance.pending_log.push((
            Category::Error,
            format!("{function}: refused: an earlier call failed inside the FMU (internal error); only fmi2FreeInstance is allowed now"),
        ));
        flush_log(comp);
        return FMI2_ERROR;
    }
    let result = catch_unwind(AssertUnwindSafe(|| {
        comp.instance.require(function)?;
        f(&mut comp.instance)
    }));
    let status = match result {
        Ok(Ok(())) => FMI2_OK,
        Ok(Err(FmiError { discard, message })) => {
            let cat = if discard {
                Category::Warning
            } else {
                Category::Error
            };
            let text = if message.starts_with(function) {
                message
            } else {
                format!("{function}: {message}")
            };
            comp.instance.pending_log.push((cat, text));
            if discard {
                FMI2_DISCARD
            } else {
                FMI2_ERROR
            }
        }
        Err(p) => {
            comp.poisoned = true;
            comp.instance.pending_log.push((
                Category::Error,
                format!(
                    "{function}: internal error: {}; the instance is unusable now (only fmi2FreeInstance)",
                    panic_message(&p)
                ),
            ));
            FMI2_ERROR
        }
    };
    // The call itself is logged after it ran, with the status it returned.
    if comp.instance.enabled.contains(&Category::Calls) {
        let name = comp.instance.name.clone();
        emit_as(comp.logger, &name, status, Category::Calls, function);
    }
    flush_log(comp);
    status
}

/// # Safety
/// `p` is null or a NUL-terminated string.
pub(super) unsafe fn str_arg(p: fmi2String) -> Option<String> {
    if p.is_null() {
        None
    } else {
        Some(CStr::from_ptr(p).to_string_lossy().into_owned())
    }
}

/// Checks an (array pointer, length) pair; `n == 0` accepts a null pointer.
pub(super) fn check_array<T>(p: *const T, n: usize, what: &str) -> FmiResult<()> {
    if n > MAX_ARRAY {
        return Err(FmiError::error(format!(
            "{what}: n = {n} is larger than any array this FMU takes"
        )));
    }
    if n > 0 && p.is_null() {
        return Err(FmiError::error(format!(
            "{what} is a null pointer with n = {n}"
        )));
    }
    Ok(())
}

/// # Safety
/// `p` points to `n` valid values when `n > 0` (checked non-null by `check_array`).
pub(super) unsafe fn slice<'a, T>(p: *const T, n: usize) -> &'a [T] {
    if n == 0 {
        &[]
    } else {
        std::slice::from_raw_parts(p, n)
    }
}

#[no_mangle]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

#[no_mangle]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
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
    let made = catch_unwind(|| {
        let (logger, env) = if functions.is_null() {
            (None, std::ptr::null_mut())
        } else {
            ((*functions).logger, (*functions).component_environment)
        };
        let name = str_arg(instanceName);
        let refuse = |msg: &str| {
            emit(
                Logger::Fmi2(logger, env),
                name.as_deref().unwrap_or("HydroWave"),
                Category::Error,
                msg,
            );
            std::ptr::null_mut()
        };
        let Some(name) = name.clone() else {
            return refuse("fmi2Instantiate: instanceName is null");
        };
        let interface = match fmuType {
            FMI2_CO_SIMULATION => Interface::CoSimulation,
            FMI2_MODEL_EXCHANGE => Interface::ModelExchange,
            _ => {
                return refuse(&format!(
                    "fmi2Instantiate: fmuType = {fmuType}; this FMU supports Model Exchange (0) and Co-Simulation (1)"
                ))
            }
        };
        match str_arg(fmuGUID) {
            Some(g) if g == GUID => {}
            Some(g) => {
                return refuse(&format!(
                    "fmi2Instantiate: GUID {g} does not match this FMU's {GUID}"
                ))
            }
            None => return refuse("fmi2Instantiate: fmuGUID is null"),
        }
        let resources = str_arg(fmuResourceLocation).unwrap_or_default();
        let start = match super::resources::start_values(&resources) {
            Ok(p) => p,
            Err(e) => {
                return refuse(&format!(
                    "fmi2Instantiate: the FMU's start values are unusable: {e}"
                ))
            }
        };
        let instance = Instance::new(&name, interface, &resources, loggingOn != FMI2_FALSE, start);
        new_component(instance, Logger::Fmi2(logger, env))
    });
    made.unwrap_or(std::ptr::null_mut())
}

/// # Safety
/// `c` is null or a live component of this library.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    free_component(c)
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: fmi2Component,
    loggingOn: fmi2Boolean,
    nCategories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    boundary(c, "fmi2SetDebugLogging", |inst| {
        check_array(categories, nCategories, "categories")?;
        let names = slice(categories, nCategories)
            .iter()
            .map(|&p| str_arg(p).ok_or_else(|| FmiError::error("a category name is null")))
            .collect::<FmiResult<Vec<_>>>()?;
        inst.set_debug_logging(loggingOn != FMI2_FALSE, &names)
    })
}

#[no_mangle]
pub extern "C" fn fmi2SetupExperiment(
    c: fmi2Component,
    toleranceDefined: fmi2Boolean,
    tolerance: fmi2Real,
    startTime: fmi2Real,
    stopTimeDefined: fmi2Boolean,
    stopTime: fmi2Real,
) -> fmi2Status {
    boundary(c, "fmi2SetupExperiment", |inst| {
        inst.setup_experiment(
            (toleranceDefined != FMI2_FALSE).then_some(tolerance),
            startTime,
            (stopTimeDefined != FMI2_FALSE).then_some(stopTime),
        )
    })
}

#[no_mangle]
pub extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
    boundary(c, "fmi2EnterInitializationMode", |inst| {
        inst.enter_initialization_mode()
    })
}

#[no_mangle]
pub extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
    boundary(c, "fmi2ExitInitializationMode", |inst| {
        inst.exit_initialization_mode()
    })
}

#[no_mangle]
pub extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
    boundary(c, "fmi2Terminate", |inst| inst.terminate())
}

#[no_mangle]
pub extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
    boundary(c, "fmi2Reset", |inst| {
        inst.reset();
        Ok(())
    })
}

/// # Safety
/// `vr` and `value` point to `nvr` elements.
pub(super) unsafe fn get_numbers<T: Copy>(
    c: fmi2Component,
    function: &'static str,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut T,
    kind: VarKind,
    convert: fn(f64) -> T,
) -> fmi2Status {
    boundary(c, function, |inst| {
        check_array(vr, nvr, "vr")?;
        check_array(value as *const T, nvr, "value")?;
        // SAFETY: `value` holds `nvr` elements (checked non-null above), i < nvr.
        inst.get_values(slice(vr, nvr), kind, function, |i, v| {
            *value.add(i) = convert(v)
        })
    })
}

/// # Safety
/// `vr` and `value` point to `nvr` elements.
pub(super) unsafe fn set_numbers<T: Copy>(
    c: fmi2Component,
    function: &'static str,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const T,
    kind: VarKind,
    convert: fn(T) -> f64,
) -> fmi2Status {
    boundary(c, function, |inst| {
        check_array(vr, nvr, "vr")?;
        check_array(value, nvr, "value")?;
        let vals: Vec<f64> = slice(value, nvr).iter().map(|&v| convert(v)).collect();
        inst.set_values(slice(vr, nvr), &vals, kind, function)
    })
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    get_numbers(c, "fmi2GetReal", vr, nvr, value, VarKind::Real, |v| v)
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    get_numbers(c, "fmi2GetInteger", vr, nvr, value, VarKind::Integer, |v| {
        v as fmi2Integer
    })
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    set_numbers(c, "fmi2SetReal", vr, nvr, value, VarKind::Real, |v| v)
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    set_numbers(c, "fmi2SetInteger", vr, nvr, value, VarKind::Integer, |v| {
        v as f64
    })
}

/// The FMU has no Boolean or String variables: only empty calls succeed.
pub(super) fn no_variables_of_type(
    inst: &mut Instance,
    function: &'static str,
    vr: *const fmi2ValueReference,
    nvr: usize,
) -> FmiResult<()> {
    check_array(vr, nvr, "vr")?;
    inst.require(function)?;
    if nvr > 0 {
        // SAFETY: checked non-null with nvr > 0.
        let first = unsafe { *vr };
        return Err(FmiError::error(format!(
            "{function}: unknown value reference {first}: this FMU has no variables of this type"
        )));
    }
    Ok(())
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    _value: *mut fmi2Boolean,
) -> fmi2Status {
    boundary(c, "fmi2GetBoolean", |inst| {
        no_variables_of_type(inst, "fmi2GetBoolean", vr, nvr)
    })
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    _value: *const fmi2Boolean,
) -> fmi2Status {
    boundary(c, "fmi2SetBoolean", |inst| {
        no_variables_of_type(inst, "fmi2SetBoolean", vr, nvr)
    })
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    _value: *mut fmi2String,
) -> fmi2Status {
    boundary(c, "fmi2GetString", |inst| {
        no_variables_of_type(inst, "fmi2GetString", vr, nvr)
    })
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    _value: *const fmi2String,
) -> fmi2Status {
    boundary(c, "fmi2SetString", |inst| {
        no_variables_of_type(inst, "fmi2SetString", vr, nvr)
    })
}

/// # Safety
/// Any pointer: it is dereferenced only if this library handed it out and has not freed it.
unsafe fn state_box<'a>(state: fmi2FMUstate) -> FmiResult<&'a mut StateBox> {
    if state.is_null() {
        return Err(FmiError::error("FMUstate is null"));
    }
    if !live_states().contains(&(state as usize)) {
        return Err(FmiError::error(format!(
            "FMUstate {state:p} was not made by this FMU or was already freed"
        )));
    }
    let b = &mut *(state as *mut StateBox);
    if b.magic != STATE_MAGIC {
        return Err(FmiError::error(
            "FMUstate was not made by this FMU or was freed",
        ));
    }
    Ok(b)
}

/// The FMU-state functions of both standards, on `*mut c_void` states (fmi2FMUstate and
/// fmi3FMUState are both that).
pub(super) mod states {
    use super::*;
    type State = *mut std::ffi::c_void;

    /// # Safety
    /// `out` is null or points to a state pointer the importer owns.
    pub unsafe fn get(inst: &Instance, out: *mut State) -> FmiResult<()> {
        if out.is_null() {
            return Err(FmiError::error("FMUstate pointer is null"));
        }
        let bytes = inst.serialize();
        if (*out).is_null() {
            *out = new_state(bytes);
        } else {
            state_box(*out)?.bytes = bytes;
        }
        Ok(())
    }

    /// # Safety
    /// Any pointer: only states this library handed out are followed.
    pub unsafe fn set(inst: &mut Instance, state: State) -> FmiResult<()> {
        let b = state_box(state)?;
        inst.deserialize(&b.bytes)
    }

    /// # Safety
    /// `state` is null or points to a state pointer the importer owns.
    pub unsafe fn free(state: *mut State) -> FmiResult<()> {
        if state.is_null() {
            return Err(FmiError::error("FMUstate pointer is null"));
        }
        if (*state).is_null() {
            return Ok(());
        }
        let b = state_box(*state)?;
        b.magic = 0;
        live_states().remove(&(*state as usize));
        drop(Box::from_raw(b as *mut StateBox));
        *state = std::ptr::null_mut();
        Ok(())
    }

    /// # Safety
    /// `size` is null or writable.
    pub unsafe fn size(state: State, size: *mut usize) -> FmiResult<()> {
        if size.is_null() {
            return Err(FmiError::error("size pointer is null"));
        }
        *size = state_box(state)?.bytes.len();
        Ok(())
    }

    /// # Safety
    /// `buffer` points to `size` writable bytes.
    pub unsafe fn serialize(state: State, buffer: *mut u8, size: usize) -> FmiResult<()> {
        let b = state_box(state)?;
        check_array(buffer as *const u8, size, "serializedState")?;
        if size < b.bytes.len() {
            return Err(FmiError::error(format!(
                "serializedState has {size} bytes; the state needs {}",
                b.bytes.len()
            )));
        }
        std::ptr::copy_nonoverlapping(b.bytes.as_ptr(), buffer, b.bytes.len());
        Ok(())
    }

    /// # Safety
    /// `buffer` points to `size` bytes; `out` is null or points to a state pointer.
    pub unsafe fn deserialize(buffer: *const u8, size: usize, out: *mut State) -> FmiResult<()> {
        if out.is_null() {
            return Err(FmiError::error("FMUstate pointer is null"));
        }
        if size > (1 << 28) {
            return Err(FmiError::error(format!(
                "serialized state of {size} bytes is far larger than this FMU writes"
            )));
        }
        check_array(buffer, size, "serializedState")?;
        let bytes = slice(buffer, size).to_vec();
        crate::fmi::state::decode(&bytes).map_err(|e| FmiError::error(e.0))?;
        if (*out).is_null() {
            *out = new_state(bytes);
        } else {
            state_box(*out)?.bytes = bytes;
        }
        Ok(())
    }
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetFMUstate(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    boundary(c, "fmi2GetFMUstate", |inst| states::get(inst, FMUstate))
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status {
    boundary(c, "fmi2SetFMUstate", |inst| states::set(inst, FMUstate))
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeFMUstate(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    boundary(c, "fmi2FreeFMUstate", |_| states::free(FMUstate))
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
#[no_mangle]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    boundary(c, "fmi2SerializedFMUstateSize", |_| {
        states::size(FMUstate, size)
    })
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
#[no_mangle]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    serializedState: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    boundary(c, "fmi2SerializeFMUstate", |_| {
        states::serialize(FMUstate, serializedState as *mut u8, size)
    })
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
#[no_mangle]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: fmi2Component,
    serializedState: *const fmi2Byte,
    size: usize,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    boundary(c, "fmi2DeSerializeFMUstate", |_| {
        states::deserialize(serializedState as *const u8, size, FMUstate)
    })
}

pub(super) fn unsupported(c: fmi2Component, function: &'static str, why: &str) -> fmi2Status {
    boundary(c, function, |_| {
        Err(FmiError::error(format!("not supported: {why}")))
    })
}

#[no_mangle]
pub extern "C" fn fmi2SetRealInputDerivatives(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *const fmi2Real,
) -> fmi2Status {
    unsupported(
        c,
        "fmi2SetRealInputDerivatives",
        "canInterpolateInputs is false (inputs are held)",
    )
}

#[no_mangle]
pub extern "C" fn fmi2GetRealOutputDerivatives(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *mut fmi2Real,
) -> fmi2Status {
    unsupported(
        c,
        "fmi2GetRealOutputDerivatives",
        "maxOutputDerivativeOrder is 0",
    )
}

#[no_mangle]
pub extern "C" fn fmi2DoStep(
    c: fmi2Component,
    currentCommunicationPoint: fmi2Real,
    communicationStepSize: fmi2Real,
    _noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
) -> fmi2Status {
    boundary(c, "fmi2DoStep", |inst| {
        inst.do_step(currentCommunicationPoint, communicationStepSize)
    })
}

#[no_mangle]
pub extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
    unsupported(c, "fmi2CancelStep", "fmi2DoStep never returns fmi2Pending")
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Status,
) -> fmi2Status {
    boundary(c, "fmi2GetStatus", |inst| {
        inst.require("fmi2GetStatus")?;
        if value.is_null() {
            return Err(FmiError::error("value pointer is null"));
        }
        match s {
            FMI2_DO_STEP_STATUS => {
                *value = if inst.phase == Phase::StepFailed {
                    FMI2_DISCARD
                } else {
                    FMI2_OK
                };
                Ok(())
            }
            _ => Err(FmiError::error(format!(
                "fmi2GetStatus: status kind {s} is not available (only fmi2DoStepStatus)"
            ))),
        }
    })
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    boundary(c, "fmi2GetRealStatus", |inst| {
        inst.require("fmi2GetRealStatus")?;
        if value.is_null() {
            return Err(FmiError::error("value pointer is null"));
        }
        match s {
            FMI2_LAST_SUCCESSFUL_TIME => {
                *value = inst.last_successful_time;
                Ok(())
            }
            _ => Err(FmiError::error(format!(
                "fmi2GetRealStatus: status kind {s} is not available (only fmi2LastSuccessfulTime)"
            ))),
        }
    })
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    _value: *mut fmi2Integer,
) -> fmi2Status {
    unsupported(
        c,
        "fmi2GetIntegerStatus",
        &format!("no integer status (kind {s})"),
    )
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    boundary(c, "fmi2GetBooleanStatus", |inst| {
        inst.require("fmi2GetBooleanStatus")?;
        if value.is_null() {
            return Err(FmiError::error("value pointer is null"));
        }
        match s {
            FMI2_TERMINATED => {
                *value = FMI2_FALSE;
                Ok(())
            }
            _ => Err(FmiError::error(format!(
                "fmi2GetBooleanStatus: status kind {s} is not available (only fmi2Terminated)"
            ))),
        }
    })
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    _value: *mut fmi2String,
) -> fmi2Status {
    unsupported(
        c,
        "fmi2GetStringStatus",
        &format!("no string status (kind {s})"),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn instantiate() -> fmi2Component {
        let name = c"boundary-test";
        let guid = CString::new(GUID).expect("GUID has no NUL");
        // SAFETY: valid C strings; a null callback table means no logger.
        let c = unsafe {
            fmi2Instantiate(
                name.as_ptr(),
                FMI2_CO_SIMULATION,
                guid.as_ptr(),
                c"".as_ptr(),
                std::ptr::null(),
                FMI2_FALSE,
                FMI2_FALSE,
            )
        };
        assert!(!c.is_null());
        c
    }

    fn errors(c: fmi2Component) -> Vec<String> {
        // SAFETY: a live component of this library.
        let comp = unsafe { &*(c as *const Component) };
        comp.instance
            .pending_log
            .iter()
            .map(|m| m.1.clone())
            .collect()
    }

    #[test]
    fn a_caught_panic_poisons_the_instance_until_it_is_freed() {
        let c = instantiate();
        // The test-only trigger: a call whose body panics inside the boundary.
        let status = boundary(c, "fmi2EnterInitializationMode", |_| panic!("test trigger"));
        assert_eq!(status, FMI2_ERROR);
        assert!(
            errors(c).is_empty(),
            "the message went to the (absent) logger"
        );
        // SAFETY: a live component.
        assert!(unsafe { (*(c as *const Component)).poisoned });
        for status in [
            fmi2EnterInitializationMode(c),
            fmi2Reset(c),
            fmi2DoStep(c, 0.0, 1e-3, FMI2_TRUE),
        ] {
            assert_eq!(status, FMI2_ERROR);
        }
        // SAFETY: the component is live; freeing it is the one call still allowed.
        unsafe { fmi2FreeInstance(c) };
    }

    #[test]
    fn foreign_and_freed_state_pointers_are_refused_not_followed() {
        let c = instantiate();
        // A pointer into memory that is no FMU state (one released validator passes such).
        let mut junk = [0xA5u8; 64];
        let mut foreign = junk.as_mut_ptr() as fmi2FMUstate;
        let mut size = 0usize;
        let mut buf = [0u8; 16];
        // SAFETY: every call below must refuse the pointer without dereferencing it.
        unsafe {
            assert_eq!(fmi2SetFMUstate(c, foreign), FMI2_ERROR);
            assert_eq!(
                fmi2SerializedFMUstateSize(c, foreign, &mut size),
                FMI2_ERROR
            );
            assert_eq!(
                fmi2SerializeFMUstate(c, foreign, buf.as_mut_ptr() as *mut fmi2Byte, 16),
                FMI2_ERROR
            );
            assert_eq!(fmi2GetFMUstate(c, &mut foreign), FMI2_ERROR);
            assert_eq!(fmi2FreeFMUstate(c, &mut foreign), FMI2_ERROR);
            assert_eq!(
                foreign,
                junk.as_mut_ptr() as fmi2FMUstate,
                "a refused free leaves the pointer"
            );
            let mut state: fmi2FMUstate = std::ptr::null_mut();
            assert_eq!(fmi2GetFMUstate(c, &mut state), FMI2_OK);
            let stale = state;
            assert_eq!(fmi2FreeFMUstate(c, &mut state), FMI2_OK);
            assert!(state.is_null());
            assert_eq!(
                fmi2SetFMUstate(c, stale),
                FMI2_ERROR,
                "a freed state is refused"
            );
            fmi2FreeInstance(c);
        }
        assert!(
            junk.iter().all(|&b| b == 0xA5),
            "nothing was written through the foreign pointer"
        );
    }
}
