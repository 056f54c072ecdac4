//! A fixed-step Gauss-Seidel co-simulation loop over FMI 2.0 and FMI 3.0 Co-Simulation
//! instances that another program has loaded, instantiated and initialized (the Python master,
//! through fmpy).
//!
//! The caller hands over, per FMU, its FMI version, its component or instance and three of its C
//! functions (`fmi2GetReal`, `fmi2SetReal`, `fmi2DoStep`, or `fmi3GetFloat64`,
//! `fmi3SetFloat64`, `fmi3DoStep`), and a list of *ops*: each one a get into, or a set from, a
//! contiguous slice of the current row of the caller's buffer. The two versions mix freely. A
//! connection is a get of the source into some columns followed by a set of the destination from
//! the same columns; master-supplied signals are columns the caller filled before the run. At
//! every communication point t_k:
//!
//! 1. the first `row_ops` ops, in order (they fill row k);
//! 2. if a check callback is given, and `check_every` rows are unchecked or k is the last point:
//!    `check(user, first_unchecked, k)`; non-zero stops the loop;
//! 3. at the last point, nothing more; otherwise the remaining ops in order, then the step
//!    from times[k] by steps[k] of every FMU in index order: `fmi2DoStep(.., fmi2True)`, or
//!    `fmi3DoStep(.., noSetFMUStatePriorToCurrentPoint = true, ..)`.
//!
//! Any status above Warning stops the loop and is reported (which FMU, which function, the
//! status, the point and its time), and so does an fmi3DoStep that sets terminateSimulation or
//! earlyReturn (status [`STATUS_STEP_ENDED`]: a fixed-step loop cannot go on from there;
//! eventHandlingNeeded is not looked at, the instances being made without Event Mode). The crate
//! knows nothing of any particular model.
//!
//! Before the loop starts, [`cosim_run`] checks everything it is given: pointers, counts, that
//! every op's columns lie in a row, that every value reference is one the caller declared
//! readable (gets) or writable (sets) for that FMU, that the buffer, times and steps agree in
//! shape, and that every time and step is finite (steps > 0). Anything inconsistent is refused
//! with a message and no FMU function is called. No panic crosses `extern "C"`.
//!
//! The C declarations are in `include/cosim_loop.h`.

use std::ffi::{c_char, c_int, c_void, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};

/// Version of the C ABI below; [`cosim_abi_version`] returns it. 2: FMI 3.0 instances
/// (`CosimFmu.fmi_version`).
pub const ABI_VERSION: u32 = 2;

/// `fmi2GetRealTYPE`.
pub type GetRealFn = unsafe extern "C" fn(component: *mut c_void, vr: *const u32, nvr: usize, value: *mut f64) -> c_int;
/// `fmi2SetRealTYPE`.
pub type SetRealFn =
    unsafe extern "C" fn(component: *mut c_void, vr: *const u32, nvr: usize, value: *const f64) -> c_int;
/// `fmi2DoStepTYPE`.
pub type DoStepFn =
    unsafe extern "C" fn(component: *mut c_void, t: f64, h: f64, no_set_fmu_state_prior: c_int) -> c_int;
/// `fmi3GetFloat64TYPE`.
pub type GetFloat64Fn =
    unsafe extern "C" fn(instance: *mut c_void, vr: *const u32, nvr: usize, values: *mut f64, n_values: usize) -> c_int;
/// `fmi3SetFloat64TYPE`.
pub type SetFloat64Fn = unsafe extern "C" fn(
    instance: *mut c_void,
    vr: *const u32,
    nvr: usize,
    values: *const f64,
    n_values: usize,
) -> c_int;
/// `fmi3DoStepTYPE` (fmi3Boolean is C's bool).
pub type DoStep3Fn = unsafe extern "C" fn(
    instance: *mut c_void,
    t: f64,
    h: f64,
    no_set_fmu_state_prior: bool,
    event_handling_needed: *mut bool,
    terminate_simulation: *mut bool,
    early_return: *mut bool,
    last_successful_time: *mut f64,
) -> c_int;
/// The caller's check: rows `first..=last` are complete; return 0 to go on, anything else to stop.
pub type CheckFn = unsafe extern "C" fn(user: *mut c_void, first: usize, last: usize) -> c_int;

