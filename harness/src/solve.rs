//! Running a steady case: the run-time choice of the plug-in models (one
//! `match` per plug-in axis) and the generic solve they dispatch to.
//!
//! ## Dispatch
//!
//! Each plug-in axis is one level of a chain of generic functions; each
//! level matches on the run-time choice of its axis and passes the chosen
//! compile-time model on to the next level:
//!
//! ```text
//! solve_steady        match case.cavitation  -> with_contact::<C>
//! with_contact::<C>   match Contact          -> solve_with::<C, A>
//! ```
//!
//! so every combination is one monomorphised [`solve_with`]`::<C, A>`, and
//! each arm only names its model. The next axis (the damage law) is one more
//! level: `with_contact` calls `with_damage::<C, A>`, which matches on the
//! damage law and calls `solve_with::<C, A, D>`.
//!
//! The flow-factor model (`model.flow_factors`) is not a level: the average
//! Reynolds equation is a run-time setting of the bearing
//! ([`setup::build_bearing`]), the same type with or without it.

use core::time::Duration;
use std::path::Path;
use std::time::Instant;

use bigend_kernel::bearing::SteadySolution;
use bigend_kernel::memory::MemReq;
use bigend_kernel::models::{AsperityModel, CavitationModel};
use bigend_kernel::workspace::Workspace;

use crate::elastic;
use bigend_kernel::{InputField, KernelError};

use crate::case::{
    Asperity, Case, CaseKind, Cavitation, FlowFactorModel, GridSize, Linear, SteadyInput,
    SteadyTarget,
};
use crate::error::Error;
use crate::setup::{self, CavitationJob, Contact, MissingSurface};

/// Default of `solver.memory_limit_gib`, the largest memory a run may
/// allocate for its solver (film fields and scratch) and its large per-node
/// data, GiB: well inside a 16 GiB machine, and room for about 7 million
/// nodes on the default linear solver (multigrid above 1024 nodes, about
/// 1.15 kB per node).
pub const DEFAULT_MEMORY_LIMIT_GIB: f64 = 8.0;

/// Why a solve failed.
#[derive(Debug, thiserror::Error)]
pub enum SolveError {
    /// The kernel reported an error.
    #[error(transparent)]
    Kernel(#[from] KernelError),
    /// A prescribed-load solve drove the journal into the bore wall: the
    /// load needs an eccentricity too close to 1.
    #[error(
        "the load balance reached the bore wall (eccentricity ratio -> 1): the load is too large for this bearing and speed"
    )]
    WallReached {
        /// The kernel's error (`InvalidInput { Eccentricity }` or `FilmCollapse`).
        kernel: KernelError,
    },
    /// The run would need more memory than `solver.memory_limit_gib`
    /// (checked before the solve starts).
    #[error(
        "grid {grid} needs {needed_gib:.1} GiB of memory{what} (limit solver.memory_limit_gib = {limit_gib} GiB); use a coarser grid, or solver.linear = \"multigrid\" (memory proportional to the node count), or raise solver.memory_limit_gib on a machine that has the memory"
    )]
    TooLarge {
        /// The grid.
        grid: GridSize,
        /// Memory needed, GiB.
        needed_gib: f64,
        /// The limit, GiB.
        limit_gib: f64,
        /// What needs it beyond the solver.
        what: MemoryUse,
    },
    /// The case has no `[surface]` data for its asperity model.
    #[error(transparent)]
    MissingSurface(#[from] MissingSurface),
    /// The case is of the other kind than the run asked for (a steady run of
    /// a cycle case, or a cycle run of a steady case).
    #[error("a {} case cannot be run this way", .0.name())]
    NotSteady(CaseKind),
    /// A data file of the case (compliance, bore shape) is unreadable or
    /// invalid; `key` is the case key that names it.
    #[error("{message}")]
    Input {
        /// The case key (`elastic.matrix`, `bearing.profile.shape`).
        key: String,
        /// What is wrong, naming the file and line.
        message: String,
    },
}

