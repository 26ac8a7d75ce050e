//! The named choices of a case file: the plug-in enums (cavitation
//! formulation, asperity model, flow-factor model), [`Plugin`] and
//! [`SURFACE_KEYS`], the choice tables of `[surface]`, the Couette schemes
//! and the pair functions.

use bigend_formulations::greenwood_tripp::{F52, GreenwoodTripp};
use bigend_formulations::linear::sparse_lu::SparseLu;
use bigend_formulations::linear::{BlockCyclic, LinearSolver};
use bigend_formulations::multigrid::Multigrid;
use bigend_formulations::{Complementarity, LinearContact, PTheta};
use bigend_kernel::KernelError;
use bigend_kernel::bearing::CavitatedShear;
use bigend_kernel::film::{CouetteScheme, ElasticCoupling, PairFunction};
use bigend_kernel::flow_factors::{FlowFactors, GammaRule, RoughSurface};
use bigend_kernel::models::{AsperityModel, CavitationModel, NoContact};

/// The cavitation formulation (`model.cavitation`).
///
/// Adding a formulation: a variant here, its entry in [`Cavitation::ALL`] and
/// [`Cavitation::name`], and one arm in [`crate::solve::solve_steady`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Cavitation {
    /// Complementarity pair conditions with Newton's method
    /// ([`bigend_formulations::Complementarity`]).
    Complementarity,
    /// Elrod–Adams p-θ with node switching, multigrid cycles
    /// ([`bigend_formulations::PTheta`]).
    PTheta,
}

impl Cavitation {
    /// Every known formulation.
    pub const ALL: [Self; 2] = [Self::Complementarity, Self::PTheta];

    /// The name used in case files (the model's `CavitationModel::NAME`).
    pub fn name(self) -> &'static str {
        match self {
            Self::Complementarity => <Complementarity as CavitationModel<f64>>::NAME,
            Self::PTheta => <PTheta as CavitationModel<f64>>::NAME,
        }
    }

    /// The formulation called `name`, if any.
    pub fn from_name(name: &str) -> Option<Self> {
        find_named(&Self::ALL, Self::name, name)
    }

    /// The known names, comma-separated (for error messages).
    pub fn known_names() -> String {
        join_names(&Self::ALL, Self::name)
    }

    /// The formulation called `name`, or the one-line message used for an
    /// unknown name in case files (`model.cavitation`) and on the command
    /// line (`--cavitation`).
    ///
    /// # Errors
    /// `unknown formulation "foo" (known: complementarity, p-theta)`.
    pub fn parse(name: &str) -> Result<Self, String> {
        parse_named(&Self::ALL, Self::name, "formulation", name)
    }
}

/// The linear solver of the complementarity Newton (`solver.linear`).
///
/// Adding a solver: a variant here, its entry in [`Linear::ALL`] and
/// [`Linear::name`], and one arm in [`crate::setup::with_cavitation`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Linear {
    /// [`Linear::BlockCyclic`] up to [`AUTO_MULTIGRID_NODES`] nodes, else
    /// [`Linear::Multigrid`].
    #[default]
    Auto,
    /// Dense block-cyclic LU, direct ([`bigend_formulations::linear::BlockCyclic`]).
    BlockCyclic,
    /// Aggregation multigrid preconditioning GMRES
    /// ([`bigend_formulations::multigrid::Multigrid`]).
    Multigrid,
    /// faer's supernodal sparse LU with a nested-dissection ordering of the
    /// grid, direct, its factors reused as a GMRES preconditioner
    /// ([`bigend_formulations::linear::sparse_lu::SparseLu`]).
    SparseLu,
}

/// Grids of more nodes than this run on multigrid under `solver.linear =
/// "auto"`: the crossover measured on the default bearing (cold steady
/// solves, docs/performance.md).
pub const AUTO_MULTIGRID_NODES: usize = 1024;

impl Linear {
    /// Every choice.
    pub const ALL: [Self; 4] = [
        Self::Auto,
        Self::BlockCyclic,
        Self::Multigrid,
        Self::SparseLu,
    ];

