//! The family's C layer: a handle that owns one edition instance, the structural parameter and
//! Configuration Mode, and forwards every other call to the edition (array value references
//! expanded to the edition's scalars).
//!
//! The handle is looked up among the live instances before anything is read through it, as
//! every instance of the framework is ([`boundary`]); each call runs under `catch_unwind`, and
//! every refusal is fmi3Error with a message through the importer's logger. The edition
//! instance does its own checks (state machine, pointers, values) on what is forwarded.

use std::ffi::{c_void, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::{Arc, Mutex, PoisonError};

use super::layout::{Layout, SIZE_VR};
use super::{Edition, Family, Functions};
use crate::boundary::{self, live, named, slice, slice_mut, string, write};
use crate::fmi3::ffi::*;
use crate::fmi3::logging::Fmi3Sink;
use crate::instance::CallResult;
use crate::logging::{Category, Logger, Sink};
use crate::state_machine::Phase;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Interface {
    CoSimulation,
    ModelExchange,
}

struct State {
    /// The size of the edition instance.
    size: usize,
    /// The size set in Configuration Mode, applied when it is left.
    pending: usize,
    /// In Configuration Mode (the edition instance is in Instantiated meanwhile). Every other
    /// state is the edition instance's own.
    configuring: bool,
    /// The edition instance (never NULL while the handle lives).
    inner: usize,
    /// The last fmi3SetDebugLogging, replayed on a new edition instance.
    debug: Option<(fmi3Boolean, Vec<CString>)>,
}

impl State {
    fn inner(&self) -> fmi3Instance {
        self.inner as fmi3Instance
    }
}

/// A family instance: what the importer gave at instantiation, to make edition instances with.
struct Handle {
    family: &'static Family,
    logger: Logger,
    interface: Interface,
    name: CString,
    resources: Option<CString>,
    visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    environment: usize,
    log_message: fmi3LogMessageCallback,
    state: Mutex<State>,
}

/// The key of the family handles in the registry of live instances.
struct FamilyHandle;

impl Handle {
    fn edition(&self, size: usize) -> &'static Edition {
        &self.family.editions[size - 1]
    }

    /// A new edition instance of this size, with the importer's arguments and the last debug
    /// logging setting.
    fn make(&self, size: usize, debug: &Option<(fmi3Boolean, Vec<CString>)>) -> CallResult<fmi3Instance> {
        let edition = self.edition(size);
        let token = CString::new((edition.token)()).map_err(|e| e.to_string())?;
        let f = &edition.functions;
        let resources = self.resources.as_ref().map_or(std::ptr::null(), |r| r.as_ptr());
        let environment = self.environment as fmi3InstanceEnvironment;
        // SAFETY: every pointer is NULL or a NUL-terminated string owned by `self` or `token`,
        // alive during the call; the callback and environment are the importer's own.
        let inner = unsafe {
            match self.interface {
                Interface::CoSimulation => (f.fmi3InstantiateCoSimulation)(
                    self.name.as_ptr(),
                    token.as_ptr(),
                    resources,
                    self.visible,
                    self.logging_on,
                    fmi3False,
                    fmi3False,
                    std::ptr::null(),
                    0,
                    environment,
                    self.log_message,
                    None,
                ),
                Interface::ModelExchange => (f.fmi3InstantiateModelExchange)(
                    self.name.as_ptr(),
                    token.as_ptr(),
                    resources,
                    self.visible,
                    self.logging_on,
                    environment,
                    self.log_message,
                ),
            }
        };
        if inner.is_null() {
            return Err(format!(
                "the edition of {} = {size} was not instantiated (its message says why)",
                self.family.size_name
            ));
        }
        if let Some((on, categories)) = debug {
            let pointers: Vec<fmi3String> = categories.iter().map(|c| c.as_ptr()).collect();
            // SAFETY: `inner` is live; `pointers` holds `len` NUL-terminated strings owned by `debug`.
            unsafe { (f.fmi3SetDebugLogging)(inner, *on, pointers.len(), pointers.as_ptr()) };
        }
        Ok(inner)
    }

    /// Frees the edition instance of `state`.
    fn free_inner(&self, state: &State) {
        // SAFETY: `state.inner` is the live edition instance of `state.size`, freed once (the
        // caller replaces or drops it).
        unsafe { (self.edition(state.size).functions.fmi3FreeInstance)(state.inner()) };
    }
}

