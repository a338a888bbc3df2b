//! Opening trials and writing outputs, chosen by file extension; every output is written to a
//! temporary file beside its destination and renamed into place, and an output path equal to
//! an input path is refused, so no input is ever overwritten and no half-written file is left.

use std::io::Write;
use std::path::{Path, PathBuf};
use um2as_core::trial::Trial;

/// A file error, naming the file.
#[derive(Debug, thiserror::Error)]
pub enum FileError {
    /// The file could not be opened, read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The file's contents are malformed.
    #[error("{path}: {message}")]
    Parse {
        /// The file.
        path: PathBuf,
        /// The reader's error, with its line, field or byte offset.
        message: String,
    },
    /// The extension names no format um2as knows.
    #[error("{path}: unknown file type (expected {expected})")]
    UnknownFormat {
        /// The file.
        path: PathBuf,
        /// The known extensions.
        expected: &'static str,
    },
    /// The output would overwrite an input.
    #[error("{path}: refusing to overwrite an input file; choose another output path")]
    WouldOverwriteInput {
        /// The output path.
        path: PathBuf,
    },
}

/// Marker-trial formats, by extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TrialFormat {
    /// `.tdc`: [`um2as_core::io::tdc`].
    Tdc,
}

/// Known trial extensions, for messages.
pub const TRIAL_EXTENSIONS: &str = ".tdc";

impl TrialFormat {
    /// The format of a path, by its extension (case-insensitive).
    pub fn of(path: &Path) -> Option<Self> {
        match path.extension()?.to_str()?.to_ascii_lowercase().as_str() {
            "tdc" => Some(Self::Tdc),
            _ => None,
        }
    }
}

fn io_err(path: &Path) -> impl FnOnce(std::io::Error) -> FileError + '_ {
    move |source| FileError::Io { path: path.to_owned(), source }
}

/// Reads a trial from a file, by extension.
///
/// # Errors
/// [`FileError`] naming the file, with the reader's position.
pub fn load_trial(path: &Path) -> Result<Trial, FileError> {
    let format = TrialFormat::of(path)
        .ok_or_else(|| FileError::UnknownFormat { path: path.to_owned(), expected: TRIAL_EXTENSIONS })?;
    let bytes = std::fs::read(path).map_err(io_err(path))?;
    let parse = |message: String| FileError::Parse { path: path.to_owned(), message };
    match format {
        TrialFormat::Tdc => um2as_core::io::tdc::parse(&bytes).map_err(|e| parse(e.to_string())),
    }
}

/// Writes a trial to a file, by extension, atomically.
///
/// # Errors
/// [`FileError`] for an unknown extension, an output equal to an input, or an I/O failure.
pub fn save_trial(trial: &Trial, path: &Path, inputs: &[&Path]) -> Result<(), FileError> {
    let format = TrialFormat::of(path)
        .ok_or_else(|| FileError::UnknownFormat { path: path.to_owned(), expected: TRIAL_EXTENSIONS })?;
    write_atomically(path, inputs, |w| match format {
        TrialFormat::Tdc => um2as_core::io::tdc::write(trial, w),
    })
}

/// True when two paths name the same file (or would, once the output exists).
fn same_file(a: &Path, b: &Path) -> bool {
    match (a.canonicalize(), b.canonicalize()) {
        (Ok(x), Ok(y)) => x == y,
        _ => a == b,
    }
}

/// Writes `path` by calling `write` on a temporary file in the same folder, then renaming it
/// into place; the temporary file is removed on failure. Refuses a `path` equal to any input.
///
/// # Errors
/// [`FileError::WouldOverwriteInput`], or [`FileError::Io`] from creating, writing or renaming.
pub fn write_atomically(
    path: &Path,
    inputs: &[&Path],
    write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<(), FileError> {
    if inputs.iter().any(|i| same_file(i, path)) {
        return Err(FileError::WouldOverwriteInput { path: path.to_owned() });
    }
    let dir = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let tmp = dir.join(format!(".{name}.{}.tmp", std::process::id()));
    let result = (|| {
        let file = std::fs::File::create(&tmp)?;
        let mut w = std::io::BufWriter::with_capacity(1 << 20, file);
        write(&mut w)?;
        let file = w.into_inner().map_err(|e| e.into_error())?;
        file.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result.map_err(io_err(path))
}