    /// The name used in case files (the solver's `LinearSolver::NAME`).
    pub fn name(self) -> &'static str {
        match self {
            Self::Auto => "auto",
            Self::BlockCyclic => <BlockCyclic as LinearSolver<f64>>::NAME,
            Self::Multigrid => <Multigrid as LinearSolver<f64>>::NAME,
            Self::SparseLu => <SparseLu as LinearSolver<f64>>::NAME,
        }
    }

    /// The solver this choice runs on a grid of `nodes` nodes (never `Auto`).
    pub fn resolve(self, nodes: usize) -> Self {
        match self {
            Self::Auto if nodes > AUTO_MULTIGRID_NODES => Self::Multigrid,
            Self::Auto => Self::BlockCyclic,
            other => other,
        }
    }

    /// The choice called `name`, or the one-line message for an unknown name
    /// (`solver.linear`, `--linear`).
    ///
    /// # Errors
    /// `unknown linear solver "foo" (known: auto, block-cyclic, multigrid, sparse-lu)`.
    pub fn parse(name: &str) -> Result<Self, String> {
        parse_named(&Self::ALL, Self::name, "linear solver", name)
    }
}

/// The pair functions of the complementarity Newton (`solver.pair_function`).
pub const PAIR_FUNCTIONS: [PairFunction; 2] =
    [PairFunction::Minimum, PairFunction::FischerBurmeister];

/// The name of `pair` in case files: `"min"` or `"fischer-burmeister"`.
pub fn pair_function_name(pair: PairFunction) -> &'static str {
    match pair {
        PairFunction::Minimum => "min",
        PairFunction::FischerBurmeister => "fischer-burmeister",
    }
}

/// The pair function called `name`, or the one-line message for an unknown name.
///
/// # Errors
/// `unknown pair function "foo" (known: min, fischer-burmeister)`.
pub fn parse_pair_function(name: &str) -> Result<PairFunction, String> {
    parse_named(&PAIR_FUNCTIONS, pair_function_name, "pair function", name)
}

/// The elastic couplings, in the order their names are listed in messages.
pub const ELASTIC_COUPLINGS: [ElasticCoupling; 2] =
    [ElasticCoupling::Monolithic, ElasticCoupling::Partitioned];

/// The name of `coupling` in case files: `"monolithic"` or `"partitioned"`.
pub fn elastic_coupling_name(coupling: ElasticCoupling) -> &'static str {
    match coupling {
        ElasticCoupling::Monolithic => "monolithic",
        ElasticCoupling::Partitioned => "partitioned",
    }
}

/// The elastic coupling called `name`, or the one-line message for an unknown name.
///
/// # Errors
/// `unknown elastic coupling "foo" (known: monolithic, partitioned)`.
pub fn parse_elastic_coupling(name: &str) -> Result<ElasticCoupling, String> {
    parse_named(
        &ELASTIC_COUPLINGS,
        elastic_coupling_name,
        "elastic coupling",
        name,
    )
}

/// The asperity contact model (`model.asperity`).
///
/// Adding a model: a variant here, its entry in [`Asperity::ALL`],
/// [`Asperity::name`] and [`Plugin::ALL`], its keys in [`SURFACE_KEYS`] and
/// in the validation of `[surface]`, and one arm in [`crate::setup::Contact`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Asperity {
    /// Smooth surfaces, no contact ([`bigend_kernel::models::NoContact`]).
    None,
    /// Greenwood–Tripp contact of Gaussian rough surfaces
    /// ([`bigend_formulations::greenwood_tripp::GreenwoodTripp`]).
    GreenwoodTripp,
    /// Linear complementarity contact with a threshold and a contact
    /// stiffness ([`bigend_formulations::LinearContact`]).
    Linear,
}

impl Asperity {
    /// Every known model, in the order of the docs.
    pub const ALL: [Self; 3] = [Self::None, Self::GreenwoodTripp, Self::Linear];

