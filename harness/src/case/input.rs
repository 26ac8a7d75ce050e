//! The validated case data outside `[surface]` and the plug-in choices: the
//! case kind, bearing, grid, solver settings, operating point and supplies.

use core::fmt;

use bigend_formulations::Complementarity;
use bigend_kernel::film::{CouetteScheme, ElasticCoupling, PairFunction};
use bigend_kernel::grid::AxialBoundary;

use super::plugins::Linear;

/// Largest circumferential node count accepted (keeps the solver memory bounded).
pub const MAX_CIRCUMFERENTIAL: usize = 100_000;
/// Largest axial node count accepted (keeps the solver memory bounded).
pub const MAX_AXIAL: usize = 10_000;

/// What a case computes (`case.kind`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CaseKind {
    /// A steady operating point: prescribed position or prescribed load.
    Steady,
    /// An engine cycle: crank-angle dependent load and speed
    /// ([`CycleInput`](super::CycleInput)).
    Cycle,
}

impl CaseKind {
    /// The name used in case files.
    pub fn name(self) -> &'static str {
        match self {
            Self::Steady => "steady",
            Self::Cycle => "cycle",
        }
    }
}

/// Grid size `Nθ × Nz`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct GridSize {
    /// Circumferential node count `Nθ`.
    pub circumferential: usize,
    /// Axial node count `Nz`.
    pub axial: usize,
}

impl fmt::Display for GridSize {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} x {}", self.circumferential, self.axial)
    }
}

/// Thermal clearance change (`[bearing.thermal]`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Thermal {
    /// Uniform temperature rise from assembly to operation, K.
    pub temperature_rise: f64,
    /// Expansion coefficient of the rod bore, 1/K.
    pub alpha_rod: f64,
    /// Expansion coefficient of the pin, 1/K.
    pub alpha_pin: f64,
}

/// Bore profile (`[bearing.profile]`); zero depths mean no lemon / no relief.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Profile {
    /// Lemon wall thinning at `lemon_angle_deg` from the split line, m.
    pub lemon_depth: f64,
    /// Reference angle of the lemon shape from the split line, degrees, in `[0, 90)`.
    pub lemon_angle_deg: f64,
    /// Crush relief depth at the joint face, m.
    pub crush_depth: f64,
    /// Crush relief arc length from the joint face, m.
    pub crush_width: f64,
}

impl Default for Profile {
    fn default() -> Self {
        Self {
            lemon_depth: 0.0,
            lemon_angle_deg: 30.0,
            crush_depth: 0.0,
            crush_width: 0.0,
        }
    }
}

/// Bearing geometry and boundary data (`[bearing]`), SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BearingInput {
    /// Bore diameter, m.
    pub diameter: f64,
    /// Bearing length (width), m.
    pub length: f64,
    /// Cold radial clearance, m.
    pub radial_clearance: f64,
    /// Condition at the axial edges.
    pub axial_boundary: AxialBoundary,
    /// Ambient pressure at the axial edges, Pa.
    pub ambient_pressure: f64,
    /// Thermal clearance change, if given.
    pub thermal: Option<Thermal>,
    /// Bore profile.
    pub profile: Profile,
}

impl BearingInput {
    /// Operating radial clearance `c_cold + ΔT (α_rod − α_pin) R`, m.
    pub fn operating_clearance(&self) -> f64 {
        let radius = 0.5 * self.diameter;
        self.thermal.map_or(self.radial_clearance, |t| {
            self.radial_clearance + t.temperature_rise * (t.alpha_rod - t.alpha_pin) * radius
        })
    }
}

/// Solver settings (`[solver]`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolverInput {
    /// Film tolerance (scaled mass and complementarity residuals).
    pub tolerance: f64,
    /// Iteration limit of the film solver.
    pub max_iterations: u32,
    /// Relative tolerance of the load balance (prescribed-load cases).
    pub load_tolerance: f64,
    /// Tolerance of the elastic iteration on the gap, over the clearance.
    pub elastic_tolerance: f64,
    /// Discretisation of the Couette flux (`solver.couette`).
    pub couette: CouetteScheme,
    /// Linear solver of the complementarity Newton (`solver.linear`).
    pub linear: Linear,
    /// Pair function the complementarity Newton starts with
    /// (`solver.pair_function`).
    pub pair_function: PairFunction,
    /// How a modal compliance is solved with the film (`solver.elastic_coupling`).
    pub elastic_coupling: ElasticCoupling,
    /// Largest memory a run may allocate, GiB (`solver.memory_limit_gib`).
    pub memory_limit_gib: f64,
}

impl Default for SolverInput {
    fn default() -> Self {
        let k = bigend_kernel::film::SolverSettings::<f64>::default();
        Self {
            tolerance: k.tolerance,
            max_iterations: k.max_iterations,
            load_tolerance: k.load_tolerance,
            elastic_tolerance: k.elastic_tolerance,
            couette: k.couette,
            linear: Linear::default(),
            pair_function: Complementarity::new().pair(),
            elastic_coupling: k.elastic_coupling,
            memory_limit_gib: crate::solve::DEFAULT_MEMORY_LIMIT_GIB,
        }
    }
}

/// What a steady case prescribes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SteadyTarget {
    /// The journal position: eccentricity ratio and the direction of the displacement.
    Position {
        /// Eccentricity ratio `ε = |e|/c_op`, in `[0, 1)`.
        eccentricity_ratio: f64,
        /// Direction of the displacement (where the film is thinnest), degrees.
        angle_deg: f64,
    },
    /// The load the film must carry (force on the bore), N.
    Load {
        /// Load vector `(W_x, W_y)`, N.
        load_n: [f64; 2],
    },
}

/// A steady operating point (`[steady]`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteadyInput {
    /// Journal speed relative to the bore, rev/min (bearing at rest).
    pub speed_rpm: f64,
    /// Prescribed position or load.
    pub target: SteadyTarget,
}

impl SteadyInput {
    /// Journal angular speed, rad/s.
    pub fn omega(&self) -> f64 {
        self.speed_rpm * core::f64::consts::TAU / 60.0
    }
}

/// Shape of a supply region.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SupplyKind {
    /// A flooded line over the full bearing length.
    AxialGroove,
    /// A circular hole in the bore (fixed in the bore frame).
    Hole {
        /// Axial position of the centre, m (0 = mid-plane).
        z: f64,
        /// Hole diameter, m.
        diameter: f64,
    },
    /// A circular oil hole drilled in the crankpin (cycle cases): at
    /// crank-fixed angle `angle_deg = θ_h0`, it sits in the bore frame at
    /// `θ_h0 + φ + β(φ)` ([`CycleInput::crankpin_hole_angle`](super::CycleInput::crankpin_hole_angle)).
    CrankpinHole {
        /// Axial position of the centre, m (0 = mid-plane).
        z: f64,
        /// Hole diameter, m.
        diameter: f64,
    },
}

/// A flooded supply region (`[[supply]]`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SupplyInput {
    /// Shape.
    pub kind: SupplyKind,
    /// Shell angle of the groove line or bore hole centre, degrees; for a
    /// crankpin hole the crank-fixed angle `θ_h0` (its shell angle at
    /// `φ = 0`, where `β = 0`).
    pub angle_deg: f64,
    /// Supply pressure, Pa.
    pub pressure: f64,
}
