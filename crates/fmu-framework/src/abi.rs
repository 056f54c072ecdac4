//! The C boundary. Every exported FMI function of an FMU is a one-line call (made by
//! [`export_fmu!`](crate::export_fmu)) into a generic function here, which:
//! 1. looks the component pointer up among the live instances of this binary before reading
//!    anything through it (so NULL, another FMU's instance, an FMU state, a freed instance or
//!    any other pointer is refused, and logged through the latest instance made on the calling
//!    thread, if there is one), then checks every array pointer and length;
//! 2. checks the call against the state machine ([`Call`]);
//! 3. runs the safe [`Instance`] method inside `catch_unwind`, so no panic crosses `extern "C"`;
//! 4. answers any failure with fmi2Error and a message through the importer's logger, and puts
//!    the instance into the error state (from which fmi2Reset and fmi2FreeInstance still work).
//!
//! `unsafe` is confined to this module, the logger call in [`crate::logging`] and the forwards
//! [`export_fmu!`](crate::export_fmu) generates.

use std::any::Any;
use std::ffi::{c_char, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};

use crate::ffi::*;
use crate::instance::{CallResult, Instance};
use crate::logging::{Category, Logger, Num};
use crate::model::Model;
use crate::ode::Ode;
use crate::state_machine::{Call, Interface};
use crate::variables::{check_table, Scalar};

// ---- the live instances of this binary ---------------------------------------------------

/// The instances this binary has made and not yet freed, by address. A component pointer is
/// looked up here before anything is read through it, so that NULL, an instance of another FMU,
/// an FMU state, a freed instance or any other pointer is refused without being dereferenced.
///
/// What cannot be told apart: an address that was freed and has since been handed out again by
/// the allocator to a new instance of this FMU *is* that new instance (a use after free by the
/// importer then acts on it, as it would in any C library).
mod live {
    use std::any::TypeId;
    use std::cell::Cell;
    use std::ffi::CString;
    use std::sync::atomic::{AtomicU64, Ordering};
    use std::sync::{PoisonError, RwLock};

    use crate::ffi::fmi2CallbackLogger;
    use crate::logging::Logger;

    /// Where an instance's error messages go: copied at fmi2Instantiate, so that a message
    /// about a pointer that is no instance can still reach an importer (see [`reporter`]).
    #[derive(Clone)]
    pub struct Reporter {
        pub callback: fmi2CallbackLogger,
        /// The componentEnvironment, kept as an address (passed back, never dereferenced).
        pub environment: usize,
        pub instance_name: CString,
    }

    struct Entry {
        address: usize,
        model: TypeId,
        thread: u64,
        serial: u64,
        reporter: Reporter,
    }

    /// The entries sorted by address. A plain vector (not a hash table): lookups are binary
    /// searches over the few instances an importer has, and a leak checker sees its buffer as
    /// reachable from the static.
    struct Registry {
        entries: Vec<Entry>,
        serial: u64,
    }

    static LIVE: RwLock<Registry> = RwLock::new(Registry { entries: Vec::new(), serial: 0 });

    /// A number for the calling thread, unique in the process; no allocation, no destructor
    /// (`std::thread::current()` would allocate a handle that outlives every instance).
    fn thread_key() -> u64 {
        static NEXT: AtomicU64 = AtomicU64::new(1);
        thread_local! { static KEY: Cell<u64> = const { Cell::new(0) }; }
        KEY.with(|key| {
            if key.get() == 0 {
                key.set(NEXT.fetch_add(1, Ordering::Relaxed));
            }
            key.get()
        })
    }

