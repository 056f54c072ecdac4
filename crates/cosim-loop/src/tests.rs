//! The loop against mock FMUs written here: what is called, in which order, with which values,
//! where it stops, and what is refused before anything is called.

use super::*;
use std::cell::RefCell;
use std::ffi::CString;
use std::ptr;

/// A mock FMU instance (its functions must not panic: they are `extern "C"`). `gain == None`: a "plant" integrating x' = u exactly (vr 0 = x output,
/// vr 1 = u input). `Some(g)`: a "controller" with inputs vr 0 = reference, vr 1 = measurement
/// and output vr 2 = g (reference − measurement), with direct feedthrough.
struct Mock {
    gain: Option<f64>,
    x: f64,
    u: f64,
    reference: f64,
    measurement: f64,
    /// do_step answers this status from this time on.
    fail_step_at: Option<(f64, c_int)>,
    /// Status answered by every get (to test warnings).
    get_status: c_int,
    calls: RefCell<Vec<String>>,
}

impl Mock {
    fn plant(x0: f64) -> Box<Mock> {
        Box::new(Mock {
            gain: None,
            x: x0,
            u: 0.0,
            reference: 0.0,
            measurement: 0.0,
            fail_step_at: None,
            get_status: 0,
            calls: RefCell::new(Vec::new()),
        })
    }

    fn controller(gain: f64) -> Box<Mock> {
        Box::new(Mock { gain: Some(gain), ..*Mock::plant(0.0) })
    }

    fn component(&mut self) -> *mut c_void {
        (self as *mut Mock).cast()
    }

    fn calls(&self) -> Vec<String> {
        self.calls.borrow().clone()
    }
}

/// # Safety
/// `c` is a `*mut Mock` made by [`Mock::component`], alive for the call.
unsafe fn mock<'a>(c: *mut c_void) -> &'a mut Mock {
    // SAFETY: the tests only pass components made from live Boxes.
    unsafe { &mut *c.cast::<Mock>() }
}

unsafe extern "C" fn get_real(c: *mut c_void, vr: *const u32, n: usize, value: *mut f64) -> c_int {
    // SAFETY: see `mock`; the loop passes n value references and room for n doubles.
    let (m, vrs, out) =
        unsafe { (mock(c), std::slice::from_raw_parts(vr, n), std::slice::from_raw_parts_mut(value, n)) };
    m.calls.borrow_mut().push(format!("get{vrs:?}"));
    for (v, o) in vrs.iter().zip(out.iter_mut()) {
        *o = match (m.gain, v) {
            (None, 0) => m.x,
            (None, 1) => m.u,
            (Some(g), 2) => g * (m.reference - m.measurement),
            _ => return 3,
        };
    }
    m.get_status
}

unsafe extern "C" fn set_real(c: *mut c_void, vr: *const u32, n: usize, value: *const f64) -> c_int {
    // SAFETY: as in get_real.
    let (m, vrs, vals) = unsafe { (mock(c), std::slice::from_raw_parts(vr, n), std::slice::from_raw_parts(value, n)) };
    m.calls.borrow_mut().push(format!("set{vrs:?}"));
    if vals.iter().any(|v| !v.is_finite()) {
        return 3; // like the project's FMUs: a non-finite input is refused
    }
    for (v, x) in vrs.iter().zip(vals) {
        match (m.gain, v) {
            (None, 1) => m.u = *x,
            (Some(_), 0) => m.reference = *x,
            (Some(_), 1) => m.measurement = *x,
            _ => return 3,
        }
    }
    0
}

unsafe extern "C" fn do_step(c: *mut c_void, t: f64, h: f64, no_prior: c_int) -> c_int {
    // SAFETY: as in get_real.
    let m = unsafe { mock(c) };
    m.calls.borrow_mut().push(format!("step({t}, {h}, {no_prior})"));
    if let Some((at, status)) = m.fail_step_at {
        if t >= at {
            return status;
        }
    }
    if m.gain.is_none() {
        m.x += h * m.u;
    }
    0
}

const PLANT_READ: [u32; 2] = [0, 1];
const PLANT_WRITE: [u32; 1] = [1];
const CTRL_READ: [u32; 3] = [0, 1, 2];
const CTRL_WRITE: [u32; 2] = [0, 1];

