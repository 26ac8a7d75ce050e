//! Smooth-surface friction variable `(R/c) f` against Raimondi & Boyd (1958),
//! L/D = 1 (`fixtures/reference/raimondi_boyd_LD1.csv`), tolerance 5 % (issue
//! 4). Raimondi & Boyd take full-film Couette shear over the whole 360°,
//! cavitated zone included ([`CavitatedShear::FullFilm`]); the default scales
//! the Couette shear by the film content and gives less friction (printed,
//! and checked to lie below the full-film value).

use bigend_formulations::Complementarity;
use bigend_kernel::bearing::{CavitatedShear, FrictionSpec, OperatingPoint, SupplySpec};
use bigend_kernel::grid::AxialBoundary;
use bigend_kernel::workspace::Workspace;

use crate::common::{CLEARANCE, DIAMETER, OMEGA, bearing, reference_rows, rel};

fn friction_variable(eps: f64, shear: CavitatedShear) -> f64 {
    let groove = [SupplySpec::AxialGroove {
        angle: core::f64::consts::PI,
        pressure: 0.0,
    }];
    let b = bearing(
        Complementarity::new(),
        DIAMETER,
        144,
        36,
        AxialBoundary::Ambient,
        &groove,
    )
    .with_friction(FrictionSpec {
        cavitated_shear: shear,
        ..FrictionSpec::default()
    })
    .expect("valid friction settings");
    let mut ws = Workspace::new(&b);
    let (mut state, mut scratch) = ws.split();
    let sol = b
        .solve_position(
            &OperatingPoint::steady(OMEGA),
            [eps * CLEARANCE, 0.0],
            &mut state,
            &mut scratch,
        )
        .expect("solve");
    assert_eq!(sol.asperity_friction_force, 0.0, "smooth surfaces");
    (DIAMETER / 2.0 / CLEARANCE) * sol.friction_force / sol.load_magnitude
}

#[test]
fn friction_variable_matches_raimondi_boyd_with_full_film_shear() {
    for row in reference_rows("raimondi_boyd_LD1.csv") {
        let (eps, rcf_ref) = (row[0], row[4]);
        if !(0.2..=0.9).contains(&eps) {
            continue;
        }
        let full = friction_variable(eps, CavitatedShear::FullFilm);
        let scaled = friction_variable(eps, CavitatedShear::ScaledByContent);
        eprintln!(
            "eps {eps}: (R/c) f full-film {full:.4}, content-scaled {scaled:.4}, Raimondi-Boyd {rcf_ref}"
        );
        assert!(
            rel(full, rcf_ref) < 0.05,
            "eps {eps}: (R/c) f {full} vs {rcf_ref}"
        );
        assert!(scaled < full, "content scaling removes shear in the cavity");
    }
}
