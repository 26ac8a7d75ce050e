//! Shared pieces of the bigend fuzz targets: numbers near a nominal value
//! (or anything at all) from the fuzzer's bytes, kernel bearings with
//! arbitrary, possibly invalid, parameters on small grids, and the check
//! that every output field of a solve is finite.

use arbitrary::{Result, Unstructured};
use bigend_formulations::greenwood_tripp::{F52, GreenwoodTripp};
use bigend_formulations::multigrid::Multigrid;
use bigend_formulations::{Complementarity, LinearContact, PTheta};
use bigend_kernel::bearing::{Bearing, BearingSpec, SteadySolution, SupplySpec};
use bigend_kernel::coupled::CoupledReport;
use bigend_kernel::error::KernelError;
use bigend_kernel::film::{CouetteScheme, LoadBalance, SolverSettings};
use bigend_kernel::gap::{BoreProfile, Clearance, CrushRelief, Lemon};
use bigend_kernel::grid::AxialBoundary;
use bigend_kernel::models::{AsperityModel, CavitationModel, NoContact};

/// A number from the fuzzer: mostly `nominal` scaled by a power of two
/// (`2^(k/4)`, `k` in `−128…127`) or with its sign flipped, sometimes zero,
/// sometimes any `f64` (NaN, infinities, subnormals).
pub fn num(u: &mut Unstructured<'_>, nominal: f64) -> Result<f64> {
    Ok(match u.int_in_range(0u8..=15)? {
        0 => f64::from_bits(u.arbitrary()?),
        1 => 0.0,
        2 => -nominal * scale(u)?,
        3..=5 => nominal,
        _ => nominal * scale(u)?,
    })
}

fn scale(u: &mut Unstructured<'_>) -> Result<f64> {
    Ok(2f64.powf(f64::from(u.arbitrary::<i8>()?) / 4.0))
}

/// The bearing data of a kernel target: SI spec, grid, supplies, settings.
#[derive(Debug, Clone)]
pub struct BearingData {
    /// Geometry, clearance, profile, viscosity, ambient pressure.
    pub spec: BearingSpec<f64>,
    /// `Nθ` (small: 0…24, below 8 invalid).
    pub n_theta: usize,
    /// `Nz` (small: 0…7, below 3 invalid).
    pub n_z: usize,
    /// Axial edges.
    pub axial: AxialBoundary,
    /// Up to three supplies.
    pub supplies: Vec<SupplySpec<f64>>,
    /// Solver settings.
    pub settings: SolverSettings<f64>,
}

impl BearingData {
    /// Bearing data from the fuzzer's bytes, around a 50 mm, L/D = 1/2
    /// bearing with 50 µm clearance.
    pub fn arbitrary(u: &mut Unstructured<'_>) -> Result<Self> {
        let diameter = num(u, 0.05)?;
        let spec = BearingSpec {
            diameter,
            length: num(u, 0.025)?,
            clearance: if u.ratio(1u8, 4)? {
                Clearance {
                    cold: num(u, 50e-6)?,
                    temperature_rise: num(u, 100.0)?,
                    alpha_rod: num(u, 2e-5)?,
                    alpha_pin: num(u, 1.2e-5)?,
                }
            } else {
                Clearance::fixed(num(u, 50e-6)?)
            },
            profile: BoreProfile {
                lemon: if u.ratio(1u8, 4)? {
                    Some(Lemon {
                        depth: num(u, 5e-6)?,
                        angle: num(u, 0.5)?,
                    })
                } else {
                    None
                },
                crush: if u.ratio(1u8, 4)? {
                    Some(CrushRelief {
                        depth: num(u, 5e-6)?,
                        width: num(u, 0.005)?,
                    })
                } else {
                    None
                },
            },
            viscosity: num(u, 0.01)?,
            ambient_pressure: if u.ratio(1u8, 3)? { num(u, 1e5)? } else { 0.0 },
        };
        let n_theta = usize::from(u.int_in_range(0u8..=24)?);
        let n_z = usize::from(u.int_in_range(0u8..=7)?);
        let axial = if u.ratio(1u8, 4)? {
            AxialBoundary::Sealed
        } else {
            AxialBoundary::Ambient
        };
        let mut supplies = Vec::new();
        for _ in 0..u.int_in_range(0u8..=3)? {
            let angle = num(u, core::f64::consts::PI)?;
            let pressure = if u.ratio(1u8, 2)? { num(u, 2e5)? } else { 0.0 };
            supplies.push(if u.arbitrary()? {
                SupplySpec::AxialGroove { angle, pressure }
            } else {
                SupplySpec::Hole {
                    angle,
                    z: if u.ratio(1u8, 2)? {
                        num(u, 0.005)?
                    } else {
                        0.0
                    },
                    diameter: num(u, 0.005)?,
                    pressure,
                }
            });
        }
        let defaults = SolverSettings::<f64>::default();
        let settings = SolverSettings {
            tolerance: if u.ratio(1u8, 4)? {
                num(u, 1e-10)?
            } else {
                defaults.tolerance
            },
            max_iterations: if u.ratio(1u8, 4)? {
                u32::from(u.int_in_range(0u8..=60)?)
            } else {
                30
            },
            load_tolerance: if u.ratio(1u8, 4)? {
                num(u, 1e-9)?
            } else {
                defaults.load_tolerance
            },
            couette: if u.arbitrary()? {
                CouetteScheme::Upwind
            } else {
                CouetteScheme::Centred
            },
            load_balance: if u.ratio(1u8, 4)? {
                LoadBalance::Outer
            } else {
                defaults.load_balance
            },
            elastic_tolerance: if u.ratio(1u8, 4)? {
                num(u, 1e-8)?
            } else {
                defaults.elastic_tolerance
            },
            ..defaults
        };
        Ok(Self {
            spec,
            n_theta,
            n_z,
            axial,
            supplies,
            settings,
        })
    }

