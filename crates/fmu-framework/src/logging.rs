//! Messages to the importer's logger callback.

use std::ffi::{c_char, CStr, CString};

use crate::ffi::{fmi2CallbackLogger, fmi2ComponentEnvironment, fmi2Error, fmi2OK, fmi2Status, fmi2Warning};

/// The log categories an FMU built on this framework declares (`LogCategories`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Category {
    Error = 0,
    Warning = 1,
    Calls = 2,
}

impl Category {
    pub const ALL: [Category; 3] = [Category::Error, Category::Warning, Category::Calls];

    /// The standard's name for "every category" (FMI 2.0 §2.2.4), declared beside ours.
    pub const LOG_ALL: &'static CStr = c"logAll";

    pub fn name(self) -> &'static CStr {
        match self {
            Category::Error => c"logStatusError",
            Category::Warning => c"logStatusWarning",
            Category::Calls => c"logCalls",
        }
    }

    pub fn description(self) -> &'static str {
        match self {
            Category::Error => "Errors: misuse of the FMI API, invalid values, failed steps (always logged)",
            Category::Warning => "Warnings",
            Category::Calls => "Every FMI function call with its scalar arguments",
        }
    }

    fn status(self) -> fmi2Status {
        match self {
            Category::Error => fmi2Error,
            Category::Warning => fmi2Warning,
            Category::Calls => fmi2OK,
        }
    }

    fn bit(self) -> u32 {
        1 << (self as u32)
    }
}

/// The importer's logger, with the instance name copied at fmi2Instantiate.
pub struct Logger {
    callback: fmi2CallbackLogger,
    environment: fmi2ComponentEnvironment,
    instance_name: CString,
    logging_on: bool,
    enabled: u32,
}

impl Logger {
    pub fn new(
        callback: fmi2CallbackLogger,
        environment: fmi2ComponentEnvironment,
        instance_name: CString,
        logging_on: bool,
    ) -> Self {
        let all = Category::ALL.iter().fold(0, |m, c| m | c.bit());
        Logger { callback, environment, instance_name, logging_on, enabled: all }
    }

    pub fn instance_name(&self) -> &str {
        self.instance_name.to_str().unwrap_or("?")
    }

    /// fmi2SetDebugLogging: on with no categories enables all of them, on with categories only
    /// those; unknown names are rejected before anything changes.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&CStr]) -> Result<(), String> {
        let all = Category::ALL.iter().fold(0, |m, c| m | c.bit());
        let mut mask = 0;
        for name in categories {
            match Category::ALL.iter().find(|c| c.name() == *name) {
                Some(c) => mask |= c.bit(),
                None if *name == Category::LOG_ALL => mask = all,
                None => {
                    return Err(format!(
                        "unknown log category \"{}\"; declared: {}, logAll",
                        name.to_string_lossy(),
                        Category::ALL.map(|c| c.name().to_string_lossy().into_owned()).join(", ")
                    ))
                }
            }
        }
        // FMI 2.0 §2.1.5: loggingOn switches debug logging; with categories, only those log.
        self.logging_on = on;
        if on {
            self.enabled = if categories.is_empty() { all } else { mask };
        }
        Ok(())
    }

    /// Whether a message of this category would reach the importer (errors always do).
    pub fn wants(&self, category: Category) -> bool {
        self.callback.is_some() && self.enabled_for(category)
    }

    fn enabled_for(&self, category: Category) -> bool {
        category == Category::Error || (self.logging_on && self.enabled & category.bit() != 0)
    }

    pub fn log(&self, category: Category, message: &str) {
        if !self.wants(category) {
            return;
        }
        let Some(callback) = self.callback else { return };
        let text = printf_safe(message);
        let name: *const c_char = self.instance_name.as_ptr();
        // SAFETY: `callback` is the logger the importer gave to fmi2Instantiate, called with the
        // signature of fmi2CallbackLogger; the environment is passed back untouched; the three
        // strings are NUL-terminated and owned by us until the call returns; the message has no
        // unescaped '%', so a printf-style logger reads no variadic argument.
        unsafe { callback(self.environment, name, category.status(), category.name().as_ptr(), text.as_ptr()) };
    }
}

/// A number as messages print it: plain decimals for everyday magnitudes, scientific notation
/// (shortest round-trip digits) for the others, so that 1e300 is "1e300" and not 301 digits.
#[derive(Clone, Copy, Debug)]
pub struct Num(pub f64);

impl std::fmt::Display for Num {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let x = self.0;
        if x == 0.0 || !x.is_finite() || (1e-4..1e15).contains(&x.abs()) {
            write!(f, "{x}")
        } else {
            write!(f, "{x:e}")
        }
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

    fn logger(on: bool) -> Logger {
        Logger::new(None, std::ptr::null_mut(), c"test".to_owned(), on)
    }

    #[test]
    fn errors_are_always_enabled_debug_categories_follow_set_debug_logging() {
        let mut l = logger(false);
        assert!(l.enabled_for(Category::Error) && !l.enabled_for(Category::Calls));
        l.set_debug_logging(true, &[]).unwrap();
        assert!(l.enabled_for(Category::Calls) && l.enabled_for(Category::Warning));
        l.set_debug_logging(true, &[c"logCalls"]).unwrap();
        assert!(l.enabled_for(Category::Calls) && !l.enabled_for(Category::Warning), "only the listed ones");
        l.set_debug_logging(true, &[c"logAll"]).unwrap();
        assert!(l.enabled_for(Category::Calls) && l.enabled_for(Category::Warning), "logAll is every category");
        l.set_debug_logging(false, &[]).unwrap();
        assert!(!l.enabled_for(Category::Calls) && l.enabled_for(Category::Error));
    }

    #[test]
    fn numbers_print_short() {
        let shown = |x: f64| Num(x).to_string();
        assert_eq!(shown(1e300), "1e300");
        assert_eq!(shown(-4e240), "-4e240");
        assert_eq!(shown(f64::MAX), "1.7976931348623157e308");
        assert_eq!(shown(5e-324), "5e-324");
        assert_eq!(shown(1.5e-7), "1.5e-7");
        assert_eq!(shown(0.001), "0.001");
        assert_eq!(shown(-0.5), "-0.5");
        assert_eq!(shown(10.658), "10.658");
        assert_eq!(shown(0.0), "0");
        assert_eq!(shown(f64::INFINITY), "inf");
        assert_eq!(shown(f64::NAN), "NaN");
        for x in [1e300, 1.5e-7, 0.1, 123456.789, f64::MIN_POSITIVE] {
            assert_eq!(shown(x).parse::<f64>().unwrap(), x, "round trip");
        }
    }

    #[test]
    fn messages_are_safe_printf_formats() {
        assert_eq!(printf_safe("100% of %s\0!").as_bytes(), b"100%% of %%s!");
    }

    #[test]
    fn unknown_category_is_refused_and_changes_nothing() {
        let mut l = logger(true);
        let e = l.set_debug_logging(false, &[c"logCalls", c"logEverything"]).unwrap_err();
        assert!(e.contains("logEverything") && e.contains("logStatusError"), "{e}");
        assert!(l.enabled_for(Category::Calls));
    }
}
