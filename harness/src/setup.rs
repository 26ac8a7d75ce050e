//! From a validated [`Case`] to kernel objects: bearing data, supplies,
//! settings, operating point, start positions; and from kernel errors back to
//! case keys.

use bigend_formulations::greenwood_tripp::GreenwoodTripp;
use bigend_formulations::linear::sparse_lu::SparseLu;
use bigend_formulations::multigrid::Multigrid;
use bigend_formulations::{Complementarity, LinearContact, PTheta};
use bigend_kernel::bearing::{Bearing, BearingSpec, OperatingPoint, SupplySpec};
use bigend_kernel::film::{LoadBalance, SolverSettings};
use bigend_kernel::flow_factors::FlowFactors;
use bigend_kernel::gap::{BoreProfile, Clearance, CrushRelief, Lemon};
use bigend_kernel::models::{AsperityModel, CavitationModel, NoContact};
use bigend_kernel::{InputField, KernelError, Solver};

use crate::case::{
    Asperity, Case, Cavitation, FlowFactorModel, GridSize, Linear, Plugin, SteadyInput,
    SteadyTarget, SupplyKind,
};
use crate::solve::SolveError;

/// Eccentricity ratio of the start guess of a prescribed-load solve.
pub const LOAD_START_ECCENTRICITY: f64 = 0.5;
/// Angle (degrees) by which the start guess runs ahead of the load, in the
/// sense of rotation.
pub const LOAD_START_LEAD_DEG: f64 = 45.0;
/// Reference speed (rad/s) of the non-dimensionalisation when the journal
/// does not rotate (`speed_rpm = 0`).
pub const STANDSTILL_REFERENCE_SPEED: f64 = 1.0;

/// A job generic over the cavitation model, which [`with_cavitation`] runs
/// with the model the case names: run-time names pick compile-time models.
pub trait CavitationJob {
    /// What the job returns.
    type Output;
    /// Runs the job with `cavitation`.
    fn run<C: CavitationModel<f64>>(self, cavitation: C) -> Self::Output;
}

/// The linear solver a complementarity run of `case` on `grid` uses
/// (`solver.linear` resolved for the grid), `None` for p-θ.
pub fn linear_solver(case: &Case, grid: GridSize) -> Option<Linear> {
    (case.cavitation == Cavitation::Complementarity).then(|| {
        case.solver
            .linear
            .resolve(grid.circumferential * grid.axial)
    })
}

/// Runs `job` with the case's cavitation formulation, and for
/// complementarity the linear solver [`linear_solver`] picks: the first
/// level of the dispatch (the asperity model is the second).
pub fn with_cavitation<J: CavitationJob>(case: &Case, grid: GridSize, job: J) -> J::Output {
    let pair = case.solver.pair_function;
    match linear_solver(case, grid) {
        None => job.run(PTheta::default()),
        Some(Linear::Auto | Linear::BlockCyclic) => job.run(Complementarity::new().with_pair(pair)),
        Some(Linear::Multigrid) => job.run(Complementarity::with_linear(Multigrid).with_pair(pair)),
        Some(Linear::SparseLu) => {
            job.run(Complementarity::with_linear(SparseLu::default()).with_pair(pair))
        }
    }
}

/// The kernel's bearing data for `case`.
pub fn bearing_spec(case: &Case) -> BearingSpec<f64> {
    let b = &case.bearing;
    let clearance = match b.thermal {
        None => Clearance::fixed(b.radial_clearance),
        Some(t) => Clearance {
            cold: b.radial_clearance,
            temperature_rise: t.temperature_rise,
            alpha_rod: t.alpha_rod,
            alpha_pin: t.alpha_pin,
        },
    };
    let p = &b.profile;
    let profile = BoreProfile {
        lemon: (p.lemon_depth > 0.0).then(|| Lemon {
            depth: p.lemon_depth,
            angle: p.lemon_angle_deg.to_radians(),
        }),
        crush: (p.crush_depth > 0.0).then_some(CrushRelief {
            depth: p.crush_depth,
            width: p.crush_width,
        }),
    };
    BearingSpec {
        diameter: b.diameter,
        length: b.length,
        clearance,
        profile,
        viscosity: case.viscosity,
        ambient_pressure: b.ambient_pressure,
    }
}