fn c_fmu(name: &CString, m: &mut Mock) -> CosimFmu {
    let controller = m.gain.is_some();
    let (readable, writable): (&[u32], &[u32]) =
        if controller { (&CTRL_READ, &CTRL_WRITE) } else { (&PLANT_READ, &PLANT_WRITE) };
    CosimFmu {
        name: name.as_ptr(),
        component: m.component(),
        get_real: Some(get_real),
        set_real: Some(set_real),
        do_step: Some(do_step),
        readable: readable.as_ptr(),
        n_readable: readable.len(),
        writable: writable.as_ptr(),
        n_writable: writable.len(),
        fmi_version: 2,
    }
}

// ---- the same mocks behind FMI 3.0 signatures ------------------------------------------------

unsafe extern "C" fn get_float64(c: *mut c_void, vr: *const u32, nvr: usize, value: *mut f64, n: usize) -> c_int {
    if n != nvr {
        return 3; // as fmi3GetFloat64 of a scalar-only FMU answers a wrong nValues
    }
    // SAFETY: as in get_real.
    unsafe { get_real(c, vr, nvr, value) }
}

unsafe extern "C" fn set_float64(c: *mut c_void, vr: *const u32, nvr: usize, value: *const f64, n: usize) -> c_int {
    if n != nvr {
        return 3;
    }
    // SAFETY: as in get_real.
    unsafe { set_real(c, vr, nvr, value) }
}

/// fmi3DoStep of the mock; a mock whose `get_status` is 7 sets terminateSimulation.
#[allow(clippy::too_many_arguments)] // fmi3DoStep's signature
unsafe extern "C" fn do_step3(
    c: *mut c_void,
    t: f64,
    h: f64,
    no_prior: bool,
    event: *mut bool,
    terminate: *mut bool,
    early: *mut bool,
    last: *mut f64,
) -> c_int {
    // SAFETY: as in get_real; the loop passes valid pointers for the four outputs.
    unsafe {
        let status = do_step(c, t, h, c_int::from(no_prior));
        *event = false;
        *terminate = mock(c).get_status == 7;
        *early = false;
        *last = t + h;
        status
    }
}

/// The FMI 3.0 view of a mock: the same instance, its functions of FMI 3.0 signatures cast to
/// the fields' types as a C caller casts them.
fn c_fmu3(name: &CString, m: &mut Mock) -> CosimFmu {
    // SAFETY: the transmutes only retype the pointers for the struct; the library casts them
    // back before calling (that is what is tested).
    unsafe {
        CosimFmu {
            get_real: Some(std::mem::transmute::<GetFloat64Fn, GetRealFn>(get_float64)),
            set_real: Some(std::mem::transmute::<SetFloat64Fn, SetRealFn>(set_float64)),
            do_step: Some(std::mem::transmute::<DoStep3Fn, DoStepFn>(do_step3)),
            fmi_version: 3,
            ..c_fmu(name, m)
        }
    }
}

fn op(kind: u32, fmu: u32, vrs: &[u32], column: usize) -> CosimOp {
    CosimOp { kind, fmu, vrs: vrs.as_ptr(), n: vrs.len(), column }
}

// Row layout: [reference, x, tau]; the plant is FMU 0, the controller FMU 1.
const X: [u32; 1] = [0];
const U: [u32; 1] = [1];
const REF_AND_Y: [u32; 2] = [0, 1];
const TAU: [u32; 1] = [2];

/// The single loop of the tests: get x → row[1]; set (reference, x) on the controller from
/// row[0..2]; get τ → row[2] (the row ops); set u on the plant from row[2]; step both.
struct Setup {
    plant: Box<Mock>,
    ctrl: Box<Mock>,
    names: [CString; 2],
    rows: Vec<f64>,
    times: Vec<f64>,
    steps: Vec<f64>,
}

impl Setup {
    fn new(n_steps: usize, h: f64) -> Setup {
        let mut rows = vec![0.0; (n_steps + 1) * 3];
        for k in 0..=n_steps {
            rows[3 * k] = 1.0 + 0.01 * k as f64; // the master-supplied reference
        }
        Setup {
            plant: Mock::plant(0.25),
            ctrl: Mock::controller(3.0),
            names: [CString::new("plant").unwrap(), CString::new("controller").unwrap()],
            rows,
            times: (0..=n_steps).map(|k| k as f64 * h).collect(),
            steps: vec![h; n_steps],
        }
    }