    /// The kernel bearing with formulations `cavitation` and `asperity`.
    ///
    /// # Errors
    /// The kernel's validation errors.
    pub fn bearing<C: CavitationModel<f64>, A: AsperityModel<f64>>(
        &self,
        cavitation: C,
        asperity: A,
    ) -> core::result::Result<Bearing<f64, C, A>, KernelError> {
        Bearing::new(
            self.spec,
            self.n_theta,
            self.n_z,
            self.axial,
            &self.supplies,
            self.settings,
            cavitation,
            asperity,
        )
    }
}

/// Code that runs on a bearing of any formulation pair.
pub trait BearingJob {
    /// Runs on `bearing`.
    fn run<C: CavitationModel<f64>, A: AsperityModel<f64>>(
        self,
        u: &mut Unstructured<'_>,
        bearing: &Bearing<f64, C, A>,
    ) -> Result<()>;
}

/// Picks a cavitation model (complementarity on block-cyclic LU or
/// multigrid, p-θ) and an asperity model (none, Greenwood–Tripp, linear,
/// with arbitrary parameters), builds the bearing and runs `job` on it. An
/// invalid model parameter or bearing must be a typed error: the target
/// then stops there.
///
/// # Errors
/// Only when the fuzzer's bytes run out.
pub fn with_bearing(
    u: &mut Unstructured<'_>,
    data: &BearingData,
    job: impl BearingJob,
) -> Result<()> {
    match u.int_in_range(0u8..=2)? {
        0 => with_asperity(u, data, Complementarity::new(), job),
        1 => with_asperity(u, data, Complementarity::with_linear(Multigrid), job),
        _ => with_asperity(u, data, PTheta::default(), job),
    }
}

fn with_asperity<C: CavitationModel<f64>>(
    u: &mut Unstructured<'_>,
    data: &BearingData,
    cavitation: C,
    job: impl BearingJob,
) -> Result<()> {
    match u.int_in_range(0u8..=2)? {
        0 => build_and_run(u, data, cavitation, Ok(NoContact), job),
        1 => {
            let f52 = if u.arbitrary()? {
                F52::SeedFit
            } else {
                F52::Exact
            };
            let model = GreenwoodTripp::from_roughness_parameter(
                num(u, 1.2e-6)?,
                num(u, 1e-5)?,
                num(u, 0.04)?,
                num(u, 1.15e11)?,
                f52,
            );
            build_and_run(u, data, cavitation, model, job)
        }
        _ => {
            let model = LinearContact::new(num(u, 1e-6)?, num(u, 1e13)?);
            build_and_run(u, data, cavitation, model, job)
        }
    }
}

fn build_and_run<C: CavitationModel<f64>, A: AsperityModel<f64>>(
    u: &mut Unstructured<'_>,
    data: &BearingData,
    cavitation: C,
    asperity: core::result::Result<A, KernelError>,
    job: impl BearingJob,
) -> Result<()> {
    let Ok(asperity) = asperity else {
        return Ok(());
    };
    match data.bearing(cavitation, asperity) {
        Ok(b) => job.run(u, &b),
        Err(_) => Ok(()),
    }
}

