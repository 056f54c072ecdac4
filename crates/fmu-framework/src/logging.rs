//! Messages to the importer's logger: the categories, the debug-logging switches and the
//! number format, common to every FMI version. How a message reaches the importer (FMI 2.0's
//! variadic printf-style callback, FMI 3.0's logMessage) is the version's [`Sink`].

use std::ffi::CStr;
use std::sync::Arc;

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

    fn bit(self) -> u32 {
        1 << (self as u32)
    }
}

/// The importer's callback as a version calls it, with what it copied at instantiation
/// (environment, instance name). Shared with the registry of live instances, which reports
/// through it about pointers that are no instance.
pub trait Sink: Send + Sync {
    /// Hands one message to the importer.
    fn emit(&self, category: Category, message: &str);
}

/// The importer's logger of one instance; no sink if the importer gave no callback.
pub struct Logger {
    sink: Option<Arc<dyn Sink>>,
    logging_on: bool,
    enabled: u32,
}

impl Logger {
    pub fn new(sink: Option<Arc<dyn Sink>>, logging_on: bool) -> Self {
        let all = Category::ALL.iter().fold(0, |m, c| m | c.bit());
        Logger { sink, logging_on, enabled: all }
    }

    /// fmi2SetDebugLogging / fmi3SetDebugLogging: on with no categories enables all of them, on with categories only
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
        self.sink.is_some() && self.enabled_for(category)
    }

    fn enabled_for(&self, category: Category) -> bool {
        category == Category::Error || (self.logging_on && self.enabled & category.bit() != 0)
    }

    pub fn log(&self, category: Category, message: &str) {
        if !self.enabled_for(category) {
            return;
        }
        if let Some(sink) = &self.sink {
            sink.emit(category, message);
        }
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

#[cfg(test)]
mod tests {
    use super::*;

    fn logger(on: bool) -> Logger {
        Logger::new(None, on)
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
    fn unknown_category_is_refused_and_changes_nothing() {
        let mut l = logger(true);
        let e = l.set_debug_logging(false, &[c"logCalls", c"logEverything"]).unwrap_err();
        assert!(e.contains("logEverything") && e.contains("logStatusError"), "{e}");
        assert!(l.enabled_for(Category::Calls));
    }
}
