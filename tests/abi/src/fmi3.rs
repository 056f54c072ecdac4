//! The FMI 3.0 importer side of the ABI tests: a built FMU library called through the bindings
//! bindgen generated from the standard's FMI 3.0 headers (`fmi_sys::fmi3::Fmi3Binding`), so that
//! every call is typed as the header types it; a logMessage callback that records what an
//! instance logs; the variables of the FMI 3.0 description the library exports.

use std::ffi::{c_char, c_void, CStr, CString};
use std::path::Path;
use std::sync::Mutex;

pub use fmi_sys::fmi3 as sys;
use quick_xml::events::Event;

pub const OK: sys::fmi3Status = sys::fmi3Status_fmi3OK;
pub const ERROR: sys::fmi3Status = sys::fmi3Status_fmi3Error;

/// One variable of the FMI 3.0 description.
#[derive(Clone, Debug)]
pub struct Variable {
    pub name: String,
    pub vr: u32,
    pub causality: String,
    pub variability: String,
    /// `Float64` or `Enumeration`.
    pub kind: String,
    pub start: Option<String>,
    /// The value references of its ModelStructure dependencies (outputs, derivatives).
    pub dependencies: Vec<u32>,
}

/// A loaded FMI 3.0 edition: the header-typed functions and the description.
pub struct Fmu3 {
    pub model: String,
    pub lib: sys::Fmi3Binding,
    pub xml: String,
    pub token: CString,
    pub variables: Vec<Variable>,
    pub model_exchange: bool,
    /// Number of continuous states (ContinuousStateDerivative entries).
    pub nx: usize,
}

fn attributes(e: &quick_xml::events::BytesStart<'_>) -> Vec<(String, String)> {
    e.attributes()
        .filter_map(Result::ok)
        .map(|a| {
            let key = a.key.into_inner().to_owned();
            let value =
                a.normalized_value(quick_xml::XmlVersion::Implicit1_0).map(|v| v.into_owned()).unwrap_or_default();
            (key, value)
        })
        .collect()
}

fn parse(xml: &str) -> (String, Vec<Variable>, bool, usize) {
    let mut reader = quick_xml::Reader::from_str(xml);
    let (mut token, mut variables, mut me, mut nx, mut in_variables) = (String::new(), Vec::new(), false, 0, false);
    let mut structure: Vec<(u32, Vec<u32>)> = Vec::new();
    loop {
        match reader.read_event().expect("well-formed XML") {
            Event::Start(e) | Event::Empty(e) => {
                let name = e.name().into_inner().to_owned();
                let a = attributes(&e);
                let get = |k: &str| a.iter().find(|(n, _)| n == k).map(|(_, v)| v.clone());
                match name.as_str() {
                    "fmiModelDescription" => token = get("instantiationToken").expect("instantiationToken"),
                    "ModelExchange" => me = true,
                    "ModelVariables" => in_variables = true,
                    "Float64" | "Enumeration" if in_variables => variables.push(Variable {
                        name: get("name").expect("name"),
                        vr: get("valueReference").expect("valueReference").parse().expect("vr"),
                        causality: get("causality").unwrap_or_else(|| "local".into()),
                        variability: get("variability").unwrap_or_else(|| "continuous".into()),
                        kind: name.clone(),
                        start: get("start"),
                        dependencies: Vec::new(),
                    }),
                    "Output" | "ContinuousStateDerivative" => {
                        nx += usize::from(name == "ContinuousStateDerivative");
                        let vr = get("valueReference").expect("valueReference").parse().expect("vr");
                        let deps = get("dependencies").unwrap_or_default();
                        structure.push((vr, deps.split_whitespace().map(|d| d.parse().expect("vr")).collect()));
                    }
                    _ => {}
                }
            }
            Event::End(e) if e.name().into_inner() == "ModelVariables" => in_variables = false,
            Event::Eof => break,
            _ => {}
        }
    }
    for (vr, deps) in structure {
        if let Some(v) = variables.iter_mut().find(|v| v.vr == vr) {
            v.dependencies = deps;
        }
    }
    (token, variables, me, nx)
}

impl Fmu3 {
    /// Loads the library at `path` (built by the caller) for the FMI 3.0 edition of `model`.
    pub fn open(model: &str, path: &Path) -> Fmu3 {
        // SAFETY: an FMU library has no initialisers with preconditions; the handles stay
        // valid while `Fmu3` lives (the binding owns one; the description is copied out).
        let (lib, xml) = unsafe {
            let lib = sys::Fmi3Binding::new(path).unwrap_or_else(|e| panic!("loading {}: {e}", path.display()));
            let other = libloading::Library::new(path).expect("loaded above");
            let describe = other
                .get::<unsafe extern "C" fn() -> *const c_char>(b"fmu_framework_model_description3\0")
                .expect("fmu_framework_model_description3 is exported");
            let text = describe();
            assert!(!text.is_null(), "fmu_framework_model_description3 returned NULL");
            (lib, CStr::from_ptr(text).to_str().expect("UTF-8").to_owned())
        };
        let (token, variables, model_exchange, nx) = parse(&xml);
        Fmu3 {
            model: model.into(),
            lib,
            xml,
            token: CString::new(token).expect("token"),
            variables,
            model_exchange,
            nx,
        }
    }