impl SolveError {
    /// The case key of an [`SolveError::Input`], if it is one.
    pub fn input_key(&self) -> Option<&str> {
        match self {
            Self::Input { key, .. } => Some(key),
            _ => None,
        }
    }
}

/// What a run needs memory for beyond the solver, for the message of
/// [`SolveError::TooLarge`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MemoryUse {
    /// The solver alone.
    Solver,
    /// The dense elastic matrix (`elastic.full`).
    DenseCompliance,
    /// The fields of every step kept for `--vtk`.
    Frames,
}

impl core::fmt::Display for MemoryUse {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            Self::Solver => "",
            Self::DenseCompliance => " with the dense elastic matrix (elastic.full)",
            Self::Frames => " with the kept fields (--vtk)",
        })
    }
}

/// The result of the load balance of a prescribed-load case.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Balance {
    /// Prescribed load vector, N.
    pub target_n: [f64; 2],
    /// Newton iterations on the journal position.
    pub iterations: u32,
    /// Final relative load residual `|W − W_target| / |W_target|`.
    pub load_residual: f64,
    /// Film solves in all (including Jacobian columns and line search).
    pub film_solves: u32,
    /// Film iterations (Newton iterations or sweeps) summed over all film solves.
    pub film_iterations: u32,
}

/// The elastic deformation of a solution and its iteration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Deformation {
    /// The compliance model (`elastic.model`).
    pub model: &'static str,
    /// Modes of a modal compliance (0 otherwise).
    pub modes: usize,
    /// Largest opening deflection `max δ`, m (`C (p + p_asp)`, without the bore shape).
    pub max_m: f64,
    /// Largest closing deflection `min δ`, m.
    pub min_m: f64,
    /// Iterations of the partitioned elastic iteration.
    pub iterations: u32,
    /// Its final residual `max |C f − δ| / c`.
    pub residual: f64,
}

impl Deformation {
    /// The deformation of `deflection` (m per node) solved with `data`,
    /// reported by `report`; `None` for a rigid bore.
    pub fn of(
        model: &'static str,
        data: &elastic::ElasticData,
        deflection: &[f64],
        report: &bigend_kernel::coupled::CoupledReport<f64>,
    ) -> Option<Self> {
        if data.elastic(None).compliance.is_rigid() {
            return None;
        }
        Some(Self {
            model,
            modes: data.modes(),
            max_m: deflection.iter().copied().fold(f64::MIN, f64::max),
            min_m: deflection.iter().copied().fold(f64::MAX, f64::min),
            iterations: report.elastic_iterations,
            residual: report.elastic_residual,
        })
    }
}

/// A solved steady case.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// The grid solved on.
    pub grid: GridSize,
    /// The formulation used.
    pub cavitation: Cavitation,
    /// The linear solver of the complementarity Newton (`None` for p-θ).
    pub linear: Option<Linear>,
    /// The asperity model used.
    pub asperity: Asperity,
    /// The average-flow model used.
    pub flow_factors: FlowFactorModel,
    /// The steady operating point solved.
    pub steady: SteadyInput,
    /// The film solution (at the equilibrium position for a prescribed load).
    pub solution: SteadySolution<f64>,
    /// Load-balance data, for a prescribed-load case.
    pub balance: Option<Balance>,
    /// The elastic deformation, for a case with a compliance.
    pub deformation: Option<Deformation>,
    /// The solved film fields, for maps and plots.
    pub fields: SteadyFields,
    /// Wall time of setup and solve.
    pub wall_time: Duration,
}

/// The film fields of a steady solution on the grid (nodes axial fastest).
#[derive(Debug, Clone, PartialEq)]
pub struct SteadyFields {
    /// Shell angle of each node column, degrees.
    pub theta_deg: Vec<f64>,
    /// Axial position of each node row, m.
    pub z_m: Vec<f64>,
    /// Film pressure per node, Pa.
    pub pressure_pa: Vec<f64>,
    /// Void fraction per node.
    pub void_fraction: Vec<f64>,
    /// Gap the film sees per node, m.
    pub gap_m: Vec<f64>,
    /// Asperity contact pressure per node, Pa.
    pub asperity_pressure_pa: Vec<f64>,
}

