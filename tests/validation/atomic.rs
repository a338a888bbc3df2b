//! Writing an output "atomically-ish": to a temporary name beside it, then renamed into place,
//! so that a reader never sees half a file and an interrupted run leaves the old one.

use std::io;
use std::path::{Path, PathBuf};

/// The temporary name beside `path`: `.<name>.tmp`.
fn temporary(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    path.with_file_name(format!(".{name}.tmp"))
}

/// Writes `bytes` to `path` through a temporary file and a rename.
pub fn write(path: &Path, bytes: &[u8]) -> io::Result<()> {
    let tmp = temporary(path);
    std::fs::write(&tmp, bytes)?;
    std::fs::rename(&tmp, path)
}