    impl Registry {
        fn find<M: 'static>(&self, address: usize) -> Result<usize, usize> {
            match self.entries.binary_search_by_key(&address, |e| e.address) {
                Ok(i) if self.entries[i].model == TypeId::of::<M>() => Ok(i),
                Ok(i) => Err(i),
                Err(i) => Err(i),
            }
        }
    }

    // A panic while the lock is held cannot leave the registry half-updated (each operation is
    // one insert, remove or lookup), so a poisoned lock is used as it is.
    pub fn insert<M: 'static>(address: usize, reporter: Reporter) {
        let mut live = LIVE.write().unwrap_or_else(PoisonError::into_inner);
        live.serial += 1;
        let entry = Entry { address, model: TypeId::of::<M>(), thread: thread_key(), serial: live.serial, reporter };
        match live.entries.binary_search_by_key(&address, |e| e.address) {
            // Only after a free of this address; replace it (the allocator reused the memory).
            Ok(i) => live.entries[i] = entry,
            Err(i) => live.entries.insert(i, entry),
        }
    }

    /// Counts the frees. An address found live while it had value g is still live while it has
    /// value g: nothing has been freed since.
    static FREES: AtomicU64 = AtomicU64::new(0);

    thread_local! {
        /// The last (address, model, FREES) this thread found live: the registry's lock is taken
        /// only when the thread turns to another instance or something was freed meanwhile.
        static LAST_FOUND: Cell<Option<(usize, TypeId, u64)>> = const { Cell::new(None) };
    }

    /// Whether `address` is a live instance of model `M`.
    pub fn contains<M: 'static>(address: usize) -> bool {
        let model = TypeId::of::<M>();
        let frees = FREES.load(Ordering::Acquire);
        if LAST_FOUND.with(Cell::get) == Some((address, model, frees)) {
            return true;
        }
        let live = LIVE.read().unwrap_or_else(PoisonError::into_inner);
        let found = live.find::<M>(address).is_ok();
        if found {
            // Read under the lock, which frees take to count: consistent with what was found.
            let frees = FREES.load(Ordering::Acquire);
            LAST_FOUND.with(|last| last.set(Some((address, model, frees))));
        }
        found
    }

    /// Removes a live instance of `M`; false if `address` is none.
    pub fn remove<M: 'static>(address: usize) -> bool {
        let mut live = LIVE.write().unwrap_or_else(PoisonError::into_inner);
        match live.find::<M>(address) {
            Ok(i) => {
                live.entries.remove(i);
                FREES.fetch_add(1, Ordering::AcqRel);
                true
            }
            Err(_) => false,
        }
    }

    /// The logger for a message about a pointer that is no live instance: the one of the most
    /// recently instantiated live instance of `M` that was made on the calling thread (an
    /// importer usually makes and calls its instances on one thread). None if there is none:
    /// the message would otherwise reach an importer session that did not make the call.
    pub fn reporter<M: 'static>() -> Option<Logger> {
        let here = thread_key();
        let live = LIVE.read().unwrap_or_else(PoisonError::into_inner);
        let latest = live
            .entries
            .iter()
            .filter(|e| e.model == TypeId::of::<M>() && e.thread == here)
            .max_by_key(|e| e.serial)?;
        let r = latest.reporter.clone();
        Some(Logger::new(r.callback, r.environment as *mut std::ffi::c_void, r.instance_name, false))
    }
}

fn panic_text(payload: &(dyn Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic".to_string()
    }
}

/// Refuses a pointer that is no live instance of this FMU, with a message through the logger
/// of [`live::reporter`] (if there is one).
fn refuse_component<M: Model>(c: fmi2Component, function: &str) -> fmi2Status {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        let Some(logger) = live::reporter::<M>() else { return };
        let message = if c.is_null() {
            format!("{function}: the component is NULL")
        } else {
            format!(
                "{function}: {c:p} is not a live instance of {} (an instance of another FMU, an FMU state, \
                 a freed instance or no instance at all); refused without reading it",
                M::NAME
            )
        };
        logger.log(Category::Error, &message);
    }));
    fmi2Error
}

/// # Safety
/// `c` is any pointer. It is dereferenced only if it is registered in [`live`] as an instance
/// of `M` that has not been freed; the caller must not hold another reference to that instance
/// (FMI forbids concurrent calls on one instance).
unsafe fn component<'a, M: Model>(c: fmi2Component) -> Option<&'a mut Instance<M>> {
    if !live::contains::<M>(c as usize) {
        return None;
    }
    // SAFETY: registered addresses come from `Box::into_raw(Box<Instance<M>>)` in `instantiate`
    // (the model type is part of the entry) and leave the registry before the box is dropped in
    // `free_instance`, so `c` points to a live, aligned `Instance<M>`; exclusive by the
    // precondition.
    Some(unsafe { &mut *c.cast::<Instance<M>>() })
}

/// Runs one FMI call on an instance: state check, panic guard, error logging. `f` and the
/// [`Instance`] methods answer a refusal with the bare reason; this is the one place that
/// names the function, so every message starts with it ("fmi2DoStep: ...").
///
/// # Safety
/// As [`component`]; `f` may build slices from the caller's pointers with [`slice`]/[`slice_mut`].
unsafe fn with_status<M: Model>(
    c: fmi2Component,
    call: Call,
    name: &str,
    f: impl FnOnce(&mut Instance<M>) -> CallResult<fmi2Status>,
) -> fmi2Status {
    // SAFETY: forwarded precondition.
    let Some(instance) = (unsafe { component::<M>(c) }) else { return refuse_component::<M>(c, name) };
    if instance.logger.wants(Category::Calls) {
        instance.log(Category::Calls, name);
    }
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        instance.check_phase(call)?;
        if call == Call::FmuState && !M::CAPABILITIES.fmu_states {
            return Err("not provided (canGetAndSetFMUstate=\"false\")".to_string());
        }
        f(instance)
    }));
    let message = match outcome {
        Ok(Ok(status)) => return status,
        Ok(Err(reason)) => format!("{name}: {reason}"),
        Err(payload) => format!("{name}: internal error (caught panic: {})", panic_text(payload.as_ref())),
    };
    // Logging is itself guarded: a panic here (it should not happen) must not unwind into C.
    let _ = catch_unwind(AssertUnwindSafe(|| {
        instance.log(Category::Error, &message);
        if call.errs_instance() {
            instance.enter_error();
        }
    }));
    fmi2Error
}

