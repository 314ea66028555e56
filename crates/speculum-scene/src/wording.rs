//! serde's messages about a scene file, rewritten in the scene format's
//! words (`docs/scene-format.md`), with the nearest valid name for a typo.
//!
//! ```text
//! serde                                              here
//! unknown field `half_extent`, expected one of       unknown field `half_extent` (did you mean
//!   `kind`, `color`, ... (every object field)          `half_extents`?); a box has kind, color, center, half_extents
//! invalid type: string "big", expected f32           expected a number, got the string "big"
//! invalid length 2, expected an array of length 3    expected an array of 3 numbers, got an array of 2
//! invalid type: sequence, expected u32               expected a whole number, got an array
//! unknown variant `cube`, expected one of ...        unknown kind "cube"; it is one of "box", ...
//! expected value (at `kind`, given 3)                expected "box", "sphere", "mesh", ...
//! ```
//!
//! What a field takes comes from the field's name (the last name in its
//! path): every name of the format means one thing wherever it appears.

use serde_json::Value;

use crate::format::ObjectKind;

/// What the field named `name` takes, in the format's words; `None` for a
/// name the format does not have.
fn takes(name: &str) -> Option<&'static str> {
    Some(match name {
        "eye" | "target" | "up" | "center" | "normal" | "half_extents" | "color" | "background"
        | "reflectance" | "transmittance" | "direction_to_light" | "translation"
        | "rotation_deg" => "an array of 3 numbers",
        "half_size" => "an array of 2 numbers",
        "fov_y_deg" | "near" | "far" | "radius" | "ior" | "ambient" | "mix" | "magnify"
        | "roughness" => "a number",
        "width" | "height" | "max_bounces" => "a whole number",
        "vertices" => "an array of 3 to 16 vertices, each an array of 3 numbers",
        "objects" => "an array of objects",
        "mirrors" => "an array of mirrors",
        "path" | "texture" => "a file name (a string)",
        "concave" => "true or false",
        "scale" => "a positive number or an array of 3 positive numbers",
        "camera" | "light" | "transform" | "surface" => "an object",
        "kind" => "\"box\", \"sphere\", \"mesh\", \"sphere_mirror\" or \"water\"",
        "shading" => "\"unlit\" or \"lambert\"",
        _ => return None,
    })
}

/// What the value at `path` takes: the field's own entry, or for an
/// element of an array (`mirrors[0].vertices[2]`) what its elements are.
fn takes_at(path: &str) -> Option<&'static str> {
    if path.is_empty() {
        return Some("an object (the scene)");
    }
    let last = path.rsplit('.').next().unwrap_or(path);
    match last.split_once('[') {
        None => takes(last),
        // `vertices[2][1]`: a coordinate of a vertex.
        Some(("vertices", index)) if index.contains('[') => Some("a number"),
        Some((name, _)) => match name {
            "vertices" => Some("an array of 3 numbers (a vertex)"),
            "objects" => Some("an object"),
            "mirrors" => Some("an object (a mirror)"),
            _ => takes(name)
                .filter(|t| t.starts_with("an array of") && t.contains("numbers"))
                .map(|_| "a number"),
        },
    }
}

/// The thing that holds the field at `path`, as the messages name it.
fn holder(path: &str) -> &'static str {
    let parent = path.rsplit_once('.').map_or("", |(p, _)| p);
    let name = parent.rsplit('.').next().unwrap_or(parent);
    match name.split_once('[').map_or(name, |(n, _)| n) {
        "" => "the scene",
        "camera" => "the camera",
        "light" => "the light",
        "mirrors" => "a mirror",
        "objects" => "an object",
        "transform" => "a transform",
        "surface" => "a surface",
        _ => "it",
    }
}