    pub fn with(&self, causality: &str, kind: &str) -> Vec<&Variable> {
        self.variables.iter().filter(|v| v.causality == causality && v.kind == kind).collect()
    }

    pub fn vr(&self, name: &str) -> u32 {
        self.variables.iter().find(|v| v.name == name).unwrap_or_else(|| panic!("no variable {name}")).vr
    }
}

/// What one instance logged: (status, category, message).
#[derive(Default)]
pub struct Log {
    pub messages: Mutex<Vec<(sys::fmi3Status, String, String)>>,
}

impl Log {
    pub fn texts(&self) -> Vec<String> {
        self.messages.lock().unwrap().iter().map(|(_, _, m)| m.clone()).collect()
    }

    pub fn clear(&self) {
        self.messages.lock().unwrap().clear();
    }
}

/// The logMessage callback: `environment` is the instance's [`Log`].
///
/// # Safety
/// Called by the FMU with the environment given at instantiation and NUL-terminated strings.
pub unsafe extern "C" fn log_message(
    environment: sys::fmi3InstanceEnvironment,
    status: sys::fmi3Status,
    category: sys::fmi3String,
    message: sys::fmi3String,
) {
    let text = |s: *const c_char| {
        if s.is_null() {
            String::from("(null)")
        } else {
            // SAFETY: NUL-terminated by the callback's contract.
            unsafe { CStr::from_ptr(s) }.to_string_lossy().into_owned()
        }
    };
    // SAFETY: every instance this harness makes passes a `Log` that outlives it.
    let log = unsafe { &*(environment as *const Log) };
    log.messages.lock().unwrap().push((status, text(category), text(message)));
}

/// An instance of either interface, freed on drop (unless already freed).
pub struct Instance<'a> {
    pub fmu: &'a Fmu3,
    pub c: sys::fmi3Instance,
    pub log: Box<Log>,
}

impl<'a> Instance<'a> {
    fn env(log: &Log) -> *mut c_void {
        std::ptr::from_ref(log).cast_mut().cast()
    }

    pub fn co_simulation(fmu: &'a Fmu3) -> Instance<'a> {
        let log = Box::<Log>::default();
        // SAFETY: header-typed call; the strings are NUL-terminated, the Log outlives the instance.
        let c = unsafe {
            fmu.lib.fmi3InstantiateCoSimulation(
                c"matrix".as_ptr(),
                fmu.token.as_ptr(),
                std::ptr::null(),
                false,
                false,
                false,
                false,
                std::ptr::null(),
                0,
                Self::env(&log),
                Some(log_message),
                None,
            )
        };
        assert!(!c.is_null(), "fmi3InstantiateCoSimulation of {}: {:?}", fmu.model, log.texts());
        Instance { fmu, c, log }
    }

    pub fn model_exchange(fmu: &'a Fmu3) -> Instance<'a> {
        let log = Box::<Log>::default();
        // SAFETY: as above.
        let c = unsafe {
            fmu.lib.fmi3InstantiateModelExchange(
                c"matrix".as_ptr(),
                fmu.token.as_ptr(),
                std::ptr::null(),
                false,
                false,
                Self::env(&log),
                Some(log_message),
            )
        };
        assert!(!c.is_null(), "fmi3InstantiateModelExchange of {}: {:?}", fmu.model, log.texts());
        Instance { fmu, c, log }
    }

    pub fn enter_initialization_mode(&self) -> sys::fmi3Status {
        // SAFETY: header-typed call on a live instance.
        unsafe { self.fmu.lib.fmi3EnterInitializationMode(self.c, false, 0.0, 0.0, false, 0.0) }
    }

    /// The serialized FMU state (through fmi3GetFMUState, legal in every state).
    pub fn blob(&self) -> Vec<u8> {
        let lib = &self.fmu.lib;
        let mut state: sys::fmi3FMUState = std::ptr::null_mut();
        let mut size = 0usize;
        // SAFETY: header-typed calls on a live instance with valid out pointers.
        unsafe {
            assert_eq!(lib.fmi3GetFMUState(self.c, &mut state), OK, "{:?}", self.log.texts());
            assert_eq!(lib.fmi3SerializedFMUStateSize(self.c, state, &mut size), OK, "{:?}", self.log.texts());
            let mut bytes = vec![0u8; size];
            assert_eq!(lib.fmi3SerializeFMUState(self.c, state, bytes.as_mut_ptr(), size), OK);
            assert_eq!(lib.fmi3FreeFMUState(self.c, &mut state), OK);
            bytes
        }
    }

    /// Where the phase code sits in a blob (format of `fmu_framework::state_blob`).
    pub fn phase_offset(&self) -> usize {
        8 + 2 + 2 + self.fmu.token.as_bytes().len()
    }

    pub fn phase_code(&self) -> u8 {
        self.blob()[self.phase_offset()]
    }

    /// Frees the instance now (the drop then does nothing).
    pub fn free(&mut self) {
        if !self.c.is_null() {
            // SAFETY: a live instance, not used after.
            unsafe { self.fmu.lib.fmi3FreeInstance(self.c) };
            self.c = std::ptr::null_mut();
        }
    }
}

impl Drop for Instance<'_> {
    fn drop(&mut self) {
        self.free();
    }
}