/// The handle behind `c`, if `c` is a live instance of this family.
///
/// # Safety
/// `c` is any pointer; it is read only if it is registered as a live family handle.
unsafe fn handle<'a>(family: &'static Family, c: fmi3Instance) -> Option<&'a Handle> {
    if !live::contains::<FamilyHandle>(c as usize) {
        return None;
    }
    // SAFETY: registered addresses come from `Box::into_raw(Box<Handle>)` in `instantiate` and
    // leave the registry before the box is dropped in `free_instance`; shared access only (the
    // state is behind its mutex).
    let h = unsafe { &*c.cast::<Handle>() };
    std::ptr::eq(h.family, family).then_some(h)
}

fn refuse(family: &'static Family, c: fmi3Instance, function: &str) -> fmi3Status {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        if let Some(logger) = live::reporter::<FamilyHandle>() {
            let why = if c.is_null() {
                "the instance is NULL".to_string()
            } else {
                format!("{c:p} is not a live instance of {}; refused without reading it", family.name)
            };
            logger.log(Category::Error, &named(function, why));
        }
    }));
    fmi3Error
}

/// Runs one call on a family instance: the handle looked up, the state locked, `f` under
/// `catch_unwind`; a refusal is logged and puts the edition instance into its error state
/// (and ends Configuration Mode), so that the edition's state machine rules what follows.
///
/// # Safety
/// As [`handle`]; `f` may read the caller's pointers with the [`boundary`] helpers.
unsafe fn with(
    family: &'static Family,
    c: fmi3Instance,
    function: &'static str,
    f: impl FnOnce(&Handle, &mut State, &Layout) -> CallResult<fmi3Status>,
) -> fmi3Status {
    // SAFETY: forwarded precondition.
    let Some(h) = (unsafe { handle(family, c) }) else { return refuse(family, c, function) };
    let mut state = h.state.lock().unwrap_or_else(PoisonError::into_inner);
    let outcome = catch_unwind(AssertUnwindSafe(|| f(h, &mut state, family.layout()?)));
    let message = match outcome {
        Ok(Ok(status)) => return status,
        Ok(Err(reason)) => named(function, reason),
        Err(_) => named(function, "internal error (caught panic)"),
    };
    let _ = catch_unwind(AssertUnwindSafe(|| h.logger.log(Category::Error, &message)));
    state.configuring = false;
    // SAFETY: `state.inner` is the live edition instance of `state.size`, not otherwise borrowed.
    unsafe { (h.edition(state.size).enter_error)(state.inner()) };
    fmi3Error
}

/// A forwarded call is refused in Configuration Mode.
fn not_configuring(s: &State) -> CallResult {
    if s.configuring {
        Err("in Configuration Mode only the structural parameter can be set: call fmi3ExitConfigurationMode first"
            .into())
    } else {
        Ok(())
    }
}

/// A call that goes to the edition unchanged (but for the instance).
///
/// # Safety
/// As [`with`]; `f` gets the live edition instance and must pass the caller's other arguments
/// on unchanged, under the precondition of the caller.
pub unsafe fn forward(
    family: &'static Family,
    c: fmi3Instance,
    function: &'static str,
    f: impl FnOnce(&Functions, fmi3Instance) -> fmi3Status,
) -> fmi3Status {
    // SAFETY: forwarded precondition.
    unsafe {
        with(family, c, function, |h, s, _| {
            not_configuring(s)?;
            Ok(f(&h.edition(s.size).functions, s.inner()))
        })
    }
}

