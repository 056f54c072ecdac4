//! Shared helpers of the ABI tests: find (and if needed build) an FMU's shared library, load it
//! with `libloading`, read its model description, and drive instances through the C ABI with a
//! logger that records every message.
//!
//! Nothing here knows a particular model: `Fmu::load("FlexibleJointPlant")` works the same way
//! for any library built with `fmu_framework::export_fmu!`.
#![allow(dead_code)] // each test file uses a different part of this module
#![allow(non_upper_case_globals)] // the standard's constant names, used in patterns

use std::alloc::Layout;
use std::collections::HashMap;
use std::env;
use std::ffi::{c_char, c_void, CStr, CString};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, OnceLock};
use std::time::SystemTime;

use fmu_framework::fmi2::ffi::*;
use libloading::Library;
use quick_xml::events::{BytesStart, Event};

pub const PLANT: &str = "FlexibleJointPlant";
pub const CONTROLLER: &str = "FlexibleJointController";
pub const ARM2: &str = "FlexibleJointArm2";
pub const ARM2_CONTROLLER: &str = "FlexibleJointArm2Controller";
/// Every FMU of the workspace.
pub const MODELS: [&str; 4] = [PLANT, CONTROLLER, ARM2, ARM2_CONTROLLER];

// ---- the C API, typed with the framework's own C types ----------------------------------

/// Declares [`Api`]: one field per exported function, typed with `fmu_framework::fmi2::ffi` types,
/// and `Api::NAMES`. `headers.rs` proves every field type equal to the header's typedef.
macro_rules! api {
    ($api:ident { $($name:ident: fn($($arg:ty),* $(,)?) $(-> $ret:ty)?;)* }) => {
        #[allow(non_snake_case)]
        pub struct $api {
            $(pub $name: unsafe extern "C" fn($($arg),*) $(-> $ret)?,)*
        }

        impl $api {
            pub const NAMES: &'static [&'static str] = &[$(stringify!($name)),*];

            /// # Safety
            /// Each symbol must have the signature declared here (what `headers.rs` checks).
            unsafe fn load(lib: &Library) -> Result<$api, String> {
                Ok($api {
                    $($name: unsafe {
                        *lib.get::<unsafe extern "C" fn($($arg),*) $(-> $ret)?>(stringify!($name))
                            .map_err(|e| format!("symbol {}: {e}", stringify!($name)))?
                    },)*
                })
            }
        }
    };
}

api! { Api {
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
} }

api! { MeApi {
    fmi2EnterEventMode: fn(fmi2Component) -> fmi2Status;
    fmi2NewDiscreteStates: fn(fmi2Component, *mut fmi2EventInfo) -> fmi2Status;
    fmi2EnterContinuousTimeMode: fn(fmi2Component) -> fmi2Status;
    fmi2CompletedIntegratorStep: fn(fmi2Component, fmi2Boolean, *mut fmi2Boolean, *mut fmi2Boolean) -> fmi2Status;
    fmi2SetTime: fn(fmi2Component, fmi2Real) -> fmi2Status;
    fmi2SetContinuousStates: fn(fmi2Component, *const fmi2Real, usize) -> fmi2Status;
    fmi2GetDerivatives: fn(fmi2Component, *mut fmi2Real, usize) -> fmi2Status;
    fmi2GetEventIndicators: fn(fmi2Component, *mut fmi2Real, usize) -> fmi2Status;
    fmi2GetContinuousStates: fn(fmi2Component, *mut fmi2Real, usize) -> fmi2Status;
    fmi2GetNominalsOfContinuousStates: fn(fmi2Component, *mut fmi2Real, usize) -> fmi2Status;
} }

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

