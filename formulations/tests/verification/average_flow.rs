//! Average Reynolds equation (Patir–Cheng flow factors, Wu–Zheng contact
//! factor) in the film solve.
//!
//! * As the roughness goes to zero the flow factors go to their smooth values
//!   and the smooth solution is recovered (σ = 1 nm at a minimum film of
//!   10 µm, `H/σ = 10⁴`: load within 1e-6 relative; observed identical to
//!   rounding, since every factor is 1 or 0 to machine precision there).
//! * Roughness of the seed-001 size (1.2 µm) changes the load at ε = 0.9
//!   (`H/σ ≈ 4` at the minimum film) by more than 0.1 % (observed +2.3 %).
//! * The scheme stays conservative: the transient whirl of `mass_balance`
//!   balances volume and boundary flow to 1e-9 of the film volume with
//!   `σ = 1.5 µm` (minimum film 10 µm, `H/σ ≈ 6.7`, up to `φ_x = 0.98`).

use bigend_formulations::{Complementarity, PTheta};
use bigend_kernel::bearing::Bearing;
use bigend_kernel::flow_factors::{FlowFactors, GammaRule};
use bigend_kernel::models::CavitationModel;

use crate::common::{rel, solve_at};
use crate::mass_balance::{conserves_mass, whirling_bearing};
use bigend_kernel::stepper::Integrator;

fn isotropic() -> FlowFactors<f64> {
    FlowFactors::equal_surfaces(1.0, GammaRule::Table).expect("valid flow factors")
}

fn load<C: CavitationModel<f64>>(b: &Bearing<f64, C>, eps: f64) -> f64 {
    solve_at(b, eps).load_magnitude
}

fn check<C: CavitationModel<f64> + Copy>(model: C) {
    let smooth = load(&whirling_bearing(model), 0.6);
    let tiny = load(
        &whirling_bearing(model)
            .with_average_flow(1e-9, isotropic())
            .expect("valid roughness"),
        0.6,
    );
    let rough = load(
        &whirling_bearing(model)
            .with_average_flow(1.2e-6, isotropic())
            .expect("valid roughness"),
        0.9,
    );
    let rough_smooth = load(&whirling_bearing(model), 0.9);
    eprintln!(
        "{}: smooth {smooth:.6} N, sigma 1 nm {tiny:.6} N (rel {:.2e}); eps 0.9: smooth {rough_smooth:.3} N, sigma 1.2 um {rough:.3} N",
        C::NAME,
        rel(tiny, smooth)
    );
    assert!(rel(tiny, smooth) < 1e-6, "smooth limit: {tiny} vs {smooth}");
    assert!(
        rel(rough, rough_smooth) > 1e-3,
        "roughness matters at H/sigma = 4"
    );
    conserves_mass(
        &whirling_bearing(model)
            .with_average_flow(1.5e-6, isotropic())
            .expect("valid roughness"),
        Integrator::Bdf2,
    );
}

#[test]
fn complementarity_average_flow() {
    check(Complementarity::new());
}

#[test]
fn p_theta_average_flow() {
    check(PTheta::default());
}