// ---- life cycle --------------------------------------------------------------------------

/// # Safety
/// Each pointer NULL or valid, as fmi3Instantiate* requires.
#[allow(clippy::too_many_arguments)]
unsafe fn instantiate(
    family: &'static Family,
    function: &'static str,
    interface: CallResult<Interface>,
    instance_name: fmi3String,
    token: fmi3String,
    resources: fmi3String,
    visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
) -> fmi3Instance {
    let made = catch_unwind(AssertUnwindSafe(|| {
        let sink = Fmi3Sink::new(log_message, environment).map(|s| Arc::new(s) as Arc<dyn Sink>);
        let logger = Logger::new(sink.clone(), logging_on != fmi3False);
        let checked = || -> CallResult<Box<Handle>> {
            // SAFETY: NULL checked; NUL-terminated by the precondition.
            let name = unsafe { string(instance_name, "instanceName") }?;
            if name.is_empty() {
                return Err("instanceName is empty".into());
            }
            let interface = interface?;
            let expected = super::xml::instantiation_token(family)?;
            // SAFETY: as above.
            let given = unsafe { string(token, "instantiationToken") }?;
            if given.to_bytes() != expected.as_bytes() {
                return Err(format!(
                    "instantiationToken {} does not match this binary's {expected} (modelDescription.xml and binary differ)",
                    given.to_string_lossy()
                ));
            }
            let resources = if resources.is_null() {
                None
            } else {
                // SAFETY: non-NULL, NUL-terminated by the precondition.
                Some(unsafe { CStr::from_ptr(resources) }.to_owned())
            };
            let size = family.default_size;
            let mut h = Box::new(Handle {
                family,
                logger: Logger::new(sink.clone(), logging_on != fmi3False),
                interface,
                name: name.to_owned(),
                resources,
                visible,
                logging_on,
                environment: environment as usize,
                log_message,
                state: Mutex::new(State { size, pending: size, configuring: false, inner: 0, debug: None }),
            });
            let inner = h.make(size, &None)?;
            h.state.get_mut().unwrap_or_else(PoisonError::into_inner).inner = inner as usize;
            Ok(h)
        };
        match checked() {
            Ok(h) => {
                let c: *mut c_void = Box::into_raw(h).cast();
                live::insert::<FamilyHandle>(c as usize, sink);
                c
            }
            Err(e) => {
                logger.log(Category::Error, &named(function, e));
                std::ptr::null_mut()
            }
        }
    }));
    made.unwrap_or(std::ptr::null_mut())
}

/// # Safety
/// Arguments as fmi3InstantiateCoSimulation of the standard.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate_co_simulation(
    family: &'static Family,
    instance_name: fmi3String,
    token: fmi3String,
    resources: fmi3String,
    visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    event_mode_used: fmi3Boolean,
    _early_return_allowed: fmi3Boolean,
    required: *const fmi3ValueReference,
    n_required: usize,
    environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
    _intermediate_update: fmi3IntermediateUpdateCallback,
) -> fmi3Instance {
    let interface = if event_mode_used != fmi3False {
        Err("eventModeUsed = true, but this FMU has no Event Mode in Co-Simulation (hasEventMode=\"false\")".into())
    } else {
        boundary::check_array(required, n_required, "requiredIntermediateVariables").map(|()| Interface::CoSimulation)
    };
    // SAFETY: forwarded precondition.
    unsafe {
        instantiate(
            family,
            "fmi3InstantiateCoSimulation",
            interface,
            instance_name,
            token,
            resources,
            visible,
            logging_on,
            environment,
            log_message,
        )
    }
}