    fn run_with(
        &mut self,
        ops: &[CosimOp],
        row_ops: usize,
        check: Option<(CheckFn, *mut c_void, usize)>,
    ) -> CosimResult {
        let fmus = [c_fmu(&self.names[0], &mut self.plant), c_fmu(&self.names[1], &mut self.ctrl)];
        let wiring =
            CosimWiring { fmus: fmus.as_ptr(), n_fmus: 2, ops: ops.as_ptr(), n_ops: ops.len(), row_ops, row_len: 3 };
        let (function, user, every) = check.map_or((None, ptr::null_mut(), 0), |(f, u, e)| (Some(f), u, e));
        let run = CosimRun {
            rows: self.rows.as_mut_ptr(),
            n_rows: self.times.len(),
            row_len: 3,
            times: self.times.as_ptr(),
            n_times: self.times.len(),
            steps: self.steps.as_ptr(),
            n_steps: self.steps.len(),
            check: function,
            check_user: user,
            check_every: every,
        };
        call(&wiring, &run)
    }

    fn run(&mut self) -> CosimResult {
        self.run_with(&standard_ops(), 3, None)
    }
}

fn standard_ops() -> [CosimOp; 4] {
    [op(OP_GET, 0, &X, 1), op(OP_SET, 1, &REF_AND_Y, 0), op(OP_GET, 1, &TAU, 2), op(OP_SET, 0, &U, 2)]
}

fn call(wiring: *const CosimWiring, run: *const CosimRun) -> CosimResult {
    let mut result = CosimResult::new(99);
    // SAFETY: every pointer in the tests' wirings and runs points into live locals.
    let code = unsafe { cosim_run(wiring, run, &mut result) };
    assert_eq!(code, result.outcome);
    result
}

/// The same loop written out by hand.
fn by_hand(n_steps: usize, h: f64) -> Vec<f64> {
    let (mut x, mut rows) = (0.25, vec![0.0; (n_steps + 1) * 3]);
    for k in 0..=n_steps {
        let reference = 1.0 + 0.01 * k as f64;
        let tau = 3.0 * (reference - x);
        rows[3 * k..3 * k + 3].copy_from_slice(&[reference, x, tau]);
        x += h * tau;
    }
    rows
}

#[test]
fn the_loop_is_the_gauss_seidel_scheme_to_the_bit() {
    let mut s = Setup::new(50, 0.01);
    let result = s.run();
    assert_eq!(result.outcome, OUTCOME_COMPLETED, "{}", result.message());
    assert_eq!((result.point, result.time), (50, 50.0 * 0.01));
    assert_eq!(result.message(), "");
    let expected = by_hand(50, 0.01);
    assert!(s.rows.iter().zip(&expected).all(|(a, b)| a.to_bits() == b.to_bits()));
}

#[test]
fn calls_are_made_in_wiring_order_and_the_last_point_only_fills_its_row() {
    let mut s = Setup::new(2, 0.5);
    assert_eq!(s.run().outcome, OUTCOME_COMPLETED);
    let plant = ["get[0]", "set[1]", "step(0, 0.5, 1)", "get[0]", "set[1]", "step(0.5, 0.5, 1)", "get[0]"];
    let ctrl =
        ["set[0, 1]", "get[2]", "step(0, 0.5, 1)", "set[0, 1]", "get[2]", "step(0.5, 0.5, 1)", "set[0, 1]", "get[2]"];
    assert_eq!(s.plant.calls(), plant);
    assert_eq!(s.ctrl.calls(), ctrl);
}

#[test]
fn one_row_is_one_point_without_a_step() {
    let mut s = Setup::new(0, 1e-3);
    let result = s.run();
    assert_eq!((result.outcome, result.point, result.time), (OUTCOME_COMPLETED, 0, 0.0));
    assert_eq!(s.plant.calls(), ["get[0]"]);
    assert_eq!(s.rows, [1.0, 0.25, 3.0 * 0.75]);
}

#[test]
fn an_error_of_a_step_stops_the_loop_and_says_where() {
    let mut s = Setup::new(10, 0.25);
    s.ctrl.fail_step_at = Some((1.0, 3));
    let result = s.run();
    assert_eq!(result.outcome, OUTCOME_FMU_ERROR);
    assert_eq!((result.fmu, result.function, result.status), (1, FN_DO_STEP, 3));
    assert_eq!((result.point, result.time), (4, 1.0));
    assert_eq!(result.message(), "FMU 1 'controller': fmi2DoStep returned status 3 at t = 1 (point 4)");
    // the plant made its step at t = 1 (it comes first), the controller's failed; nothing after
    assert_eq!(s.plant.calls().last().unwrap(), "step(1, 0.25, 1)");
    assert_eq!(s.ctrl.calls().last().unwrap(), "step(1, 0.25, 1)");
    let expected = by_hand(10, 0.25);
    assert_eq!(s.rows[..15], expected[..15], "rows 0..=4 complete");
    assert!(s.rows[15..].chunks(3).all(|r| r[1..] == [0.0, 0.0]), "nothing written after");
}

