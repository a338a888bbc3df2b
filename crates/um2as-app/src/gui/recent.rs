//! The recently opened files, newest first; persisted with the [`super::Settings`].

use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Recently opened trial files, newest first, without repeats.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(transparent)]
pub struct RecentFiles(Vec<PathBuf>);

impl RecentFiles {
    /// How many files are remembered.
    pub const MAX: usize = 10;

    /// Puts `path` first, dropping an older entry for the same path and the oldest beyond
    /// [`Self::MAX`].
    pub fn add(&mut self, path: &Path) {
        let path = path.canonicalize().unwrap_or_else(|_| path.to_owned());
        self.0.retain(|p| *p != path);
        self.0.insert(0, path);
        self.0.truncate(Self::MAX);
    }

    /// Forgets every file.
    pub fn clear(&mut self) {
        self.0.clear();
    }

    /// The files, newest first.
    pub fn iter(&self) -> impl Iterator<Item = &Path> {
        self.0.iter().map(PathBuf::as_path)
    }

    /// True when no file is remembered.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
}
