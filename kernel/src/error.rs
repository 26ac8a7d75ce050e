//! Kernel errors: small `Copy` enums that say where and why.

use core::fmt;

use crate::linalg::LinalgError;

/// The input quantity an [`KernelError::InvalidInput`] refers to.
///
/// The harness maps each variant to the case-file key it came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InputField {
    /// Circumferential node count of the grid.
    GridCircumferential,
    /// Axial node count of the grid.
    GridAxial,
    /// Bearing diameter (or radius).
    Diameter,
    /// Bearing length (width).
    Length,
    /// Radial clearance (cold or at operating temperature).
    RadialClearance,
    /// Thermal clearance change inputs (temperature rise, expansion coefficients).
    ThermalClearance,
    /// Lubricant dynamic viscosity.
    Viscosity,
    /// Journal speed.
    Speed,
    /// Journal displacement (eccentricity ratio ≥ 1, or not finite).
    Eccentricity,
    /// Prescribed load vector.
    Load,
    /// Lemon-shell profile parameters.
    LemonProfile,
    /// Crush-relief profile parameters.
    CrushRelief,
    /// A supply region (index into the supply list).
    Supply(usize),
    /// Ambient pressure at the axial edges.
    AmbientPressure,
    /// Friction settings (boundary friction coefficient).
    Friction,
    /// Composite surface roughness.
    Roughness,
    /// Contact threshold of the linear complementarity contact.
    ContactThreshold,
    /// Contact stiffness of the linear complementarity contact.
    ContactStiffness,
    /// Crank radius of the crank-slider mechanism (not positive and finite).
    CrankRadius,
    /// Rod length of the crank-slider mechanism (not positive and finite, or
    /// not longer than the crank radius).
    RodLength,
    /// Piston diameter (not positive and finite).
    PistonDiameter,
    /// Reciprocating mass of the two-mass rod model (negative or not finite).
    ReciprocatingMass,
    /// Rotating mass of the two-mass rod model (negative or not finite).
    RotatingMass,
    /// Crank speed (not finite).
    CrankSpeed,
    /// Time step.
    TimeStep,
    /// Solver settings (tolerances, iteration limits).
    SolverSettings,
    /// Elastic compliance or gap offset ([`crate::elastic`]).
    Compliance,
    /// Damage storage made for another grid ([`crate::damage::Damage`]).
    Damage,
    /// A caller-provided field (gap, pressure, void fraction, elastic displacement) has a bad length or value.
    Field,
}

impl fmt::Display for InputField {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::GridCircumferential => f.write_str("circumferential grid size"),
            Self::GridAxial => f.write_str("axial grid size"),
            Self::Diameter => f.write_str("diameter"),
            Self::Length => f.write_str("length"),
            Self::RadialClearance => f.write_str("radial clearance"),
            Self::ThermalClearance => f.write_str("thermal clearance inputs"),
            Self::Viscosity => f.write_str("viscosity"),
            Self::Speed => f.write_str("speed"),
            Self::Eccentricity => f.write_str("eccentricity"),
            Self::Load => f.write_str("load"),
            Self::LemonProfile => f.write_str("lemon profile"),
            Self::CrushRelief => f.write_str("crush relief"),
            Self::Supply(i) => write!(f, "supply #{i}"),
            Self::AmbientPressure => f.write_str("ambient pressure"),
            Self::Friction => f.write_str("friction settings"),
            Self::Roughness => f.write_str("roughness"),
            Self::ContactThreshold => f.write_str("contact threshold"),
            Self::ContactStiffness => f.write_str("contact stiffness"),
            Self::CrankRadius => f.write_str("crank radius"),
            Self::RodLength => f.write_str("rod length"),
            Self::PistonDiameter => f.write_str("piston diameter"),
            Self::ReciprocatingMass => f.write_str("reciprocating mass"),
            Self::RotatingMass => f.write_str("rotating mass"),
            Self::CrankSpeed => f.write_str("crank speed"),
            Self::TimeStep => f.write_str("time step"),
            Self::SolverSettings => f.write_str("solver settings"),
            Self::Compliance => f.write_str("elastic compliance"),
            Self::Damage => f.write_str("damage storage"),
            Self::Field => f.write_str("field"),
        }
    }
}

/// An iterative solver of the kernel, named in [`KernelError::NotConverged`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Solver {
    /// The film solve of a cavitation model (Newton iterations or sweeps).
    Film,
    /// The load balance on the journal position.
    LoadBalance,
    /// The partitioned iteration of film and elastic deflection ([`crate::elastic`]).
    Elastic,
}

impl fmt::Display for Solver {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::Film => "film",
            Self::LoadBalance => "load balance",
            Self::Elastic => "elastic deflection",
        })
    }
}

/// Everything that can go wrong in a kernel call.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum KernelError {
    /// An input is out of range, not finite, or inconsistent.
    InvalidInput {
        /// Which input.
        field: InputField,
    },
    /// A caller-provided buffer is too short.
    BufferTooSmall {
        /// Which buffer (`"scratch"`, `"pressure"`, …).
        which: &'static str,
        /// Scalars needed.
        needed: usize,
        /// Scalars given.
        got: usize,
    },
    /// A fixed-capacity collection is full.
    CapacityExceeded {
        /// Which collection.
        which: &'static str,
        /// Its capacity.
        capacity: usize,
    },
    /// An iterative solver stopped before reaching its tolerance.
    NotConverged {
        /// Which solver.
        solver: Solver,
        /// Iterations done.
        iterations: u32,
        /// Residual reached (in the solver's own scaled measure).
        residual: f64,
    },
    /// The journal would touch the bore (`ε ≥ 1` or `h ≤ 0` somewhere).
    FilmCollapse {
        /// Flat node index where the gap closed.
        node: usize,
    },
    /// The linear solver failed.
    Linear(LinalgError),
    /// A converged solution's integral is not a finite number: the inputs
    /// put it beyond the floating-point range (a load or friction power
    /// overflowing), so no result is returned.
    NotFinite {
        /// The first output that is not finite (`"load"`, `"friction power"`, …).
        quantity: &'static str,
    },
}

impl From<LinalgError> for KernelError {
    fn from(e: LinalgError) -> Self {
        Self::Linear(e)
    }
}

impl fmt::Display for KernelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::InvalidInput { field } => write!(f, "invalid input: {field}"),
            Self::BufferTooSmall { which, needed, got } => {
                write!(f, "buffer `{which}` too small: needs {needed}, got {got}")
            }
            Self::CapacityExceeded { which, capacity } => {
                write!(f, "too many {which} (capacity {capacity})")
            }
            Self::NotConverged {
                solver,
                iterations,
                residual,
            } => write!(
                f,
                "{solver} solver did not converge in {iterations} iterations (residual {residual:.3e})"
            ),
            Self::FilmCollapse { node } => {
                write!(
                    f,
                    "film thickness not positive at node {node} (journal touches the bore)"
                )
            }
            Self::Linear(e) => write!(f, "linear solver: {e}"),
            Self::NotFinite { quantity } => write!(
                f,
                "the {quantity} of the solution is not a finite number (inputs far outside a bearing's range)"
            ),
        }
    }
}

impl core::error::Error for KernelError {}

/// Checks that `buf` holds at least `needed` elements, naming it in the error.
pub fn check_len<T>(which: &'static str, buf: &[T], needed: usize) -> Result<(), KernelError> {
    if buf.len() < needed {
        Err(KernelError::BufferTooSmall {
            which,
            needed,
            got: buf.len(),
        })
    } else {
        Ok(())
    }
}
