//! What the two header proofs (tests/headers.rs for FMI 2.0, tests/fmi3_headers.rs for FMI 3.0)
//! share: reading the `extern "C" fn` items out of the export macro's source, and resolving the
//! parameter types written there through a table the compiler fills.

/// An exported function as written in the macro's source: name, parameter types, return type
/// (`()` where none is written), each as source text.
pub type Written = (String, Vec<String>, String);

/// The `extern "C" fn <prefix>…` items in `source`, in source order.
pub fn extern_c_fns(source: &str, prefix: &str) -> Vec<Written> {
    const MARK: &str = "extern \"C\" fn ";
    source
        .match_indices(MARK)
        .map(|(at, _)| {
            let rest = &source[at + MARK.len()..];
            let open = rest.find('(').expect("(");
            let close = open + rest[open..].find(')').expect(")"); // parameter types have no parentheses
            let body = close + rest[close..].find('{').expect("{");
            let params = rest[open + 1..close]
                .split(',')
                .map(str::trim)
                .filter(|p| !p.is_empty())
                .map(|p| p.split_once(':').expect("name: type").1.trim().to_string())
                .collect();
            let ret = rest[close + 1..body].trim().strip_prefix("->").map_or("()", str::trim).to_string();
            (rest[..open].trim().to_string(), params, ret)
        })
        .filter(|(name, ..)| name.starts_with(prefix))
        .collect()
}

/// `[(type as written, without spaces), type_name of it]` for each type, resolved where the
/// macro is called (so with the `use`s the export macro itself has in scope).
#[macro_export]
macro_rules! type_table {
    ($($t:ty),* $(,)?) => {
        [$((stringify!($t).replace(' ', ""), ::std::any::type_name::<$t>())),*]
    };
}

/// The `type_name` of the type written as `text` (spaces ignored), if `table` has it.
pub fn resolve<'a>(table: &[(String, &'a str)], text: &str) -> Option<&'a str> {
    let key = text.replace(' ', "");
    table.iter().find(|(k, _)| *k == key).map(|(_, name)| *name)
}