#[test]
fn a_refused_input_stops_the_loop_at_its_point() {
    let mut s = Setup::new(10, 0.1);
    s.rows[3 * 6] = f64::NAN; // the reference at t_6
    let result = s.run();
    assert_eq!(result.outcome, OUTCOME_FMU_ERROR);
    assert_eq!((result.fmu, result.function, result.status, result.point), (1, FN_SET_REAL, 3, 6));
    assert_eq!(result.time.to_bits(), (6.0f64 * 0.1).to_bits());
    assert_eq!(s.plant.calls().last().unwrap(), "get[0]", "the plant's output at t_6 was read first");
}

#[test]
fn warnings_and_discard_are_told_apart() {
    let mut s = Setup::new(5, 0.1);
    s.plant.get_status = 1; // fmi2Warning: goes on
    assert_eq!(s.run().outcome, OUTCOME_COMPLETED);
    let mut s = Setup::new(5, 0.1);
    s.plant.fail_step_at = Some((0.2, 2)); // fmi2Discard: above fmi2Warning, stops
    let result = s.run();
    assert_eq!((result.outcome, result.fmu, result.function, result.status), (OUTCOME_FMU_ERROR, 0, FN_DO_STEP, 2));
}

struct Seen {
    blocks: Vec<(usize, usize)>,
    stop_after: usize,
    rows: *const f64,
    complete: bool,
}

unsafe extern "C" fn record(user: *mut c_void, first: usize, last: usize) -> c_int {
    // SAFETY: the tests pass a live `Seen` as the user pointer.
    let seen = unsafe { &mut *user.cast::<Seen>() };
    seen.blocks.push((first, last));
    // SAFETY: the buffer of the run, with at least last + 1 rows of 3.
    let tau = unsafe { *seen.rows.add(3 * last + 2) };
    seen.complete &= tau != 0.0;
    c_int::from(seen.blocks.len() >= seen.stop_after)
}

#[test]
fn the_check_sees_every_row_once_in_blocks_after_the_row_ops() {
    let mut s = Setup::new(10, 0.1);
    let mut seen = Seen { blocks: vec![], stop_after: usize::MAX, rows: s.rows.as_ptr(), complete: true };
    let user: *mut c_void = (&mut seen as *mut Seen).cast();
    let result = s.run_with(&standard_ops(), 3, Some((record, user, 4)));
    assert_eq!(result.outcome, OUTCOME_COMPLETED);
    assert_eq!(seen.blocks, [(0, 3), (4, 7), (8, 10)]);
    assert!(seen.complete, "each checked row already holds its τ");
}

#[test]
fn the_check_can_stop_the_loop() {
    let mut s = Setup::new(10, 0.1);
    let mut seen = Seen { blocks: vec![], stop_after: 2, rows: s.rows.as_ptr(), complete: true };
    let user: *mut c_void = (&mut seen as *mut Seen).cast();
    let result = s.run_with(&standard_ops(), 3, Some((record, user, 3)));
    assert_eq!((result.outcome, result.point), (OUTCOME_STOPPED, 5));
    assert_eq!(result.time.to_bits(), (5.0f64 * 0.1).to_bits());
    // stopped before the ops that feed the step at t_5, and before the step
    assert_eq!(s.plant.calls().last().unwrap(), "get[0]");
    assert_eq!(s.ctrl.calls().last().unwrap(), "get[2]");
}

#[test]
fn the_fmus_step_with_the_given_times_and_steps() {
    let mut s = Setup::new(3, 1.0);
    s.times = vec![0.0, 0.1, 0.3, 0.6];
    s.steps = vec![0.1, 0.2, 0.1 + 0.2];
    assert_eq!(s.run().outcome, OUTCOME_COMPLETED);
    let steps: Vec<String> = s.plant.calls().into_iter().filter(|c| c.starts_with("step")).collect();
    assert_eq!(steps, ["step(0, 0.1, 1)", "step(0.1, 0.2, 1)", "step(0.3, 0.30000000000000004, 1)"]);
}