/// # Safety
/// Arguments as fmi3InstantiateModelExchange of the standard.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate_model_exchange(
    family: &'static Family,
    instance_name: fmi3String,
    token: fmi3String,
    resources: fmi3String,
    visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
) -> fmi3Instance {
    let interface = if family.model_exchange {
        Ok(Interface::ModelExchange)
    } else {
        Err(format!("{} is a Co-Simulation FMU only: use fmi3InstantiateCoSimulation", family.name))
    };
    // SAFETY: forwarded precondition.
    unsafe {
        instantiate(
            family,
            "fmi3InstantiateModelExchange",
            interface,
            instance_name,
            token,
            resources,
            visible,
            logging_on,
            environment,
            log_message,
        )
    }
}

/// Scheduled Execution is not offered: the default edition's function refuses it (and logs).
///
/// # Safety
/// Arguments as fmi3InstantiateScheduledExecution of the standard.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate_scheduled_execution(
    family: &'static Family,
    name: fmi3String,
    token: fmi3String,
    resources: fmi3String,
    visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
    clock_update: fmi3ClockUpdateCallback,
    lock: fmi3LockPreemptionCallback,
    unlock: fmi3UnlockPreemptionCallback,
) -> fmi3Instance {
    let f = &family.editions[family.default_size - 1].functions;
    // SAFETY: forwarded precondition.
    unsafe {
        (f.fmi3InstantiateScheduledExecution)(
            name,
            token,
            resources,
            visible,
            logging_on,
            environment,
            log_message,
            clock_update,
            lock,
            unlock,
        )
    }
}

/// # Safety
/// `c` is any pointer.
pub unsafe fn free_instance(family: &'static Family, c: fmi3Instance) {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: forwarded precondition.
        if unsafe { handle(family, c) }.is_none() || !live::remove::<FamilyHandle>(c as usize) {
            refuse(family, c, "fmi3FreeInstance");
            return;
        }
        // SAFETY: `c` was a live handle made by `Box::into_raw` and is no longer registered, so
        // nothing else reaches it.
        let h = unsafe { Box::from_raw(c.cast::<Handle>()) };
        let state = h.state.lock().unwrap_or_else(PoisonError::into_inner);
        h.free_inner(&state);
    }));
}

/// # Safety
/// As [`with`]; `categories` holds `n` strings.
pub unsafe fn set_debug_logging(
    family: &'static Family,
    c: fmi3Instance,
    on: fmi3Boolean,
    n: usize,
    categories: *const fmi3String,
) -> fmi3Status {
    // SAFETY: forwarded precondition.
    unsafe {
        with(family, c, "fmi3SetDebugLogging", |h, s, _| {
            let status = (h.edition(s.size).functions.fmi3SetDebugLogging)(s.inner(), on, n, categories);
            if status == fmi3OK {
                let names = slice(categories, n, "categories")?;
                let copies =
                    names.iter().map(|&p| string(p, "category").map(CStr::to_owned)).collect::<CallResult<_>>()?;
                s.debug = Some((on, copies));
            }
            Ok(status)
        })
    }
}

/// fmi3Reset: the edition instance reset, and the structural parameter back to its start
/// value (a new edition instance if it had another).
///
/// # Safety
/// As [`with`].
pub unsafe fn reset(family: &'static Family, c: fmi3Instance) -> fmi3Status {
    // SAFETY: forwarded precondition.
    unsafe {
        with(family, c, "fmi3Reset", |h, s, _| {
            let default = family.default_size;
            s.configuring = false;
            s.pending = s.size;
            if s.size == default {
                return Ok((h.edition(s.size).functions.fmi3Reset)(s.inner()));
            }
            let inner = h.make(default, &s.debug)?;
            h.free_inner(s);
            (s.size, s.pending, s.inner) = (default, default, inner as usize);
            Ok(fmi3OK)
        })
    }
}

