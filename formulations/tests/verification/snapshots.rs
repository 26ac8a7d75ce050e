//! Snapshot of the reference cases under both formulations (insta): a
//! fixed-width table of the results (`{:12.5e}`, five significant digits, so
//! last-bit differences between machines do not show) and the integer solver
//! counters. A change in any of them — physics, discretisation or solver —
//! shows up as a snapshot diff to review (`INSTA_UPDATE=always` or
//! `cargo insta review` to accept).

use core::fmt::Write;

use bigend_formulations::{Complementarity, PTheta};
use bigend_kernel::bearing::SteadySolution;
use bigend_kernel::models::CavitationModel;

use crate::common::{DIAMETER, grooved_at_max_gap};

fn row(out: &mut String, case: &str, s: &SteadySolution<f64>) {
    writeln!(
        out,
        "{case:<22} {:12.5e} {:12.5e} {:12.5e} {:12.5e} {:12.5e} {:6}",
        s.load_magnitude,
        s.attitude_angle.to_degrees(),
        s.max_pressure,
        s.friction_force,
        s.cavitated_fraction,
        s.film.iterations
    )
    .expect("write to a string");
}

fn table<C: CavitationModel<f64> + Copy>(model: C) -> String {
    let mut out = format!(
        "{:<22} {:>12} {:>12} {:>12} {:>12} {:>12} {:>6}\n",
        "case", "load N", "attitude", "p_max Pa", "friction N", "cavitated", "iter"
    );
    for eps in [0.2, 0.6, 0.9] {
        row(
            &mut out,
            &format!("L/D=1 eps={eps}"),
            &grooved_at_max_gap(model, DIAMETER, 72, 18, eps),
        );
    }
    row(
        &mut out,
        "L/D=1/8 eps=0.6",
        &grooved_at_max_gap(model, DIAMETER / 8.0, 72, 9, 0.6),
    );
    out
}

#[test]
fn complementarity_reference_table() {
    insta::assert_snapshot!(table(Complementarity::new()));
}

#[test]
fn p_theta_reference_table() {
    insta::assert_snapshot!(table(PTheta::default()));
}
