//! # bigend-formulations
//!
//! Plug-in formulations for the bigend kernel, selected at compile time by the
//! kernel's generic parameters:
//!
//! * [`complementarity::Complementarity`]: the mass-conserving JFO film solved
//!   for pressure and void fraction with Fischer–Burmeister pair conditions
//!   and Newton's method with backtracking (seed 000; Giacopini et al. 2010,
//!   Woloszynski et al. 2015).
//! * [`p_theta::PTheta`]: the same discrete film solved by Elrod–Adams p-θ
//!   node switching in the Couette direction (Elrod 1981; Ausas et al. 2007,
//!   2009): multigrid cycles of axial-line sweeps with a coarse-grid pressure
//!   correction (default), or point SOR sweeps.
//! * [`linear_contact::LinearContact`]: linear complementarity asperity
//!   contact with a contact threshold and compliance (seed 000).
//! * [`greenwood_tripp::GreenwoodTripp`]: Greenwood–Tripp asperity contact
//!   pressure and area from the Gaussian functions `F_n` (seed 001).
//! * [`cdi::CavitationDamageIndex`]: the cavitation damage index of vapour
//!   collapse (seed 000), a damage law.
//! * [`archard::ArchardWear`]: Archard wear of the running surface, a damage
//!   law, and the fretting wear sum of the shell back (seed 001).
#![no_std]
#![deny(missing_docs)]

pub mod archard;
pub mod cdi;
pub mod complementarity;
pub mod greenwood_tripp;
pub mod linear;
pub mod linear_contact;
pub mod multigrid;
pub mod p_theta;

pub use archard::ArchardWear;
pub use cdi::CavitationDamageIndex;
pub use complementarity::Complementarity;
pub use linear_contact::LinearContact;
pub use p_theta::PTheta;