/// `CosimOp.kind`: `fmi2GetReal` into `row[column .. column + n]`.
pub const OP_GET: u32 = 0;
/// `CosimOp.kind`: `fmi2SetReal` from `row[column .. column + n]`.
pub const OP_SET: u32 = 1;

/// `CosimResult.function`.
pub const FN_GET_REAL: u32 = 0;
pub const FN_SET_REAL: u32 = 1;
pub const FN_DO_STEP: u32 = 2;

/// `CosimResult.outcome` (also the return value of [`cosim_run`]).
pub const OUTCOME_COMPLETED: i32 = 0;
/// An FMI call answered a status above fmi2Warning.
pub const OUTCOME_FMU_ERROR: i32 = 1;
/// The check callback asked to stop.
pub const OUTCOME_STOPPED: i32 = 2;
/// The arguments were refused before any FMU function was called; `message` says why.
pub const OUTCOME_REFUSED: i32 = -1;
/// A defect of this library (a caught panic); `message` says where.
pub const OUTCOME_INTERNAL: i32 = -2;

/// `CosimResult.status` of an fmi3DoStep that answered OK or Warning but set
/// terminateSimulation or earlyReturn (outcome [`OUTCOME_FMU_ERROR`]).
pub const STATUS_STEP_ENDED: c_int = 0x100;

/// fmi2Warning and fmi3Warning: a status above it stops the loop.
const FMI2_WARNING: c_int = 1;
const FMI2_TRUE: c_int = 1;
const MESSAGE_LEN: usize = 256;

/// One FMU instance.
#[derive(Clone, Copy)]
#[repr(C)]
pub struct CosimFmu {
    /// For messages: NULL or a NUL-terminated string.
    pub name: *const c_char,
    /// The fmi2Component, or the fmi3Instance.
    pub component: *mut c_void,
    /// fmi2GetReal; for FMI 3.0 fmi3GetFloat64 (of type [`GetFloat64Fn`]) cast to this type.
    pub get_real: Option<GetRealFn>,
    /// fmi2SetReal; for FMI 3.0 fmi3SetFloat64 ([`SetFloat64Fn`]), cast.
    pub set_real: Option<SetRealFn>,
    /// fmi2DoStep; for FMI 3.0 fmi3DoStep ([`DoStep3Fn`]), cast.
    pub do_step: Option<DoStepFn>,
    /// The value references an op may read (the FMU's Real variables).
    pub readable: *const u32,
    pub n_readable: usize,
    /// The value references an op may write (its Real inputs and tunable parameters).
    pub writable: *const u32,
    pub n_writable: usize,
    /// 2 or 3: which FMI version the instance and the three functions are of.
    pub fmi_version: u32,
}

/// One FMI call of a communication point on a slice of the current row.
#[derive(Clone, Copy)]
#[repr(C)]
pub struct CosimOp {
    /// [`OP_GET`] or [`OP_SET`].
    pub kind: u32,
    /// Index into `CosimWiring.fmus`.
    pub fmu: u32,
    pub vrs: *const u32,
    pub n: usize,
    /// First column of the slice; the op reads or writes `row[column .. column + n]`.
    pub column: usize,
}

/// The fixed part of a loop: FMUs, ops and the row they work on.
#[repr(C)]
pub struct CosimWiring {
    pub fmus: *const CosimFmu,
    pub n_fmus: usize,
    pub ops: *const CosimOp,
    pub n_ops: usize,
    /// The first `row_ops` ops fill the row and are also made at the last point; the others only
    /// feed a step and are not.
    pub row_ops: usize,
    /// Doubles per row.
    pub row_len: usize,
}