/// Solves the steady case `case` on `grid` with its cavitation formulation
/// and asperity model.
///
/// This is where the run-time names pick compile-time models (module docs):
/// the first level of the dispatch, on the cavitation formulation.
///
/// # Errors
/// The kernel's errors, [`SolveError::TooLarge`],
/// [`SolveError::MissingSurface`], or [`SolveError::NotSteady`] for a case
/// that is not steady.
pub fn solve_steady(case: &Case, grid: GridSize) -> Result<Outcome, SolveError> {
    let contact = Contact::of(case)?;
    setup::average_flow(case)?;
    setup::with_cavitation(
        case,
        grid,
        SteadyJob {
            case,
            grid,
            contact,
        },
    )
}

/// A steady solve waiting for its cavitation model.
struct SteadyJob<'c> {
    case: &'c Case,
    grid: GridSize,
    contact: Contact,
}

impl CavitationJob for SteadyJob<'_> {
    type Output = Result<Outcome, SolveError>;

    /// The second level of the dispatch: the asperity model.
    fn run<C: CavitationModel<f64>>(self, cavitation: C) -> Self::Output {
        let Self {
            case,
            grid,
            contact,
        } = self;
        match contact {
            Contact::None(a) => solve_with(case, grid, cavitation, a),
            Contact::GreenwoodTripp(a) => solve_with(case, grid, cavitation, a),
            Contact::Linear(a) => solve_with(case, grid, cavitation, a),
        }
    }
}

/// Solves the steady case `case` on `grid` with cavitation model
/// `cavitation` and asperity model `asperity` (the case's `model.cavitation`
/// and `model.asperity` are only recorded in the [`Outcome`]; its
/// `model.flow_factors` is a run-time setting of the bearing,
/// [`setup::build_bearing`]).
///
/// # Errors
/// The kernel's errors, [`SolveError::TooLarge`],
/// [`SolveError::MissingSurface`], or [`SolveError::NotSteady`] for a case
/// that is not steady.
pub fn solve_with<C: CavitationModel<f64>, A: AsperityModel<f64>>(
    case: &Case,
    grid: GridSize,
    cavitation: C,
    asperity: A,
) -> Result<Outcome, SolveError> {
    let start = Instant::now();
    let steady = case.steady.ok_or(SolveError::NotSteady(case.kind))?;
    let bearing = setup::build_bearing(case, grid, cavitation, asperity)?;
    let n = bearing.grid().len();
    let elastic_bytes = elastic_memory(case, n);
    check_memory(case, grid, n, MemReq::default(), elastic_bytes)?;
    let data = elastic::build(case, bearing.grid(), bearing.radius())?;
    // A steady case has no crank angle: its offset is the bore shape alone.
    let elastic = data.elastic(data.bore_shape.as_deref());
    let need = bearing.memory_with(&elastic);
    check_memory(case, grid, n, need, elastic_bytes)?;
    let mut ws = Workspace::with_memory(bearing.grid().len(), need);
    let (mut state, mut memory) = ws.split();
    let op = setup::operating_point(&steady);
    let c_op = bearing.clearance();
    let (solution, balance, report) = match steady.target {
        SteadyTarget::Position {
            eccentricity_ratio,
            angle_deg,
        } => {
            let e = setup::position_displacement(eccentricity_ratio, angle_deg, c_op);
            let eq = bearing.solve_position_with(&op, e, &elastic, &mut state, &mut memory)?;
            (eq.solution, None, eq.balance)
        }
        SteadyTarget::Load { load_n } => {
            let e0 = setup::load_start(load_n, c_op, op.journal_speed);
            let eq = bearing
                .solve_load_with(&op, load_n, e0, &elastic, &mut state, &mut memory)
                .map_err(|e| match e {
                    // The start point is valid, so an eccentricity error comes
                    // from the kernel's own iterates reaching the wall.
                    KernelError::InvalidInput {
                        field: InputField::Eccentricity,
                    }
                    | KernelError::FilmCollapse { .. } => SolveError::WallReached { kernel: e },
                    other => SolveError::Kernel(other),
                })?;
            let balance = Balance {
                target_n: load_n,
                iterations: eq.balance.iterations,
                load_residual: eq.balance.load_residual,
                film_solves: eq.balance.film_solves,
                film_iterations: eq.balance.film_iterations,
            };
            (eq.solution, Some(balance), eq.balance)
        }
    };
    let deformation = Deformation::of(case.elastic.name(), &data, &ws.deflection, &report);
    let g = bearing.grid();
    let p_ref = bearing.pressure_scale(&op);
    let fields = SteadyFields {
        theta_deg: (0..g.n_theta()).map(|i| g.theta(i).to_degrees()).collect(),
        z_m: (0..g.n_z()).map(|j| g.zeta(j) * bearing.radius()).collect(),
        pressure_pa: ws.pressure[..g.len()].iter().map(|p| p * p_ref).collect(),
        void_fraction: ws.void_fraction[..g.len()].to_vec(),
        gap_m: ws.gap[..g.len()].iter().map(|h| h * c_op).collect(),
        asperity_pressure_pa: ws.asperity_pressure[..g.len()].to_vec(),
    };
    Ok(Outcome {
        grid,
        cavitation: case.cavitation,
        linear: setup::linear_solver(case, grid),
        asperity: case.asperity,
        flow_factors: case.flow_factors,
        steady,
        solution,
        balance,
        deformation,
        fields,
        wall_time: start.elapsed(),
    })
}

