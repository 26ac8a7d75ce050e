//! Case files: TOML parsing and validation.
//!
//! A case file is read in two passes:
//!
//! 1. **Parsing** into raw tables (`serde` + `toml`, every table with
//!    `deny_unknown_fields`, every key optional at this stage). Syntax errors,
//!    unknown keys and wrong types are reported here, with the key path taken
//!    from [`serde_path_to_error`].
//! 2. **Validation** into a [`Case`]: required keys, finiteness, ranges and
//!    consistency, each problem reported as a [`CaseIssue`] naming the key
//!    path (`bearing.radial_clearance`, `supply[1].diameter`, …). A cycle
//!    case's CSV data (cylinder pressure or load diagram) is read and
//!    validated here too, relative to a data folder (the case file's for
//!    [`Case::load`]); a problem in it is reported at the key that names the
//!    file, with the file and its line in the message
//!    (`load.cylinder_pressure: data/p.csv line 7: crank angles must increase …`).
//!
//! The keys, their units and defaults are documented in `docs/cases.md`.

mod checks;
mod curve;
mod cycle;
mod damage;
mod elastic;
mod files;
mod input;
mod issue;
mod parse;
mod plugins;
mod raw;
mod surface;
mod validate;

#[cfg(test)]
pub(crate) mod tests;

use std::path::Path;

pub use curve::{CYCLE_DEG, CurveIssue, CycleCurve};
pub use cycle::{
    CycleInput, DIAGRAM_COLUMNS, EngineInput, INTEGRATORS, Integrator, LoadInput, MAX_CYCLES,
    MAX_STEP_HALVINGS, MAX_STEPS_PER_CYCLE, MAX_WEAR_UPDATES, OMEGA_REL_COLUMN, PRESSURE_COLUMNS,
    RelativeSpeed, WearUpdate, integrator_name,
};
pub use damage::{DAMAGE_LAWS, DamageInput, DamageLaw, FrettingInput};
pub use elastic::{ELASTIC_MODELS, ElasticInput, MAX_RING_ORDER, Reduction};
pub use files::{DataFiles, Disk, MemoryFiles};
pub use input::{
    BearingInput, CaseKind, GridSize, MAX_AXIAL, MAX_CIRCUMFERENTIAL, Profile, SolverInput,
    SteadyInput, SteadyTarget, SupplyInput, SupplyKind, Thermal,
};
pub use issue::{CaseIssue, fmt_number};
pub(crate) use issue::{escape_controls, two_digit_exponent};
pub use plugins::{
    AUTO_MULTIGRID_NODES, Asperity, CAVITATED_SHEAR_CHOICES, COUETTE_SCHEMES, Cavitation,
    ELASTIC_COUPLINGS, F52_CHOICES, FlowFactorModel, Linear, PAIR_FUNCTIONS, Plugin,
    ROUGH_SURFACE_CHOICES, RoughSurfaces, SURFACE_KEYS, couette_name, elastic_coupling_name,
    pair_function_name, parse_couette, parse_elastic_coupling, parse_pair_function,
};
pub use surface::{FlowFactorInput, GreenwoodTrippInput, LinearInput, SurfaceInput};

use crate::error::Error;

/// A validated case.
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    /// Case name (also the default output folder `out/<name>`).
    pub name: String,
    /// What the case computes.
    pub kind: CaseKind,
    /// Bearing geometry and boundary data.
    pub bearing: BearingInput,
    /// Lubricant dynamic viscosity, Pa s.
    pub viscosity: f64,
    /// Film grid.
    pub grid: GridSize,
    /// Cavitation formulation.
    pub cavitation: Cavitation,
    /// Asperity contact model.
    pub asperity: Asperity,
    /// Average-flow model of the film.
    pub flow_factors: FlowFactorModel,
    /// Surface data: asperity and flow-factor model parameters and friction settings.
    pub surface: SurfaceInput,
    /// Solver settings.
    pub solver: SolverInput,
    /// The steady operating point (`Some` exactly for `kind = "steady"`).
    pub steady: Option<SteadyInput>,
    /// The engine cycle (`Some` exactly for `kind = "cycle"`).
    pub cycle: Option<CycleInput>,
    /// Supply regions, at most [`MAX_SUPPLIES`](bigend_kernel::supply::MAX_SUPPLIES).
    pub supplies: Vec<SupplyInput>,
    /// The compliance of bore and pin (`[elastic]`).
    pub elastic: ElasticInput,
    /// Imported bore shape (`bearing.profile.shape`, CSV `theta_deg,z_m,dh_m`),
    /// resolved against the case file's folder.
    pub bore_shape: Option<std::path::PathBuf>,
    /// The damage laws observing a cycle run and the fretting history (`model.damage`, `[damage]`).
    pub damage: DamageInput,
}