/// One run: the buffer and the grid.
#[repr(C)]
pub struct CosimRun {
    /// `n_rows` × `row_len` doubles, row-major (a C-contiguous numpy array of that shape).
    pub rows: *mut f64,
    pub n_rows: usize,
    pub row_len: usize,
    /// The communication points t_0 .. t_N: `n_times` must equal `n_rows`.
    pub times: *const f64,
    pub n_times: usize,
    /// `steps[k]` is the step from t_k given to fmi2DoStep: `n_steps` must equal `n_rows - 1`.
    pub steps: *const f64,
    pub n_steps: usize,
    /// Optional (NULL: none).
    pub check: Option<CheckFn>,
    pub check_user: *mut c_void,
    /// Rows per check (≥ 1 when `check` is given).
    pub check_every: usize,
}

/// What happened. `fmu`, `function` and `status` are meaningful for [`OUTCOME_FMU_ERROR`];
/// `point` (k) and `time` (t_k) for every outcome but a refusal: the point where the loop stopped,
/// or the last one (`n_rows - 1`) when it completed.
#[repr(C)]
pub struct CosimResult {
    pub outcome: i32,
    pub fmu: u32,
    pub function: u32,
    pub status: i32,
    pub point: usize,
    pub time: f64,
    /// NUL-terminated, UTF-8: why the run was refused, or what failed; empty when completed.
    pub message: [c_char; MESSAGE_LEN],
}

impl CosimResult {
    fn new(outcome: i32) -> Self {
        CosimResult { outcome, fmu: 0, function: 0, status: 0, point: 0, time: 0.0, message: [0; MESSAGE_LEN] }
    }

    fn with_message(mut self, text: &str) -> Self {
        // Truncate at a character boundary, keep the terminating NUL.
        let mut end = text.len().min(MESSAGE_LEN - 1);
        while !text.is_char_boundary(end) {
            end -= 1;
        }
        for (slot, byte) in self.message.iter_mut().zip(text.as_bytes()[..end].iter()) {
            *slot = *byte as c_char;
        }
        self.message[end] = 0;
        self
    }

    /// The message as a Rust string (for tests and Rust callers).
    pub fn message(&self) -> String {
        let bytes: Vec<u8> = self.message.iter().take_while(|&&c| c != 0).map(|&c| c as u8).collect();
        String::from_utf8_lossy(&bytes).into_owned()
    }
}

/// The ABI version this library implements ([`ABI_VERSION`]).
#[no_mangle]
pub extern "C" fn cosim_abi_version() -> u32 {
    ABI_VERSION
}

/// `sizeof` of the ABI's structs, so a caller can check its declarations: 0 `CosimFmu`,
/// 1 `CosimOp`, 2 `CosimWiring`, 3 `CosimRun`, 4 `CosimResult`; 0 for anything else.
#[no_mangle]
pub extern "C" fn cosim_struct_size(which: u32) -> usize {
    match which {
        0 => std::mem::size_of::<CosimFmu>(),
        1 => std::mem::size_of::<CosimOp>(),
        2 => std::mem::size_of::<CosimWiring>(),
        3 => std::mem::size_of::<CosimRun>(),
        4 => std::mem::size_of::<CosimResult>(),
        _ => 0,
    }
}

