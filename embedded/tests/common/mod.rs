//! Runs of the coarse cycle shared by the host tests and the firmware check
//! (`examples/check_firmware.rs` includes this file): the harness's f64 run
//! of the fixture (what `bigend run` computes) and the embedded crate's run
//! in any scalar type.

use std::path::{Path, PathBuf};

use bigend_embedded::case;
use bigend_embedded::cycle::{self, Buffers, Figures};
use bigend_harness::Case;
use bigend_harness::cycle::{CycleRow, run_cycle};
use bigend_kernel::scalar::Real;

/// The coarse fixture's path.
pub fn fixture_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../fixtures/hp-steel-12500-coarse.toml")
}

/// The coarse fixture, read and validated by the harness.
pub fn fixture() -> Case {
    Case::load(&fixture_path()).expect("the coarse fixture loads")
}

/// One cycle of the embedded crate in `T`.
pub fn embedded_run<T: Real>() -> Figures<T> {
    let mut buffers = Box::new(Buffers::filled(T::zero()));
    let (film, memory) = buffers.split();
    cycle::run(film, memory, |_| {}).expect("the coarse cycle runs")
}

/// The harness's run of the fixture (`bigend run`), as figures.
pub fn harness_run() -> Figures<f64> {
    let case = fixture();
    let outcome = run_cycle(&case, &fixture_path(), case.grid, "", false).expect("it runs");
    let rows = &outcome.rows;
    assert_eq!(rows.len(), case::STEPS);
    // First on ties, as summary.json.
    let first = |key: fn(&CycleRow) -> f64| {
        rows.iter()
            .fold(&rows[0], |b, r| if key(r) > key(b) { r } else { b })
    };
    let (moft, pofp) = (first(|r| -r.min_film_m), first(|r| r.max_pressure_pa));
    Figures {
        moft: moft.min_film_m,
        moft_crank_deg: moft.crank_deg,
        pofp: pofp.max_pressure_pa,
        pofp_crank_deg: pofp.crank_deg,
        max_eccentricity_ratio: rows
            .iter()
            .map(|r| r.eccentricity_ratio)
            .fold(0.0, f64::max),
        max_asperity_pressure: rows
            .iter()
            .map(|r| r.max_asperity_pressure_pa)
            .fold(0.0, f64::max),
        newton_iterations: u32::try_from(outcome.total_newton_iterations).expect("fits"),
        step_halvings: outcome.step_halvings,
    }
}