impl Case {
    /// Reads and validates the case file at `path`; the data files of a
    /// cycle case are read relative to the case file's folder.
    ///
    /// # Errors
    /// [`Error::Read`] if the file cannot be read, [`Error::Invalid`] naming
    /// the key path of the first problem found.
    pub fn load(path: &Path) -> Result<Self, Error> {
        Self::load_for(path, &[])
    }

    /// Reads and validates the case file at `path` for runs with its own
    /// asperity and flow-factor models and, in addition, every plug-in in
    /// `also` (the `--asperity` and `--flow-factors` values of `bigend
    /// compare`): the `[surface]` keys of those plug-ins are accepted, and
    /// required, too.
    ///
    /// # Errors
    /// As [`Case::load`].
    pub fn load_for(path: &Path, also: &[Plugin]) -> Result<Self, Error> {
        let text =
            crate::input::read_text(path, crate::input::CASE_FILE_LIMIT).map_err(|source| {
                Error::Read {
                    file: path.to_path_buf(),
                    source,
                }
            })?;
        let dir = path.parent().unwrap_or_else(|| Path::new(""));
        Self::from_toml_in_for(&text, dir, also).map_err(|issue| Error::invalid(path, issue))
    }

    /// Parses and validates a case from TOML text; the data files of a cycle
    /// case are read relative to the current directory.
    ///
    /// # Errors
    /// The first problem found, with its key path.
    pub fn from_toml(text: &str) -> Result<Self, CaseIssue> {
        Self::from_toml_for(text, &[])
    }

    /// [`Case::from_toml`] with the data files of a cycle case read relative
    /// to the folder `dir`.
    ///
    /// # Errors
    /// The first problem found, with its key path.
    pub fn from_toml_in(text: &str, dir: &Path) -> Result<Self, CaseIssue> {
        Self::from_toml_in_for(text, dir, &[])
    }

    /// [`Case::from_toml`] for runs with the case's own plug-ins and every
    /// plug-in in `also` ([`Case::load_for`]).
    ///
    /// # Errors
    /// The first problem found, with its key path.
    pub fn from_toml_for(text: &str, also: &[Plugin]) -> Result<Self, CaseIssue> {
        Self::from_toml_in_for(text, Path::new(""), also)
    }

    /// [`Case::from_toml_in`] for runs with the case's own plug-ins and every
    /// plug-in in `also` ([`Case::load_for`]).
    ///
    /// # Errors
    /// The first problem found, with its key path.
    pub fn from_toml_in_for(text: &str, dir: &Path, also: &[Plugin]) -> Result<Self, CaseIssue> {
        Self::from_toml_with(text, dir, also, &Disk)
    }

    /// [`Case::from_toml_in_for`] with the data files read from `files`
    /// instead of the disk ([`MemoryFiles`]: a case validated without the
    /// file system, as the property tests and the fuzz targets do).
    ///
    /// # Errors
    /// The first problem found, with its key path.
    pub fn from_toml_with(
        text: &str,
        dir: &Path,
        also: &[Plugin],
        files: &dyn DataFiles,
    ) -> Result<Self, CaseIssue> {
        validate::validate(parse::parse(text)?, also, dir, files)
    }
}
