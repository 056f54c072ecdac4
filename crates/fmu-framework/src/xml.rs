//! What every edition's model description shares: the XML writer, the number format, the
//! names of causality and variability, the units and types a table uses, the fingerprint of a
//! description and the drift check of the committed copies.

use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, Event};
use quick_xml::Writer;

use crate::logging::Category;
use crate::model::DefaultExperiment;
use crate::variables::{Access, Causality, EnumType, Initial, Quantity, Unit, Variability, Variable};

/// The generationTool attribute.
pub const GENERATION_TOOL: &str = concat!("fmu-framework ", env!("CARGO_PKG_VERSION"), " (Rust)");

/// A float as xs:double: the shortest text that reads back to the same value.
pub fn num(x: f64) -> String {
    format!("{x:?}")
}

pub fn causality(c: Causality) -> &'static str {
    match c {
        Causality::Parameter => "parameter",
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Local => "local",
    }
}

pub fn variability(v: Variability) -> &'static str {
    match v {
        Variability::Fixed => "fixed",
        Variability::Tunable => "tunable",
        Variability::Continuous => "continuous",
    }
}

pub struct Xml {
    pub w: Writer<Vec<u8>>,
}

impl Xml {
    /// A document with its XML declaration, indented by two spaces.
    pub fn document() -> Xml {
        let mut x = Xml { w: Writer::new_with_indent(Vec::new(), b' ', 2) };
        x.w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None))).expect("Vec");
        x
    }

    /// The text, with a final newline.
    pub fn finish(self) -> String {
        let mut text = String::from_utf8(self.w.into_inner()).expect("quick-xml writes UTF-8");
        text.push('\n');
        text
    }

    /// `UnitDefinitions`: the same element in FMI 2.0 and 3.0.
    pub fn unit_definitions(&mut self, units: &[&Unit]) {
        let x = self;
        x.open("UnitDefinitions", &[]);
        for u in units {
            x.open("Unit", &[("name", u.name)]);
            let exps = [("kg", u.kg), ("m", u.m), ("s", u.s), ("rad", u.rad)];
            let texts: Vec<(&str, String)> =
                exps.iter().filter(|(_, e)| *e != 0).map(|(n, e)| (*n, e.to_string())).collect();
            let attrs: Vec<(&str, &str)> = texts.iter().map(|(n, e)| (*n, e.as_str())).collect();
            x.empty("BaseUnit", &attrs);
            for (name, factor) in u.display {
                x.empty("DisplayUnit", &[("name", name), ("factor", &num(*factor))]);
            }
            x.close("Unit");
        }
        x.close("UnitDefinitions");
    }

    /// `LogCategories`: the framework's categories and logAll.
    pub fn log_categories(&mut self) {
        let x = self;
        x.open("LogCategories", &[]);
        for c in Category::ALL {
            x.empty("Category", &[("name", &c.name().to_string_lossy()), ("description", c.description())]);
        }
        x.empty(
            "Category",
            &[("name", &Category::LOG_ALL.to_string_lossy()), ("description", "All of the categories above")],
        );
        x.close("LogCategories");
    }

    pub fn default_experiment(&mut self, d: &DefaultExperiment) {
        let x = self;
        x.empty(
            "DefaultExperiment",
            &[
                ("startTime", &num(d.start_time)),
                ("stopTime", &num(d.stop_time)),
                ("tolerance", &num(d.tolerance)),
                ("stepSize", &num(d.step_size)),
            ],
        );
    }

    pub fn open(&mut self, name: &str, attrs: &[(&str, &str)]) {
        let e = BytesStart::new(name).with_attributes(attrs.iter().copied());
        self.w.write_event(Event::Start(e)).expect("writing to a Vec cannot fail");
    }
    pub fn empty(&mut self, name: &str, attrs: &[(&str, &str)]) {
        let e = BytesStart::new(name).with_attributes(attrs.iter().copied());
        self.w.write_event(Event::Empty(e)).expect("writing to a Vec cannot fail");
    }
    pub fn close(&mut self, name: &str) {
        self.w.write_event(Event::End(BytesEnd::new(name))).expect("writing to a Vec cannot fail");
    }
}

