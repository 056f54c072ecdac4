//! FMI 3.0 logging: the logMessage callback, not variadic, with the instanceEnvironment
//! passed back (FMI 3.0.2, section 2.3.1).

use std::ffi::CString;

use super::ffi::{
    fmi3Error, fmi3InstanceEnvironment, fmi3LogMessageCallback, fmi3OK, fmi3Status, fmi3String, fmi3Warning,
};
use crate::logging::{Category, Sink};

fn status(category: Category) -> fmi3Status {
    match category {
        Category::Error => fmi3Error,
        Category::Warning => fmi3Warning,
        Category::Calls => fmi3OK,
    }
}

/// The importer's logMessage with the instanceEnvironment given at instantiation.
pub struct Fmi3Sink {
    callback: unsafe extern "C" fn(fmi3InstanceEnvironment, fmi3Status, fmi3String, fmi3String),
    /// The instanceEnvironment, kept as an address (passed back, never dereferenced).
    environment: usize,
}

impl Fmi3Sink {
    /// None if the importer gave no callback: then nothing is logged.
    pub fn new(callback: fmi3LogMessageCallback, environment: fmi3InstanceEnvironment) -> Option<Self> {
        Some(Fmi3Sink { callback: callback?, environment: environment as usize })
    }
}

impl Sink for Fmi3Sink {
    fn emit(&self, category: Category, message: &str) {
        // Plain text, not a format: only NUL, which a C string cannot hold, is dropped.
        let text = CString::new(message.replace('\0', "")).expect("NUL was removed");
        // SAFETY: `callback` is the logMessage the importer gave to fmi3Instantiate*, called with
        // its signature; the environment is passed back untouched; both strings are
        // NUL-terminated and owned by us until the call returns.
        unsafe {
            (self.callback)(
                self.environment as fmi3InstanceEnvironment,
                status(category),
                category.name().as_ptr(),
                text.as_ptr(),
            )
        };
    }
}