/// # Safety
/// As [`with`].
pub unsafe fn enter_configuration_mode(family: &'static Family, c: fmi3Instance) -> fmi3Status {
    // SAFETY: forwarded precondition.
    unsafe {
        with(family, c, "fmi3EnterConfigurationMode", |h, s, _| {
            not_configuring(s)?;
            // SAFETY: `s.inner` is the live edition instance of `s.size`.
            let phase = (h.edition(s.size).phase)(s.inner());
            if phase != Some(Phase::Instantiated) {
                return Err(format!(
                    "not allowed in state {phase:?}: only after instantiation or fmi3Reset (the structural parameter is fixed once initialization has begun)"
                ));
            }
            (s.configuring, s.pending) = (true, s.size);
            Ok(fmi3OK)
        })
    }
}

/// fmi3ExitConfigurationMode: a new edition instance if the size changed (every variable then
/// has its start value at the new size).
///
/// # Safety
/// As [`with`].
pub unsafe fn exit_configuration_mode(family: &'static Family, c: fmi3Instance) -> fmi3Status {
    // SAFETY: forwarded precondition.
    unsafe {
        with(family, c, "fmi3ExitConfigurationMode", |h, s, _| {
            if !s.configuring {
                return Err("not in Configuration Mode".into());
            }
            if s.pending != s.size {
                let inner = h.make(s.pending, &s.debug)?;
                h.free_inner(s);
                (s.size, s.inner) = (s.pending, inner as usize);
            }
            s.configuring = false;
            Ok(fmi3OK)
        })
    }
}

// ---- values --------------------------------------------------------------------------------

/// `nValues` against the number of values the value references name at this size.
fn check_n_values(layout: &Layout, size: usize, vrs: &[u32], expanded: usize, n_values: usize) -> CallResult {
    if n_values == expanded {
        return Ok(());
    }
    let arrays: Vec<&str> =
        vrs.iter().filter_map(|&vr| layout.variable(vr)).filter(|v| v.array).map(|v| v.name).collect();
    Err(format!(
        "nValues = {n_values}, but the value references name {expanded} values (at n = {size}{}{})",
        if arrays.is_empty() { "" } else { ", arrays " },
        arrays.join(", ")
    ))
}

/// An edition's getter (`P` = `*mut T`) or setter (`P` = `*const T`): the two differ only there.
type Access<P> = unsafe extern "C" fn(fmi3Instance, *const fmi3ValueReference, usize, P, usize) -> fmi3Status;

/// A getter or setter with the value references expanded.
///
/// # Safety
/// As [`with`]; `vr` holds `n` and `value` `n_values` values.
#[allow(clippy::too_many_arguments)]
unsafe fn access<P>(
    family: &'static Family,
    c: fmi3Instance,
    function: &'static str,
    pick: fn(&Functions) -> Access<P>,
    vr: *const fmi3ValueReference,
    n: usize,
    value: P,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: forwarded precondition; `slice` checks the array.
    unsafe {
        with(family, c, function, |h, s, layout| {
            not_configuring(s)?;
            let vrs = slice(vr, n, "valueReferences")?;
            let expanded = layout.expand(s.size, vrs)?;
            check_n_values(layout, s.size, vrs, expanded.len(), n_values)?;
            let f = pick(&h.edition(s.size).functions);
            Ok(f(s.inner(), expanded.as_ptr(), expanded.len(), value, n_values))
        })
    }
}

/// # Safety
/// As fmi3GetFloat64 of the standard.
pub unsafe fn get_float64(
    family: &'static Family,
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    n: usize,
    value: *mut fmi3Float64,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: forwarded precondition.
    unsafe { access(family, c, "fmi3GetFloat64", |f| f.fmi3GetFloat64, vr, n, value, n_values) }
}

/// # Safety
/// As fmi3SetFloat64 of the standard.
pub unsafe fn set_float64(
    family: &'static Family,
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    n: usize,
    value: *const fmi3Float64,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: forwarded precondition.
    unsafe { access(family, c, "fmi3SetFloat64", |f| f.fmi3SetFloat64, vr, n, value, n_values) }
}