/// The kernel's supply list for `case` (angles in radians); a crankpin hole
/// at its position at `φ = 0` (the crank-fixed angle `θ_h0`: a cycle runner
/// moves it).
pub fn supply_specs(case: &Case) -> Vec<SupplySpec<f64>> {
    case.supplies
        .iter()
        .map(|s| match s.kind {
            SupplyKind::AxialGroove => SupplySpec::AxialGroove {
                angle: s.angle_deg.to_radians(),
                pressure: s.pressure,
            },
            SupplyKind::Hole { z, diameter } | SupplyKind::CrankpinHole { z, diameter } => {
                SupplySpec::Hole {
                    angle: s.angle_deg.to_radians(),
                    z,
                    diameter,
                    pressure: s.pressure,
                }
            }
        })
        .collect()
}

/// The film solver settings of `case`.
pub fn solver_settings(case: &Case) -> SolverSettings<f64> {
    SolverSettings {
        tolerance: case.solver.tolerance,
        max_iterations: case.solver.max_iterations,
        load_tolerance: case.solver.load_tolerance,
        elastic_tolerance: case.solver.elastic_tolerance,
        couette: case.solver.couette,
        load_balance: LoadBalance::default(),
        elastic_coupling: case.solver.elastic_coupling,
    }
}

/// The kernel's operating point of `steady`: `ω = 2π n/60`, `ω_ref = |ω|`,
/// or [`STANDSTILL_REFERENCE_SPEED`] when the journal does not rotate.
pub fn operating_point(steady: &SteadyInput) -> OperatingPoint<f64> {
    let omega = steady.omega();
    if omega == 0.0 {
        OperatingPoint {
            journal_speed: 0.0,
            reference_speed: STANDSTILL_REFERENCE_SPEED,
        }
    } else {
        OperatingPoint::steady(omega)
    }
}

/// The asperity model of a case as a kernel value: one variant per
/// [`Asperity`], holding the model built from `[surface]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Contact {
    /// Smooth surfaces.
    None(NoContact),
    /// Greenwood–Tripp contact.
    GreenwoodTripp(GreenwoodTripp<f64>),
    /// Linear complementarity contact.
    Linear(LinearContact<f64>),
}

/// A case whose asperity or flow-factor model lacks its `[surface]` data (a
/// case changed after validation, for example by a compare axis it was not
/// loaded for).
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("{} has no [surface] data in this case", .0.describe())]
pub struct MissingSurface(pub Plugin);

impl Contact {
    /// The kernel model of `case.asperity`.
    ///
    /// # Errors
    /// [`MissingSurface`] when the case holds no data for the model (a case
    /// validated by [`Case::load`] for its model always does).
    pub fn of(case: &Case) -> Result<Self, MissingSurface> {
        let missing = MissingSurface(Plugin::Asperity(case.asperity));
        Ok(match case.asperity {
            Asperity::None => Self::None(NoContact),
            Asperity::GreenwoodTripp => {
                Self::GreenwoodTripp(case.surface.greenwood_tripp.ok_or(missing)?.model)
            }
            Asperity::Linear => Self::Linear(case.surface.linear.ok_or(missing)?.model),
        })
    }
}

/// The average-flow setting of `case.flow_factors`: the composite roughness
/// `σ` (m) and the kernel's flow factors, or `None` for a smooth film.
///
/// # Errors
/// [`MissingSurface`] when the case holds no data for the model (a case
/// validated by [`Case::load`] for its model always does).
pub fn average_flow(case: &Case) -> Result<Option<(f64, FlowFactors<f64>)>, MissingSurface> {
    match case.flow_factors {
        FlowFactorModel::None => Ok(None),
        FlowFactorModel::PatirCheng => case
            .surface
            .flow_factors
            .map(|f| Some((f.roughness, f.factors)))
            .ok_or(MissingSurface(Plugin::FlowFactors(case.flow_factors))),
    }
}

/// Builds the bearing of `case` on `grid` with cavitation model `cavitation`
/// and asperity model `asperity` (no damage), with the friction settings of
/// `[surface]` and, with `model.flow_factors = "patir-cheng"`, the average
/// Reynolds equation ([`average_flow`]; a run-time setting of the bearing,
/// not a dispatch level).
///
/// # Errors
/// The kernel's validation errors (see [`kernel_key`] for the case keys), or
/// [`SolveError::MissingSurface`].
pub fn build_bearing<C: CavitationModel<f64>, A: AsperityModel<f64>>(
    case: &Case,
    grid: GridSize,
    cavitation: C,
    asperity: A,
) -> Result<Bearing<f64, C, A>, SolveError> {
    let average = average_flow(case)?;
    let bearing = Bearing::new(
        bearing_spec(case),
        grid.circumferential,
        grid.axial,
        case.bearing.axial_boundary,
        &supply_specs(case),
        solver_settings(case),
        cavitation,
        asperity,
    )?
    .with_friction(case.surface.friction)?;
    Ok(match average {
        None => bearing,
        Some((sigma, factors)) => bearing.with_average_flow(sigma, factors)?,
    })
}