    /// The name used in case files (the model's `AsperityModel::NAME`).
    pub fn name(self) -> &'static str {
        match self {
            Self::None => <NoContact as AsperityModel<f64>>::NAME,
            Self::GreenwoodTripp => <GreenwoodTripp<f64> as AsperityModel<f64>>::NAME,
            Self::Linear => <LinearContact<f64> as AsperityModel<f64>>::NAME,
        }
    }

    /// The model called `name`, if any.
    pub fn from_name(name: &str) -> Option<Self> {
        find_named(&Self::ALL, Self::name, name)
    }

    /// The known names, comma-separated (for error messages).
    pub fn known_names() -> String {
        join_names(&Self::ALL, Self::name)
    }

    /// The model called `name`, or the one-line message used for an unknown
    /// name in case files (`model.asperity`) and on the command line
    /// (`--asperity`).
    ///
    /// # Errors
    /// `unknown asperity model "foo" (known: none, greenwood-tripp, linear)`.
    pub fn parse(name: &str) -> Result<Self, String> {
        parse_named(&Self::ALL, Self::name, "asperity model", name)
    }
}

/// The average-flow model of the film (`model.flow_factors`).
///
/// Adding a model: a variant here, its entry in [`FlowFactorModel::ALL`],
/// [`FlowFactorModel::name`] and [`Plugin::ALL`], its keys in
/// [`SURFACE_KEYS`] and in the validation of `[surface]`, and its arm in
/// [`crate::setup::average_flow`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FlowFactorModel {
    /// Smooth film: the plain Reynolds equation, smooth-film shear.
    None,
    /// Patir–Cheng average Reynolds equation with pressure and shear flow
    /// factors, the Wu–Zheng mean gap and the shear-stress factors
    /// ([`bigend_kernel::flow_factors::FlowFactors`]).
    PatirCheng,
}

impl FlowFactorModel {
    /// Every known model, in the order of the docs.
    pub const ALL: [Self; 2] = [Self::None, Self::PatirCheng];

    /// The name used in case files.
    pub fn name(self) -> &'static str {
        match self {
            Self::None => "none",
            Self::PatirCheng => "patir-cheng",
        }
    }

    /// The model called `name`, if any.
    pub fn from_name(name: &str) -> Option<Self> {
        find_named(&Self::ALL, Self::name, name)
    }

    /// The known names, comma-separated (for error messages).
    pub fn known_names() -> String {
        join_names(&Self::ALL, Self::name)
    }

    /// The model called `name`, or the one-line message used for an unknown
    /// name in case files (`model.flow_factors`) and on the command line
    /// (`--flow-factors`).
    ///
    /// # Errors
    /// `unknown flow-factor model "foo" (known: none, patir-cheng)`.
    pub fn parse(name: &str) -> Result<Self, String> {
        parse_named(&Self::ALL, Self::name, "flow-factor model", name)
    }
}

/// A plug-in choice of a case that may use `[surface]` keys: an asperity
/// model (`model.asperity`) or a flow-factor model (`model.flow_factors`).
///
/// [`SURFACE_KEYS`] lists, per key, the plug-ins that use it, across both
/// axes; a case runs one plug-in per axis (its own), and `bigend compare`
/// may add more ([`Case::load_for`](super::Case::load_for)).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Plugin {
    /// An asperity contact model.
    Asperity(Asperity),
    /// An average-flow model.
    FlowFactors(FlowFactorModel),
}

impl Plugin {
    /// Every plug-in, asperity models first, in the order of the docs.
    pub const ALL: [Self; 5] = [
        Self::Asperity(Asperity::None),
        Self::Asperity(Asperity::GreenwoodTripp),
        Self::Asperity(Asperity::Linear),
        Self::FlowFactors(FlowFactorModel::None),
        Self::FlowFactors(FlowFactorModel::PatirCheng),
    ];

