//! The harness error type.
//!
//! Every variant displays as one line that starts with the file (or the
//! command-line option) it concerns; the underlying cause (I/O or kernel
//! error), where there is one, is the [`core::error::Error::source`] and is
//! not repeated in the message. The `bigend` binary prints the whole chain on
//! one line as `error: <file>: <key path>: <what is wrong>`, or
//! `error: --<option>: <what is wrong>`.

use std::io;
use std::path::{Path, PathBuf};

use crate::case::{CaseIssue, CaseKind};
use crate::solve::SolveError;

/// Errors of the harness.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A case file could not be read.
    #[error("{}: cannot read", file.display())]
    Read {
        /// The case file.
        file: PathBuf,
        /// The I/O error.
        source: io::Error,
    },
    /// A case file is invalid (syntax, unknown key, missing key, wrong type,
    /// value out of range).
    #[error("{}: {key}: {message}", file.display())]
    Invalid {
        /// The case file.
        file: PathBuf,
        /// Key path (`bearing.radial_clearance`) or source location.
        key: String,
        /// What is wrong.
        message: String,
    },
    /// A command-line value that does not parse.
    #[error("{message}")]
    Usage {
        /// What is wrong.
        message: String,
    },
    /// `bigend verify` found failing checks.
    #[error("{failed} of {checks} verification checks failed (see {})", report.display())]
    VerificationFailed {
        /// Failing checks.
        failed: usize,
        /// All checks.
        checks: usize,
        /// The report.
        report: PathBuf,
    },
    /// Sweep shards that cannot be merged.
    #[error("{}: {message}", file.display())]
    Merge {
        /// The shard's `sweep.csv` (or the output folder).
        file: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// The command cannot run a case of this kind (`bigend refine` on a
    /// `cycle` case: refine its grid by hand and compare the runs).
    #[error("{}: case.kind: `bigend refine` runs steady cases only, not {} cases", file.display(), kind.name())]
    NotImplemented {
        /// The case file.
        file: PathBuf,
        /// The case kind.
        kind: CaseKind,
    },
    /// The solve failed; `key` is the case key the failure is traced back to.
    #[error("{}: {key}{context}", file.display())]
    Solve {
        /// The case file.
        file: PathBuf,
        /// Key path of the input the failure is attributed to.
        key: String,
        /// Extra context such as the refinement level (empty or starting with a space).
        context: String,
        /// The kernel (or resource) error.
        source: SolveError,
    },
    /// A cycle run stopped on request (Ctrl-C, [`crate::interrupt`]) after
    /// the step ending at `crank_deg`; its outputs are written, marked
    /// `"status": "interrupted"`.
    #[error("{}: cycle{context}: interrupted after the step ending at crank angle {crank_deg:.3}° (cycle {cycle}); the results so far are written, marked \"status\": \"interrupted\"", file.display())]
    Interrupted {
        /// The case file.
        file: PathBuf,
        /// Crank angle at the end of the last committed step, degrees.
        crank_deg: f64,
        /// Its cycle.
        cycle: u32,
        /// Extra context such as the sweep point (empty or starting with a space).
        context: String,
    },
    /// An output file or folder could not be written.
    #[error("{}: cannot write", path.display())]
    Write {
        /// The file or folder.
        path: PathBuf,
        /// The I/O error.
        source: io::Error,
    },
    /// A command-line option has a bad value (`--cavitation foo`).
    #[error("{option}: {message}")]
    Argument {
        /// The option, with its dashes (`--cavitation`).
        option: String,
        /// What is wrong, one line.
        message: String,
    },
    /// Standard output could not be written (for example a closed pipe).
    #[error("cannot write to standard output")]
    Stdout(#[source] io::Error),
}

impl Error {
    /// A [`Error::Invalid`] for `issue` in `file`.
    pub fn invalid(file: &Path, issue: CaseIssue) -> Self {
        Self::Invalid {
            file: file.to_path_buf(),
            key: issue.key,
            message: issue.message,
        }
    }
}
