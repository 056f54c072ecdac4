//! Shared helpers of the ABI tests: find (and if needed build) an FMU's shared library, load it
//! with `libloading`, read its model description, and drive instances through the C ABI with a
//! logger that records every message.
//!
//! Nothing here knows a particular model: `Fmu::load("FlexibleJointPlant")` works the same way
//! for any library built with `fmu_framework::export_fmu!`.
#![allow(dead_code)] // each test file uses a different part of this module
#![allow(non_upper_case_globals)] // the standard's constant names, used in patterns

use std::collections::HashMap;
use std::env;
use std::ffi::{c_char, CStr, CString};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::{Arc, Mutex, OnceLock};
use std::time::SystemTime;

use fmu_framework::ffi::*;
use libloading::Library;
use quick_xml::events::{BytesStart, Event};

pub const PLANT: &str = "FlexibleJointPlant";

// ---- the C API, typed with the framework's own C types ----------------------------------

/// Declares [`Api`]: one field per exported function, typed with `fmu_framework::ffi` types,
/// and `Api::NAMES`. `headers.rs` proves every field type equal to the header's typedef.
macro_rules! api {
    ($($name:ident: fn($($arg:ty),* $(,)?) $(-> $ret:ty)?;)*) => {
        #[allow(non_snake_case)]
        pub struct Api {
            $(pub $name: unsafe extern "C" fn($($arg),*) $(-> $ret)?,)*
        }

        impl Api {
            pub const NAMES: &'static [&'static str] = &[$(stringify!($name)),*];

            /// # Safety
            /// Each symbol must have the signature declared here (what `headers.rs` checks).
            unsafe fn load(lib: &Library) -> Result<Api, String> {
                Ok(Api {
                    $($name: unsafe {
                        *lib.get::<unsafe extern "C" fn($($arg),*) $(-> $ret)?>(stringify!($name))
                            .map_err(|e| format!("symbol {}: {e}", stringify!($name)))?
                    },)*
                })
            }
        }
    };
}

api! {
    fmi2GetTypesPlatform: fn() -> *const c_char;
    fmi2GetVersion: fn() -> *const c_char;
    fmi2SetDebugLogging: fn(fmi2Component, fmi2Boolean, usize, *const fmi2String) -> fmi2Status;
    fmi2Instantiate: fn(fmi2String, fmi2Type, fmi2String, fmi2String, *const fmi2CallbackFunctions, fmi2Boolean, fmi2Boolean) -> fmi2Component;
    fmi2FreeInstance: fn(fmi2Component);
    fmi2SetupExperiment: fn(fmi2Component, fmi2Boolean, fmi2Real, fmi2Real, fmi2Boolean, fmi2Real) -> fmi2Status;
    fmi2EnterInitializationMode: fn(fmi2Component) -> fmi2Status;
    fmi2ExitInitializationMode: fn(fmi2Component) -> fmi2Status;
    fmi2Terminate: fn(fmi2Component) -> fmi2Status;
    fmi2Reset: fn(fmi2Component) -> fmi2Status;
    fmi2GetReal: fn(fmi2Component, *const fmi2ValueReference, usize, *mut fmi2Real) -> fmi2Status;
    fmi2GetInteger: fn(fmi2Component, *const fmi2ValueReference, usize, *mut fmi2Integer) -> fmi2Status;
    fmi2GetBoolean: fn(fmi2Component, *const fmi2ValueReference, usize, *mut fmi2Boolean) -> fmi2Status;
    fmi2GetString: fn(fmi2Component, *const fmi2ValueReference, usize, *mut fmi2String) -> fmi2Status;
    fmi2SetReal: fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2Real) -> fmi2Status;
    fmi2SetInteger: fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2Integer) -> fmi2Status;
    fmi2SetBoolean: fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2Boolean) -> fmi2Status;
    fmi2SetString: fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2String) -> fmi2Status;
    fmi2GetFMUstate: fn(fmi2Component, *mut fmi2FMUstate) -> fmi2Status;
    fmi2SetFMUstate: fn(fmi2Component, fmi2FMUstate) -> fmi2Status;
    fmi2FreeFMUstate: fn(fmi2Component, *mut fmi2FMUstate) -> fmi2Status;
    fmi2SerializedFMUstateSize: fn(fmi2Component, fmi2FMUstate, *mut usize) -> fmi2Status;
    fmi2SerializeFMUstate: fn(fmi2Component, fmi2FMUstate, *mut fmi2Byte, usize) -> fmi2Status;
    fmi2DeSerializeFMUstate: fn(fmi2Component, *const fmi2Byte, usize, *mut fmi2FMUstate) -> fmi2Status;
    fmi2GetDirectionalDerivative: fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2ValueReference, usize, *const fmi2Real, *mut fmi2Real) -> fmi2Status;
    fmi2SetRealInputDerivatives: fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2Integer, *const fmi2Real) -> fmi2Status;
    fmi2GetRealOutputDerivatives: fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2Integer, *mut fmi2Real) -> fmi2Status;
    fmi2DoStep: fn(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean) -> fmi2Status;
    fmi2CancelStep: fn(fmi2Component) -> fmi2Status;
    fmi2GetStatus: fn(fmi2Component, fmi2StatusKind, *mut fmi2Status) -> fmi2Status;
    fmi2GetRealStatus: fn(fmi2Component, fmi2StatusKind, *mut fmi2Real) -> fmi2Status;
    fmi2GetIntegerStatus: fn(fmi2Component, fmi2StatusKind, *mut fmi2Integer) -> fmi2Status;
    fmi2GetBooleanStatus: fn(fmi2Component, fmi2StatusKind, *mut fmi2Boolean) -> fmi2Status;
    fmi2GetStringStatus: fn(fmi2Component, fmi2StatusKind, *mut fmi2String) -> fmi2Status;
}