/// Runs the loop `wiring` describes over the buffer and grid of `run`; fills `*result` and
/// returns its `outcome`. With a NULL `result` nothing is done and [`OUTCOME_REFUSED`] returned.
///
/// # Safety
/// Every non-NULL pointer must be valid for the count given beside it (arrays of that many
/// elements; `rows` for `n_rows * row_len` doubles, writable), the components must be live
/// instances of the FMUs whose functions are given, `name`s NULL or NUL-terminated, and nothing
/// else may use the buffer or the instances until the call returns. What can be checked is
/// checked (see the crate documentation).
#[no_mangle]
pub unsafe extern "C" fn cosim_run(wiring: *const CosimWiring, run: *const CosimRun, result: *mut CosimResult) -> i32 {
    if result.is_null() {
        return OUTCOME_REFUSED;
    }
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: the caller guarantees the pointers and counts it passes (this function's contract);
        // `Plan::new` checks NULLs, counts and shapes before making any slice of them.
        match unsafe { Plan::new(wiring, run) } {
            Ok(plan) => plan.execute(),
            Err(message) => CosimResult::new(OUTCOME_REFUSED).with_message(&format!("cosim_run refused: {message}")),
        }
    }))
    .unwrap_or_else(|panic| {
        let what = panic
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| panic.downcast_ref::<String>().cloned())
            .unwrap_or_default();
        CosimResult::new(OUTCOME_INTERNAL).with_message(&format!("cosim_run: internal error (panic: {what})"))
    });
    let code = outcome.outcome;
    // SAFETY: `result` is non-NULL and, by the contract, valid for writing one CosimResult.
    unsafe { result.write(outcome) };
    code
}

// ---- checked views of the arguments -----------------------------------------------------------

/// The three functions of a communication point, as the FMU's version declares them.
enum Calls {
    Fmi2 { get: GetRealFn, set: SetRealFn, step: DoStepFn },
    Fmi3 { get: GetFloat64Fn, set: SetFloat64Fn, step: DoStep3Fn },
}

struct Fmu {
    name: String,
    component: *mut c_void,
    calls: Calls,
}

impl Fmu {
    /// The names of the get, set and step functions, for messages.
    fn function_name(&self, function: u32) -> &'static str {
        let names = match self.calls {
            Calls::Fmi2 { .. } => ["fmi2GetReal", "fmi2SetReal", "fmi2DoStep"],
            Calls::Fmi3 { .. } => ["fmi3GetFloat64", "fmi3SetFloat64", "fmi3DoStep"],
        };
        names[function as usize]
    }
}

#[derive(Clone, Copy, PartialEq)]
enum Kind {
    Get,
    Set,
}

struct Op<'a> {
    kind: Kind,
    fmu: usize,
    vrs: &'a [u32],
    column: usize,
}

struct Check {
    function: CheckFn,
    user: *mut c_void,
    every: usize,
}

/// Everything `cosim_run` was given, checked.
struct Plan<'a> {
    fmus: Vec<Fmu>,
    ops: Vec<Op<'a>>,
    row_ops: usize,
    row_len: usize,
    /// `n_rows * row_len` doubles; kept as a raw pointer because the FMUs and the check callback
    /// read and write it during the loop.
    rows: *mut f64,
    n_rows: usize,
    times: &'a [f64],
    steps: &'a [f64],
    check: Option<Check>,
}

/// A slice from a C array; NULL is accepted only for an empty one.
///
/// # Safety
/// A non-NULL `ptr` must be valid for reading `n` elements for `'a`.
unsafe fn slice<'a, T>(ptr: *const T, n: usize, what: &str) -> Result<&'a [T], String> {
    if n == 0 {
        return Ok(&[]);
    }
    if ptr.is_null() {
        return Err(format!("{what} is NULL with a count of {n}"));
    }
    if !ptr.is_aligned() {
        return Err(format!("{what} is not aligned for its element type"));
    }
    if n.checked_mul(std::mem::size_of::<T>()).map_or(true, |bytes| bytes > isize::MAX as usize) {
        return Err(format!("{what}: count {n} is too large"));
    }
    // SAFETY: non-NULL, aligned, the size fits an allocation, and the caller guarantees `n`
    // readable elements.
    Ok(unsafe { std::slice::from_raw_parts(ptr, n) })
}