// ---- refusals: nothing is called --------------------------------------------------------------

/// Runs `change` on a copy of the standard wiring and run, and expects a refusal containing
/// `expected`, with no FMU function called.
fn refused(
    expected: &str,
    change: impl FnOnce(&mut CosimWiring, &mut CosimRun, &mut Vec<CosimFmu>, &mut Vec<CosimOp>),
) {
    let mut s = Setup::new(4, 0.1);
    let mut fmus = vec![c_fmu(&s.names[0], &mut s.plant), c_fmu(&s.names[1], &mut s.ctrl)];
    let mut ops = standard_ops().to_vec();
    let mut wiring = CosimWiring { fmus: ptr::null(), n_fmus: 2, ops: ptr::null(), n_ops: 4, row_ops: 3, row_len: 3 };
    let mut run = CosimRun {
        rows: s.rows.as_mut_ptr(),
        n_rows: 5,
        row_len: 3,
        times: s.times.as_ptr(),
        n_times: 5,
        steps: s.steps.as_ptr(),
        n_steps: 4,
        check: None,
        check_user: ptr::null_mut(),
        check_every: 0,
    };
    change(&mut wiring, &mut run, &mut fmus, &mut ops);
    if wiring.fmus.is_null() && wiring.n_fmus == 2 {
        wiring.fmus = fmus.as_ptr();
    }
    if wiring.ops.is_null() && wiring.n_ops == 4 {
        wiring.ops = ops.as_ptr();
    }
    let result = call(&wiring, &run);
    assert_eq!(result.outcome, OUTCOME_REFUSED, "{}", result.message());
    assert!(result.message().starts_with("cosim_run refused: "), "{}", result.message());
    assert!(result.message().contains(expected), "{:?} does not contain {expected:?}", result.message());
    assert!(s.plant.calls().is_empty() && s.ctrl.calls().is_empty(), "an FMU function was called");
    assert!(s.rows.iter().enumerate().all(|(i, v)| i % 3 == 0 || *v == 0.0), "the buffer was written");
}

#[test]
fn a_value_reference_the_fmu_does_not_have_is_refused() {
    const NINE: [u32; 2] = [0, 9];
    refused("op 0 (fmi2GetReal on FMU 0 'plant'): value reference 9 is not among the 2 readable", |_, _, _, ops| {
        ops[0] = op(OP_GET, 0, &NINE, 1);
        ops[0].n = 2;
        ops[0].column = 0;
    });
    // the plant's output is readable but not writable
    refused("op 3 (fmi2SetReal on FMU 0 'plant'): value reference 0 is not among the 1 writable", |_, _, _, ops| {
        ops[3] = op(OP_SET, 0, &X, 2)
    });
}

#[test]
fn inconsistent_shapes_are_refused() {
    refused("the buffer's rows have 4 doubles, the wiring's 3", |_, r, _, _| r.row_len = 4);
    refused("4 times for 5 rows", |_, r, _, _| r.n_times = 4);
    refused("5 steps for 5 rows", |_, r, _, _| r.n_steps = 5);
    refused("the buffer has no row", |_, r, _, _| r.n_rows = 0);
    refused("columns 2..4 do not fit a row of 3 doubles", |_, _, _, ops| ops[2].n = 2);
    refused("columns 18446744073709551615..18446744073709551615 do not fit", |_, _, _, ops| ops[2].column = usize::MAX);
    refused("rows of 3 doubles are too many", |_, r, _, _| {
        r.n_rows = usize::MAX;
        r.n_times = usize::MAX;
        r.n_steps = usize::MAX - 1;
    });
    refused("row_ops = 5 but there are 4 ops", |w, _, _, _| w.row_ops = 5);
    refused("the wiring's row length is 0", |w, r, _, _| {
        w.row_len = 0;
        r.row_len = 0;
    });
    refused("op 1 (fmi2SetReal on FMU 1 'controller'): no value reference", |_, _, _, ops| ops[1].n = 0);
    refused("op 2: FMU index 2 but the wiring has 2 FMUs", |_, _, _, ops| ops[2].fmu = 2);
    refused("op 0: unknown kind 7", |_, _, _, ops| ops[0].kind = 7);
}

