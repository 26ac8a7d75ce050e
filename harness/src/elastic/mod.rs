//! Elastic compliance and bore-shape data of a case on its film grid
//! (`PHYSICS.md` §5): the built-in ring model, and the owned data a run
//! lends the kernel ([`bigend_kernel::elastic::Elastic`]).

pub mod build;
pub mod ring;

pub use build::{ElasticData, build};