unsafe fn with<M: Model>(
    c: fmi2Component,
    call: Call,
    name: &str,
    f: impl FnOnce(&mut Instance<M>) -> CallResult,
) -> fmi2Status {
    // SAFETY: forwarded precondition.
    unsafe { with_status(c, call, name, |i| f(i).map(|()| fmi2OK)) }
}

fn check_array<T>(ptr: *const T, n: usize, what: &str) -> CallResult {
    if n == 0 {
        return Ok(());
    }
    if ptr.is_null() {
        return Err(format!("{what} is NULL but its length is {n}"));
    }
    if !ptr.is_aligned() {
        return Err(format!("{what} is not aligned"));
    }
    if n > isize::MAX as usize / size_of::<T>().max(1) {
        return Err(format!("{what}: length {n} is impossible"));
    }
    Ok(())
}

/// # Safety
/// If `n > 0`, `ptr` must point to `n` readable `T` (the importer's side of the FMI contract);
/// NULL, misalignment and impossible lengths are caught.
unsafe fn slice<'a, T>(ptr: *const T, n: usize, what: &str) -> CallResult<&'a [T]> {
    check_array(ptr, n, what)?;
    if n == 0 {
        return Ok(&[]);
    }
    // SAFETY: non-NULL, aligned, length in range (checked); readable by the precondition.
    Ok(unsafe { std::slice::from_raw_parts(ptr, n) })
}

/// # Safety
/// As [`slice`], for `n` writable `T` that nothing else references during the call.
unsafe fn slice_mut<'a, T>(ptr: *mut T, n: usize, what: &str) -> CallResult<&'a mut [T]> {
    check_array(ptr, n, what)?;
    if n == 0 {
        return Ok(&mut []);
    }
    // SAFETY: non-NULL, aligned, length in range (checked); writable by the precondition.
    Ok(unsafe { std::slice::from_raw_parts_mut(ptr, n) })
}

/// # Safety
/// `ptr` is NULL or points to a readable `T`.
unsafe fn read<T: Copy>(ptr: *const T, what: &str) -> CallResult<T> {
    // SAFETY: forwarded precondition; NULL and misalignment are checked by `slice`.
    Ok(unsafe { slice(ptr, 1, what) }?[0])
}

/// # Safety
/// `ptr` is NULL or points to a writable `T`.
unsafe fn write<T>(ptr: *mut T, value: T, what: &str) -> CallResult {
    // SAFETY: forwarded precondition; NULL and misalignment are checked by `slice_mut`.
    unsafe { slice_mut(ptr, 1, what) }?[0] = value;
    Ok(())
}

/// # Safety
/// `s` is NULL or a NUL-terminated string.
unsafe fn string<'a>(s: fmi2String, what: &str) -> CallResult<&'a CStr> {
    if s.is_null() {
        return Err(format!("{what} is NULL"));
    }
    // SAFETY: non-NULL, NUL-terminated by the precondition.
    Ok(unsafe { CStr::from_ptr(s) })
}

// ---- functions without an instance ------------------------------------------------------

pub fn types_platform() -> *const c_char {
    TYPES_PLATFORM.as_ptr().cast()
}

pub fn version() -> *const c_char {
    VERSION.as_ptr().cast()
}

/// The model description as a NUL-terminated string (exported for the packaging tool).
pub fn model_description_ptr(
    cache: &'static std::sync::OnceLock<CString>,
    xml: impl FnOnce() -> String,
) -> *const c_char {
    catch_unwind(AssertUnwindSafe(|| cache.get_or_init(|| CString::new(xml()).unwrap_or_default()).as_ptr()))
        .unwrap_or(std::ptr::null())
}

