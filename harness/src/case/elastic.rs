//! The `[elastic]` table: which compliance deforms the bore (`PHYSICS.md`
//! §5, [`bigend_kernel::elastic`]), validated; the data files of an imported
//! compliance are read when the film grid is known
//! ([`crate::elastic::build`]).

use std::path::{Path, PathBuf};

use super::checks::{count, in_range, poisson, positive, required};
use super::issue::CaseIssue;
use super::raw::RawElastic;
pub use crate::elastic::modal::Reduction;

/// Names of `elastic.model`.
pub const ELASTIC_MODELS: &str = "rigid, winkler, ring, import";

/// Highest Fourier order a ring model may keep.
pub const MAX_RING_ORDER: usize = 64;

/// The validated `[elastic]` table.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum ElasticInput {
    /// Rigid surfaces (the default).
    #[default]
    Rigid,
    /// Winkler (column) liner: `δ = t p / E_eff`, with the constrained
    /// (oedometric) modulus `E_eff = E (1 − ν) / ((1 + ν)(1 − 2ν))` of a
    /// thin layer bonded to a rigid back.
    Winkler {
        /// Liner thickness `t`, m.
        thickness: f64,
        /// Liner Young's modulus `E`, Pa.
        modulus: f64,
        /// Liner Poisson ratio `ν`.
        poisson: f64,
    },
    /// Thin elastic ring of the big-end eye ([`crate::elastic::ring`]).
    Ring {
        /// Young's modulus of the eye, Pa.
        modulus: f64,
        /// Radial wall thickness of the eye (shell back included), m.
        thickness: f64,
        /// Axial width of the eye, m.
        width: f64,
        /// Highest Fourier order kept.
        orders: usize,
    },
    /// A compliance imported from an FE model.
    Import {
        /// Matrix Market file, m/N over the surface nodes.
        matrix: PathBuf,
        /// CSV `node,theta_deg,z_m` of the surface nodes.
        nodes: PathBuf,
        /// Modal reduction.
        reduction: Reduction,
        /// CSV `crank_deg,node,force_n` of the rod's distributed inertia
        /// loads on the FE nodes (cycle cases), if any.
        inertia_loads: Option<PathBuf>,
    },
}

impl ElasticInput {
    /// The name as in `elastic.model`.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Rigid => "rigid",
            Self::Winkler { .. } => "winkler",
            Self::Ring { .. } => "ring",
            Self::Import { .. } => "import",
        }
    }
}

/// Keys of `[elastic]` per model (besides `model`).
fn keys_of(model: &str) -> Option<&'static [&'static str]> {
    Some(match model {
        "rigid" => &[],
        "winkler" => &["liner_thickness", "liner_modulus", "liner_poisson"],
        "ring" => &["modulus", "ring_thickness", "ring_width", "ring_orders"],
        "import" => &[
            "matrix",
            "nodes",
            "modes",
            "energy",
            "full",
            "inertia_loads",
        ],
        _ => return None,
    })
}

fn unknown_model(model: &str) -> CaseIssue {
    CaseIssue::new(
        "elastic.model",
        format!("unknown model {model:?} (choose from {ELASTIC_MODELS})"),
    )
}

/// Validates `[elastic]` of a bearing of length `length` (m); files are
/// resolved relative to `dir`.
pub(super) fn validate_elastic(
    raw: Option<RawElastic>,
    length: f64,
    dir: &Path,
) -> Result<ElasticInput, CaseIssue> {
    let Some(raw) = raw else {
        return Ok(ElasticInput::Rigid);
    };
    let model = raw.model.clone().unwrap_or_else(|| "rigid".into());
    // The model first: a key cannot be judged against an unknown model.
    let allowed = keys_of(&model).ok_or_else(|| unknown_model(&model))?;
    for (key, given) in raw.given() {
        if given && !allowed.contains(&key) {
            return Err(CaseIssue::new(
                format!("elastic.{key}"),
                format!("does not apply to elastic.model = {model:?}"),
            ));
        }
    }
    Ok(match model.as_str() {
        "rigid" => ElasticInput::Rigid,
        "winkler" => ElasticInput::Winkler {
            thickness: positive(
                "elastic.liner_thickness",
                required("elastic.liner_thickness", raw.liner_thickness)?,
            )?,
            modulus: positive(
                "elastic.liner_modulus",
                required("elastic.liner_modulus", raw.liner_modulus)?,
            )?,
            poisson: poisson("elastic.liner_poisson", raw.liner_poisson.unwrap_or(0.3))?,
        },
        "ring" => {
            let thickness = positive(
                "elastic.ring_thickness",
                required("elastic.ring_thickness", raw.ring_thickness)?,
            )?;
            ElasticInput::Ring {
                modulus: positive("elastic.modulus", required("elastic.modulus", raw.modulus)?)?,
                thickness,
                width: positive("elastic.ring_width", raw.ring_width.unwrap_or(length))?,
                orders: count(
                    "elastic.ring_orders",
                    raw.ring_orders.unwrap_or(8),
                    2,
                    MAX_RING_ORDER,
                )?,
            }
        }
        "import" => {
            let file = |key: &str, v: Option<String>| -> Result<PathBuf, CaseIssue> {
                Ok(dir.join(required(key, v)?))
            };
            let reduction = match (raw.modes, raw.energy, raw.full) {
                (Some(m), None, None | Some(false)) => {
                    Reduction::Modes(count("elastic.modes", m, 1, usize::MAX)?)
                }
                (None, Some(e), None | Some(false)) => {
                    let e = in_range("elastic.energy", e, 0.0..1.0 + f64::EPSILON)?;
                    if e <= 0.0 {
                        return Err(CaseIssue::new("elastic.energy", "must be positive, got 0"));
                    }
                    Reduction::Energy(e)
                }
                (None, None, Some(true)) => Reduction::Full,
                (None, None, None | Some(false)) => Reduction::Energy(0.999),
                _ => {
                    return Err(CaseIssue::new(
                        "elastic.modes",
                        "give one of elastic.modes, elastic.energy or elastic.full = true",
                    ));
                }
            };
            ElasticInput::Import {
                matrix: file("elastic.matrix", raw.matrix)?,
                nodes: file("elastic.nodes", raw.nodes)?,
                reduction,
                inertia_loads: raw.inertia_loads.map(|f| dir.join(f)),
            }
        }
        other => return Err(unknown_model(other)),
    })
}
