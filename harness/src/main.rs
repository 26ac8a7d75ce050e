//! The `bigend` command; see [`bigend_harness::cli`].

use std::process::ExitCode;

use clap::Parser;

use bigend_harness::cli::{Cli, execute};
use bigend_harness::{Error, interrupt};

fn main() -> ExitCode {
    // Without the handler Ctrl-C still ends the run at once; outputs are
    // written atomically either way.
    let _ = interrupt::install();
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            // `{:#}` prints the cause chain on one line: `<file>: <key>: <cause>`.
            eprintln!("error: {e:#}");
            match e.downcast_ref::<Error>() {
                Some(Error::Interrupted { .. }) => ExitCode::from(interrupt::EXIT_STATUS),
                _ => ExitCode::FAILURE,
            }
        }
    }
}

fn run() -> anyhow::Result<()> {
    let cli = Cli::parse();
    execute(&cli, &mut std::io::stdout().lock())?;
    Ok(())
}