/// # Safety
/// Arguments as fmi2Instantiate of the standard: each pointer NULL or valid.
#[allow(clippy::too_many_arguments)]
#[allow(non_upper_case_globals)] // the standard's names, in patterns
pub unsafe fn instantiate<M: Model>(
    guid: fn() -> &'static str,
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    fmu_guid: fmi2String,
    _resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    let made = catch_unwind(AssertUnwindSafe(|| {
        // Without the callback structure there is no way to report anything.
        // SAFETY: NULL/alignment checked by `read`; readable by the precondition.
        let Ok(callbacks) = (unsafe { read(functions, "functions") }) else { return std::ptr::null_mut() };
        // SAFETY: NULL checked; NUL-terminated by the precondition.
        let name = unsafe { string(instance_name, "instanceName") };
        let copied_name = name.as_ref().map(|n| CStr::to_owned(n)).unwrap_or_else(|_| c"(null)".to_owned());
        let reporter = live::Reporter {
            callback: callbacks.logger,
            environment: callbacks.componentEnvironment as usize,
            instance_name: copied_name.clone(),
        };
        let logger =
            Logger::new(callbacks.logger, callbacks.componentEnvironment, copied_name, logging_on != fmi2False);
        let refuse = |message: String| {
            logger.log(Category::Error, &format!("fmi2Instantiate: {message}"));
            std::ptr::null_mut()
        };
        if let Err(e) = name {
            return refuse(e);
        }
        if name.as_ref().is_ok_and(|n| n.is_empty()) {
            return refuse("instanceName is empty".into());
        }
        // The interfaces the model declares (export_fmu! makes sure Co-Simulation is one, and
        // Model Exchange only with the model's Ode face).
        let caps = M::CAPABILITIES;
        let interface = match fmu_type {
            fmi2CoSimulation if caps.co_simulation => Interface::CoSimulation,
            fmi2ModelExchange if caps.model_exchange => Interface::ModelExchange,
            _ => {
                let offered = if caps.model_exchange {
                    "fmi2ModelExchange (0) or fmi2CoSimulation (1)"
                } else {
                    "a Co-Simulation FMU only: fmi2CoSimulation (1)"
                };
                return refuse(format!("fmuType {fmu_type} is not supported; {} is {offered}", M::NAME));
            }
        };
        if let Err(e) = check_table(M::variables()) {
            return refuse(format!("the variable table is malformed: {e}"));
        }
        // The GUID renders the description, which needs a well-formed table.
        let guid = guid();
        // SAFETY: NULL checked; NUL-terminated by the precondition.
        match unsafe { string(fmu_guid, "fmuGUID") } {
            Err(e) => return refuse(e),
            Ok(g) if g.to_bytes() != guid.as_bytes() => {
                return refuse(format!(
                    "fmuGUID {} does not match this binary's GUID {guid} (modelDescription.xml and binary differ)",
                    g.to_string_lossy()
                ))
            }
            Ok(_) => {}
        }
        let instance = Box::new(Instance::<M>::new(logger, guid, interface));
        if instance.logger.wants(Category::Calls) {
            instance.log(Category::Calls, "fmi2Instantiate");
        }
        let c: fmi2Component = Box::into_raw(instance).cast();
        live::insert::<M>(c as usize, reporter);
        c
    }));
    made.unwrap_or(std::ptr::null_mut())
}

/// # Safety
/// `c` is any pointer (see [`component`]); a live instance of this FMU must not be used after.
pub unsafe fn free_instance<M: Model>(c: fmi2Component) {
    const NAME: &str = "fmi2FreeInstance";
    // SAFETY: forwarded precondition.
    let Some(instance) = (unsafe { component::<M>(c) }) else {
        refuse_component::<M>(c, NAME);
        return;
    };
    if instance.logger.wants(Category::Calls) {
        instance.log(Category::Calls, NAME);
    }
    // Out of the registry first: from here on no call can reach the instance.
    if !live::remove::<M>(c as usize) {
        return;
    }
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: `c` came from Box::into_raw in `instantiate` (it was registered as an
        // `Instance<M>`), and it has just left the registry, so no later call dereferences it.
        drop(unsafe { Box::from_raw(c.cast::<Instance<M>>()) });
    }));
}

// ---- instance functions -----------------------------------------------------------------
// Each `# Safety` section is the same: `c` is NULL or a live component of this FMU, and every
// other pointer is NULL or valid for the lengths given, as the FMI 2.0 standard requires.

/// # Safety
/// See the note above.
pub unsafe fn set_debug_logging<M: Model>(
    c: fmi2Component,
    logging_on: fmi2Boolean,
    n: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    // SAFETY: `with` dereferences `c` only if it is a live instance of `M`;
    // `categories` holds `n` NUL-terminated strings (the precondition; `slice` and `string` check NULL,
    // alignment and length).
    unsafe {
        with::<M>(c, Call::SetDebugLogging, "fmi2SetDebugLogging", |inst| {
            let names = slice(categories, n, "categories")?;
            let names: Vec<&CStr> = names.iter().map(|&s| string(s, "a category name")).collect::<CallResult<_>>()?;
            inst.set_debug_logging(logging_on != fmi2False, &names)
        })
    }
}

/// # Safety
/// See the note above.
pub unsafe fn setup_experiment<M: Model>(
    c: fmi2Component,
    tolerance_defined: fmi2Boolean,
    tolerance: fmi2Real,
    start_time: fmi2Real,
    stop_time_defined: fmi2Boolean,
    stop_time: fmi2Real,
) -> fmi2Status {
    // SAFETY: `with` dereferences `c` only if it is a live instance of `M`; there is no other pointer.
    unsafe {
        with::<M>(c, Call::SetupExperiment, "fmi2SetupExperiment", |inst| {
            let tol = (tolerance_defined != fmi2False).then_some(tolerance);
            let stop = (stop_time_defined != fmi2False).then_some(stop_time);
            inst.setup_experiment(tol, start_time, stop)
        })
    }
}

