//! Ctrl-C (SIGINT, and SIGTERM): the first request stops a cycle run after
//! the step it is solving, which then writes what it has, marked
//! `"status": "interrupted"`; a second request ends the process at once
//! (exit status 130). Output files are written atomically
//! ([`crate::atomic`]), so even then none is left truncated.
//!
//! The `bigend` command installs the handler ([`install`]); a library
//! caller that does not never sees [`requested`] turn true.

use core::sync::atomic::{AtomicBool, Ordering};

/// Whether a stop was requested.
static REQUESTED: AtomicBool = AtomicBool::new(false);

/// The exit status of a run stopped by Ctrl-C (128 + SIGINT).
pub const EXIT_STATUS: u8 = 130;

/// Installs the Ctrl-C handler: the first signal sets [`requested`] and
/// says so on stderr, the second exits with [`EXIT_STATUS`].
///
/// # Errors
/// The handler cannot be installed (one is installed already).
pub fn install() -> Result<(), ctrlc::Error> {
    ctrlc::set_handler(|| {
        if REQUESTED.swap(true, Ordering::SeqCst) {
            std::process::exit(i32::from(EXIT_STATUS));
        }
        eprintln!(
            "\ninterrupt: stopping after the current step and writing the results so far (Ctrl-C again to stop at once)"
        );
    })
}

/// Whether a stop was requested (Ctrl-C).
pub fn requested() -> bool {
    REQUESTED.load(Ordering::SeqCst)
}
