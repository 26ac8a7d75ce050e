//! The sparse LU (feature `sparse`) of the reduced Newton system gives the
//! film of the dense block-cyclic LU: the default bearing (L/D = 1, flooded
//! groove at the maximum gap, ε = 0.6), cold start, both solvers to the
//! default tolerance (1e-10 on the scaled residuals).

use bigend_formulations::Complementarity;
use bigend_formulations::linear::sparse_lu::{Method, Ordering, SparseLu};
use bigend_kernel::bearing::{OperatingPoint, SupplySpec};
use bigend_kernel::grid::AxialBoundary;
use bigend_kernel::models::CavitationModel;
use bigend_kernel::workspace::Workspace;

use crate::common::{CLEARANCE, DIAMETER, OMEGA, bearing};

/// Pressure and void fraction of the default bearing on `nt × nz` under `model`.
fn film<C: CavitationModel<f64>>(model: C, nt: usize, nz: usize) -> (Vec<f64>, Vec<f64>) {
    let groove = [SupplySpec::AxialGroove {
        angle: core::f64::consts::PI,
        pressure: 0.0,
    }];
    let b = bearing(model, DIAMETER, nt, nz, AxialBoundary::Ambient, &groove);
    let mut ws = Workspace::new(&b);
    let (mut state, mut scratch) = ws.split();
    let s = b
        .solve_position(
            &OperatingPoint::steady(OMEGA),
            [0.6 * CLEARANCE, 0.0],
            &mut state,
            &mut scratch,
        )
        .expect("steady solve converges");
    assert!(s.film.mass_residual <= 1e-10 && s.film.complementarity_residual <= 1e-10);
    (ws.pressure.to_vec(), ws.void_fraction.to_vec())
}

#[test]
fn sparse_lu_gives_the_block_cyclic_film() {
    let (nt, nz) = (96, 24);
    let (p0, r0) = film(Complementarity::new(), nt, nz);
    let p_max = p0.iter().fold(0.0f64, |m, p| m.max(*p));
    for (ordering, method) in [
        (Ordering::NestedDissection, Method::Supernodal),
        (Ordering::NestedDissection, Method::Simplicial),
        (Ordering::Colamd, Method::Supernodal),
    ] {
        let (p, r) = film(
            Complementarity::with_linear(SparseLu::new(ordering, method)),
            nt,
            nz,
        );
        let dp = p
            .iter()
            .zip(&p0)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        let dr = r
            .iter()
            .zip(&r0)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        eprintln!(
            "{ordering:?}/{method:?}: max |Δp|/p_max = {:.1e}, max |Δr| = {dr:.1e}",
            dp / p_max
        );
        assert!(
            dp <= 1e-8 * p_max,
            "{ordering:?}/{method:?}: pressure off by {dp}"
        );
        assert!(
            dr <= 1e-8,
            "{ordering:?}/{method:?}: void fraction off by {dr}"
        );
    }
}

#[test]
fn default_sparse_lu_is_nested_dissection_supernodal() {
    let lu = SparseLu::<f64>::default();
    assert_eq!(lu.ordering(), Ordering::NestedDissection);
    assert_eq!(lu.method(), Method::Supernodal);
    let colamd = SparseLu::<f64>::new(Ordering::Colamd, Method::Simplicial);
    assert_eq!(colamd.clone(), colamd, "a clone keeps ordering and method");
    assert_ne!(colamd, lu);
}
