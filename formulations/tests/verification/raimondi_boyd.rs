//! Raimondi & Boyd (1958), full journal bearing, L/D = 1, flooded axial groove
//! on the line of maximum gap (`fixtures/reference/raimondi_boyd_LD1.csv`).
//!
//! Tolerances (from the issue): Sommerfeld number and attitude angle 3 %,
//! `P/p_max` and side-flow ratio `Q_s/Q` 5 %. The table values are read off
//! design charts to about three digits, and Raimondi–Boyd use the Reynolds
//! (Swift–Stieber) condition, to which the mass-conserving JFO film reduces
//! when the film reforms at a flooded groove; the remaining difference is the
//! discretisation, well below the tolerances at 144 × 36 (grid convergence is
//! reported by `bigend refine`).
//!
//! `Q` is the inlet flow (gross flow from the groove into the film) and `Q_s`
//! the side leakage; `P = W/(L D)`.

use bigend_formulations::{Complementarity, PTheta};
use bigend_kernel::models::CavitationModel;

use crate::common::{DIAMETER, grooved_at_max_gap, reference_rows, rel};

fn check<C: CavitationModel<f64> + Copy>(model: C) {
    let rows = reference_rows("raimondi_boyd_LD1.csv");
    let mut checked = 0;
    for row in rows {
        let (eps, phi_deg, s_ref, qs_q_ref, p_pmax_ref) = (row[0], row[2], row[3], row[6], row[7]);
        if ![0.2, 0.4, 0.6, 0.8, 0.9].contains(&eps) {
            continue;
        }
        let sol = grooved_at_max_gap(model, DIAMETER, 144, 36, eps);
        let attitude = sol.attitude_angle.to_degrees();
        let unit_load = sol.load_magnitude / (DIAMETER * DIAMETER);
        let p_pmax = unit_load / sol.max_pressure;
        let qs_q = sol.side_flow / sol.inlet_flow;
        eprintln!(
            "{}: eps {eps}: S {:.5} (ref {s_ref}), phi {attitude:.2} (ref {phi_deg}), P/pmax {p_pmax:.4} (ref {p_pmax_ref}), Qs/Q {qs_q:.4} (ref {qs_q_ref}), film iterations {}",
            C::NAME,
            sol.sommerfeld,
            sol.film.iterations
        );
        assert!(
            rel(sol.sommerfeld, s_ref) < 0.03,
            "eps {eps}: S {} vs {s_ref}",
            sol.sommerfeld
        );
        assert!(
            rel(attitude, phi_deg) < 0.03,
            "eps {eps}: attitude {attitude} vs {phi_deg}"
        );
        assert!(
            rel(p_pmax, p_pmax_ref) < 0.05,
            "eps {eps}: P/pmax {p_pmax} vs {p_pmax_ref}"
        );
        assert!(
            rel(qs_q, qs_q_ref) < 0.05,
            "eps {eps}: Qs/Q {qs_q} vs {qs_q_ref}"
        );
        checked += 1;
    }
    assert_eq!(checked, 5, "all five eccentricities are in the table");
}

#[test]
fn complementarity_matches_raimondi_boyd_ld1() {
    check(Complementarity::new());
}

#[test]
fn p_theta_matches_raimondi_boyd_ld1() {
    check(PTheta::default());
}
