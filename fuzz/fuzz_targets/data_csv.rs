//! The data files a run reads after validation, from their text: an
//! imported bore shape, an FE compliance (Matrix Market and its surface
//! node CSV) with its interpolation to the film grid, modal reduction and
//! inertia loads, and a fretting history. The first byte picks the file
//! kind, the rest is the text (files separated by NUL bytes). Bad data must
//! be an error of one line naming the file; good data must give finite
//! values.
#![no_main]

use bigend_harness::case::Reduction;
use bigend_harness::damage::fretting::parse_fretting;
use bigend_harness::elastic::bore_shape::parse_bore_shape;
use bigend_harness::elastic::import::{ElasticDataError, FeCompliance};
use bigend_harness::elastic::modal::{FilmCompliance, ModalBasis, film_compliance};
use bigend_kernel::grid::{AxialBoundary, Grid};
use libfuzzer_sys::fuzz_target;

/// A bore of radius 25 mm and L/D = 0.4, on a 24 × 5 film grid.
const RADIUS: f64 = 0.025;

fn grid() -> Grid<f64> {
    Grid::new(24, 5, 0.8, AxialBoundary::Ambient).expect("grid")
}

/// Panics unless `e` is one line naming one of `files`.
fn check_error(e: &ElasticDataError, files: &[&str]) {
    let text = e.to_string();
    assert!(
        !text.contains('\n') && !text.contains('\r'),
        "not one line: {text:?}"
    );
    assert!(
        files.iter().any(|f| text.starts_with(f)),
        "names no file: {text:?}"
    );
}

fn check_finite(values: &[f64], what: &str) {
    assert!(
        values.iter().all(|x| x.is_finite()),
        "{what} not finite: {values:?}"
    );
}

fn fe(parts: &[&str]) {
    let (matrix, nodes) = (parts[0], parts.get(1).copied().unwrap_or(""));
    let names = ["c.mtx", "nodes.csv", "inertia.csv"];
    let fe = match FeCompliance::parse(matrix, names[0], nodes, names[1]) {
        Ok(fe) => fe,
        Err(e) => return check_error(&e, &names),
    };
    check_finite(fe.matrix(), "matrix");
    let g = grid();
    let map = match fe.interpolation(&g, RADIUS) {
        Ok(m) => m,
        Err(e) => return check_error(&e, &names),
    };
    let basis = match ModalBasis::new(&fe) {
        Ok(b) => b,
        Err(e) => return check_error(&e, &names),
    };
    check_finite(basis.values(), "eigenvalues");
    for reduction in [
        Reduction::Modes(3),
        Reduction::Energy(0.99),
        Reduction::Full,
    ] {
        match film_compliance(&fe, &basis, &map, reduction) {
            Ok(FilmCompliance::Full(m)) => check_finite(&m, "film matrix"),
            Ok(FilmCompliance::Modal { shapes, values }) => {
                check_finite(&shapes, "film shapes");
                check_finite(&values, "modal values");
            }
            Err(e) => check_error(&e, &names),
        }
    }
    if let Some(loads) = parts.get(2) {
        match fe.parse_inertia_loads(loads, names[2], &map) {
            Ok(inertia) => {
                let mut out = vec![0.0; g.len()];
                for crank in [0.0, 100.0, 719.5, -30.0] {
                    inertia.at_into(crank, &mut out);
                    check_finite(&out, "inertia displacement");
                }
            }
            Err(e) => check_error(&e, &names),
        }
    }
}

fuzz_target!(|bytes: &[u8]| {
    let Some((&kind, rest)) = bytes.split_first() else {
        return;
    };
    let Ok(text) = core::str::from_utf8(rest) else {
        return;
    };
    let parts: Vec<&str> = text.split('\0').collect();
    match kind % 3 {
        0 => match parse_bore_shape(text, "bore.csv", &grid(), RADIUS) {
            Ok(dh) => check_finite(&dh, "bore shape"),
            Err(e) => check_error(&e, &["bore.csv"]),
        },
        1 => fe(&parts),
        _ => match parse_fretting(text, "fretting.csv", 4.637e-18) {
            Ok(f) => {
                assert!(f.max_slip().is_finite(), "slip");
                if let Some(node) = f.max_wear() {
                    assert!(node.wear_m.is_finite(), "wear {node:?}");
                }
            }
            Err(e) => check_error(&e, &["fretting.csv"]),
        },
    }
});
