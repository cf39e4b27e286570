//! The YAML file of a ROS map: the flat `key: value` subset `map_server`
//! files use (`#` comments, `[a, b, c]` lists, quoted strings), read into
//! [`MapYaml`] with errors that name the file, the line and the fix.

use super::{MapConvention, MapMode, MapYaml, RosMapError, format_error};
use crate::names::edit_distance;

/// A value of the flat YAML `map_server` files use: a scalar (quotes
/// removed) or a flow list of scalars.
#[derive(Debug)]
enum Value {
    Scalar(String),
    List(Vec<String>),
}

/// The keys `map_server` reads, for typo detection.
const KEYS: [&str; 7] = [
    "image",
    "resolution",
    "origin",
    "negate",
    "occupied_thresh",
    "free_thresh",
    "mode",
];

/// The YAML file's `key: value` lines, each with its line number.
fn entries(text: &str, file: &str) -> Result<Vec<(String, usize, Value)>, RosMapError> {
    let mut out: Vec<(String, usize, Value)> = Vec::new();
    for (i, raw) in text.trim_start_matches('\u{feff}').lines().enumerate() {
        let line = i + 1;
        let err = |m: String| format_error(file, Some(line), m);
        let code = strip_comment(raw);
        let body = code.trim();
        if body.is_empty() || body == "---" || body == "..." {
            continue;
        }
        if code.starts_with([' ', '\t']) {
            return Err(err(
                "an indented line: nested values are not read (map_server's YAML is flat \"key: value\" lines)".into(),
            ));
        }
        if body.starts_with('-') {
            return Err(err(
                "a block list: write lists on one line, e.g. origin: [0.0, 0.0, 0.0]".into(),
            ));
        }
        let Some(colon) = key_end(body) else {
            return Err(err(format!("\"{body}\" is not a \"key: value\" line")));
        };
        let key = unquote_key(body[..colon].trim());
        let value =
            parse_value(body[colon + 1..].trim()).map_err(|m| err(format!("{key}: {m}")))?;
        if let Some((_, first, _)) = out.iter().find(|(k, _, _)| *k == key) {
            return Err(err(format!(
                "key \"{key}\" appears twice (first on line {first})"
            )));
        }
        out.push((key, line, value));
    }
    Ok(out)
}

/// The line without its comment: a `#` at the start or after whitespace,
/// outside quotes.
fn strip_comment(line: &str) -> &str {
    let (mut single, mut double) = (false, false);
    let mut prev = ' ';
    for (i, c) in line.char_indices() {
        match c {
            '\'' if !double => single = !single,
            '"' if !single => double = !double,
            '#' if !single && !double && prev.is_whitespace() => return &line[..i],
            _ => {}
        }
        prev = c;
    }
    line
}

/// Where the key ends: the first `:` outside quotes followed by whitespace
/// or the end of the line.
fn key_end(body: &str) -> Option<usize> {
    let bytes = body.as_bytes();
    let (mut single, mut double) = (false, false);
    for (i, &b) in bytes.iter().enumerate() {
        match b {
            b'\'' if !double => single = !single,
            b'"' if !single => double = !double,
            b':' if !single
                && !double
                && bytes.get(i + 1).is_none_or(|c| c.is_ascii_whitespace()) =>
            {
                return Some(i);
            }
            _ => {}
        }
    }
    None
}

fn unquote_key(key: &str) -> String {
    parse_scalar(key).unwrap_or_else(|_| key.to_string())
}

/// A value: a flow list `[a, b, c]` or a scalar.
fn parse_value(v: &str) -> Result<Value, String> {
    if v.is_empty() {
        return Err("the key has no value".into());
    }
    if let Some(inner) = v.strip_prefix('[') {
        let Some(inner) = inner.strip_suffix(']') else {
            return Err("a list must close with ] on the same line".into());
        };
        if inner.trim().is_empty() {
            return Ok(Value::List(Vec::new()));
        }
        return split_list(inner)?
            .into_iter()
            .map(|item| parse_scalar(item.trim()))
            .collect::<Result<_, _>>()
            .map(Value::List);
    }
    if v.starts_with(['{', '|', '>', '&', '*', '!']) {
        return Err(format!(
            "\"{v}\": mappings, block scalars, anchors and tags are not read; write a plain value"
        ));
    }
    parse_scalar(v).map(Value::Scalar)
}