impl<'a> Plan<'a> {
    /// # Safety
    /// As for [`cosim_run`].
    unsafe fn new(wiring: *const CosimWiring, run: *const CosimRun) -> Result<Plan<'a>, String> {
        if wiring.is_null() {
            return Err("the wiring is NULL".into());
        }
        if run.is_null() {
            return Err("the run is NULL".into());
        }
        // SAFETY: non-NULL, and the caller guarantees each points to one valid struct.
        let (w, r) = unsafe { (&*wiring, &*run) };
        // SAFETY: the caller guarantees the arrays and counts of the wiring.
        let c_fmus = unsafe { slice(w.fmus, w.n_fmus, "wiring.fmus")? };
        if c_fmus.is_empty() {
            return Err("the wiring has no FMU".into());
        }
        if c_fmus.len() > u32::MAX as usize {
            return Err(format!("{} FMUs are too many", c_fmus.len()));
        }
        let mut fmus = Vec::with_capacity(c_fmus.len());
        let mut readable = Vec::with_capacity(c_fmus.len());
        let mut writable = Vec::with_capacity(c_fmus.len());
        for (i, f) in c_fmus.iter().enumerate() {
            let name = if f.name.is_null() {
                format!("FMU {i}")
            } else {
                // SAFETY: a non-NULL name is NUL-terminated by the contract.
                format!("FMU {i} '{}'", unsafe { CStr::from_ptr(f.name) }.to_string_lossy())
            };
            if f.component.is_null() {
                return Err(format!("{name}: the component is NULL"));
            }
            let functions = match f.fmi_version {
                2 => "fmi2GetReal, fmi2SetReal and fmi2DoStep",
                3 => "fmi3GetFloat64, fmi3SetFloat64 and fmi3DoStep",
                other => return Err(format!("{name}: FMI version {other} (2 or 3)")),
            };
            let (Some(get), Some(set), Some(step)) = (f.get_real, f.set_real, f.do_step) else {
                return Err(format!("{name}: {functions} must all be given"));
            };
            let calls = if f.fmi_version == 2 {
                Calls::Fmi2 { get, set, step }
            } else {
                // SAFETY: for an FMI 3.0 instance the caller passes fmi3GetFloat64, fmi3SetFloat64
                // and fmi3DoStep in these fields (the contract of `CosimFmu`): the transmutes give
                // the pointers back the types of the functions they point to; all function
                // pointers have one size.
                unsafe {
                    Calls::Fmi3 {
                        get: std::mem::transmute::<GetRealFn, GetFloat64Fn>(get),
                        set: std::mem::transmute::<SetRealFn, SetFloat64Fn>(set),
                        step: std::mem::transmute::<DoStepFn, DoStep3Fn>(step),
                    }
                }
            };
            // SAFETY: the caller guarantees these arrays and counts.
            readable.push(unsafe { slice(f.readable, f.n_readable, &format!("{name}: readable"))? });
            // SAFETY: as above.
            writable.push(unsafe { slice(f.writable, f.n_writable, &format!("{name}: writable"))? });
            fmus.push(Fmu { name, component: f.component, calls });
        }
        if w.row_len == 0 {
            return Err("the wiring's row length is 0".into());
        }
        // SAFETY: the caller guarantees the ops array and count.
        let c_ops = unsafe { slice(w.ops, w.n_ops, "wiring.ops")? };
        if w.row_ops > c_ops.len() {
            return Err(format!("row_ops = {} but there are {} ops", w.row_ops, c_ops.len()));
        }
        let mut ops = Vec::with_capacity(c_ops.len());
        for (j, op) in c_ops.iter().enumerate() {
            let kind = match op.kind {
                OP_GET => Kind::Get,
                OP_SET => Kind::Set,
                other => return Err(format!("op {j}: unknown kind {other} (0 get, 1 set)")),
            };
            let fmu = op.fmu as usize;
            let Some(f) = fmus.get(fmu) else {
                return Err(format!("op {j}: FMU index {fmu} but the wiring has {} FMUs", fmus.len()));
            };
            let function = f.function_name(if kind == Kind::Get { FN_GET_REAL } else { FN_SET_REAL });
            let what = format!("op {j} ({function} on {})", f.name);
            if op.n == 0 {
                return Err(format!("{what}: no value reference"));
            }
            if op.column.checked_add(op.n).map_or(true, |end| end > w.row_len) {
                return Err(format!(
                    "{what}: columns {}..{} do not fit a row of {} doubles",
                    op.column,
                    op.column.saturating_add(op.n),
                    w.row_len
                ));
            }
            // SAFETY: the caller guarantees the op's vrs array and count.
            let vrs = unsafe { slice(op.vrs, op.n, &format!("{what}: vrs"))? };
            let (allowed, list) =
                if kind == Kind::Get { (readable[fmu], "readable") } else { (writable[fmu], "writable") };
            if let Some(vr) = vrs.iter().find(|vr| !allowed.contains(vr)) {
                return Err(format!(
                    "{what}: value reference {vr} is not among the {} {list} Real variables declared for that FMU",
                    allowed.len()
                ));
            }
            ops.push(Op { kind, fmu, vrs, column: op.column });
        }