/// Bytes of the dense film-grid compliance of `elastic.full = true` on
/// `nodes` nodes (`8 N²`; 0 for every other compliance, whose data grow
/// with the node or mode count, or with the imported file).
pub(crate) fn elastic_memory(case: &Case, nodes: usize) -> u128 {
    match &case.elastic {
        crate::case::ElasticInput::Import {
            reduction: elastic::modal::Reduction::Full,
            ..
        } => 8 * (nodes as u128).pow(2),
        _ => 0,
    }
}

/// Refuses a run on `grid` (`nodes` nodes) whose solver memory `memory`
/// (the film fields, pressure, void fraction, gap and asperity pressure,
/// and the scratch: scalars `f64`, indices `usize`, flags `u8`) and
/// `extra_bytes` of harness data (a dense compliance, kept frames) exceed
/// `solver.memory_limit_gib`, before anything of that size is allocated.
///
/// # Errors
/// [`SolveError::TooLarge`].
pub(crate) fn check_memory(
    case: &Case,
    grid: GridSize,
    nodes: usize,
    memory: MemReq,
    extra_bytes: u128,
) -> Result<(), SolveError> {
    let scalars = (4 * nodes as u128) + memory.reals as u128;
    let solver = scalars * 8 + memory.indices as u128 * 8 + memory.flags as u128;
    let bytes = solver + extra_bytes;
    let gib = f64::from(1u32 << 30);
    let limit_gib = case.solver.memory_limit_gib;
    if bytes as f64 > limit_gib * gib {
        return Err(SolveError::TooLarge {
            grid,
            needed_gib: bytes as f64 / gib,
            limit_gib,
            what: if elastic_memory(case, nodes) > 0 {
                MemoryUse::DenseCompliance
            } else if extra_bytes > 0 {
                MemoryUse::Frames
            } else {
                MemoryUse::Solver
            },
        });
    }
    Ok(())
}