/// # Safety
/// As fmi3GetInt64 of the standard.
pub unsafe fn get_int64(
    family: &'static Family,
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    n: usize,
    value: *mut fmi3Int64,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: forwarded precondition.
    unsafe { access(family, c, "fmi3GetInt64", |f| f.fmi3GetInt64, vr, n, value, n_values) }
}

/// # Safety
/// As fmi3SetInt64 of the standard.
pub unsafe fn set_int64(
    family: &'static Family,
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    n: usize,
    value: *const fmi3Int64,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: forwarded precondition.
    unsafe { access(family, c, "fmi3SetInt64", |f| f.fmi3SetInt64, vr, n, value, n_values) }
}

/// The only UInt64 variable is the structural parameter.
fn only_size(family: &Family, vrs: &[u32], n_values: usize) -> CallResult {
    if n_values != vrs.len() {
        return Err(format!("nValues = {n_values} but nValueReferences = {}", vrs.len()));
    }
    match vrs.iter().find(|&&vr| vr != SIZE_VR) {
        Some(vr) => Err(format!(
            "unknown value reference {vr} (the only UInt64 variable is {}, value reference {SIZE_VR})",
            family.size_name
        )),
        None => Ok(()),
    }
}

/// # Safety
/// As fmi3GetUInt64 of the standard.
pub unsafe fn get_uint64(
    family: &'static Family,
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    n: usize,
    value: *mut fmi3UInt64,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: forwarded precondition; `slice`/`slice_mut` check the arrays; the edition's
    // getter is called with no value references, for its state check only.
    unsafe {
        with(family, c, "fmi3GetUInt64", |h, s, _| {
            let vrs = slice(vr, n, "valueReferences")?;
            only_size(family, vrs, n_values)?;
            if !s.configuring {
                // Readable where the edition's variables are (its state machine decides).
                let f = &h.edition(s.size).functions;
                let status = (f.fmi3GetUInt64)(s.inner(), std::ptr::null(), 0, std::ptr::null_mut(), 0);
                if status != fmi3OK {
                    return Ok(status);
                }
            }
            let size = if s.configuring { s.pending } else { s.size };
            slice_mut(value, n, "values")?.fill(size as u64);
            Ok(fmi3OK)
        })
    }
}

/// # Safety
/// As fmi3SetUInt64 of the standard.
pub unsafe fn set_uint64(
    family: &'static Family,
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    n: usize,
    value: *const fmi3UInt64,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: forwarded precondition; `slice` checks the arrays; the edition's setter is called
    // with no value references, for its state check only.
    unsafe {
        with(family, c, "fmi3SetUInt64", |h, s, _| {
            let vrs = slice(vr, n, "valueReferences")?;
            only_size(family, vrs, n_values)?;
            let values = slice(value, n, "values")?;
            if !s.configuring {
                if !values.is_empty() {
                    return Err(format!(
                        "{} is a structural parameter: set it in Configuration Mode (fmi3EnterConfigurationMode after instantiation or fmi3Reset)",
                        family.size_name
                    ));
                }
                let f = &h.edition(s.size).functions;
                return Ok((f.fmi3SetUInt64)(s.inner(), std::ptr::null(), 0, std::ptr::null(), 0));
            }
            let max = family.max_size() as u64;
            if let Some(bad) = values.iter().find(|&&v| !(1..=max).contains(&v)) {
                return Err(format!("{} = {bad} is not in 1..={max}", family.size_name));
            }
            if let Some(&last) = values.last() {
                s.pending = last as usize;
            }
            Ok(fmi3OK)
        })
    }
}

// ---- structure and derivatives -------------------------------------------------------------

