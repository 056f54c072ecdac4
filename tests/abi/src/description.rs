//! The parts of a model description the tests need, read with quick-xml.

use std::collections::HashMap;

use quick_xml::events::{BytesStart, Event};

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

/// What [`parse_description`] reads from a model description.
pub struct Description {
    pub guid: String,
    pub variables: Vec<ScalarVariable>,
    pub log_categories: Vec<String>,
    pub step_size: f64,
}

pub fn parse_description(xml: &str) -> Description {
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