#[test]
fn bad_times_and_steps_are_refused() {
    refused("steps[2] = 0 is not a finite step > 0", |_, r, _, _| {
        // SAFETY: the run's steps point into the setup's vector of 4.
        unsafe { r.steps.cast_mut().add(2).write(0.0) }
    });
    refused("steps[0] = NaN is not a finite step > 0", |_, r, _, _| {
        // SAFETY: as above.
        unsafe { r.steps.cast_mut().write(f64::NAN) }
    });
    refused("times[4] = inf is not finite", |_, r, _, _| {
        // SAFETY: the run's times point into the setup's vector of 5.
        unsafe { r.times.cast_mut().add(4).write(f64::INFINITY) }
    });
    refused("check_every must be ≥ 1 with a check", |_, r, _, _| r.check = Some(record));
}

#[test]
fn null_pointers_are_refused() {
    refused("the buffer is NULL", |_, r, _, _| r.rows = ptr::null_mut());
    refused("times is NULL with a count of 5", |_, r, _, _| r.times = ptr::null());
    refused("steps is NULL with a count of 4", |_, r, _, _| r.steps = ptr::null());
    refused("wiring.fmus is NULL with a count of 3", |w, _, _, _| w.n_fmus = 3);
    refused("wiring.ops is NULL with a count of 5", |w, _, _, _| w.n_ops = 5);
    refused("the wiring has no FMU", |w, _, _, _| w.n_fmus = 0);
    refused("FMU 1 'controller': the component is NULL", |_, _, f, _| f[1].component = ptr::null_mut());
    refused("FMU 0 'plant': fmi2GetReal, fmi2SetReal and fmi2DoStep must all be given", |_, _, f, _| {
        f[0].do_step = None
    });
    refused("FMU 0: fmi2GetReal, fmi2SetReal", |_, _, f, _| {
        f[0].name = ptr::null();
        f[0].set_real = None;
    });
    refused("FMU 1 'controller': readable is NULL with a count of 3", |_, _, f, _| f[1].readable = ptr::null());
    refused("op 3 (fmi2SetReal on FMU 0 'plant'): vrs is NULL with a count of 1", |_, _, _, ops| {
        ops[3].vrs = ptr::null()
    });
    refused("vrs is not aligned", |_, _, _, ops| ops[3].vrs = (&U as *const u32).cast::<u8>().wrapping_add(1).cast());

    let s = Setup::new(1, 0.1);
    let run = CosimRun {
        rows: ptr::null_mut(),
        n_rows: 0,
        row_len: 0,
        times: s.times.as_ptr(),
        n_times: 0,
        steps: ptr::null(),
        n_steps: 0,
        check: None,
        check_user: ptr::null_mut(),
        check_every: 0,
    };
    let wiring = CosimWiring { fmus: ptr::null(), n_fmus: 0, ops: ptr::null(), n_ops: 0, row_ops: 0, row_len: 0 };
    assert_eq!(call(ptr::null(), &run).message(), "cosim_run refused: the wiring is NULL");
    assert_eq!(call(&wiring, ptr::null()).message(), "cosim_run refused: the run is NULL");
    // SAFETY: NULL result: nothing is read or written.
    assert_eq!(unsafe { cosim_run(&wiring, &run, ptr::null_mut()) }, OUTCOME_REFUSED);
}

#[test]
fn long_messages_are_cut_at_a_character_boundary() {
    let name = CString::new("é".repeat(200)).unwrap();
    let mut s = Setup::new(1, 0.1);
    let mut fmus = [c_fmu(&name, &mut s.plant), c_fmu(&s.names[1], &mut s.ctrl)];
    fmus[0].component = ptr::null_mut();
    let ops = standard_ops();
    let wiring = CosimWiring { fmus: fmus.as_ptr(), n_fmus: 2, ops: ops.as_ptr(), n_ops: 4, row_ops: 3, row_len: 3 };
    let run = CosimRun {
        rows: s.rows.as_mut_ptr(),
        n_rows: 2,
        row_len: 3,
        times: s.times.as_ptr(),
        n_times: 2,
        steps: s.steps.as_ptr(),
        n_steps: 1,
        check: None,
        check_user: ptr::null_mut(),
        check_every: 0,
    };
    let result = call(&wiring, &run);
    let text = result.message();
    assert!(text.len() <= 255 && text.len() > 240, "{}", text.len());
    assert!(text.starts_with("cosim_run refused: FMU 0 'éé") && text.ends_with('é'));
}