/// The edition's dependencies of family variable `vr`, per element: (element from 1 or 0,
/// edition value reference of the element).
fn unknown_elements(layout: &Layout, size: usize, vr: u32) -> CallResult<Vec<(usize, u32)>> {
    let v = layout.variable(vr).ok_or_else(|| format!("unknown value reference {vr}"))?;
    let elements = &layout.sizes[size - 1].elements[vr as usize - 1];
    Ok(if v.array { elements.iter().enumerate().map(|(k, &e)| (k + 1, e)).collect() } else { vec![(0, elements[0])] })
}

/// # Safety
/// As fmi3GetNumberOfVariableDependencies of the standard.
pub unsafe fn get_number_of_variable_dependencies(
    family: &'static Family,
    c: fmi3Instance,
    vr: fmi3ValueReference,
    n: *mut usize,
) -> fmi3Status {
    // SAFETY: forwarded precondition; the edition's function gets a local out-pointer.
    unsafe {
        with(family, c, "fmi3GetNumberOfVariableDependencies", |h, s, layout| {
            not_configuring(s)?;
            let f = &h.edition(s.size).functions;
            let mut total = 0;
            for (_, e) in unknown_elements(layout, s.size, vr)? {
                let mut count = 0;
                let status = (f.fmi3GetNumberOfVariableDependencies)(s.inner(), e, &mut count);
                if status != fmi3OK {
                    return Ok(status);
                }
                total += count;
            }
            write(n, total, "nDependencies")?;
            Ok(fmi3OK)
        })
    }
}

/// # Safety
/// As fmi3GetVariableDependencies of the standard: the four arrays hold `n` values.
#[allow(clippy::too_many_arguments)]
pub unsafe fn get_variable_dependencies(
    family: &'static Family,
    c: fmi3Instance,
    dependent: fmi3ValueReference,
    element_of_dependent: *mut usize,
    independents: *mut fmi3ValueReference,
    element_of_independents: *mut usize,
    kinds: *mut fmi3DependencyKind,
    n: usize,
) -> fmi3Status {
    // SAFETY: forwarded precondition; the edition's functions get local buffers.
    unsafe {
        with(family, c, "fmi3GetVariableDependencies", |h, s, layout| {
            not_configuring(s)?;
            let f = &h.edition(s.size).functions;
            let map = &layout.sizes[s.size - 1];
            let mut rows: Vec<(usize, u32, usize, fmi3DependencyKind)> = Vec::new();
            for (k, e) in unknown_elements(layout, s.size, dependent)? {
                let mut count = 0;
                let status = (f.fmi3GetNumberOfVariableDependencies)(s.inner(), e, &mut count);
                if status != fmi3OK {
                    return Ok(status);
                }
                let (mut el, mut ind, mut el_ind, mut kind) =
                    (vec![0; count], vec![0; count], vec![0; count], vec![0; count]);
                let status = (f.fmi3GetVariableDependencies)(
                    s.inner(),
                    e,
                    el.as_mut_ptr(),
                    ind.as_mut_ptr(),
                    el_ind.as_mut_ptr(),
                    kind.as_mut_ptr(),
                    count,
                );
                if status != fmi3OK {
                    return Ok(status);
                }
                for (d, kind) in ind.into_iter().zip(kind) {
                    let &(fvr, fk) = map.reverse.get(&d).ok_or_else(|| format!("the edition names an unknown {d}"))?;
                    rows.push((k, fvr, fk, kind));
                }
            }
            if n != rows.len() {
                return Err(format!(
                    "nDependencies = {n}, but value reference {dependent} has {} at this size",
                    rows.len()
                ));
            }
            let element = slice_mut(element_of_dependent, n, "elementIndicesOfDependent")?;
            let independents = slice_mut(independents, n, "independents")?;
            let element_of = slice_mut(element_of_independents, n, "elementIndicesOfIndependents")?;
            let kinds = slice_mut(kinds, n, "dependencyKinds")?;
            for (i, (k, fvr, fk, kind)) in rows.into_iter().enumerate() {
                (element[i], independents[i], element_of[i], kinds[i]) = (k, fvr, fk, kind);
            }
            Ok(fmi3OK)
        })
    }
}