/// Journal displacement (m) for eccentricity ratio `eps` in direction
/// `angle_deg`: `e = ε c_op (cos α, sin α)`.
pub fn position_displacement(eps: f64, angle_deg: f64, clearance: f64) -> [f64; 2] {
    let (s, c) = angle_deg.to_radians().sin_cos();
    [eps * clearance * c, eps * clearance * s]
}

/// Start displacement (m) of a prescribed-load solve: `ε = 0.5` in the
/// direction of the load turned by 45° in the sense of rotation (the journal
/// runs ahead of the load); straight along the load without rotation.
pub fn load_start(load: [f64; 2], clearance: f64, omega: f64) -> [f64; 2] {
    let lead = if omega > 0.0 {
        LOAD_START_LEAD_DEG
    } else if omega < 0.0 {
        -LOAD_START_LEAD_DEG
    } else {
        0.0
    };
    let angle = load[1].atan2(load[0]).to_degrees() + lead;
    position_displacement(LOAD_START_ECCENTRICITY, angle, clearance)
}

/// The case key a kernel error is traced back to.
pub fn kernel_key(err: &KernelError, case: &Case) -> String {
    // The operating-point keys: of the steady point, or of the cycle.
    let (table, target, speed, load) = match (&case.steady, &case.cycle) {
        (Some(s), _) => (
            "steady",
            match s.target {
                SteadyTarget::Position { .. } => "steady.eccentricity_ratio",
                SteadyTarget::Load { .. } => "steady.load_n",
            },
            "steady.speed_rpm",
            "steady.load_n",
        ),
        (None, Some(c)) => ("cycle", "cycle", "engine.speed_rpm", c.load.key()),
        (None, None) => ("case.kind", "case.kind", "case.kind", "case.kind"),
    };
    match *err {
        KernelError::InvalidInput { field } => match field {
            InputField::GridCircumferential => "grid.circumferential".into(),
            InputField::GridAxial => "grid.axial".into(),
            InputField::Diameter => "bearing.diameter".into(),
            InputField::Length => "bearing.length".into(),
            InputField::RadialClearance => "bearing.radial_clearance".into(),
            InputField::ThermalClearance => "bearing.thermal".into(),
            InputField::Viscosity => "lubricant.viscosity".into(),
            InputField::Speed => speed.into(),
            InputField::Eccentricity => target.into(),
            InputField::Load => load.into(),
            InputField::LemonProfile => "bearing.profile.lemon_depth".into(),
            InputField::CrushRelief => "bearing.profile.crush_depth".into(),
            InputField::Supply(i) => format!("supply[{i}]"),
            InputField::AmbientPressure => "bearing.ambient_pressure".into(),
            InputField::SolverSettings => "solver".into(),
            InputField::Friction => "surface.boundary_friction".into(),
            InputField::Roughness => "surface.roughness".into(),
            InputField::ContactThreshold => "surface.contact_threshold".into(),
            InputField::ContactStiffness => "surface.contact_stiffness".into(),
            InputField::CrankRadius => "engine.crank_radius".into(),
            InputField::RodLength => "engine.rod_length".into(),
            InputField::PistonDiameter => "engine.piston_diameter".into(),
            InputField::ReciprocatingMass => "engine.reciprocating_mass".into(),
            InputField::RotatingMass => "engine.rotating_mass".into(),
            InputField::CrankSpeed => "engine.speed_rpm".into(),
            InputField::Compliance => "elastic".into(),
            InputField::Damage => "model.damage".into(),
            // Not case inputs: the harness built them.
            InputField::TimeStep | InputField::Field => table.into(),
        },
        KernelError::NotConverged {
            solver: Solver::LoadBalance,
            ..
        } => load.into(),
        // Too stiff a film against too soft a structure.
        KernelError::NotConverged {
            solver: Solver::Elastic,
            ..
        } => "elastic".into(),
        KernelError::NotConverged { .. } => "solver.max_iterations".into(),
        KernelError::FilmCollapse { .. } => target.into(),
        KernelError::CapacityExceeded { .. } => "supply".into(),
        KernelError::BufferTooSmall { .. } => "grid".into(),
        KernelError::Linear(_) => "solver".into(),
        // The operating point's loads or speeds drove a result out of range.
        KernelError::NotFinite { .. } => table.into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::Case;

    fn close(a: [f64; 2], b: [f64; 2]) -> bool {
        (a[0] - b[0]).abs() < 1e-15 && (a[1] - b[1]).abs() < 1e-15
    }

    #[test]
    fn displacements() {
        let c = 50e-6;
        assert!(close(position_displacement(0.6, 0.0, c), [30e-6, 0.0]));
        assert!(close(position_displacement(0.5, 90.0, c), [0.0, 25e-6]));
        let s = 0.5 * c / 2f64.sqrt();
        // Load along +x, positive speed: start at +45°.
        assert!(close(load_start([2000.0, 0.0], c, 10.0), [s, s]));
        // Negative speed: −45°.
        assert!(close(load_start([2000.0, 0.0], c, -10.0), [s, -s]));
        // Load along −y, positive speed: −90° + 45° = −45°.
        assert!(close(load_start([0.0, -5.0], c, 1.0), [s, -s]));
    }

    #[test]
    fn kernel_errors_map_to_keys() {
        let case = Case::from_toml(crate::case::tests::BASE).unwrap();
        let key = |e| kernel_key(&e, &case);
        assert_eq!(
            key(KernelError::InvalidInput {
                field: InputField::RadialClearance
            }),
            "bearing.radial_clearance"
        );
        assert_eq!(
            key(KernelError::InvalidInput {
                field: InputField::Supply(2)
            }),
            "supply[2]"
        );
        assert_eq!(
            key(KernelError::FilmCollapse { node: 3 }),
            "steady.eccentricity_ratio"
        );
        assert_eq!(
            key(KernelError::NotConverged {
                solver: Solver::Film,
                iterations: 1,
                residual: 1.0
            }),
            "solver.max_iterations"
        );
        assert_eq!(
            key(KernelError::NotConverged {
                solver: Solver::LoadBalance,
                iterations: 1,
                residual: 1.0
            }),
            "steady.load_n"
        );
        assert_eq!(
            key(KernelError::NotConverged {
                solver: Solver::Elastic,
                iterations: 1,
                residual: 1.0
            }),
            "elastic"
        );
    }

    #[test]
    fn kernel_errors_of_a_cycle_case_map_to_its_keys() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data");
        let text = include_str!("../tests/data/cycle-case.toml");
        let case = Case::from_toml_in(text, &dir).unwrap();
        let key = |field| kernel_key(&KernelError::InvalidInput { field }, &case);
        assert_eq!(key(InputField::CrankRadius), "engine.crank_radius");
        assert_eq!(key(InputField::RotatingMass), "engine.rotating_mass");
        assert_eq!(key(InputField::Speed), "engine.speed_rpm");
        assert_eq!(key(InputField::Load), "load.cylinder_pressure");
        assert_eq!(key(InputField::TimeStep), "cycle");
    }

    #[test]
    fn spec_and_point() {
        let mut case = Case::from_toml(crate::case::tests::BASE).unwrap();
        let spec = bearing_spec(&case);
        assert_eq!(spec.profile, BoreProfile::default());
        assert_eq!(spec.clearance, Clearance::fixed(50e-6));
        let s = supply_specs(&case);
        assert_eq!(
            s,
            vec![SupplySpec::AxialGroove {
                angle: core::f64::consts::PI,
                pressure: 0.0
            }]
        );
        let steady = case.steady.as_mut().unwrap();
        let op = operating_point(steady);
        assert_eq!(op.journal_speed, op.reference_speed);
        steady.speed_rpm = 0.0;
        let op = operating_point(steady);
        assert_eq!(op.journal_speed, 0.0);
        assert_eq!(op.reference_speed, STANDSTILL_REFERENCE_SPEED);
        steady.speed_rpm = -60.0;
        let op = operating_point(steady);
        assert!((op.journal_speed + core::f64::consts::TAU).abs() < 1e-12);
        assert!(op.reference_speed > 0.0);
    }
}