/// # Safety
/// See the note above.
pub unsafe fn enter_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: `with` dereferences `c` only if it is a live instance of `M`; there is no other pointer.
    unsafe {
        with::<M>(c, Call::EnterInitializationMode, "fmi2EnterInitializationMode", Instance::enter_initialization_mode)
    }
}

/// # Safety
/// See the note above.
pub unsafe fn exit_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: `with` dereferences `c` only if it is a live instance of `M`; there is no other pointer.
    unsafe {
        with::<M>(c, Call::ExitInitializationMode, "fmi2ExitInitializationMode", Instance::exit_initialization_mode)
    }
}

/// # Safety
/// See the note above.
pub unsafe fn terminate<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: `with` dereferences `c` only if it is a live instance of `M`; there is no other pointer.
    unsafe { with::<M>(c, Call::Terminate, "fmi2Terminate", Instance::terminate) }
}

/// # Safety
/// See the note above.
pub unsafe fn reset<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: `with` dereferences `c` only if it is a live instance of `M`; there is no other pointer.
    unsafe { with::<M>(c, Call::Reset, "fmi2Reset", Instance::reset) }
}

/// fmi2GetReal, fmi2GetInteger: one accessor for every value type.
///
/// # Safety
/// See the note above.
pub unsafe fn get<M: Model, T: Scalar>(
    c: fmi2Component,
    name: &'static str,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *mut T,
) -> fmi2Status {
    // SAFETY: `with` dereferences `c` only if it is a live instance of `M`;
    // `vr` holds `n` readable and `value` `n` writable values (the precondition; `slice`/`slice_mut`
    // check NULL, alignment and length).
    unsafe { with::<M>(c, Call::Get, name, |inst| inst.get(slice(vr, n, "vr")?, slice_mut(value, n, "value")?)) }
}

/// fmi2SetReal, fmi2SetInteger.
///
/// # Safety
/// See the note above.
pub unsafe fn set<M: Model, T: Scalar>(
    c: fmi2Component,
    call: Call,
    name: &'static str,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *const T,
) -> fmi2Status {
    // SAFETY: `with` dereferences `c` only if it is a live instance of `M`;
    // `vr` and `value` hold `n` readable values (the precondition; `slice` checks NULL, alignment, length).
    unsafe { with::<M>(c, call, name, |inst| inst.set(slice(vr, n, "vr")?, slice(value, n, "value")?)) }
}

/// Boolean and String access: our models have no such variables, so any value reference is
/// unknown (an empty request is fine).
///
/// # Safety
/// See the note above.
pub unsafe fn no_variables_of_type<M: Model, T>(
    c: fmi2Component,
    call: Call,
    name: &'static str,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *const T,
) -> fmi2Status {
    // SAFETY: `with` dereferences `c` only if it is a live instance of `M`;
    // `vr` and `value` hold `n` readable values (the precondition; `slice` checks NULL, alignment, length).
    unsafe {
        with::<M>(c, call, name, |_| {
            let vrs = slice(vr, n, "vr")?;
            slice(value, n, "value")?;
            match vrs.first() {
                None => Ok(()),
                Some(vr) => Err(format!("unknown value reference {vr} (this FMU has no variables of that type)")),
            }
        })
    }
}

/// # Safety
/// See the note above.
pub unsafe fn do_step<M: Model>(
    c: fmi2Component,
    current_communication_point: fmi2Real,
    communication_step_size: fmi2Real,
    _no_set_fmu_state_prior_to_current_point: fmi2Boolean,
) -> fmi2Status {
    // SAFETY: `with` dereferences `c` only if it is a live instance of `M`; there is no other pointer.
    unsafe {
        with::<M>(c, Call::DoStep, "fmi2DoStep", |inst| {
            if inst.logger.wants(Category::Calls) {
                let (t, h) = (Num(current_communication_point), Num(communication_step_size));
                inst.log(Category::Calls, &format!("fmi2DoStep(t = {t}, h = {h})"));
            }
            inst.do_step(current_communication_point, communication_step_size)
        })
    }
}

/// # Safety
/// See the note above.
pub unsafe fn cancel_step<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: `with` dereferences `c` only if it is a live instance of `M`; there is no other pointer.
    unsafe { with::<M>(c, Call::CancelStep, "fmi2CancelStep", |_| Ok(())) }
}

