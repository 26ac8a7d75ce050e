//! Short-bearing (Ocvirk) closed form at L/D = 1/8 (`fixtures/reference/analytic.md`).
//!
//! Tolerance 3 % on load and attitude (from the issue): the short-bearing
//! theory drops the circumferential pressure flow, an error of order
//! `(L/D)²`, and keeps pressure on `0 < θ < π` only, while the
//! mass-conserving film ruptures slightly past `π`. The grid-converged finite
//! bearing (480 × 65) carries 2.0 % less load than Ocvirk at ε = 0.6; the
//! 240 × 33 grid used here adds 0.1 % of discretisation error.

use bigend_formulations::{Complementarity, PTheta};
use bigend_kernel::models::CavitationModel;

use crate::common::{CLEARANCE, DIAMETER, OMEGA, VISCOSITY, grooved_at_max_gap, rel};

fn ocvirk(eps: f64, length: f64) -> (f64, f64) {
    let r = DIAMETER / 2.0;
    let base = VISCOSITY * OMEGA * r * length.powi(3) / (CLEARANCE * CLEARANCE);
    let w_eps = base * eps * eps / (1.0 - eps * eps).powi(2);
    let w_phi = base * core::f64::consts::PI * eps / (4.0 * (1.0 - eps * eps).powf(1.5));
    let attitude = (core::f64::consts::PI * (1.0 - eps * eps).sqrt() / (4.0 * eps)).atan();
    (w_eps.hypot(w_phi), attitude.to_degrees())
}

fn check<C: CavitationModel<f64> + Copy>(model: C) {
    let length = DIAMETER / 8.0;
    for eps in [0.3, 0.6] {
        let sol = grooved_at_max_gap(model, length, 240, 33, eps);
        let (w, phi) = ocvirk(eps, length);
        let attitude = sol.attitude_angle.to_degrees();
        eprintln!(
            "{}: eps {eps}: W {:.4} (Ocvirk {w:.4}), phi {attitude:.3} (Ocvirk {phi:.3})",
            C::NAME,
            sol.load_magnitude
        );
        assert!(
            rel(sol.load_magnitude, w) < 0.03,
            "eps {eps}: load {} vs {w}",
            sol.load_magnitude
        );
        assert!(
            rel(attitude, phi) < 0.03,
            "eps {eps}: attitude {attitude} vs {phi}"
        );
    }
}

#[test]
fn complementarity_matches_ocvirk_short_bearing() {
    check(Complementarity::new());
}

#[test]
fn p_theta_matches_ocvirk_short_bearing() {
    check(PTheta::default());
}