/// The items of a flow list, split at commas outside quotes.
fn split_list(inner: &str) -> Result<Vec<&str>, String> {
    let mut items = Vec::new();
    let (mut single, mut double, mut start) = (false, false, 0);
    for (i, c) in inner.char_indices() {
        match c {
            '\'' if !double => single = !single,
            '"' if !single => double = !double,
            ',' if !single && !double => {
                items.push(&inner[start..i]);
                start = i + 1;
            }
            '[' | ']' | '{' | '}' if !single && !double => {
                return Err("nested lists are not read".into());
            }
            _ => {}
        }
    }
    items.push(&inner[start..]);
    if items.iter().any(|s| s.trim().is_empty()) {
        return Err("a list item is empty".into());
    }
    Ok(items)
}

/// A scalar: plain, 'single-quoted' or "double-quoted" (quotes removed:
/// like yaml-cpp, a quoted number still reads as a number).
fn parse_scalar(s: &str) -> Result<String, String> {
    if let Some(rest) = s.strip_prefix('\'') {
        let Some(inner) = rest.strip_suffix('\'') else {
            return Err(format!("{s}: the quote is not closed"));
        };
        return Ok(inner.replace("''", "'"));
    }
    if let Some(rest) = s.strip_prefix('"') {
        let mut out = String::new();
        let mut chars = rest.chars();
        while let Some(c) = chars.next() {
            match c {
                '"' => {
                    return match chars.as_str().trim() {
                        "" => Ok(out),
                        after => Err(format!("\"{after}\" after the closing quote")),
                    };
                }
                '\\' => out.push(match chars.next() {
                    Some('n') => '\n',
                    Some('t') => '\t',
                    Some(c @ ('"' | '\\' | '/')) => c,
                    other => {
                        return Err(format!(
                            "unknown escape \\{}",
                            other.map(String::from).unwrap_or_default()
                        ));
                    }
                }),
                c => out.push(c),
            }
        }
        return Err(format!("{s}: the quote is not closed"));
    }
    Ok(s.to_string())
}

/// The typed keys of a YAML file, with the line each came from.
struct Keys<'a> {
    file: &'a str,
    entries: Vec<(String, usize, Value)>,
}

impl Keys<'_> {
    fn get(&self, key: &str) -> Option<(usize, &Value)> {
        self.entries
            .iter()
            .find(|(k, _, _)| k == key)
            .map(|(_, l, v)| (*l, v))
    }

    fn required(&self, key: &str, hint: &str) -> Result<(usize, &Value), RosMapError> {
        self.get(key).ok_or_else(|| {
            format_error(
                self.file,
                None,
                format!("missing key \"{key}\" (map_server requires it; {hint})"),
            )
        })
    }

    fn scalar<'v>(&self, key: &str, line: usize, v: &'v Value) -> Result<&'v str, RosMapError> {
        match v {
            Value::Scalar(s) => Ok(s),
            Value::List(_) => Err(format_error(
                self.file,
                Some(line),
                format!("{key} is a list; it must be a single value"),
            )),
        }
    }

    fn number(&self, key: &str, hint: &str) -> Result<(usize, f64), RosMapError> {
        let (line, v) = self.required(key, hint)?;
        let s = self.scalar(key, line, v)?;
        match number(s) {
            Some(x) => Ok((line, x)),
            None => Err(format_error(
                self.file,
                Some(line),
                format!("{key} is \"{s}\"; it must be a finite number"),
            )),
        }
    }
}

/// A finite YAML number (plain digits, sign, decimal point, exponent).
fn number(s: &str) -> Option<f64> {
    let ok = !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_digit() || matches!(c, '+' | '-' | '.' | 'e' | 'E'));
    s.parse::<f64>().ok().filter(|x| ok && x.is_finite())
}

/// Reads the metadata of a map from its YAML text; errors carry `file` and
/// the line.
pub fn read_yaml(text: &str, file: &str) -> Result<MapYaml, RosMapError> {
    read_yaml_as(text, file, MapConvention::MapServer)
}