// ---- finding and building the library ---------------------------------------------------

pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").canonicalize().expect("workspace root")
}

fn target_dir() -> PathBuf {
    match env::var_os("CARGO_TARGET_DIR") {
        Some(dir) => workspace_root().join(dir),
        None => workspace_root().join("target"),
    }
}

pub fn library_file_name(model: &str) -> String {
    format!("{}{model}{}", env::consts::DLL_PREFIX, env::consts::DLL_SUFFIX)
}

/// The `[section]` of a Cargo.toml, as its `key = "value"` pairs (enough for `name`).
fn toml_section(text: &str, section: &str) -> HashMap<String, String> {
    let mut inside = false;
    let mut pairs = HashMap::new();
    for line in text.lines().map(str::trim) {
        if line.starts_with('[') {
            inside = line == format!("[{section}]");
        } else if let (true, Some((key, value))) = (inside, line.split_once('=')) {
            pairs.insert(key.trim().to_string(), value.trim().trim_matches('"').to_string());
        }
    }
    pairs
}

/// The workspace member whose `[lib] name` is the model identifier: (package name, directory).
fn package_of(model: &str) -> (String, PathBuf) {
    let root = workspace_root();
    let manifest = std::fs::read_to_string(root.join("Cargo.toml")).expect("workspace Cargo.toml");
    let members_line = manifest.lines().find(|l| l.trim_start().starts_with("members")).expect("members list");
    for member in members_line.split('"').skip(1).step_by(2) {
        let dir = root.join(member);
        let Ok(text) = std::fs::read_to_string(dir.join("Cargo.toml")) else { continue };
        if toml_section(&text, "lib").get("name").map(String::as_str) == Some(model) {
            return (toml_section(&text, "package")["name"].clone(), dir);
        }
    }
    panic!("no workspace member builds a library named {model}");
}

fn newest_source(dirs: &[PathBuf]) -> SystemTime {
    fn walk(path: &Path, newest: &mut SystemTime) {
        let Ok(meta) = std::fs::metadata(path) else { return };
        if meta.is_dir() {
            for entry in std::fs::read_dir(path).into_iter().flatten().flatten() {
                walk(&entry.path(), newest);
            }
        } else if path.extension().is_some_and(|e| e == "rs" || e == "toml") {
            *newest = (*newest).max(meta.modified().unwrap_or(SystemTime::UNIX_EPOCH));
        }
    }
    let mut newest = SystemTime::UNIX_EPOCH;
    for dir in dirs {
        walk(&dir.join("src"), &mut newest);
        walk(&dir.join("Cargo.toml"), &mut newest);
    }
    newest
}

