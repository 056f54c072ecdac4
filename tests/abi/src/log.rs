//! The recording logger (every message of an instance, by instance) and memory callbacks
//! that count their calls.

use std::alloc::Layout;
use std::ffi::{c_char, c_void, CStr};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};

use fmu_framework::fmi2::ffi::*;

static ALLOCATE_CALLS: AtomicUsize = AtomicUsize::new(0);
static FREE_CALLS: AtomicUsize = AtomicUsize::new(0);

/// (allocateMemory calls, freeMemory calls) so far in this process, through
/// [`Log::counting_callbacks`].
pub fn memory_calls() -> (usize, usize) {
    (ALLOCATE_CALLS.load(Ordering::SeqCst), FREE_CALLS.load(Ordering::SeqCst))
}

/// Room before each block for its size, keeping the block 16-aligned like calloc's.
const HEADER: usize = 16;

/// fmi2CallbackAllocateMemory: calloc semantics (zeroed; NULL for an impossible size).
unsafe extern "C" fn counting_allocate(nobj: usize, size: usize) -> *mut c_void {
    ALLOCATE_CALLS.fetch_add(1, Ordering::SeqCst);
    let Some(total) = nobj.checked_mul(size).and_then(|n| n.checked_add(HEADER)) else { return std::ptr::null_mut() };
    let Ok(layout) = Layout::from_size_align(total, HEADER) else { return std::ptr::null_mut() };
    // SAFETY: the layout has a non-zero size (at least HEADER).
    let block = unsafe { std::alloc::alloc_zeroed(layout) };
    if block.is_null() {
        return block.cast();
    }
    // SAFETY: the block has HEADER >= size_of::<usize>() bytes in front, 16-aligned.
    unsafe {
        block.cast::<usize>().write(total);
        block.add(HEADER).cast()
    }
}

/// fmi2CallbackFreeMemory: free semantics (NULL is ignored).
unsafe extern "C" fn counting_free(p: *mut c_void) {
    FREE_CALLS.fetch_add(1, Ordering::SeqCst);
    if p.is_null() {
        return;
    }
    // SAFETY: `p` came from `counting_allocate`, which put the total size HEADER bytes before it.
    unsafe {
        let block = p.cast::<u8>().sub(HEADER);
        let total = block.cast::<usize>().read();
        std::alloc::dealloc(block, Layout::from_size_align_unchecked(total, HEADER));
    }
}

/// One call of the logger callback.
#[derive(Clone, Debug)]
pub struct LogRecord {
    pub environment: usize,
    pub instance_name_ptr: usize,
    pub instance_name: String,
    pub status: fmi2Status,
    pub category: String,
    /// The message exactly as passed, i.e. as a printf format ('%' doubled).
    pub message: String,
}

/// The messages of one instance; its address is the instance's componentEnvironment.
#[derive(Default)]
pub struct Log {
    records: Mutex<Vec<LogRecord>>,
}

fn text(s: *const c_char) -> String {
    if s.is_null() {
        "<NULL>".into()
    } else {
        // SAFETY: the FMU passes NUL-terminated strings (or NULL, handled above).
        unsafe { CStr::from_ptr(s) }.to_string_lossy().into_owned()
    }
}

/// The logger, with the fixed arguments of `fmi2CallbackLogger` only.
unsafe extern "C" fn record(
    environment: fmi2ComponentEnvironment,
    instance_name: fmi2String,
    status: fmi2Status,
    category: fmi2String,
    message: fmi2String,
) {
    if environment.is_null() {
        return;
    }
    // SAFETY: the environment we pass to fmi2Instantiate is always `Arc::as_ptr` of a live Log.
    let log = unsafe { &*environment.cast::<Log>() };
    let entry = LogRecord {
        environment: environment as usize,
        instance_name_ptr: instance_name as usize,
        instance_name: text(instance_name),
        status,
        category: text(category),
        message: text(message),
    };
    log.records.lock().unwrap_or_else(|e| e.into_inner()).push(entry);
}

#[cfg(not(any(target_arch = "x86_64", target_arch = "aarch64")))]
compile_error!("the recording logger relies on the variadic calling convention of x86-64 or AArch64");

impl Log {
    /// `record` as the variadic `fmi2CallbackLogger`.
    pub fn logger() -> fmi2CallbackLogger {
        type Fixed = unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String);
        type Variadic =
            unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...);
        // SAFETY: stable Rust cannot define a variadic function, so the fixed-argument `record`
        // is called through the variadic type. On x86-64 System V and on AArch64 (AAPCS64 and
        // Apple's variant alike) the named arguments of a variadic call are passed exactly as
        // in a non-variadic call; the extras (the FMU passes none, having escaped '%') would go
        // to registers/stack the callee never reads, and the x86-64 `%al` vector count is
        // ignored by a non-variadic callee. Other targets are refused by the compile_error above.
        Some(unsafe { std::mem::transmute::<Fixed, Variadic>(record) })
    }

    /// Callbacks whose componentEnvironment is this log.
    pub fn callbacks(self: &Arc<Self>) -> fmi2CallbackFunctions {
        fmi2CallbackFunctions {
            logger: Self::logger(),
            allocateMemory: None, // canNotUseMemoryManagementFunctions="true"
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: Arc::as_ptr(self).cast_mut().cast(),
        }
    }

    /// As [`Log::callbacks`], with counting allocateMemory/freeMemory ([`memory_calls`]).
    pub fn counting_callbacks(self: &Arc<Self>) -> fmi2CallbackFunctions {
        fmi2CallbackFunctions {
            allocateMemory: Some(counting_allocate),
            freeMemory: Some(counting_free),
            ..self.callbacks()
        }
    }

    pub fn environment(self: &Arc<Self>) -> usize {
        Arc::as_ptr(self) as usize
    }

    pub fn records(&self) -> Vec<LogRecord> {
        self.records.lock().unwrap_or_else(|e| e.into_inner()).clone()
    }

    pub fn messages(&self) -> Vec<String> {
        self.records().into_iter().map(|r| r.message).collect()
    }

    pub fn errors(&self) -> Vec<String> {
        self.records().into_iter().filter(|r| r.status == fmi2Error).map(|r| r.message).collect()
    }

    pub fn clear(&self) {
        self.records.lock().unwrap_or_else(|e| e.into_inner()).clear();
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    pub fn len(&self) -> usize {
        self.records.lock().unwrap_or_else(|e| e.into_inner()).len()
    }

    /// Forgets every record after the first `n`.
    pub fn truncate(&self, n: usize) {
        self.records.lock().unwrap_or_else(|e| e.into_inner()).truncate(n);
    }
}
