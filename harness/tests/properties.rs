//! Property tests of case files and runs (issue 12): generated valid cases
//! (steady and cycle, every table and data-file kind) and their mutations
//! into invalid ones. No input panics; an invalid one gives one error line
//! naming the file and the key (or the line); a valid one converges within
//! its tolerances, writing only finite numbers, or fails with a typed
//! solver error. Small grids and few cases keep the suite to seconds.
//! `regressions` replays the inputs the fuzz targets (`fuzz/`) found.

#[path = "properties/cases.rs"]
mod cases;
#[path = "properties/data_files.rs"]
mod data_files;
#[path = "properties/invalid.rs"]
mod invalid;
#[path = "properties/regressions.rs"]
mod regressions;
#[path = "properties/runs.rs"]
mod runs;

use core::sync::atomic::{AtomicUsize, Ordering};
use std::path::PathBuf;

/// An error and its causes on one line, `a: b: c`, as `bigend` prints it.
pub fn one_line(e: &dyn core::error::Error) -> String {
    let mut line = e.to_string();
    let mut source = e.source();
    while let Some(s) = source {
        line += &format!(": {s}");
        source = s.source();
    }
    line
}

/// A fresh folder under the target's temporary directory.
pub fn scratch(what: &str) -> PathBuf {
    static NEXT: AtomicUsize = AtomicUsize::new(0);
    let n = NEXT.fetch_add(1, Ordering::Relaxed);
    std::env::temp_dir().join(format!("bigend-prop-{what}-{}-{n}", std::process::id()))
}