/// serde's message `message` about the value at `path`, in the format's
/// words; `document` is the whole file as JSON, where it parses, to find
/// an object's kind.
pub(crate) fn reword(path: &str, message: &str, document: Option<&Value>) -> String {
    if let Some(rest) = message.strip_prefix("unknown field `") {
        let Some((field, expected)) = rest.split_once('`') else {
            return message.to_owned();
        };
        return unknown_field(path, field, expected, document);
    }
    if let Some(rest) = message.strip_prefix("unknown variant `") {
        let Some((name, expected)) = rest.split_once('`') else {
            return message.to_owned();
        };
        let names = backticked(expected);
        let what = if path.ends_with("kind") {
            "kind"
        } else {
            "value"
        };
        let quoted: Vec<String> = names.iter().map(|n| format!("\"{n}\"")).collect();
        return match nearest(name, &names) {
            Some(near) => format!(
                "unknown {what} \"{name}\" (did you mean \"{near}\"?); it is one of {}",
                quoted.join(", ")
            ),
            None => format!(
                "unknown {what} \"{name}\"; it is one of {}",
                quoted.join(", ")
            ),
        };
    }
    // serde_json reports a name of the format (`kind`, `shading`) given a
    // value of the wrong type, and a value that is not JSON at all, as
    // "expected value": say what the field takes.
    if message == "expected value"
        && !path.is_empty()
        && let Some(wanted) = takes_at(path)
    {
        return format!("expected {wanted}");
    }
    for prefix in ["invalid type: ", "invalid value: "] {
        if let Some(rest) = message.strip_prefix(prefix) {
            let Some((got, expected)) = rest.rsplit_once(", expected ") else {
                return message.to_owned();
            };
            let wanted = takes_at(path).map_or_else(|| serde_type(expected), str::to_owned);
            return format!("expected {wanted}, got {}", serde_value(got));
        }
    }
    if let Some(rest) = message.strip_prefix("invalid length ") {
        let Some((n, expected)) = rest.split_once(", expected ") else {
            return message.to_owned();
        };
        let wanted = takes_at(path).map_or_else(|| serde_type(expected), str::to_owned);
        return format!("expected {wanted}, got an array of {n}");
    }
    if message.starts_with("data did not match any variant")
        && let Some(wanted) = takes_at(path)
    {
        return format!("expected {wanted}");
    }
    if message == "trailing characters" && !path.is_empty() {
        // Inside the document, the array reader stopped at its length and
        // found more elements.
        if let Some(wanted) = takes_at(path) {
            return format!("expected {wanted}, got a longer array");
        }
    }
    message.to_owned()
}

fn unknown_field(path: &str, field: &str, expected: &str, document: Option<&Value>) -> String {
    // An object's fields depend on its kind; serde lists every kind's.
    let object = object_index(path);
    let kind = object.and_then(|i| {
        let kind = document?.get("objects")?.get(i)?.get("kind")?;
        serde_json::from_value::<ObjectKind>(kind.clone()).ok()
    });
    let (who, names): (String, Vec<String>) = match kind {
        Some(kind) => (
            format!("a {}", kind.name()),
            kind.fields().iter().map(|s| (*s).to_owned()).collect(),
        ),
        None => (holder(path).to_owned(), backticked(expected)),
    };
    let near = match nearest(field, &names) {
        // The magnification trick moves a planar mirror's reflected scene:
        // say where the field belongs rather than suggest a look-alike.
        _ if object.is_some() && field == "magnify" => {
            " (`magnify` is a field of planar mirrors, in `mirrors`)".to_owned()
        }
        // Only planar mirrors are glossy.
        _ if object.is_some() && field == "roughness" => {
            " (`roughness` is a field of planar mirrors, in `mirrors`: sphere mirrors and water \
             are perfectly smooth)"
                .to_owned()
        }
        Some(near) => format!(" (did you mean `{near}`?)"),
        None => String::new(),
    };
    if names.is_empty() {
        format!("unknown field `{field}`; {who} has no fields")
    } else {
        format!(
            "unknown field `{field}`{near}; {who} has {}",
            names.join(", ")
        )
    }
}

/// `i` for a path `objects[i].name`.
fn object_index(path: &str) -> Option<usize> {
    let rest = path.strip_prefix("objects[")?;
    let (i, tail) = rest.split_once(']')?;
    (tail.starts_with('.') && !tail[1..].contains('.'))
        .then(|| i.parse().ok())
        .flatten()
}

/// The names between backticks in serde's "expected one of `a`, `b`".
fn backticked(text: &str) -> Vec<String> {
    text.split('`')
        .skip(1)
        .step_by(2)
        .map(str::to_owned)
        .collect()
}

/// serde's description of a Rust type, in the format's words.
fn serde_type(expected: &str) -> String {
    match expected {
        "f32" | "f64" => "a number".to_owned(),
        "u8" | "u16" | "u32" | "u64" | "usize" => "a whole number".to_owned(),
        "a boolean" => "true or false".to_owned(),
        "a sequence" => "an array".to_owned(),
        other => {
            if let Some(n) = other.strip_prefix("an array of length ") {
                format!("an array of {n} numbers")
            } else if other.starts_with("struct ") || other == "a map" {
                "an object".to_owned()
            } else {
                other.to_owned()
            }
        }
    }
}

