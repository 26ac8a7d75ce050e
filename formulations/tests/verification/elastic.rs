//! Elastohydrodynamics ([`bigend_kernel::elastic`]): the partitioned
//! iteration of film, load balance and deflection, on the ROSS bearing
//! (D = L = 50 mm, c = 50 µm, μ = 0.01 Pa s, 3000 rpm, 2583 N along θ = 0,
//! flooded groove at 180°).
//!
//! * A very stiff compliance reproduces the rigid solution (position and
//!   peak pressure within 1e-6 relative: the deflection is ~1e-9 c, so the
//!   only difference left is the film tolerance 1e-10).
//! * A modal compliance with every mode equals the full matrix it was built
//!   from (to 1e-6 relative: the two converge the same fixed point by
//!   different iterations, modal Newton and Anderson, each to the elastic
//!   tolerance 1e-8 of the gap, which moves the pressure by about as much).
//! * A soft liner (Winkler) and a soft ring-like modal compliance converge
//!   with the load balance and the elastic residual within their
//!   tolerances, and lower the peak pressure.
//! * The modal amplitudes in the complementarity Newton system (monolithic,
//!   the default) agree with the partitioned iteration.

use bigend_kernel::bearing::{Bearing, Equilibrium, OperatingPoint, SupplySpec};
use bigend_kernel::elastic::{Compliance, Elastic};
use bigend_kernel::film::{ElasticCoupling, SolverSettings};
use bigend_kernel::grid::AxialBoundary;
use bigend_kernel::models::{CavitationModel, NoContact};
use bigend_kernel::workspace::Workspace;

use super::common::{CLEARANCE, DIAMETER, OMEGA, bearing, rel, spec};
use bigend_formulations::{Complementarity, PTheta};

const LOAD: [f64; 2] = [2583.0, 0.0];

fn ross<C: CavitationModel<f64>>(model: C, nt: usize, nz: usize) -> Bearing<f64, C> {
    let groove = [SupplySpec::AxialGroove {
        angle: core::f64::consts::PI,
        pressure: 0.0,
    }];
    bearing(model, DIAMETER, nt, nz, AxialBoundary::Ambient, &groove)
}

fn solve<C: CavitationModel<f64>>(
    b: &Bearing<f64, C>,
    elastic: &Elastic<'_, f64>,
) -> Equilibrium<f64> {
    let mut ws = Workspace::with_memory(b.grid().len(), b.memory_with(elastic));
    let (mut state, mut memory) = ws.split();
    b.solve_load_with(
        &OperatingPoint::steady(OMEGA),
        LOAD,
        [0.5 * CLEARANCE, 0.0],
        elastic,
        &mut state,
        &mut memory,
    )
    .expect("elastic solve converges")
}

/// Circumferential ring-like modes `cos nθ`, `sin nθ` (n = 0, 2, 3, 4),
/// uniform along z, with values falling as `(n² − 1)⁻²`: a stand-in for a
/// thin-ring compliance with `scale` m/N in its `n = 0` mode.
pub fn ring_modes(nt: usize, nz: usize, scale: f64) -> (Vec<f64>, Vec<f64>) {
    let n = nt * nz;
    let mut shapes = Vec::new();
    let mut values = Vec::new();
    for order in [0usize, 2, 3, 4] {
        let phases: &[f64] = if order == 0 { &[0.0] } else { &[0.0, 0.5] };
        for phase in phases {
            let mut shape = vec![0.0; n];
            for i in 0..nt {
                let th = i as f64 * core::f64::consts::TAU / nt as f64;
                let v = (order as f64 * th - phase * core::f64::consts::PI).cos();
                for j in 0..nz {
                    shape[i * nz + j] = v;
                }
            }
            shapes.extend(shape);
            let k = (order * order) as f64 - 1.0;
            values.push(scale / (k * k));
        }
    }
    (shapes, values)
}