fn modified(path: &Path) -> Option<SystemTime> {
    std::fs::metadata(path).and_then(|m| m.modified()).ok()
}

/// Where the library of `model` is: `$FMU_LIB_DIR` if set (used as is, never built); else
/// `target/debug`, then `target/release`, skipping a library older than the sources of its
/// crate and of the framework. If none is usable, `cargo build -p <package>` makes the debug one.
/// Call under the lock of [`Fmu::load`], so that a process builds each library at most once.
fn locate_or_build(model: &str) -> PathBuf {
    let file = library_file_name(model);
    if let Some(dir) = env::var_os("FMU_LIB_DIR") {
        let path = PathBuf::from(dir).join(&file);
        assert!(path.is_file(), "FMU_LIB_DIR is set, but {} does not exist", path.display());
        return path;
    }
    let (package, package_dir) = package_of(model);
    let sources = newest_source(&[package_dir, workspace_root().join("fmu-framework")]);
    let candidates = ["debug", "release"].map(|profile| target_dir().join(profile).join(&file));
    if let Some(path) = candidates.iter().find(|p| modified(p).is_some_and(|t| t >= sources)) {
        return path.clone();
    }
    let cargo = env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    eprintln!("abi-tests: {file} is missing or older than its sources; running cargo build -p {package}");
    let status = Command::new(cargo)
        .args(["build", "-p", &package])
        .current_dir(workspace_root())
        .status()
        .expect("cannot run cargo");
    assert!(status.success(), "cargo build -p {package} failed");
    assert!(candidates[0].is_file(), "cargo build -p {package} did not produce {}", candidates[0].display());
    candidates[0].clone()
}

// ---- the model description --------------------------------------------------------------

#[derive(Clone, Debug)]
pub struct ScalarVariable {
    pub name: String,
    pub vr: u32,
    pub causality: String,
    pub variability: String,
    /// The `start` attribute of its type element, if any.
    pub start: Option<f64>,
}

fn attribute(e: &BytesStart, name: &str) -> Option<String> {
    let a = e.try_get_attribute(name).expect("well-formed attribute")?;
    Some(a.normalized_value(quick_xml::XmlVersion::Implicit1_0).expect("valid attribute value").into_owned())
}

struct Description {
    guid: String,
    variables: Vec<ScalarVariable>,
    log_categories: Vec<String>,
}

fn parse_description(xml: &str) -> Description {
    let mut reader = quick_xml::Reader::from_str(xml);
    let mut d = Description { guid: String::new(), variables: Vec::new(), log_categories: Vec::new() };
    loop {
        match reader.read_event().expect("well-formed model description") {
            Event::Start(e) | Event::Empty(e) => match e.name().as_ref() {
                "fmiModelDescription" => d.guid = attribute(&e, "guid").expect("guid"),
                "Category" => d.log_categories.push(attribute(&e, "name").expect("category name")),
                "ScalarVariable" => d.variables.push(ScalarVariable {
                    name: attribute(&e, "name").expect("name"),
                    vr: attribute(&e, "valueReference").expect("valueReference").parse().expect("vr"),
                    causality: attribute(&e, "causality").unwrap_or_else(|| "local".into()),
                    variability: attribute(&e, "variability").unwrap_or_else(|| "continuous".into()),
                    start: None,
                }),
                "Real" | "Integer" | "Enumeration" => {
                    if let (Some(v), Some(start)) = (d.variables.last_mut(), attribute(&e, "start")) {
                        v.start.get_or_insert(start.parse().expect("numeric start"));
                    }
                }
                _ => {}
            },
            Event::Eof => break,
            _ => {}
        }
    }
    d
}

// ---- the loaded FMU ---------------------------------------------------------------------

