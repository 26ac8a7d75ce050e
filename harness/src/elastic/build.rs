//! From a case's `[elastic]` table and bore shape to the data a run lends
//! the kernel: the compliance on the film grid and the offset of the gap.

use bigend_kernel::elastic::{Compliance, Elastic};
use bigend_kernel::grid::Grid;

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
    /// Dense `N × N`, row-major, m/N.
    Full(Vec<f64>),
    /// `Ψ Λ Ψᵀ`: shapes column-major (`N` per mode) and values (m/N).
    Modal {
        /// Mode shapes.
        shapes: Vec<f64>,
        /// Mode values, m/N.
        values: Vec<f64>,
    },
}

/// The elastic data of a run on one grid.
#[derive(Debug, Clone, PartialEq)]
pub struct ElasticData {
    /// The compliance.
    pub compliance: OwnedCompliance,
    /// Pressure-independent extra gap per node (the imported bore shape), m.
    pub offset: Option<Vec<f64>>,
}

impl ElasticData {
    /// The kernel's view of the data.
    pub fn elastic(&self) -> Elastic<'_, f64> {
        Elastic {
            compliance: match &self.compliance {
                OwnedCompliance::Rigid => Compliance::Rigid,
                OwnedCompliance::Winkler(k) => Compliance::Winkler { per_pressure: *k },
                OwnedCompliance::Full(matrix) => Compliance::Full { matrix },
                OwnedCompliance::Modal { shapes, values } => Compliance::Modal { shapes, values },
            },
            offset: self.offset.as_deref(),
        }
    }

    /// Modes of a modal compliance (0 otherwise).
    pub fn modes(&self) -> usize {
        match &self.compliance {
            OwnedCompliance::Modal { values, .. } => values.len(),
            _ => 0,
        }
    }
}

/// The constrained (oedometric) modulus of a thin layer bonded to a rigid
/// back, `E (1 − ν) / ((1 + ν)(1 − 2ν))`, Pa.
pub fn constrained_modulus(modulus: f64, poisson: f64) -> f64 {
    modulus * (1.0 - poisson) / ((1.0 + poisson) * (1.0 - 2.0 * poisson))
}

/// The elastic data of `case` on `grid` (a bore of radius `radius`, m).
///
/// # Errors
/// [`SolveError::Input`] naming the case key of an unreadable or invalid
/// data file.
pub fn build(case: &Case, grid: &Grid<f64>, radius: f64) -> Result<ElasticData, SolveError> {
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
            OwnedCompliance::Modal { shapes, values }
        }
        ElasticInput::Import { .. } => {
            return Err(SolveError::Input {
                key: "elastic.model".into(),
                message: "import is not available in this build".into(),
            });
        }
    };
    Ok(ElasticData {
        compliance,
        offset: None,
    })
}
