//! The kernel and the formulations are generic over the scalar: an `f32`
//! solve agrees with the `f64` one to single precision.
//!
//! Tolerance: 1e-4 relative on the load, the f32 film tolerance (scaled mass
//! and complementarity residuals; about 10³ ulps of the largest residual
//! terms). Observed on 48 × 12: 1e-6.

use bigend_formulations::{Complementarity, PTheta};
use bigend_kernel::bearing::{Bearing, BearingSpec, OperatingPoint, SupplySpec};
use bigend_kernel::film::SolverSettings;
use bigend_kernel::gap::{BoreProfile, Clearance};
use bigend_kernel::grid::AxialBoundary;
use bigend_kernel::models::{CavitationModel, NoContact};
use bigend_kernel::workspace::Workspace;

use crate::common::grooved_at_max_gap;

fn check<C: CavitationModel<f32> + CavitationModel<f64> + Copy>(model: C) {
    let spec = BearingSpec::<f32> {
        diameter: 0.05,
        length: 0.05,
        clearance: Clearance::fixed(50e-6),
        profile: BoreProfile::default(),
        viscosity: 0.01,
        ambient_pressure: 0.0,
    };
    let groove = [SupplySpec::AxialGroove {
        angle: core::f32::consts::PI,
        pressure: 0.0,
    }];
    let settings = SolverSettings {
        tolerance: 1e-4,
        ..SolverSettings::default()
    };
    let b = Bearing::new(
        spec,
        48,
        12,
        AxialBoundary::Ambient,
        &groove,
        settings,
        model,
        NoContact,
    )
    .expect("valid f32 bearing");
    let mut ws = Workspace::new(&b);
    let (mut state, mut scratch) = ws.split();
    let omega = 3000.0 * core::f32::consts::PI / 30.0;
    let single = b
        .solve_position(
            &OperatingPoint::steady(omega),
            [0.6 * 50e-6, 0.0],
            &mut state,
            &mut scratch,
        )
        .expect("f32 solve");
    let double = grooved_at_max_gap(model, 0.05, 48, 12, 0.6);
    let rel =
        (f64::from(single.load_magnitude) - double.load_magnitude).abs() / double.load_magnitude;
    eprintln!(
        "{}: f32 load {} N ({} film iterations) vs f64 {} N: {rel:.2e}",
        <C as CavitationModel<f64>>::NAME,
        single.load_magnitude,
        single.film.iterations,
        double.load_magnitude
    );
    assert!(rel < 1e-4, "f32 vs f64 load: {rel}");
}

#[test]
fn f32_solve_agrees_with_f64() {
    check(Complementarity::new());
}

#[test]
fn p_theta_f32_solve_agrees_with_f64() {
    check(PTheta::default());
}
