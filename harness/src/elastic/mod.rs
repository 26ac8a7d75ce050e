//! Elastic compliance and imported bore shapes of a case on its film grid
//! (`PHYSICS.md` §1, §5), and the owned data a run lends the kernel
//! ([`bigend_kernel::elastic::Elastic`]).
//!
//! * [`mapping`]: the linear interpolation operator `I` from scattered
//!   surface points `(θ_deg, z_m)` to the film grid.
//! * [`import`]: FE compliance import (Matrix Market + node CSV), checks,
//!   the film-grid matrix `I C Iᵀ`, distributed inertia loads, and the error
//!   type of these modules.
//! * [`modal`]: eigendecomposition of the FE compliance, modal truncation,
//!   the film-grid compliance [`modal::FilmCompliance`] and its truncation error.
//! * [`bore_shape`]: an imported bore shape (extra radial gap) on the film grid.
//! * [`ring`]: the built-in thin-ring model of the big-end eye.
//! * [`build()`]: from a case's `[elastic]` table to [`ElasticData`].

pub mod bore_shape;
pub mod build;
pub mod import;
pub mod mapping;
pub mod modal;
pub mod ring;

pub use build::{ElasticData, build};