fn stiff_reproduces_rigid<C: CavitationModel<f64> + Copy>(model: C) {
    let b = ross(model, 48, 16);
    let rigid = solve(&b, &Elastic::RIGID);
    let (shapes, values) = ring_modes(48, 16, 1e-22);
    for compliance in [
        Compliance::Winkler {
            per_pressure: 1e-20,
        },
        Compliance::Modal {
            shapes: &shapes,
            values: &values,
        },
    ] {
        let stiff = solve(
            &b,
            &Elastic {
                compliance,
                offset: None,
            },
        );
        let e = |s: &Equilibrium<f64>| s.solution.displacement;
        let (er, es) = (e(&rigid), e(&stiff));
        let de = (er[0] - es[0]).hypot(er[1] - es[1]) / er[0].hypot(er[1]);
        let dp = rel(stiff.solution.max_pressure, rigid.solution.max_pressure);
        println!(
            "{}: stiff {}: |Δe|/|e| = {de:.2e}, Δp_max = {dp:.2e}, {} elastic iterations",
            C::NAME,
            compliance.name(),
            stiff.balance.elastic_iterations
        );
        assert!(de <= 1e-6 && dp <= 1e-6, "{de:e} {dp:e}");
    }
}

fn soft_converges_and_lowers_the_peak<C: CavitationModel<f64> + Copy>(model: C) {
    let (nt, nz) = (48, 16);
    let b = ross(model, nt, nz);
    let rigid = solve(&b, &Elastic::RIGID);
    let p_max = rigid.solution.max_pressure;
    // A liner that gives way by 0.3 c under the rigid peak pressure.
    let winkler = Compliance::Winkler {
        per_pressure: 0.3 * CLEARANCE / p_max,
    };
    let (shapes, values) = ring_modes(nt, nz, 3e-9);
    let ring = Compliance::Modal {
        shapes: &shapes,
        values: &values,
    };
    for compliance in [winkler, ring] {
        let soft = solve(
            &b,
            &Elastic {
                compliance,
                offset: None,
            },
        );
        let bal = soft.balance;
        println!(
            "{}: {}: p_max {:.4} MPa (rigid {:.4}), ε {:.5} (rigid {:.5}), {} elastic iterations, {} Newton/sweeps, residual {:.1e}",
            C::NAME,
            compliance.name(),
            soft.solution.max_pressure * 1e-6,
            p_max * 1e-6,
            soft.solution.eccentricity_ratio,
            rigid.solution.eccentricity_ratio,
            bal.elastic_iterations,
            bal.film_iterations,
            bal.elastic_residual,
        );
        // The default elastic tolerance, 1e-8 of the clearance.
        assert!(bal.elastic_residual <= 1e-8, "{}", bal.elastic_residual);
        assert!(bal.load_residual <= 1e-9, "{}", bal.load_residual);
        if let Compliance::Winkler { .. } = compliance {
            // A local liner spreads the load: lower peak, larger eccentricity.
            assert!(soft.solution.max_pressure < 0.9 * p_max);
            assert!(soft.solution.eccentricity_ratio > rigid.solution.eccentricity_ratio);
        }
    }
}

/// Modal with every mode against the dense matrix `Ψ Λ Ψᵀ` it stands for.
fn modal_equals_full<C: CavitationModel<f64> + Copy>(model: C) {
    let (nt, nz) = (48, 16);
    let n = nt * nz;
    let b = ross(model, nt, nz);
    let (shapes, values) = ring_modes(nt, nz, 3e-9);
    let mut full = vec![0.0; n * n];
    for (c, value) in values.iter().enumerate() {
        let shape = &shapes[c * n..(c + 1) * n];
        for i in 0..n {
            for j in 0..n {
                full[i * n + j] += shape[i] * value * shape[j];
            }
        }
    }
    let solve_with = |compliance| {
        solve(
            &b,
            &Elastic {
                compliance,
                offset: None,
            },
        )
        .solution
    };
    let modal = solve_with(Compliance::Modal {
        shapes: &shapes,
        values: &values,
    });
    let dense = solve_with(Compliance::Full { matrix: &full });
    let de = (modal.displacement[0] - dense.displacement[0])
        .hypot(modal.displacement[1] - dense.displacement[1])
        / dense.displacement[0].hypot(dense.displacement[1]);
    let dp = rel(modal.max_pressure, dense.max_pressure);
    println!(
        "{}: modal vs full: |Δe|/|e| = {de:.1e}, Δp_max = {dp:.1e}",
        C::NAME
    );
    assert!(de <= 1e-6 && dp <= 1e-6, "{de:e} {dp:e}");
}

