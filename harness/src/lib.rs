//! # bigend-harness
//!
//! The std harness of bigend: case files, runs, reports and the `bigend`
//! command.
//!
//! * [`case`]: TOML case files, parsed with `serde` and validated into a
//!   [`case::Case`]; every problem names its key path.
//! * [`setup`]: case → kernel objects (bearing data, supplies, operating
//!   point, start positions, asperity model, friction) and kernel errors →
//!   case keys.
//! * [`solve`]: the run-time choice of cavitation formulation and asperity
//!   model (one `match` level per plug-in axis) and the generic steady solve
//!   they dispatch to.
//! * [`cycle`]: running a cycle case with the kernel's stepper until the
//!   journal orbit repeats.
//! * [`cycle_report`]: a cycle run's `summary.json`, `timeseries.csv` and
//!   cycle-averaged pressure maps.
//! * [`report`]: `summary.json` and the result table.
//! * [`refine`]: grid refinement studies with observed orders.
//! * [`compare`]: one case under several formulations / schemes / asperity
//!   models, side by side.
//! * [`cli`]: the `bigend run` / `bigend refine` / `bigend compare` command line.
//! * [`error`]: the harness [`Error`] type.
//! * [`atomic`]: every output file written to a temporary file and renamed.
//! * [`interrupt`]: Ctrl-C stops a cycle run after the current step.
//! * [`input`]: reading input files within a size limit.
//!
//! Case-file keys are documented in `docs/cases.md`.
#![deny(missing_docs)]

pub mod atomic;
pub mod case;
pub mod cli;
pub mod compare;
mod csv_line;
pub mod cycle;
pub mod cycle_report;
pub mod damage;
pub mod elastic;
pub mod error;
pub mod input;
pub mod interrupt;
pub mod plots;
pub mod refine;
pub mod report;
pub mod run;
pub mod setup;
pub mod solve;
pub mod sweep;
pub mod verify;
pub mod vtk;

pub use case::Case;
pub use error::Error;
