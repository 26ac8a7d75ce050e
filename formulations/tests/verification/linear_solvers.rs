//! The linear solvers of the complementarity Newton give the same film.
//!
//! Block-cyclic LU (exact) and multigrid-preconditioned GMRES (inexact
//! Newton) solve the same discrete equations to the same residual
//! tolerance (10⁻¹⁰ on the scaled mass and pair residuals), so their films
//! differ by that tolerance times the conditioning of the problem: the test
//! bounds the pressure difference by 10⁻⁸ of the peak pressure (measured:
//! about 10⁻¹⁴) and asks for the same number of Newton iterations within
//! one (the inexact directions may cost one more).

use bigend_formulations::Complementarity;
use bigend_formulations::multigrid::Multigrid;

use crate::common::default_film;

#[test]
fn multigrid_matches_block_cyclic() {
    for (nt, nz) in [(48, 12), (96, 24), (192, 48)] {
        let (p_direct, _, direct) = default_film(Complementarity::new(), nt, nz);
        let (p_mg, _, mg) = default_film(Complementarity::with_linear(Multigrid), nt, nz);
        let peak = p_direct.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let diff = p_direct
            .iter()
            .zip(&p_mg)
            .fold(0.0f64, |a, (x, y)| a.max((x - y).abs()));
        assert!(diff <= 1e-8 * peak, "{nt}x{nz}: |ΔP| {diff:e} of {peak:e}");
        assert!(
            mg.iterations <= direct.iterations + 1,
            "{nt}x{nz}: {mg:?} vs {direct:?}"
        );
        assert_eq!(direct.krylov_iterations, 0);
        assert!(mg.krylov_iterations > 0);
        assert!(mg.mass_residual <= 1e-10 && mg.complementarity_residual <= 1e-10);
    }
}