    /// The case key that chooses it (`model.asperity`, `model.flow_factors`).
    pub fn case_key(self) -> &'static str {
        match self {
            Self::Asperity(_) => "model.asperity",
            Self::FlowFactors(_) => "model.flow_factors",
        }
    }

    /// The `bigend compare` option that runs it (`--asperity`, `--flow-factors`).
    pub fn option(self) -> &'static str {
        match self {
            Self::Asperity(_) => "--asperity",
            Self::FlowFactors(_) => "--flow-factors",
        }
    }

    /// Its name in case files.
    pub fn name(self) -> &'static str {
        match self {
            Self::Asperity(a) => a.name(),
            Self::FlowFactors(f) => f.name(),
        }
    }

    /// What it is, for messages: `asperity model "linear"`.
    pub fn describe(self) -> String {
        let what = match self {
            Self::Asperity(_) => "asperity model",
            Self::FlowFactors(_) => "flow-factor model",
        };
        format!("{what} {:?}", self.name())
    }

    /// Whether it needs a `[surface]` table (every plug-in but the smooth ones).
    pub fn needs_surface(self) -> bool {
        !matches!(
            self,
            Self::Asperity(Asperity::None) | Self::FlowFactors(FlowFactorModel::None)
        )
    }
}

/// Every `[surface]` key with the plug-ins ([`Plugin`]: asperity and
/// flow-factor models) that use it; an empty list: every case, smooth
/// surfaces included. A key given in a case that runs none of its plug-ins is
/// rejected.
pub const SURFACE_KEYS: &[(&str, &[Plugin])] = {
    const GT: Plugin = Plugin::Asperity(Asperity::GreenwoodTripp);
    const LIN: Plugin = Plugin::Asperity(Asperity::Linear);
    const PC: Plugin = Plugin::FlowFactors(FlowFactorModel::PatirCheng);
    const ROUGH: &[Plugin] = &[GT, PC];
    const GT_ONLY: &[Plugin] = &[GT];
    &[
        ("roughness", ROUGH),
        ("asperity_radius", GT_ONLY),
        ("asperity_density", GT_ONLY),
        ("roughness_parameter", GT_ONLY),
        ("pattern_ratio", ROUGH),
        ("rough_surface", &[PC]),
        ("elastic_modulus_journal", GT_ONLY),
        ("poisson_ratio_journal", GT_ONLY),
        ("elastic_modulus_bore", GT_ONLY),
        ("poisson_ratio_bore", GT_ONLY),
        ("f52", GT_ONLY),
        ("contact_threshold", &[LIN]),
        ("contact_stiffness", &[LIN]),
        ("boundary_friction", &[GT, LIN]),
        ("cavitated_shear", &[]),
    ]
};

/// Which surfaces are rough (`surface.rough_surface`), for the shear flow
/// and shear-stress factors of [`FlowFactorModel::PatirCheng`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RoughSurfaces {
    /// Both, with the same pattern and equal variance
    /// ([`FlowFactors::equal_surfaces`]: `φ_s = φ_fs = 0`).
    Both,
    /// Only the moving journal ([`RoughSurface::Surface1`]).
    Journal,
    /// Only the bore ([`RoughSurface::Surface2`]).
    Bore,
}

/// The `surface.rough_surface` choices, in the order of the docs.
pub const ROUGH_SURFACE_CHOICES: [(RoughSurfaces, &str); 3] = [
    (RoughSurfaces::Both, "both"),
    (RoughSurfaces::Journal, "journal"),
    (RoughSurfaces::Bore, "bore"),
];

impl RoughSurfaces {
    /// The name used in case files.
    pub fn name(self) -> &'static str {
        ROUGH_SURFACE_CHOICES
            .into_iter()
            .find(|&(r, _)| r == self)
            .map_or("", |(_, n)| n)
    }

    /// The kernel's flow factors for these rough surfaces with pattern `gamma`
    /// (table rule: `γ` clamped to `[1/9, 9]`).
    ///
    /// # Errors
    /// The kernel's error for a `gamma` that is not positive and finite.
    pub fn factors(self, gamma: f64) -> Result<FlowFactors<f64>, KernelError> {
        match self {
            Self::Both => FlowFactors::equal_surfaces(gamma, GammaRule::Table),
            Self::Journal => {
                FlowFactors::one_rough_surface(gamma, RoughSurface::Surface1, GammaRule::Table)
            }
            Self::Bore => {
                FlowFactors::one_rough_surface(gamma, RoughSurface::Surface2, GammaRule::Table)
            }
        }
    }
}

