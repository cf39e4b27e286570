//! Byte counts as people write them, for memory limits.
//!
//! ```
//! use itags::solve::{bytes_text, parse_bytes};
//! assert_eq!(parse_bytes("2GiB"), Ok(2 << 30));
//! assert_eq!(parse_bytes("1.5 MB"), Ok(1_500_000));
//! assert_eq!(parse_bytes("18446744073709551615"), Ok(u64::MAX));
//! assert!(parse_bytes("0").is_err() && parse_bytes("16777216TiB").is_err());
//! assert_eq!(bytes_text(3 << 20), "3.0 MiB");
//! ```

/// Why a text is not a byte count (each variant holds the text).
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum ByteSizeError {
    /// The unit after the number is not one of B, KB, MB, GB, TB, KiB, ...
    #[error("{0:?} is not a size: unknown unit {1:?} (use B, KB, MB, GB, KiB, MiB, GiB)")]
    Unit(String, String),
    /// There is no number before the unit.
    #[error("{0:?} is not a size: write a number and a unit, e.g. 4GiB")]
    Number(String),
    /// The size is below one byte or beyond 2^64.
    #[error("{0:?}: the size must be at least one byte and at most 2^64 - 1 bytes (16 EiB)")]
    Range(String),
}

/// The resident memory of this process (its RSS), in bytes, where the
/// system tells (Linux: `/proc/self/status`); None elsewhere.
pub fn resident_bytes() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmRSS:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024)
}

/// A byte count in words: `512 B`, `3.0 MiB`, `2.0 GiB`.
pub fn bytes_text(n: u64) -> String {
    const UNITS: [&str; 4] = ["KiB", "MiB", "GiB", "TiB"];
    if n < 1024 {
        return format!("{n} B");
    }
    let mut v = n as f64 / 1024.0;
    let mut unit = 0;
    while v >= 1024.0 && unit + 1 < UNITS.len() {
        v /= 1024.0;
        unit += 1;
    }
    format!("{v:.1} {}", UNITS[unit])
}

/// Parses `1000`, `512B`, `64KiB`, `1.5 MB`, `2GiB`, `1 TiB` (binary units
/// with `i`, decimal without; case-insensitive).
pub fn parse_bytes(text: &str) -> Result<u64, ByteSizeError> {
    let t = text.trim();
    let split = t
        .find(|c: char| !(c.is_ascii_digit() || c == '.'))
        .unwrap_or(t.len());
    let (number, unit) = (&t[..split], t[split..].trim());
    let factor: u64 = match unit.to_ascii_lowercase().as_str() {
        "" | "b" => 1,
        "kb" | "k" => 1_000,
        "mb" | "m" => 1_000_000,
        "gb" | "g" => 1_000_000_000,
        "tb" | "t" => 1_000_000_000_000,
        "kib" => 1 << 10,
        "mib" => 1 << 20,
        "gib" => 1 << 30,
        "tib" => 1 << 40,
        _ => return Err(ByteSizeError::Unit(text.to_string(), unit.to_string())),
    };
    let range = || ByteSizeError::Range(text.to_string());
    // Whole numbers exactly (a float would round 2^64 - 1 up past u64).
    if let Ok(whole) = number.parse::<u64>() {
        let bytes = whole.checked_mul(factor).ok_or_else(range)?;
        return if bytes >= 1 { Ok(bytes) } else { Err(range()) };
    }
    let value: f64 = number
        .parse()
        .map_err(|_| ByteSizeError::Number(text.to_string()))?;
    let bytes = (value * factor as f64).round();
    if !(bytes >= 1.0 && bytes < u64::MAX as f64) {
        return Err(range());
    }
    Ok(bytes as u64)
}