type Derivative = unsafe extern "C" fn(
    fmi3Instance,
    *const fmi3ValueReference,
    usize,
    *const fmi3ValueReference,
    usize,
    *const fmi3Float64,
    usize,
    *mut fmi3Float64,
    usize,
) -> fmi3Status;

/// Directional or adjoint derivatives with both lists expanded; `adjoint` says which list the
/// seed runs along.
///
/// # Safety
/// As fmi3GetDirectionalDerivative of the standard.
#[allow(clippy::too_many_arguments)]
unsafe fn derivative(
    family: &'static Family,
    c: fmi3Instance,
    function: &'static str,
    which: fn(&Functions) -> Derivative,
    adjoint: bool,
    unknowns: *const fmi3ValueReference,
    n_unknowns: usize,
    knowns: *const fmi3ValueReference,
    n_knowns: usize,
    seed: *const fmi3Float64,
    n_seed: usize,
    sensitivity: *mut fmi3Float64,
    n_sensitivity: usize,
) -> fmi3Status {
    // SAFETY: forwarded precondition; `slice` checks the lists, the edition checks the rest.
    unsafe {
        with(family, c, function, |h, s, layout| {
            not_configuring(s)?;
            let u = layout.expand(s.size, slice(unknowns, n_unknowns, "unknowns")?)?;
            let k = layout.expand(s.size, slice(knowns, n_knowns, "knowns")?)?;
            let (seeds, sensitivities) = if adjoint { (u.len(), k.len()) } else { (k.len(), u.len()) };
            if n_seed != seeds || n_sensitivity != sensitivities {
                return Err(format!(
                    "nSeed = {n_seed} and nSensitivity = {n_sensitivity}, but the value references name {seeds} and {sensitivities} values at n = {}",
                    s.size
                ));
            }
            let f = which(&h.edition(s.size).functions);
            Ok(f(s.inner(), u.as_ptr(), u.len(), k.as_ptr(), k.len(), seed, n_seed, sensitivity, n_sensitivity))
        })
    }
}

/// # Safety
/// As fmi3GetDirectionalDerivative of the standard.
#[allow(clippy::too_many_arguments)]
pub unsafe fn get_directional_derivative(
    family: &'static Family,
    c: fmi3Instance,
    unknowns: *const fmi3ValueReference,
    n_unknowns: usize,
    knowns: *const fmi3ValueReference,
    n_knowns: usize,
    seed: *const fmi3Float64,
    n_seed: usize,
    sensitivity: *mut fmi3Float64,
    n_sensitivity: usize,
) -> fmi3Status {
    // SAFETY: forwarded precondition.
    unsafe {
        derivative(
            family,
            c,
            "fmi3GetDirectionalDerivative",
            |f| f.fmi3GetDirectionalDerivative,
            false,
            unknowns,
            n_unknowns,
            knowns,
            n_knowns,
            seed,
            n_seed,
            sensitivity,
            n_sensitivity,
        )
    }
}

/// # Safety
/// As fmi3GetAdjointDerivative of the standard.
#[allow(clippy::too_many_arguments)]
pub unsafe fn get_adjoint_derivative(
    family: &'static Family,
    c: fmi3Instance,
    unknowns: *const fmi3ValueReference,
    n_unknowns: usize,
    knowns: *const fmi3ValueReference,
    n_knowns: usize,
    seed: *const fmi3Float64,
    n_seed: usize,
    sensitivity: *mut fmi3Float64,
    n_sensitivity: usize,
) -> fmi3Status {
    // SAFETY: forwarded precondition.
    unsafe {
        derivative(
            family,
            c,
            "fmi3GetAdjointDerivative",
            |f| f.fmi3GetAdjointDerivative,
            true,
            unknowns,
            n_unknowns,
            knowns,
            n_knowns,
            seed,
            n_seed,
            sensitivity,
            n_sensitivity,
        )
    }
}
