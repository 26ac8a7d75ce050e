//! The coarse real-time case, `fixtures/hp-steel-12500-coarse.toml`, as
//! constants and kernel objects.
//!
//! Every value is the fixture's (its header gives their origin); the tests
//! of this crate load the fixture with the harness and compare the kernel
//! objects built here with the harness's, and the loads of every step.

use bigend_formulations::{Complementarity, LinearContact};
use bigend_kernel::KernelError;
use bigend_kernel::bearing::{Bearing, BearingSpec, FrictionSpec, SupplySpec};
use bigend_kernel::film::{CouetteScheme, ElasticCoupling, LoadBalance, SolverSettings};
use bigend_kernel::gap::{BoreProfile, Clearance, CrushRelief, Lemon};
use bigend_kernel::grid::AxialBoundary;
use bigend_kernel::kinematics::CrankSlider;
use bigend_kernel::scalar::{Real, cst};
use bigend_kernel::stepper::Integrator;

include!(concat!(env!("OUT_DIR"), "/cylinder_pressure.rs"));

/// Nodes around the bore (`grid.circumferential`).
pub const N_THETA: usize = 48;
/// Nodes across the width (`grid.axial`).
pub const N_Z: usize = 8;
/// Film nodes, the length of each film field.
pub const NODES: usize = N_THETA * N_Z;
/// Scalars of the stepper's memory ([`bigend_kernel::stepper::Stepper::memory`]
/// of [`bearing`]; a test checks it).
pub const REALS: usize = 28_014;
/// Indices (LU pivots) of the stepper's memory.
pub const INDICES: usize = 770;
/// Flags (node codes) of the stepper's memory.
pub const FLAGS: usize = 1_152;

/// Crank-angle step, degrees (`cycle.step_deg`).
pub const STEP_DEG: f64 = 2.0;
/// Steps per engine cycle (720° / [`STEP_DEG`]).
pub const STEPS: usize = 360;
/// Time integrator (`cycle.integrator`).
pub const INTEGRATOR: Integrator = Integrator::Bdf2;
/// Halvings of a failed step before the run stops (`cycle.max_step_halvings`).
pub const MAX_STEP_HALVINGS: u32 = 4;
/// Crank speed, rpm (`engine.speed_rpm`).
pub const SPEED_RPM: f64 = 12_500.0;
/// Crank-fixed angle `θ_h0` of the crankpin oil hole, degrees.
pub const HOLE_ANGLE_DEG: f64 = 90.0;

/// The cavitation model: complementarity on the dense block-cyclic LU, min
/// pair rows first (`solver.pair_function = "min"`, the default).
pub type Cavitation = Complementarity;
/// The coarse bearing in scalar `T`.
pub type CoarseBearing<T> = Bearing<T, Cavitation, LinearContact<T>>;

/// The bearing data: ∅34 × 15 mm, 20 µm cold clearance with the thermal
/// expansion of a steel rod on a steel pin (120 K), lemon shells with crush
/// relief, 5.5 mPa s.
pub fn spec<T: Real>() -> BearingSpec<T> {
    BearingSpec {
        diameter: cst(0.034),
        length: cst(0.015),
        clearance: Clearance {
            cold: cst(20e-6),
            temperature_rise: cst(120.0),
            alpha_rod: cst(11.5e-6),
            alpha_pin: cst(11.5e-6),
        },
        profile: BoreProfile {
            lemon: Some(Lemon {
                depth: cst(6e-6),
                angle: cst(25f64.to_radians()),
            }),
            crush: Some(CrushRelief {
                depth: cst(8e-6),
                width: cst(0.004),
            }),
        },
        viscosity: cst(0.0055),
        ambient_pressure: T::zero(),
    }
}

/// The film solver settings: the f32-reachable tolerances of the fixture's
/// `[solver]` table (crate docs), the defaults otherwise.
pub fn settings<T: Real>() -> SolverSettings<T> {
    SolverSettings {
        tolerance: cst(1e-4),
        max_iterations: 200,
        load_tolerance: cst(1e-4),
        elastic_tolerance: cst(1e-8),
        couette: CouetteScheme::Centred,
        load_balance: LoadBalance::Monolithic,
        elastic_coupling: ElasticCoupling::Monolithic,
    }
}