/// A capability this FMU does not declare: always fmi2Error with the reason.
///
/// # Safety
/// See the note above.
pub unsafe fn not_provided<M: Model>(
    c: fmi2Component,
    call: Call,
    name: &'static str,
    reason: &'static str,
) -> fmi2Status {
    // SAFETY: `with` dereferences `c` only if it is a live instance of `M`; there is no other pointer.
    unsafe { with::<M>(c, call, name, |_| Err(format!("not provided ({reason})"))) }
}

#[allow(non_upper_case_globals)] // the standard's names
fn kind_name(kind: fmi2StatusKind) -> CallResult<&'static str> {
    match kind {
        fmi2DoStepStatus => Ok("fmi2DoStepStatus"),
        fmi2PendingStatus => Ok("fmi2PendingStatus"),
        fmi2LastSuccessfulTime => Ok("fmi2LastSuccessfulTime"),
        fmi2Terminated => Ok("fmi2Terminated"),
        other => Err(format!("{other} is not an fmi2StatusKind")),
    }
}

/// The fmi2Get*Status family. Steps are synchronous, so only fmi2LastSuccessfulTime (Real) and
/// fmi2Terminated (Boolean; this FMU never asks to terminate) have values; other kinds answer
/// fmi2Discard, as the standard says for a status that is not available.
///
/// # Safety
/// See the note above; `value` points to a writable `T`.
pub unsafe fn get_status<M: Model, T>(
    c: fmi2Component,
    name: &'static str,
    kind: fmi2StatusKind,
    value: *mut T,
    answer: impl FnOnce(fmi2StatusKind, &Instance<M>) -> Option<T>,
) -> fmi2Status {
    // SAFETY: `with` dereferences `c` only if it is a live instance of `M`;
    // `value` is NULL or points to a writable `T` (the precondition; `write` checks NULL and alignment).
    unsafe {
        with_status::<M>(c, Call::GetStatus, name, |inst| {
            let kind_text = kind_name(kind)?;
            check_array(value.cast_const(), 1, "value")?;
            match answer(kind, inst) {
                Some(v) => write(value, v, "value").map(|()| fmi2OK),
                None => {
                    inst.log(Category::Warning, &format!("{name}: {kind_text} is not available from this FMU"));
                    Ok(fmi2Discard)
                }
            }
        })
    }
}

/// # Safety
/// See the note above; `state` points to an `fmi2FMUstate`.
pub unsafe fn get_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    // SAFETY: `with` dereferences `c` only if it is a live instance of `M`;
    // `state` is NULL or points to an `fmi2FMUstate` (the precondition; `read`/`write` check NULL, alignment).
    unsafe {
        with::<M>(c, Call::FmuState, "fmi2GetFMUstate", |inst| {
            let existing = read(state, "FMUstate")?;
            let address = inst.get_fmu_state(existing as usize)?;
            write(state, address as fmi2FMUstate, "FMUstate")
        })
    }
}

/// # Safety
/// See the note above. The state is looked up by address, never dereferenced.
pub unsafe fn set_fmu_state<M: Model>(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    // SAFETY: `with` dereferences `c` only if it is a live instance of `M`;
    // `state` is only looked up by address, never dereferenced.
    unsafe { with::<M>(c, Call::FmuState, "fmi2SetFMUstate", |inst| inst.set_fmu_state(state as usize)) }
}

/// # Safety
/// See the note above; `state` points to an `fmi2FMUstate`, set to NULL on success.
pub unsafe fn free_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    // SAFETY: `with` dereferences `c` only if it is a live instance of `M`;
    // `state` is NULL or points to an `fmi2FMUstate` (the precondition; `read`/`write` check alignment).
    unsafe {
        with::<M>(c, Call::FmuState, "fmi2FreeFMUstate", |inst| {
            if state.is_null() {
                return Ok(());
            }
            inst.free_fmu_state(read(state, "FMUstate")? as usize)?;
            write(state, std::ptr::null_mut(), "FMUstate")
        })
    }
}

/// # Safety
/// See the note above.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    // SAFETY: `with` dereferences `c` only if it is a live instance of `M`;
    // `state` is only looked up; `size` is NULL or writable (the precondition; `write` checks).
    unsafe {
        with::<M>(c, Call::FmuState, "fmi2SerializedFMUstateSize", |inst| {
            let bytes = inst.serialize_fmu_state(state as usize)?;
            write(size, bytes.len(), "size")
        })
    }
}

/// # Safety
/// See the note above; `buffer` holds `size` writable bytes.
pub unsafe fn serialize_fmu_state<M: Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    buffer: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    // SAFETY: `with` dereferences `c` only if it is a live instance of `M`;
    // `buffer` holds `size` writable bytes and at most `size` are written (the precondition; `slice_mut` checks).
    unsafe {
        with::<M>(c, Call::FmuState, "fmi2SerializeFMUstate", |inst| {
            let bytes = inst.serialize_fmu_state(state as usize)?;
            if size < bytes.len() {
                return Err(format!("buffer of {size} bytes is smaller than the state ({})", bytes.len()));
            }
            let out = slice_mut(buffer.cast::<u8>(), bytes.len(), "serializedState")?;
            out.copy_from_slice(&bytes);
            Ok(())
        })
    }
}