#[test]
fn the_abi_reports_its_version_and_struct_sizes() {
    assert_eq!(cosim_abi_version(), ABI_VERSION);
    let word = std::mem::size_of::<usize>();
    assert_eq!(cosim_struct_size(0), 10 * word);
    assert_eq!(cosim_struct_size(1), 8 + 3 * word);
    assert_eq!(cosim_struct_size(2), 6 * word);
    assert_eq!(cosim_struct_size(3), 10 * word);
    assert_eq!(cosim_struct_size(4), 16 + word + 8 + MESSAGE_LEN);
    assert_eq!(cosim_struct_size(5), 0);
}

// ---- other wirings of the same code ------------------------------------------------------------

fn run_of(rows: &mut [f64], row_len: usize, times: &[f64], steps: &[f64]) -> CosimRun {
    CosimRun {
        rows: rows.as_mut_ptr(),
        n_rows: times.len(),
        row_len,
        times: times.as_ptr(),
        n_times: times.len(),
        steps: steps.as_ptr(),
        n_steps: steps.len(),
        check: None,
        check_user: ptr::null_mut(),
        check_every: 0,
    }
}

#[test]
fn one_fmu_driven_by_the_master_alone() {
    // row: [u (master-supplied), x]; the plant integrates x' = u
    let name = CString::new("plant").unwrap();
    let mut plant = Mock::plant(0.0);
    let fmus = [c_fmu(&name, &mut plant)];
    let ops = [op(OP_GET, 0, &X, 1), op(OP_SET, 0, &U, 0)];
    let wiring = CosimWiring { fmus: fmus.as_ptr(), n_fmus: 1, ops: ops.as_ptr(), n_ops: 2, row_ops: 1, row_len: 2 };
    let mut rows: Vec<f64> = (0..5).flat_map(|k| [k as f64, 0.0]).collect();
    let (times, steps) = ([0.0, 0.5, 1.0, 1.5, 2.0], [0.5; 4]);
    let result = call(&wiring, &run_of(&mut rows, 2, &times, &steps));
    assert_eq!(result.outcome, OUTCOME_COMPLETED, "{}", result.message());
    let x: Vec<f64> = rows.chunks(2).map(|r| r[1]).collect();
    assert_eq!(x, [0.0, 0.0, 0.5, 1.5, 3.0]); // x_{k+1} = x_k + 0.5 u_k, u_k = k
}

#[test]
fn three_fmus_step_in_index_order_and_errors_name_the_third() {
    // plant A → controller → plant A; plant B integrates A's x: row [ref, xA, tau, xB]
    let names = [CString::new("a").unwrap(), CString::new("controller").unwrap(), CString::new("b").unwrap()];
    let (mut a, mut ctrl, mut b) = (Mock::plant(0.0), Mock::controller(2.0), Mock::plant(0.0));
    b.fail_step_at = Some((0.3, 4)); // fmi2Fatal at t = 0.3
    let fmus = [c_fmu(&names[0], &mut a), c_fmu(&names[1], &mut ctrl), c_fmu(&names[2], &mut b)];
    let ops = [
        op(OP_GET, 0, &X, 1),
        op(OP_GET, 2, &X, 3),
        op(OP_SET, 1, &REF_AND_Y, 0),
        op(OP_GET, 1, &TAU, 2),
        op(OP_SET, 0, &U, 2),
        op(OP_SET, 2, &U, 1),
    ];
    let wiring = CosimWiring { fmus: fmus.as_ptr(), n_fmus: 3, ops: ops.as_ptr(), n_ops: 6, row_ops: 4, row_len: 4 };
    let mut rows: Vec<f64> = (0..6).flat_map(|_| [1.0, 0.0, 0.0, 0.0]).collect();
    let times: Vec<f64> = (0..6).map(|k| k as f64 * 0.1).collect();
    let result = call(&wiring, &run_of(&mut rows, 4, &times, &[0.1; 5]));
    assert_eq!((result.outcome, result.fmu, result.function, result.status), (OUTCOME_FMU_ERROR, 2, FN_DO_STEP, 4));
    assert_eq!(result.point, 3);
    assert!(result.message().starts_with("FMU 2 'b': fmi2DoStep returned status 4"), "{}", result.message());
    // a, then the controller, then b stepped at every point before the failure
    let steps = |m: &Mock| m.calls().iter().filter(|c| c.starts_with("step")).count();
    assert_eq!((steps(&a), steps(&ctrl), steps(&b)), (4, 4, 4));
    // b integrates a's x: x_B(t_{k+1}) = x_B(t_k) + h x_A(t_k)
    for k in 0..3 {
        let (row, next) = (&rows[4 * k..4 * k + 4], &rows[4 * k + 4..4 * k + 8]);
        assert_eq!(next[3], row[3] + 0.1 * row[1]);
    }
}