/// The registered FMU whose model identifier is `model`: (package name, directory).
fn package_of(model: &str) -> (String, PathBuf) {
    let fmus = fmu_registry::discover(&workspace_root()).expect("the FMU registry");
    let fmu = fmus.into_iter().find(|f| f.identifier == model);
    let fmu = fmu.unwrap_or_else(|| panic!("no crate registers the FMU {model} ([package.metadata.fmu])"));
    (fmu.package, fmu.dir)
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
/// `target/debug`, then `target/release` (the other way round in a release build of the tests),
/// skipping a library older than the sources of its crate and of the framework. If none is
/// usable, `cargo build -p <package>` (with `--release` in a release build) makes one.
/// Call under the lock of [`Fmu::load`], so that a process builds each library at most once.
fn locate_or_build(model: &str) -> PathBuf {
    let file = library_file_name(model);
    if let Some(dir) = env::var_os("FMU_LIB_DIR") {
        let path = PathBuf::from(dir).join(&file);
        assert!(path.is_file(), "FMU_LIB_DIR is set, but {} does not exist", path.display());
        return path;
    }
    let (package, package_dir) = package_of(model);
    // The FMU's own crate and every shared crate it may build on (framework, physics).
    let shared = std::fs::read_dir(workspace_root().join("crates")).expect("crates/").flatten().map(|e| e.path());
    let sources = newest_source(&std::iter::once(package_dir).chain(shared).collect::<Vec<_>>());
    // The profile of this test build first: `cargo test --release` measures release FMUs.
    let profiles = if cfg!(debug_assertions) { ["debug", "release"] } else { ["release", "debug"] };
    let candidates = profiles.map(|profile| target_dir().join(profile).join(&file));
    if let Some(path) = candidates.iter().find(|p| modified(p).is_some_and(|t| t >= sources)) {
        return path.clone();
    }
    let cargo = env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let mut args = vec!["build", "-p", &package];
    if profiles[0] == "release" {
        args.push("--release");
    }
    eprintln!("abi-tests: {file} is missing or older than its sources; running cargo {}", args.join(" "));
    let status = Command::new(cargo).args(&args).current_dir(workspace_root()).status().expect("cannot run cargo");
    assert!(status.success(), "cargo {} failed", args.join(" "));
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
    /// The type element: "Real", "Integer", "Enumeration", "Boolean" or "String".
    pub kind: String,
    pub min: Option<f64>,
    pub max: Option<f64>,
    /// For an Enumeration: the number of items of its declared type (values 1..=items).
    pub items: usize,
}

impl ScalarVariable {
    pub fn is_real(&self) -> bool {
        self.kind == "Real"
    }
    /// Accessed with fmi2GetInteger/fmi2SetInteger (FMI 2.0: Integer and Enumeration).
    pub fn is_integer(&self) -> bool {
        self.kind == "Integer" || self.kind == "Enumeration"
    }
}

fn attribute(e: &BytesStart, name: &str) -> Option<String> {
    let a = e.try_get_attribute(name).expect("well-formed attribute")?;
    Some(a.normalized_value(quick_xml::XmlVersion::Implicit1_0).expect("valid attribute value").into_owned())
}

struct Description {
    guid: String,
    variables: Vec<ScalarVariable>,
    log_categories: Vec<String>,
    step_size: f64,
}

fn parse_description(xml: &str) -> Description {
    let mut reader = quick_xml::Reader::from_str(xml);
    let mut d = Description { guid: String::new(), variables: Vec::new(), log_categories: Vec::new(), step_size: 0.0 };
    // Item counts of the enumeration SimpleTypes, by type name.
    let mut enumerations: HashMap<String, usize> = HashMap::new();
    let mut simple_type = String::new();
    let number = |e: &BytesStart, name| attribute(e, name).map(|s| s.parse::<f64>().expect("numeric attribute"));
    loop {
        match reader.read_event().expect("well-formed model description") {
            Event::Start(e) | Event::Empty(e) => match e.name().as_ref() {
                "fmiModelDescription" => d.guid = attribute(&e, "guid").expect("guid"),
                "DefaultExperiment" => d.step_size = number(&e, "stepSize").expect("stepSize"),
                "Category" => d.log_categories.push(attribute(&e, "name").expect("category name")),
                "SimpleType" => simple_type = attribute(&e, "name").expect("SimpleType name"),
                "Item" => *enumerations.entry(simple_type.clone()).or_default() += 1,
                "ScalarVariable" => d.variables.push(ScalarVariable {
                    name: attribute(&e, "name").expect("name"),
                    vr: attribute(&e, "valueReference").expect("valueReference").parse().expect("vr"),
                    causality: attribute(&e, "causality").unwrap_or_else(|| "local".into()),
                    variability: attribute(&e, "variability").unwrap_or_else(|| "continuous".into()),
                    start: None,
                    kind: String::new(),
                    min: None,
                    max: None,
                    items: 0,
                }),
                kind @ ("Real" | "Integer" | "Enumeration" | "Boolean" | "String") => {
                    // Inside TypeDefinitions no variable exists yet; in ModelVariables the first
                    // type element after a ScalarVariable is its type.
                    if let Some(v) = d.variables.last_mut().filter(|v| v.kind.is_empty()) {
                        v.kind = kind.to_string();
                        v.start = number(&e, "start");
                        v.min = number(&e, "min");
                        v.max = number(&e, "max");
                        if let Some(ty) = attribute(&e, "declaredType") {
                            v.items = enumerations.get(&ty).copied().unwrap_or(0);
                        }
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
    /// `DefaultExperiment stepSize`.
    pub step_size: f64,
    pub api: Api,
    /// The Model Exchange functions, if the binary exports them (the plants; not the controllers).
    pub me: Option<MeApi>,
    /// Continuous states: the number of variables with a `derivative=` attribute.
    pub nx: usize,
    _library: Library,
}

impl Fmu {
    /// Loads (building first if needed) the library of `model`, once per process.
    pub fn load(model: &str) -> &'static Fmu {
        // A Vec, not a HashMap: valgrind sees the leaked `Fmu`s as still reachable through it
        // (a hash table points into the middle of its allocation: "possibly lost").
        static LOADED: OnceLock<Mutex<Vec<&'static Fmu>>> = OnceLock::new();
        let mut loaded = LOADED.get_or_init(Default::default).lock().unwrap_or_else(|e| e.into_inner());
        if let Some(fmu) = loaded.iter().find(|f| f.model == model) {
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
        // SAFETY: as for `Api`; the Model Exchange signatures are the header's (headers.rs).
        let me = unsafe { MeApi::load(&library) }.ok();
        let nx = xml.matches(" derivative=\"").count();
        let fmu: &'static Fmu = Box::leak(Box::new(Fmu {
            model: model.to_string(),
            path,
            xml,
            guid: d.guid,
            variables: d.variables,
            log_categories: d.log_categories,
            step_size: d.step_size,
            api,
            me,
            nx,
            _library: library,
        }));
        loaded.push(fmu);
        fmu
    }

    pub fn variable(&self, name: &str) -> &ScalarVariable {
        self.variables
            .iter()
            .find(|v| v.name == name)
            .unwrap_or_else(|| panic!("{} has no variable {name}", self.model))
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

    /// The Real inputs, in the order of the model description.
    pub fn real_inputs(&self) -> Vec<&ScalarVariable> {
        self.variables.iter().filter(|v| v.causality == "input" && v.is_real()).collect()
    }

    /// One variable of each role, chosen from the model description, so that a test can be
    /// written once for every model.
    pub fn roles(&'static self) -> Roles {
        let first = |f: &dyn Fn(&ScalarVariable) -> bool| self.variables.iter().find(|v| f(v));
        let parameter =
            |variability: &str| first(&|v| v.causality == "parameter" && v.variability == variability && v.is_real());
        let integer_vrs: Vec<u32> = self.variables.iter().filter(|v| v.is_integer()).map(|v| v.vr).collect();
        let roles = Roles {
            input: first(&|v| v.causality == "input" && v.is_real()).expect("a Real input"),
            output: first(&|v| v.causality == "output" && v.is_real()).expect("a Real output"),
            tunable: parameter("tunable"),
            fixed: parameter("fixed"),
            enumeration: first(&|v| v.is_integer()),
            unknown_vr: self.variables.iter().map(|v| v.vr).max().unwrap_or(0) + 1000,
        };
        // The wrong-accessor tests need a Real vr that no Integer variable shares.
        assert!(!integer_vrs.contains(&roles.output.vr) && !integer_vrs.contains(&roles.input.vr), "{}", self.model);
        roles
    }

    /// Whether the model description declares the optional capability `function` needs.
    pub fn provides(&self, function: &str) -> bool {
        let flag = |text: &str| self.xml.contains(text);
        match function {
            "fmi2GetDirectionalDerivative" => !flag("providesDirectionalDerivative=\"false\""),
            "fmi2SetRealInputDerivatives" => !flag("canInterpolateInputs=\"false\""),
            "fmi2GetRealOutputDerivatives" => !flag("maxOutputDerivativeOrder=\"0\""),
            _ => true,
        }
    }

    /// A Co-Simulation instance with the right GUID and the recording logger; panics if refused.
    pub fn instantiate(&'static self, name: &str) -> Instance {
        let log = Arc::new(Log::default());
        let c = self.instantiate_raw(&log, &CString::new(name).unwrap(), fmi2CoSimulation, &self.guid, false);
        assert!(!c.is_null(), "fmi2Instantiate({name}) returned NULL: {:?}", log.messages());
        Instance { fmu: self, c, log }
    }

    /// A Model Exchange instance with the right GUID and the recording logger; panics if refused.
    pub fn instantiate_me(&'static self, name: &str) -> Instance {
        assert!(self.me.is_some(), "{} exports no Model Exchange functions", self.model);
        let log = Arc::new(Log::default());
        let c = self.instantiate_raw(&log, &CString::new(name).unwrap(), fmi2ModelExchange, &self.guid, false);
        assert!(!c.is_null(), "fmi2Instantiate({name}, ModelExchange) returned NULL: {:?}", log.messages());
        Instance { fmu: self, c, log }
    }

    /// As [`Fmu::instantiate_me`], with counting memory callbacks ([`memory_calls`]).
    pub fn instantiate_me_counting(&'static self, name: &str) -> Instance {
        let log = Arc::new(Log::default());
        let functions = log.counting_callbacks();
        let c = self.instantiate_with(&functions, &CString::new(name).unwrap(), fmi2ModelExchange, &self.guid, false);
        assert!(!c.is_null(), "fmi2Instantiate({name}, ModelExchange) returned NULL: {:?}", log.messages());
        Instance { fmu: self, c, log }
    }

    /// The models whose binary serves Model Exchange.
    pub fn model_exchange_models() -> Vec<&'static Fmu> {
        MODELS.iter().map(|m| Fmu::load(m)).filter(|f| f.me.is_some()).collect()
    }

    /// fmi2Instantiate with every argument chosen by the caller (the name pointer is passed as is).
    pub fn instantiate_raw(
        &self,
        log: &Arc<Log>,
        name: &CStr,
        ty: fmi2Type,
        guid: &str,
        logging_on: bool,
    ) -> fmi2Component {
        self.instantiate_with(&log.callbacks(), name, ty, guid, logging_on)
    }

    /// As [`Fmu::instantiate`], with allocateMemory/freeMemory callbacks that count their calls
    /// ([`memory_calls`]).
    pub fn instantiate_counting(&'static self, name: &str) -> Instance {
        let log = Arc::new(Log::default());
        let functions = log.counting_callbacks();
        let c = self.instantiate_with(&functions, &CString::new(name).unwrap(), fmi2CoSimulation, &self.guid, false);
        assert!(!c.is_null(), "fmi2Instantiate({name}) returned NULL: {:?}", log.messages());
        Instance { fmu: self, c, log }
    }

    /// fmi2Instantiate with the given callback structure.
    pub fn instantiate_with(
        &self,
        functions: &fmi2CallbackFunctions,
        name: &CStr,
        ty: fmi2Type,
        guid: &str,
        logging_on: bool,
    ) -> fmi2Component {
        let guid = CString::new(guid).unwrap();
        let resources = c"file:///nonexistent/resources";
        // SAFETY: every pointer is valid for the duration of the call; the callbacks' environment
        // (a `Log`) is kept alive by the caller until the instance is freed.
        unsafe {
            (self.api.fmi2Instantiate)(
                name.as_ptr(),
                ty,
                guid.as_ptr(),
                resources.as_ptr(),
                functions,
                fmi2False,
                if logging_on { fmi2True } else { fmi2False },
            )
        }
    }
}

/// Variables by role (see [`Fmu::roles`]).
#[derive(Clone, Copy)]
pub struct Roles {
    /// The first Real input.
    pub input: &'static ScalarVariable,
    /// The first Real output.
    pub output: &'static ScalarVariable,
    /// The first tunable Real parameter, if the model has one.
    pub tunable: Option<&'static ScalarVariable>,
    /// The first fixed Real parameter, if the model has one.
    pub fixed: Option<&'static ScalarVariable>,
    /// The first Integer or Enumeration variable, if the model has one.
    pub enumeration: Option<&'static ScalarVariable>,
    /// A value reference no variable has.
    pub unknown_vr: u32,
}

// ---- the FMI 2.0 state table --------------------------------------------------------------

pub use fmu_framework::state_machine::Phase;

/// Whether FMI 2.0.4, section 4.2.4 (the table of the Co-Simulation state machine) allows
/// `function` in `phase`, for the states an instance of ours can reach (stepInProgress,
/// stepFailed and stepCanceled are unreachable: doStep is synchronous and never answers
/// fmi2Discard or fmi2Pending). Written from the standard, independently of the framework's
/// own table (`fmu_framework::state_machine`), so that the two check each other.
/// Functions without an instance are allowed everywhere.
pub fn standard_allows(function: &str, phase: Phase) -> bool {
    use Phase::*;
    let allowed: &[Phase] = match function {
        "fmi2GetTypesPlatform" | "fmi2GetVersion" | "fmi2Instantiate" => &Phase::ALL,
        "fmi2SetDebugLogging"
        | "fmi2FreeInstance"
        | "fmi2Reset"
        | "fmi2GetFMUstate"
        | "fmi2SetFMUstate"
        | "fmi2FreeFMUstate"
        | "fmi2SerializedFMUstateSize"
        | "fmi2SerializeFMUstate"
        | "fmi2DeSerializeFMUstate" => &Phase::ALL,
        "fmi2SetupExperiment" | "fmi2EnterInitializationMode" => &[Instantiated],
        "fmi2ExitInitializationMode" => &[InitializationMode],
        "fmi2Terminate" => &[StepComplete],
        // Footnote 7 of the table: in the error state values are "usable for debugging only".
        "fmi2GetReal" | "fmi2GetInteger" | "fmi2GetBoolean" | "fmi2GetString" | "fmi2GetDirectionalDerivative" => {
            &[InitializationMode, StepComplete, Terminated, Error]
        }
        "fmi2GetRealOutputDerivatives" => &[StepComplete, Terminated, Error],
        "fmi2SetReal" | "fmi2SetInteger" | "fmi2SetBoolean" | "fmi2SetString" | "fmi2SetRealInputDerivatives" => {
            &[Instantiated, InitializationMode, StepComplete]
        }
        "fmi2DoStep" => &[StepComplete],
        "fmi2CancelStep" => &[], // stepInProgress only
        "fmi2GetStatus"
        | "fmi2GetRealStatus"
        | "fmi2GetIntegerStatus"
        | "fmi2GetBooleanStatus"
        | "fmi2GetStringStatus" => &[StepComplete, Terminated],
        other => panic!("{other} is not an FMI 2.0 Co-Simulation function"),
    };
    allowed.contains(&phase)
}

/// Whether the standard allows setting `v` in `phase` (footnotes 1, 3 and 6 of the table:
/// before initialization ends any parameter or input; afterwards inputs and tunable parameters).
pub fn standard_may_set(v: &ScalarVariable, phase: Phase) -> bool {
    let settable = match phase {
        Phase::Instantiated | Phase::InitializationMode => matches!(v.causality.as_str(), "input" | "parameter"),
        Phase::StepComplete => v.causality == "input" || (v.causality == "parameter" && v.variability == "tunable"),
        _ => false,
    };
    settable && standard_allows(if v.is_real() { "fmi2SetReal" } else { "fmi2SetInteger" }, phase)
}

/// The phase recorded in a serialized FMU state (format of `fmu_framework::state_blob`:
/// magic 8, version 2, GUID length 2, GUID, then the phase code), if the blob is long enough.
pub fn blob_phase(blob: &[u8]) -> Option<Phase> {
    let at = 12 + u16::from_le_bytes([*blob.get(10)?, *blob.get(11)?]) as usize;
    Phase::from_code(*blob.get(at)?)
}

/// The time recorded in a serialized FMU state (4 bytes after the phase code).
pub fn blob_time(blob: &[u8]) -> Option<f64> {
    let at = 12 + u16::from_le_bytes([*blob.get(10)?, *blob.get(11)?]) as usize + 4;
    Some(f64::from_le_bytes(blob.get(at..at + 8)?.try_into().ok()?))
}

// ---- memory callbacks that count ----------------------------------------------------------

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

    pub fn len(&self) -> usize {
        self.records.lock().unwrap_or_else(|e| e.into_inner()).len()
    }

    /// Forgets every record after the first `n`.
    pub fn truncate(&self, n: usize) {
        self.records.lock().unwrap_or_else(|e| e.into_inner()).truncate(n);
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
        self.get_real(&[self.fmu.vr(name)])
            .unwrap_or_else(|s| panic!("fmi2GetReal({name}) = {s}: {:?}", self.log.errors()))[0]
    }

    pub fn outputs(&self) -> Vec<f64> {
        self.get_real(&self.fmu.outputs())
            .unwrap_or_else(|s| panic!("fmi2GetReal(outputs) = {s}: {:?}", self.log.errors()))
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
        let status =
            unsafe { (self.api().fmi2DeSerializeFMUstate)(self.c, bytes.as_ptr().cast(), bytes.len(), &mut state) };
        (status, state)
    }

    /// Frees the instance now (as drop does), e.g. to check that it is clean.
    pub fn free(self) {}

    /// For an instance that a call through the raw API has already freed (fmi2FreeInstance):
    /// releases what the harness holds for it (its log) without calling fmi2FreeInstance again.
    pub fn release_freed(self) {
        let this = std::mem::ManuallyDrop::new(self);
        // SAFETY: `this` is never dropped or used again, so the log is moved out exactly once.
        drop(unsafe { std::ptr::read(&this.log) });
    }

    /// Where the instance is in the state machine, read from a serialized FMU state
    /// (fmi2GetFMUstate, fmi2SerializeFMUstate and fmi2FreeFMUstate are allowed in every state
    /// and change nothing); the log is left as it was.
    pub fn phase(&self) -> Result<Phase, String> {
        let records = self.log.len();
        let mut state: fmi2FMUstate = std::ptr::null_mut();
        let status = unsafe { (self.api().fmi2GetFMUstate)(self.c, &mut state) };
        if status != fmi2OK {
            return Err(format!("fmi2GetFMUstate = {status}: {:?}", self.log.errors()));
        }
        let blob = self.serialize(state);
        let freed = self.free_state(&mut state);
        self.log.truncate(records);
        let blob = blob.map_err(|s| format!("fmi2SerializeFMUstate = {s}"))?;
        if freed != fmi2OK {
            return Err(format!("fmi2FreeFMUstate = {freed}"));
        }
        blob_phase(&blob).ok_or_else(|| "no phase in the serialized state".to_string())
    }

    /// Sets every Real input to [`input_value`]`(k, i)`.
    pub fn drive(&self, k: usize) {
        let (vrs, values): (Vec<u32>, Vec<f64>) =
            self.fmu.real_inputs().iter().enumerate().map(|(i, v)| (v.vr, input_value(k, i))).unzip();
        self.ok(self.set_real(&vrs, &values), "fmi2SetReal(inputs)");
    }

    /// `n` steps of the default step size from the current time, with [`Instance::drive`]`(k0 + k)`
    /// before step k; returns (time, outputs) after each step.
    pub fn run_driven(&self, k0: usize, n: usize) -> Vec<(f64, Vec<f64>)> {
        (k0..k0 + n)
            .flat_map(|k| {
                self.drive(k);
                self.run([self.fmu.step_size])
            })
            .collect()
    }
}

/// A smooth, deterministic input value for step `k` and input `i`, small enough for every
/// model (a torque, an angle, a velocity).
pub fn input_value(k: usize, i: usize) -> f64 {
    0.05 * (0.37 * k as f64 + 1.3 * i as f64).sin()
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
        assert!(
            ta.to_bits() == tb.to_bits() && bits(ya) == bits(yb),
            "{what}: step {k} differs: t {ta} vs {tb}, {ya:?} vs {yb:?}"
        );
    }
}

// ---- one full cycle, for leak checks ------------------------------------------------------

/// One life of an instance with everything that allocates in the FMU: fmi2Instantiate (with
/// counting memory callbacks), setupExperiment, initialization with the inputs set, a step,
/// outputs read, an FMU state taken, serialized, deserialized into a second state and set,
/// both freed, an error message (every 10th cycle with debug logging on), terminate, free.
/// `k` varies the inputs. Panics on any unexpected answer.
pub fn leak_cycle(fmu: &'static Fmu, k: usize) {
    let inst = fmu.instantiate_counting(&format!("cycle {k}"));
    if k % 10 == 0 {
        inst.ok(inst.set_debug_logging(true, &[]), "fmi2SetDebugLogging");
    }
    inst.ok(inst.setup_experiment(Some(1e-8), 0.0, None), "fmi2SetupExperiment");
    inst.ok(inst.enter_initialization_mode(), "fmi2EnterInitializationMode");
    inst.drive(k);
    inst.ok(inst.exit_initialization_mode(), "fmi2ExitInitializationMode");
    inst.ok(inst.do_step(0.0, fmu.step_size), "fmi2DoStep");
    assert!(inst.outputs().iter().all(|y| y.is_finite()));
    let mut state = inst.get_state();
    let blob = inst.serialize(state).expect("fmi2SerializeFMUstate");
    let (status, mut copy) = inst.deserialize(&blob);
    inst.ok(status, "fmi2DeSerializeFMUstate");
    inst.ok(inst.set_state(copy), "fmi2SetFMUstate");
    inst.ok(inst.free_state(&mut state), "fmi2FreeFMUstate");
    inst.ok(inst.free_state(&mut copy), "fmi2FreeFMUstate");
    assert_eq!(inst.set_real(&[fmu.roles().unknown_vr], &[0.0]), fmi2Error, "an unknown vr");
    inst.ok(inst.reset(), "fmi2Reset");
    inst.ok(inst.setup_experiment(None, 0.0, None), "fmi2SetupExperiment");
    inst.ok(inst.enter_initialization_mode(), "fmi2EnterInitializationMode");
    inst.ok(inst.exit_initialization_mode(), "fmi2ExitInitializationMode");
    inst.ok(inst.terminate(), "fmi2Terminate");
    inst.free();
}

// ---- the value-array functions, for tables of misuse --------------------------------------

/// A value-array function called with an untyped value pointer.
pub type ArrayFn = unsafe fn(&Api, fmi2Component, *const u32, usize, *mut c_void) -> fmi2Status;

/// The eight get/set functions of FMI 2.0, by name.
pub const ARRAY_FUNCTIONS: [(&str, ArrayFn); 8] = [
    ("fmi2GetReal", |a, c, vr, n, v| unsafe { (a.fmi2GetReal)(c, vr, n, v.cast()) }),
    ("fmi2GetInteger", |a, c, vr, n, v| unsafe { (a.fmi2GetInteger)(c, vr, n, v.cast()) }),
    ("fmi2GetBoolean", |a, c, vr, n, v| unsafe { (a.fmi2GetBoolean)(c, vr, n, v.cast()) }),
    ("fmi2GetString", |a, c, vr, n, v| unsafe { (a.fmi2GetString)(c, vr, n, v.cast()) }),
    ("fmi2SetReal", |a, c, vr, n, v| unsafe { (a.fmi2SetReal)(c, vr, n, v.cast_const().cast()) }),
    ("fmi2SetInteger", |a, c, vr, n, v| unsafe { (a.fmi2SetInteger)(c, vr, n, v.cast_const().cast()) }),
    ("fmi2SetBoolean", |a, c, vr, n, v| unsafe { (a.fmi2SetBoolean)(c, vr, n, v.cast_const().cast()) }),
    ("fmi2SetString", |a, c, vr, n, v| unsafe { (a.fmi2SetString)(c, vr, n, v.cast_const().cast()) }),
];

/// Zeroed storage for a few values of any type (0.0, 0, fmi2False, NULL strings).
#[repr(C, align(8))]
pub struct Values(pub [u8; 64]);

// ---- calls with an arbitrary component ----------------------------------------------------

pub type ComponentCall = (&'static str, fn(&Api, fmi2Component) -> fmi2Status);

/// Every function that takes a component, with otherwise valid arguments.
pub fn component_calls() -> Vec<ComponentCall> {
    use std::ptr::{null, null_mut};
    const VR: [u32; 1] = [0];
    // SAFETY (all): the component is the one under test; every other pointer is valid.
    vec![
        ("fmi2SetDebugLogging", |a, c| unsafe { (a.fmi2SetDebugLogging)(c, fmi2True, 0, null()) }),
        ("fmi2SetupExperiment", |a, c| unsafe { (a.fmi2SetupExperiment)(c, fmi2False, 0.0, 0.0, fmi2False, 0.0) }),
        ("fmi2EnterInitializationMode", |a, c| unsafe { (a.fmi2EnterInitializationMode)(c) }),
        ("fmi2ExitInitializationMode", |a, c| unsafe { (a.fmi2ExitInitializationMode)(c) }),
        ("fmi2Terminate", |a, c| unsafe { (a.fmi2Terminate)(c) }),
        ("fmi2Reset", |a, c| unsafe { (a.fmi2Reset)(c) }),
        ("fmi2GetReal", |a, c| unsafe { (a.fmi2GetReal)(c, VR.as_ptr(), 1, &mut 0.0) }),
        ("fmi2GetInteger", |a, c| unsafe { (a.fmi2GetInteger)(c, VR.as_ptr(), 1, &mut 0) }),
        ("fmi2GetBoolean", |a, c| unsafe { (a.fmi2GetBoolean)(c, VR.as_ptr(), 1, &mut 0) }),
        ("fmi2GetString", |a, c| unsafe { (a.fmi2GetString)(c, VR.as_ptr(), 1, &mut null()) }),
        ("fmi2SetReal", |a, c| unsafe { (a.fmi2SetReal)(c, VR.as_ptr(), 1, &0.0) }),
        ("fmi2SetInteger", |a, c| unsafe { (a.fmi2SetInteger)(c, VR.as_ptr(), 1, &0) }),
        ("fmi2SetBoolean", |a, c| unsafe { (a.fmi2SetBoolean)(c, VR.as_ptr(), 1, &0) }),
        ("fmi2SetString", |a, c| unsafe { (a.fmi2SetString)(c, VR.as_ptr(), 1, &c"x".as_ptr()) }),
        ("fmi2GetFMUstate", |a, c| unsafe { (a.fmi2GetFMUstate)(c, &mut null_mut()) }),
        ("fmi2SetFMUstate", |a, c| unsafe { (a.fmi2SetFMUstate)(c, null_mut()) }),
        ("fmi2FreeFMUstate", |a, c| unsafe { (a.fmi2FreeFMUstate)(c, &mut null_mut()) }),
        ("fmi2SerializedFMUstateSize", |a, c| unsafe { (a.fmi2SerializedFMUstateSize)(c, null_mut(), &mut 0) }),
        ("fmi2SerializeFMUstate", |a, c| unsafe { (a.fmi2SerializeFMUstate)(c, null_mut(), [0; 8].as_mut_ptr(), 8) }),
        ("fmi2DeSerializeFMUstate", |a, c| unsafe {
            (a.fmi2DeSerializeFMUstate)(c, [0; 8].as_ptr(), 8, &mut null_mut())
        }),
        ("fmi2GetDirectionalDerivative", |a, c| unsafe {
            (a.fmi2GetDirectionalDerivative)(c, VR.as_ptr(), 1, VR.as_ptr(), 1, &1.0, &mut 0.0)
        }),
        ("fmi2SetRealInputDerivatives", |a, c| unsafe { (a.fmi2SetRealInputDerivatives)(c, VR.as_ptr(), 1, &1, &0.0) }),
        ("fmi2GetRealOutputDerivatives", |a, c| unsafe {
            (a.fmi2GetRealOutputDerivatives)(c, VR.as_ptr(), 1, &1, &mut 0.0)
        }),
        ("fmi2DoStep", |a, c| unsafe { (a.fmi2DoStep)(c, 0.0, 1e-3, fmi2True) }),
        ("fmi2CancelStep", |a, c| unsafe { (a.fmi2CancelStep)(c) }),
        ("fmi2GetStatus", |a, c| unsafe { (a.fmi2GetStatus)(c, fmi2DoStepStatus, &mut 0) }),
        ("fmi2GetRealStatus", |a, c| unsafe { (a.fmi2GetRealStatus)(c, fmi2LastSuccessfulTime, &mut 0.0) }),
        ("fmi2GetIntegerStatus", |a, c| unsafe { (a.fmi2GetIntegerStatus)(c, fmi2DoStepStatus, &mut 0) }),
        ("fmi2GetBooleanStatus", |a, c| unsafe { (a.fmi2GetBooleanStatus)(c, fmi2Terminated, &mut 0) }),
        ("fmi2GetStringStatus", |a, c| unsafe { (a.fmi2GetStringStatus)(c, fmi2DoStepStatus, &mut null()) }),
    ]
}

// ---- Model Exchange ---------------------------------------------------------------------

/// Whether FMI 2.0.4, section 3.2.3 (the table "calling sequence of Model Exchange C
/// functions") allows `function` in `phase`. Written from the standard's table, independently
/// of the framework's (`fmu_framework::state_machine`), so that the two check each other:
///
/// | function | allowed in |
/// |---|---|
/// | fmi2GetTypesPlatform, fmi2GetVersion, fmi2Instantiate | everywhere (no instance) |
/// | fmi2SetDebugLogging, fmi2FreeInstance, fmi2Reset, the six FMU-state functions | every state |
/// | fmi2SetupExperiment, fmi2EnterInitializationMode | instantiated |
/// | fmi2ExitInitializationMode | initialization mode |
/// | fmi2Terminate, fmi2EnterEventMode, fmi2SetTime | event mode, continuous-time mode |
/// | fmi2NewDiscreteStates, fmi2EnterContinuousTimeMode | event mode |
/// | fmi2CompletedIntegratorStep, fmi2SetContinuousStates | continuous-time mode |
/// | fmi2Get{Real,Integer,Boolean,String}, fmi2GetDirectionalDerivative, fmi2GetEventIndicators, fmi2GetContinuousStates | initialization, event, continuous-time mode, terminated, error (footnote 7: values for debugging only) |
/// | fmi2GetDerivatives | event, continuous-time mode, terminated, error |
/// | fmi2GetNominalsOfContinuousStates | instantiated, event, continuous-time mode, terminated, error |
/// | fmi2SetReal | instantiated (1), initialization (2), event (3), continuous-time mode (4) |
/// | fmi2SetInteger, fmi2SetBoolean, fmi2SetString | instantiated (1), initialization (2), event mode (3) |
/// | the Co-Simulation functions (fmi2DoStep, fmi2CancelStep, fmi2Get*Status, fmi2SetRealInputDerivatives, fmi2GetRealOutputDerivatives) | nowhere: not part of Model Exchange |
///
/// The footnotes (1)–(4) on which variables may be set are [`standard_may_set_me`].
pub fn standard_allows_me(function: &str, phase: Phase) -> bool {
    use Phase::*;
    const EVERY: [Phase; 6] = Phase::MODEL_EXCHANGE;
    const READABLE: [Phase; 5] = [InitializationMode, EventMode, ContinuousTimeMode, Terminated, Error];
    let allowed: &[Phase] = match function {
        "fmi2GetTypesPlatform" | "fmi2GetVersion" | "fmi2Instantiate" => &EVERY,
        "fmi2SetDebugLogging"
        | "fmi2FreeInstance"
        | "fmi2Reset"
        | "fmi2GetFMUstate"
        | "fmi2SetFMUstate"
        | "fmi2FreeFMUstate"
        | "fmi2SerializedFMUstateSize"
        | "fmi2SerializeFMUstate"
        | "fmi2DeSerializeFMUstate" => &EVERY,
        "fmi2SetupExperiment" | "fmi2EnterInitializationMode" => &[Instantiated],
        "fmi2ExitInitializationMode" => &[InitializationMode],
        "fmi2Terminate" | "fmi2EnterEventMode" | "fmi2SetTime" => &[EventMode, ContinuousTimeMode],
        "fmi2NewDiscreteStates" | "fmi2EnterContinuousTimeMode" => &[EventMode],
        "fmi2CompletedIntegratorStep" | "fmi2SetContinuousStates" => &[ContinuousTimeMode],
        "fmi2GetReal"
        | "fmi2GetInteger"
        | "fmi2GetBoolean"
        | "fmi2GetString"
        | "fmi2GetDirectionalDerivative"
        | "fmi2GetEventIndicators"
        | "fmi2GetContinuousStates" => &READABLE,
        "fmi2GetDerivatives" => &[EventMode, ContinuousTimeMode, Terminated, Error],
        "fmi2GetNominalsOfContinuousStates" => &[Instantiated, EventMode, ContinuousTimeMode, Terminated, Error],
        "fmi2SetReal" => &[Instantiated, InitializationMode, EventMode, ContinuousTimeMode],
        "fmi2SetInteger" | "fmi2SetBoolean" | "fmi2SetString" => &[Instantiated, InitializationMode, EventMode],
        "fmi2DoStep"
        | "fmi2CancelStep"
        | "fmi2GetStatus"
        | "fmi2GetRealStatus"
        | "fmi2GetIntegerStatus"
        | "fmi2GetBooleanStatus"
        | "fmi2GetStringStatus"
        | "fmi2SetRealInputDerivatives"
        | "fmi2GetRealOutputDerivatives" => &[],
        other => panic!("{other} is not an FMI 2.0 function"),
    };
    allowed.contains(&phase)
}

/// Whether the ME table's footnotes allow setting `v` in `phase` (FMI 2.0.4 §3.2.3):
/// (1) instantiated: variability ≠ constant with initial = exact or approx (our parameters;
/// an input has no `initial`); (2) initialization mode: initial = exact, or causality = input;
/// (3) event mode: causality = input, or a tunable parameter; (4) continuous-time mode:
/// causality = input and variability = continuous.
pub fn standard_may_set_me(v: &ScalarVariable, phase: Phase) -> bool {
    let (input, parameter) = (v.causality == "input", v.causality == "parameter");
    let settable = match phase {
        Phase::Instantiated => parameter,
        Phase::InitializationMode => parameter || input,
        Phase::EventMode => input || (parameter && v.variability == "tunable"),
        Phase::ContinuousTimeMode => input && v.variability == "continuous",
        _ => false,
    };
    settable && standard_allows_me(if v.is_real() { "fmi2SetReal" } else { "fmi2SetInteger" }, phase)
}

/// (time, continuous states then outputs) after each step of an ME run.
pub type MeRows = Vec<(f64, Vec<f64>)>;

impl Instance {
    pub fn me(&self) -> &'static MeApi {
        self.fmu.me.as_ref().unwrap_or_else(|| panic!("{} exports no Model Exchange functions", self.fmu.model))
    }

    pub fn set_time(&self, t: f64) -> fmi2Status {
        unsafe { (self.me().fmi2SetTime)(self.c, t) }
    }

    pub fn set_states(&self, x: &[f64]) -> fmi2Status {
        unsafe { (self.me().fmi2SetContinuousStates)(self.c, x.as_ptr(), x.len()) }
    }

    fn vector(
        &self,
        f: unsafe extern "C" fn(fmi2Component, *mut fmi2Real, usize) -> fmi2Status,
        n: usize,
    ) -> Result<Vec<f64>, fmi2Status> {
        let mut v = vec![f64::NAN; n];
        match unsafe { f(self.c, v.as_mut_ptr(), n) } {
            fmi2OK => Ok(v),
            status => Err(status),
        }
    }

    pub fn states(&self) -> Result<Vec<f64>, fmi2Status> {
        self.vector(self.me().fmi2GetContinuousStates, self.fmu.nx)
    }

    pub fn derivatives(&self) -> Result<Vec<f64>, fmi2Status> {
        self.vector(self.me().fmi2GetDerivatives, self.fmu.nx)
    }

    pub fn nominals(&self) -> Result<Vec<f64>, fmi2Status> {
        self.vector(self.me().fmi2GetNominalsOfContinuousStates, self.fmu.nx)
    }

    pub fn event_indicators(&self) -> fmi2Status {
        unsafe { (self.me().fmi2GetEventIndicators)(self.c, std::ptr::null_mut(), 0) }
    }

    pub fn enter_event_mode(&self) -> fmi2Status {
        unsafe { (self.me().fmi2EnterEventMode)(self.c) }
    }

    pub fn new_discrete_states(&self) -> (fmi2Status, fmi2EventInfo) {
        let mut info = fmi2EventInfo { newDiscreteStatesNeeded: 7, terminateSimulation: 7, ..Default::default() };
        let status = unsafe { (self.me().fmi2NewDiscreteStates)(self.c, &mut info) };
        (status, info)
    }

    pub fn enter_continuous_time_mode(&self) -> fmi2Status {
        unsafe { (self.me().fmi2EnterContinuousTimeMode)(self.c) }
    }

    /// (status, enterEventMode, terminateSimulation).
    pub fn completed_integrator_step(&self) -> (fmi2Status, fmi2Boolean, fmi2Boolean) {
        let (mut enter, mut terminate) = (7, 7);
        let status = unsafe { (self.me().fmi2CompletedIntegratorStep)(self.c, fmi2True, &mut enter, &mut terminate) };
        (status, enter, terminate)
    }

    pub fn directional_derivative(
        &self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
    ) -> Result<Vec<f64>, fmi2Status> {
        assert_eq!(knowns.len(), seed.len());
        let mut out = vec![f64::NAN; unknowns.len()];
        let status = unsafe {
            (self.api().fmi2GetDirectionalDerivative)(
                self.c,
                unknowns.as_ptr(),
                unknowns.len(),
                knowns.as_ptr(),
                knowns.len(),
                seed.as_ptr(),
                out.as_mut_ptr(),
            )
        };
        match status {
            fmi2OK => Ok(out),
            s => Err(s),
        }
    }

    /// setupExperiment(start 0), enterInitializationMode, the given Real values,
    /// exitInitializationMode (into event mode), fmi2NewDiscreteStates, and
    /// fmi2EnterContinuousTimeMode: the standard's way into continuous-time mode.
    pub fn initialize_me(&self, values: &[(&str, f64)]) {
        self.ok(self.setup_experiment(None, 0.0, None), "fmi2SetupExperiment");
        self.ok(self.enter_initialization_mode(), "fmi2EnterInitializationMode");
        for &(name, value) in values {
            self.ok(self.set(name, value), &format!("fmi2SetReal({name} = {value})"));
        }
        self.ok(self.exit_initialization_mode(), "fmi2ExitInitializationMode");
        let (status, info) = self.new_discrete_states();
        self.ok(status, "fmi2NewDiscreteStates");
        assert_eq!((info.newDiscreteStatesNeeded, info.terminateSimulation), (fmi2False, fmi2False));
        self.ok(self.enter_continuous_time_mode(), "fmi2EnterContinuousTimeMode");
    }

    /// The FMU state now, serialized (fmi2GetFMUstate, fmi2SerializeFMUstate, fmi2FreeFMUstate).
    pub fn blob_now(&self) -> Vec<u8> {
        let mut state = self.get_state();
        let blob = self.serialize(state).expect("fmi2SerializeFMUstate");
        self.ok(self.free_state(&mut state), "fmi2FreeFMUstate");
        blob
    }

    /// The derivatives at (t, x): fmi2SetTime, fmi2SetContinuousStates, fmi2GetDerivatives.
    pub fn f(&self, t: f64, x: &[f64]) -> Vec<f64> {
        self.ok(self.set_time(t), "fmi2SetTime");
        self.ok(self.set_states(x), "fmi2SetContinuousStates");
        self.derivatives().unwrap_or_else(|s| panic!("fmi2GetDerivatives = {s}: {:?}", self.log.errors()))
    }

    /// `n` explicit fixed-step RK4 steps of size `h` in continuous-time mode from time `t0`
    /// and the FMU's current states, with [`Instance::drive`]`(k0 + k)` before step k (inputs
    /// held over the step), fmi2CompletedIntegratorStep after each; rows of (t, states, outputs).
    pub fn rk4(&self, t0: f64, h: f64, k0: usize, n: usize) -> MeRows {
        let mut x = self.states().expect("fmi2GetContinuousStates");
        let mut t = t0;
        let axpy = |x: &[f64], a: f64, d: &[f64]| x.iter().zip(d).map(|(x, d)| x + a * d).collect::<Vec<_>>();
        (k0..k0 + n)
            .map(|k| {
                self.drive(k);
                let k1 = self.f(t, &x);
                let k2 = self.f(t + h / 2.0, &axpy(&x, h / 2.0, &k1));
                let k3 = self.f(t + h / 2.0, &axpy(&x, h / 2.0, &k2));
                let k4 = self.f(t + h, &axpy(&x, h, &k3));
                x = (0..x.len()).map(|i| x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])).collect();
                t = t0 + (k + 1 - k0) as f64 * h;
                self.ok(self.set_time(t), "fmi2SetTime");
                self.ok(self.set_states(&x), "fmi2SetContinuousStates");
                let (status, enter, terminate) = self.completed_integrator_step();
                self.ok(status, "fmi2CompletedIntegratorStep");
                assert_eq!((enter, terminate), (fmi2False, fmi2False), "no events, no termination");
                (t, [x.clone(), self.outputs()].concat())
            })
            .collect()
    }
}