/// [`solve_steady`] with its errors traced back to the case keys of `file`.
///
/// `context` is appended to the key path in error messages (for example
/// `" (refinement level 2, grid 240 x 80)"`).
///
/// # Errors
/// [`Error::Solve`].
pub fn run_steady(
    case: &Case,
    file: &Path,
    grid: GridSize,
    context: &str,
) -> Result<Outcome, Error> {
    solve_steady(case, grid).map_err(|source| Error::Solve {
        file: file.to_path_buf(),
        key: match &source {
            SolveError::Kernel(k) => setup::kernel_key(k, case),
            SolveError::WallReached { .. } => "steady.load_n".to_owned(),
            SolveError::TooLarge { .. } => "grid".to_owned(),
            SolveError::MissingSurface(_) => "surface".to_owned(),
            SolveError::NotSteady(_) => "case.kind".to_owned(),
            SolveError::Input { key, .. } => key.clone(),
        },
        context: context.to_owned(),
        source,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// No grid below 10⁶ nodes is refused for memory with the default linear
    /// solver (multigrid there, about 1.15 kB per node); the dense
    /// block-cyclic LU would need far more.
    #[test]
    fn a_million_nodes_fit_with_the_default_solver() {
        use bigend_formulations::Complementarity;
        use bigend_formulations::linear::BlockCyclic;
        use bigend_formulations::multigrid::Multigrid;
        use bigend_kernel::models::NoContact;
        let file = concat!(env!("CARGO_MANIFEST_DIR"), "/../fixtures/ld1-eps06.toml");
        let mut case = Case::load(Path::new(file)).unwrap();
        let grid = GridSize {
            circumferential: 2000,
            axial: 500,
        };
        case.grid = grid;
        assert_eq!(setup::linear_solver(&case, grid), Some(Linear::Multigrid));
        let nodes = grid.circumferential * grid.axial;
        let mg = setup::build_bearing(
            &case,
            grid,
            Complementarity::with_linear(Multigrid),
            NoContact,
        )
        .unwrap();
        let need = mg.memory();
        let bytes = need.reals as f64 * 8.0 / nodes as f64;
        assert!(bytes < 1200.0, "{bytes} bytes per node");
        assert!(check_memory(&case, grid, nodes, need, 0).is_ok());
        let dense = setup::build_bearing(
            &case,
            grid,
            Complementarity::with_linear(BlockCyclic),
            NoContact,
        )
        .unwrap();
        let e = check_memory(&case, grid, nodes, dense.memory(), 0).unwrap_err();
        assert!(e.to_string().contains("multigrid"), "{e}");
        // The default limit holds a 10⁶-node grid on a 24 GiB machine with room
        // to spare; the key raises it.
        const { assert!(DEFAULT_MEMORY_LIMIT_GIB < 24.0) };
        assert_eq!(case.solver.memory_limit_gib, DEFAULT_MEMORY_LIMIT_GIB);
    }

    #[test]
    fn memory_guard_follows_the_case_limit() {
        let file = concat!(env!("CARGO_MANIFEST_DIR"), "/../fixtures/ld1-eps06.toml");
        let mut case = Case::load(Path::new(file)).unwrap();
        let g = GridSize {
            circumferential: 8,
            axial: 3,
        };
        // 2³⁰ scalars are 8 GiB: just over the default limit.
        let need = MemReq::reals(1 << 30);
        assert!(check_memory(&case, g, 24, MemReq::reals(1000), 0).is_ok());
        let e = check_memory(&case, g, 24, need, 0).unwrap_err();
        assert!(
            e.to_string().contains("solver.memory_limit_gib = 8 GiB"),
            "{e}"
        );
        assert!(check_memory(&case, g, 24, MemReq::reals(1000), 9 << 30).is_err());
        case.solver.memory_limit_gib = 9.0;
        assert!(check_memory(&case, g, 24, need, 0).is_ok());
        case.solver.memory_limit_gib = 1e-4;
        assert!(check_memory(&case, g, 24, MemReq::reals(1000), 0).is_ok());
        assert!(check_memory(&case, g, 24, MemReq::reals(1 << 20), 0).is_err());
    }
}