/// The linear contact: `h_c = 1.2 µm`, `k_c = 1e14 Pa/m`.
///
/// # Errors
/// None for these values; the kernel's validation of a contact model.
pub fn contact<T: Real>() -> Result<LinearContact<T>, KernelError> {
    LinearContact::new(cst(1.2e-6), cst(1e14))
}

/// Friction: `μ_b = 0.1`, the default cavitated shear.
pub fn friction<T: Real>() -> FrictionSpec<T> {
    FrictionSpec {
        boundary_coefficient: cst(0.1),
        ..FrictionSpec::default()
    }
}

/// The crank-slider mechanism and two-mass model of the steel rod at
/// 12 500 rpm.
pub fn crank<T: Real>() -> CrankSlider<T> {
    CrankSlider {
        crank_radius: cst(0.0243),
        rod_length: cst(0.0935),
        piston_diameter: cst(0.081),
        reciprocating_mass: cst(0.313),
        rotating_mass: cst(0.237),
        crank_speed: cst(SPEED_RPM * core::f64::consts::TAU / 60.0),
    }
}

/// The crankpin oil hole (∅5 mm on the mid-plane, 5 bar) at bore-frame
/// angle `angle` (rad).
pub fn supply<T: Real>(angle: T) -> SupplySpec<T> {
    SupplySpec::Hole {
        angle,
        z: T::zero(),
        diameter: cst(0.005),
        pressure: cst(5.0e5),
    }
}

/// The supply at crank angle `crank_deg`: the hole at `θ_h0 + φ + β(φ)`.
pub fn supply_at<T: Real>(crank_deg: T) -> SupplySpec<T> {
    let theta_h0 = cst::<T>(HOLE_ANGLE_DEG.to_radians());
    supply(crank::<T>().oil_hole_angle(theta_h0, radians(crank_deg)))
}

/// The coarse bearing: 48 × 8 nodes, ambient edges, the hole at `θ_h0`.
///
/// # Errors
/// None for these values; the kernel's validation of a bearing.
pub fn bearing<T: Real>() -> Result<CoarseBearing<T>, KernelError> {
    Bearing::new(
        spec(),
        N_THETA,
        N_Z,
        AxialBoundary::Ambient,
        &[supply(cst(HOLE_ANGLE_DEG.to_radians()))],
        settings(),
        Complementarity::new(),
        contact()?,
    )?
    .with_friction(friction())
}

/// `deg` in radians, as `f64::to_radians` computes it (one product with
/// `π/180`), so the f64 path matches the harness's bit for bit.
pub fn radians<T: Real>(deg: T) -> T {
    deg * cst(core::f64::consts::PI / 180.0)
}

/// Gauge cylinder pressure (Pa) at crank angle `crank_deg` (any angle:
/// periodic over 720°), by linear interpolation of [`CYLINDER_PRESSURE`],
/// past the last sample towards the first one 720° later (as the harness
/// reads a curve).
pub fn cylinder_pressure<T: Real>(crank_deg: T) -> T {
    let cycle = cst::<T>(720.0);
    let first = cst::<T>(CYLINDER_PRESSURE[0].0);
    let d = crank_deg - first;
    let t = first + (d - cycle * (d / cycle).floor());
    let hi = CYLINDER_PRESSURE.partition_point(|&(a, _)| cst::<T>(a) <= t);
    let (a0, v0) = CYLINDER_PRESSURE[hi.saturating_sub(1)];
    let (a1, v1) = CYLINDER_PRESSURE
        .get(hi)
        .copied()
        .unwrap_or((CYLINDER_PRESSURE[0].0 + 720.0, CYLINDER_PRESSURE[0].1));
    let (a0, v0, a1, v1) = (cst::<T>(a0), cst::<T>(v0), cst::<T>(a1), cst::<T>(v1));
    v0 + (t - a0) / (a1 - a0) * (v1 - v0)
}

/// Bearing load (N, rod frame) and relative speed `ω_rel` (rad/s) at crank
/// angle `crank_deg`: the two-mass model with the cylinder pressure.
pub fn load_at<T: Real>(crank_deg: T) -> ([T; 2], T) {
    let k = crank::<T>();
    let phi = radians(crank_deg);
    (
        k.bearing_load(phi, cylinder_pressure(crank_deg)),
        k.relative_speed(phi),
    )
}
