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
        self.elastic(None).compliance.modes()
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
    if *file == crate::case::escape_controls(nodes.display().to_string()) {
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

#[cfg(test)]
mod tests {
    use bigend_formulations::Complementarity;
    use bigend_kernel::models::NoContact;
    use bigend_kernel::workspace::Workspace;

    use super::*;
    use crate::case::SteadyTarget;
    use crate::setup;

    /// The big end of the `hp-*-12500` fixtures (pin Ø34 mm, width 15 mm,
    /// 20 µm cold, lemon shells with crush relief, 120 K, 96 × 24) as a
    /// steady point: 12500 rpm, a 10 kN load on the cap (θ = 180°, as the
    /// inertia load near gas-exchange TDC), a 5 bar groove at the split,
    /// smooth surfaces; `alpha_rod` and `[elastic]` as given.
    fn big_end(alpha_rod: f64, elastic: &str) -> Case {
        let text = format!(
            "[case]\nname = \"big-end\"\nkind = \"steady\"\n\
             [bearing]\ndiameter = 0.034\nlength = 0.015\nradial_clearance = 20e-6\n\
             [bearing.thermal]\ntemperature_rise = 120.0\nalpha_rod = {alpha_rod}\nalpha_pin = 11.5e-6\n\
             [bearing.profile]\nlemon_depth = 6e-6\nlemon_angle_deg = 25.0\ncrush_depth = 8e-6\ncrush_width = 0.004\n\
             [lubricant]\nviscosity = 0.0055\n\
             [grid]\ncircumferential = 96\naxial = 24\n\
             [model]\ncavitation = \"complementarity\"\n\
             [steady]\nspeed_rpm = 12500.0\nload_n = [-10000.0, 0.0]\n\
             [[supply]]\nkind = \"axial-groove\"\nangle_deg = 90.0\npressure = 5.0e5\n\
             {elastic}"
        );
        Case::from_toml(&text).expect("valid case")
    }

    /// Peak film pressure (Pa) and the arc (deg) over which the mid-plane
    /// pressure exceeds half of it.
    fn peak_and_width(case: &Case) -> (f64, f64) {
        let bearing =
            setup::build_bearing(case, case.grid, Complementarity::new(), NoContact).unwrap();
        let data = build(case, bearing.grid(), bearing.radius()).unwrap();
        let elastic = data.elastic(None);
        let mut ws = Workspace::with_memory(bearing.grid().len(), bearing.memory_with(&elastic));
        let (mut state, mut memory) = ws.split();
        let steady = case.steady.unwrap();
        let SteadyTarget::Load { load_n } = steady.target else {
            panic!("a load case");
        };
        let op = setup::operating_point(&steady);
        let start = setup::load_start(load_n, bearing.clearance(), op.journal_speed);
        let eq = bearing
            .solve_load_with(&op, load_n, start, &elastic, &mut state, &mut memory)
            .unwrap();
        let g = bearing.grid();
        let mid = g.n_z() / 2;
        let p_max = eq.solution.max_pressure;
        let p_ref = bearing.pressure_scale(&op);
        let above = (0..g.n_theta())
            .filter(|&i| ws.pressure[g.index(i, mid)] * p_ref >= 0.5 * p_max)
            .count();
        (p_max, above as f64 * g.d_theta().to_degrees())
    }

    /// Seed 000's trends (Figs. 5, 6): a more compliant eye lowers the peak
    /// film pressure and widens the high-pressure zone at the crown; the
    /// titanium rod's hot clearance is smaller than its cold one (PHYSICS.md
    /// §1: 20 µm + 120 K × (8.6 − 11.5)e-6/K × 17 mm = 14.084 µm) and the
    /// steel rod's is the cold one. The same clearance for all three
    /// bearings isolates the compliance.
    #[test]
    fn a_softer_eye_lowers_the_peak_and_widens_the_loaded_zone() {
        let ring = |modulus: f64| {
            format!(
                "[elastic]\nmodel = \"ring\"\nmodulus = {modulus}\nring_thickness = 0.012\nring_orders = 8\n"
            )
        };
        let steel = 11.5e-6;
        let rigid = peak_and_width(&big_end(steel, ""));
        let stiff = peak_and_width(&big_end(steel, &ring(210e9)));
        let soft = peak_and_width(&big_end(steel, &ring(114e9)));
        eprintln!(
            "peak film pressure and the arc above half of it: rigid {:.2} MPa over {:.1}°, steel eye {:.2} MPa over {:.1}°, titanium eye {:.2} MPa over {:.1}°",
            rigid.0 * 1e-6,
            rigid.1,
            stiff.0 * 1e-6,
            stiff.1,
            soft.0 * 1e-6,
            soft.1
        );
        assert!(
            rigid.0 > stiff.0 && stiff.0 > soft.0,
            "peaks {rigid:?} {stiff:?} {soft:?}"
        );
        assert!(
            rigid.1 < stiff.1 && stiff.1 <= soft.1,
            "widths {rigid:?} {stiff:?} {soft:?}"
        );
        let titanium = big_end(8.6e-6, "").bearing;
        let steel = big_end(steel, "").bearing;
        let (hot, cold) = (titanium.operating_clearance(), titanium.radial_clearance);
        assert!(
            (hot - 14.084e-6).abs() < 1e-12 && hot < cold,
            "{hot} {cold}"
        );
        assert_eq!(steel.operating_clearance(), steel.radial_clearance);
    }
}
