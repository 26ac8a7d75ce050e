//! # bigend-kernel
//!
//! The embeddable core of bigend: a `no_std`, allocation-controlled solver for
//! the mass-conserving (JFO) Reynolds equation of a journal bearing film, with
//! plug-in formulations chosen at compile time.
//!
//! * [`grid`]: the structured `Nθ × Nz` film grid (periodic in θ), node areas
//!   and axial boundary options.
//! * [`gap`]: film thickness assembly (clearance, journal displacement, lemon
//!   shell, crush relief, thermal clearance, elastic displacement).
//! * [`supply`]: flooded supply regions (axial groove lines, circular holes) in
//!   fixed-capacity storage.
//! * [`film`]: the dimensionless film problem handed to a cavitation model and
//!   the shared finite-volume flux discretisation.
//! * [`flow_factors`]: Patir–Cheng average-flow and shear-stress factors of
//!   rough surfaces, the Wu–Zheng contact factor and the Gaussian mean gap.
//! * [`models`]: the film plug-in traits — [`models::CavitationModel`],
//!   [`models::AsperityModel`] — and their no-op implementations.
//! * [`damage`]: the third plug-in, [`damage::DamageLaw`], which observes
//!   the stepper's committed steps (tuples of laws, caller-owned maps).
//! * [`bearing`]: the steady solve entry points (prescribed position and
//!   prescribed load) and the film integrals engineers look at.
//! * [`coupled`]: the film bordered by the journal position (the load
//!   balance), the trait a formulation solves it through, and the outer
//!   iteration for models without a Jacobian.
//! * [`stepper`]: the engine-cycle time stepper (backward Euler, BDF2) with
//!   its history and an explicit commit.
//! * [`kinematics`]: crank-slider kinematics of the engine cycle (rod angle,
//!   piston motion, relative crankpin speed, crankpin oil-hole angle) and the
//!   two-mass bearing load.
//! * [`linalg`]: the block-cyclic tridiagonal direct solver on caller
//!   scratch, factor and solve apart (several right-hand sides).
//! * [`memory`]: typed memory requirements (scalars, indices, flags) and the
//!   caller memory the kernel carves.
//!
//! ## Non-dimensionalisation
//!
//! Inside the kernel every film quantity is dimensionless, with the bearing
//! radius `R`, the operating radial clearance `c` and a reference angular speed
//! `ω_ref`:
//!
//! ```text
//! θ = x/R,  ζ = z/R,  H = h/c,  τ = ω_ref t,  Ω = U/(R ω_ref),
//! P = p / p_ref,  p_ref = μ ω_ref (R/c)²
//! ```
//!
//! so that the Reynolds equation of `PHYSICS.md` §2 (smooth surfaces) reads
//!
//! ```text
//! ∂θ(H³ ∂θP) + ∂ζ(H³ ∂ζP) = 6 Ω ∂θ(θ_f H) + 12 ∂τ(θ_f H).
//! ```
//!
//! Public entry points of [`bearing`] take and return SI quantities.
//!
//! ## Memory
//!
//! The caller owns every field (pressure, void fraction, journal position).
//! Every solve entry point has a companion requirement
//! ([`bearing::Bearing::memory`], [`stepper::Stepper::memory`]: a
//! [`memory::MemReq`] of scalars, indices and flags) telling the caller what
//! memory it needs; the solve itself never allocates. With the `alloc` feature, [`workspace`] offers owned buffers for
//! convenience.
#![no_std]
#![deny(missing_docs)]

#[cfg(feature = "alloc")]
extern crate alloc;

pub mod bearing;
pub mod coupled;
pub mod damage;
pub mod elastic;
pub mod error;
pub mod film;
pub mod flow_factors;
pub mod gap;
pub mod grid;
pub mod kinematics;
pub mod krylov;
pub mod linalg;
pub mod memory;
pub mod models;
pub mod scalar;
pub mod stepper;
pub mod supply;
#[cfg(feature = "alloc")]
pub mod workspace;

pub use error::{InputField, KernelError, Solver};
pub use scalar::Real;