pub struct Fmu {
    pub model: String,
    pub path: PathBuf,
    /// The model description the binary exports (`fmu_framework_model_description`).
    pub xml: String,
    pub guid: String,
    pub variables: Vec<ScalarVariable>,
    pub log_categories: Vec<String>,
    pub api: Api,
    _library: Library,
}

impl Fmu {
    /// Loads (building first if needed) the library of `model`, once per process.
    pub fn load(model: &str) -> &'static Fmu {
        static LOADED: OnceLock<Mutex<HashMap<String, &'static Fmu>>> = OnceLock::new();
        let mut loaded = LOADED.get_or_init(Default::default).lock().unwrap_or_else(|e| e.into_inner());
        if let Some(fmu) = loaded.get(model) {
            return fmu;
        }
        let path = locate_or_build(model);
        // SAFETY: an FMU library has no initialisers with preconditions; it stays loaded for
        // the life of the process (the `Fmu` is leaked below).
        let library = unsafe { Library::new(&path) }.unwrap_or_else(|e| panic!("loading {}: {e}", path.display()));
        // SAFETY: the signatures in `api!` are the standard's (proved in headers.rs).
        let api = unsafe { Api::load(&library) }.unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        // SAFETY: the framework exports it as `extern "C" fn() -> *const c_char`.
        let xml = unsafe {
            let describe = library
                .get::<unsafe extern "C" fn() -> *const c_char>("fmu_framework_model_description")
                .expect("fmu_framework_model_description is exported");
            let text = describe();
            assert!(!text.is_null(), "fmu_framework_model_description returned NULL");
            CStr::from_ptr(text).to_str().expect("UTF-8 model description").to_owned()
        };
        let d = parse_description(&xml);
        let fmu: &'static Fmu = Box::leak(Box::new(Fmu {
            model: model.to_string(),
            path,
            xml,
            guid: d.guid,
            variables: d.variables,
            log_categories: d.log_categories,
            api,
            _library: library,
        }));
        loaded.insert(model.to_string(), fmu);
        fmu
    }

    pub fn variable(&self, name: &str) -> &ScalarVariable {
        self.variables.iter().find(|v| v.name == name).unwrap_or_else(|| panic!("{} has no variable {name}", self.model))
    }

    pub fn vr(&self, name: &str) -> u32 {
        self.variable(name).vr
    }

    pub fn with_causality(&self, causality: &str) -> Vec<&ScalarVariable> {
        self.variables.iter().filter(|v| v.causality == causality).collect()
    }

    /// Value references of all outputs, in the order of the model description.
    pub fn outputs(&self) -> Vec<u32> {
        self.with_causality("output").iter().map(|v| v.vr).collect()
    }

    /// A Co-Simulation instance with the right GUID and the recording logger; panics if refused.
    pub fn instantiate(&'static self, name: &str) -> Instance {
        let log = Arc::new(Log::default());
        let c = self.instantiate_raw(&log, &CString::new(name).unwrap(), fmi2CoSimulation, &self.guid, false);
        assert!(!c.is_null(), "fmi2Instantiate({name}) returned NULL: {:?}", log.messages());
        Instance { fmu: self, c, log }
    }

    /// fmi2Instantiate with every argument chosen by the caller (the name pointer is passed as is).
    pub fn instantiate_raw(&self, log: &Arc<Log>, name: &CStr, ty: fmi2Type, guid: &str, logging_on: bool) -> fmi2Component {
        let guid = CString::new(guid).unwrap();
        let functions = log.callbacks();
        let resources = c"file:///nonexistent/resources";
        // SAFETY: every pointer is valid for the duration of the call; the callbacks stay valid
        // as long as `log`, which the caller keeps alive until the instance is freed.
        unsafe {
            (self.api.fmi2Instantiate)(
                name.as_ptr(),
                ty,
                guid.as_ptr(),
                resources.as_ptr(),
                &functions,
                fmi2False,
                if logging_on { fmi2True } else { fmi2False },
            )
        }
    }
}

// ---- the recording logger ---------------------------------------------------------------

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

    pub fn len(&self) -> usize {
        self.records.lock().unwrap_or_else(|e| e.into_inner()).len()
    }
}