/// Reads the metadata of a map as `convention` does: grstapse reads only
/// `image`, `resolution` and the first two numbers of `origin` (the yaw is
/// not read), so `negate`, the thresholds and `mode` are neither required
/// nor read (the result has `map_server`'s defaults, unused).
pub fn read_yaml_as(
    text: &str,
    file: &str,
    convention: MapConvention,
) -> Result<MapYaml, RosMapError> {
    let keys = Keys {
        file,
        entries: entries(text, file)?,
    };
    for (key, line, _) in &keys.entries {
        if KEYS.contains(&key.as_str()) {
            continue;
        }
        if let Some(known) = KEYS.iter().find(|k| edit_distance(key, k) <= 2) {
            return Err(format_error(
                file,
                Some(*line),
                format!(
                    "unknown key \"{key}\"; did you mean \"{known}\"? (a misspelt key would be ignored)"
                ),
            ));
        }
    }
    let err = |line: usize, m: String| format_error(file, Some(line), m);
    let (line, v) = keys.required("image", "the image file's name, e.g. image: map.pgm")?;
    let image = keys.scalar("image", line, v)?.to_string();
    if image.is_empty() {
        return Err(err(line, "image is empty; name the PGM or PNG file".into()));
    }
    let (line, resolution) = keys.number("resolution", "metres per cell, e.g. 0.05")?;
    if resolution <= 0.0 {
        return Err(err(
            line,
            format!("resolution is {resolution}; it must be a positive number of metres per cell"),
        ));
    }
    let origin = origin(&keys, convention)?;
    if convention == MapConvention::Grstapse {
        return Ok(MapYaml {
            image,
            resolution,
            origin,
            negate: false,
            occupied_thresh: 0.65,
            free_thresh: 0.196,
            mode: MapMode::Trinary,
        });
    }
    let negate = negate(&keys)?;
    let (occ_line, occupied_thresh) = keys.number("occupied_thresh", "e.g. 0.65")?;
    let (_, free_thresh) = keys.number("free_thresh", "e.g. 0.196")?;
    if !(0.0..=1.0).contains(&occupied_thresh)
        || !(0.0..=1.0).contains(&free_thresh)
        || free_thresh > occupied_thresh
    {
        return Err(err(
            occ_line,
            format!(
                "occupied_thresh {occupied_thresh} and free_thresh {free_thresh}: both must be probabilities in [0, 1], free_thresh no larger than occupied_thresh"
            ),
        ));
    }
    let mode = match keys.get("mode") {
        None => MapMode::Trinary,
        Some((line, v)) => {
            let s = keys.scalar("mode", line, v)?;
            s.parse().map_err(|_| {
                err(
                    line,
                    format!("mode \"{s}\" is not one of trinary, scale, raw"),
                )
            })?
        }
    };
    Ok(MapYaml {
        image,
        resolution,
        origin,
        negate,
        occupied_thresh,
        free_thresh,
        mode,
    })
}

/// `origin: [x, y, yaw]`, with yaw 0; grstapse reads `[x, y, ...]` and
/// ignores the rest (the yaw is then given as 0).
fn origin(keys: &Keys, convention: MapConvention) -> Result<[f64; 3], RosMapError> {
    let file = keys.file;
    let (line, v) = keys.required(
        "origin",
        "the lower-left corner and yaw, e.g. [0.0, 0.0, 0.0]",
    )?;
    let items: Vec<Option<f64>> = match v {
        Value::List(items) => items.iter().map(|s| number(s)).collect(),
        Value::Scalar(..) => Vec::new(),
    };
    if convention == MapConvention::Grstapse {
        return match items[..] {
            [Some(x), Some(y), ..] => Ok([x, y, 0.0]),
            _ => Err(format_error(
                file,
                Some(line),
                "origin must be a list that starts with two numbers [x, y, ...]",
            )),
        };
    }
    let [Some(x), Some(y), Some(yaw)] = items[..] else {
        return Err(format_error(
            file,
            Some(line),
            "origin must be a list of three numbers [x, y, yaw]",
        ));
    };
    if yaw != 0.0 {
        return Err(format_error(
            file,
            Some(line),
            format!(
                "origin yaw is {yaw}; itags reads only maps that are not rotated (yaw 0): rotate the image and set the yaw to 0"
            ),
        ));
    }
    Ok([x, y, yaw])
}

/// `negate`: 0 or 1 (map_server's integer), or true or false.
fn negate(keys: &Keys) -> Result<bool, RosMapError> {
    let (line, v) = keys.required("negate", "0 keeps black occupied and white free")?;
    match keys.scalar("negate", line, v)? {
        "0" | "false" | "False" | "FALSE" => Ok(false),
        "1" | "true" | "True" | "TRUE" => Ok(true),
        s => Err(format_error(
            keys.file,
            Some(line),
            format!("negate is \"{s}\"; it must be 0 or 1"),
        )),
    }
}
