//! From a case's `[elastic]` table and bore shape to the data a run lends
//! the kernel: the compliance on the film grid and the offset of the gap
//! (imported bore shape, distributed inertia deformation at a crank angle).

use std::path::Path;

use bigend_kernel::elastic::{Compliance, Elastic};
use bigend_kernel::grid::Grid;

use super::bore_shape::read_bore_shape;
use super::import::{ElasticDataError, FeCompliance, InertiaDisplacements};
use super::modal::{FilmCompliance, ModalBasis, film_compliance};
use super::ring::RingEye;
use crate::case::{Case, ElasticInput};
use crate::solve::SolveError;

/// A compliance on the film grid, owned.
#[derive(Debug, Clone, PartialEq)]
pub enum OwnedCompliance {
    /// Rigid surfaces.
    Rigid,
    /// Winkler liner, `t / E_eff` in m/Pa.
    Winkler(f64),
    /// A matrix or modal compliance (ring model or FE import).
    Film(FilmCompliance),
}

/// The elastic data of a run on one grid.
#[derive(Debug, Clone, PartialEq)]
pub struct ElasticData {
    /// The compliance.
    pub compliance: OwnedCompliance,
    /// The imported bore shape (extra gap per node, m), if any.
    pub bore_shape: Option<Vec<f64>>,
    /// Distributed inertia deformation over the cycle, if any.
    pub inertia: Option<InertiaDisplacements>,
}

impl ElasticData {
    /// The kernel's view of the data with gap offset `offset` (from
    /// [`ElasticData::offset_at`]).
    pub fn elastic<'a>(&'a self, offset: Option<&'a [f64]>) -> Elastic<'a, f64> {
        Elastic {
            compliance: match &self.compliance {
                OwnedCompliance::Rigid => Compliance::Rigid,
                OwnedCompliance::Winkler(k) => Compliance::Winkler { per_pressure: *k },
                OwnedCompliance::Film(FilmCompliance::Full(matrix)) => Compliance::Full { matrix },
                OwnedCompliance::Film(FilmCompliance::Modal { shapes, values }) => {
                    Compliance::Modal { shapes, values }
                }
            },
            offset,
        }
    }

    /// Whether the gap has an offset (bore shape or inertia deformation).
    pub fn has_offset(&self) -> bool {
        self.bore_shape.is_some() || self.inertia.is_some()
    }

    /// Writes the gap offset at crank angle `crank_deg` (bore shape plus
    /// inertia deformation, m per node) into `out` (one value per node)
    /// and returns it, or `None` without offset.
    pub fn offset_at<'o>(&self, crank_deg: f64, out: &'o mut [f64]) -> Option<&'o [f64]> {
        if !self.has_offset() {
            return None;
        }
        match &self.inertia {
            Some(inertia) => inertia.at_into(crank_deg, out),
            None => out.fill(0.0),
        }
        if let Some(shape) = &self.bore_shape {
            for (o, s) in out.iter_mut().zip(shape) {
                *o += s;
            }
        }
        Some(out)
    }

    /// Modes of a modal compliance (0 otherwise).
    pub fn modes(&self) -> usize {
        match &self.compliance {
            OwnedCompliance::Film(FilmCompliance::Modal { values, .. }) => values.len(),
            _ => 0,
        }
    }
}

/// The constrained (oedometric) modulus of a thin layer bonded to a rigid
/// back, `E (1 − ν) / ((1 + ν)(1 − 2ν))`, Pa.
pub fn constrained_modulus(modulus: f64, poisson: f64) -> f64 {
    modulus * (1.0 - poisson) / ((1.0 + poisson) * (1.0 - 2.0 * poisson))
}

/// A [`SolveError::Input`] at `key` for a data-file problem.
fn input(key: &'static str) -> impl Fn(ElasticDataError) -> SolveError {
    move |e| SolveError::Input {
        key: key.into(),
        message: e.to_string(),
    }
}

/// The key of a problem in the FE files: the node file's or the matrix's.
fn fe_key(error: &ElasticDataError, nodes: &Path) -> &'static str {
    let file = match error {
        ElasticDataError::Line { file, .. } | ElasticDataError::File { file, .. } => file,
    };
    if *file == nodes.display().to_string() {
        "elastic.nodes"
    } else {
        "elastic.matrix"
    }
}

/// The elastic data of `case` on `grid` (a bore of radius `radius`, m).
///
/// # Errors
/// [`SolveError::Input`] naming the case key of an unreadable or invalid
/// data file, with the file and line in the message.
pub fn build(case: &Case, grid: &Grid<f64>, radius: f64) -> Result<ElasticData, SolveError> {
    let mut inertia = None;
    let compliance = match &case.elastic {
        ElasticInput::Rigid => OwnedCompliance::Rigid,
        ElasticInput::Winkler {
            thickness,
            modulus,
            poisson,
        } => OwnedCompliance::Winkler(thickness / constrained_modulus(*modulus, *poisson)),
        ElasticInput::Ring {
            modulus,
            thickness,
            width,
            orders,
        } => {
            let (shapes, values) = RingEye {
                radius,
                thickness: *thickness,
                width: *width,
                modulus: *modulus,
                orders: *orders,
            }
            .modes(grid);
            OwnedCompliance::Film(FilmCompliance::Modal { shapes, values })
        }
        ElasticInput::Import {
            matrix,
            nodes,
            reduction,
            inertia_loads,
        } => {
            let fe = FeCompliance::read(matrix, nodes).map_err(|e| SolveError::Input {
                key: fe_key(&e, nodes).into(),
                message: e.to_string(),
            })?;
            let map = fe
                .interpolation(grid, radius)
                .map_err(input("elastic.nodes"))?;
            let basis = ModalBasis::new(&fe).map_err(input("elastic.matrix"))?;
            if let Some(loads) = inertia_loads {
                inertia = Some(
                    fe.read_inertia_loads(loads, &map)
                        .map_err(input("elastic.inertia_loads"))?,
                );
            }
            let key = match reduction {
                super::modal::Reduction::Energy(_) => "elastic.energy",
                _ => "elastic.modes",
            };
            OwnedCompliance::Film(
                film_compliance(&fe, &basis, &map, *reduction).map_err(input(key))?,
            )
        }
    };
    let bore_shape = match &case.bore_shape {
        Some(path) => {
            Some(read_bore_shape(path, grid, radius).map_err(input("bearing.profile.shape"))?)
        }
        None => None,
    };
    Ok(ElasticData {
        compliance,
        bore_shape,
        inertia,
    })
}