// ---- an instance --------------------------------------------------------------------------

/// An instance of an FMU, freed on drop. Methods are thin wrappers that return the status.
pub struct Instance {
    pub fmu: &'static Fmu,
    pub c: fmi2Component,
    pub log: Arc<Log>,
}

pub const DEFAULT_TOLERANCE: Option<f64> = None;

impl Instance {
    pub fn api(&self) -> &'static Api {
        &self.fmu.api
    }

    // SAFETY (all wrappers below): `self.c` is a live instance of this library, and every
    // array passed has the length given.

    pub fn setup_experiment(&self, tolerance: Option<f64>, start: f64, stop: Option<f64>) -> fmi2Status {
        let flag = |b: bool| if b { fmi2True } else { fmi2False };
        unsafe {
            (self.api().fmi2SetupExperiment)(
                self.c,
                flag(tolerance.is_some()),
                tolerance.unwrap_or(0.0),
                start,
                flag(stop.is_some()),
                stop.unwrap_or(0.0),
            )
        }
    }

    pub fn enter_initialization_mode(&self) -> fmi2Status {
        unsafe { (self.api().fmi2EnterInitializationMode)(self.c) }
    }

    pub fn exit_initialization_mode(&self) -> fmi2Status {
        unsafe { (self.api().fmi2ExitInitializationMode)(self.c) }
    }

    pub fn terminate(&self) -> fmi2Status {
        unsafe { (self.api().fmi2Terminate)(self.c) }
    }

    pub fn reset(&self) -> fmi2Status {
        unsafe { (self.api().fmi2Reset)(self.c) }
    }

    pub fn do_step(&self, t: f64, h: f64) -> fmi2Status {
        unsafe { (self.api().fmi2DoStep)(self.c, t, h, fmi2True) }
    }

    pub fn set_real(&self, vrs: &[u32], values: &[f64]) -> fmi2Status {
        assert_eq!(vrs.len(), values.len());
        unsafe { (self.api().fmi2SetReal)(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }

    pub fn get_real(&self, vrs: &[u32]) -> Result<Vec<f64>, fmi2Status> {
        let mut values = vec![f64::NAN; vrs.len()];
        match unsafe { (self.api().fmi2GetReal)(self.c, vrs.as_ptr(), vrs.len(), values.as_mut_ptr()) } {
            fmi2OK => Ok(values),
            status => Err(status),
        }
    }

    /// Sets one Real variable by name.
    pub fn set(&self, name: &str, value: f64) -> fmi2Status {
        self.set_real(&[self.fmu.vr(name)], &[value])
    }

    /// Reads one Real variable by name; panics unless fmi2OK.
    pub fn get(&self, name: &str) -> f64 {
        self.get_real(&[self.fmu.vr(name)]).unwrap_or_else(|s| panic!("fmi2GetReal({name}) = {s}: {:?}", self.log.errors()))[0]
    }

    pub fn outputs(&self) -> Vec<f64> {
        self.get_real(&self.fmu.outputs()).unwrap_or_else(|s| panic!("fmi2GetReal(outputs) = {s}: {:?}", self.log.errors()))
    }

    pub fn set_debug_logging(&self, on: bool, categories: &[&CStr]) -> fmi2Status {
        let pointers: Vec<fmi2String> = categories.iter().map(|c| c.as_ptr()).collect();
        let on = if on { fmi2True } else { fmi2False };
        unsafe { (self.api().fmi2SetDebugLogging)(self.c, on, pointers.len(), pointers.as_ptr()) }
    }

    /// fmi2GetRealStatus(fmi2LastSuccessfulTime).
    pub fn time(&self) -> Result<f64, fmi2Status> {
        let mut t = f64::NAN;
        match unsafe { (self.api().fmi2GetRealStatus)(self.c, fmi2LastSuccessfulTime, &mut t) } {
            fmi2OK => Ok(t),
            status => Err(status),
        }
    }

    /// Panics with the logged errors unless `status` is fmi2OK.
    pub fn ok(&self, status: fmi2Status, what: &str) {
        assert_eq!(status, fmi2OK, "{what}: status {status}, errors logged: {:?}", self.log.errors());
    }

    /// setupExperiment(start 0), enterInitializationMode, the given Real values, exitInitializationMode.
    pub fn initialize(&self, tolerance: Option<f64>, values: &[(&str, f64)]) {
        self.ok(self.setup_experiment(tolerance, 0.0, None), "fmi2SetupExperiment");
        self.ok(self.enter_initialization_mode(), "fmi2EnterInitializationMode");
        for &(name, value) in values {
            self.ok(self.set(name, value), &format!("fmi2SetReal({name} = {value})"));
        }
        self.ok(self.exit_initialization_mode(), "fmi2ExitInitializationMode");
    }

    /// Steps with the given sizes from the FMU's current time (fmi2LastSuccessfulTime); returns
    /// (time, all outputs) after each step.
    pub fn run(&self, steps: impl IntoIterator<Item = f64>) -> Vec<(f64, Vec<f64>)> {
        let mut t = self.time().expect("fmi2GetRealStatus(fmi2LastSuccessfulTime)");
        steps
            .into_iter()
            .map(|h| {
                self.ok(self.do_step(t, h), &format!("fmi2DoStep({t}, {h})"));
                t += h;
                (t, self.outputs())
            })
            .collect()
    }

    // ---- FMU states ----

    pub fn get_state(&self) -> fmi2FMUstate {
        let mut state: fmi2FMUstate = std::ptr::null_mut();
        self.ok(unsafe { (self.api().fmi2GetFMUstate)(self.c, &mut state) }, "fmi2GetFMUstate");
        assert!(!state.is_null());
        state
    }

    pub fn set_state(&self, state: fmi2FMUstate) -> fmi2Status {
        unsafe { (self.api().fmi2SetFMUstate)(self.c, state) }
    }

    pub fn free_state(&self, state: &mut fmi2FMUstate) -> fmi2Status {
        unsafe { (self.api().fmi2FreeFMUstate)(self.c, state) }
    }

    pub fn serialize(&self, state: fmi2FMUstate) -> Result<Vec<u8>, fmi2Status> {
        let mut size = 0usize;
        match unsafe { (self.api().fmi2SerializedFMUstateSize)(self.c, state, &mut size) } {
            fmi2OK => {}
            status => return Err(status),
        }
        let mut bytes = vec![0u8; size];
        match unsafe { (self.api().fmi2SerializeFMUstate)(self.c, state, bytes.as_mut_ptr().cast(), size) } {
            fmi2OK => Ok(bytes),
            status => Err(status),
        }
    }

    /// fmi2DeSerializeFMUstate into a new state (*FMUstate = NULL on entry).
    pub fn deserialize(&self, bytes: &[u8]) -> (fmi2Status, fmi2FMUstate) {
        let mut state: fmi2FMUstate = std::ptr::null_mut();
        let status = unsafe { (self.api().fmi2DeSerializeFMUstate)(self.c, bytes.as_ptr().cast(), bytes.len(), &mut state) };
        (status, state)
    }

    /// Frees the instance now (as drop does), e.g. to check that it is clean.
    pub fn free(self) {}
}

impl Drop for Instance {
    fn drop(&mut self) {
        // SAFETY: `c` came from fmi2Instantiate and is freed exactly once, here.
        unsafe { (self.api().fmi2FreeInstance)(self.c) }
    }
}

// ---- comparisons --------------------------------------------------------------------------

/// Asserts two runs bit-identical (times and every output).
pub fn assert_bit_identical(a: &[(f64, Vec<f64>)], b: &[(f64, Vec<f64>)], what: &str) {
    assert_eq!(a.len(), b.len(), "{what}: different lengths");
    for (k, ((ta, ya), (tb, yb))) in a.iter().zip(b).enumerate() {
        let bits = |y: &[f64]| y.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        assert!(ta.to_bits() == tb.to_bits() && bits(ya) == bits(yb), "{what}: step {k} differs: t {ta} vs {tb}, {ya:?} vs {yb:?}");
    }
}