/// # Safety
/// See the note above; `bytes` holds `size` readable bytes, `state` points to a writable
/// `fmi2FMUstate` (its input value is not read).
pub unsafe fn deserialize_fmu_state<M: Model>(
    c: fmi2Component,
    bytes: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: `with` dereferences `c` only if it is a live instance of `M`;
    // `bytes` holds `size` readable bytes, `state` is writable (the precondition; `slice`/`write` check
    // NULL and alignment).
    unsafe {
        with::<M>(c, Call::FmuState, "fmi2DeSerializeFMUstate", |inst| {
            let data = slice(bytes.cast::<u8>(), size, "serializedState")?;
            // Checked before the work, so that a bad pointer changes nothing.
            check_array(state.cast_const(), 1, "FMUstate")?;
            let address = inst.deserialize_fmu_state(data)?;
            write(state, address as fmi2FMUstate, "FMUstate")
        })
    }
}

// ---- Model Exchange ---------------------------------------------------------------------
// Exported only for models with an Ode face (`export_fmu!(M, ode = N)`); N is the number of
// continuous states, and every array length the importer gives is checked against it.

/// # Safety
/// See the note above.
pub unsafe fn set_time<M: Model>(c: fmi2Component, time: fmi2Real) -> fmi2Status {
    // SAFETY: `with` dereferences `c` only if it is a live instance of `M`; there is no other pointer.
    unsafe {
        with::<M>(c, Call::SetTime, "fmi2SetTime", |inst| {
            if inst.logger.wants(Category::Calls) {
                inst.log(Category::Calls, &format!("fmi2SetTime(time = {})", Num(time)));
            }
            inst.set_time(time)
        })
    }
}

/// # Safety
/// See the note above; `x` holds `nx` readable values.
pub unsafe fn set_continuous_states<M: Ode<N>, const N: usize>(
    c: fmi2Component,
    x: *const fmi2Real,
    nx: usize,
) -> fmi2Status {
    // SAFETY: `with` dereferences `c` only if it is a live instance of `M`;
    // `x` holds `nx` readable values (the precondition; `slice` checks NULL, alignment, length).
    unsafe {
        with::<M>(c, Call::SetContinuousStates, "fmi2SetContinuousStates", |inst| {
            inst.set_continuous_states(slice(x, nx, "x")?)
        })
    }
}

/// # Safety
/// See the note above; `x` holds `nx` writable values.
pub unsafe fn get_continuous_states<M: Ode<N>, const N: usize>(
    c: fmi2Component,
    x: *mut fmi2Real,
    nx: usize,
) -> fmi2Status {
    // SAFETY: `with` dereferences `c` only if it is a live instance of `M`;
    // `x` holds `nx` writable values (the precondition; `slice_mut` checks NULL, alignment, length).
    unsafe {
        with::<M>(c, Call::GetContinuousStates, "fmi2GetContinuousStates", |inst| {
            inst.get_continuous_states(slice_mut(x, nx, "x")?)
        })
    }
}

/// # Safety
/// See the note above; `derivatives` holds `nx` writable values.
pub unsafe fn get_derivatives<M: Ode<N>, const N: usize>(
    c: fmi2Component,
    derivatives: *mut fmi2Real,
    nx: usize,
) -> fmi2Status {
    // SAFETY: `with` dereferences `c` only if it is a live instance of `M`;
    // `derivatives` holds `nx` writable values (the precondition; `slice_mut` checks NULL, alignment, length).
    unsafe {
        with::<M>(c, Call::GetDerivatives, "fmi2GetDerivatives", |inst| {
            inst.get_derivatives(slice_mut(derivatives, nx, "derivatives")?)
        })
    }
}

/// # Safety
/// See the note above; `x_nominal` holds `nx` writable values.
pub unsafe fn get_nominals<M: Ode<N>, const N: usize>(
    c: fmi2Component,
    x_nominal: *mut fmi2Real,
    nx: usize,
) -> fmi2Status {
    // SAFETY: `with` dereferences `c` only if it is a live instance of `M`;
    // `x_nominal` holds `nx` writable values (the precondition; `slice_mut` checks NULL, alignment, length).
    unsafe {
        with::<M>(c, Call::GetNominalsOfContinuousStates, "fmi2GetNominalsOfContinuousStates", |inst| {
            inst.get_nominals(slice_mut(x_nominal, nx, "x_nominal")?)
        })
    }
}

