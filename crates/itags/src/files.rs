//! Reading input files within a cap on their size: problems, solutions,
//! allocations, maps (GML, scenario XML, ROS YAML and images) and results
//! files are all read by [`read`] or [`read_text`], never whole without a
//! bound. A file larger than the cap ([`max_file_size`], default
//! [`DEFAULT_MAX_FILE_SIZE`]) is refused before it is read: a regular file
//! by its length, a device, FIFO or pipe (`/dev/zero`, `<(cat ...)`) once
//! more than the cap has come from it. Without the cap such a file was read
//! until the machine ran out of memory, whatever the limits said.
//!
//! ```
//! let path = std::env::temp_dir().join(format!("itags-files-doc-{}", std::process::id()));
//! std::fs::write(&path, "twelve bytes")?;
//! assert_eq!(itags::files::read_text(&path)?, "twelve bytes");
//! let refused = itags::files::read_within(&path, 4).unwrap_err();
//! assert!(refused.to_string().contains("more than the 4 B allowed"));
//! # std::fs::remove_file(&path)?;
//! # Ok::<(), std::io::Error>(())
//! ```

use std::io::Read;
use std::path::Path;
use std::sync::atomic::{AtomicU64, Ordering};

use crate::bytes::bytes_text;

/// The cap on the size of a file read, unless raised: 1 GiB, far above any
/// problem or map seen, far below what would exhaust a machine.
pub const DEFAULT_MAX_FILE_SIZE: u64 = 1 << 30;

/// The cap in force, for the whole process (one command line sets it once).
static MAX_FILE_SIZE: AtomicU64 = AtomicU64::new(DEFAULT_MAX_FILE_SIZE);

/// Sets the cap on the size of every file read from now on (at least one
/// byte; `itags --max-file-size` sets it).
pub fn set_max_file_size(bytes: u64) {
    MAX_FILE_SIZE.store(bytes.max(1), Ordering::Relaxed);
}

/// The cap on the size of a file read, bytes.
pub fn max_file_size() -> u64 {
    MAX_FILE_SIZE.load(Ordering::Relaxed)
}

/// The bytes of `path`, refused (an error of kind `InvalidData` that names
/// the size, the cap and how to raise it) when larger than [`max_file_size`].
pub fn read(path: &Path) -> std::io::Result<Vec<u8>> {
    read_within(path, max_file_size())
}

/// The text of `path` (UTF-8), within [`max_file_size`] as [`read`].
pub fn read_text(path: &Path) -> std::io::Result<String> {
    String::from_utf8(read(path)?).map_err(|_| {
        std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            "stream did not contain valid UTF-8",
        )
    })
}

/// The bytes of `path`, refused when more than `cap` bytes: a regular file
/// by its length before anything is read, anything else (a device, a FIFO)
/// once byte `cap + 1` has come.
pub fn read_within(path: &Path, cap: u64) -> std::io::Result<Vec<u8>> {
    let file = std::fs::File::open(path)?;
    let meta = file.metadata()?;
    let mut bytes = Vec::new();
    if meta.is_file() {
        if meta.len() > cap {
            return Err(too_large(Some(meta.len()), cap));
        }
        // A regular file's length is known: one allocation.
        bytes.reserve_exact(usize::try_from(meta.len()).unwrap_or(0));
    }
    // A regular file may grow while it is read, and /proc files say 0.
    file.take(cap.saturating_add(1)).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > cap {
        return Err(too_large(None, cap));
    }
    Ok(bytes)
}

/// Why a file of `size` bytes (None: unknown, a device or pipe that gave
/// more than `cap`) is not read.
fn too_large(size: Option<u64>, cap: u64) -> std::io::Error {
    // Exact as well: 1999 bytes is "2.0 KiB" in words.
    let sized = |n: u64| match n {
        0..1024 => format!("{n} B"),
        _ => format!("{} ({n} bytes)", bytes_text(n)),
    };
    let size = match size {
        Some(n) => sized(n),
        None => "a stream that does not end within the cap".to_string(),
    };
    std::io::Error::new(
        std::io::ErrorKind::InvalidData,
        format!(
            "it is {size}, more than the {} allowed for a file read; if the file is right, \
             raise the cap (itags --max-file-size SIZE; itags.set_max_file_size in Python; \
             itags::files::set_max_file_size in Rust)",
            sized(cap)
        ),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// /dev/zero never ends: refused once the cap has come.
    #[cfg(unix)]
    #[test]
    fn a_device_is_read_within_the_cap() {
        let e = read_within(Path::new("/dev/zero"), 1 << 20).unwrap_err();
        assert_eq!(e.kind(), std::io::ErrorKind::InvalidData);
        assert!(e.to_string().contains("does not end within the cap"), "{e}");
        assert!(e.to_string().contains("--max-file-size"), "{e}");
    }

    #[test]
    fn a_file_is_refused_by_its_length() {
        let path = std::env::temp_dir().join(format!("itags-files-{}", std::process::id()));
        std::fs::write(&path, vec![b'x'; 2000]).unwrap();
        let e = read_within(&path, 1999).unwrap_err();
        assert!(e.to_string().contains("2.0 KiB (2000 bytes)"), "{e}");
        assert!(
            e.to_string()
                .contains("more than the 2.0 KiB (1999 bytes) allowed"),
            "{e}"
        );
        assert_eq!(read_within(&path, 2000).unwrap().len(), 2000);
        std::fs::write(&path, [0xff, 0xfe]).unwrap();
        assert!(read_text(&path).unwrap_err().to_string().contains("UTF-8"));
        std::fs::remove_file(&path).unwrap();
    }
}