        if r.row_len != w.row_len {
            return Err(format!("the buffer's rows have {} doubles, the wiring's {}", r.row_len, w.row_len));
        }
        if r.n_rows == 0 {
            return Err("the buffer has no row".into());
        }
        if r.n_times != r.n_rows {
            return Err(format!("{} times for {} rows (one time per row)", r.n_times, r.n_rows));
        }
        if r.n_steps != r.n_rows - 1 {
            return Err(format!("{} steps for {} rows (one step fewer than rows)", r.n_steps, r.n_rows));
        }
        let Some(cells) = r.n_rows.checked_mul(r.row_len) else {
            return Err(format!("{} rows of {} doubles are too many", r.n_rows, r.row_len));
        };
        if r.rows.is_null() {
            return Err("the buffer is NULL".into());
        }
        // SAFETY: checks pointer, alignment and size only; the slice is dropped at once (the
        // loop works through the raw pointer).
        unsafe { slice(r.rows.cast_const(), cells, "the buffer")? };
        // SAFETY: the caller guarantees the times and steps arrays and counts.
        let times = unsafe { slice(r.times, r.n_times, "times")? };
        // SAFETY: as above.
        let steps = unsafe { slice(r.steps, r.n_steps, "steps")? };
        if let Some(k) = times.iter().position(|t| !t.is_finite()) {
            return Err(format!("times[{k}] = {} is not finite", times[k]));
        }
        if let Some(k) = steps.iter().position(|h| !(h.is_finite() && *h > 0.0)) {
            return Err(format!("steps[{k}] = {} is not a finite step > 0", steps[k]));
        }
        let check = match r.check {
            None => None,
            Some(_) if r.check_every == 0 => return Err("check_every must be ≥ 1 with a check".into()),
            Some(function) => Some(Check { function, user: r.check_user, every: r.check_every }),
        };
        Ok(Plan {
            fmus,
            ops,
            row_ops: w.row_ops,
            row_len: w.row_len,
            rows: r.rows,
            n_rows: r.n_rows,
            times,
            steps,
            check,
        })
    }

    fn execute(&self) -> CosimResult {
        let last = self.n_rows - 1;
        let mut unchecked = 0; // first row not yet shown to the check
        for k in 0..=last {
            // SAFETY: k < n_rows, and the buffer holds n_rows * row_len doubles (checked in `new`).
            let row = unsafe { self.rows.add(k * self.row_len) };
            if let Err((fmu, function, status)) = self.make_ops(&self.ops[..self.row_ops], row) {
                return self.failure(fmu, function, status, k);
            }
            if let Some(check) = &self.check {
                if k == last || k + 1 - unchecked >= check.every {
                    // SAFETY: a callback the caller gave, called with its own user pointer and rows
                    // that are complete (the FMUs do not hold on to the buffer between calls).
                    if unsafe { (check.function)(check.user, unchecked, k) } != 0 {
                        return self.stopped(OUTCOME_STOPPED, k).with_message("stopped by the check");
                    }
                    unchecked = k + 1;
                }
            }
            if k == last {
                break;
            }
            if let Err((fmu, function, status)) = self.make_ops(&self.ops[self.row_ops..], row) {
                return self.failure(fmu, function, status, k);
            }
            let (t, h) = (self.times[k], self.steps[k]);
            for (i, f) in self.fmus.iter().enumerate() {
                let status = match f.calls {
                    // SAFETY: the caller's fmi2DoStep of this live component (contract of cosim_run).
                    Calls::Fmi2 { step, .. } => unsafe { step(f.component, t, h, FMI2_TRUE) },
                    Calls::Fmi3 { step, .. } => {
                        let (mut event, mut terminate, mut early, mut last) = (false, false, false, t);
                        // SAFETY: the caller's fmi3DoStep of this live instance, with valid pointers
                        // to locals for its four outputs.
                        let status =
                            unsafe { step(f.component, t, h, true, &mut event, &mut terminate, &mut early, &mut last) };
                        if status <= FMI2_WARNING && (terminate || early) {
                            STATUS_STEP_ENDED
                        } else {
                            status
                        }
                    }
                };
                if status > FMI2_WARNING {
                    return self.failure(i, FN_DO_STEP, status, k);
                }
            }
        }
        self.stopped(OUTCOME_COMPLETED, last)
    }

    /// The ops on `row` (the start of a row of the buffer); a failure as (FMU, function, status).
    fn make_ops(&self, ops: &[Op], row: *mut f64) -> Result<(), (usize, u32, c_int)> {
        for op in ops {
            let f = &self.fmus[op.fmu];
            // SAFETY: column + n <= row_len (checked in `new`), so the slice lies in row k.
            let values = unsafe { row.add(op.column) };
            let (vrs, n) = (op.vrs.as_ptr(), op.vrs.len());
            // SAFETY (each arm): the caller's get or set of this live component or instance, n
            // value references and room for (or a supply of) n doubles.
            let status = match (op.kind, &f.calls) {
                (Kind::Get, Calls::Fmi2 { get, .. }) => unsafe { get(f.component, vrs, n, values) },
                (Kind::Set, Calls::Fmi2 { set, .. }) => unsafe { set(f.component, vrs, n, values) },
                (Kind::Get, Calls::Fmi3 { get, .. }) => unsafe { get(f.component, vrs, n, values, n) },
                (Kind::Set, Calls::Fmi3 { set, .. }) => unsafe { set(f.component, vrs, n, values, n) },
            };
            if status > FMI2_WARNING {
                let function = if op.kind == Kind::Get { FN_GET_REAL } else { FN_SET_REAL };
                return Err((op.fmu, function, status));
            }
        }
        Ok(())
    }

    fn stopped(&self, outcome: i32, k: usize) -> CosimResult {
        CosimResult { point: k, time: self.times[k], ..CosimResult::new(outcome) }
    }

    fn failure(&self, fmu: usize, function: u32, status: c_int, k: usize) -> CosimResult {
        let f = &self.fmus[fmu];
        let name = f.function_name(function);
        let result = CosimResult { fmu: fmu as u32, function, status, ..self.stopped(OUTCOME_FMU_ERROR, k) };
        let what = if status == STATUS_STEP_ENDED {
            "set terminateSimulation or earlyReturn".to_string()
        } else {
            format!("returned status {status}")
        };
        let text = format!("{}: {name} {what} at t = {} (point {k})", f.name, result.time);
        result.with_message(&text)
    }
}

#[cfg(test)]
mod tests;
