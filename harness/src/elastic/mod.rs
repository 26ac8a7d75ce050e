//! Elastic compliance and imported bore shapes (PHYSICS.md §1, §5): the data
//! side, as pure functions from files to film-grid quantities.
//!
//! * [`mapping`]: the linear interpolation operator `I` from scattered
//!   surface points `(θ_deg, z_m)` to the film grid.
//! * [`import`]: FE compliance import (Matrix Market + node CSV), checks,
//!   the film-grid matrix `I C Iᵀ`, distributed inertia loads, and the error
//!   type of these modules.
//! * [`modal`]: eigendecomposition of the FE compliance, modal truncation,
//!   the film-grid compliance [`modal::FilmCompliance`] and its truncation error.
//! * [`bore_shape`]: an imported bore shape (extra radial gap) on the film grid.

pub mod bore_shape;
pub mod import;
pub mod mapping;
pub mod modal;
