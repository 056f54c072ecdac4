//! What every edition's model description shares: the XML writer, the number format, the
//! names of causality and variability, the units and types a table uses, the fingerprint of a
//! description and the drift check of the committed copies.

use quick_xml::events::{BytesEnd, BytesStart, Event};
use quick_xml::Writer;

use crate::variables::{Access, Causality, EnumType, Quantity, Unit, Variability, Variable};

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