// ---- FMI 3.0 ---------------------------------------------------------------------------------

/// The standard loop with either FMU or both behind FMI 3.0 signatures: the same rows, bit for bit.
#[test]
fn fmi3_instances_run_the_same_loop_to_the_bit() {
    let expected = by_hand(40, 0.01);
    for (plant3, ctrl3) in [(true, false), (false, true), (true, true)] {
        let mut s = Setup::new(40, 0.01);
        let fmus = [
            if plant3 { c_fmu3(&s.names[0], &mut s.plant) } else { c_fmu(&s.names[0], &mut s.plant) },
            if ctrl3 { c_fmu3(&s.names[1], &mut s.ctrl) } else { c_fmu(&s.names[1], &mut s.ctrl) },
        ];
        let ops = standard_ops();
        let wiring =
            CosimWiring { fmus: fmus.as_ptr(), n_fmus: 2, ops: ops.as_ptr(), n_ops: 4, row_ops: 3, row_len: 3 };
        let (times, steps) = (s.times.clone(), s.steps.clone());
        let result = call(&wiring, &run_of(&mut s.rows, 3, &times, &steps));
        assert_eq!(result.outcome, OUTCOME_COMPLETED, "{}", result.message());
        assert!(s.rows.iter().zip(&expected).all(|(a, b)| a.to_bits() == b.to_bits()), "{plant3} {ctrl3}");
        assert!(s.plant.calls().contains(&"step(0, 0.01, 1)".to_string()), "noSetFMUStatePriorToCurrentPoint");
    }
}

#[test]
fn an_fmi3_step_that_ends_the_simulation_stops_the_loop() {
    let mut s = Setup::new(10, 0.1);
    let fmus = [c_fmu(&s.names[0], &mut s.plant), c_fmu3(&s.names[1], &mut s.ctrl)];
    // The check at row 2 makes the controller's next fmi3DoStep set terminateSimulation.
    let ops = standard_ops();
    let wiring = CosimWiring { fmus: fmus.as_ptr(), n_fmus: 2, ops: ops.as_ptr(), n_ops: 4, row_ops: 3, row_len: 3 };
    let (times, steps) = (s.times.clone(), s.steps.clone());
    let ctrl: *mut Mock = &mut *s.ctrl;
    unsafe extern "C" fn at_row_2(user: *mut c_void, _first: usize, last: usize) -> c_int {
        if last == 2 {
            // SAFETY: the test's controller mock, alive for the run; the loop calls no FMU
            // function during the check.
            unsafe { (*user.cast::<Mock>()).get_status = 7 };
        }
        0
    }
    let mut run = run_of(&mut s.rows, 3, &times, &steps);
    (run.check, run.check_user, run.check_every) = (Some(at_row_2 as CheckFn), ctrl.cast(), 1);
    let result = call(&wiring, &run);
    assert_eq!((result.outcome, result.fmu, result.function), (OUTCOME_FMU_ERROR, 1, FN_DO_STEP));
    assert_eq!((result.status, result.point), (STATUS_STEP_ENDED, 2));
    assert!(
        result.message().starts_with("FMU 1 'controller': fmi3DoStep set terminateSimulation or earlyReturn"),
        "{}",
        result.message()
    );
}

#[test]
fn an_unknown_fmi_version_is_refused() {
    let mut s = Setup::new(3, 0.1);
    let fmus = [CosimFmu { fmi_version: 1, ..c_fmu(&s.names[0], &mut s.plant) }, c_fmu(&s.names[1], &mut s.ctrl)];
    let ops = standard_ops();
    let wiring = CosimWiring { fmus: fmus.as_ptr(), n_fmus: 2, ops: ops.as_ptr(), n_ops: 4, row_ops: 3, row_len: 3 };
    let (times, steps) = (s.times.clone(), s.steps.clone());
    let result = call(&wiring, &run_of(&mut s.rows, 3, &times, &steps));
    assert_eq!(result.outcome, OUTCOME_REFUSED);
    assert!(result.message().contains("FMI version 1 (2 or 3)"), "{}", result.message());
    assert!(s.plant.calls().is_empty() && s.ctrl.calls().is_empty());
}
