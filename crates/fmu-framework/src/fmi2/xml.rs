//! The FMI 2.0 modelDescription.xml, generated from the model's variable table.

use quick_xml::events::Event;

use crate::model::Model;
use crate::variables::{check_table, Access, Causality, Initial, Variable};
pub use crate::xml::GENERATION_TOOL;
use crate::xml::{check_committed_file, fingerprint, num, real_attributes, used, variable_attributes, Xml};

fn render<M: Model>(guid: &str) -> String {
    let table = M::variables();
    let mut x = Xml::document();
    let caps = M::CAPABILITIES;
    let mut root = vec![
        ("fmiVersion", "2.0"),
        ("modelName", M::NAME),
        ("guid", guid),
        ("description", M::DESCRIPTION),
        ("generationTool", GENERATION_TOOL),
        ("version", env!("CARGO_PKG_VERSION")),
        ("variableNamingConvention", "flat"),
    ];
    // The plants have no events: no state or time events, no discrete states.
    if caps.model_exchange {
        root.push(("numberOfEventIndicators", "0"));
    }
    x.open("fmiModelDescription", &root);
    // The model's capabilities; the other attributes state what the framework does for every
    // model (any step size, no interpolation, no memory callbacks, ...). Directional
    // derivatives come with the Ode face, in both interfaces.
    let fmu_states = if caps.fmu_states { "true" } else { "false" };
    let directional = if caps.model_exchange { "true" } else { "false" };
    if caps.model_exchange {
        x.empty(
            "ModelExchange",
            &[
                ("modelIdentifier", M::NAME),
                ("needsExecutionTool", "false"),
                // fmi2CompletedIntegratorStep does nothing: no step events, no state selection.
                ("completedIntegratorStepNotNeeded", "true"),
                ("canBeInstantiatedOnlyOncePerProcess", "false"),
                ("canNotUseMemoryManagementFunctions", "true"),
                ("canGetAndSetFMUstate", fmu_states),
                ("canSerializeFMUstate", fmu_states),
                ("providesDirectionalDerivative", directional),
            ],
        );
    }
    if caps.co_simulation {
        x.empty(
            "CoSimulation",
            &[
                ("modelIdentifier", M::NAME),
                ("needsExecutionTool", "false"),
                ("canHandleVariableCommunicationStepSize", "true"),
                ("canInterpolateInputs", "false"),
                ("maxOutputDerivativeOrder", "0"),
                ("canRunAsynchronuously", "false"),
                ("canBeInstantiatedOnlyOncePerProcess", "false"),
                ("canNotUseMemoryManagementFunctions", "true"),
                ("canGetAndSetFMUstate", fmu_states),
                ("canSerializeFMUstate", fmu_states),
                ("providesDirectionalDerivative", directional),
            ],
        );
    }

    let (units, quantities, enums) = used(table);
    x.unit_definitions(&units);

    x.open("TypeDefinitions", &[]);
    for q in &quantities {
        x.open("SimpleType", &[("name", q.name)]);
        let mut attrs = vec![("quantity", q.name), ("unit", q.unit.name)];
        if let Some(d) = q.display_unit {
            attrs.push(("displayUnit", d));
        }
        x.empty("Real", &attrs);
        x.close("SimpleType");
    }
    for e in &enums {
        x.open("SimpleType", &[("name", e.name)]);
        x.open("Enumeration", &[]);
        for (k, (item, description)) in e.items.iter().enumerate() {
            x.empty("Item", &[("name", item), ("value", &(k + 1).to_string()), ("description", description)]);
        }
        x.close("Enumeration");
        x.close("SimpleType");
    }
    x.close("TypeDefinitions");

    x.log_categories();

    x.default_experiment(&M::DEFAULT_EXPERIMENT);

    let index_of = |vr: u32| table.iter().position(|w| w.vr == vr && w.is_real()).expect("checked table") + 1;
    x.open("ModelVariables", &[]);
    for (i, v) in table.iter().enumerate() {
        let vr = v.vr.to_string();
        let attrs = variable_attributes(v, &vr);
        x.w.write_event(Event::Comment(quick_xml::events::BytesText::new(&format!(" index {} ", i + 1)))).expect("Vec");
        x.open("ScalarVariable", &attrs);
        let derivative = v.derivative_of.map(|state| index_of(state).to_string());
        match &v.access {
            Access::Real { quantity, start, range, .. } => {
                let (start, min, max) = (num(*start), range.min.map(num), range.max.map(num));
                let mut a: Vec<(&str, &str)> = Vec::new();
                let start = v.has_start().then_some(start.as_str());
                real_attributes(&mut a, *quantity, start, min.as_deref(), max.as_deref(), derivative.as_deref());
                x.empty("Real", &a);
            }
            Access::Enumeration { ty, start, .. } => {
                x.empty("Enumeration", &[("declaredType", ty.name), ("start", &start.to_string())]);
            }
        }
        x.close("ScalarVariable");
    }
    x.close("ModelVariables");

    // One <Unknown> with its dependencies (ascending indices, as the standard orders them) and
    // their kinds; an output without any has dependencies="" (it depends on no input or state).
    let unknown = |x: &mut Xml, i: usize, v: &Variable<M>| {
        let mut deps: Vec<(usize, &str)> =
            v.depends_on.iter().map(|&vr| (index_of(vr), v.dependency_on(vr).expect("declared").name())).collect();
        deps.sort();
        let kinds = deps.iter().map(|(_, k)| *k).collect::<Vec<_>>().join(" ");
        let deps = deps.iter().map(|(d, _)| d.to_string()).collect::<Vec<_>>().join(" ");
        let index = (i + 1).to_string();
        let mut a = vec![("index", index.as_str()), ("dependencies", deps.as_str())];
        if !deps.is_empty() {
            a.push(("dependenciesKind", kinds.as_str()));
        }
        x.empty("Unknown", &a);
    };
    x.open("ModelStructure", &[]);
    x.open("Outputs", &[]);
    for (i, v) in table.iter().enumerate().filter(|(_, v)| v.causality == Causality::Output) {
        unknown(&mut x, i, v);
    }
    x.close("Outputs");
    if table.iter().any(|v| v.derivative_of.is_some()) {
        x.open("Derivatives", &[]);
        for (i, v) in table.iter().enumerate().filter(|(_, v)| v.derivative_of.is_some()) {
            unknown(&mut x, i, v);
        }
        x.close("Derivatives");
    }
    // Outputs and state derivatives are initial="calculated" (the states are outputs); their
    // initial values may depend on any parameter or input, which is what a missing
    // `dependencies` attribute says.
    x.open("InitialUnknowns", &[]);
    for (i, _) in table.iter().enumerate().filter(|(_, v)| v.initial() == Some(Initial::Calculated)) {
        x.empty("Unknown", &[("index", &(i + 1).to_string())]);
    }
    x.close("InitialUnknowns");
    x.close("ModelStructure");
    x.close("fmiModelDescription");
    x.finish()
}

/// The GUID: a hash of the description rendered with an empty GUID, so that any change of a
/// variable, unit, type, default or capability gives a new GUID.
pub fn guid<M: Model>() -> String {
    fingerprint(&render::<M>(""))
}

/// The complete modelDescription.xml of model `M`. Panics on a malformed table, which the
/// model's unit tests (and fmi2Instantiate, which refuses it) catch first.
pub fn model_description<M: Model>() -> String {
    if let Err(e) = check_table(M::variables()) {
        panic!("variable table of {} is malformed: {e}", M::NAME);
    }
    render::<M>(&guid::<M>())
}

/// For each FMU crate's unit test: whether the committed `modelDescription.xml` in the crate's
/// directory `crate_dir` is what the code generates (see [`check_committed_file`]).
pub fn check_committed<M: Model>(crate_dir: &str) -> Result<(), String> {
    check_committed_file(crate_dir, "modelDescription.xml", &model_description::<M>())
}
