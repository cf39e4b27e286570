//! Pretty-printing JSON for people: a value that fits on one line stays on
//! one line (points, trait maps, short records), larger ones are expanded.

use serde::Serialize;
use serde_json::Value;

const WIDTH: usize = 100;

/// Serialises `value` as indented JSON with short values kept on one line,
/// ending in a newline. Deterministic: object keys keep their order.
///
/// ```
/// let v = serde_json::json!({"at": [1.0, 2.5], "name": "r1"});
/// assert_eq!(itags::problem::to_pretty_json(&v), "{\"at\": [1.0, 2.5], \"name\": \"r1\"}\n");
/// ```
pub fn to_pretty_json<T: Serialize>(value: &T) -> String {
    let value = serde_json::to_value(value).expect("itags documents serialise to JSON");
    let mut out = String::new();
    write_value(&value, 0, 0, &mut out);
    out.push('\n');
    out
}

/// Writes `v` nested `depth` levels deep, starting at `column`.
fn write_value(v: &Value, depth: usize, column: usize, out: &mut String) {
    let compact = compact(v);
    if column + compact.len() <= WIDTH || !matches!(v, Value::Array(_) | Value::Object(_)) {
        out.push_str(&compact);
        return;
    }
    let pad = "  ".repeat(depth + 1);
    let close_pad = "  ".repeat(depth);
    match v {
        Value::Array(items) => {
            out.push_str("[\n");
            for (i, item) in items.iter().enumerate() {
                out.push_str(&pad);
                write_value(item, depth + 1, pad.len(), out);
                out.push_str(if i + 1 < items.len() { ",\n" } else { "\n" });
            }
            out.push_str(&close_pad);
            out.push(']');
        }
        Value::Object(map) => {
            out.push_str("{\n");
            for (i, (k, item)) in map.iter().enumerate() {
                out.push_str(&pad);
                let key = string(k);
                out.push_str(&key);
                out.push_str(": ");
                write_value(item, depth + 1, pad.len() + key.len() + 2, out);
                out.push_str(if i + 1 < map.len() { ",\n" } else { "\n" });
            }
            out.push_str(&close_pad);
            out.push('}');
        }
        _ => unreachable!(),
    }
}

fn string(s: &str) -> String {
    serde_json::to_string(s).expect("strings serialise")
}

fn compact(v: &Value) -> String {
    match v {
        Value::Array(items) => {
            let inner: Vec<String> = items.iter().map(compact).collect();
            format!("[{}]", inner.join(", "))
        }
        Value::Object(map) => {
            let inner: Vec<String> = map
                .iter()
                .map(|(k, v)| format!("{}: {}", string(k), compact(v)))
                .collect();
            format!("{{{}}}", inner.join(", "))
        }
        Value::String(s) => string(s),
        other => other.to_string(),
    }
}