/// Panics unless every output field of `s` is finite.
pub fn assert_finite_solution(s: &SteadySolution<f64>) {
    let fields = [
        s.displacement[0],
        s.displacement[1],
        s.eccentricity_ratio,
        s.load[0],
        s.load[1],
        s.load_magnitude,
        s.film_load[0],
        s.film_load[1],
        s.asperity_load[0],
        s.asperity_load[1],
        s.attitude_angle,
        s.sommerfeld,
        s.max_pressure,
        s.max_pressure_at[0],
        s.max_pressure_at[1],
        s.max_asperity_pressure,
        s.max_asperity_pressure_at[0],
        s.max_asperity_pressure_at[1],
        s.contact_area_fraction,
        s.min_film,
        s.min_film_at[0],
        s.min_film_at[1],
        s.friction_force,
        s.fluid_friction_force,
        s.asperity_friction_force,
        s.friction_power,
        s.side_flow,
        s.supply_flow,
        s.inlet_flow,
        s.cavitated_fraction,
        s.liquid_volume,
        s.clearance,
        s.film.mass_residual,
        s.film.complementarity_residual,
    ];
    for (i, x) in fields.iter().enumerate() {
        assert!(x.is_finite(), "output field {i} is {x}: {s:?}");
    }
}

/// Panics unless the residuals of `r` are finite.
pub fn assert_finite_report(r: &CoupledReport<f64>) {
    assert!(r.load_residual.is_finite(), "load residual: {r:?}");
    assert!(r.elastic_residual.is_finite(), "elastic residual: {r:?}");
    assert!(r.film.mass_residual.is_finite(), "mass residual: {r:?}");
}

/// Panics unless every value of every field is finite.
pub fn assert_finite_fields(fields: &[&[f64]]) {
    for (f, field) in fields.iter().enumerate() {
        if let Some((k, x)) = field.iter().enumerate().find(|(_, x)| !x.is_finite()) {
            panic!("field {f} is {x} at node {k}");
        }
    }
}

/// Elastic inputs from the fuzzer: rigid, a Winkler liner, or a modal
/// compliance of up to two arbitrary modes, with an optional gap offset;
/// the owned arrays the kernel borrows.
#[derive(Debug, Clone, Default)]
pub struct ElasticData {
    /// `None` rigid, `Some(k)` a Winkler liner of `k` m/Pa.
    pub winkler: Option<f64>,
    /// Modal shapes (column-major) and values; empty without modes.
    pub shapes: Vec<f64>,
    /// Modal values, m/N.
    pub values: Vec<f64>,
    /// Gap offset per node, m, if any.
    pub offset: Option<Vec<f64>>,
}

impl ElasticData {
    /// Elastic data for a grid of `n` nodes.
    pub fn arbitrary(u: &mut Unstructured<'_>, n: usize) -> Result<Self> {
        let mut d = Self::default();
        match u.int_in_range(0u8..=5)? {
            0 => d.winkler = Some(num(u, 1e-12)?),
            1 => {
                for _ in 0..u.int_in_range(1u8..=2)? {
                    let (a, k) = (num(u, 1.0)?, f64::from(u.int_in_range(0u8..=3)?));
                    d.shapes
                        .extend((0..n).map(|i| a * (k * i as f64 * 0.1).cos()));
                    d.values.push(num(u, 1e-12)?);
                }
                // A wrong length now and then.
                if u.ratio(1u8, 16)? {
                    d.shapes.pop();
                }
            }
            _ => {}
        }
        if u.ratio(1u8, 4)? {
            let (a, b) = (num(u, 2e-6)?, num(u, 1e-6)?);
            d.offset = Some((0..n).map(|i| a + b * (i as f64 * 0.3).sin()).collect());
        }
        Ok(d)
    }

    /// The kernel's view.
    pub fn elastic(&self) -> bigend_kernel::elastic::Elastic<'_, f64> {
        use bigend_kernel::elastic::{Compliance, Elastic};
        let compliance = match self.winkler {
            Some(per_pressure) => Compliance::Winkler { per_pressure },
            None if !self.values.is_empty() => Compliance::Modal {
                shapes: &self.shapes,
                values: &self.values,
            },
            None => Compliance::Rigid,
        };
        Elastic {
            compliance,
            offset: self.offset.as_deref(),
        }
    }
}

/// Panics unless a converged film meets its tolerance: the mass and
/// complementarity residuals of the final film solve within
/// `settings.tolerance`.
pub fn assert_converged(s: &SteadySolution<f64>, settings: &SolverSettings<f64>) {
    assert!(
        s.film.mass_residual <= settings.tolerance
            && s.film.complementarity_residual <= settings.tolerance,
        "converged film outside its tolerance {}: {:?}",
        settings.tolerance,
        s.film
    );
}