/// The attributes every variable's element starts with, alike in FMI 2 `<ScalarVariable>` and
/// FMI 3 `<Float64>`/`<Enumeration>`: name, value reference (`vr`, its decimal text),
/// description, causality, variability and, where the table gives one, initial.
pub fn variable_attributes<'a, M>(v: &'a Variable<M>, vr: &'a str) -> Vec<(&'a str, &'a str)> {
    let mut a = vec![
        ("name", v.name),
        ("valueReference", vr),
        ("description", v.description),
        ("causality", causality(v.causality)),
        ("variability", variability(v.variability)),
    ];
    match v.initial() {
        Some(Initial::Exact) => a.push(("initial", "exact")),
        Some(Initial::Calculated) => a.push(("initial", "calculated")),
        None => {}
    }
    a
}

/// Appends the attributes of a real variable's element (FMI 2 `<Real>`, FMI 3 `<Float64>`),
/// which both editions name and order alike: each only when it is given.
pub fn real_attributes<'a>(
    a: &mut Vec<(&'a str, &'a str)>,
    quantity: Option<&'static Quantity>,
    start: Option<&'a str>,
    min: Option<&'a str>,
    max: Option<&'a str>,
    derivative: Option<&'a str>,
) {
    if let Some(q) = quantity {
        a.push(("declaredType", q.name));
        a.push(("unit", q.unit.name));
    }
    for (name, value) in [("start", start), ("min", min), ("max", max), ("derivative", derivative)] {
        if let Some(value) = value {
            a.push((name, value));
        }
    }
}

/// The units and types a table uses, each once, in order of first use.
pub fn used<M>(table: &[Variable<M>]) -> (Vec<&'static Unit>, Vec<&'static Quantity>, Vec<&'static EnumType>) {
    let (mut units, mut quantities, mut enums) = (Vec::new(), Vec::<&'static Quantity>::new(), Vec::new());
    for v in table {
        match &v.access {
            Access::Real { quantity: Some(q), .. } => {
                if !quantities.iter().any(|x| x.name == q.name) {
                    quantities.push(q);
                }
                if !units.iter().any(|u: &&Unit| u.name == q.unit.name) {
                    units.push(q.unit);
                }
            }
            Access::Real { quantity: None, .. } => {}
            Access::Enumeration { ty, .. } => {
                if !enums.iter().any(|e: &&EnumType| e.name == ty.name) {
                    enums.push(ty);
                }
            }
        }
    }
    (units, quantities, enums)
}

/// The GUID / instantiation token of a description rendered with an empty token: its
/// FNV-1a-128 as `{8-4-4-4-12}` hex digits, so any change of a variable, unit, type, default or
/// capability gives a new token.
pub fn fingerprint(description: &str) -> String {
    let hex = format!("{:032x}", fnv1a_128(description.as_bytes()));
    format!("{{{}-{}-{}-{}-{}}}", &hex[0..8], &hex[8..12], &hex[12..16], &hex[16..20], &hex[20..32])
}

/// FNV-1a, 128 bit: a stable fingerprint of the canonical description (not a security hash).
pub fn fnv1a_128(bytes: &[u8]) -> u128 {
    const OFFSET: u128 = 0x6c62272e07bb014262b821756295c58d;
    const PRIME: u128 = 0x0000000001000000000000000000013B;
    bytes.iter().fold(OFFSET, |h, &b| (h ^ b as u128).wrapping_mul(PRIME))
}

/// For each FMU crate's unit test: whether the committed description `file` in the crate's
/// directory `crate_dir` is `generated`. With `UPDATE_MODEL_DESCRIPTIONS` set in the
/// environment, it writes the file first.
pub fn check_committed_file(crate_dir: &str, file: &str, generated: &str) -> Result<(), String> {
    let path = std::path::Path::new(crate_dir).join(file);
    if std::env::var_os("UPDATE_MODEL_DESCRIPTIONS").is_some() {
        std::fs::write(&path, generated).map_err(|e| format!("{}: {e}", path.display()))?;
    }
    match std::fs::read_to_string(&path) {
        Ok(committed) if committed == generated => Ok(()),
        _ => Err(format!("{} is out of date: run UPDATE_MODEL_DESCRIPTIONS=1 cargo test", path.display())),
    }
}
