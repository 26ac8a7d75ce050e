//! `fixtures/reformation.toml` exercises rupture and reformation inside the
//! film: its cavity is enclosed by full film of free nodes on every side.
//! Checked on the void-fraction field, through the library (the binary does
//! not write fields), for both formulations.

use bigend_formulations::{Complementarity, PTheta};
use bigend_harness::case::{SteadyTarget, SupplyKind};
use bigend_harness::{Case, setup};
use bigend_kernel::bearing::CAVITATED_THRESHOLD;
use bigend_kernel::models::{CavitationModel, NoContact};
use bigend_kernel::supply::{NodeCondition, node_condition};
use bigend_kernel::workspace::Workspace;

use super::fixture;

/// The solved film of a case on its grid.
struct Film {
    n_theta: usize,
    n_z: usize,
    /// Shell angle of column `i`, degrees.
    theta_deg: Vec<f64>,
    /// Void fraction, axial-fastest (`k = i Nz + j`).
    void_fraction: Vec<f64>,
    /// Whether node `k` is an unknown (not an edge or supply node).
    free: Vec<bool>,
    cavitated_fraction: f64,
}

impl Film {
    fn k(&self, i: usize, j: usize) -> usize {
        i * self.n_z + j
    }

    fn cavitated(&self, i: usize, j: usize) -> bool {
        self.void_fraction[self.k(i, j)] > CAVITATED_THRESHOLD
    }
}

fn solve<C: CavitationModel<f64>>(case: &Case, model: C) -> Film {
    let bearing = setup::build_bearing(case, case.grid, model, NoContact).expect("bearing");
    let mut ws = Workspace::new(&bearing);
    let (mut state, mut scratch) = ws.split();
    let steady = case.steady.expect("the fixture is a steady case");
    let op = setup::operating_point(&steady);
    let SteadyTarget::Position {
        eccentricity_ratio,
        angle_deg,
    } = steady.target
    else {
        panic!("the fixture prescribes the position");
    };
    let e = setup::position_displacement(eccentricity_ratio, angle_deg, bearing.clearance());
    let s = bearing
        .solve_position(&op, e, &mut state, &mut scratch)
        .expect("solve");
    let grid = *bearing.grid();
    let supplies = bearing.supplies(&op);
    let (n_theta, n_z) = (grid.n_theta(), grid.n_z());
    let mut free = vec![false; grid.len()];
    for i in 0..n_theta {
        for j in 0..n_z {
            free[grid.index(i, j)] =
                node_condition(&grid, &supplies, 0.0, i, j) == NodeCondition::Free;
        }
    }
    Film {
        n_theta,
        n_z,
        theta_deg: (0..n_theta).map(|i| grid.theta(i).to_degrees()).collect(),
        void_fraction: ws.void_fraction.clone(),
        free,
        cavitated_fraction: s.cavitated_fraction,
    }
}

/// Checks that the cavity is enclosed and returns (rupture, reformation)
/// angle ranges, degrees, over all rows: the first cavitated node of each
/// circumferential run, and the first full-film node after it.
fn check_enclosed(name: &str, f: &Film) -> ([f64; 2], [f64; 2], [usize; 2]) {
    assert!(
        f.cavitated_fraction > 0.1,
        "{name}: cavitated fraction {}",
        f.cavitated_fraction
    );
    let mut rupture = [f64::INFINITY, f64::NEG_INFINITY];
    let mut reform = [f64::INFINITY, f64::NEG_INFINITY];
    let mut rows = [usize::MAX, 0];
    let widen = |r: &mut [f64; 2], x: f64| *r = [r[0].min(x), r[1].max(x)];
    for i in 0..f.n_theta {
        let (prev, next) = ((i + f.n_theta - 1) % f.n_theta, (i + 1) % f.n_theta);
        for j in 0..f.n_z {
            if !f.cavitated(i, j) {
                continue;
            }
            let at = format!("{name}: cavitated node θ = {}°, row {j}", f.theta_deg[i]);
            // In the diverging half: the film ruptures after the minimum film (θ = 0).
            assert!(
                f.theta_deg[i] > 0.0 && f.theta_deg[i] < 180.0,
                "{at}: outside (0°, 180°)"
            );
            assert!(f.free[f.k(i, j)], "{at}: a Dirichlet node");
            // Every neighbour is cavitated or full film of a free node: the
            // cavity touches neither the edges nor the hole.
            assert!(j > 0 && j + 1 < f.n_z, "{at}: on an edge row");
            for (ni, nj) in [(prev, j), (next, j), (i, j - 1), (i, j + 1)] {
                assert!(
                    f.cavitated(ni, nj) || f.free[f.k(ni, nj)],
                    "{at}: next to a Dirichlet node (θ = {}°, row {nj})",
                    f.theta_deg[ni]
                );
            }
            if !f.cavitated(prev, j) {
                widen(&mut rupture, f.theta_deg[i]);
            }
            if !f.cavitated(next, j) {
                widen(&mut reform, f.theta_deg[next]);
            }
            rows = [rows[0].min(j), rows[1].max(j)];
        }
    }
    (rupture, reform, rows)
}

#[test]
fn reformation_fixture_has_an_enclosed_cavity() {
    let case = Case::load(&fixture("reformation.toml")).unwrap_or_else(|e| panic!("{e}"));
    // Fed by one hole only: no groove floods the film along its length.
    assert_eq!(case.supplies.len(), 1);
    assert!(matches!(case.supplies[0].kind, SupplyKind::Hole { .. }));
    let films = [
        ("complementarity", solve(&case, Complementarity::new())),
        ("p-theta", solve(&case, PTheta::default())),
    ];
    for (name, film) in &films {
        let (rupture, reform, rows) = check_enclosed(name, film);
        println!(
            "{name}: cavitated fraction {:.6}; rupture at θ = {:.2}..{:.2}°, reformation at θ = {:.2}..{:.2}°, rows {}..{} of 0..{}",
            film.cavitated_fraction,
            rupture[0],
            rupture[1],
            reform[0],
            reform[1],
            rows[0],
            rows[1],
            film.n_z - 1
        );
        // Rupture shortly after the minimum film, reformation inside the film.
        assert!(rupture[0] > 0.0 && rupture[0] < 30.0, "{name}: {rupture:?}");
        assert!(reform[1] > 90.0, "{name}: {reform:?}");
    }
    // The same discrete equations: the same cavitated nodes.
    let [(_, a), (_, b)] = &films;
    let differ = (0..a.void_fraction.len())
        .filter(|&k| {
            (a.void_fraction[k] > CAVITATED_THRESHOLD) != (b.void_fraction[k] > CAVITATED_THRESHOLD)
        })
        .count();
    assert_eq!(differ, 0, "cavitated sets differ at {differ} nodes");
}
