//! What the two header proofs (tests/headers.rs for FMI 2.0, tests/fmi3_headers.rs for FMI 3.0)
//! share: the signature of a function pointer type, reading the `extern "C" fn` items out of the
//! export macro's source, and resolving the parameter types written there through a table the
//! compiler fills.

use std::any::type_name;

/// Parameter and return types of a function pointer type, as `type_name`s put through the
/// proof's `canonical` (which says which names count as one type there).
#[derive(Debug, PartialEq)]
pub struct Signature {
    pub params: Vec<String>,
    pub ret: String,
}

pub trait HasSignature {
    fn signature(canonical: fn(&str) -> String) -> Signature;
}

macro_rules! impl_has_signature {
    ($($a:ident)*) => {
        impl<R $(, $a)*> HasSignature for Option<unsafe extern "C" fn($($a),*) -> R> {
            fn signature(canonical: fn(&str) -> String) -> Signature {
                Signature { params: vec![$(canonical(type_name::<$a>())),*], ret: canonical(type_name::<R>()) }
            }
        }
    };
}

impl_has_signature!();
impl_has_signature!(A);
impl_has_signature!(A B);
impl_has_signature!(A B C);
impl_has_signature!(A B C D);
impl_has_signature!(A B C D E);
impl_has_signature!(A B C D E F);
impl_has_signature!(A B C D E F G);
impl_has_signature!(A B C D E F G H);
impl_has_signature!(A B C D E F G H I);
impl_has_signature!(A B C D E F G H I J);
impl_has_signature!(A B C D E F G H I J K);
impl_has_signature!(A B C D E F G H I J K L);

/// The signature of the type of a function pointer field (`Option<fn>` written as `fn`).
pub fn signature_of<F>(_: &F, canonical: fn(&str) -> String) -> Signature
where
    Option<F>: HasSignature,
{
    <Option<F> as HasSignature>::signature(canonical)
}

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
