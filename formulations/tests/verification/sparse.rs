//! The sparse LU (feature `sparse`) of the reduced Newton system gives the
//! film of the dense block-cyclic LU: the default bearing (L/D = 1, flooded
//! groove at the maximum gap, ε = 0.6), cold start, both solvers to the
//! default tolerance (1e-10 on the scaled residuals).

use bigend_formulations::Complementarity;
use bigend_formulations::linear::sparse_lu::{Method, Ordering, SparseLu};
use bigend_kernel::models::CavitationModel;

use crate::common::default_film;

/// Pressure and void fraction of the default bearing on `nt × nz` under `model`.
fn film<C: CavitationModel<f64>>(model: C, nt: usize, nz: usize) -> (Vec<f64>, Vec<f64>) {
    let (p, r, report) = default_film(model, nt, nz);
    assert!(report.mass_residual <= 1e-10 && report.complementarity_residual <= 1e-10);
    (p, r)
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