/// serde's description of a JSON value (`serde::de::Unexpected`).
fn serde_value(got: &str) -> String {
    let quoted = |prefix: &str| {
        got.strip_prefix(prefix)
            .and_then(|r| r.strip_prefix('`'))
            .and_then(|r| r.strip_suffix('`'))
            .map(str::to_owned)
    };
    if let Some(n) = quoted("integer ").or_else(|| quoted("floating point ")) {
        return format!("the number {n}");
    }
    if let Some(b) = quoted("boolean ") {
        return b;
    }
    if let Some(s) = got.strip_prefix("string ") {
        return format!("the string {s}");
    }
    match got {
        "sequence" => "an array".to_owned(),
        "map" => "an object".to_owned(),
        "null" | "unit" => "null".to_owned(),
        other => other.to_owned(),
    }
}

/// The valid name nearest to the misspelt `name`, if one is near enough to
/// be the one meant: at most a third of the letters wrong (at least one),
/// counting a swap of neighbours as one, or one name the start of the
/// other, or the two sharing their first four letters. Case is ignored.
pub(crate) fn nearest<'a>(name: &str, candidates: &'a [impl AsRef<str>]) -> Option<&'a str> {
    let lower = name.to_ascii_lowercase();
    let mut best: Option<(usize, &str)> = None;
    for c in candidates {
        let c = c.as_ref();
        let cl = c.to_ascii_lowercase();
        let d = distance(&lower, &cl);
        let prefix = lower.len() >= 3 && (cl.starts_with(&lower) || lower.starts_with(&cl));
        let stem = lower.len() >= 4 && cl.len() >= 4 && lower.as_bytes()[..4] == cl.as_bytes()[..4];
        if (d <= (lower.len() / 3).max(1) || prefix || stem) && best.is_none_or(|(bd, _)| d < bd) {
            best = Some((d, c));
        }
    }
    best.map(|(_, c)| c)
}

/// Optimal string alignment distance (Levenshtein with swaps of
/// neighbouring letters), on bytes.
fn distance(a: &str, b: &str) -> usize {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    let mut d = vec![vec![0usize; b.len() + 1]; a.len() + 1];
    for (i, row) in d.iter_mut().enumerate() {
        row[0] = i;
    }
    for (j, cell) in d[0].iter_mut().enumerate() {
        *cell = j;
    }
    for i in 1..=a.len() {
        for j in 1..=b.len() {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            let mut v = (d[i - 1][j] + 1)
                .min(d[i][j - 1] + 1)
                .min(d[i - 1][j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                v = v.min(d[i - 2][j - 2] + 1);
            }
            d[i][j] = v;
        }
    }
    d[a.len()][b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Distances counted by hand: one letter dropped, one replaced, one
    /// swap of neighbours, nothing in common.
    #[test]
    fn distances_by_hand() {
        assert_eq!(distance("half_extent", "half_extents"), 1);
        assert_eq!(distance("colour", "color"), 1);
        assert_eq!(distance("centre", "center"), 1);
        assert_eq!(distance("reflectanse", "reflectance"), 1);
        assert_eq!(distance("abc", "xyz"), 3);
        assert_eq!(distance("", "eye"), 3);
    }

    #[test]
    fn near_misses_and_strangers() {
        let box_fields = ["kind", "color", "center", "half_extents"];
        assert_eq!(nearest("half_extent", &box_fields), Some("half_extents"));
        assert_eq!(nearest("Colour", &box_fields), Some("color"));
        assert_eq!(nearest("half", &box_fields), Some("half_extents"));
        assert_eq!(nearest("radius", &box_fields), None);
        assert_eq!(nearest("ior", &box_fields), None);
        let camera = ["eye", "target", "up", "fov_y_deg", "near", "far"];
        assert_eq!(nearest("fov", &camera), Some("fov_y_deg"));
        assert_eq!(nearest("fov_deg", &camera), Some("fov_y_deg"));
        assert_eq!(
            nearest("vertex", &["vertices", "reflectance"]),
            Some("vertices")
        );
    }

    #[test]
    fn element_and_field_types() {
        assert_eq!(takes_at("camera.eye"), Some("an array of 3 numbers"));
        assert_eq!(takes_at("camera.eye[1]"), Some("a number"));
        assert_eq!(
            takes_at("mirrors[0].vertices[2]"),
            Some("an array of 3 numbers (a vertex)")
        );
        assert_eq!(
            takes_at("mirrors[0].half_size"),
            Some("an array of 2 numbers")
        );
        assert_eq!(takes_at("objects[1]"), Some("an object"));
        assert_eq!(takes_at("max_bounces"), Some("a whole number"));
        assert_eq!(takes_at("objects[0].whatever"), None);
        assert_eq!(serde_type("f32"), "a number");
        assert_eq!(serde_type("an array of length 3"), "an array of 3 numbers");
        assert_eq!(serde_value("string \"big\""), "the string \"big\"");
        assert_eq!(serde_value("floating point `1.5`"), "the number 1.5");
        assert_eq!(serde_value("sequence"), "an array");
    }
}