/// One Model Exchange life of an instance with everything that allocates: fmi2Instantiate
/// (counting memory callbacks), initialization with the inputs set, event mode, continuous-time
/// mode with a few explicit Euler steps over fmi2SetTime / fmi2SetContinuousStates /
/// fmi2GetDerivatives, a directional derivative, an FMU state taken, serialized, deserialized
/// and set, both freed, an error message, event mode again, reset, terminate, free.
pub fn leak_cycle_me(fmu: &'static Fmu, k: usize) {
    let inst = fmu.instantiate_me_counting(&format!("ME cycle {k}"));
    if k % 10 == 0 {
        inst.ok(inst.set_debug_logging(true, &[]), "fmi2SetDebugLogging");
    }
    inst.ok(inst.setup_experiment(Some(1e-8), 0.0, None), "fmi2SetupExperiment");
    inst.ok(inst.enter_initialization_mode(), "fmi2EnterInitializationMode");
    inst.drive(k);
    inst.ok(inst.exit_initialization_mode(), "fmi2ExitInitializationMode");
    inst.ok(inst.new_discrete_states().0, "fmi2NewDiscreteStates");
    inst.ok(inst.enter_continuous_time_mode(), "fmi2EnterContinuousTimeMode");
    let h = fmu.step_size;
    let mut x = inst.states().expect("fmi2GetContinuousStates");
    for j in 0..3 {
        let dx = inst.f(j as f64 * h, &x);
        x = x.iter().zip(&dx).map(|(x, d)| x + h * d).collect();
    }
    inst.ok(inst.set_states(&x), "fmi2SetContinuousStates");
    inst.ok(inst.completed_integrator_step().0, "fmi2CompletedIntegratorStep");
    assert!(inst.outputs().iter().all(|y| y.is_finite()));
    inst.nominals().expect("fmi2GetNominalsOfContinuousStates");
    let input = fmu.roles().input.vr;
    inst.directional_derivative(&fmu.outputs(), &[input], &[1.0]).expect("fmi2GetDirectionalDerivative");
    let mut state = inst.get_state();
    let blob = inst.serialize(state).expect("fmi2SerializeFMUstate");
    let (status, mut copy) = inst.deserialize(&blob);
    inst.ok(status, "fmi2DeSerializeFMUstate");
    inst.ok(inst.set_state(copy), "fmi2SetFMUstate");
    inst.ok(inst.free_state(&mut state), "fmi2FreeFMUstate");
    inst.ok(inst.free_state(&mut copy), "fmi2FreeFMUstate");
    inst.ok(inst.enter_event_mode(), "fmi2EnterEventMode");
    assert_eq!(inst.set_states(&x), fmi2Error, "fmi2SetContinuousStates in event mode");
    inst.ok(inst.reset(), "fmi2Reset");
    inst.ok(inst.setup_experiment(None, 0.0, None), "fmi2SetupExperiment");
    inst.ok(inst.enter_initialization_mode(), "fmi2EnterInitializationMode");
    inst.ok(inst.exit_initialization_mode(), "fmi2ExitInitializationMode");
    inst.ok(inst.terminate(), "fmi2Terminate");
    inst.free();
}
