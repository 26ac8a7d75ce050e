//! Formulation agreement under grid refinement on a bearing whose film
//! ruptures and reforms inside the domain.
//!
//! Case: L/D = 1, ε = 0.6 towards θ = 0, a 5 mm oil hole at the maximum gap
//! (θ = 180°, mid-plane) at 0.2 MPa. The film ruptures just after the minimum
//! film and, on the mid-plane, reforms near θ ≈ 150°, upstream of the hole.
//!
//! * On the same discretisation the two formulations solve the same discrete
//!   complementarity problem, so they agree to the solver tolerance on every
//!   grid (checked to 1e-8 relative in load).
//! * With the classic first-order upwind Couette scheme of p-θ codes
//!   ([`CouetteScheme::Upwind`]) against the default centred scheme for the
//!   complementarity model, the formulations differ on each grid; both
//!   converge to the same continuum solution, so the differences in load,
//!   attitude, cavitated area and mid-plane reformation-front position must
//!   shrink under refinement (three grids, refinement ratio 2, axial spacing
//!   halved too). The observed rates are printed. The test asserts a
//!   monotone decrease of all four differences, and an observed rate above
//!   0.5 for load and attitude, the smooth integrals (the upwind scheme is
//!   first order: about 1 is observed). The cavitated area counts nodes
//!   above a void threshold and the front is a sub-node estimate; their
//!   differences shrink too but at irregular rates (front: 1.3e-2°, 8.5e-3°,
//!   7.6e-3°, then below 5e-3° on a fourth grid 384 × 97 — already under 1 %
//!   of the grid spacing on the coarsest grid).

use bigend_formulations::{Complementarity, PTheta};
use bigend_kernel::bearing::{Bearing, OperatingPoint, SteadySolution, SupplySpec};
use bigend_kernel::film::{CouetteScheme, SolverSettings};
use bigend_kernel::grid::AxialBoundary;
use bigend_kernel::models::{CavitationModel, NoContact};
use bigend_kernel::workspace::Workspace;

use crate::common::{CLEARANCE, DIAMETER, OMEGA, rel, spec};

/// What is compared: load (N), attitude (deg), cavitated fraction, reformation front (deg).
#[derive(Debug, Clone, Copy)]
struct Outcome {
    load: f64,
    attitude: f64,
    cavitated: f64,
    front: f64,
}

/// Solves the hole-fed case and measures the mid-plane reformation front.
///
/// The front is where the pressure, zero in the cavity, starts to rise: the
/// first full node `e` after the cavity that starts behind the minimum film,
/// with the pressure extrapolated linearly from nodes `e` and `e + 1` back to
/// zero, `θ_front = θ_e − Δθ P_e/(P_{e+1} − P_e)` (a sub-node estimate; the
/// node index alone would quantise the front to the grid).
fn solve<C: CavitationModel<f64>>(
    model: C,
    scheme: CouetteScheme,
    nt: usize,
    nz: usize,
) -> (Outcome, SteadySolution<f64>) {
    let hole = [SupplySpec::Hole {
        angle: core::f64::consts::PI,
        z: 0.0,
        diameter: 0.005,
        pressure: 2e5,
    }];
    let settings = SolverSettings {
        couette: scheme,
        ..SolverSettings::default()
    };
    let b = Bearing::new(
        spec(DIAMETER),
        nt,
        nz,
        AxialBoundary::Ambient,
        &hole,
        settings,
        model,
        NoContact,
    )
    .expect("valid bearing");
    let mut ws = Workspace::new(&b);
    let (mut state, mut scratch) = ws.split();
    let sol = b
        .solve_position(
            &OperatingPoint::steady(OMEGA),
            [0.6 * CLEARANCE, 0.0],
            &mut state,
            &mut scratch,
        )
        .expect("solve");
    let mid = nz / 2;
    let cavitated = |i: usize| state.void_fraction[i * nz + mid] > 1e-6;
    let start = (0..nt)
        .find(|&i| cavitated(i))
        .expect("a cavity on the mid-plane");
    let end = (start..nt)
        .find(|&i| !cavitated(i))
        .expect("the cavity closes inside the film");
    let dth = 360.0 / nt as f64;
    let (pe, pn) = (
        state.pressure[end * nz + mid],
        state.pressure[(end + 1) * nz + mid],
    );
    let front = end as f64 * dth - dth * pe / (pn - pe);
    let outcome = Outcome {
        load: sol.load_magnitude,
        attitude: sol.attitude_angle.to_degrees(),
        cavitated: sol.cavitated_fraction,
        front,
    };
    (outcome, sol)
}

#[test]
fn same_discretisation_same_solution() {
    let (a, _) = solve(Complementarity::new(), CouetteScheme::Centred, 72, 19);
    let (b, _) = solve(PTheta::default(), CouetteScheme::Centred, 72, 19);
    eprintln!(
        "same scheme: load {} vs {}, front {} vs {}",
        a.load, b.load, a.front, b.front
    );
    assert!(rel(b.load, a.load) < 1e-8 && (b.attitude - a.attitude).abs() < 1e-6);
    assert!((a.front - b.front).abs() < 1e-6);
    let (u, _) = solve(Complementarity::new(), CouetteScheme::Upwind, 72, 19);
    let (v, _) = solve(PTheta::default(), CouetteScheme::Upwind, 72, 19);
    assert!(
        rel(v.load, u.load) < 1e-8,
        "upwind: {} vs {}",
        v.load,
        u.load
    );
}

#[test]
fn classic_p_theta_and_complementarity_converge_together() {
    let grids = [(48, 13), (96, 25), (192, 49)];
    let mut diffs = Vec::new();
    for (nt, nz) in grids {
        let (c, sc) = solve(Complementarity::new(), CouetteScheme::Centred, nt, nz);
        let (p, sp) = solve(PTheta::default(), CouetteScheme::Upwind, nt, nz);
        let d = [
            rel(p.load, c.load),
            (p.attitude - c.attitude).abs(),
            (p.cavitated - c.cavitated).abs(),
            (p.front - c.front).abs(),
        ];
        eprintln!(
            "{nt}x{nz}: complementarity W {:.3} N, att {:.4}°, cav {:.5}, front {:.2}° ({} Newton) | p-theta upwind W {:.3} N, att {:.4}°, cav {:.5}, front {:.2}° ({} sweeps) | diff load {:.3e} rel, att {:.4}°, cav {:.5}, front {:.2}°",
            c.load,
            c.attitude,
            c.cavitated,
            c.front,
            sc.film.iterations,
            p.load,
            p.attitude,
            p.cavitated,
            p.front,
            sp.film.iterations,
            d[0],
            d[1],
            d[2],
            d[3]
        );
        diffs.push(d);
    }
    for (q, name) in ["load", "attitude", "cavitated area", "reformation front"]
        .iter()
        .enumerate()
    {
        let (d0, d1, d2) = (diffs[0][q], diffs[1][q], diffs[2][q]);
        let rate = (d1 / d2).log2();
        eprintln!(
            "{name}: differences {d0:.3e}, {d1:.3e}, {d2:.3e}; observed rate {rate:.2} (first two grids {:.2})",
            (d0 / d1).log2()
        );
        assert!(
            d1 < d0 && d2 < d1,
            "{name}: differences do not shrink: {d0}, {d1}, {d2}"
        );
        if q < 2 {
            assert!(rate > 0.5, "{name}: observed rate {rate}");
        }
    }
}
