//! Where the data files read while a case is validated come from: the file
//! system ([`Disk`]), or memory ([`MemoryFiles`]: tests and fuzzing, which
//! validate a case and its CSV tables without touching the disk).

use std::collections::HashMap;
use std::io;
use std::path::{Path, PathBuf};

/// A source of a case's data files (the cycle load's CSV tables), by path
/// as resolved against the case file's folder.
pub trait DataFiles {
    /// The text of `file`.
    ///
    /// # Errors
    /// The I/O error of a file that cannot be read.
    fn read(&self, file: &Path) -> io::Result<String>;
}

/// The file system.
#[derive(Debug, Clone, Copy, Default)]
pub struct Disk;

impl DataFiles for Disk {
    /// Reads `file`, refusing one above [`crate::input::DATA_FILE_LIMIT`].
    fn read(&self, file: &Path) -> io::Result<String> {
        crate::input::read_text(file, crate::input::DATA_FILE_LIMIT)
    }
}

/// Files held in memory by path; any other path is not found.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct MemoryFiles {
    files: HashMap<PathBuf, String>,
}

impl MemoryFiles {
    /// No files.
    pub fn new() -> Self {
        Self::default()
    }

    /// These files with `path` holding `text`.
    pub fn with(mut self, path: impl Into<PathBuf>, text: impl Into<String>) -> Self {
        self.files.insert(path.into(), text.into());
        self
    }
}

impl DataFiles for MemoryFiles {
    fn read(&self, file: &Path) -> io::Result<String> {
        self.files
            .get(file)
            .cloned()
            .ok_or_else(|| io::Error::new(io::ErrorKind::NotFound, "No such file in memory"))
    }
}