/// # Safety
/// See the note above; `indicators` holds `ni` writable values (ni must be 0 for our models).
pub unsafe fn get_event_indicators<M: Model>(c: fmi2Component, indicators: *mut fmi2Real, ni: usize) -> fmi2Status {
    // SAFETY: `with` dereferences `c` only if it is a live instance of `M`;
    // `indicators` is only checked, never read or written.
    unsafe {
        with::<M>(c, Call::GetEventIndicators, "fmi2GetEventIndicators", |inst| {
            check_array(indicators.cast_const(), ni, "eventIndicators")?;
            inst.get_event_indicators(ni)
        })
    }
}

/// # Safety
/// See the note above.
pub unsafe fn enter_event_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: `with` dereferences `c` only if it is a live instance of `M`; there is no other pointer.
    unsafe { with::<M>(c, Call::EnterEventMode, "fmi2EnterEventMode", Instance::enter_event_mode) }
}

/// # Safety
/// See the note above; `info` points to a writable `fmi2EventInfo`.
pub unsafe fn new_discrete_states<M: Model>(c: fmi2Component, info: *mut fmi2EventInfo) -> fmi2Status {
    // SAFETY: `with` dereferences `c` only if it is a live instance of `M`;
    // `info` is NULL or a writable `fmi2EventInfo` (the precondition; checked before `write`).
    unsafe {
        with::<M>(c, Call::NewDiscreteStates, "fmi2NewDiscreteStates", |inst| {
            // Checked before the work, so that a bad pointer changes nothing.
            check_array(info.cast_const(), 1, "fmi2EventInfo")?;
            let flags = inst.new_discrete_states()?;
            let boolean = |b: bool| if b { fmi2True } else { fmi2False };
            let answer = fmi2EventInfo {
                newDiscreteStatesNeeded: fmi2False,
                terminateSimulation: boolean(flags.terminate_simulation),
                nominalsOfContinuousStatesChanged: fmi2False,
                valuesOfContinuousStatesChanged: fmi2False,
                nextEventTimeDefined: fmi2False,
                nextEventTime: 0.0,
            };
            write(info, answer, "fmi2EventInfo")
        })
    }
}

/// # Safety
/// See the note above.
pub unsafe fn enter_continuous_time_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: `with` dereferences `c` only if it is a live instance of `M`; there is no other pointer.
    unsafe {
        with::<M>(c, Call::EnterContinuousTimeMode, "fmi2EnterContinuousTimeMode", Instance::enter_continuous_time_mode)
    }
}

/// # Safety
/// See the note above; both flag pointers point to a writable `fmi2Boolean`.
pub unsafe fn completed_integrator_step<M: Model>(
    c: fmi2Component,
    _no_set_fmu_state_prior_to_current_point: fmi2Boolean,
    enter_event_mode: *mut fmi2Boolean,
    terminate_simulation: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: `with` dereferences `c` only if it is a live instance of `M`;
    // both flags are NULL or writable `fmi2Boolean`s (the precondition; checked before `write`).
    unsafe {
        with::<M>(c, Call::CompletedIntegratorStep, "fmi2CompletedIntegratorStep", |inst| {
            check_array(enter_event_mode.cast_const(), 1, "enterEventMode")?;
            check_array(terminate_simulation.cast_const(), 1, "terminateSimulation")?;
            let flags = inst.completed_integrator_step()?;
            let boolean = |b: bool| if b { fmi2True } else { fmi2False };
            write(enter_event_mode, boolean(flags.enter_event_mode), "enterEventMode")?;
            write(terminate_simulation, boolean(flags.terminate_simulation), "terminateSimulation")
        })
    }
}

/// fmi2GetDirectionalDerivative of a model with an Ode face (both interfaces).
///
/// # Safety
/// See the note above; `unknowns` and `dv_unknown` hold `n_unknowns` values, `knowns` and
/// `dv_known` hold `n_knowns`.
pub unsafe fn get_directional_derivative<M: Ode<N>, const N: usize>(
    c: fmi2Component,
    unknowns: *const fmi2ValueReference,
    n_unknowns: usize,
    knowns: *const fmi2ValueReference,
    n_knowns: usize,
    dv_known: *const fmi2Real,
    dv_unknown: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: `with` dereferences `c` only if it is a live instance of `M`;
    // the four arrays hold the lengths given (the precondition; `slice`/`slice_mut` check NULL, alignment, length).
    unsafe {
        with::<M>(c, Call::GetDirectionalDerivative, "fmi2GetDirectionalDerivative", |inst| {
            let unknowns = slice(unknowns, n_unknowns, "vUnknown_ref")?;
            let knowns = slice(knowns, n_knowns, "vKnown_ref")?;
            let seed = slice(dv_known, n_knowns, "dvKnown")?;
            let out = slice_mut(dv_unknown, n_unknowns, "dvUnknown")?;
            inst.directional_derivative::<N>(unknowns, knowns, seed, out)
        })
    }
}