#[test]
fn complementarity_modal_with_all_modes_equals_full() {
    modal_equals_full(Complementarity::new());
}

#[test]
fn p_theta_modal_with_all_modes_equals_full() {
    modal_equals_full(PTheta::default());
}

#[test]
fn complementarity_stiff_compliance_reproduces_rigid() {
    stiff_reproduces_rigid(Complementarity::new());
}

#[test]
fn p_theta_stiff_compliance_reproduces_rigid() {
    stiff_reproduces_rigid(PTheta::default());
}

#[test]
fn complementarity_soft_compliance_converges() {
    soft_converges_and_lowers_the_peak(Complementarity::new());
}

#[test]
fn p_theta_soft_compliance_converges() {
    soft_converges_and_lowers_the_peak(PTheta::default());
}

/// The soft ring in one Newton system (the default for complementarity)
/// and by the partitioned iteration: both stop at the same tolerances, so
/// they agree to them (position and peak pressure within 1e-6 relative, as
/// the modal and full solves above), and the monolithic solve is a single
/// coupled Newton solve (no fallback) in fewer Newton iterations. The
/// ring's shapes are constant along z (the monolithic border's axial rows);
/// the same shapes scaled by `1 + ζ²/4` along the bearing are not (its
/// nodal rows).
#[test]
fn complementarity_monolithic_equals_partitioned() {
    let (nt, nz) = (48, 16);
    let (ring, values) = ring_modes(nt, nz, 3e-9);
    let varying: Vec<f64> = ring
        .iter()
        .enumerate()
        .map(|(k, v)| {
            let zeta = -1.0 + 2.0 * (k % nz) as f64 / (nz - 1) as f64;
            v * (1.0 + 0.25 * zeta * zeta)
        })
        .collect();
    for shapes in [ring, varying] {
        monolithic_equals_partitioned(nt, nz, &shapes, &values);
    }
}

/// [`complementarity_monolithic_equals_partitioned`] for the modal
/// compliance `shapes`, `values` on an `nt × nz` grid.
fn monolithic_equals_partitioned(nt: usize, nz: usize, shapes: &[f64], values: &[f64]) {
    let elastic = Elastic {
        compliance: Compliance::Modal { shapes, values },
        offset: None,
    };
    let run = |coupling| {
        let groove = [SupplySpec::AxialGroove {
            angle: core::f64::consts::PI,
            pressure: 0.0,
        }];
        let settings = SolverSettings {
            elastic_coupling: coupling,
            ..SolverSettings::default()
        };
        let b = Bearing::new(
            spec(DIAMETER),
            nt,
            nz,
            AxialBoundary::Ambient,
            &groove,
            settings,
            Complementarity::new(),
            NoContact,
        )
        .expect("valid bearing");
        solve(&b, &elastic)
    };
    let monolithic = run(ElasticCoupling::Monolithic);
    let partitioned = run(ElasticCoupling::Partitioned);
    let (m, p) = (monolithic.solution, partitioned.solution);
    let de = (m.displacement[0] - p.displacement[0]).hypot(m.displacement[1] - p.displacement[1])
        / p.displacement[0].hypot(p.displacement[1]);
    let dp = rel(m.max_pressure, p.max_pressure);
    println!(
        "monolithic: {} Newton iterations, residual {:.1e}; partitioned: {} passes, {} Newton iterations; |Δe|/|e| = {de:.1e}, Δp_max = {dp:.1e}",
        monolithic.balance.film_iterations,
        monolithic.balance.elastic_residual,
        partitioned.balance.elastic_iterations,
        partitioned.balance.film_iterations,
    );
    assert_eq!(monolithic.balance.elastic_iterations, 1, "fell back");
    assert!(monolithic.balance.elastic_residual <= 1e-8);
    assert!(monolithic.balance.load_residual <= 1e-9);
    assert!(monolithic.balance.film_iterations < partitioned.balance.film_iterations);
    assert!(de <= 1e-6 && dp <= 1e-6, "{de:e} {dp:e}");
}
