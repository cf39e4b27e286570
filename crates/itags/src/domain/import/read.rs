//! Reading a source's JSON, each fault an [`ImportError`] naming the entry
//! and what it holds (`tasks[2].duration: is "ten"; expected a number`).

use serde_json::{Map, Value};

use super::ImportError;

/// `key` of `o`, which is at `entry` (`""` for the document).
pub(super) fn get<'a>(
    o: &'a Map<String, Value>,
    key: &str,
    entry: &str,
) -> Result<&'a Value, ImportError> {
    o.get(key).ok_or_else(|| {
        let at = if entry.is_empty() {
            key.to_string()
        } else {
            format!("{entry}.{key}")
        };
        ImportError::new(at, "missing")
    })
}

/// The object at `entry`.
pub(super) fn object<'a>(v: &'a Value, entry: &str) -> Result<&'a Map<String, Value>, ImportError> {
    v.as_object()
        .ok_or_else(|| ImportError::new(entry, format!("is {}; expected an object", kind(v))))
}

/// The array at `entry`.
pub(super) fn array<'a>(v: &'a Value, entry: &str) -> Result<&'a Vec<Value>, ImportError> {
    v.as_array()
        .ok_or_else(|| ImportError::new(entry, format!("is {}; expected an array", kind(v))))
}

/// The string at `entry`.
pub(super) fn string<'a>(v: &'a Value, entry: &str) -> Result<&'a str, ImportError> {
    v.as_str()
        .ok_or_else(|| ImportError::new(entry, format!("is {}; expected a string", kind(v))))
}

/// A finite number.
pub(super) fn number(v: &Value, entry: &str) -> Result<f64, ImportError> {
    match v.as_f64() {
        Some(x) if x.is_finite() => Ok(x),
        _ => Err(ImportError::new(
            entry,
            format!("is {}; expected a number", kind(v)),
        )),
    }
}

/// A finite number of 0 or more.
pub(super) fn non_negative(v: &Value, entry: &str) -> Result<f64, ImportError> {
    let x = number(v, entry)?;
    if x < 0.0 {
        return Err(ImportError::new(
            entry,
            format!("is {x}; must be 0 or more"),
        ));
    }
    Ok(x)
}

/// An index into `len` entries of `of`.
pub(super) fn index(v: &Value, entry: &str, len: usize, of: &str) -> Result<usize, ImportError> {
    match v.as_u64() {
        Some(i) if (i as usize) < len => Ok(i as usize),
        _ => Err(ImportError::new(
            entry,
            format!(
                "is {v}; expected an index into {of}, 0 to {}",
                len as i64 - 1
            ),
        )),
    }
}

/// What kind of JSON value `v` is, for messages.
fn kind(v: &Value) -> String {
    match v {
        Value::Null => "null".into(),
        Value::Bool(b) => b.to_string(),
        Value::Number(n) => n.to_string(),
        Value::String(s) => format!("\"{s}\""),
        Value::Array(_) => "an array".into(),
        Value::Object(_) => "an object".into(),
    }
}
