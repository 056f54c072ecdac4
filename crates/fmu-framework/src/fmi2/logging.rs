//! FMI 2.0 logging: the variadic, printf-style fmi2CallbackLogger.

use std::ffi::{CStr, CString};

use super::ffi::{
    fmi2CallbackLogger, fmi2ComponentEnvironment, fmi2Error, fmi2OK, fmi2Status, fmi2String, fmi2Warning,
};
use crate::logging::{Category, Sink};

fn status(category: Category) -> fmi2Status {
    match category {
        Category::Error => fmi2Error,
        Category::Warning => fmi2Warning,
        Category::Calls => fmi2OK,
    }
}

/// The importer's fmi2CallbackLogger with the componentEnvironment and the instance name
/// copied at fmi2Instantiate.
pub struct Fmi2Sink {
    callback: unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...),
    /// The componentEnvironment, kept as an address (passed back, never dereferenced).
    environment: usize,
    instance_name: CString,
}

impl Fmi2Sink {
    /// None if the importer gave no callback: then nothing is logged.
    pub fn new(
        callback: fmi2CallbackLogger,
        environment: fmi2ComponentEnvironment,
        instance_name: &CStr,
    ) -> Option<Self> {
        Some(Fmi2Sink {
            callback: callback?,
            environment: environment as usize,
            instance_name: instance_name.to_owned(),
        })
    }
}

impl Sink for Fmi2Sink {
    fn emit(&self, category: Category, message: &str) {
        let text = printf_safe(message);
        let environment = self.environment as fmi2ComponentEnvironment;
        // SAFETY: `callback` is the logger the importer gave to fmi2Instantiate, called with the
        // signature of fmi2CallbackLogger; the environment is passed back untouched; the three
        // strings are NUL-terminated and owned by us until the call returns; the message has no
        // unescaped '%', so a printf-style logger reads no variadic argument.
        unsafe {
            (self.callback)(
                environment,
                self.instance_name.as_ptr(),
                status(category),
                category.name().as_ptr(),
                text.as_ptr(),
            )
        };
    }
}

/// The message is the logger's printf format: '%' is doubled, and NUL (which C strings cannot
/// hold) is dropped.
fn printf_safe(message: &str) -> CString {
    let escaped: String =
        message.chars().filter(|&c| c != '\0').flat_map(|c| (c == '%').then_some('%').into_iter().chain([c])).collect();
    CString::new(escaped).expect("NUL was removed")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_are_safe_printf_formats() {
        assert_eq!(printf_safe("100% of %s\0!").as_bytes(), b"100%% of %%s!");
    }
}