/// The `surface.f52` choices, in the order of the docs.
pub const F52_CHOICES: [(F52, &str); 2] = [(F52::Exact, "exact"), (F52::SeedFit, "seed-fit")];

/// The `surface.cavitated_shear` choices, in the order of the docs.
pub const CAVITATED_SHEAR_CHOICES: [(CavitatedShear, &str); 2] = [
    (CavitatedShear::ScaledByContent, "content"),
    (CavitatedShear::FullFilm, "full-film"),
];

/// Every Couette scheme (`solver.couette`), in the order of the docs.
pub const COUETTE_SCHEMES: [CouetteScheme; 2] = [CouetteScheme::Centred, CouetteScheme::Upwind];

/// The name of a Couette scheme in case files (`"centred"`, `"upwind"`).
pub fn couette_name(scheme: CouetteScheme) -> &'static str {
    match scheme {
        CouetteScheme::Centred => "centred",
        CouetteScheme::Upwind => "upwind",
    }
}

/// The Couette scheme called `name`, or the one-line message used for an
/// unknown name in case files (`solver.couette`) and on the command line
/// (`--couette`).
///
/// # Errors
/// `unknown scheme "foo" (known: centred, upwind)`.
pub fn parse_couette(name: &str) -> Result<CouetteScheme, String> {
    parse_named(&COUETTE_SCHEMES, couette_name, "scheme", name)
}

/// The value called `name` in a choice table of `(value, name)` pairs, or the
/// one-line message for an unknown name: `unknown <what> "foo" (known: a, b)`.
pub(super) fn parse_choice<T: Copy>(
    table: &[(T, &'static str)],
    what: &str,
    name: &str,
) -> Result<T, String> {
    parse_named(table, |(_, n)| n, what, name).map(|(value, _)| value)
}

/// The entry of `all` whose name (`name_of`) is `name`, if any.
fn find_named<T: Copy>(all: &[T], name_of: impl Fn(T) -> &'static str, name: &str) -> Option<T> {
    all.iter().copied().find(|&x| name_of(x) == name)
}

/// The names of `all` (`name_of`), comma-separated (for error messages).
fn join_names<T: Copy>(all: &[T], name_of: impl Fn(T) -> &'static str) -> String {
    all.iter()
        .map(|&x| name_of(x))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The entry of `all` called `name`, or the one-line message for an unknown
/// name: `unknown <what> "foo" (known: <the names of all>)`.
fn parse_named<T: Copy>(
    all: &[T],
    name_of: impl Fn(T) -> &'static str + Copy,
    what: &str,
    name: &str,
) -> Result<T, String> {
    find_named(all, name_of, name).ok_or_else(|| {
        format!(
            "unknown {what} {name:?} (known: {})",
            join_names(all, name_of)
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plugins() {
        for p in Plugin::ALL {
            let (table, key) = p.case_key().split_once('.').unwrap();
            assert_eq!(table, "model");
            // The compare option is the case key, kebab-cased.
            assert_eq!(p.option(), format!("--{}", key.replace('_', "-")));
        }
        assert_eq!(
            Plugin::ALL.map(Plugin::needs_surface),
            [false, true, true, false, true]
        );
        // Every plug-in named in SURFACE_KEYS needs a [surface] table.
        for &(name, plugins) in SURFACE_KEYS {
            assert!(plugins.iter().all(|p| p.needs_surface()), "{name}");
        }
        for m in FlowFactorModel::ALL {
            assert_eq!(FlowFactorModel::parse(m.name()), Ok(m));
        }
        for (r, name) in ROUGH_SURFACE_CHOICES {
            assert_eq!(r.name(), name);
        }
    }
}
